// scripts/replay (replay_bag): the Jackal bag gives the same final pose as evaluate localization,
// two runs give byte-identical bags, perception over a rendered stereo bag gives detections (the
// same each time), unreadable bags give a clear error (exit 2), not a crash.
#include <gtest/gtest.h>

#include <cv_bridge/cv_bridge.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Imu.h>
#include <tf2_msgs/TFMessage.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

#include "../../src/tools/replay_localization.h"
#include "../../src/tools/replay_run.h"
#include "../../src/nodes/sim_conversions.h"
#include "cotton_rover/BollDetectionArray.h"
#include "cotton_rover/HarvestState.h"
#include "cotton_rover/localization/ros_conversions.h"
#include "cotton_rover/NavigationStatus.h"
#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/localization/bag_replay.h"
#include "cotton_rover/sim/camera.h"
#include "cotton_rover/sim/field.h"
#include "cotton_rover/sim/scenario_file.h"
#include "cotton_rover/sim/sensors.h"
#include "cotton_rover/sim/world.h"

using namespace cotton_rover;

#ifndef COTTON_ROVER_SOURCE_DIR
#error "COTTON_ROVER_SOURCE_DIR must point at the repository"
#endif

namespace {
const std::string kRoot = COTTON_ROVER_SOURCE_DIR;
const std::string kJackal = kRoot + "/test/data/jackal_test2.bag";
const std::string kJackalConfig = kRoot + "/config/localization_jackal.yaml";

std::string tempPath(const std::string& name) {
  return (::testing::TempDir().empty() ? std::string("/tmp/") : ::testing::TempDir()) +
         "test_replay_" + std::to_string(::getpid()) + "_" + name;
}

std::string fileBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

int run(const std::vector<std::string>& args, std::string* out = nullptr,
        std::string* err = nullptr) {
  std::ostringstream o, e;
  const int code = replay::runReplay(args, o, e);
  if (out) *out = o.str();
  if (err) *err = e.str();
  return code;
}

geometry_msgs::TransformStamped transform(const Eigen::Isometry3d& T, const std::string& parent,
                                          const std::string& child, const ros::Time& stamp) {
  geometry_msgs::TransformStamped t;
  cotton_rover::localization::ros_conversions::toTransformMsg(T, stamp.toSec(), parent, child, t);
  return t;
}

/// /tf_static of the simulated rover: both optical frames and manipulator_link in base_link.
tf2_msgs::TFMessage modelTfs(const sim::WorldParams& world, const ros::Time& stamp) {
  Eigen::Isometry3d manip = Eigen::Isometry3d::Identity();
  manip.translation() = Eigen::Vector3d(world.manipulator.base_position[0],
                                        world.manipulator.base_position[1],
                                        world.manipulator.base_position[2]);
  tf2_msgs::TFMessage statics;
  statics.transforms.push_back(transform(sim::opticalInBase(world.camera, false), "base_link",
                                         world.camera.left_frame_id, stamp));
  statics.transforms.push_back(transform(sim::opticalInBase(world.camera, true), "base_link",
                                         world.camera.right_frame_id, stamp));
  statics.transforms.push_back(transform(manip, "base_link", "manipulator_link", stamp));
  return statics;
}

/// The last message of `topic` in the bag (stamp order); false when none.
template <class M>
bool lastOf(const std::string& path, const std::string& topic, M& msg, long* count = nullptr) {
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery({topic}));
  bool found = false;
  long n = 0;
  for (const rosbag::MessageInstance& m : view) {
    if (auto p = m.instantiate<M>()) {
      msg = *p;
      found = true;
      ++n;
    }
  }
  if (count) *count = n;
  return found;
}
}  // namespace

