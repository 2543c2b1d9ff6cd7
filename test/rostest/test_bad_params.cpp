// Start fake_hardware with missing and with out-of-range parameters (on rostest's master):
// it must exit non-zero and its message must name the key and the allowed range.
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

std::string node() { return "rosrun cotton_rover fake_hardware"; }

}  // namespace

TEST(BadParams, MissingParametersAreNamed) {
  const Result r = run("timeout 20 " + node() + " __name:=fake_missing");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("missing parameter update_rate"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("missing parameter drive/geometry/front_length"), std::string::npos)
      << r.output;
}

TEST(BadParams, OutOfRangeValueIsNamedWithRange) {
  ros::NodeHandle nh;
  const std::string config = std::string(COTTON_ROVER_SOURCE_DIR) + "/config/fake_hardware.yaml";
  const Result load = run("rosparam load " + config + " /fake_bad");
  ASSERT_EQ(load.status, 0) << load.output;
  nh.setParam("/fake_bad/update_rate", 5000.0);
  const Result r = run("timeout 20 " + node() + " __name:=fake_bad");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("update_rate = 5000 is outside [10, 1000] Hz"), std::string::npos)
      << r.output;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_bad_params");
  return RUN_ALL_TESTS();
}
