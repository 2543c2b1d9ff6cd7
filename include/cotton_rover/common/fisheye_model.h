#pragma once
/// @file fisheye_model.h
/// The equidistant fisheye model (r = f theta, Kannala-Brandt with k1..k4 = 0) of a camera on the
/// rover's front body, shared by the simulator's fisheye view (sim/fisheye_view.h) and the row
/// heading estimator (perception/row_heading.h).  Frames: base_link x forward, y left, z up; the
/// camera's optical frame x right, y down, z along the optical axis, which points forward and
/// `pitch` below the horizontal.  Eigen only.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "cotton_rover/common/params.h"

namespace cotton_rover {
namespace common {

/// Intrinsics and mount of the fisheye camera (config/fisheye.yaml, camera/...).
struct FisheyeCameraParams {
  int width = 256;             ///< [px]
  int height = 192;            ///< [px]
  double focal = 60.0;         ///< equidistant focal length: image radius per ray angle [px/rad]
  double cx = 128.0;           ///< principal point [px]
  double cy = 96.0;            ///< [px]
  double max_angle = 1.65;     ///< half field of view: rays beyond it are outside the image circle [rad]
  std::vector<double> position{0.9, 0.0, 2.2};  ///< optical centre in base_link [m]
  double pitch = 0.6;          ///< optical axis below the horizontal [rad]

  template <class V>
  void visit(V& v) {
    v.integer("width", width, 16, 4096, "px", "image width");
    v.integer("height", height, 16, 4096, "px", "image height");
    v.number("focal", focal, 1.0, 5000.0, "px/rad", "equidistant focal length");
    v.number("cx", cx, 0.0, 4096.0, "px", "principal point x");
    v.number("cy", cy, 0.0, 4096.0, "px", "principal point y");
    v.number("max_angle", max_angle, 0.1, 1.75, "rad", "half field of view");
    v.numbers("position", position, 3, -10.0, 10.0, "m", "optical centre in base_link");
    v.number("pitch", pitch, -1.5, 1.5, "rad", "optical axis below the horizontal");
  }
  std::vector<std::string> validate() const { return validateParams(*this); }
};

/// Projection and back-projection of the equidistant model.
class FisheyeModel {
 public:
  explicit FisheyeModel(const FisheyeCameraParams& params);

  /// Ray through pixel (u, v) in base_link (unit vector); false outside the image circle.
  bool pixelToRay(double u, double v, Eigen::Vector3d& ray_base) const;
  /// Pixel of a direction given in base_link; false when outside the field of view.
  bool rayToPixel(const Eigen::Vector3d& ray_base, double& u, double& v) const;
  /// Pixel of a point given in base_link; false when outside the field of view.
  bool pointToPixel(const Eigen::Vector3d& point_base, double& u, double& v) const;

  const Eigen::Vector3d& centre() const { return centre_; }
  const FisheyeCameraParams& params() const { return params_; }

 private:
  FisheyeCameraParams params_;
  Eigen::Matrix3d base_R_cam_;
  Eigen::Vector3d centre_;
};

}  // namespace common
}  // namespace cotton_rover
