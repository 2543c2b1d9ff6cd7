# boll_detector node: YOLO boll detection (OpenCV DNN), local stereo 3-D position, tracking in odom.
# Loaded into the node's private namespace; struct cotton_rover::perception::BollPerceptionParams
# (include/cotton_rover/perception/boll_perception.h).
# Every key: value  # description [unit] default <default>, range [lo, hi].
# Model paths: a relative path is relative to the package directory (the node resolves it).
detector:
  model_cfg: config/models/boll_tiny.cfg  # darknet .cfg; a relative path is relative to the package directory [text] default config/models/boll_tiny.cfg
  model_weights: config/models/boll_tiny.weights  # darknet .weights; a relative path is relative to the package directory [text] default config/models/boll_tiny.weights
  class_names: config/models/boll_tiny.names  # .names file, one class per line; a relative path is relative to the package directory [text] default config/models/boll_tiny.names
  backend: default  # OpenCV DNN backend (cuda needs an OpenCV built with CUDA, e.g. the Jetson's; without it the CPU is used) [default|opencv|cuda] default default
  target: cpu  # OpenCV DNN target device [cpu|cuda|cuda_fp16] default cpu
  confidence_threshold: 0.15  # keep detections with objectness x class probability at least this; 0.15 is the shipped fast model's operating point: the training script's rule (lowest confidence with validation precision >= 0.95) at the shipped NMS 0.3 (docs/detection_training.md) [1] default 0.5, range [0, 1]
  nms_threshold: 0.3  # IoU above which the lower-scoring box of the same class is suppressed; 0.3 since the retrained models box parts of a boll beside the whole one (at 0.45 the boll_detector_sim rostest saw 15 % of the bolls get a second track id) [1] default 0.45, range [0, 1]
  resize_mode: letterbox  # fit the frame into the network input keeping its aspect ratio (padding) or stretched [letterbox|stretch] default letterbox
  input_width: 0  # network input width, a multiple of 32; 0 = the cfg's [net] width [px] default 0, range [0, 4096]
  input_height: 0  # network input height, a multiple of 32; 0 = the cfg's [net] height [px] default 0, range [0, 4096]
  classes: []  # class ids to report; empty = every class [class id] default [], range [0, 9999]
  flip_pass: false  # test-time augmentation: also run the horizontally mirrored frame (at every input size) and fuse the passes (a box's score is the mean over the passes, 0 for a pass that missed it); each pass costs a forward pass [bool] default false
  extra_input_widths: []  # test-time augmentation: further passes at these input widths, multiples of 32 (the height scaled alike, rounded to a multiple of 32); empty = none [px] default [], range [32, 4096]
  fusion_iou: 0.55  # with several passes: boxes of two passes overlapping at least this are one object [1] default 0.55, range [0.05, 1]
  fusion_power: 1.0  # with several passes: exponent of the power mean that fuses the passes' scores, (sum of score^p / passes)^(1/p), 0 for a pass that missed the box; 1 = arithmetic mean, lower = passes that disagree (one sure, one doubtful) score less than their mean [1] default 1, range [0.1, 1]
  box_voting_iou: 0.0  # 0 = off; else each box kept by NMS becomes the score-weighted mean of the candidate boxes (down to a score of 0.005) overlapping it at least this much [1] default 0, range [0, 1]
