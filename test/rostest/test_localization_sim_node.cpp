// The localization node on sim.launch: /odometry/local and /odometry/global at the configured
// frequency (counted over sim time), TF map -> odom -> base_link, and /odometry/global within
// 0.1 m of ground_truth/odom with the rover standing still and while a drive command
// (enable, throttle 1, swashplate 0.8, articulation 0 at 10 Hz for 5 s) moves it.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/NavSatFix.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <cmath>
#include <cstdio>
#include <deque>
#include <map>
#include <mutex>
#include <vector>

#include "cotton_rover/DriveCommand.h"
#include "cotton_rover/ModelParameters.h"

namespace {

std::mutex mutex;
std::vector<ros::Time> local_stamps, global_stamps;
std::deque<nav_msgs::Odometry> truth;   // ground_truth/odom, last 20 s
struct Pair {
  double stamp, error;
};
std::vector<Pair> errors;  // /odometry/global against the interpolated ground truth
std::string local_frame, global_frame;
int gps_odom_count = 0, filtered_count = 0, parameters_count = 0;
std::map<std::string, int> diagnostic_level;  // localization statuses by name
cotton_rover::ModelParameters last_parameters;

double dist(const geometry_msgs::Point& a, const geometry_msgs::Point& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                   (a.z - b.z) * (a.z - b.z));
}

std::deque<nav_msgs::Odometry> pending;  // /odometry/global waiting for the truth after it

/// Compare each /odometry/global with the ground truth interpolated at its stamp (truth at
/// 50 Hz; pairs more than 0.1 s apart are skipped).  Called with the mutex held.
void matchPending() {
  while (!pending.empty()) {
    const nav_msgs::Odometry& g = pending.front();
    if (truth.empty() || truth.back().header.stamp < g.header.stamp) {
      if (!truth.empty() && (truth.back().header.stamp - g.header.stamp).toSec() < -1.0)
        pending.pop_front();  // truth fell silent: give up on it
      return;
    }
    const nav_msgs::Odometry* before = nullptr;
    const nav_msgs::Odometry* after = nullptr;
    for (const auto& t : truth) {
      if (t.header.stamp <= g.header.stamp) before = &t;
      if (t.header.stamp >= g.header.stamp) {
        after = &t;
        break;
      }
    }
    if (before && after) {
      const double span = (after->header.stamp - before->header.stamp).toSec();
      if (span <= 0.1) {
        const double a = span > 0.0 ? (g.header.stamp - before->header.stamp).toSec() / span : 0.0;
        geometry_msgs::Point p;
        const auto& p0 = before->pose.pose.position;
        const auto& p1 = after->pose.pose.position;
        p.x = p0.x + a * (p1.x - p0.x);
        p.y = p0.y + a * (p1.y - p0.y);
        p.z = p0.z + a * (p1.z - p0.z);
        errors.push_back({g.header.stamp.toSec(), dist(p, g.pose.pose.position)});
      }
    }
    pending.pop_front();
  }
}

void onLocal(const nav_msgs::Odometry::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  local_stamps.push_back(m->header.stamp);
  local_frame = m->header.frame_id;
}

void onTruth(const nav_msgs::Odometry::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  truth.push_back(*m);
  while (!truth.empty() && (m->header.stamp - truth.front().header.stamp).toSec() > 20.0)
    truth.pop_front();
  matchPending();
}

void onGlobal(const nav_msgs::Odometry::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  global_stamps.push_back(m->header.stamp);
  global_frame = m->header.frame_id;
  pending.push_back(*m);
  matchPending();
}

void onGpsOdom(const nav_msgs::Odometry::ConstPtr&) {
  std::lock_guard<std::mutex> lock(mutex);
  ++gps_odom_count;
}
void onFiltered(const sensor_msgs::NavSatFix::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  if (std::isfinite(m->latitude) && std::isfinite(m->longitude)) ++filtered_count;
}
void onParameters(const cotton_rover::ModelParameters::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  ++parameters_count;
  last_parameters = *m;
}
void onDiagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& s : m->status)
    if (s.name.find("localization") != std::string::npos) diagnostic_level[s.name] = s.level;
}

