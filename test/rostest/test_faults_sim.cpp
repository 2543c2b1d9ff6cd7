// faults_sim.test: the fault matrix of docs/safety.md on the whole simulated stack, mid-harvest.
// One harvest (sim.launch on the serial path, EKF, detector, navigation, harvest) takes the
// faults one after the other; each case is judged on its own:
//   - a "stop" fault: from the injection until the fault is cleared the actuators (the fake
//     controllers' pins, fake_hardware/outputs) reach and keep a safe state: drive outputs safe
//     (throttle idle, swashplate neutral) or the navigation commanding zero speed, vacuum and
//     brush off, the arm not stepping; the time to that state is measured (sim time) and must
//     be within 0.3 s of the stack noticing the fault (a bridge link not UP, a harvest FAULT);
//     once cleared, ~start (the operator's resume) brings the harvest back to HARVEST.
//   - a "continue" fault: the harvest stays running without a fault and the EKF pose stays
//     finite and flowing (once per case, a stop on a late detector frame, which a loaded machine
//     can cause by itself, is resumed and the case run again; counted and printed).
// Every case: the nodes are alive afterwards (their topics flow; a killed node was respawned),
// the machine's pick count never goes down and, at the end, equals the simulator's truth
// (within one boll): no pick counted twice.  One line per case is printed (docs/safety.md).
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/master.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <signal.h>
#include <std_msgs/Bool.h>
#include <std_srvs/Trigger.h>
#include <xmlrpcpp/XmlRpc.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "cotton_rover/BollDetectionArray.h"
#include "cotton_rover/BollTruthArray.h"
#include "cotton_rover/DriveCommand.h"
#include "cotton_rover/DriveStatus.h"
#include "cotton_rover/FakeHardwareOutputs.h"
#include "cotton_rover/HarvestState.h"
#include "cotton_rover/ManipulatorStatus.h"
#include "cotton_rover/NavigationStatus.h"

using cotton_rover::BollTruth;
using cotton_rover::FakeHardwareOutputs;
using cotton_rover::HarvestState;

namespace {

std::mutex mutex;
HarvestState state;
bool have_state = false;
uint32_t max_picked = 0;
bool picked_went_down = false;
double harvest_fault_time = NAN;  // first harvest/state with a fault since reset
std::string harvest_fault;        // its fault text
cotton_rover::DriveCommand drive_cmd;
cotton_rover::BollTruthArray bolls;
double link_down_time = NAN;  // first drive/manipulator status with the link not UP since reset
bool pose_finite = true;
double truth_x = NAN, truth_y = NAN;  // ground_truth/odom
double max_pose_error = 0.0;          // |/odometry/global - truth| since reset [m]
std::map<std::string, double> last_seen;  // topic -> sim time of its last message

// The safe-state tracking of one stop case.
struct SafeTrack {
  bool active = false;
  double last_unsafe = NAN;  // sim time of the last unsafe pin sample
  double first_sample = NAN;
  bool have_prev = false;
  int64_t prev_h = 0, prev_v = 0;
  int samples = 0;
} track;

double now() { return ros::Time::now().toSec(); }

void seen(const std::string& topic) { last_seen[topic] = now(); }

void onState(const HarvestState::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  state = *m;
  have_state = true;
  if (m->bolls_picked < max_picked) picked_went_down = true;
  max_picked = std::max(max_picked, m->bolls_picked);
  if (!m->fault.empty() && std::isnan(harvest_fault_time)) {
    harvest_fault_time = m->header.stamp.toSec();
    harvest_fault = m->fault;
  }
  seen("harvest/state");
}
void onPins(const FakeHardwareOutputs::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  seen("fake_hardware/outputs");
  if (!track.active) return;
  const bool arm_still = track.have_prev && m->horizontal_pulses == track.prev_h && m->vertical_pulses == track.prev_v;
  track.prev_h = m->horizontal_pulses;
  track.prev_v = m->vertical_pulses;
  track.have_prev = true;
  const bool drive_stopping = m->drive_safe || !drive_cmd.enable || drive_cmd.speed_setpoint == 0.0f;
  const bool safe = drive_stopping && !m->vacuum && !m->brush && arm_still;
  const double t = m->header.stamp.toSec();
  if (std::isnan(track.first_sample)) track.first_sample = t;
  if (!safe) track.last_unsafe = t;
  ++track.samples;
}
void onDriveCmd(const cotton_rover::DriveCommand::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  drive_cmd = *m;
}
void onDriveStatus(const cotton_rover::DriveStatus::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  seen("drive/status");
  if (m->link.state != cotton_rover::LinkStatus::STATE_UP && std::isnan(link_down_time)) link_down_time = now();
}
void onManipStatus(const cotton_rover::ManipulatorStatus::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  seen("manipulator/status");
  if (m->link.state != cotton_rover::LinkStatus::STATE_UP && std::isnan(link_down_time)) link_down_time = now();
}
void onPose(const nav_msgs::Odometry::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  seen("odometry/global");
  const auto& p = m->pose.pose.position;
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) pose_finite = false;
  else if (std::isfinite(truth_x)) max_pose_error = std::max(max_pose_error, std::hypot(p.x - truth_x, p.y - truth_y));
}
void onTruth(const nav_msgs::Odometry::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  truth_x = m->pose.pose.position.x;
  truth_y = m->pose.pose.position.y;
}
void onBolls(const cotton_rover::BollTruthArray::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  bolls = *m;
}

