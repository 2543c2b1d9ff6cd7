// The bridges against the fake hardware through sim.launch (hardware:=serial): every status
// comes from the emulated firmware over a pty and the bridge's link.  A drive command moves the
// rover with the link UP; HOME then MOVE put the manipulator at the commanded steps; a cut cable
// makes the bridge refuse motion within 0.3 s and motion needs a fresh command once it is back;
// upstream silence lets the firmware watchdog put the drive outputs in the safe state.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <mutex>
#include <set>
#include <string>

#include "cotton_rover/DriveCommand.h"
#include "cotton_rover/DriveStatus.h"
#include "cotton_rover/LinkStatus.h"
#include "cotton_rover/ManipulatorCommand.h"
#include "cotton_rover/ManipulatorStatus.h"

using cotton_rover::DriveCommand;
using cotton_rover::DriveStatus;
using cotton_rover::LinkStatus;
using cotton_rover::ManipulatorCommand;
using cotton_rover::ManipulatorStatus;

namespace {

std::mutex mutex;
DriveStatus drive_status;
ManipulatorStatus manip_status;
int drive_count = 0, manip_count = 0;
std::set<std::string> diagnostics_names;

void onDrive(const DriveStatus::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  drive_status = *m;
  ++drive_count;
}
void onManip(const ManipulatorStatus::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  manip_status = *m;
  ++manip_count;
}
void onDiagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& s : m->status) diagnostics_names.insert(s.name);
}
DriveStatus drive() {
  std::lock_guard<std::mutex> lock(mutex);
  return drive_status;
}
ManipulatorStatus manip() {
  std::lock_guard<std::mutex> lock(mutex);
  return manip_status;
}

/// Wait up to @p seconds of sim time (and at most 10x that in wall time) for @p done; the
/// optional @p each runs every 0.1 s of sim time (to keep publishing commands).
bool waitFor(double seconds, const std::function<bool()>& done,
             const std::function<void()>& each = nullptr) {
  const ros::Time until = ros::Time::now() + ros::Duration(seconds);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(seconds * 10 + 10);
  ros::Time next_each = ros::Time::now();
  while (ros::Time::now() < until && ros::WallTime::now() < deadline) {
    if (done()) return true;
    if (each && ros::Time::now() >= next_each) {
      each();
      next_each = ros::Time::now() + ros::Duration(0.1);
    }
    ros::WallDuration(0.002).sleep();
  }
  return done();
}

void waitSim(double seconds, const std::function<void()>& each = nullptr) {
  waitFor(seconds, [] { return false; }, each);
}

}  // namespace

class BridgeFakeHardware : public testing::Test {
 protected:
  void SetUp() override {
    drive_sub_ = nh_.subscribe("drive/status", 100, onDrive);
    manip_sub_ = nh_.subscribe("manipulator/status", 100, onManip);
    diag_sub_ = nh_.subscribe("/diagnostics", 20, onDiagnostics);
    drive_pub_ = nh_.advertise<DriveCommand>("drive/command", 10);
    manip_pub_ = nh_.advertise<ManipulatorCommand>("manipulator/command", 10);
    cable_pub_ = nh_.advertise<std_msgs::Bool>("fake_hardware/cable", 1, true);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
    while (ros::Time::now().isZero() && ros::WallTime::now() < deadline)
      ros::WallDuration(0.05).sleep();
    ASSERT_FALSE(ros::Time::now().isZero()) << "no /clock";
    // Commands are one-shot (a MOVE is published once): connect before sending any.
    while ((drive_pub_.getNumSubscribers() == 0 || manip_pub_.getNumSubscribers() == 0 ||
            cable_pub_.getNumSubscribers() == 0) &&
           ros::WallTime::now() < deadline)
      ros::WallDuration(0.05).sleep();
    ASSERT_GT(manip_pub_.getNumSubscribers(), 0u) << "manipulator_bridge not subscribed";
    ASSERT_GT(drive_pub_.getNumSubscribers(), 0u) << "drive_bridge not subscribed";
    ASSERT_GT(cable_pub_.getNumSubscribers(), 0u) << "fake_hardware not subscribed";
  }

