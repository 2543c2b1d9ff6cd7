#pragma once
/// @file row_heading.h
/// The crop rows' direction relative to the rover from one fisheye image (issue 16, the paper's
/// "fisheye camera for heading").  The image is reprojected through the equidistant model
/// (common::FisheyeModel; height and pitch of the camera known) onto a horizontal plane ahead of
/// the rover (a top-down grid), vegetation is segmented by the excess-green index
/// (ExG = 2g - r - b on chromaticities, Otsu threshold, with a floor), and the dominant row
/// direction is the angle whose lateral projection of the vegetation cells is sharpest (a
/// Radon-style search, refined by a parabola); least-squares line fits through the row bands
/// give its uncertainty.  A horizontal plane at any height keeps line directions (central
/// projection from the point under the camera), so the canopy height need not be exact.
/// ROS-free (OpenCV, Eigen).

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "cotton_rover/common/fisheye_model.h"
#include "cotton_rover/common/params.h"

namespace cotton_rover {
namespace perception {

/// Estimator settings (config/fisheye.yaml, row_heading/...).
struct RowHeadingParams {
  double plane_height = 1.0;   ///< height of the reprojection plane (canopy top) [m]
  double ahead_min = 1.2;      ///< grid: nearest distance ahead of base_link [m]
  double ahead_max = 5.0;      ///< grid: farthest [m]
  double half_width = 1.5;     ///< grid: half width [m]
  double cell = 0.03;          ///< grid cell [m]
  double max_angle = 0.4;      ///< search range of the relative direction [rad]
  double angle_step = 0.005;   ///< search step [rad]
  double bin = 0.05;           ///< lateral histogram bin [m]
  double band_half_width = 0.25;   ///< half width of a row band for the line fit [m]
  double min_exg = 0.06;       ///< lowest ExG counted as vegetation, whatever Otsu says [1]
  double min_vegetation = 0.05;    ///< fewer vegetation cells (fraction of the grid) = no estimate [1]
  double max_vegetation = 0.8;     ///< more = no estimate (a green carpet: no rows) [1]
  double min_contrast = 1.4;   ///< sharpest / mean projection score below this = no rows [1]
  /// Vegetation fraction of the grid's far half / that of its near half below this = the rows
  /// end (or a wide gap) in view: no estimate [1]
  double min_far_ratio = 0.6;
  double min_std = 0.02;       ///< floor on the reported std [rad]
  double std_scale = 3.0;      ///< reported std = scale x the line fits' standard error [1]

  template <class V>
  void visit(V& v) {
    v.number("plane_height", plane_height, -1.0, 3.0, "m", "reprojection plane height");
    v.number("ahead_min", ahead_min, 0.0, 20.0, "m", "grid: nearest distance ahead");
    v.number("ahead_max", ahead_max, 0.1, 30.0, "m", "grid: farthest distance ahead");
    v.number("half_width", half_width, 0.1, 10.0, "m", "grid half width");
    v.number("cell", cell, 0.005, 0.5, "m", "grid cell");
    v.number("max_angle", max_angle, 0.01, 1.5, "rad", "search range");
    v.number("angle_step", angle_step, 0.001, 0.1, "rad", "search step");
    v.number("bin", bin, 0.005, 0.5, "m", "lateral histogram bin");
    v.number("band_half_width", band_half_width, 0.02, 1.0, "m", "row band half width");
    v.number("min_exg", min_exg, -1.0, 2.0, "", "lowest vegetation ExG");
    v.number("min_vegetation", min_vegetation, 0.0, 1.0, "", "fewest vegetation cells");
    v.number("max_vegetation", max_vegetation, 0.0, 1.0, "", "most vegetation cells");
    v.number("min_contrast", min_contrast, 1.0, 100.0, "", "lowest projection contrast");
    v.number("min_far_ratio", min_far_ratio, 0.0, 10.0, "", "lowest far / near vegetation ratio");
    v.number("min_std", min_std, 1e-4, 1.0, "rad", "std floor");
    v.number("std_scale", std_scale, 0.1, 100.0, "", "std scale on the fit error");
  }
  std::vector<std::string> validate() const;
  /// The checks across keys (validate() = the ranges + these).
  std::vector<std::string> consistency() const;
};

/// One estimate.
struct RowHeading {
  bool valid = false;           ///< false: no estimate (see `reason`)
  double relative_yaw = 0.0;    ///< row direction in base_link, CCW from x: row heading - rover yaw [rad], mod pi
  double variance = 0.0;        ///< [rad^2]
  double contrast = 0.0;        ///< sharpest / mean projection score [1]
  double vegetation = 0.0;      ///< vegetation fraction of the grid [1]
  double far_ratio = 0.0;       ///< vegetation fraction of the far half / the near half [1]
  int rows = 0;                 ///< row bands fitted
  std::string reason;           ///< why no estimate
};

/// The estimator (the reprojection maps are built once).
class RowHeadingEstimator {
 public:
  /// Throws std::invalid_argument on bad parameters.
  RowHeadingEstimator(const common::FisheyeCameraParams& camera, const RowHeadingParams& params);

  /// Estimate from a BGR image of the camera's size (anything else: no estimate).
  RowHeading estimate(const cv::Mat& bgr) const;

  /// The top-down grid of the last call's kind for an image (for figures): BGR, rows = ahead
  /// (far at the top), columns = left to right.
  cv::Mat topDown(const cv::Mat& bgr) const;

 private:
  common::FisheyeCameraParams camera_;
  RowHeadingParams params_;
  cv::Mat map_x_, map_y_;   ///< grid -> image pixel (CV_32F; -1 outside the view)
  cv::Mat valid_;           ///< CV_8U, 255 where the grid cell is seen
  int valid_count_ = 0;
  double reach_ = 0.0;      ///< lateral histogram span: -reach .. reach [m]
  int steps_ = 0;           ///< search angles: -steps .. steps times angle_step
  std::vector<std::vector<double>> seen_hist_;  ///< seen cells' lateral histogram per search angle
};

}  // namespace perception
}  // namespace cotton_rover
