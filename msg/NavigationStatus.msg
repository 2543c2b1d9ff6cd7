# Progress of the navigation node along its path.
uint8 IDLE=0                    # no path loaded or stopped
uint8 FOLLOWING=1
uint8 PAUSED=2
uint8 CREEPING=3
uint8 CREEP_DONE=4              # creep finished within tolerance; waiting for the next command
uint8 FINISHED=5                # end of path reached
uint8 FAULT=6                   # localisation or drive fault: rover stopped

uint8 SEGMENT_ROW=0
uint8 SEGMENT_HEADLAND=1

Header header
uint8 state
uint8 segment_type              # SEGMENT_* of the path segment being followed
uint32 segment_index            # index of that segment in the path file
uint32 closest_point            # index of the closest path point
float32 progress                # distance along the path [m]
float32 path_length             # total path length [m]
float32 cross_track_error       # signed distance to the path [m], + = rover left of the path
float32 heading_error           # [rad]
float32 lookahead               # look-ahead distance in use [m]
float32 curvature               # commanded curvature [1/m]
float32 articulation_command    # commanded articulation [rad]
float32 speed_command           # commanded speed [m/s]
string message                  # human-readable reason for FAULT or FINISHED
