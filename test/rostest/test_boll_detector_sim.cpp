// boll_detector_sim.test: boll_detector on the simulator's stereo stream while the rover drives
// slowly over the picking row.  Every detection with a stereo position is compared with the
// simulator's ground truth: the true manipulator_link pose (ground_truth/odom x the mount from
// TF) maps it into the map frame, where the closest true boll must be within a few centimetres;
// and the tracker gives each real boll one id.
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <vector>

#include <Eigen/Geometry>

#include "cotton_rover/BollDetectionArray.h"
#include "cotton_rover/BollTruthArray.h"
#include "cotton_rover/DriveStatus.h"
#include "cotton_rover/NavigationCommand.h"
#include "cotton_rover/NavigationStatus.h"

using cotton_rover::BollDetectionArray;
using cotton_rover::BollTruthArray;

namespace {

std::mutex mutex;
std::deque<nav_msgs::Odometry> truth_poses;  // recent ground_truth/odom
BollTruthArray bolls;
std::vector<BollDetectionArray> frames;
bool have_drive = false;
uint8_t nav_state = 255;

bool waitFor(const std::function<bool()>& done, double wall_seconds) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(wall_seconds);
  while (ros::ok() && ros::WallTime::now() < end) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (done()) return true;
    }
    ros::WallDuration(0.05).sleep();
  }
  std::lock_guard<std::mutex> lock(mutex);
  return done();
}

Eigen::Isometry3d poseAt(const ros::Time& stamp, bool& ok) {
  // Closest truth sample (50 Hz) to the frame stamp.
  ok = false;
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  double best = 1e9;
  for (const auto& m : truth_poses) {
    const double dt = std::fabs((m.header.stamp - stamp).toSec());
    if (dt < best) {
      best = dt;
      const auto& p = m.pose.pose;
      out = Eigen::Isometry3d::Identity();
      out.linear() = Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z)
                         .toRotationMatrix();
      out.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
    }
  }
  ok = best <= 0.011;
  return out;
}

}  // namespace

void onTruth(const nav_msgs::Odometry::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  truth_poses.push_back(*m);
  while (truth_poses.size() > 400) truth_poses.pop_front();
}
void onBolls(const BollTruthArray::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  bolls = *m;
}

