// demo_drive: the end-to-end demo on the simulated rover.  Drives straight, holds an
// articulation on a circle, goes silent to trip the watchdog, prints a summary and exits
// (0 = pass).  The core logic is cotton_rover::demo::DriveDemo.
#include <ros/ros.h>

#include <cstdio>

#include "conversions.h"
#include "ros_params.h"

using cotton_rover::DriveCommand;
using cotton_rover::DriveStatus;

int main(int argc, char** argv) {
  ros::init(argc, argv, "demo_drive");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");

  cotton_rover::demo::DriveDemoParams params;
  if (!cotton_rover::nodes::loadParamsOrComplain(pnh, params)) return 1;
  cotton_rover::demo::DriveDemo demo(params);

  DriveStatus::ConstPtr status;
  nav_msgs::Odometry::ConstPtr truth;
  ros::Subscriber status_sub = nh.subscribe<DriveStatus>(
      "drive/status", 10, [&](const DriveStatus::ConstPtr& m) { status = m; });
  ros::Subscriber truth_sub = nh.subscribe<nav_msgs::Odometry>(
      "ground_truth/odom", 10, [&](const nav_msgs::Odometry::ConstPtr& m) { truth = m; });
  ros::Publisher cmd_pub = nh.advertise<DriveCommand>("drive/command", 10);

  ros::Rate rate(50.0);
  const ros::WallTime start = ros::WallTime::now();
  while (ros::ok() && demo.phase() != cotton_rover::demo::DriveDemo::Phase::Done) {
    ros::spinOnce();
    if (!status || !truth) {
      if ((ros::WallTime::now() - start).toSec() > 20.0) {
        ROS_FATAL("demo_drive: no drive/status or ground_truth/odom after 20 s");
        return 1;
      }
      rate.sleep();
      continue;
    }
    bool send = false;
    const auto cmd = demo.step(
        cotton_rover::nodes::toObservation(*status, *truth, ros::Time::now().toSec()),
        send);
    if (send) {
      DriveCommand msg = cotton_rover::nodes::toMsg(cmd);
      msg.header.stamp = ros::Time::now();
      cmd_pub.publish(msg);
    }
    rate.sleep();
  }
  std::printf("%s", demo.summary().text().c_str());
  std::fflush(stdout);
  return demo.summary().passed ? 0 : 1;
}
