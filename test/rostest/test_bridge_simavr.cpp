// drive_bridge and manipulator_bridge against the real firmware images running in simavr
// (firmware/simavr/simavr_harness, simulated time tracking wall time).  The harness's line
// commands set the inputs (e-stop loop, pot, encoder edges, limit switches) and read the outputs
// (servo pulses, relays, STEP pulse counts); the bridges are the nodes of rover.launch.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <mutex>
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

/// One simavr_harness process: line commands on its stdin, one reply line each on its stdout.
class Harness {
 public:
  Harness(const std::string& exe, const std::string& elf, const std::string& link) {
    int in[2], out[2];
    if (pipe(in) != 0 || pipe(out) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(in[0], 0);
      dup2(out[1], 1);
      close(in[1]);
      close(out[0]);
      execl(exe.c_str(), exe.c_str(), "-l", link.c_str(), elf.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    close(in[0]);
    close(out[1]);
    to_ = fdopen(in[1], "w");
    from_ = fdopen(out[0], "r");
    for (std::string l = line(); !l.empty(); l = line())
      if (l == "ready") {
        ready_ = true;
        break;
      }
  }
  ~Harness() { stop(); }
  bool ready() const { return ready_; }
  /// Quit the harness: its pty vanishes (the bridge sees the port go away).
  void stop() {
    if (pid_ <= 0) return;
    std::fprintf(to_, "quit\n");
    std::fflush(to_);
    int st = 0;
    waitpid(pid_, &st, 0);
    std::fclose(to_);
    std::fclose(from_);
    pid_ = -1;
  }
  std::string cmd(const std::string& c) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::fprintf(to_, "%s\n", c.c_str());
    std::fflush(to_);
    return line();
  }
  /// Integer after "key=" (or the last word) of a reply.
  long value(const std::string& c, const std::string& key = "") {
    const std::string r = cmd(c);
    if (key.empty()) return std::strtol(r.substr(r.rfind(' ') + 1).c_str(), nullptr, 10);
    const size_t p = r.find(key + "=");
    return p == std::string::npos ? -1 : std::strtol(r.c_str() + p + key.size() + 1, nullptr, 10);
  }

 private:
  std::string line() {
    char buf[512];
    if (!from_ || !std::fgets(buf, sizeof(buf), from_)) return "";
    std::string s(buf);
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    return s;
  }
  pid_t pid_ = -1;
  FILE* to_ = nullptr;
  FILE* from_ = nullptr;
  bool ready_ = false;
  std::mutex mutex_;
};

std::string firmwareDir() {
  const char* ws = std::getenv("COTTON_WS");
  return std::string(ws ? ws : COTTON_ROVER_SOURCE_DIR "/.ws") + "/firmware";
}

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

std::mutex mutex;
DriveStatus drive_status;
ManipulatorStatus manip_status;

void onDrive(const DriveStatus::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  drive_status = *m;
}
void onManip(const ManipulatorStatus::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  manip_status = *m;
}
DriveStatus drive() {
  std::lock_guard<std::mutex> lock(mutex);
  return drive_status;
}
ManipulatorStatus manip() {
  std::lock_guard<std::mutex> lock(mutex);
  return manip_status;
}

/// Wait up to @p seconds (wall time) for @p done; @p each runs every @p period seconds.
bool waitFor(double seconds, const std::function<bool()>& done,
             const std::function<void()>& each = nullptr, double period = 0.05) {
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(seconds);
  ros::WallTime next_each = ros::WallTime::now();
  while (ros::WallTime::now() < until) {
    if (done()) return true;
    if (each && ros::WallTime::now() >= next_each) {
      each();
      next_each = ros::WallTime::now() + ros::WallDuration(period);
    }
    ros::WallDuration(0.002).sleep();
  }
  return done();
}

void waitWall(double seconds, const std::function<void()>& each = nullptr) {
  waitFor(seconds, [] { return false; }, each);
}

std::unique_ptr<Harness> drive_sim, manip_sim;

}  // namespace

class BridgeSimavr : public testing::Test {
 protected:
  void SetUp() override {
    if (!drive_sim || !manip_sim) GTEST_SKIP() << "no simavr harness in " << firmwareDir();
    drive_sub_ = nh_.subscribe("drive/status", 100, onDrive);
    manip_sub_ = nh_.subscribe("manipulator/status", 100, onManip);
    drive_pub_ = nh_.advertise<DriveCommand>("drive/command", 10);
    manip_pub_ = nh_.advertise<ManipulatorCommand>("manipulator/command", 10);
    ASSERT_TRUE(waitFor(20.0, [this] {
      return drive_pub_.getNumSubscribers() > 0 && manip_pub_.getNumSubscribers() > 0;
    })) << "bridges not subscribed";
  }
  void sendDrive(double throttle, double swashplate) {
    DriveCommand c;
    c.header.stamp = ros::Time::now();
    c.enable = true;
    c.throttle = throttle;
    c.swashplate = swashplate;
    c.articulation = 0.0;
    drive_pub_.publish(c);
    last_drive_ = ros::WallTime::now();
  }
  void sendManip(uint8_t action, uint32_t h, int8_t hd, uint32_t v, int8_t vd, bool tools) {
    ManipulatorCommand c;
    c.header.stamp = ros::Time::now();
    c.action = action;
    c.horizontal_steps = h;
    c.horizontal_direction = hd;
    c.vertical_steps = v;
    c.vertical_direction = vd;
    c.max_speed = 1.0;
    c.vacuum = tools;
    c.brush = tools;
    manip_pub_.publish(c);
  }