TEST(Replay, JackalFinalPoseEqualsEvaluateLocalizationAndRunsAreByteIdentical) {
  // evaluate localization's result: the Replayer over the same bag and config.
  localization::LocalizationParams params;
  const auto errors = common::loadParams(common::YamlParamReader::fromFile(kJackalConfig), params);
  ASSERT_TRUE(errors.empty()) << common::joinErrors(errors);
  localization::Replayer reference(params);
  localization::replayBag(kJackal, localization::topicsFromParams(params), reference);
  ASSERT_FALSE(reference.localTrajectory().empty());
  const localization::StateVector& x = reference.localTrajectory().back().x;

  const std::string a = tempPath("jackal_a.bag"), b = tempPath("jackal_b.bag");
  std::string out, err;
  ASSERT_EQ(run({kJackal, "--config", kJackalConfig, "--out", a}, &out, &err), 0) << err;
  std::cout << out;
  EXPECT_NE(out.find("messages read: 6121"), std::string::npos) << out;

  nav_msgs::Odometry last;
  long n = 0;
  ASSERT_TRUE(lastOf(a, "/odometry/local", last, &n));
  EXPECT_GT(n, 2500) << "50 Hz over the bag's 61 s";
  EXPECT_NEAR(last.header.stamp.toSec(), reference.localTrajectory().back().stamp, 1e-6);
  EXPECT_NEAR(last.pose.pose.position.x, x(localization::kX), 1e-9);
  EXPECT_NEAR(last.pose.pose.position.y, x(localization::kY), 1e-9);
  EXPECT_NEAR(last.pose.pose.position.z, x(localization::kZ), 1e-9);
  EXPECT_NEAR(replay::yawOf(last.pose.pose.orientation), x(localization::kYaw), 1e-9);
  tf2_msgs::TFMessage tf;
  EXPECT_TRUE(lastOf(a, "/tf", tf));
  cotton_rover::ModelParameters mp;
  EXPECT_TRUE(lastOf(a, "/localization/model_parameters", mp));

  ASSERT_EQ(run({kJackal, "--config", kJackalConfig, "--out", b}, nullptr, &err), 0) << err;
  const std::string bytes_a = fileBytes(a), bytes_b = fileBytes(b);
  EXPECT_GT(bytes_a.size(), 100000u);
  EXPECT_TRUE(bytes_a == bytes_b) << "two runs, two different files";
  std::remove(a.c_str());
  std::remove(b.c_str());
}

TEST(Replay, SplitsOfARunGiveTheSameBagAsTheWholeBag) {
  // The Jackal bag cut into two splits at 80 s, in a run directory with an unfinished third.
  const std::string dir = tempPath("run");
  ASSERT_EQ(::mkdir(dir.c_str(), 0755), 0);
  {
    rosbag::Bag in(kJackal, rosbag::bagmode::Read);
    rosbag::Bag first(dir + "/run_0.bag", rosbag::bagmode::Write),
        second(dir + "/run_1.bag", rosbag::bagmode::Write);
    rosbag::View view(in);
    for (const rosbag::MessageInstance& m : view)
      (m.getTime().toSec() < 80.0 ? first : second).write(m.getTopic(), m.getTime(), m);
    std::ofstream(dir + "/run_2.bag.active") << "being recorded";
  }
  const std::string whole = tempPath("whole.bag"), split = tempPath("split.bag"),
                    listed = tempPath("listed.bag");
  std::string err;
  ASSERT_EQ(run({kJackal, "--config", kJackalConfig, "--out", whole}, nullptr, &err), 0) << err;
  ASSERT_EQ(run({dir, "--config", kJackalConfig, "--out", split}, nullptr, &err), 0) << err;
  EXPECT_NE(err.find("run_2.bag.active"), std::string::npos) << "skipped, with a warning";
  ASSERT_EQ(run({dir + "/run_1.bag", dir + "/run_0.bag", "--config", kJackalConfig, "--out", listed},
                nullptr, &err),
            0)
      << err;
  const std::string bytes = fileBytes(whole);
  EXPECT_TRUE(bytes == fileBytes(split)) << "run directory";
  EXPECT_TRUE(bytes == fileBytes(listed)) << "splits given in any order";
  for (const auto& f : {whole, split, listed, dir + "/run_0.bag", dir + "/run_1.bag",
                        dir + "/run_2.bag.active"})
    std::remove(f.c_str());
  ::rmdir(dir.c_str());
}

