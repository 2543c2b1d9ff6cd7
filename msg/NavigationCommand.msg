# Command from the task state machine to the navigation node.
uint8 FOLLOW=0                  # follow the loaded path from the closest point
uint8 PAUSE=1                   # stop and hold position (path progress kept)
uint8 RESUME=2                  # continue following after PAUSE or CREEP; while following, max_speed > 0 is the new speed cap (crawl)
uint8 CREEP=3                   # move along the path by creep_distance, then stop (picking alignment)
uint8 STOP=4                    # stop and drop the path

Header header
uint8 command
float32 creep_distance          # signed distance along the path for CREEP [m], + forward
float32 max_speed               # speed limit [m/s]; 0 = the configured default
