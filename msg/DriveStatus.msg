# Status of the drive controller, published by drive_bridge (or the fake hardware).
uint16 FAULT_NONE=0
uint16 FAULT_ESTOP=1            # e-stop input active
uint16 FAULT_WATCHDOG=2         # no valid command for 250 ms: outputs in safe state
uint16 FAULT_ARTICULATION_SENSOR=4  # articulation potentiometer out of range
uint16 FAULT_ARTICULATION_STALL=8   # relay on but the angle does not move
uint16 FAULT_ENCODER=16         # encoder signals inconsistent
uint16 FAULT_LINK=32            # serial link down or stale (set by the bridge)
uint16 FAULT_BAD_COMMAND=64     # last command rejected (out of range, not finite)

Header header
LinkStatus link
uint16 faults                   # bit mask of FAULT_* flags
bool motion_allowed             # false while any fault holds the drive in its safe state
int32 encoder_left_ticks        # cumulative quadrature count, front left wheel (4 x 1024 per revolution)
int32 encoder_right_ticks       # cumulative quadrature count, front right wheel
float32 speed                   # ground speed from the encoders [m/s], + forward
float32 articulation            # measured articulation angle [rad], + = front half left
float32 articulation_target     # articulation target being held [rad]
int8 articulation_relay         # relay output: -1 = turning right, 0 = both off (hold), +1 = turning left
float32 throttle                # throttle output applied, 0..1
float32 swashplate              # swashplate output applied, -1..1
