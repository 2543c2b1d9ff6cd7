# Ground truth of one boll in the simulated field (simulator only).
uint8 STATE_CLOSED=0            # not open yet: not harvestable
uint8 STATE_OPEN=1              # open, on the plant
uint8 STATE_PICKED=2            # pulled into the vacuum
uint8 STATE_REACHED=3           # reached by the end-effector but not pulled in (the paper's main failure)
uint8 STATE_DROPPED=4           # knocked off the plant onto the ground

uint32 id
uint8 state
geometry_msgs/Point position    # boll centroid in the map frame [m]
float32 diameter                # [m]
