# fake_hardware's emulated controller outputs (the firmware's pins), for the fault rostest: what
# the rover's actuators would do, whatever the bridges and the nodes above them believe.
Header header
uint16 throttle_us          # throttle servo pulse [us] (idle: the firmware's throttle_idle_us)
uint16 swash_us             # swashplate linear servo pulse [us] (neutral: swash_neutral_us)
int8 articulation_relay     # +1 left relay on, -1 right relay on, 0 both off
bool drive_safe             # the drive outputs equal DriveCore::safeOutputs() (idle, neutral, relays off)
bool vacuum                 # manipulator vacuum output
bool brush                  # manipulator brush output
int64 horizontal_pulses     # STEP pulses issued on the horizontal axis since start (signed)
int64 vertical_pulses       # STEP pulses issued on the vertical axis since start (signed)
