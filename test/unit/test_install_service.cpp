// scripts/install-service renders its systemd unit into a temporary root (never the machine's):
// rover.launch at boot, restarted, in the journal; --uninstall removes it; bad input refused.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace {

const std::string kScript = std::string(COTTON_ROVER_SOURCE_DIR) + "/scripts/install-service";

/// Run `args` through the script; the output (stdout + stderr) and the exit status.
int run(const std::string& args, std::string* output) {
  const std::string cmd = "PATH=/usr/bin:/bin " + kScript + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  std::string out;
  for (size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int status = pclose(p);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class InstallService : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/install_service_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    root_ = tmpl;
  }
  void TearDown() override { std::system(("rm -rf " + root_).c_str()); }
  std::string root_;
};

}  // namespace

TEST_F(InstallService, RendersTheUnitIntoARoot) {
  std::string out;
  ASSERT_EQ(run("--root " + root_ + " --user rover --setup /home/rover/ws/devel/setup.bash -- "
                "gps_device:=/dev/ttyUSB0 drive_port:=/dev/drive", &out), 0) << out;
  const std::string unit_path = root_ + "/etc/systemd/system/cotton-rover.service";
  const std::string unit = readFile(unit_path);
  ASSERT_FALSE(unit.empty()) << out;
  for (const char* line : {"User=rover", "Restart=always", "StandardOutput=journal", "StandardError=journal",
                           "WantedBy=multi-user.target", "After=network-online.target gpsd.service",
                           "KillSignal=SIGINT", "Environment=ROS_HOME=",
                           "ExecStart=/bin/bash -c 'source /home/rover/ws/devel/setup.bash && exec roslaunch "
                           "--screen cotton_rover rover.launch gps_device:=/dev/ttyUSB0 drive_port:=/dev/drive'"})
    EXPECT_NE(unit.find(line), std::string::npos) << line << "\n" << unit;
  struct stat st {};
  ASSERT_EQ(stat(unit_path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);

  ASSERT_EQ(run("--root " + root_ + " --uninstall", &out), 0) << out;
  EXPECT_NE(stat(unit_path.c_str(), &st), 0);
  EXPECT_EQ(run("--root " + root_ + " --uninstall", &out), 0) << out;  // twice is fine
}

TEST_F(InstallService, DryRunPrintsAndWritesNothing) {
  std::string out;
  ASSERT_EQ(run("--dry-run --user rover --setup /opt/ws/setup.bash --name field-rover", &out), 0) << out;
  EXPECT_NE(out.find("[Service]"), std::string::npos);
  EXPECT_NE(out.find("SyslogIdentifier=field-rover"), std::string::npos);
  struct stat st {};
  EXPECT_NE(stat((root_ + "/etc").c_str(), &st), 0);
}

TEST_F(InstallService, BadInputIsRefusedWithAMessage) {
  std::string out;
  EXPECT_NE(run("--root " + root_ + " --setup /x/setup.bash -- 'a;rm -rf /'", &out), 0);
  EXPECT_NE(out.find("cannot carry"), std::string::npos) << out;
  EXPECT_NE(run("--root " + root_ + " --setup relative/setup.bash", &out), 0);
  EXPECT_NE(out.find("absolute"), std::string::npos) << out;
  EXPECT_NE(run("--root " + root_ + " --name 'a b'", &out), 0);
  EXPECT_NE(run("--bogus", &out), 0);
  EXPECT_NE(out.find("unknown option"), std::string::npos) << out;
}
