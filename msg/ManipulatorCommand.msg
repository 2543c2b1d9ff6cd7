# Command to the 2-axis cartesian manipulator controller.
# Motion follows the paper: a number of steps and a direction per axis
# (400 steps per motor revolution on the micro-stepping drives).
uint8 ACTION_NONE=0         # only update vacuum / brush; axes keep what they are doing
uint8 ACTION_MOVE=1         # relative move by the steps and directions below
uint8 ACTION_HOME=2         # drive both axes to their home limit switches and zero them
uint8 ACTION_STOP=3         # decelerate both axes to a stop now

int8 DIRECTION_NONE=0
int8 DIRECTION_POSITIVE=1   # horizontal: extend towards the plant; vertical: up
int8 DIRECTION_NEGATIVE=-1  # horizontal: retract; vertical: down

Header header
uint8 action
uint32 horizontal_steps     # steps to move the horizontal axis (0.60 m of travel)
int8 horizontal_direction   # DIRECTION_*
uint32 vertical_steps       # steps to move the vertical axis (1.90 m of travel)
int8 vertical_direction     # DIRECTION_*
float32 max_speed           # belt speed limit for this move [m/s]; 0 = controller default (<= 1.5)
bool vacuum                 # vacuum on
bool brush                  # end-effector brush roll on
