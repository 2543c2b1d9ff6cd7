// The pre-flight on the simulated rover (preflight_sim.test): it passes, and the harvest's ~start
// is refused until it has passed, then accepted.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_srvs/Trigger.h>

#include <mutex>
#include <optional>
#include <string>

TEST(PreflightSim, PassesAndReleasesTheHarvest) {
  ros::NodeHandle nh;
  std::mutex m;
  diagnostic_msgs::DiagnosticArray::ConstPtr report;
  std::optional<bool> ok;
  auto s1 = nh.subscribe<diagnostic_msgs::DiagnosticArray>("preflight/report", 1, [&](const auto& r) {
    std::lock_guard<std::mutex> g(m);
    report = r;
  });
  auto s2 = nh.subscribe<std_msgs::Bool>("preflight/ok", 1, [&](const auto& b) {
    std::lock_guard<std::mutex> g(m);
    ok = b->data;
  });
  ros::AsyncSpinner spinner(2);
  spinner.start();

  ASSERT_TRUE(ros::service::waitForService("/harvest/start", ros::Duration(60.0)));
  bool had_result;
  {
    std::lock_guard<std::mutex> g(m);
    had_result = ok.has_value();
  }
  if (!had_result) {  // before the first table: refused (skipped on a machine so slow it already passed)
    std_srvs::Trigger t;
    ASSERT_TRUE(ros::service::call("/harvest/start", t));
    EXPECT_FALSE(t.response.success);
    EXPECT_NE(t.response.message.find("pre-flight not passed"), std::string::npos) << t.response.message;
  }

  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (ros::WallTime::now() < deadline) {
    {
      std::lock_guard<std::mutex> g(m);
      if (ok && *ok) break;
    }
    ros::WallDuration(0.2).sleep();
  }
  {
    std::lock_guard<std::mutex> g(m);
    ASSERT_TRUE(report);
    std::string rows;
    for (const auto& s : report->status) rows += s.name + " [" + std::to_string(s.level) + "] " + s.message + "\n";
    ASSERT_TRUE(ok && *ok) << rows;
    for (const auto& s : report->status) {
      // The simulator publishes no GPS time reference: the clock check may only warn.
      if (s.name == "preflight" || s.name == "preflight: system clock") continue;
      EXPECT_EQ(s.level, 0) << s.name << ": " << s.message;
    }
  }
  ros::WallDuration(0.5).sleep();  // the harvest node has the latched result
  std_srvs::Trigger t;
  ASSERT_TRUE(ros::service::call("/harvest/start", t));
  EXPECT_TRUE(t.response.success) << t.response.message;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_preflight_sim");
  return RUN_ALL_TESTS();
}