TEST(Replay, PerceptionOverRenderedStereoFramesIsDeterministic) {
  sim::WorldParams world;
  ASSERT_TRUE(sim::loadScenarioFile(kRoot + "/config/scenarios/paper_field.yaml", world).empty());
  const sim::Field field(world.field, world.ground_zones, world.gps_zones, 7);
  const sim::CameraParams cam = world.camera;
  const sim::StereoRenderer renderer(cam, 7);
  const std::string input = tempPath("stereo_in.bag");
  {
    rosbag::Bag bag(input, rosbag::bagmode::Write);
    const ros::Time t0(100.0);
    const tf2_msgs::TFMessage statics = modelTfs(world, t0);
    bag.write("/tf_static", t0, statics);
    const Eigen::Vector2d start = field.rowStart(0), dir = field.rowDirection();
    const double yaw = std::atan2(dir.y(), dir.x());
    for (int k = 0; k < 4; ++k) {
      const ros::Time stamp = t0 + ros::Duration(0.2 * (k + 1));
      const Eigen::Vector2d xy = start + dir * (1.0 + 0.1 * k);
      double roll = 0.0, pitch = 0.0;
      field.attitude(xy.x(), xy.y(), yaw, roll, pitch);
      Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
      base.linear() = sim::rotationFromRpy(roll, pitch, yaw);
      base.translation() = Eigen::Vector3d(xy.x(), xy.y(), field.height(xy.x(), xy.y()));
      tf2_msgs::TFMessage tf;
      tf.transforms.push_back(transform(base, "odom", "base_link", stamp));
      bag.write("/tf", stamp, tf);
      const sim::StereoFrame frame = renderer.render(field, base, static_cast<int64_t>(stamp.toNSec()));
      for (int side = 0; side < 2; ++side) {
        const sim::CameraInfo& ci = side ? frame.right_info : frame.left_info;
        sensor_msgs::CameraInfo info;
        info.header.stamp = stamp;
        info.header.frame_id = ci.frame_id;
        info.width = static_cast<uint32_t>(ci.width);
        info.height = static_cast<uint32_t>(ci.height);
        info.distortion_model = ci.distortion_model;
        info.D = ci.D;
        for (int i = 0; i < 9; ++i) info.K[i] = ci.K[i], info.R[i] = ci.R[i];
        for (int i = 0; i < 12; ++i) info.P[i] = ci.P[i];
        std_msgs::Header h = info.header;
        const auto image = cv_bridge::CvImage(h, "bgr8", side ? frame.right : frame.left).toImageMsg();
        const std::string name = side ? "right" : "left";
        bag.write("/camera/" + name + "/camera_info", stamp, info);
        bag.write("/camera/" + name + "/image_throttled", stamp, *image);
      }
    }
  }
  const std::string a = tempPath("stereo_a.bag"), b = tempPath("stereo_b.bag");
  std::string out, err;
  ASSERT_EQ(run({input, "--stack", "perception", "--out", a}, &out, &err), 0) << err;
  std::cout << out;
  EXPECT_NE(out.find("4 processed, 0 rejected"), std::string::npos) << out;
  long frames = 0;
  cotton_rover::BollDetectionArray last;
  ASSERT_TRUE(lastOf(a, "/bolls/detections", last, &frames));
  EXPECT_EQ(frames, 4);
  EXPECT_EQ(last.header.frame_id, "manipulator_link");
  EXPECT_GT(last.detections.size(), 0u) << "the rendered row has open bolls in view";
  ASSERT_EQ(run({input, "--stack", "perception", "--out", b}, nullptr, &err), 0) << err;
  EXPECT_TRUE(fileBytes(a) == fileBytes(b)) << "two runs, two different files";
  std::remove(input.c_str());
  std::remove(a.c_str());
  std::remove(b.c_str());
}

