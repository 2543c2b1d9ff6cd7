#pragma once
/// @file fisheye_view.h
/// A simulated fisheye view of the crop rows (issue 16: "fisheye camera for heading"): the
/// camera of common::FisheyeModel on the front body looking along the row, rendered by ray
/// casting against the field's plants (sim::Field: each plant's canopy a disc of
/// field/canopy_radius x a per-plant factor at the plant's height, some plants missing) and the
/// soil (textured, with weeds and the canopies' sun shadows), plus pixel noise.  The rover is
/// taken level (its roll and pitch are ignored).  Deterministic: the same seed and the same
/// sequence of poses give the same images.  Used by the lock-step navigation evaluation
/// (eval/navigation_run.h) to feed the row heading estimator (perception/row_heading.h).

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "cotton_rover/common/articulated_kinematics.h"
#include "cotton_rover/common/fisheye_model.h"
#include "cotton_rover/common/params.h"
#include "cotton_rover/sim/field.h"

namespace cotton_rover {
namespace sim {

/// The scene's imperfections and the frame rate (config/fisheye.yaml, sim/...).
struct FisheyeViewParams {
  double rate = 5.0;                    ///< frame rate [Hz]
  double missing_plant_probability = 0.1;  ///< a plant absent from the view (gaps) [1]
  double canopy_scale_min = 0.6;        ///< canopy radius = field/canopy_radius x U(min, max) [1]
  double canopy_scale_max = 1.1;        ///< [1]
  double weed_density = 0.04;           ///< fraction of 10 cm soil cells holding a weed [1]
  double boll_fraction = 0.05;          ///< fraction of canopy cells showing a white boll [1]
  bool shadows = true;                  ///< canopy shadows on the soil
  double sun_azimuth = 2.4;             ///< ENU azimuth of the sun [rad]
  double sun_elevation = 0.8;           ///< [rad]
  double noise = 6.0;                   ///< pixel noise std [grey levels]

  template <class V>
  void visit(V& v) {
    v.number("rate", rate, 0.1, 60.0, "Hz", "frame rate");
    v.number("missing_plant_probability", missing_plant_probability, 0.0, 1.0, "", "plant missing");
    v.number("canopy_scale_min", canopy_scale_min, 0.05, 3.0, "", "smallest canopy factor");
    v.number("canopy_scale_max", canopy_scale_max, 0.05, 3.0, "", "largest canopy factor");
    v.number("weed_density", weed_density, 0.0, 1.0, "", "soil cells with a weed");
    v.number("boll_fraction", boll_fraction, 0.0, 1.0, "", "canopy cells showing a boll");
    v.flag("shadows", shadows, "canopy shadows on the soil");
    v.number("sun_azimuth", sun_azimuth, -7.0, 7.0, "rad", "ENU azimuth of the sun");
    v.number("sun_elevation", sun_elevation, 0.05, 1.5708, "rad", "sun elevation");
    v.number("noise", noise, 0.0, 50.0, "grey levels", "pixel noise std");
  }
  std::vector<std::string> validate() const;
  /// The checks across keys (validate() = the ranges + these).
  std::vector<std::string> consistency() const;
};

/// Renders the fisheye view of a field.
class FisheyeView {
 public:
  /// Throws std::invalid_argument on bad parameters.
  FisheyeView(const Field& field, const common::FisheyeCameraParams& camera, const FisheyeViewParams& params,
              uint64_t seed);

  /// BGR image (camera width x height) seen from base_link at `base_in_map` (front body pose).
  cv::Mat render(const common::Pose2D& base_in_map);

  const common::FisheyeModel& model() const { return model_; }
  const FisheyeViewParams& params() const { return params_; }

 private:
  struct Canopy {
    double along = 0.0;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    double height = 1.0, radius = 0.3;
  };
  /// True when the ray origin + t dir hits a canopy; `hit` gets the point.
  bool hitCanopy(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, Eigen::Vector3d& hit) const;
  /// True when the horizontal point (x, y) at height z is inside a canopy of a row near it.
  bool insideCanopy(double x, double y, double z) const;

  const Field& field_;
  common::FisheyeModel model_;
  FisheyeViewParams params_;
  uint64_t seed_;
  uint64_t frame_ = 0;
  std::vector<Eigen::Vector3d> rays_;   ///< per pixel, base_link; zero = outside the circle
  std::vector<std::vector<Canopy>> rows_;  ///< present canopies per row, by along
  double mean_height_ = 1.0, max_radius_ = 0.4;
};

}  // namespace sim
}  // namespace cotton_rover