  ros::NodeHandle nh_;
  ros::Subscriber drive_sub_, manip_sub_;
  ros::Publisher drive_pub_, manip_pub_;
  ros::WallTime last_drive_;
};

TEST_F(BridgeSimavr, DriveFirmwareFollowsTheBridgeAndItsWatchdogStopsIt) {
  ASSERT_TRUE(waitFor(15.0, [] { return drive().link.state == LinkStatus::STATE_UP; }))
      << "drive link state " << int(drive().link.state);
  const DriveStatus idle = drive();
  EXPECT_FALSE(idle.motion_allowed);
  EXPECT_EQ(drive_sim->value("ocr1", "a_us"), 1000) << "throttle servo not at idle";
  EXPECT_EQ(drive_sim->value("ocr1", "b_us"), 1500) << "swashplate servo not neutral";
  EXPECT_GE(idle.link.protocol_version, 1);

  // A command: the firmware's servo pulses and its status follow (1000 + 500 us, 1500 + 0.4*500).
  auto send = [this] { sendDrive(0.5, 0.4); };
  ASSERT_TRUE(waitFor(3.0, [] { return drive().motion_allowed; }, send)) << "faults "
                                                                         << drive().faults;
  waitWall(0.3, send);
  DriveStatus s = drive();
  EXPECT_EQ(s.faults, 0) << "faults " << s.faults;
  EXPECT_NEAR(s.throttle, 0.5, 0.002);
  EXPECT_NEAR(s.swashplate, 0.4, 0.002);
  EXPECT_EQ(s.articulation_relay, 0);
  EXPECT_NEAR(s.articulation, 0.0, 0.01);
  EXPECT_EQ(drive_sim->value("ocr1", "a_us"), 1500);
  EXPECT_EQ(drive_sim->value("ocr1", "b_us"), 1700);
  EXPECT_TRUE(std::isfinite(s.link.round_trip_latency));
  EXPECT_EQ(s.link.frame_errors, 0u);

  // Encoder edges on the firmware's interrupt pins reach drive/status.
  const int left0 = s.encoder_left_ticks, right0 = s.encoder_right_ticks;
  drive_sim->cmd("quad E4 E5 400 8000");  // 50 ms of edges; one generator at a time
  waitWall(0.15, send);
  drive_sim->cmd("quad D3 D2 -200 8000");
  ASSERT_TRUE(waitFor(1.0, [left0, right0] {
    return drive().encoder_left_ticks - left0 == 400 && drive().encoder_right_ticks - right0 == -200;
  }, send)) << "encoders " << drive().encoder_left_ticks - left0 << " / "
            << drive().encoder_right_ticks - right0;

  // Upstream silence: after command_timeout the bridge commands the safe state, and the real
  // firmware puts the servos there within 0.3 s of the last upstream command.  (Silence on the
  // serial line itself trips the firmware watchdog: `make -C firmware sim-test`, and the
  // vanished-port case below.)
  send();
  const ros::WallTime last = last_drive_;
  ASSERT_TRUE(waitFor(2.0, [] {
    return drive_sim->value("ocr1", "a_us") == 1000 && drive_sim->value("ocr1", "b_us") == 1500;
  })) << "firmware outputs never safe";
  const double safe_after = (ros::WallTime::now() - last).toSec();
  std::printf("simavr drive: servos safe %.3f s after the last upstream command\n", safe_after);
  EXPECT_LT(safe_after, 0.3 + 0.03);
  ASSERT_TRUE(waitFor(0.5, [] { return !drive().motion_allowed; }));
  EXPECT_EQ(drive().swashplate, 0.0f);

  // A fresh command brings motion back.
  ASSERT_TRUE(waitFor(2.0, [] { return drive().motion_allowed; }, send));
  EXPECT_EQ(drive_sim->value("ocr1", "a_us"), 1500);

  // The port vanishes (controller unplugged): FAULT_LINK and no motion at once.
  drive_sim->stop();
  const ros::WallTime gone = ros::WallTime::now();
  ASSERT_TRUE(waitFor(2.0, [] {
    const DriveStatus d = drive();
    return (d.faults & DriveStatus::FAULT_LINK) && !d.motion_allowed;
  }, send)) << "no FAULT_LINK after the port vanished";
  const double refused_after = (ros::WallTime::now() - gone).toSec();
  std::printf("simavr drive: FAULT_LINK %.3f s after the port vanished\n", refused_after);
  EXPECT_LT(refused_after, 0.3);
  EXPECT_EQ(drive().link.state, LinkStatus::STATE_DOWN);
}

