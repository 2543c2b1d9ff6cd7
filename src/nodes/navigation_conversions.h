#pragma once
// Messages <-> the navigation core's structs (cotton_rover::control), for the navigation and
// path_recorder nodes.  Nothing here decides anything: the nodes stay thin.
#include <cmath>
#include <string>

#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <visualization_msgs/MarkerArray.h>

#include "cotton_rover/DriveCommand.h"
#include "cotton_rover/DriveStatus.h"
#include "cotton_rover/NavigationCommand.h"
#include "cotton_rover/NavigationStatus.h"
#include "cotton_rover/common/articulated_kinematics.h"
#include "cotton_rover/control/navigator.h"
#include "cotton_rover/control/path.h"
#include "conversions.h"

namespace cotton_rover {
namespace nodes {

/// base_link pose (x, y, yaw) of an Odometry message; false when any field is not finite.
inline bool poseFromOdometry(const nav_msgs::Odometry& m, common::Pose2D& pose) {
  const auto& q = m.pose.pose.orientation;
  pose.x = m.pose.pose.position.x;
  pose.y = m.pose.pose.position.y;
  pose.yaw = quaternionToYaw(q);
  return std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.yaw) &&
         std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
}

/// Drive status usable for navigation: no fault other than the watchdog, which is set until our
/// first command arrives (and after we stop sending) and clears itself.
inline bool driveOk(const DriveStatus& s) {
  return (s.faults & ~static_cast<uint16_t>(DriveStatus::FAULT_WATCHDOG)) == 0;
}

/// The core's drive command as a message; a non-finite field gives the safe state.
inline DriveCommand toMsg(const control::DriveCommandOut& c, const ros::Time& stamp) {
  DriveCommand m;
  m.header.stamp = stamp;
  const bool finite = std::isfinite(c.throttle) && std::isfinite(c.swashplate) &&
                      std::isfinite(c.articulation) && std::isfinite(c.speed_setpoint);
  if (!finite) return m;  // enable = false, everything 0: the safe state
  m.enable = c.enable;
  m.throttle = static_cast<float>(c.throttle);
  m.swashplate = static_cast<float>(c.swashplate);
  m.articulation = static_cast<float>(c.articulation);
  m.speed_setpoint = static_cast<float>(c.speed_setpoint);
  return m;
}

inline float finiteOr0(double v) { return std::isfinite(v) ? static_cast<float>(v) : 0.0f; }

inline NavigationStatus toMsg(const control::NavigationStatusOut& s, const ros::Time& stamp,
                              const std::string& frame_id) {
  NavigationStatus m;
  m.header.stamp = stamp;
  m.header.frame_id = frame_id;
  m.state = static_cast<uint8_t>(s.state);
  m.segment_type = static_cast<uint8_t>(s.segment_type);
  m.segment_index = s.segment_index;
  m.closest_point = s.closest_point;
  m.progress = finiteOr0(s.progress);
  m.path_length = finiteOr0(s.path_length);
  m.cross_track_error = finiteOr0(s.cross_track_error);
  m.heading_error = finiteOr0(s.heading_error);
  m.lookahead = finiteOr0(s.lookahead);
  m.curvature = finiteOr0(s.curvature);
  m.articulation_command = finiteOr0(s.articulation_command);
  m.speed_command = finiteOr0(s.speed_command);
  m.message = s.message;
  return m;
}

inline nav_msgs::Path toPathMsg(const control::Path& path, const std::string& frame_id,
                                const ros::Time& stamp) {
  nav_msgs::Path m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  for (size_t i = 0; i < path.size(); ++i) {
    geometry_msgs::PoseStamped p;
    p.header = m.header;
    p.pose.position.x = path.point(i).x;
    p.pose.position.y = path.point(i).y;
    const size_t j = i + 1 < path.size() ? i : (i > 0 ? i - 1 : i);
    const double yaw = path.size() > 1 ? path.headingAt(path.arcLength(j) + 1e-6) : 0.0;
    p.pose.orientation = yawToQuaternion(yaw);
    m.poses.push_back(p);
  }
  return m;
}

/// rviz markers: the look-ahead goal on the path, the goal after the K shift, and the commanded
/// arc from the (predicted) pose over the look-ahead distance.
inline visualization_msgs::MarkerArray toMarkers(const control::PursuitResult& r,
                                                 const std::string& frame_id,
                                                 const ros::Time& stamp, bool active) {
  visualization_msgs::MarkerArray a;
  auto base = [&](int id, int type, const char* ns) {
    visualization_msgs::Marker m;
    m.header.frame_id = frame_id;
    m.header.stamp = stamp;
    m.ns = ns;
    m.id = id;
    m.type = type;
    m.action = active && r.valid ? visualization_msgs::Marker::ADD
                                 : visualization_msgs::Marker::DELETE;
    m.pose.orientation.w = 1.0;
    m.color.a = 1.0;
    return m;
  };
  auto point = [](double x, double y) {
    geometry_msgs::Point p;
    p.x = x;
    p.y = y;
    p.z = 0.05;
    return p;
  };
  visualization_msgs::Marker goal_on_path = base(0, visualization_msgs::Marker::SPHERE, "lookahead");
  goal_on_path.pose.position = point(r.goal_on_path.x(), r.goal_on_path.y());
  goal_on_path.scale.x = goal_on_path.scale.y = goal_on_path.scale.z = 0.15;
  goal_on_path.color.g = 1.0;
  a.markers.push_back(goal_on_path);
  visualization_msgs::Marker goal = base(1, visualization_msgs::Marker::SPHERE, "lookahead");
  goal.pose.position = point(r.goal.x(), r.goal.y());
  goal.scale.x = goal.scale.y = goal.scale.z = 0.2;
  goal.color.r = 1.0;
  a.markers.push_back(goal);
  visualization_msgs::Marker arc = base(2, visualization_msgs::Marker::LINE_STRIP, "arc");
  arc.scale.x = 0.04;
  arc.color.r = 1.0;
  arc.color.g = 0.5;
  const common::Pose2D& p0 = r.predicted_pose;
  const double c = std::isfinite(r.curvature) ? r.curvature : 0.0;
  const double length = std::max(0.5, std::isfinite(r.lookahead) ? r.lookahead : 1.0);
  for (int i = 0; i <= 20; ++i) {
    const double s = length * i / 20.0;
    double x, y;
    if (std::fabs(c) < 1e-6) {
      x = p0.x + s * std::cos(p0.yaw);
      y = p0.y + s * std::sin(p0.yaw);
    } else {
      x = p0.x + (std::sin(p0.yaw + c * s) - std::sin(p0.yaw)) / c;
      y = p0.y - (std::cos(p0.yaw + c * s) - std::cos(p0.yaw)) / c;
    }
    if (std::isfinite(x) && std::isfinite(y)) arc.points.push_back(point(x, y));
  }
  a.markers.push_back(arc);
  return a;
}

}  // namespace nodes
}  // namespace cotton_rover
