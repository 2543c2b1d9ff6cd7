# Command to the drive controller (hydrostatic drive + articulation).
# Produced by the navigation node's speed PID; sent by drive_bridge to the Arduino.
# The controller clamps every field to its range and falls back to the safe state
# (throttle idle, swashplate neutral, articulation relays off) when enable is false,
# or when no valid command has arrived for 250 ms.
Header header
bool enable                 # false = safe state, whatever the other fields say
float32 throttle            # engine throttle, 0 (idle) .. 1 (full, 2500 rpm)
float32 swashplate          # swashplate servo position, -1 (full reverse) .. 0 (centre) .. 1 (full forward)
float32 articulation        # articulation angle target [rad], + = front half turned left (REP-103), |.| <= 0.785
float32 speed_setpoint      # ground speed the controller is aiming for [m/s], + forward (for logs and the fake hardware)