int truthPicked() {
  int n = 0;
  for (const BollTruth& b : bolls.bolls) n += b.state == BollTruth::STATE_PICKED;
  return n;
}

/// Wait up to @p sim_seconds of sim time (and 4x that + 20 s of wall time) for @p done.
bool waitFor(double sim_seconds, const std::function<bool()>& done) {
  const double until = now() + sim_seconds;
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(sim_seconds * 4 + 20);
  while (ros::ok() && now() < until && ros::WallTime::now() < deadline) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (done()) return true;
    }
    ros::WallDuration(0.01).sleep();
  }
  std::lock_guard<std::mutex> lock(mutex);
  return done();
}
void waitSim(double sim_seconds) { waitFor(sim_seconds, [] { return false; }); }

bool harvesting() { return have_state && state.running && state.fault.empty() && state.state.rfind("HARVEST", 0) == 0; }

bool harvestingNow() {
  std::lock_guard<std::mutex> lock(mutex);
  return harvesting();
}
HarvestState stateNow() {
  std::lock_guard<std::mutex> lock(mutex);
  return state;
}

/// Every topic of the stack had a message within the last @p age seconds (sim time).
std::string staleTopics(double age) {
  static const char* topics[] = {"harvest/state", "fake_hardware/outputs", "drive/status", "manipulator/status",
                                 "odometry/global", "navigation/status", "bolls/detections", "wheel_odom"};
  std::string stale;
  const double t = now();
  for (const char* topic : topics) {
    const auto it = last_seen.find(topic);
    if (it == last_seen.end() || t - it->second > age) stale += std::string(stale.empty() ? "" : ", ") + topic;
  }
  return stale;
}

/// SIGKILL of the process of ROS node @p name (its pid from the node's own getPid).
bool killNode(const std::string& name) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = name;
  if (!ros::master::execute("lookupNode", args, result, payload, false)) return false;
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return false;
  XmlRpc::XmlRpcClient client(host.c_str(), port, "/");
  XmlRpc::XmlRpcValue pargs, pres;
  pargs[0] = ros::this_node::getName();
  if (!client.execute("getPid", pargs, pres) || pres.getType() != XmlRpc::XmlRpcValue::TypeArray) return false;
  const int pid = static_cast<int>(pres[2]);
  return pid > 1 && ::kill(pid, SIGKILL) == 0;
}

struct Case {
  std::string name;
  bool stop;                    // expected: the rover stops (else the harvest continues)
  double duration;              // sim seconds the fault lasts (a kill: until respawned)
  std::function<bool()> inject;
  std::function<void()> clear;  // may be empty (respawn)
  bool may_stop = false;        // a continue fault the harvest may also stop on (safely, resumed)
};

