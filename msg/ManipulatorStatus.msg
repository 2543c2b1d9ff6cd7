# Status of the manipulator controller, published by manipulator_bridge (or the fake hardware).
uint16 FAULT_NONE=0
uint16 FAULT_ESTOP=1
uint16 FAULT_WATCHDOG=2         # no valid command for 250 ms: steppers stopped, vacuum and brush off
uint16 FAULT_LIMIT=4            # an unexpected limit switch stopped an axis
uint16 FAULT_NOT_HOMED=8        # move refused before homing
uint16 FAULT_HOMING_FAILED=16   # home switch not found within the axis travel
uint16 FAULT_LINK=32            # serial link down or stale, or no status from the controller yet (set by the bridge)
uint16 FAULT_BAD_COMMAND=64     # last command rejected (beyond travel, bad direction)

Header header
LinkStatus link
uint16 faults                   # bit mask of FAULT_* flags
bool homed                      # both axes homed since power-up
bool busy                       # a move or homing is in progress
int32 horizontal_position_steps # position from home [steps]
int32 vertical_position_steps   # position from home [steps]
float32 horizontal_position     # position from home [m] (0 .. 0.60)
float32 vertical_position       # position from home [m] (0 .. 1.90)
bool horizontal_home_switch     # home limit switch pressed
bool horizontal_end_switch      # far limit switch pressed
bool vertical_home_switch
bool vertical_end_switch
bool vacuum                     # vacuum relay output
bool brush                      # brush motor output
uint32 hose_count               # bolls counted by the hose beam-break sensor (the positive evidence of a
                                # pick): cumulative, never goes back while the bridge runs
