# All bolls detected in one stereo frame.
Header header                   # stamp of the image pair; frame_id of the positions (e.g. manipulator_link)
string image_frame_id           # optical frame of the left image the boxes refer to
uint32 image_width              # [px]
uint32 image_height             # [px]
float32 inference_time          # detector time for this frame [s]
BollDetection[] detections