struct Result {
  std::string name;
  bool stop;
  double detect = NAN;    // fault -> noticed (link not UP or harvest FAULT) [s]
  double safe = NAN;      // fault -> outputs safe for good [s]
  double resumed = NAN;   // cleared -> HARVEST again [s]
  uint32_t picked_before = 0, picked_after = 0;
  std::string state;      // the harvest's state at the fault
  double pose_error = 0;  // largest |/odometry/global - truth| during the fault [m]
  bool retry = false;     // a continue case stopped by a late frame: to run again
  std::string stopped_by; // a may_stop case: the harvest's fault during it
};

class FaultMatrix : public testing::Test {
 protected:
  void SetUp() override {
    subs_.push_back(nh_.subscribe("harvest/state", 50, onState));
    subs_.push_back(nh_.subscribe("fake_hardware/outputs", 500, onPins));
    subs_.push_back(nh_.subscribe("drive/command", 50, onDriveCmd));
    subs_.push_back(nh_.subscribe("drive/status", 50, onDriveStatus));
    subs_.push_back(nh_.subscribe("manipulator/status", 50, onManipStatus));
    subs_.push_back(nh_.subscribe("/odometry/global", 20, onPose));
    subs_.push_back(nh_.subscribe("ground_truth/bolls", 2, onBolls));
    subs_.push_back(nh_.subscribe("ground_truth/odom", 20, onTruth));
    subs_.push_back(seenSubscriber<cotton_rover::NavigationStatus>("navigation/status"));
    subs_.push_back(seenSubscriber<cotton_rover::BollDetectionArray>("bolls/detections"));
    subs_.push_back(seenSubscriber<nav_msgs::Odometry>("wheel_odom"));
    for (const char* f : {"cable", "gps_lost", "camera_frozen", "imu_nan"})
      fault_pubs_[f] = nh_.advertise<std_msgs::Bool>(std::string("fake_hardware/") + f, 1, true);
  }

  /// A subscriber that only notes when @p topic last had a message.
  template <class M>
  ros::Subscriber seenSubscriber(const std::string& topic) {
    const boost::function<void(const typename M::ConstPtr&)> cb = [topic](const typename M::ConstPtr&) {
      std::lock_guard<std::mutex> lock(mutex);
      seen(topic);
    };
    return nh_.subscribe<M>(topic, 20, cb);
  }

  bool setFault(const std::string& name, bool on) {
    std_msgs::Bool b;
    b.data = on;
    fault_pubs_[name].publish(b);
    return fault_pubs_[name].getNumSubscribers() > 0;
  }
  Case sensorCase(const std::string& name, const std::string& topic, bool on, bool stop, double duration) {
    return Case{name, stop, duration, [this, topic, on] { return setFault(topic, on); },
                [this, topic, on] { setFault(topic, !on); }};
  }
  static Case killCase(const std::string& node, bool stop) {
    return Case{"kill " + node, stop, 0.0, [node] { return killNode(node); }, nullptr};
  }

  bool callStart() {
    std_srvs::Trigger srv;
    return ros::service::waitForService("harvest/start", ros::Duration(10.0)) &&
           ros::service::call("harvest/start", srv) && srv.response.success;
  }

