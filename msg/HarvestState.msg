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
uint32 bolls_picked             # picks confirmed
uint32 bolls_failed             # picks given up on
float32 distance_travelled      # [m]
float32 elapsed                 # since start [s]
