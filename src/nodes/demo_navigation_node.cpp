// demo_navigation: the demo's navigation part.  Tells the navigation node to FOLLOW its path,
// collects the true path error from ground_truth/odom, and when navigation reports FINISHED (or
// FAULT, or the time runs out) prints the paper's Table 2 beside ours and exits (0 = targets met).
// Core: cotton_rover::demo::NavigationDemo.  The path comes from the navigation node's own
// parameters (~navigation_ns), so both follow and measure the same path.
#include <nav_msgs/Odometry.h>
#include <ros/package.h>
#include <ros/ros.h>

#include <cstdio>

#include "cotton_rover/NavigationCommand.h"
#include "cotton_rover/NavigationStatus.h"
#include "cotton_rover/control/navigator.h"
#include "cotton_rover/demo/navigation_demo.h"
#include "navigation_conversions.h"
#include "ros_params.h"

using cotton_rover::NavigationCommand;
using cotton_rover::NavigationStatus;

int main(int argc, char** argv) {
  ros::init(argc, argv, "demo_navigation");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  cotton_rover::demo::NavigationDemoParams params;
  if (!cotton_rover::nodes::loadParamsOrComplain(pnh, params)) return 1;
  cotton_rover::control::NavigationConfig nav;
  if (!cotton_rover::nodes::loadParamsOrComplain(ros::NodeHandle("navigation"), nav)) return 1;
  std::shared_ptr<const cotton_rover::control::Path> path;
  try {
    path = cotton_rover::control::configuredPath(
        nav, ros::package::getPath("cotton_rover") + "/config");
  } catch (const std::exception& e) {
    ROS_FATAL("demo_navigation: cannot load the path: %s", e.what());
    return 1;
  }
  cotton_rover::demo::NavigationDemo demo(path, params);

  NavigationStatus::ConstPtr status;
  ros::Subscriber status_sub = nh.subscribe<NavigationStatus>(
      "navigation/status", 10, [&](const NavigationStatus::ConstPtr& m) { status = m; });
  ros::Subscriber truth_sub = nh.subscribe<nav_msgs::Odometry>(
      "ground_truth/odom", 50, [&](const nav_msgs::Odometry::ConstPtr& m) {
        cotton_rover::common::Pose2D pose;
        if (cotton_rover::nodes::poseFromOdometry(*m, pose))
          demo.addPose(m->header.stamp.toSec(), pose);
      });
  // Start only once the pose navigation steers on has flowed for a while (the filters settle).
  ros::Time first_pose;
  ros::Subscriber pose_sub = nh.subscribe<nav_msgs::Odometry>(
      nav.pose_topic, 10, [&](const nav_msgs::Odometry::ConstPtr& m) {
        if (first_pose.isZero()) first_pose = m->header.stamp;
      });
  ros::Publisher cmd_pub = nh.advertise<NavigationCommand>("navigation/command", 1, true);

  std::printf("demo: following %.1f m of path (%zu points), pose for steering from %s\n",
              path->length(), path->size(), nav.pose_topic.c_str());
  std::fflush(stdout);
  ros::WallRate rate(20.0);
  ros::Time start;
  bool started = false;
  std::string outcome;
  while (ros::ok() && outcome.empty()) {
    ros::spinOnce();
    rate.sleep();
    if (ros::Time::now().isZero() || !status || first_pose.isZero() ||
        (ros::Time::now() - first_pose).toSec() < params.settle_time)
      continue;
    if (!started) {
      start = ros::Time::now();
      started = true;
    }
    // FOLLOW until the navigator takes it (a bridge or localisation may still be coming up).
    if (status->state == NavigationStatus::IDLE) {
      NavigationCommand cmd;
      cmd.header.stamp = ros::Time::now();
      cmd.command = NavigationCommand::FOLLOW;
      cmd_pub.publish(cmd);
    }
    if (status->state == NavigationStatus::FINISHED)
      outcome = "FINISHED after " + std::to_string(static_cast<int>((ros::Time::now() - start).toSec())) +
                " s of sim time";
    else if (status->state == NavigationStatus::FAULT)
      outcome = "FAULT: " + status->message;
    else if ((ros::Time::now() - start).toSec() > params.timeout)
      outcome = "timed out";
  }
  if (outcome.empty()) return 1;  // shut down from outside
  std::printf("%s", demo.summary(outcome).c_str());
  std::fflush(stdout);
  const bool passed = status && status->state == NavigationStatus::FINISHED && demo.targetsMet();
  std::printf("  result: %s\n", passed ? "PASS" : "FAIL");
  std::fflush(stdout);
  return passed ? 0 : 1;
}
