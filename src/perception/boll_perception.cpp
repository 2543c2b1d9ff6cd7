// Detector + stereo + tracker (see boll_perception.h).
#include "cotton_rover/perception/boll_perception.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace cotton_rover {
namespace perception {

namespace {
bool finiteIsometry(const Eigen::Isometry3d& t) { return t.matrix().allFinite(); }

FrameResult rejected(double stamp, const std::string& why) {
  FrameResult r;
  r.stamp = stamp;
  r.ok = false;
  r.error = why;
  return r;
}

/// The checks a struct's validate() adds beyond its range checks.
template <class P>
std::vector<std::string> extraChecks(const P& p, const std::string& prefix) {
  const auto all = p.validate();
  const size_t ranges = common::validateParams(p).size();
  std::vector<std::string> out;
  for (size_t i = ranges; i < all.size(); ++i) out.push_back(prefix + all[i]);
  return out;
}
}  // namespace

std::vector<std::string> BollPerceptionParams::validate() const {
  std::vector<std::string> errors = common::validateParams(*this);
  for (const auto& e : extraChecks(detector, "detector/")) errors.push_back(e);
  for (const auto& e : extraChecks(stereo, "stereo/")) errors.push_back(e);
  for (const auto& e : extraChecks(motion, "motion/")) errors.push_back(e);
  return errors;
}

BollPerception::BollPerception(const BollPerceptionParams& params)
    : BollPerception(params, std::make_shared<Detector>(params.detector)) {}

BollPerception::BollPerception(const BollPerceptionParams& params, std::shared_ptr<Detector> detector)
    : params_(params), detector_(std::move(detector)), stereo_(params.stereo), motion_(params.motion), tracker_(params.tracker) {
  const auto errors = params.validate();
  if (!errors.empty())
    throw std::runtime_error("BollPerception: bad parameters: " + common::joinErrors(errors));
}

FrameResult BollPerception::process(double stamp, const cv::Mat& left, const cv::Mat& right,
                                    const StereoCamera& cam,
                                    const Eigen::Isometry3d& odom_from_left_optical,
                                    const Eigen::Isometry3d& target_from_left_optical) {
  if (!detector_) return rejected(stamp, "no detector loaded");
  if (!std::isfinite(stamp) || stamp < last_stamp_) return rejected(stamp, "stamp out of order");
  if (left.empty()) return rejected(stamp, "empty left image");
  const std::vector<Detection> detections = detector_->detect(left);
  return processDetections(stamp, detections, left, right, cam, odom_from_left_optical,
                           target_from_left_optical);
}

FrameResult BollPerception::processDetections(double stamp, const std::vector<Detection>& detections,
                                              const cv::Mat& left, const cv::Mat& right,
                                              const StereoCamera& cam,
                                              const Eigen::Isometry3d& odom_from_left_optical,
                                              const Eigen::Isometry3d& target_from_left_optical) {
  if (!std::isfinite(stamp) || stamp < last_stamp_) return rejected(stamp, "stamp out of order");
  if (left.empty() || right.empty()) return rejected(stamp, "empty image");
  if (left.size() != right.size() || left.type() != right.type())
    return rejected(stamp, "left and right images differ in size or type");
  if (!cam.valid()) return rejected(stamp, "invalid camera info");
  if (left.cols != cam.width || left.rows != cam.height)
    return rejected(stamp, "image size does not match the camera info");
  if (!finiteIsometry(odom_from_left_optical) || !finiteIsometry(target_from_left_optical))
    return rejected(stamp, "non-finite transform");
  last_stamp_ = stamp;

  FrameResult out;
  out.stamp = stamp;
  out.ok = true;
  out.image_size = left.size();
  const Eigen::Matrix3d R_target = target_from_left_optical.linear();
  const Eigen::Matrix3d R_odom = odom_from_left_optical.linear();
  std::vector<Observation> observations;
  std::vector<size_t> observed;  // index into out.bolls per observation
  auto place = [&](BollResult& b, const Eigen::Vector3d& optical, const Eigen::Matrix3d& cov_odom) {
    b.position_optical = optical;
    b.position_target = target_from_left_optical * optical;
    b.position_odom = odom_from_left_optical * optical;
    b.covariance_target = R_target * R_odom.transpose() * cov_odom * R_odom * R_target.transpose();
    if (!b.position_target.allFinite() || !b.position_odom.allFinite() || !b.covariance_target.allFinite()) {
      b.stereo_valid = false;
      b.stereo_reason = "non-finite position";
      return;
    }
    Observation o;
    o.position = b.position_odom;
    o.covariance = cov_odom;
    o.confidence = b.confidence;
    observations.push_back(o);
    observed.push_back(static_cast<size_t>(&b - out.bolls.data()));
  };
  out.bolls.reserve(detections.size());
  std::vector<size_t> unplaced;  // boxes stereo failed on, for the motion triangulation
  std::vector<MotionBox> boxes;
  for (const Detection& d : detections) {
    BollResult b;
    b.box = d.box;
    b.confidence = d.confidence;
    b.class_id = d.class_id;
    const StereoPoint p = stereo_.locate(left, right, d.box, cam);
    b.stereo_valid = p.valid;
    b.disparity = p.disparity;
    b.stereo_score = p.score;
    b.stereo_reason = p.reason;
    out.bolls.push_back(b);
    if (p.valid) {
      place(out.bolls.back(), p.point, R_odom * p.covariance * R_odom.transpose());
    } else if (p.mask_fraction > 0.0) {  // lint in the left view: a boll the right view cannot confirm
      unplaced.push_back(out.bolls.size() - 1);
      MotionBox m;
      m.centre = Eigen::Vector2d(d.box.x + 0.5 * d.box.width, d.box.y + 0.5 * d.box.height);
      m.width = d.box.width;
      m.height = d.box.height;
      boxes.push_back(m);
    }
  }
  const std::vector<MotionFix> fixes = motion_.update(stamp, boxes, cam, odom_from_left_optical);
  for (size_t k = 0; k < unplaced.size() && k < fixes.size(); ++k) {
    if (!fixes[k].valid) continue;
    BollResult& b = out.bolls[unplaced[k]];
    b.stereo_valid = true;
    b.triangulated = true;
    place(b, odom_from_left_optical.inverse() * fixes[k].point, fixes[k].covariance);
  }
  const std::vector<uint32_t> ids = tracker_.update(stamp, observations);
  if (ids.size() == observations.size()) {
    for (size_t k = 0; k < ids.size(); ++k) {
      out.bolls[observed[k]].track_id = ids[k];
      out.bolls[observed[k]].times_seen = tracker_.lastTimesSeen()[k];
    }
  }
  return out;
}

cv::Mat drawDetections(const cv::Mat& left, const FrameResult& result, int highlight_index) {
  if (left.empty()) return cv::Mat();
  cv::Mat img;
  if (left.channels() == 1) cv::cvtColor(left, img, cv::COLOR_GRAY2BGR);
  else if (left.channels() == 4) cv::cvtColor(left, img, cv::COLOR_BGRA2BGR);
  else img = left.clone();
  const cv::Scalar pink(203, 102, 255), blue(255, 64, 0), grey(160, 160, 160);
  for (size_t i = 0; i < result.bolls.size(); ++i) {
    const BollResult& b = result.bolls[i];
    const bool hi = static_cast<int>(i) == highlight_index;
    const cv::Scalar colour = hi ? blue : (b.stereo_valid ? pink : grey);
    auto px = [](double x) { return static_cast<int>(std::lround(x)); };
    const cv::Rect box(cv::Point(px(b.box.x), px(b.box.y)),
                       cv::Point(px(b.box.x + b.box.width), px(b.box.y + b.box.height)));
    cv::rectangle(img, box, colour, hi ? 4 : 2);
    char text[64];
    if (b.stereo_valid && b.track_id)
      std::snprintf(text, sizeof(text), "#%u %.2fm", b.track_id, b.position_optical.z());
    else if (b.stereo_valid)
      std::snprintf(text, sizeof(text), "%.2fm", b.position_optical.z());
    else
      std::snprintf(text, sizeof(text), "%.2f no 3D", b.confidence);
    const int y = box.y > 18 ? box.y - 5 : box.y + box.height + 15;
    cv::putText(img, text, cv::Point(box.x, y), cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, hi ? 2 : 1,
                cv::LINE_AA);
  }
  return img;
}

int nearestIndex(const FrameResult& result, const Eigen::Vector3d& point) {
  if (!point.allFinite()) return -1;
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < result.bolls.size(); ++i) {
    const BollResult& b = result.bolls[i];
    if (!b.stereo_valid) continue;
    const double d = (b.position_target - point).norm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace perception
}  // namespace cotton_rover