TEST(Replay, HarvestOpenLoopOverASimulatedRunIsDeterministic) {
  // A few seconds of the simulated picking field, standing: both IMUs, RTK fixes, the stereo
  // pair at 5 Hz, manipulator status from the simulator; /wheel_odom (standing) and an idle
  // /navigation/status as the nodes would have recorded them.
  sim::WorldParams params;
  ASSERT_TRUE(sim::loadScenarioFile(kRoot + "/config/scenarios/paper_picking.yaml", params).empty());
  params.camera.enabled = true;
  params.camera.rate = 5.0;
  sim::World world(params);
  const double offset = 100.0;
  const std::string input = tempPath("harvest_in.bag");
  {
    rosbag::Bag bag(input, rosbag::bagmode::Write);
    bag.write("/tf_static", ros::Time(offset), modelTfs(params, ros::Time(offset)));
    for (int step = 0; step < 100; ++step) {  // 5 s in 50 ms steps
      world.advance(0.05);
      const ros::Time now = nodes::toRosTime(static_cast<int64_t>((step + 1) * 50000000LL), offset);
      for (const auto& imu : world.drainImu())
        bag.write(imu.frame_id == "imu1_link" ? "/imu_link1/data" : "/imu_link2/data",
                  nodes::toRosTime(imu.stamp_ns, offset), nodes::toMsg(imu, offset));
      for (const auto& fix : world.drainGps())
        bag.write("/gps/fix", nodes::toRosTime(fix.stamp_ns, offset), nodes::toMsg(fix, offset));
      for (const auto& m : world.drainManipulatorStatus())
        bag.write("/manipulator/status", nodes::toRosTime(m.stamp_ns, offset), nodes::toMsg(m, offset));
      world.drainDriveStatus();
      for (const auto& f : world.drainCameraFrames()) {
        const ros::Time t = nodes::toRosTime(f.stamp_ns, offset);
        bag.write("/camera/left/camera_info", t, nodes::toMsg(f.left_info, t));
        bag.write("/camera/right/camera_info", t, nodes::toMsg(f.right_info, t));
        bag.write("/camera/left/image_throttled", t, nodes::toMsg(f.left, f.left_info.frame_id, t));
        bag.write("/camera/right/image_throttled", t, nodes::toMsg(f.right, f.right_info.frame_id, t));
      }
      nav_msgs::Odometry odom;
      odom.header.stamp = now;
      odom.header.frame_id = "odom";
      odom.child_frame_id = "base_link";
      for (int i = 0; i < 6; ++i) odom.twist.covariance[7 * i] = 1e-4;
      bag.write("/wheel_odom", now, odom);
      cotton_rover::NavigationStatus nav;
      nav.header.stamp = now;
      bag.write("/navigation/status", now, nav);
    }
  }
  const std::string a = tempPath("harvest_a.bag"), b = tempPath("harvest_b.bag");
  std::string out, err;
  ASSERT_EQ(run({input, "--stack", "harvest", "--out", a}, &out, &err), 0) << err;
  std::cout << out;
  EXPECT_NE(out.find("harvest (open loop"), std::string::npos) << out;
  // motion_compensation: the replayed local filter's odom -> base_link and the bag's
  // base_link -> manipulator_link mount give the task its pose on (nearly) every tick.
  {
    const size_t at = out.find(" ticks, ");
    const size_t with = out.find(" ticks with the odom pose");
    ASSERT_NE(with, std::string::npos) << out;
    const long ticks = std::stol(out.substr(out.find("harvest (open loop, ") + 20));
    const long posed = std::stol(out.substr(out.rfind(", ", with) + 2));
    EXPECT_GT(ticks, 80) << out.substr(at);
    EXPECT_GT(posed, ticks * 8 / 10) << out.substr(at);
  }
  cotton_rover::HarvestState state;
  long states = 0;
  ASSERT_TRUE(lastOf(a, "/harvest/state", state, &states));
  EXPECT_GT(states, 80) << "20 Hz over ~5 s";
  nav_msgs::Odometry global;
  EXPECT_TRUE(lastOf(a, "/odometry/global", global)) << "the localization stack ran";
  cotton_rover::BollDetectionArray frame;
  long frames = 0;
  EXPECT_TRUE(lastOf(a, "/bolls/detections", frame, &frames)) << "perception ran on its TF";
  EXPECT_GT(frames, 15);
  ASSERT_EQ(run({input, "--stack", "harvest", "--out", b}, nullptr, &err), 0) << err;
  EXPECT_TRUE(fileBytes(a) == fileBytes(b)) << "two runs, two different files";
  std::remove(input.c_str());
  std::remove(a.c_str());
  std::remove(b.c_str());
}

