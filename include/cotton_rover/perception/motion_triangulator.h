#pragma once
/// @file motion_triangulator.h
/// Boll positions from the left camera's own motion, for the boxes the stereo pair cannot place
/// (the boll hidden behind a leaf in the right view, or no consistent disparity: a low boll seen
/// through the canopy often is, frame after frame).  Each such box is a ray in odom, from the
/// left camera's centre through the box centre.  Bolls do not move, so the rays of one boll taken
/// from different places along the row meet at the boll.  A box's ray joins the ray set whose
/// least-squares point it passes closest to (every ray of the set within `gate` of the new point),
/// or, while a set's rays still come from about one place, the set whose last ray it is within
/// `angle_gate` of; otherwise it starts a set.  Once a set has `min_rays` rays whose camera
/// centres span `min_baseline`, its least-squares point is the box's position, with a covariance
/// from the geometry (`pixel_std` at the boll's distance across the ray, over the baseline along
/// it).  Odometry gives the camera poses; time is passed in.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cotton_rover/common/params.h"
#include "cotton_rover/perception/stereo.h"

namespace cotton_rover {
namespace perception {

/// Settings (group "motion" of config/boll_detector.yaml).  A set places its boll once it has
/// min_rays views spanning min_baseline and its position along the views is within max_std.
struct MotionTriangulationParams {
  bool enabled = false;         ///< place the boxes stereo fails on from the camera's motion
  double min_baseline = 0.08;   ///< [m] camera travel a set's rays must span before it places a boll
  int min_rays = 3;             ///< rays a set needs before it places a boll
  double gate = 0.015;          ///< [m] a ray joins a set when every ray passes this close to their point
  double angle_gate = 0.01;     ///< [rad] before a set spans 0.02 m: a ray this close to its last ray joins it
  double max_age = 2.0;         ///< [s] a set with no new ray for this long is dropped
  int max_rays = 30;            ///< a set keeps this many rays (the oldest go)
  double pixel_std = 1.0;       ///< [px] box-centre noise (at least; more if the views scatter more)
  double max_std = 0.02;        ///< [m] a point less certain than this along the views places nothing yet
  double min_depth = 0.3;       ///< [m] a point nearer than this to a camera centre is rejected
  double max_depth = 3.0;       ///< [m] a point farther than this from a camera centre is rejected
  double min_diameter = 0.03;   ///< [m] a point at which the box would be a smaller boll is rejected
  double max_diameter = 0.12;   ///< [m] a point at which the box would be a larger boll is rejected
  double max_aspect = 1.25;     ///< a box longer than this times its width (or wider) is not used: a partly hidden boll

  template <class V>
  void visit(V& v) {
    v.flag("enabled", enabled, "place the boxes stereo cannot (hidden in the right view, no consistent "
                               "disparity) by triangulating the left camera's views of them along the row");
    v.number("min_baseline", min_baseline, 0.01, 2.0, "m",
             "camera travel the views of a boll must span before they place it (depth error ~ "
             "distance^2 x pixel_std / (fx x baseline))");
    v.integer("min_rays", min_rays, 2, 100, "views", "views of a boll needed before they place it");
    v.number("gate", gate, 0.001, 0.2, "m",
             "a view joins a boll's views when every one of them passes this close to their common point");
    v.number("angle_gate", angle_gate, 0.0001, 0.2, "rad",
             "while a boll's views come from within 0.02 m: a view this close in direction to the last joins them");
    v.number("max_age", max_age, 0.1, 60.0, "s", "a boll's views with no new one for this long are dropped");
    v.integer("max_rays", max_rays, 2, 1000, "views", "views kept per boll (the oldest go)");
    v.number("pixel_std", pixel_std, 0.01, 50.0, "px",
             "box-centre noise for the covariance (at least: the views' scatter about their point, if larger)");
    v.number("max_std", max_std, 0.001, 1.0, "m",
             "views place a boll only once its position along them is this certain (distance^2 x noise / (fx x baseline))");
    v.number("min_depth", min_depth, 0.05, 10.0, "m", "a point nearer than this to a camera centre is rejected");
    v.number("max_depth", max_depth, 0.1, 50.0, "m", "a point farther than this from a camera centre is rejected");
    v.number("min_diameter", min_diameter, 0.0, 1.0, "m",
             "a point at which a view's box would be a boll smaller than this is rejected (box width x distance / fx)");
    v.number("max_diameter", max_diameter, 0.001, 2.0, "m",
             "a point at which a view's box would be a boll larger than this is rejected");
    v.number("max_aspect", max_aspect, 1.0, 10.0, "1",
             "a box more elongated than this (long side / short side) is not used: the box of a partly hidden "
             "boll follows its visible part, whose centre drifts as the rover moves");
  }
  std::vector<std::string> validate() const;
};

/// One box stereo failed on.
struct MotionBox {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< left image [px]
  double width = 0.0;                                ///< [px]; 0 = unknown (no size check)
  double height = 0.0;                               ///< [px]; 0 = unknown (no shape check)
};

/// What the triangulator made of one box.
struct MotionFix {
  bool valid = false;                                       ///< a position (else: not yet, or never)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();          ///< odom [m]
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity(); ///< odom [m^2]
  double baseline = 0.0;                                    ///< camera travel its views span [m]
  int rays = 0;                                             ///< views of it so far
};

class MotionTriangulator {
 public:
  explicit MotionTriangulator(const MotionTriangulationParams& params);

  /// One frame: `boxes` = the left-image boxes stereo failed on, `cam` the left camera,
  /// `odom_from_left` its optical frame in odom at the frame's stamp.  Returns one MotionFix per
  /// box (same order).  Stamps going backwards return nothing valid and change nothing.
  std::vector<MotionFix> update(double stamp, const std::vector<MotionBox>& boxes, const StereoCamera& cam,
                                const Eigen::Isometry3d& odom_from_left);

  size_t sets() const { return sets_.size(); }
  void reset() { sets_.clear(); }

 private:
  struct Ray {
    Eigen::Vector3d origin, direction;  ///< odom; direction unit
    double angular_size = 0.0;          ///< box width / fx [rad]; 0 = unknown
  };
  struct RaySet {
    std::vector<Ray> rays;
    double last = 0.0;  ///< stamp of its newest ray
  };
  /// Least-squares point of `rays` (+ `extra` when given); false when ill-conditioned.
  static bool solve(const std::vector<Ray>& rays, const Ray* extra, Eigen::Vector3d& point);
  static double span(const std::vector<Ray>& rays, const Ray* extra);
  /// Largest distance of `point` from the rays, or infinity when it lies outside the depth or the
  /// diameter limits.
  double residual(const std::vector<Ray>& rays, const Ray* extra, const Eigen::Vector3d& point) const;
  MotionFix fix(const RaySet& s, double fx) const;

  MotionTriangulationParams params_;
  std::vector<RaySet> sets_;
  double last_stamp_ = -1e300;
};

}  // namespace perception
}  // namespace cotton_rover
