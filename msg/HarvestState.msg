# State of the harvest task state machine (published by the harvest node).
Header header
string state                    # active state path, e.g. "HARVEST/PICK/EXTEND"
string previous_state
string last_outcome             # outcome that caused the last transition
string last_transition_reason   # human-readable reason
time last_transition_stamp
bool running                    # started and not finished
bool paused
bool estop
string fault                    # non-empty when the machine aborted on a fault
uint32 bolls_detected           # distinct tracked bolls seen
uint32 bolls_attempted          # picks started (reached)
uint32 bolls_picked             # bolls that passed the hose sensor (hose_sensor: true), or that left
                                # their place in the frames (hose_sensor: false, camera only)
uint32 bolls_failed             # bolls given up on after max_attempts, still on the plant
uint32 bolls_dropped            # bolls seen to fall: needs positive evidence, which no shipped sensor gives: 0
                                # (before 2026-12-22 it counted bolls gone from the frames without a hose
                                # count; most were on the plant, hidden: they count uncertain now)
uint32 bolls_uncertain          # not picked (no hose count), where they are unknown: not seen again at
                                # their place, or no frame showed it in time
float32 distance_travelled      # [m]
float32 elapsed                 # since start [s]
