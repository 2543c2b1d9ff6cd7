// navigation: follows the loaded path (modified pure pursuit on the articulation + speed PID),
// with pause / resume / creep / stop from navigation/command for the task state machine.
// Core: cotton_rover::control::Navigator (ROS-free); this node only moves messages.
//
// Subscribes: <pose_topic> (nav_msgs/Odometry, base_link in map; ground_truth/odom until
//   localisation runs, then /odometry/global), drive/status, navigation/command.
// Publishes: drive/command, navigation/status, navigation/cross_track_error (std_msgs/Float64),
//   navigation/path (nav_msgs/Path, latched), navigation/markers (look-ahead point, goal, arc).
// Parameters: config/navigation.yaml (struct cotton_rover::control::NavigationConfig).
#include <ros/package.h>
#include <ros/ros.h>
#include <std_msgs/Float64.h>

#include <cmath>
#include <limits>
#include <memory>

#include "cotton_rover/control/field_path.h"
#include "cotton_rover/control/navigator.h"
#include "navigation_conversions.h"
#include "ros_params.h"

namespace cc = cotton_rover::control;
using cotton_rover::DriveStatus;
using cotton_rover::NavigationCommand;

int main(int argc, char** argv) {
  ros::init(argc, argv, "navigation");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  cc::NavigationConfig cfg;
  if (!cotton_rover::nodes::loadParamsOrComplain(pnh, cfg)) return 1;

  std::shared_ptr<const cc::Path> path;
  std::string path_description;
  try {
    path = cc::configuredPath(cfg, ros::package::getPath("cotton_rover") + "/config",
                              &path_description);
  } catch (const std::exception& e) {
    ROS_FATAL("navigation: cannot load the path: %s", e.what());
    return 1;
  }
  cc::Navigator navigator(cfg.navigator);
  const auto errors = navigator.setPath(path);
  if (!errors.empty()) {
    ROS_FATAL("navigation: path %s refused:\n%s", path_description.c_str(),
              cotton_rover::common::joinErrors(errors).c_str());
    return 1;
  }
  const auto frame_it = path->metadata.find("frame");
  const std::string frame_id = frame_it != path->metadata.end() ? frame_it->second : "map";
  ROS_INFO("navigation: path %s, %zu points, %.2f m, frame %s; pose from %s", path_description.c_str(),
           path->size(), path->length(), frame_id.c_str(), cfg.pose_topic.c_str());

  ros::Publisher cmd_pub = nh.advertise<cotton_rover::DriveCommand>("drive/command", 10);
  ros::Publisher status_pub = nh.advertise<cotton_rover::NavigationStatus>("navigation/status", 10);
  ros::Publisher cte_pub = nh.advertise<std_msgs::Float64>("navigation/cross_track_error", 10);
  ros::Publisher path_pub = nh.advertise<nav_msgs::Path>("navigation/path", 1, true);
  ros::Publisher marker_pub =
      nh.advertise<visualization_msgs::MarkerArray>("navigation/markers", 5);
  path_pub.publish(cotton_rover::nodes::toPathMsg(*path, frame_id, ros::Time::now()));

  // Latest inputs.
  cotton_rover::common::Pose2D pose;
  double pose_time = -std::numeric_limits<double>::infinity();
  bool pose_finite = false;
  DriveStatus drive;
  double drive_time = -std::numeric_limits<double>::infinity();
  bool have_drive = false;

  ros::Subscriber pose_sub = nh.subscribe<nav_msgs::Odometry>(
      cfg.pose_topic, 20, [&](const nav_msgs::Odometry::ConstPtr& m) {
        if (!m->header.frame_id.empty() && m->header.frame_id != frame_id) {
          ROS_WARN_THROTTLE(5.0, "navigation: pose in frame '%s', path in '%s': ignored",
                            m->header.frame_id.c_str(), frame_id.c_str());
          return;
        }
        pose_finite = cotton_rover::nodes::poseFromOdometry(*m, pose);
        pose_time = m->header.stamp.isZero() ? ros::Time::now().toSec() : m->header.stamp.toSec();
      });
  ros::Subscriber drive_sub = nh.subscribe<DriveStatus>(
      "drive/status", 20, [&](const DriveStatus::ConstPtr& m) {
        drive = *m;
        drive_time = ros::Time::now().toSec();
        have_drive = true;
      });
  ros::Subscriber command_sub = nh.subscribe<NavigationCommand>(
      "navigation/command", 10, [&](const NavigationCommand::ConstPtr& m) {
        bool ok = false;
        switch (m->command) {
          case NavigationCommand::FOLLOW:
            if (!navigator.path()) navigator.setPath(path);  // after STOP
            ok = navigator.follow(m->max_speed);
            break;
          case NavigationCommand::PAUSE: ok = navigator.pause(); break;
          case NavigationCommand::RESUME: ok = navigator.resume(m->max_speed); break;
          case NavigationCommand::CREEP: ok = navigator.creep(m->creep_distance, m->max_speed); break;
          case NavigationCommand::STOP: navigator.stop(); ok = true; break;
          default:
            ROS_WARN("navigation: unknown command %u ignored", m->command);
            return;
        }
        if (ok)
          ROS_INFO("navigation: command %u accepted -> %s", m->command,
                   cc::navStateName(navigator.state()));
        else
          ROS_WARN("navigation: command %u refused: %s", m->command, navigator.message().c_str());
      });

  cc::NavState last_state = navigator.state();
  ros::Timer timer = nh.createTimer(ros::Duration(1.0 / cfg.update_rate), [&](const ros::TimerEvent&) {
    const ros::Time now = ros::Time::now();
    cc::NavigatorInput in;
    in.time = now.toSec();
    if (pose_finite) {
      in.pose = pose;
      in.pose_time = pose_time;
    } else {
      in.pose.x = in.pose.y = in.pose.yaw = std::numeric_limits<double>::quiet_NaN();
    }
    // A silent drive (no status for pose_timeout) is a drive fault: stop.
    const bool drive_fresh = have_drive && in.time - drive_time <= cfg.navigator.pose_timeout;
    if (have_drive) {
      in.speed = drive.speed;
      in.odometer = cfg.encoder.odometer(drive.encoder_left_ticks, drive.encoder_right_ticks);
      in.articulation = drive.articulation;
      in.drive_target = drive.articulation_target;  // wait_for_drive: the target the drive took
    }
    in.drive_ok = drive_fresh && cotton_rover::nodes::driveOk(drive);
    std::string drive_problem;
    if (!have_drive) drive_problem = "no drive/status received";
    else if (!drive_fresh)
      drive_problem = "drive/status " + std::to_string(in.time - drive_time) + " s old";
    else if (!in.drive_ok)
      drive_problem = "drive faults " + std::to_string(drive.faults) + " (DriveStatus FAULT_*)";
    const cc::NavigatorOutput out = navigator.update(in);

    cmd_pub.publish(cotton_rover::nodes::toMsg(out.command, now));
    status_pub.publish(cotton_rover::nodes::toMsg(out.status, now, frame_id));
    std_msgs::Float64 cte;
    cte.data = std::isfinite(out.status.cross_track_error) ? out.status.cross_track_error : 0.0;
    cte_pub.publish(cte);
    if (out.steering_updated || out.status.state != last_state)
      marker_pub.publish(cotton_rover::nodes::toMarkers(
          out.pursuit, frame_id, now, out.status.state == cc::NavState::kFollowing));
    if (out.status.state != last_state) {
      if (out.status.state == cc::NavState::kFault)
        ROS_ERROR("navigation: FAULT: %s%s%s", out.status.message.c_str(),
                  drive_problem.empty() ? "" : ": ", drive_problem.c_str());
      else
        ROS_INFO("navigation: %s -> %s %s", cc::navStateName(last_state),
                 cc::navStateName(out.status.state), out.status.message.c_str());
      last_state = out.status.state;
    }
  });
  ros::spin();
  return 0;
}
