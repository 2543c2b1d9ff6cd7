#pragma once
// Messages <-> perception core structs (boll_detector, harvest).
#include <geometry_msgs/TransformStamped.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "cotton_rover/BollDetectionArray.h"
#include "cotton_rover/perception/boll_perception.h"

namespace cotton_rover {
namespace nodes {

/// Rectified stereo intrinsics from the two camera_info messages (baseline = -P[3] / P[0] of the
/// right camera).  False with a reason when they are not a usable rectified pair.
inline bool stereoCameraFromInfo(const sensor_msgs::CameraInfo& left, const sensor_msgs::CameraInfo& right,
                                 perception::StereoCamera& cam, std::string& why) {
  const auto& p = right.P;
  cam.fx = left.P[0] != 0.0 ? left.P[0] : left.K[0];
  cam.fy = left.P[5] != 0.0 ? left.P[5] : left.K[4];
  cam.cx = left.P[0] != 0.0 ? left.P[2] : left.K[2];
  cam.cy = left.P[5] != 0.0 ? left.P[6] : left.K[5];
  cam.width = static_cast<int>(left.width);
  cam.height = static_cast<int>(left.height);
  cam.baseline = p[0] != 0.0 ? -p[3] / p[0] : 0.0;
  if (!(std::isfinite(cam.fx) && cam.fx > 0.0 && std::isfinite(cam.fy) && cam.fy > 0.0)) {
    why = "focal length not positive";
    return false;
  }
  if (!(std::isfinite(cam.baseline) && cam.baseline > 0.0)) {
    why = "right P[3] gives no positive baseline (not a rectified stereo pair?)";
    return false;
  }
  if (left.width != right.width || left.height != right.height || left.width == 0 || left.height == 0) {
    why = "left and right sizes differ or are zero";
    return false;
  }
  return true;
}

inline Eigen::Isometry3d toIsometry(const geometry_msgs::TransformStamped& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const auto& q = t.transform.rotation;
  out.linear() = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
  out.translation() = Eigen::Vector3d(t.transform.translation.x, t.transform.translation.y,
                                      t.transform.translation.z);
  return out;
}

/// Detections of one frame as a message in `frame_id`; false (and `msg` unusable) when any
/// published value is not finite.
inline bool toMsg(const perception::FrameResult& result, const sensor_msgs::Image& image,
                  const std::string& frame_id, double inference_seconds, BollDetectionArray& msg) {
  msg.header.stamp = image.header.stamp;
  msg.header.frame_id = frame_id;
  msg.image_frame_id = image.header.frame_id;
  msg.image_width = image.width;
  msg.image_height = image.height;
  msg.inference_time = static_cast<float>(inference_seconds);
  msg.detections.clear();
  for (const auto& d : result.bolls) {
    BollDetection b;
    b.id = d.track_id;
    b.confidence = d.confidence;
    const double x0 = std::max(0.0, d.box.x), y0 = std::max(0.0, d.box.y);
    b.box.x_offset = static_cast<uint32_t>(x0);
    b.box.y_offset = static_cast<uint32_t>(y0);
    b.box.width = static_cast<uint32_t>(std::max(0.0, d.box.x + d.box.width - x0));
    b.box.height = static_cast<uint32_t>(std::max(0.0, d.box.y + d.box.height - y0));
    b.position_valid = d.stereo_valid;
    b.disparity = static_cast<float>(d.stereo_valid ? d.disparity : 0.0);
    b.times_seen = d.times_seen;
    if (d.stereo_valid) {
      if (!d.position_target.allFinite() || !d.covariance_target.allFinite() || !std::isfinite(d.disparity))
        return false;
      b.position.x = d.position_target.x();
      b.position.y = d.position_target.y();
      b.position.z = d.position_target.z();
      for (int i = 0; i < 9; ++i) b.position_covariance[i] = d.covariance_target(i / 3, i % 3);
    }
    if (!std::isfinite(d.confidence)) return false;
    msg.detections.push_back(b);
  }
  return true;
}

}  // namespace nodes
}  // namespace cotton_rover