stereo:
  method: sgbm  # semi-global matching of the box's rows (robust to partial occlusion) or ZNCC template matching [sgbm|zncc] default sgbm
  min_disparity: 30  # smallest disparity searched (farthest boll: f B / d) [px] default 30, range [1, 1000]
  max_disparity: 190  # largest disparity searched (nearest boll) [px] default 190, range [2, 2000]
  patch_fraction: 1  # boll pixels lie in the ellipse inscribed in this fraction of the box [1] default 1, range [0.2, 2]
  mask: white  # use every ellipse pixel, or only the white (lint-coloured) ones [ellipse|white] default white
  min_whiteness: 0.7  # white pixel: smallest min(B, G, R) / max(B, G, R) (leaves ~0.4, soil ~0.55, lint ~0.95) [1] default 0.7, range [0, 1]
  min_brightness: 0.5  # white pixel: grey level at least this fraction of the patch's brightest (95th percentile) [1] default 0.5, range [0, 1]
  min_mask_fraction: 0.25  # with fewer white pixels than this share of the ellipse, the whole ellipse is used [1] default 0.25, range [0, 1]
  min_right_white: 0.7  # share of the white boll pixels that must be white in the right image at the found disparity (else the boll is hidden there); 0 = no check [1] default 0.7, range [0, 1]
  min_patch_size: 8  # boxes whose patch is narrower or lower than this are not located [px] default 8, range [3, 512]
  max_box_size: 300  # boxes wider or higher than this are not located (no boll is; bounds the time per box) [px] default 300, range [8, 4096]
  block_size: 3  # sgbm: matching block size (odd) [px] default 3, range [1, 11]
  min_support: 0.3  # sgbm: share of the boll pixels whose disparity lies in the winning 2-px window [1] default 0.3, range [0, 1]
  uniqueness_ratio: 0.1  # the best match's cost times (1 + ratio) must stay below the next best's (ambiguous matches are rejected; sgbm: per pixel, zncc: cost 1 - ZNCC, per box) [1] default 0.1, range [0, 10]
  mask_dilation: 3  # zncc: the white region is grown by this many pixels, so the boll's outline is matched too [px] default 3, range [0, 50]
  min_texture: 3  # smallest grey-level std of the box's ellipse (and of zncc's matched pixels); flat patches do not match [grey levels] default 3, range [0, 100]
  min_score: 0.7  # zncc: smallest ZNCC at the matching peak [1] default 0.7, range [-1, 1]
  disparity_std: 0.25  # disparity uncertainty used for the covariance [px] default 0.25, range [0.01, 10]
  centre_std: 1.5  # box-centre uncertainty used for the covariance [px] default 1.5, range [0, 50]
  boll_radius: 0.0217  # moved along the ray from the matched lint surface to the boll centroid (a dome seen from above: ~2/3 of the radius, 0.0217 for a 65 mm boll; calibrate on the rover) [m] default 0.0217, range [0, 0.2]
motion:
  enabled: false  # place the boxes stereo cannot (hidden in the right view, no consistent disparity) by triangulating the left camera's views of them along the row; off: with the detector's boxes it cost time and picked no more (docs/detection.md) [bool] default false
  min_baseline: 0.08  # camera travel the views of a boll must span before they place it (depth error ~ distance^2 x pixel_std / (fx x baseline)) [m] default 0.08, range [0.01, 2]
  min_rays: 3  # views of a boll needed before they place it [views] default 3, range [2, 100]
  gate: 0.015  # a view joins a boll's views when every one of them passes this close to their common point [m] default 0.015, range [0.001, 0.2]
  angle_gate: 0.01  # while a boll's views come from within 0.02 m: a view this close in direction to the last joins them [rad] default 0.01, range [0.0001, 0.2]
  max_age: 2  # a boll's views with no new one for this long are dropped [s] default 2, range [0.1, 60]
  max_rays: 30  # views kept per boll (the oldest go) [views] default 30, range [2, 1000]
  pixel_std: 1  # box-centre noise for the covariance (at least: the views' scatter about their point, if larger) [px] default 1, range [0.01, 50]
  max_std: 0.02  # views place a boll only once its position along them is this certain (distance^2 x noise / (fx x baseline)) [m] default 0.02, range [0.001, 1]
  min_depth: 0.3  # a point nearer than this to a camera centre is rejected [m] default 0.3, range [0.05, 10]
  max_depth: 3  # a point farther than this from a camera centre is rejected [m] default 3, range [0.1, 50]
  min_diameter: 0.03  # a point at which a view's box would be a boll smaller than this is rejected (box width x distance / fx) [m] default 0.03, range [0, 1]
  max_diameter: 0.12  # a point at which a view's box would be a boll larger than this is rejected [m] default 0.12, range [0.001, 2]
  max_aspect: 1.25  # a box more elongated than this (long side / short side) is not used: the box of a partly hidden boll follows its visible part, whose centre drifts as the rover moves [1] default 1.25, range [1, 10]
tracker:
  gate_distance: 0.05  # farthest observation associated with a track (below the closest boll spacing) [m] default 0.05, range [0.001, 1]
  min_hits: 3  # observations before a track is confirmed [frames] default 3, range [1, 100]
  max_age: 6  # a track not observed for this long is dropped (6: stereo loses a boll under the camera for up to ~4 s) [s] default 3, range [0.01, 3600]
  merge_duplicates: true  # an unmatched observation within gate_distance of a track matched or started in the same frame is a second box on that boll: no id, no new track [bool] default true
  process_noise: 0.01  # smoothing: random walk allowed to a track's position in odom (odometry drift); 0 = average every observation, large = follow the latest [m/sqrt(s)] default 0.01, range [0, 1]
target_frame: manipulator_link  # frame of the published boll positions (the manipulator's) [text] default manipulator_link
odom_frame: odom  # continuous frame the tracker associates bolls in (REP-105 odom) [text] default odom
tf_timeout: 0.1  # wait this long for the transforms at the frame's stamp [s] default 0.1, range [0, 5]
publish_debug_image: true  # publish bolls/debug_image (drawn only when subscribed) [bool] default true
