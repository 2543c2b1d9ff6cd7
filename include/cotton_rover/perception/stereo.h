#pragma once
/// @file stereo.h
/// 3-D position of a detected boll from a rectified stereo pair, measured locally for its box.
///
/// The boll's pixels: an ellipse inscribed in `patch_fraction` of the box, and of those (with
/// `mask: white`, BGR input) only the white, lint-coloured ones, so leaves in front of a partly
/// hidden boll and the soil behind it are left out.
///
/// `method: sgbm` (default): semi-global matching (cv::StereoSGBM) of the box's strip of rows
/// only (the box plus the disparity range to its left, ~2-3 ms per box), then the densest 2-px
/// window of the boll pixels' disparities (their mode, robust to the pixels occluded in one
/// view), its mean the disparity.  `score` is the share of boll pixels in that window.
/// `method: zncc`: zero-mean normalised cross-correlation of the boll pixels (grown by
/// `mask_dilation` so the outline counts) along the same rows, parabola sub-pixel peak; `score`
/// is the peak's ZNCC.  Both reject a boll whose pixels are not white in the right image at the
/// found disparity (hidden there by a leaf: parallax of the 12 cm baseline).
///
/// Depth of the matched surface z = f B / d; the box centre is back-projected to that depth and
/// moved `boll_radius` further along its ray to the boll's centroid.  The covariance follows
/// from `disparity_std` and `centre_std` through the projection.
///
/// Frames: the left optical frame (x right, y down, z along the optical axis) is the reference;
/// the right camera sits at +baseline along x.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "cotton_rover/common/params.h"

namespace cotton_rover {
namespace perception {

/// Rectified stereo intrinsics (both views share fx, fy, cx, cy).
struct StereoCamera {
  double fx = 0.0, fy = 0.0;  ///< [px]
  double cx = 0.0, cy = 0.0;  ///< [px]
  double baseline = 0.0;      ///< [m] right camera at +baseline along the left optical x
  int width = 0, height = 0;  ///< [px]

  /// Finite, positive focal lengths, baseline and size.
  bool valid() const;

  /// From sensor_msgs/CameraInfo arrays: K (3x3 row-major) of the left camera, P (3x4 row-major)
  /// of the right camera; baseline = -P[3] / P[0] (ROS: P[3] = -fx' B).  Pass `K.data()`,
  /// `P.data()` of the messages.  Invalid (valid() false) when the numbers make no sense.
  static StereoCamera fromCameraInfo(const double* left_K, const double* right_P, int width,
                                     int height);
};

/// Depth f B / d [m]; NaN for d <= 0 or any non-finite input.
double depthFromDisparity(double fx, double baseline, double disparity);

/// Stereo matcher settings (group "stereo" of config/boll_detector.yaml).
struct StereoParams {
  std::string method = "sgbm";      ///< sgbm | zncc
  double min_disparity = 30.0;      ///< [px] (fx 700, B 0.12 m: 2.8 m)
  double max_disparity = 190.0;     ///< [px] (0.44 m)
  double patch_fraction = 1.0;      ///< boll-pixel ellipse / box size
  std::string mask = "white";       ///< ellipse | white (ellipse pixels of lint colour only)
  double min_whiteness = 0.7;       ///< white pixel: min(B, G, R) / max(B, G, R) at least this
  double min_brightness = 0.5;      ///< white pixel: grey at least this x the patch's brightest
  double min_mask_fraction = 0.25;  ///< fewer white pixels than this share: whole ellipse
  double min_right_white = 0.7;     ///< share of boll pixels white in the right image at d
  int min_patch_size = 8;           ///< [px] smaller boxes are rejected
  int max_box_size = 300;           ///< [px] larger boxes are rejected (bounds the time per box)
  int block_size = 3;               ///< [px] SGBM matching block (odd)
  double min_support = 0.3;         ///< SGBM: share of boll pixels agreeing on the disparity
  double uniqueness_ratio = 0.1;    ///< second-best cost must exceed (1 + r) x the best's
  int mask_dilation = 3;            ///< [px] ZNCC: white region grown by this (keeps the outline)
  double min_texture = 3.0;         ///< [grey levels] std of the ellipse (and of ZNCC's pixels)
  double min_score = 0.7;           ///< ZNCC at the peak
  double disparity_std = 0.25;      ///< [px] for the covariance
  double centre_std = 1.5;          ///< [px] box-centre uncertainty, for the covariance
  double boll_radius = 0.0217;      ///< [m] matched lint surface to centroid along the ray

