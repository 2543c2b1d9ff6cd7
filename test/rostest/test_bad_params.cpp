// Start field_sim with missing and with out-of-range parameters (on rostest's master): it must
// exit non-zero and its message must name the key and the allowed range.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace {

struct Result {
  int status = -1;
  std::string output;
};

Result run(const std::string& command) {
  Result r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  std::array<char, 512> buf;
  while (fgets(buf.data(), buf.size(), pipe)) r.output += buf.data();
  const int rc = pclose(pipe);
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return r;
}

const std::string kSource = COTTON_ROVER_SOURCE_DIR;
std::string node() { return "rosrun cotton_rover field_sim"; }

}  // namespace

TEST(BadParams, MissingParametersAreNamed) {
  const Result r = run("timeout 20 " + node() + " __name:=sim_missing");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("missing parameter realtime_factor"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("missing parameter publish_camera (expected true or false)"),
            std::string::npos)
      << r.output;
}

TEST(BadParams, OutOfRangeValueIsNamedWithRange) {
  ros::NodeHandle nh;
  const Result load = run("rosparam load " + kSource + "/config/field_sim.yaml /sim_bad");
  ASSERT_EQ(load.status, 0) << load.output;
  nh.setParam("/sim_bad/publish_period", 5.0);
  const Result r = run("timeout 20 " + node() + " __name:=sim_bad");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("publish_period = 5 is outside [0.0005, 0.1] s"), std::string::npos)
      << r.output;
}

TEST(BadParams, BadScenarioValueIsNamed) {
  ros::NodeHandle nh;
  const Result load = run("rosparam load " + kSource + "/config/field_sim.yaml /sim_scn");
  ASSERT_EQ(load.status, 0) << load.output;
  // A scenario with an out-of-range row count.
  const std::string bad = std::string(std::getenv("ROS_HOME") ? std::getenv("ROS_HOME") : "/tmp") +
                          "/bad_scenario.yaml";
  const Result copy = run("sed 's/^\\(  row_count:\\) *[0-9]*/\\1 -3/' " + kSource +
                          "/config/scenarios/paper_field.yaml > " + bad);
  ASSERT_EQ(copy.status, 0) << copy.output;
  nh.setParam("/sim_scn/scenario", bad);
  const Result r = run("timeout 20 " + node() + " __name:=sim_scn");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("field/row_count = -3 is outside"), std::string::npos) << r.output;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_bad_params");
  return RUN_ALL_TESTS();
}