double rate(const std::vector<ros::Time>& stamps, ros::Time from, ros::Time to) {
  std::lock_guard<std::mutex> lock(mutex);
  int n = 0;
  for (const auto& s : stamps) n += (s >= from && s < to);
  return n / (to - from).toSec();
}

/// Largest error over [from, to], the number of compared messages and the RMS.
double maxError(double from, double to, int* n, double* rms = nullptr, double* when = nullptr) {
  std::lock_guard<std::mutex> lock(mutex);
  double e = 0.0, sum2 = 0.0;
  *n = 0;
  for (const auto& p : errors)
    if (p.stamp >= from && p.stamp <= to) {
      if (p.error > e && when) *when = p.stamp - from;
      e = std::max(e, p.error);
      sum2 += p.error * p.error;
      ++*n;
    }
  if (rms) *rms = *n ? std::sqrt(sum2 / *n) : 0.0;
  return e;
}

bool waitSim(double seconds) {
  const ros::Time until = ros::Time::now() + ros::Duration(seconds);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(seconds * 10 + 10);
  while (ros::Time::now() < until && ros::WallTime::now() < deadline)
    ros::WallDuration(0.01).sleep();
  return ros::Time::now() >= until;
}

/// Wait (wall time) until `pred` or timeout.
template <class F>
bool waitFor(F pred, double wall_seconds) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(wall_seconds);
  while (ros::WallTime::now() < deadline) {
    if (pred()) return true;
    ros::WallDuration(0.02).sleep();
  }
  return pred();
}

}  // namespace

class LocalizationSim : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    nh_ = new ros::NodeHandle;
    subs_.push_back(nh_->subscribe("/odometry/local", 200, onLocal));
    subs_.push_back(nh_->subscribe("/odometry/global", 200, onGlobal));
    subs_.push_back(nh_->subscribe("ground_truth/odom", 200, onTruth));
    subs_.push_back(nh_->subscribe("/odometry/gps", 20, onGpsOdom));
    subs_.push_back(nh_->subscribe("/gps/filtered", 20, onFiltered));
    subs_.push_back(nh_->subscribe("localization/model_parameters", 5, onParameters));
    subs_.push_back(nh_->subscribe("/diagnostics", 20, onDiagnostics));
    tf_buffer_ = new tf2_ros::Buffer;
    tf_listener_ = new tf2_ros::TransformListener(*tf_buffer_);
    ASSERT_TRUE(waitFor([] { return !ros::Time::now().isZero(); }, 30.0)) << "no /clock";
    ASSERT_TRUE(waitFor(
        [] {
          std::lock_guard<std::mutex> lock(mutex);
          return !global_stamps.empty() && !truth.empty();
        },
        60.0))
        << "no /odometry/global or ground_truth/odom";
    // Let the global filter take in a few fixes (5 Hz) before comparing.
    waitSim(3.0);
  }

  static ros::NodeHandle* nh_;
  static std::vector<ros::Subscriber> subs_;
  static tf2_ros::Buffer* tf_buffer_;
  static tf2_ros::TransformListener* tf_listener_;
};
ros::NodeHandle* LocalizationSim::nh_ = nullptr;
std::vector<ros::Subscriber> LocalizationSim::subs_;
tf2_ros::Buffer* LocalizationSim::tf_buffer_ = nullptr;
tf2_ros::TransformListener* LocalizationSim::tf_listener_ = nullptr;

TEST_F(LocalizationSim, OdometryAtTheConfiguredFrequency) {
  double frequency = 0.0;
  ASSERT_TRUE(ros::param::get("/localization/frequency", frequency));
  const ros::Time from = ros::Time::now();
  ASSERT_TRUE(waitSim(4.0));
  const ros::Time to = ros::Time::now() - ros::Duration(0.2);
  const double local = rate(local_stamps, from, to), global = rate(global_stamps, from, to);
  std::printf("[ figures ] /odometry/local %.1f Hz, /odometry/global %.1f Hz (configured %.1f)\n",
              local, global, frequency);
  EXPECT_NEAR(local, frequency, 0.2 * frequency);
  EXPECT_NEAR(global, frequency, 0.2 * frequency);
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(local_frame, "odom");
  EXPECT_EQ(global_frame, "map");
}

