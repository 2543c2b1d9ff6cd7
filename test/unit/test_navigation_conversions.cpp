// navigation_conversions.h: messages <-> the navigation core's structs (no roscore needed).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "../../src/nodes/navigation_conversions.h"

namespace cn = cotton_rover::nodes;
namespace cc = cotton_rover::control;

TEST(NavigationConversions, NonFiniteCommandBecomesTheSafeState) {
  cc::DriveCommandOut c;
  c.enable = true;
  c.throttle = 1.0;
  c.swashplate = 0.5;
  c.articulation = 0.2;
  c.speed_setpoint = 0.4;
  auto m = cn::toMsg(c, ros::Time(5.0));
  EXPECT_TRUE(m.enable);
  EXPECT_FLOAT_EQ(m.swashplate, 0.5f);
  EXPECT_FLOAT_EQ(m.articulation, 0.2f);
  EXPECT_EQ(m.header.stamp, ros::Time(5.0));
  c.articulation = std::numeric_limits<double>::quiet_NaN();
  m = cn::toMsg(c, ros::Time(5.0));
  EXPECT_FALSE(m.enable);
  EXPECT_EQ(m.swashplate, 0.0f);
  EXPECT_EQ(m.throttle, 0.0f);
}

TEST(NavigationConversions, WatchdogAloneIsNotADriveFault) {
  cotton_rover::DriveStatus s;
  EXPECT_TRUE(cn::driveOk(s));
  s.faults = cotton_rover::DriveStatus::FAULT_WATCHDOG;
  EXPECT_TRUE(cn::driveOk(s));
  s.faults |= cotton_rover::DriveStatus::FAULT_ESTOP;
  EXPECT_FALSE(cn::driveOk(s));
  s.faults = cotton_rover::DriveStatus::FAULT_LINK;
  EXPECT_FALSE(cn::driveOk(s));
}

TEST(NavigationConversions, PoseFromOdometry) {
  nav_msgs::Odometry o;
  o.pose.pose.position.x = 1.5;
  o.pose.pose.position.y = -2.0;
  o.pose.pose.orientation = cn::yawToQuaternion(0.7);
  cotton_rover::common::Pose2D p;
  ASSERT_TRUE(cn::poseFromOdometry(o, p));
  EXPECT_DOUBLE_EQ(p.x, 1.5);
  EXPECT_DOUBLE_EQ(p.y, -2.0);
  EXPECT_NEAR(p.yaw, 0.7, 1e-12);
  o.pose.pose.position.x = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(cn::poseFromOdometry(o, p));
}

TEST(NavigationConversions, StatusPathAndMarkers) {
  cc::NavigationStatusOut s;
  s.state = cc::NavState::kFollowing;
  s.segment_type = cc::SegmentType::kHeadland;
  s.cross_track_error = std::numeric_limits<double>::quiet_NaN();
  s.progress = 3.0;
  const auto m = cn::toMsg(s, ros::Time(1.0), "map");
  EXPECT_EQ(m.state, cotton_rover::NavigationStatus::FOLLOWING);
  EXPECT_EQ(m.segment_type, cotton_rover::NavigationStatus::SEGMENT_HEADLAND);
  EXPECT_EQ(m.cross_track_error, 0.0f);  // never a NaN on the wire
  EXPECT_FLOAT_EQ(m.progress, 3.0f);

  std::vector<cc::PathPoint> pts(3);
  pts[1].x = 1.0;
  pts[2].x = 1.0;
  pts[2].y = 1.0;
  const cc::Path path(pts);
  const auto pm = cn::toPathMsg(path, "map", ros::Time(1.0));
  ASSERT_EQ(pm.poses.size(), 3u);
  EXPECT_EQ(pm.header.frame_id, "map");
  EXPECT_NEAR(cn::quaternionToYaw(pm.poses[0].pose.orientation), 0.0, 1e-9);
  EXPECT_NEAR(cn::quaternionToYaw(pm.poses[2].pose.orientation), M_PI / 2, 1e-9);

  cc::PursuitResult r;
  r.valid = true;
  r.lookahead = 2.0;
  r.curvature = 0.5;  // a left arc of radius 2 m
  r.goal = {1.0, 1.0};
  const auto markers = cn::toMarkers(r, "map", ros::Time(1.0), true);
  ASSERT_EQ(markers.markers.size(), 3u);
  const auto& arc = markers.markers[2];
  ASSERT_EQ(arc.points.size(), 21u);
  EXPECT_EQ(arc.action, visualization_msgs::Marker::ADD);
  // Arc length 2 m on radius 2 m: 1 rad of turn, end at (2 sin 1, 2 (1 - cos 1)).
  EXPECT_NEAR(arc.points.back().x, 2.0 * std::sin(1.0), 1e-9);
  EXPECT_NEAR(arc.points.back().y, 2.0 * (1.0 - std::cos(1.0)), 1e-9);
  EXPECT_EQ(cn::toMarkers(r, "map", ros::Time(1.0), false).markers[0].action,
            visualization_msgs::Marker::DELETE);
}
