// harvest: the task-level state machine that picks while it navigates (the paper's Algorithm 1).
// Core: cotton_rover::task::HarvestMachine (ROS-free); this node only moves messages.
//
// Subscribes: manipulator/status, navigation/status, drive/status (the drive bridge alive: a
//   stale or link-down drive stops the harvest even while navigation is IDLE), bolls/detections (tracked bolls in
//   manipulator_link), <pose_topic> (localisation alive), /estop (std_msgs/Bool, true = stop).
// TF: <odom_frame> -> the detections' frame at each frame's stamp and now (motion_compensation,
// retarget_distance).
// Publishes: manipulator/command (every tick: a move once per new action, else the keep-alive
//   with vacuum / brush), navigation/command (on change), harvest/state (HarvestState),
//   harvest/structure (StateMachineStructure, latched, with the active state on every change).
// Services: ~start, ~pause, ~resume, ~stop, ~reset (std_srvs/Trigger), ~estop (std_srvs/SetBool).
// Parameters: config/harvest.yaml (struct cotton_rover::task::HarvestNodeConfig).
// With wait_for_preflight, ~start (and auto_start) are refused until preflight/ok (std_msgs/Bool)
// is true; the answer names the failed checks (the summary of preflight/report).
#include <diagnostic_msgs/DiagnosticArray.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "cotton_rover/task/harvest_config.h"
#include "navigation_conversions.h"
#include "perception_conversions.h"
#include "ros_params.h"
#include "task_conversions.h"

namespace ct = cotton_rover::task;
using cotton_rover::BollDetectionArray;
using cotton_rover::ManipulatorStatus;
using cotton_rover::NavigationStatus;