  template <class V>
  void visit(V& v) {
    v.text("method", method, {"sgbm", "zncc"},
           "semi-global matching of the box's rows (robust to partial occlusion) or ZNCC "
           "template matching");
    v.number("min_disparity", min_disparity, 1.0, 1000.0, "px",
             "smallest disparity searched (farthest boll: f B / d)");
    v.number("max_disparity", max_disparity, 2.0, 2000.0, "px",
             "largest disparity searched (nearest boll)");
    v.number("patch_fraction", patch_fraction, 0.2, 2.0, "1",
             "boll pixels lie in the ellipse inscribed in this fraction of the box");
    v.text("mask", mask, {"ellipse", "white"},
           "use every ellipse pixel, or only the white (lint-coloured) ones");
    v.number("min_whiteness", min_whiteness, 0.0, 1.0, "1",
             "white pixel: smallest min(B, G, R) / max(B, G, R) (leaves ~0.4, soil ~0.55, lint ~0.95)");
    v.number("min_brightness", min_brightness, 0.0, 1.0, "1",
             "white pixel: grey level at least this fraction of the patch's brightest (95th percentile)");
    v.number("min_mask_fraction", min_mask_fraction, 0.0, 1.0, "1",
             "with fewer white pixels than this share of the ellipse, the whole ellipse is used");
    v.number("min_right_white", min_right_white, 0.0, 1.0, "1",
             "share of the white boll pixels that must be white in the right image at the found "
             "disparity (else the boll is hidden there); 0 = no check");
    v.integer("min_patch_size", min_patch_size, 3, 512, "px",
              "boxes whose patch is narrower or lower than this are not located");
    v.integer("max_box_size", max_box_size, 8, 4096, "px",
              "boxes wider or higher than this are not located (no boll is; bounds the time per box)");
    v.integer("block_size", block_size, 1, 11, "px", "sgbm: matching block size (odd)");
    v.number("min_support", min_support, 0.0, 1.0, "1",
             "sgbm: share of the boll pixels whose disparity lies in the winning 2-px window");
    v.number("uniqueness_ratio", uniqueness_ratio, 0.0, 10.0, "1",
             "the best match's cost times (1 + ratio) must stay below the next best's (ambiguous "
             "matches are rejected; sgbm: per pixel, zncc: cost 1 - ZNCC, per box)");
    v.integer("mask_dilation", mask_dilation, 0, 50, "px",
              "zncc: the white region is grown by this many pixels, so the boll's outline is matched too");
    v.number("min_texture", min_texture, 0.0, 100.0, "grey levels",
             "smallest grey-level std of the box's ellipse (and of zncc's matched pixels); flat "
             "patches do not match");
    v.number("min_score", min_score, -1.0, 1.0, "1", "zncc: smallest ZNCC at the matching peak");
    v.number("disparity_std", disparity_std, 0.01, 10.0, "px",
             "disparity uncertainty used for the covariance");
    v.number("centre_std", centre_std, 0.0, 50.0, "px",
             "box-centre uncertainty used for the covariance");
    v.number("boll_radius", boll_radius, 0.0, 0.2, "m",
             "moved along the ray from the matched lint surface to the boll centroid (a dome seen "
             "from above: ~2/3 of the radius, 0.0217 for a 65 mm boll; calibrate on the rover)");
  }
  /// Range checks plus min_disparity < max_disparity and an odd block size.
  std::vector<std::string> validate() const;
};

/// Result of locating one box.
struct StereoPoint {
  bool valid = false;
  double disparity = 0.0;   ///< [px] sub-pixel
  double score = 0.0;       ///< sgbm: share of boll pixels agreeing; zncc: ZNCC at the peak
  double mask_fraction = 0.0;  ///< share of the ellipse pixels that are lint-white and used; 0 = too few (all matched)
  double depth = 0.0;       ///< [m] of the matched surface, f B / d
  Eigen::Vector3d point = Eigen::Vector3d::Zero();         ///< centroid, left optical frame [m]
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();    ///< [m^2]
  std::string reason;       ///< why not valid ("" when valid)
};

/// Locates boxes in a stereo pair.  Stateless apart from its parameters.
class StereoLocator {
 public:
  explicit StereoLocator(const StereoParams& params = StereoParams());

  /// `left`, `right`: same size, CV_8UC1 or CV_8UC3 (BGR), rectified.  `box` in left pixels.
  /// Never throws; invalid input gives valid = false with a reason.
  StereoPoint locate(const cv::Mat& left, const cv::Mat& right, const cv::Rect2d& box,
                     const StereoCamera& cam) const;

  /// Only the disparity [px] of `box` (NaN when it cannot be measured; `reason` says why).
  double disparity(const cv::Mat& left, const cv::Mat& right, const cv::Rect2d& box,
                   double* score = nullptr, std::string* reason = nullptr,
                   double* mask_fraction = nullptr) const;

  /// Centroid and covariance from a box centre and a disparity (no image access).
  StereoPoint fromDisparity(double u, double v, double disparity, const StereoCamera& cam) const;

  const StereoParams& params() const { return params_; }

 private:
  StereoParams params_;
  bool params_ok_ = true;  // validate() was empty at construction
};

}  // namespace perception
}  // namespace cotton_rover
