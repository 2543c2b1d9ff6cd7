#pragma once
/// @file camera.h
/// Stereo camera renderer (ZED-like, rectified, facing straight down at the canopy): soil, leaves,
/// open (white) and closed (green) bolls drawn where they really are, so stereo disparity gives
/// their true depth; sun (with leaf shadows) or cloud lighting.  Usable offline: render any view
/// of a Field and get a box per visible boll for detector training.
///
/// Optical frames (REP-103 camera convention): x right, y down, z along the optical axis.  Facing
/// down with image top = forward: x_opt = -y_base, y_opt = -x_base, z_opt = -z_base.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "cotton_rover/common/params.h"
#include "cotton_rover/sim/field.h"

namespace cotton_rover {
namespace sim {

/// Stereo camera settings.
struct CameraParams {
  bool enabled = true;
  double rate = 10.0;        ///< [Hz]
  int width = 1280;          ///< [px] ZED HD720
  int height = 720;          ///< [px]
  double fx = 700.0, fy = 700.0;  ///< [px] ZED HD720 (estimate)
  double cx = 640.0, cy = 360.0;  ///< [px]
  double baseline = 0.12;    ///< [m] (ZED: 12 cm)
  std::vector<double> position{0.54, 0.0, 1.83};  ///< lens midpoint in base_link [m]
  std::string left_frame_id = "camera_left_optical_frame";
  std::string right_frame_id = "camera_right_optical_frame";
  std::string lighting = "sun";
  double sun_azimuth = 2.4;    ///< [rad] ENU direction to the sun
  double sun_elevation = 0.8;  ///< [rad]
  double exposure = 1.0;       ///< brightness gain
  double noise = 2.0;          ///< [grey levels] pixel noise std
  bool labels = false;         ///< compute a box per visible boll

  template <class V>
  void visit(V& v) {
    v.flag("enabled", enabled, "render the stereo pair");
    v.number("rate", rate, 0.1, 60.0, "Hz", "frame rate (paper: 10 Hz ROS rate tested)");
    v.integer("width", width, 16, 4416, "px", "image width (ZED HD720: 1280)");
    v.integer("height", height, 16, 2484, "px", "image height (ZED HD720: 720)");
    v.number("fx", fx, 10.0, 10000.0, "px", "focal length x (ZED HD720 ~700, estimate)");
    v.number("fy", fy, 10.0, 10000.0, "px", "focal length y");
    v.number("cx", cx, 0.0, 5000.0, "px", "principal point x");
    v.number("cy", cy, 0.0, 5000.0, "px", "principal point y");
    v.number("baseline", baseline, 0.01, 2.0, "m", "stereo baseline (ZED: 0.12)");
    v.numbers("position", position, 3, -5.0, 5.0, "m", "lens midpoint in base_link (paper: 1.83 m high)");
    v.text("left_frame_id", left_frame_id, {}, "left optical frame");
    v.text("right_frame_id", right_frame_id, {}, "right optical frame");
    v.text("lighting", lighting, {"sun", "cloud"}, "direct sun (shadows) or overcast");
    v.number("sun_azimuth", sun_azimuth, -7.0, 7.0, "rad", "ENU azimuth of the sun (estimate)");
    v.number("sun_elevation", sun_elevation, 0.05, 1.5708, "rad", "sun elevation (estimate)");
    v.number("exposure", exposure, 0.1, 3.0, "1", "brightness gain");
    v.number("noise", noise, 0.0, 50.0, "grey levels", "pixel noise std (estimate)");
    v.flag("labels", labels, "compute boxes of the visible bolls (costs time)");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// sensor_msgs/CameraInfo (rectified, plumb_bob with zero distortion).
struct CameraInfo {
  std::string frame_id;
  int width = 0, height = 0;
  std::string distortion_model = "plumb_bob";
  std::vector<double> D{0, 0, 0, 0, 0};
  std::array<double, 9> K{};
  std::array<double, 9> R{};
  std::array<double, 12> P{};
};

/// One boll in an image.
struct BollLabel {
  uint32_t boll_id = 0;
  BollState state = BollState::kOpen;
  cv::Rect2d box;              ///< full projected circle [px]
  cv::Rect visible_box;        ///< bounding box of its visible pixels [px]
  double visible_fraction = 0.0;
  double depth = 0.0;          ///< optical z [m]
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< projected centroid [px]
};

/// One rendered stereo pair.
struct StereoFrame {
  int64_t stamp_ns = 0;
  cv::Mat left, right;  ///< CV_8UC3, BGR
  CameraInfo left_info, right_info;
  std::vector<BollLabel> left_labels, right_labels;
};

/// Camera info of the left (`right` = false) or right camera.
CameraInfo makeCameraInfo(const CameraParams& p, bool right);

/// Pose of the left / right optical frame in base_link.
Eigen::Isometry3d opticalInBase(const CameraParams& p, bool right);

/// The renderer.  render*() are const and deterministic given the frame's stamp.
class StereoRenderer {
 public:
  StereoRenderer(const CameraParams& params, uint64_t seed);

  /// Render both views for base_link at `base_in_map`.
  StereoFrame render(const Field& field, const Eigen::Isometry3d& base_in_map, int64_t stamp_ns) const;

  /// Render one view from the optical frame `optical_in_map`; labels when `labels` != nullptr.
  /// An open boll's lint is drawn 2/3 of its radius from the centroid towards `eye` (map; default
  /// this view's optical centre): the top of a dome seen from there.  A stereo pair passes the
  /// left camera's centre for both views, so both draw the same 3-D lint surface and the
  /// disparity is that surface's, on the left ray through the centroid.
  void renderView(const Field& field, const Eigen::Isometry3d& optical_in_map, uint64_t noise_key,
                  cv::Mat& image, std::vector<BollLabel>* labels,
                  const Eigen::Vector3d* eye = nullptr) const;

  const CameraParams& params() const { return params_; }

 private:
  CameraParams params_;
  cv::Mat soil_;            // periodic soil texture tile
  double soil_res_ = 0.004;  // [m/px]
  double soil_period_ = 2.048;  // [m] period of the soil texture
  cv::Mat noise_pos_, noise_neg_;
  uint64_t seed_;
};

}  // namespace sim
}  // namespace cotton_rover