namespace {

class HarvestNode {
 public:
  HarvestNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, const ct::HarvestNodeConfig& cfg)
      : cfg_(cfg), machine_(cfg.harvest), commander_(cfg.manipulator), tf_listener_(tf_buffer_) {
    manip_cmd_pub_ = nh.advertise<cotton_rover::ManipulatorCommand>("manipulator/command", 10);
    nav_cmd_pub_ = nh.advertise<cotton_rover::NavigationCommand>("navigation/command", 10, true);
    state_pub_ = nh.advertise<cotton_rover::HarvestState>("harvest/state", 10);
    event_pub_ = nh.advertise<cotton_rover::HarvestEvent>("harvest/events", 100);
    structure_pub_ = nh.advertise<cotton_rover::StateMachineStructure>("harvest/structure", 1, true);
    subs_.push_back(nh.subscribe("manipulator/status", 20, &HarvestNode::onManipulator, this));
    subs_.push_back(nh.subscribe("navigation/status", 20, &HarvestNode::onNavigation, this));
    subs_.push_back(nh.subscribe("drive/status", 20, &HarvestNode::onDrive, this));
    subs_.push_back(nh.subscribe("bolls/detections", 5, &HarvestNode::onBolls, this));
    subs_.push_back(nh.subscribe(cfg_.pose_topic, 5, &HarvestNode::onPose, this));
    subs_.push_back(nh.subscribe("/estop", 5, &HarvestNode::onEstop, this));
    if (cfg_.wait_for_preflight) {
      subs_.push_back(nh.subscribe<std_msgs::Bool>("preflight/ok", 1, [this](const std_msgs::Bool::ConstPtr& m) {
        if (m->data && !preflight_ok_) ROS_INFO("harvest: pre-flight passed");
        preflight_ok_ = m->data;
      }));
      subs_.push_back(nh.subscribe<diagnostic_msgs::DiagnosticArray>(
          "preflight/report", 1, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
            if (!m->status.empty()) preflight_reason_ = m->status.front().message;
          }));
    }
    services_.push_back(pnh.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
        "start", [this](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
          if (!preflightPassed(res.message)) {
            res.success = false;
            ROS_WARN("harvest: start refused: %s", res.message.c_str());
            return true;
          }
          machine_.start();
          res.success = true;
          res.message = "start requested (takes effect at the next tick)";
          ROS_INFO("harvest: start requested");
          return true;
        }));
    services_.push_back(trigger(pnh, "pause", [this] { machine_.pause(); }));
    services_.push_back(trigger(pnh, "resume", [this] { machine_.resume(); }));
    services_.push_back(trigger(pnh, "stop", [this] { machine_.stop(); }));
    services_.push_back(trigger(pnh, "reset", [this] { machine_.reset(); }));
    services_.push_back(pnh.advertiseService<std_srvs::SetBool::Request, std_srvs::SetBool::Response>(
        "estop", [this](std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
          machine_.setEstop(req.data);
          res.success = true;
          res.message = req.data ? "e-stop engaged" : "e-stop released (reset to recover)";
          return true;
        }));
    structure_pub_.publish(cotton_rover::nodes::toMsg(machine_.structure(), ros::Time::now()));
    timer_ = nh.createTimer(ros::Duration(1.0 / cfg_.rate), &HarvestNode::tick, this);
  }

 private:
  ros::ServiceServer trigger(ros::NodeHandle& pnh, const std::string& name, std::function<void()> action) {
    return pnh.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
        name, [name, action](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
          action();
          res.success = true;
          res.message = name + " requested (takes effect at the next tick)";
          ROS_INFO("harvest: %s requested", name.c_str());
          return true;
        });
  }

  /// True unless wait_for_preflight and preflight/ok is not (yet) true; else `why` says why.
  bool preflightPassed(std::string& why) const {
    if (!cfg_.wait_for_preflight || preflight_ok_) return true;
    why = "pre-flight not passed: " + (preflight_reason_.empty() ? std::string("no result yet (is the preflight node running?)")
                                                                   : preflight_reason_);
    return false;
  }

  void onManipulator(const ManipulatorStatus::ConstPtr& m) {
    // The controller restarted (lost its homing): let the next request count as new.
    if (inputs_.manip.valid && inputs_.manip.homed && !m->homed) commander_.reset();
    inputs_.manip = cotton_rover::nodes::fromMsg(*m);
    inputs_.manip.stamp = ros::Time::now().toSec();  // freshness on arrival: bridge stamps are the controller's
    manip_steps_h_ = m->horizontal_position_steps;
    manip_steps_v_ = m->vertical_position_steps;
    manip_busy_ = m->busy;
  }
  void onNavigation(const NavigationStatus::ConstPtr& m) {
    inputs_.nav = cotton_rover::nodes::fromMsg(*m);
    inputs_.nav.stamp = ros::Time::now().toSec();
  }
  void onDrive(const cotton_rover::DriveStatus::ConstPtr& m) {
    inputs_.drive.valid = true;
    inputs_.drive.stamp = ros::Time::now().toSec();
    inputs_.drive.ok = m->link.state == cotton_rover::LinkStatus::STATE_UP && cotton_rover::nodes::driveOk(*m);
  }
  void onBolls(const BollDetectionArray::ConstPtr& m) {
    const double stamp = m->header.stamp.toSec();
    if (!(stamp > inputs_.bolls_stamp)) {
      ROS_WARN_THROTTLE(5.0, "harvest: boll frame stamped %.3f not after the previous one: ignored", stamp);
      return;
    }
    inputs_.bolls = cotton_rover::nodes::targetsFromMsg(*m);
    inputs_.bolls_stamp = stamp;
    if (!m->header.frame_id.empty()) bolls_frame_ = m->header.frame_id;
    inputs_.bolls_pose = lookupPose(m->header.stamp, "the frame's capture");
  }
  /// odom -> the detections' frame at `stamp` (0 = the newest); invalid, with a throttled
  /// warning, when TF does not have it: the task then uses the frames' places as they are.
  ct::ManipulatorPose lookupPose(const ros::Time& stamp, const char* what) {
    ct::ManipulatorPose pose;
    if (!cfg_.harvest.usesPose()) return pose;
    try {
      const geometry_msgs::TransformStamped t = tf_buffer_.lookupTransform(cfg_.odom_frame, bolls_frame_, stamp);
      if (stamp.isZero() && (ros::Time::now() - t.header.stamp).toSec() > cfg_.harvest.input_timeout) {
        ROS_WARN_THROTTLE(5.0, "harvest: %s -> %s is %.2f s old: no motion compensation or re-aim", cfg_.odom_frame.c_str(),
                          bolls_frame_.c_str(), (ros::Time::now() - t.header.stamp).toSec());
        return pose;
      }
      pose.odom_from_manipulator = cotton_rover::nodes::toIsometry(t);
      pose.valid = pose.odom_from_manipulator.matrix().allFinite();
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(5.0, "harvest: no %s -> %s at %s (%s): no motion compensation or re-aim", cfg_.odom_frame.c_str(),
                        bolls_frame_.c_str(), what, e.what());
    }
    return pose;
  }
  void onPose(const nav_msgs::Odometry::ConstPtr& m) {
    const auto& p = m->pose.pose.position;
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) last_pose_ = ros::Time::now().toSec();
  }
  void onEstop(const std_msgs::Bool::ConstPtr& m) {
    if (m->data != estop_) ROS_WARN("harvest: /estop %s", m->data ? "ENGAGED" : "released");
    estop_ = m->data;
    machine_.setEstop(m->data);
  }

  void tick(const ros::TimerEvent&) {
    const ros::Time now = ros::Time::now();
    if (now.isZero()) return;  // no /clock yet
    inputs_.now = now.toSec();
    inputs_.localization_ok = inputs_.now - last_pose_ <= cfg_.harvest.input_timeout * 2.0;
    inputs_.detection_ok = true;  // a stale frame is judged by the machine (detection_timeout)
    inputs_.pose = lookupPose(ros::Time(0), "the newest time");
    if (cfg_.auto_start && !auto_started_) autoStart();

    const ct::HarvestOutputs out = machine_.update(inputs_);
    manip_cmd_pub_.publish(
        cotton_rover::nodes::toMsg(commander_.command(out.manip, manip_steps_h_, manip_steps_v_, manip_busy_), now));
    if (out.nav) nav_cmd_pub_.publish(cotton_rover::nodes::toMsg(*out.nav, now));
    state_pub_.publish(cotton_rover::nodes::toMsg(out.status, now));
    for (const auto& e : out.events) {
      event_pub_.publish(cotton_rover::nodes::toMsg(e, now));
      if (e.type == ct::HarvestEvent::kFault)
        ROS_ERROR("harvest: %s %s", ct::eventTypeName(e.type), e.text.c_str());
      else if (e.type == ct::HarvestEvent::kWarning)
        ROS_WARN("harvest: %s", e.text.c_str());
      else if (e.type != ct::HarvestEvent::kBollDetected)
        ROS_INFO("harvest: %s %u %s", ct::eventTypeName(e.type), e.boll_id, e.text.c_str());
    }
    if (out.status.state != last_state_) {
      last_state_ = out.status.state;
      structure_pub_.publish(cotton_rover::nodes::toMsg(machine_.structure(), now));
    }
  }

  void autoStart() {
    if (!auto_start_.due(inputs_)) return;
    std::string why;
    if (!preflightPassed(why)) {
      ROS_WARN_THROTTLE(10.0, "harvest: auto start waits: %s", why.c_str());
      return;
    }
    ROS_INFO("harvest: every input is there: starting");
    machine_.start();
    auto_started_ = true;
  }

  ct::HarvestNodeConfig cfg_;
  ct::HarvestMachine machine_;
  ct::ManipulatorCommander commander_;
  ct::HarvestInputs inputs_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  std::string bolls_frame_ = "manipulator_link";
  int32_t manip_steps_h_ = 0, manip_steps_v_ = 0;
  bool manip_busy_ = false;
  double last_pose_ = -std::numeric_limits<double>::infinity();
  ct::AutoStartRule auto_start_{cfg_.start_delay};
  bool auto_started_ = false;
  bool estop_ = false;
  bool preflight_ok_ = false;
  std::string preflight_reason_;
  std::string last_state_;
  ros::Publisher manip_cmd_pub_, nav_cmd_pub_, state_pub_, event_pub_, structure_pub_;
  std::vector<ros::Subscriber> subs_;
  std::vector<ros::ServiceServer> services_;
  ros::Timer timer_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "harvest");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  ct::HarvestNodeConfig cfg;
  if (!cotton_rover::nodes::loadParamsOrComplain(pnh, cfg)) return 1;
  std::unique_ptr<HarvestNode> node;
  try {
    node = std::make_unique<HarvestNode>(nh, pnh, cfg);
  } catch (const std::exception& e) {
    ROS_FATAL("harvest: %s", e.what());
    return 1;
  }
  ROS_INFO("harvest: ready at %.0f Hz (%s)", cfg.rate, cfg.auto_start ? "auto start" : "call ~start");
  ros::spin();
  return 0;
}
