// rover.launch on a machine with no sensors and no controllers (preflight_bare.test): the
// pre-flight FAILs naming every missing part, the harvest refuses to start with that reason, and
// no command moves anything.
#include <cotton_rover/DriveCommand.h>
#include <cotton_rover/ManipulatorCommand.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_srvs/Trigger.h>

#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace {

struct Listener {
  std::mutex m;
  diagnostic_msgs::DiagnosticArray::ConstPtr report;
  std::optional<bool> ok;
  std::vector<cotton_rover::DriveCommand> drive;
  std::vector<cotton_rover::ManipulatorCommand> manip;
};

}  // namespace

TEST(PreflightBare, NamesEveryMissingPartAndBlocksTheHarvest) {
  ros::NodeHandle nh;
  Listener l;
  auto s1 = nh.subscribe<diagnostic_msgs::DiagnosticArray>("preflight/report", 1, [&](const auto& m) {
    std::lock_guard<std::mutex> g(l.m);
    l.report = m;
  });
  auto s2 = nh.subscribe<std_msgs::Bool>("preflight/ok", 1, [&](const auto& m) {
    std::lock_guard<std::mutex> g(l.m);
    l.ok = m->data;
  });
  auto s3 = nh.subscribe<cotton_rover::DriveCommand>("drive/command", 100, [&](const auto& m) {
    std::lock_guard<std::mutex> g(l.m);
    l.drive.push_back(*m);
  });
  auto s4 = nh.subscribe<cotton_rover::ManipulatorCommand>("manipulator/command", 100, [&](const auto& m) {
    std::lock_guard<std::mutex> g(l.m);
    l.manip.push_back(*m);
  });
  ros::AsyncSpinner spinner(2);
  spinner.start();

  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (ros::WallTime::now() < deadline) {
    {
      std::lock_guard<std::mutex> g(l.m);
      if (l.report && l.ok) break;
    }
    ros::WallDuration(0.2).sleep();
  }
  std::unique_lock<std::mutex> g(l.m);
  ASSERT_TRUE(l.report) << "no preflight/report";
  ASSERT_TRUE(l.ok.has_value());
  EXPECT_FALSE(*l.ok);
  ASSERT_FALSE(l.report->status.empty());
  const auto& summary = l.report->status.front();
  EXPECT_EQ(summary.name, "preflight");
  EXPECT_EQ(summary.level, 2);
  std::map<std::string, int> level;
  std::string failed;
  for (const auto& s : l.report->status) {
    level[s.name] = s.level;
    if (s.level == 2) failed += s.name + "\n";
  }
  for (const char* part : {"/imu_link1/data", "/imu_link2/data", "/gps/fix", "camera/left/image_raw",
                           "camera/right/image_raw", "camera/left/camera_info", "camera/right/camera_info",
                           "gps fix quality", "drive link", "manipulator link", "distance to path start"}) {
    EXPECT_NE(failed.find(part), std::string::npos) << part << " not among the FAILs:\n" << failed;
    EXPECT_NE(summary.message.find(part), std::string::npos) << part << " not in the reason " << summary.message;
  }
  // The robot model is there: TF from base_link to every sensor; the shipped path is valid.
  for (const char* frame : {"imu1_link", "imu2_link", "gps_link", "camera_left_optical_frame", "manipulator_link"})
    EXPECT_EQ(level["preflight: tf base_link -> " + std::string(frame)], 0) << frame;
  EXPECT_EQ(level["preflight: path"], 0);

  g.unlock();
  ASSERT_TRUE(ros::service::waitForService("/harvest/start", ros::Duration(30.0)));
  std_srvs::Trigger t;
  ASSERT_TRUE(ros::service::call("/harvest/start", t));
  EXPECT_FALSE(t.response.success);
  EXPECT_NE(t.response.message.find("pre-flight not passed"), std::string::npos) << t.response.message;
  EXPECT_NE(t.response.message.find("drive link"), std::string::npos) << t.response.message;
  ros::WallDuration(2.0).sleep();
  g.lock();

  for (const auto& m : l.drive) EXPECT_FALSE(m.enable && (m.throttle > 0.0f || m.swashplate != 0.0f));
  for (const auto& m : l.manip) {
    EXPECT_NE(m.action, cotton_rover::ManipulatorCommand::ACTION_MOVE);
    EXPECT_FALSE(m.vacuum);
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_preflight_bare");
  return RUN_ALL_TESTS();
}
