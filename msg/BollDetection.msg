# One cotton boll seen by the boll detector.
uint32 id                       # tracker id, stable across frames (0 = not tracked yet)
float32 confidence              # detector confidence, 0..1
sensor_msgs/RegionOfInterest box  # bounding box in the left image [px]
bool position_valid             # false when stereo gave no usable disparity
geometry_msgs/Point position    # boll centroid [m] in the array's header.frame_id
float64[9] position_covariance  # row-major 3x3 covariance of position [m^2]
float32 disparity               # stereo disparity at the boll [px]
uint32 times_seen               # frames in which the tracker matched this boll
