// The lock-step harvest as a field run directory (see harvest_recorder.h).
#include "harvest_recorder.h"

#include <sys/stat.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "../nodes/conversions.h"
#include "../nodes/navigation_conversions.h"
#include "../nodes/perception_conversions.h"
#include "../nodes/sim_conversions.h"
#include "../nodes/task_conversions.h"
#include "cotton_rover/control/path.h"
#include "cotton_rover/localization/ros_conversions.h"
#include "tool_common.h"

namespace cotton_rover {
namespace tools {

namespace {

/// ROS time at the simulator's start, as field_sim and fake_hardware use it (clock_offset).
constexpr double kClockOffset = 100.0;

ros::Time rosTime(double sim_seconds) {
  return nodes::toRosTime(static_cast<int64_t>(std::llround(sim_seconds * 1e9)), kClockOffset);
}

geometry_msgs::TransformStamped mount(const std::string& child, const Eigen::Isometry3d& base_from_child,
                                      const ros::Time& stamp) {
  geometry_msgs::TransformStamped t;
  localization::ros_conversions::toTransformMsg(base_from_child, stamp.toSec(), "base_link", child, t);
  return t;
}

Eigen::Isometry3d at(const std::vector<double>& p) {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  if (p.size() == 3) m.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return m;
}

/// Output of a command, "" when it fails.
std::string run(const std::string& command) {
  std::string out;
  if (FILE* f = popen(command.c_str(), "r")) {
    char buf[256];
    while (fgets(buf, sizeof buf, f)) out += buf;
    if (pclose(f) != 0) return "";
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return buf;
}

}  // namespace

HarvestRecorder::HarvestRecorder(const HarvestRecorderOptions& options)
    : options_(options), wheel_odometry_(options.wheel_odometry) {
  if (!makeDirs(options_.run_dir)) throw std::runtime_error("cannot create the run directory " + options_.run_dir);
  bag_file_ = options_.run_dir + "/run_0.bag";
  try {
    bag_.open(bag_file_, rosbag::bagmode::Write);
    bag_.setCompression(rosbag::compression::LZ4);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(bag_file_ + ": " + e.what());
  }
  open_ = true;
  started_ = utcNow();
}

HarvestRecorder::~HarvestRecorder() {
  if (open_) bag_.close();
}

template <class M>
void HarvestRecorder::write(const std::string& topic, const M& msg) {
  bag_.write(topic, msg.header.stamp, msg);
  ++messages_;
}

void HarvestRecorder::onStart(const sim::World& world, const control::Path& path) {
  const sim::WorldParams& p = world.params();
  imu2_frame_ = p.imu2.frame_id;
  datum_ = {p.field.latitude, p.field.longitude, p.field.altitude};
  const ros::Time stamp = rosTime(world.time());
  tf2_msgs::TFMessage tf;
  tf.transforms.push_back(mount(p.imu1.frame_id, at(p.imu1.position), stamp));
  tf.transforms.push_back(mount(p.imu2.frame_id, at(p.imu2.position), stamp));
  tf.transforms.push_back(mount(p.gps.frame_id, at(p.gps.position), stamp));
  tf.transforms.push_back(mount(p.camera.left_frame_id, sim::opticalInBase(p.camera, false), stamp));
  tf.transforms.push_back(mount(p.camera.right_frame_id, sim::opticalInBase(p.camera, true), stamp));
  tf.transforms.push_back(mount("manipulator_link", at(p.manipulator.base_position), stamp));
  bag_.write("/tf_static", stamp, tf);
  ++messages_;
  write("/navigation/path", nodes::toPathMsg(path, "map", stamp));
  control::savePath(options_.run_dir + "/path.path", path);
}

void HarvestRecorder::onStep(const eval::HarvestRunStep& s) {
  const ros::Time now = rosTime(s.time);
  for (const auto& imu : *s.imu)
    write(imu.frame_id == imu2_frame_ ? "/imu_link2/data" : "/imu_link1/data", nodes::toMsg(imu, kClockOffset));
  for (const auto& fix : *s.gps) write("/gps/fix", nodes::toMsg(fix, kClockOffset));
  for (const auto& d : *s.drive) {
    const DriveStatus msg = nodes::toMsg(d, kClockOffset);
    write("/drive/status", msg);
    common::WheelTwist twist;
    if (wheel_odometry_.update(msg.header.stamp.toSec(), msg.encoder_left_ticks, msg.encoder_right_ticks,
                               msg.articulation, twist) == common::WheelOdometry::Result::kOk)
      write("/wheel_odom", nodes::toWheelOdometry(twist, msg.header.stamp, options_.wheel_odometry));
  }
  for (const auto& m : *s.manipulator) write("/manipulator/status", nodes::toMsg(m, kClockOffset));

  for (size_t i = 0; i < s.frames->size() && i < s.frame_results->size(); ++i) {
    const sim::StereoFrame& f = (*s.frames)[i];
    const ros::Time stamp = nodes::toRosTime(f.stamp_ns, kClockOffset);
    sensor_msgs::Image header_only;
    header_only.header.stamp = stamp;
    header_only.header.frame_id = f.left_info.frame_id;
    header_only.width = static_cast<uint32_t>(f.left.cols);
    header_only.height = static_cast<uint32_t>(f.left.rows);
    BollDetectionArray det;
    if ((*s.frame_results)[i].ok &&
        nodes::toMsg((*s.frame_results)[i], header_only, "manipulator_link", (*s.frame_seconds)[i], det))
      write("/bolls/detections", det);
    if (options_.image_rate > 0.0) {
      const long period = static_cast<long>(std::floor(stamp.toSec() * options_.image_rate));
      if (period != last_image_period_) {
        last_image_period_ = period;
        write("/camera/left/image_throttled", nodes::toMsg(f.left, f.left_info.frame_id, stamp));
        write("/camera/right/image_throttled", nodes::toMsg(f.right, f.right_info.frame_id, stamp));
      }
    }
    write("/camera/left/camera_info", nodes::toMsg(f.left_info, stamp));
    write("/camera/right/camera_info", nodes::toMsg(f.right_info, stamp));
  }

  // Every step's true pose: the samples of the evaluation's Table 2.
  nav_msgs::Odometry truth = nodes::toTruthOdometry(*s.truth, kClockOffset);
  truth.header.stamp = now;
  write("/ground_truth/odom", truth);
  if (s.time - last_truth_bolls_ >= options_.truth_bolls_period || s.last) {
    last_truth_bolls_ = s.time;
    write("/ground_truth/bolls", nodes::toMsg(*s.field, now));
  }

  write("/navigation/status", nodes::toMsg(s.navigation->status, now, "map"));
  write("/drive/command", nodes::toMsg(s.navigation->command, now));
  if (s.harvest->nav) write("/navigation/command", nodes::toMsg(*s.harvest->nav, now));
  write("/manipulator/command", nodes::toMsg(*s.manipulator_command, now));
  // The machine's clock is the simulator's (no ROS offset): its stamps move to the bag's clock.
  HarvestState state = nodes::toMsg(s.harvest->status, now);
  if (!state.last_transition_stamp.isZero())
    state.last_transition_stamp = rosTime(s.harvest->status.last_transition_stamp);
  write("/harvest/state", state);
  for (const auto& e : s.harvest->events) {
    HarvestEvent msg = nodes::toMsg(e, now);
    msg.header.stamp = now;  // an event happens in the step that reports it
    write("/harvest/events", msg);
  }
}

void HarvestRecorder::finish(const eval::HarvestRunResult& result, const std::vector<std::string>& configs,
                             const std::vector<std::string>& fields) {
  if (open_) {
    bag_.close();
    open_ = false;
  }
  const eval::PickingTable& t = result.picking;
  std::ofstream counts(options_.run_dir + "/counts.csv");
  counts << "# Hand counts of the run (docs/field_runs.md); here from the simulator's truth:\n"
            "# present = open bolls at the start, picked = of those, picked; reached = touched by the end effector\n"
            "row,present,picked,reached\n"
         << "1," << t.present << "," << t.picked << "," << t.reached << "\n";

  const std::string config_dir = options_.run_dir + "/config";
  makeDirs(config_dir);
  std::ofstream y(options_.run_dir + "/run.yaml");
  const std::string source = COTTON_ROVER_SOURCE_DIR;
  const std::string revision = run("git -C '" + source + "' rev-parse HEAD 2>/dev/null");
  const std::string dirty = run("git -C '" + source + "' status --porcelain --untracked-files=no 2>/dev/null");
  y << "# A lock-step simulated harvest written by `evaluate harvest --record` (docs/field_runs.md)\n"
    << "started: \"" << started_ << "\"\n"
    << "ended: \"" << utcNow() << "\"\n"
    << "launch: lockstep\n"
    << "git_revision: \"" << (revision.empty() ? "unknown" : revision) << "\"\n"
    << "git_dirty: " << (revision.empty() ? "null" : (dirty.empty() ? "false" : "true")) << "\n"
    << "host: \"" << run("hostname") << "\"\n"
    << "path_file: path.path\n"
    << std::setprecision(12) << "datum: [" << datum_[0] << ", " << datum_[1] << ", " << datum_[2]
    << ", 0.0]  # the map frame: the scenario's field origin (latitude, longitude, altitude, heading)\n"
    << std::setprecision(6)
    << "images: " << (options_.image_rate > 0.0 ? "throttled" : "none") << "\n"
    << "image_rate: " << options_.image_rate << "\n"
    << "split_size_mb: 0\n"
    << "notes: \"\"\n"
    << "messages: " << messages_ << "\n";
  for (const auto& f : fields) y << f << "\n";
  y << "configs:\n";
  for (const auto& c : configs) {
    const std::string name = c.substr(c.find_last_of('/') + 1);
    run("cp '" + c + "' '" + config_dir + "/" + name + "'");
    const std::string sha = run("sha256sum '" + c + "' | cut -d' ' -f1");
    y << "  - {file: \"" << c << "\", sha256: \"" << sha << "\"}\n";
  }
}

}  // namespace tools
}  // namespace cotton_rover