TEST_F(BridgeSimavr, ManipulatorFirmwareHomesMovesAndSwitchesTools) {
  ASSERT_TRUE(waitFor(15.0, [] { return manip().link.state == LinkStatus::STATE_UP; }))
      << "manipulator link state " << int(manip().link.state);

  // Before homing a MOVE is rejected by the controller (NOT_HOMED).
  sendManip(ManipulatorCommand::ACTION_MOVE, 100, 1, 0, 0, false);
  ASSERT_TRUE(waitFor(2.0, [] { return (manip().faults & ManipulatorStatus::FAULT_NOT_HOMED) != 0; }))
      << "faults " << manip().faults;

  // HOME: both axes run towards their home switches; pressing them zeroes the positions.
  sendManip(ManipulatorCommand::ACTION_HOME, 0, 0, 0, 0, false);
  ASSERT_TRUE(waitFor(2.0, [] { return manip().busy && manip().vertical_position_steps < 0; }))
      << "not homing";
  manip_sim->cmd("pin C5 1");
  manip_sim->cmd("pin C3 1");
  ASSERT_TRUE(waitFor(2.0, [] { return manip().homed && !manip().busy; })) << "never homed";
  manip_sim->cmd("pin C5 0");
  manip_sim->cmd("pin C3 0");
  EXPECT_EQ(manip().horizontal_position_steps, 0);
  EXPECT_EQ(manip().vertical_position_steps, 0);

  // MOVE +1000 / +2000 steps with vacuum and brush: exact STEP pulses, DIR high, relays on.
  const long h0 = manip_sim->value("count A4"), v0 = manip_sim->value("count A6");
  sendManip(ManipulatorCommand::ACTION_MOVE, 1000, 1, 2000, 1, true);
  ASSERT_TRUE(waitFor(2.0, [] { return manip().busy; })) << "the move never started";
  ASSERT_TRUE(waitFor(5.0, [] { return !manip().busy; })) << "the move never finished";
  waitWall(0.1);
  const ManipulatorStatus s = manip();
  EXPECT_EQ(s.horizontal_position_steps, 1000);
  EXPECT_EQ(s.vertical_position_steps, 2000);
  EXPECT_NEAR(s.horizontal_position, 0.15, 0.001);
  EXPECT_NEAR(s.vertical_position, 0.30, 0.001);
  EXPECT_EQ(manip_sim->value("count A4") - h0, 1000);
  EXPECT_EQ(manip_sim->value("count A6") - v0, 2000);
  EXPECT_EQ(manip_sim->value("get A5"), 1);
  EXPECT_EQ(manip_sim->value("get A7"), 1);
  EXPECT_TRUE(s.vacuum);
  EXPECT_TRUE(s.brush);
  EXPECT_EQ(manip_sim->value("get G1"), 1) << "vacuum relay";
  EXPECT_EQ(manip_sim->value("get G0"), 1) << "brush";
  EXPECT_EQ(s.faults, 0) << "faults " << s.faults;

  // The port vanishes: FAULT_LINK at once.
  manip_sim->stop();
  ASSERT_TRUE(waitFor(0.3, [] { return (manip().faults & ManipulatorStatus::FAULT_LINK) != 0; }));
  EXPECT_EQ(manip().link.state, LinkStatus::STATE_DOWN);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_bridge_simavr");
  ros::NodeHandle pnh("~");
  std::string drive_port, manip_port;
  pnh.getParam("drive_port", drive_port);
  pnh.getParam("manipulator_port", manip_port);
  const std::string dir = firmwareDir();
  if (exists(dir + "/simavr_harness") && !drive_port.empty() && !manip_port.empty()) {
    drive_sim = std::make_unique<Harness>(dir + "/simavr_harness", dir + "/drive_controller.elf",
                                          drive_port);
    manip_sim = std::make_unique<Harness>(dir + "/simavr_harness",
                                          dir + "/manipulator_controller.elf", manip_port);
    if (!drive_sim->ready() || !manip_sim->ready()) {
      std::fprintf(stderr, "simavr harness did not start\n");
      return 1;
    }
    drive_sim->cmd("pin C0 0");    // e-stop loop closed
    drive_sim->cmd("adc 0 2500");  // articulation pot at the centre
    for (const char* pin : {"C0", "C5", "C4", "C3", "C2"}) manip_sim->cmd(std::string("pin ") + pin + " 0");
  }
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  spinner.stop();
  drive_sim.reset();
  manip_sim.reset();
  return rc;
}