  void sendDrive(bool enable, double swashplate) {
    DriveCommand c;
    c.header.stamp = ros::Time::now();
    c.enable = enable;
    c.throttle = 1.0;
    c.swashplate = swashplate;
    c.articulation = 0.0;
    drive_pub_.publish(c);
  }
  void sendManip(uint8_t action, uint32_t h_steps, int8_t h_dir, uint32_t v_steps, int8_t v_dir) {
    ManipulatorCommand c;
    c.header.stamp = ros::Time::now();
    c.action = action;
    c.horizontal_steps = h_steps;
    c.horizontal_direction = h_dir;
    c.vertical_steps = v_steps;
    c.vertical_direction = v_dir;
    manip_pub_.publish(c);
  }
  void cable(bool connected) {
    std_msgs::Bool b;
    b.data = connected;
    cable_pub_.publish(b);
  }

  ros::NodeHandle nh_;
  ros::Subscriber drive_sub_, manip_sub_, diag_sub_;
  ros::Publisher drive_pub_, manip_pub_, cable_pub_;
};

TEST_F(BridgeFakeHardware, LinksComeUpAndDriveCommandMovesTheRover) {
  ASSERT_TRUE(waitFor(10.0, [] { return drive().link.state == LinkStatus::STATE_UP; }))
      << "drive link state " << int(drive().link.state);
  ASSERT_TRUE(waitFor(10.0, [] { return manip().link.state == LinkStatus::STATE_UP; }))
      << "manipulator link state " << int(manip().link.state);
  waitSim(0.5);
  // No command yet: the bridge holds the drive in its safe state (enable = 0).
  const DriveStatus idle = drive();
  EXPECT_FALSE(idle.motion_allowed);
  EXPECT_EQ(idle.swashplate, 0.0f);
  EXPECT_EQ(idle.throttle, 0.0f);
  EXPECT_GT(idle.link.protocol_version, 0);
  EXPECT_GT(idle.link.frames_received, 10u);
  EXPECT_EQ(idle.link.frame_errors, 0u);

  const int ticks0 = idle.encoder_left_ticks;
  waitSim(4.0, [this] { sendDrive(true, 0.8); });
  const DriveStatus moving = drive();
  EXPECT_EQ(moving.link.state, LinkStatus::STATE_UP);
  EXPECT_EQ(moving.faults, 0) << "faults " << moving.faults;
  EXPECT_TRUE(moving.motion_allowed);
  EXPECT_NEAR(moving.swashplate, 0.8, 0.01);
  EXPECT_NEAR(moving.throttle, 1.0, 0.01);
  EXPECT_GT(moving.encoder_left_ticks - ticks0, 500);
  EXPECT_GT(moving.encoder_right_ticks - idle.encoder_right_ticks, 500);
  EXPECT_GT(moving.speed, 0.1f);
  EXPECT_TRUE(std::isfinite(moving.link.round_trip_latency));
  EXPECT_LT(moving.link.round_trip_latency, 0.1f);
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_TRUE(diagnostics_names.count("drive_bridge: drive link")) << "no drive diagnostics";
    EXPECT_TRUE(diagnostics_names.count("manipulator_bridge: manipulator link"))
        << "no manipulator diagnostics";
  }

  // Upstream silence: after command_timeout the bridge commands the safe state itself; the
  // first status showing safe outputs comes within 0.3 s (+ one 20 Hz status) of the last command.
  const ros::Time last = ros::Time::now();
  sendDrive(true, 0.8);
  ASSERT_TRUE(waitFor(3.0, [] {
    const DriveStatus s = drive();
    return !s.motion_allowed && s.swashplate == 0.0f && s.throttle == 0.0f;
  })) << "outputs never safe";
  const double safe_after = (drive().header.stamp - last).toSec();
  std::printf("upstream silence: drive outputs safe %.3f s after the last command\n", safe_after);
  EXPECT_LT(safe_after, 0.3 + 0.05) << "outputs safe " << safe_after << " s after the last command";
  EXPECT_EQ(drive().link.state, LinkStatus::STATE_UP);  // the link itself is fine
  EXPECT_FALSE(drive().motion_allowed);
}

