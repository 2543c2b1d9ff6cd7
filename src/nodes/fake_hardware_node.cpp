// fake_hardware: topic-level stand-in for the drive controller and the rover (foundation).
// Subscribes drive/command, publishes drive/status, joint_states and ground_truth/odom.
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

#include "conversions.h"
#include "ros_params.h"

using cotton_rover::DriveCommand;
using cotton_rover::DriveStatus;

int main(int argc, char** argv) {
  ros::init(argc, argv, "fake_hardware");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");

  cotton_rover::fake::FakeHardwareParams params;
  if (!cotton_rover::nodes::loadParamsOrComplain(pnh, params)) return 1;

  cotton_rover::fake::FakeDrive drive(params.drive);
  const double t0 = ros::Time::now().toSec();
  auto now = [t0]() { return ros::Time::now().toSec() - t0; };

  ros::Publisher status_pub = nh.advertise<DriveStatus>("drive/status", 10);
  ros::Publisher joints_pub = nh.advertise<sensor_msgs::JointState>("joint_states", 10);
  ros::Publisher truth_pub = nh.advertise<nav_msgs::Odometry>("ground_truth/odom", 10);

  ros::Subscriber cmd_sub = nh.subscribe<DriveCommand>(
      "drive/command", 10, [&](const DriveCommand::ConstPtr& msg) {
        if (!drive.command(cotton_rover::nodes::toCore(*msg), now()))
          ROS_WARN_THROTTLE(1.0, "fake_hardware: rejected a non-finite drive command");
      });

  ros::Timer update = nh.createTimer(ros::Duration(1.0 / params.update_rate),
                                     [&](const ros::TimerEvent&) { drive.update(now()); });

  double last_yaw = 0.0, last_time = 0.0;
  ros::Timer status = nh.createTimer(
      ros::Duration(1.0 / params.status_rate), [&](const ros::TimerEvent&) {
        const auto& s = drive.state();
        const ros::Time stamp = ros::Time::now();
        DriveStatus msg = cotton_rover::nodes::toMsg(s);
        msg.header.stamp = stamp;
        status_pub.publish(msg);

        sensor_msgs::JointState joints;
        joints.header.stamp = stamp;
        const double wheel_angle = 2.0 * M_PI * s.encoder_ticks /
                                   (4.0 * params.drive.encoder_pulses);
        joints.name = {"articulation_joint", "front_left_wheel_joint", "front_right_wheel_joint",
                       "rear_left_wheel_joint", "rear_right_wheel_joint",
                       "manipulator_horizontal_joint", "manipulator_vertical_joint"};
        joints.position = {s.articulation, wheel_angle, wheel_angle, wheel_angle, wheel_angle,
                           0.0, 0.0};
        joints_pub.publish(joints);

        const double dt = s.time - last_time;
        const double yaw_rate =
            dt > 0 ? cotton_rover::common::wrapAngle(s.front.yaw - last_yaw) / dt : 0.0;
        last_yaw = s.front.yaw;
        last_time = s.time;
        nav_msgs::Odometry odom = cotton_rover::nodes::toOdometry(s.front, s.speed, yaw_rate);
        odom.header.stamp = stamp;
        odom.header.frame_id = "map";
        odom.child_frame_id = "base_link";
        truth_pub.publish(odom);
      });

  ros::spin();
  return 0;
}