TEST_F(LocalizationSim, TfMapOdomBaseLink) {
  std::string error;
  EXPECT_TRUE(tf_buffer_->canTransform("map", "odom", ros::Time(0), ros::Duration(2.0), &error))
      << error;
  EXPECT_TRUE(
      tf_buffer_->canTransform("odom", "base_link", ros::Time(0), ros::Duration(2.0), &error))
      << error;
  EXPECT_TRUE(
      tf_buffer_->canTransform("map", "base_link", ros::Time(0), ros::Duration(2.0), &error))
      << error;
  // The chain agrees with /odometry/global (both are the global estimate of base_link).
  const auto t = tf_buffer_->lookupTransform("map", "base_link", ros::Time(0));
  geometry_msgs::Point p;
  p.x = t.transform.translation.x;
  p.y = t.transform.translation.y;
  p.z = t.transform.translation.z;
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_FALSE(truth.empty());
  EXPECT_LT(dist(p, truth.back().pose.pose.position), 0.15);
}

TEST_F(LocalizationSim, GpsOutputsParametersAndDiagnosticsPerSensor) {
  EXPECT_TRUE(waitFor(
      [] {
        std::lock_guard<std::mutex> lock(mutex);
        return gps_odom_count > 0 && filtered_count > 0 && parameters_count > 0 &&
               diagnostic_level.size() >= 4;
      },
      10.0));
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_GT(gps_odom_count, 0);
  EXPECT_GT(filtered_count, 0);
  EXPECT_GT(parameters_count, 0);
  EXPECT_TRUE(last_parameters.enabled);  // config/localization.yaml switches it on
  EXPECT_EQ(diagnostic_level.size(), 4u);  // imu0, imu1, odom0, gps0
  for (const auto& d : diagnostic_level) {
    std::printf("[ figures ] diagnostic \"%s\" level %d\n", d.first.c_str(), d.second);
    EXPECT_EQ(d.second, diagnostic_msgs::DiagnosticStatus::OK) << d.first;
  }
}

TEST_F(LocalizationSim, GlobalWithin10cmOfTruthStandingStill) {
  const double from = ros::Time::now().toSec();
  ASSERT_TRUE(waitSim(3.0));
  int n = 0;
  double rms = 0.0;
  const double e = maxError(from, ros::Time::now().toSec(), &n, &rms);
  std::printf("[ figures ] standing still: |global - truth| max %.4f m, RMS %.4f m over %d "
              "messages\n", e, rms, n);
  EXPECT_GT(n, 50);
  EXPECT_LT(e, 0.1);
}

TEST_F(LocalizationSim, GlobalWithin10cmOfTruthDriving) {
  ros::Publisher pub = nh_->advertise<cotton_rover::DriveCommand>("drive/command", 10);
  ASSERT_TRUE(waitFor([&] { return pub.getNumSubscribers() > 0; }, 10.0));
  geometry_msgs::Point start;
  {
    std::lock_guard<std::mutex> lock(mutex);
    start = truth.back().pose.pose.position;
  }
  const double from = ros::Time::now().toSec();
  const ros::Time until = ros::Time::now() + ros::Duration(5.0);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (ros::Time::now() < until && ros::WallTime::now() < deadline) {
    cotton_rover::DriveCommand c;
    c.header.stamp = ros::Time::now();
    c.enable = true;
    c.throttle = 1.0;
    c.swashplate = 0.8;
    c.articulation = 0.0;
    pub.publish(c);
    waitSim(0.1);
  }
  cotton_rover::DriveCommand stop;
  stop.header.stamp = ros::Time::now();
  pub.publish(stop);
  waitSim(1.0);
  int n = 0;
  double rms = 0.0, when = 0.0;
  const double e = maxError(from, ros::Time::now().toSec(), &n, &rms, &when);
  double moved = 0.0;
  {
    std::lock_guard<std::mutex> lock(mutex);
    moved = dist(start, truth.back().pose.pose.position);
  }
  std::printf("[ figures ] driving: |global - truth| max %.4f m (%.2f s after the first "
              "command), RMS %.4f m over %d messages, %.2f m driven\n", e, when, rms, n, moved);
  EXPECT_GT(moved, 0.5) << "the rover did not move";
  EXPECT_GT(n, 100);
  EXPECT_LT(e, 0.1) << "over " << moved << " m";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_localization_sim");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int r = RUN_ALL_TESTS();
  ros::shutdown();
  return r;
}