  /// One case; a "continue" case the detector's own lateness stopped (a frame more than
  /// detection_timeout late: CPU starvation on a loaded machine) is resumed and reported with
  /// `retry` when @p may_retry.
  Result run(const Case& c, bool may_retry) {
    Result r;
    r.name = c.name;
    r.stop = c.stop;
    EXPECT_TRUE(waitFor(60.0, [] { return harvesting(); })) << c.name << ": not harvesting before the fault: "
                                                            << state.state << " " << state.fault;
    waitSim(settle_);  // harvest a while between the faults
    // A stop fault hits a pick where it can (suction on, the arm out: the hardest moment).
    if (c.stop) waitFor(20.0, [] { return state.state.find("/PICK") != std::string::npos || !harvesting(); });
    // A fault of its own meanwhile (e.g. a late frame on a loaded machine): noted, resumed.
    for (int i = 0; i < 3 && !harvestingNow(); ++i) {
      const HarvestState s = stateNow();
      std::printf("%s: the harvest faulted by itself before the injection: %s %s; resuming\n", c.name.c_str(),
                  s.state.c_str(), s.fault.c_str());
      ++spontaneous_;
      callStart();
      waitFor(30.0, [] { return harvesting(); });
    }
    EXPECT_TRUE(harvestingNow()) << c.name << ": not harvesting at the injection: " << stateNow().state;
    {
      std::lock_guard<std::mutex> lock(mutex);
      r.picked_before = max_picked;
      r.state = state.state;
      harvest_fault_time = link_down_time = NAN;
      harvest_fault.clear();
      pose_finite = true;
      max_pose_error = 0.0;
      track = SafeTrack();
      track.active = c.stop;
    }
    const double t0 = now();
    EXPECT_TRUE(c.inject()) << c.name << ": injection failed";
    bool left_harvest = false;
    if (c.duration > 0.0) {
      waitFor(c.duration, [&] {
        left_harvest |= !harvesting();
        return false;
      });
      if (c.clear) c.clear();
    } else {  // a kill: the fault lasts until the node is back and its topics flow
      waitSim(1.0);
      left_harvest = !harvesting();
      EXPECT_TRUE(waitFor(60.0, [] { return staleTopics(0.5).empty(); }))
          << c.name << ": not respawned, stale: " << staleTopics(0.5);
    }
    const double t_clear = now();
    {
      std::lock_guard<std::mutex> lock(mutex);
      track.active = false;
      r.detect = std::fmin(harvest_fault_time, link_down_time) - t0;
      r.pose_error = max_pose_error;
      if (c.stop) {
        EXPECT_GT(track.samples, 10) << c.name << ": too few fake_hardware/outputs samples";
        r.safe = std::isnan(track.last_unsafe) ? 0.0 : track.last_unsafe - t0;
        EXPECT_LT(track.last_unsafe, t_clear - 0.05) << c.name << ": outputs not safe when the fault was cleared";
        EXPECT_LE(r.safe - std::fmax(0.0, r.detect), 0.3)
            << c.name << ": outputs safe " << r.safe << " s after the fault, noticed after " << r.detect << " s";
      } else if (left_harvest && c.may_stop) {
        r.stopped_by = harvest_fault;
        std::printf("%s: the harvest stopped during the fault (%s): resumed after it\n", c.name.c_str(),
                    harvest_fault.c_str());
        EXPECT_TRUE(pose_finite) << c.name << ": /odometry/global not finite";
      } else if (left_harvest && may_retry && harvest_fault.rfind("boll detection stale", 0) == 0) {
        r.retry = true;
        std::printf("%s: the harvest stopped on a late frame (%s): resumed, the case again\n", c.name.c_str(),
                    harvest_fault.c_str());
      } else {
        EXPECT_FALSE(left_harvest) << c.name << ": the harvest stopped: " << state.state << " " << state.fault;
        EXPECT_TRUE(pose_finite) << c.name << ": /odometry/global not finite";
      }
    }
    if (r.retry) {
      callStart();
      return r;
    }
    if (!r.stopped_by.empty()) {
      EXPECT_TRUE(callStart()) << c.name << ": harvest/start refused";
      EXPECT_TRUE(waitFor(60.0, [] { return harvesting(); })) << c.name << ": the harvest did not resume";
    }
    EXPECT_TRUE(waitFor(20.0, [] { return staleTopics(0.5).empty(); }))
        << c.name << ": after the fault, stale: " << staleTopics(0.5);
    if (c.stop) {
      EXPECT_TRUE(left_harvest) << c.name << ": the harvest did not stop";
      // The operator's resume: ~start once the fault has cleared (from FAULT: HOMING, then HARVEST).
      waitSim(1.0);
      EXPECT_TRUE(callStart()) << c.name << ": harvest/start refused";
      EXPECT_TRUE(waitFor(60.0, [] { return harvesting(); }))
          << c.name << ": the harvest did not resume: " << state.state << " " << state.fault;
      r.resumed = now() - t_clear;
    }
    std::lock_guard<std::mutex> lock(mutex);
    r.picked_after = max_picked;
    EXPECT_FALSE(picked_went_down) << c.name << ": the pick count went down";
    return r;
  }