TEST_F(BridgeFakeHardware, ManipulatorHomesAndMoves) {
  ASSERT_TRUE(waitFor(10.0, [] { return manip().link.state == LinkStatus::STATE_UP; }));
  sendManip(ManipulatorCommand::ACTION_HOME, 0, 0, 0, 0);
  ASSERT_TRUE(waitFor(15.0, [] { return manip().homed && !manip().busy; })) << "never homed";
  EXPECT_EQ(manip().horizontal_position_steps, 0);
  EXPECT_EQ(manip().vertical_position_steps, 0);
  EXPECT_TRUE(manip().horizontal_home_switch);

  sendManip(ManipulatorCommand::ACTION_MOVE, 2000, 1, 3000, 1);
  ASSERT_TRUE(waitFor(2.0, [] { return manip().busy; })) << "the move never started";
  ASSERT_TRUE(waitFor(10.0, [] { return !manip().busy; })) << "the move never finished";
  const ManipulatorStatus s = manip();
  EXPECT_EQ(s.horizontal_position_steps, 2000);
  EXPECT_EQ(s.vertical_position_steps, 3000);
  EXPECT_NEAR(s.horizontal_position, 0.30, 0.001);
  EXPECT_NEAR(s.vertical_position, 0.45, 0.001);
  EXPECT_EQ(s.faults, 0) << "faults " << s.faults;
  EXPECT_EQ(s.link.state, LinkStatus::STATE_UP);
}

TEST_F(BridgeFakeHardware, CutCableRefusesMotionWithin300msUntilAFreshCommand) {
  ASSERT_TRUE(waitFor(10.0, [] { return drive().link.state == LinkStatus::STATE_UP; }));
  auto send = [this] { sendDrive(true, 0.6); };
  ASSERT_TRUE(waitFor(5.0, [] { return drive().motion_allowed; }, send)) << "never moving";
  waitSim(1.0, send);
  ASSERT_TRUE(drive().motion_allowed);

  // Cut both cables while commands keep coming: the bridge's link goes STALE, FAULT_LINK is
  // published and motion is refused within 0.3 s; the manipulator's too.
  cable(false);
  const ros::Time cut = ros::Time::now();
  ASSERT_TRUE(waitFor(2.0, [] {
    const DriveStatus s = drive();
    return !s.motion_allowed && (s.faults & DriveStatus::FAULT_LINK);
  }, send)) << "motion still allowed after the cut";
  const DriveStatus refused = drive();
  std::printf("cable cut: bridge refuses motion (FAULT_LINK) %.3f s after the cut\n",
              (refused.header.stamp - cut).toSec());
  EXPECT_LT((refused.header.stamp - cut).toSec(), 0.3) << "refused after "
                                                       << (refused.header.stamp - cut).toSec();
  EXPECT_NE(refused.link.state, LinkStatus::STATE_UP);
  ASSERT_TRUE(waitFor(1.0, [] { return manip().faults & ManipulatorStatus::FAULT_LINK; }));
  EXPECT_NE(manip().link.state, LinkStatus::STATE_UP);
  waitSim(0.5, send);  // the firmware's watchdog trips meanwhile (no command reaches it)

  // Reconnect without fresh commands: the link comes back UP, the bridge keeps the drive in its
  // safe state (enable = 0) and nothing moves.
  cable(true);
  ASSERT_TRUE(waitFor(3.0, [] { return drive().link.state == LinkStatus::STATE_UP; }));
  waitSim(0.2);
  const DriveStatus back = drive();
  EXPECT_EQ(back.swashplate, 0.0f);
  EXPECT_EQ(back.throttle, 0.0f);
  EXPECT_FALSE(back.motion_allowed);
  EXPECT_GE(back.link.frames_received, refused.link.frames_received);

  // A fresh command (stamped after the link came back) restores motion.
  ASSERT_TRUE(waitFor(3.0, [] { return drive().motion_allowed; }, send)) << "motion not restored";
  EXPECT_NEAR(drive().swashplate, 0.6, 0.01);
  ASSERT_TRUE(waitFor(3.0, [] { return manip().link.state == LinkStatus::STATE_UP; }));
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_bridge_fake_hardware");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  spinner.stop();
  return rc;
}