TEST(Replay, BadBagsGiveAClearErrorNotACrash) {
  const std::string truncated = tempPath("truncated.bag"), out_bag = tempPath("out.bag");
  {
    const std::string bytes = fileBytes(kJackal);
    std::ofstream f(truncated, std::ios::binary);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  std::string err;
  EXPECT_EQ(run({truncated, "--config", kJackalConfig, "--out", out_bag}, nullptr, &err), 2);
  EXPECT_NE(err.find(truncated), std::string::npos) << err;
  EXPECT_EQ(run({"/nonexistent/run.bag", "--out", out_bag}, nullptr, &err), 2);
  EXPECT_NE(err.find("/nonexistent/run.bag"), std::string::npos) << err;
  // The Jackal bag has no camera: a clear error naming it.
  EXPECT_EQ(run({kJackal, "--stack", "perception", "--out", out_bag}, nullptr, &err), 2);
  EXPECT_NE(err.find("jackal_test2.bag"), std::string::npos) << err;
  EXPECT_EQ(run({kJackal, "--stack", "harvest", "--out", out_bag}, nullptr, &err), 2);
  EXPECT_NE(err.find("jackal_test2.bag"), std::string::npos) << err;
  EXPECT_EQ(run({kJackal, "--imu", "/nothing", "--odom", "/none", "--out", out_bag}, nullptr, &err), 2);
  // NaN and out-of-order samples: rejected and counted by the core, as in the node.
  const std::string odd = tempPath("odd.bag");
  {
    rosbag::Bag in(kJackal, rosbag::bagmode::Read), bag(odd, rosbag::bagmode::Write);
    rosbag::View view(in, rosbag::TopicQuery(std::vector<std::string>{
                              "/imu/data", "/jackal_velocity_controller/odom"}));
    int n = 0, imus = 0;
    for (const rosbag::MessageInstance& m : view) {
      if (++n > 400) break;
      bag.write(m.getTopic(), m.getTime(), m);
      auto imu = m.instantiate<sensor_msgs::Imu>();
      if (!imu || (++imus != 100 && imus != 150)) continue;
      sensor_msgs::Imu bad = *imu;  // a copy after the 100th and the 150th IMU message
      if (imus == 100) bad.angular_velocity.z = std::nan("");
      else bad.header.stamp -= ros::Duration(2.0);  // far behind the window: stale
      bag.write(m.getTopic(), m.getTime(), bad);
    }
  }
  std::string out;
  ASSERT_EQ(run({odd, "--config", kJackalConfig, "--out", out_bag}, &out, &err), 0) << err;
  EXPECT_NE(out.find("imu0: 200 accepted, 2 rejected"), std::string::npos) << out;
  std::remove(odd.c_str());
  std::remove(truncated.c_str());
  std::remove(out_bag.c_str());
}