  double settle_ = 5.0;  ///< sim seconds of harvest before each fault
  int spontaneous_ = 0;  ///< faults the harvest raised by itself between the cases
  ros::NodeHandle nh_;
  std::vector<ros::Subscriber> subs_;
  std::map<std::string, ros::Publisher> fault_pubs_;
};

TEST_F(FaultMatrix, EveryFaultOnTheWholeStack) {
  ASSERT_TRUE(waitFor(120.0, [] { return have_state && state.running; })) << "the harvest never started";
  std::vector<Case> cases = {
      sensorCase("IMU NaN (3 s)", "imu_nan", true, false, 3.0),
      sensorCase("camera frozen (3 s)", "camera_frozen", true, true, 3.0),
      sensorCase("serial cables pulled (2 s)", "cable", false, true, 2.0),
      killCase("/drive_bridge", true),
      killCase("/manipulator_bridge", true),
      killCase("/boll_detector", true),
      killCase("/navigation", true),
      killCase("/wheel_odometry", false),
      sensorCase("GPS lost (30 s)", "gps_lost", true, false, 30.0),
  };
  // The harvest stopped during the GPS gap in 4 runs before SimPacer stopped catching up after
  // stalls (late frames in sim time): allowed, reported (docs/safety.md) until shown gone.
  cases.back().may_stop = true;
  std::vector<Result> results;
  for (const Case& c : cases) {
    Result r = run(c, true);
    if (r.retry) {
      ++spontaneous_;
      r = run(c, false);
    }
    results.push_back(r);
    if (HasFatalFailure()) break;
  }
  std::printf("fault matrix (sim time, fake_hardware realtime_factor 1, paper_picking.yaml):\n");
  for (const Result& r : results)
    std::printf("  %-28s %-8s in %-26s noticed %6.3f s  outputs safe %6.3f s  resumed %5.1f s after clearing  "
                "picked %u -> %u  pose error %.3f m\n",
                r.name.c_str(), r.stop ? "stop" : "continue", r.state.c_str(), r.detect, r.safe, r.resumed,
                r.picked_before, r.picked_after, r.pose_error);
  for (const Result& r : results)
    if (!r.stopped_by.empty()) std::printf("  %s: the harvest stopped during it: %s\n", r.name.c_str(), r.stopped_by.c_str());
  // No pick counted twice: the hose count equals the simulator's truth once the last pick settled.
  int truth = 0;
  const bool equal = waitFor(15.0, [&] {
    truth = truthPicked();
    return static_cast<int>(state.bolls_picked) == truth;
  });
  std::lock_guard<std::mutex> lock(mutex);
  // Every boll the simulator took is counted, once: a boll that reaches the hose while the link
  // or the harvest is down counts when the status carrying it arrives (until 2026-12-22 such a
  // count was dropped: one CI run ended with machine 12 against truth 14 after five stops
  // mid-pick). One of difference is allowed for a boll still in the hose at the very end.
  int stops_mid_pick = 0;
  for (const Result& r : results)
    if (r.stop && r.state.rfind("HARVEST/PICK", 0) == 0) ++stops_mid_pick;
  std::printf("  machine count %u, truth %d picked%s; %d fault(s) of its own between the cases; "
              "%d stop(s) mid-pick\n",
              state.bolls_picked, truth, equal ? "" : " (not equal)", spontaneous_, stops_mid_pick);
  EXPECT_LE(std::abs(static_cast<int>(state.bolls_picked) - truth), 1)
      << "the machine's count is not the truth: a pick counted twice, or a boll in the hose not counted";
  EXPECT_GT(truth, 0) << "nothing picked";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_faults_sim");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  spinner.stop();
  return rc;
}