TEST(BollDetectorSim, BollsInViewComeOutAtTheirTruePositions) {
  ros::NodeHandle nh;
  tf2_ros::Buffer tf_buffer;
  tf2_ros::TransformListener tf_listener(tf_buffer);
  std::vector<double> errors;
  std::map<uint32_t, std::set<uint32_t>> truth_of_track;  // track id -> true bolls matched
  std::map<uint32_t, std::set<uint32_t>> tracks_of_truth;  // true boll -> track ids
  std::map<uint32_t, std::map<uint32_t, int>> detections_of;  // true boll -> track id -> detections
  std::map<uint32_t, std::pair<double, double>> span_of;       // track id -> first, last stamp [s]
  size_t with_position = 0, unmatched = 0;
  Eigen::Isometry3d base_from_manip = Eigen::Isometry3d::Identity();

  ros::Subscriber s1 = nh.subscribe("ground_truth/odom", 200, onTruth);
  ros::Subscriber s2 = nh.subscribe("ground_truth/bolls", 2, onBolls);
  ros::Subscriber s3 = nh.subscribe<BollDetectionArray>(
      "bolls/detections", 20, [&](const BollDetectionArray::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        frames.push_back(*m);
      });
  ros::Subscriber s4 = nh.subscribe<cotton_rover::DriveStatus>(
      "drive/status", 5, [&](const cotton_rover::DriveStatus::ConstPtr&) {
        std::lock_guard<std::mutex> lock(mutex);
        have_drive = true;
      });
  ros::Subscriber s5 = nh.subscribe<cotton_rover::NavigationStatus>(
      "navigation/status", 5, [&](const cotton_rover::NavigationStatus::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        nav_state = m->state;
      });
  ros::Publisher nav_pub = nh.advertise<cotton_rover::NavigationCommand>("navigation/command", 1, true);

  ASSERT_TRUE(waitFor([] { return !bolls.bolls.empty() && !truth_poses.empty(); }, 60.0))
      << "no ground truth from the simulator";
  ASSERT_TRUE(waitFor([] { return !frames.empty(); }, 60.0)) << "no bolls/detections";
  geometry_msgs::TransformStamped mount;
  try {
    mount = tf_buffer.lookupTransform("base_link", frames.front().header.frame_id, ros::Time(0),
                                      ros::Duration(5.0));
  } catch (const tf2::TransformException& e) {
    FAIL() << "no TF base_link <- " << frames.front().header.frame_id << ": " << e.what();
  }
  base_from_manip.translation() =
      Eigen::Vector3d(mount.transform.translation.x, mount.transform.translation.y, mount.transform.translation.z);
  base_from_manip.linear() = Eigen::Quaterniond(mount.transform.rotation.w, mount.transform.rotation.x,
                                                mount.transform.rotation.y, mount.transform.rotation.z)
                                 .toRotationMatrix();

  // FOLLOW once the navigator has a drive status (re-sent until it follows).
  cotton_rover::NavigationCommand follow;
  follow.command = cotton_rover::NavigationCommand::FOLLOW;
  follow.max_speed = 0.15;
  ASSERT_TRUE(waitFor([] { return have_drive; }, 30.0)) << "no drive/status";
  ASSERT_TRUE(waitFor(
      [&] {
        if (nav_state == cotton_rover::NavigationStatus::FOLLOWING) return true;
        follow.header.stamp = ros::Time::now();
        nav_pub.publish(follow);
        return false;
      },
      30.0))
      << "navigation does not follow (state " << int(nav_state) << ")";
  {
    std::lock_guard<std::mutex> lock(mutex);
    frames.clear();  // count the frames while driving
  }

  // Drive over the first metres of the row.
  ASSERT_TRUE(waitFor([] { return frames.size() >= 120; }, 120.0)) << "only " << frames.size() << " frames";
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& f : frames) {
    bool ok = false;
    const Eigen::Isometry3d map_from_base = poseAt(f.header.stamp, ok);
    if (!ok) continue;
    for (const auto& d : f.detections) {
      if (!d.position_valid || d.id == 0) continue;
      ++with_position;
      const Eigen::Vector3d p =
          map_from_base * base_from_manip * Eigen::Vector3d(d.position.x, d.position.y, d.position.z);
      double best = 1e9;
      uint32_t best_id = 0;
      for (const auto& b : bolls.bolls) {
        const double e = (Eigen::Vector3d(b.position.x, b.position.y, b.position.z) - p).norm();
        if (e < best) {
          best = e;
          best_id = b.id;
        }
      }
      if (best > 0.06) {
        ++unmatched;
        continue;
      }
      errors.push_back(best);
      truth_of_track[d.id].insert(best_id);
      tracks_of_truth[best_id].insert(d.id);
      ++detections_of[best_id][d.id];
      const double t = f.header.stamp.toSec();
      auto sp = span_of.emplace(d.id, std::make_pair(t, t)).first;
      sp->second.first = std::min(sp->second.first, t);
      sp->second.second = std::max(sp->second.second, t);
    }
  }
  ASSERT_GT(errors.size(), 100u) << "too few detections with a position";
  std::sort(errors.begin(), errors.end());
  const double median = errors[errors.size() / 2];
  const double p90 = errors[errors.size() * 9 / 10];
  size_t one_to_one = 0;
  for (const auto& t : tracks_of_truth) one_to_one += t.second.size() == 1;
  for (const auto& [boll, ids] : detections_of) {
    if (ids.size() < 2) continue;
    std::printf("  boll %u: track ids", boll);
    for (const auto& [id, n] : ids)
      std::printf(" %u (%d detections, %.1f..%.1f s)", id, n, span_of[id].first, span_of[id].second);
    std::printf("\n");
  }
  std::printf("boll_detector on the sim: %zu frames, %zu detections with a position, %zu matched, "
              "median 3-D error %.4f m, p90 %.4f m; %zu true bolls tracked, %zu of them with one id\n",
              frames.size(), with_position, errors.size(), median, p90, tracks_of_truth.size(), one_to_one);
  EXPECT_LT(median, 0.02);
  EXPECT_LT(p90, 0.04);
  EXPECT_GT(double(errors.size()) / with_position, 0.95) << unmatched << " detections far from any boll";
  EXPECT_GE(tracks_of_truth.size(), 10u);
  EXPECT_GE(double(one_to_one) / tracks_of_truth.size(), 0.9) << "a real boll got several track ids";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_boll_detector_sim");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  spinner.stop();
  return rc;
}
