# Fisheye row heading (issue 16, the paper's "fisheye camera for heading"): a fisheye camera on
# the front body looking along the row; its image reprojected onto a horizontal plane, the
# vegetation segmented (ExG + Otsu) and the rows' direction relative to the rover found; with
# the taught path's row heading this is a yaw measurement the global filter fuses (heading0 in
# config/localization.yaml).  Read by scripts/evaluate navigation --fisheye (the simulator
# renders the view; eval::FisheyeOptions in include/cotton_rover/eval/navigation_run.h).
# Every key: value  # description [unit] default <default>, range [lo, hi].  Units SI, angles rad.
camera:                          # equidistant fisheye (r = f theta) on the front body (common/fisheye_model.h)
  width: 256  # image width (small: CPU) [px] default 256, range [16, 4096]
  height: 192  # image height [px] default 192, range [16, 4096]
  focal: 60  # equidistant focal length, image radius per ray angle (estimate) [px/rad] default 60, range [1, 5000]
  cx: 128  # principal point x [px] default 128, range [0, 4096]
  cy: 96  # principal point y [px] default 96, range [0, 4096]
  max_angle: 1.65  # half field of view, ~190 deg lens (estimate) [rad] default 1.65, range [0.1, 1.75]
  position: [0.9, 0, 2.2]  # optical centre in base_link: ahead of the front axle, above the canopy (estimate) [m] default [0.9, 0, 2.2]
  pitch: 0.6  # optical axis below the horizontal (estimate) [rad] default 0.6, range [-1.5, 1.5]
view:                            # the simulator's fisheye image (sim/fisheye_view.h)
  rate: 5  # frame rate [Hz] default 5, range [0.1, 60]
  missing_plant_probability: 0.1  # a plant absent from the row (gaps) (estimate) [1] default 0.1, range [0, 1]
  canopy_scale_min: 0.6  # canopy radius = field/canopy_radius x U(min, max) (estimate) [1] default 0.6, range [0.05, 3]
  canopy_scale_max: 1.1  # [1] default 1.1, range [0.05, 3]
  weed_density: 0.04  # fraction of 10 cm soil cells holding a weed (estimate) [1] default 0.04, range [0, 1]
  boll_fraction: 0.05  # fraction of 3 cm canopy cells showing a white boll (estimate) [1] default 0.05, range [0, 1]
  shadows: true  # canopy shadows on the soil [bool] default true
  sun_azimuth: 2.4  # ENU azimuth of the sun (as the stereo camera's) [rad] default 2.4, range [-7, 7]
  sun_elevation: 0.8  # sun elevation [rad] default 0.8, range [0.05, 1.5708]
  noise: 6  # pixel noise std (estimate) [grey levels] default 6, range [0, 50]
row_heading:                     # the estimator (perception/row_heading.h)
  plane_height: 1.0  # height of the reprojection plane, the canopy top; directions do not depend on it [m] default 1, range [-1, 3]
  ahead_min: 1.2  # top-down grid: nearest distance ahead of base_link [m] default 1.2, range [0, 20]
  ahead_max: 5.0  # farthest [m] default 5, range [0.1, 30]
  half_width: 1.5  # grid half width: the rover's row and both neighbours [m] default 1.5, range [0.1, 10]
  cell: 0.03  # grid cell [m] default 0.03, range [0.005, 0.5]
  max_angle: 0.4  # search range of the row direction relative to the rover [rad] default 0.4, range [0.01, 1.5]
  angle_step: 0.005  # search step (refined by a parabola) [rad] default 0.005, range [0.001, 0.1]
  bin: 0.05  # lateral histogram bin [m] default 0.05, range [0.005, 0.5]
  band_half_width: 0.25  # half width of a row band for the line fit [m] default 0.25, range [0.02, 1]
  min_exg: 0.06  # lowest excess green counted as vegetation, whatever Otsu says [1] default 0.06, range [-1, 2]
  min_vegetation: 0.05  # fewer vegetation cells (fraction of the grid) = no estimate [1] default 0.05, range [0, 1]
  max_vegetation: 0.8  # more = no estimate (no rows to see) [1] default 0.8, range [0, 1]
  min_contrast: 1.4  # sharpest / mean projection score below this = no row structure [1] default 1.4, range [1, 100]
  min_far_ratio: 0.6  # vegetation fraction of the grid's far half / its near half below this = the rows end (or a wide gap) in view: no estimate [1] default 0.6, range [0, 10]
  min_std: 0.02  # floor on the reported std; a frame's error is ~10-20 mrad, correlated over the frames that see the same plants [rad] default 0.02, range [0.0001, 1]
  std_scale: 3.0  # reported std = scale x the line fits' standard error (pixels are correlated) [1] default 3, range [0.1, 100]
max_distance: 0.5  # the filter's pose must be this close to a row segment of the path to fuse [m] default 0.5, range [0.01, 10]
end_margin: 0.0  # no fusion this close to a row segment's ends [m] default 0, range [0, 100]
