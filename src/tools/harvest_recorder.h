#pragma once
// `evaluate harvest --record DIR`: the lock-step harvest written as a field run directory, with
// the topics, types and layout the rover's recorder uses (docs/field_runs.md), so that
// `scripts/replay` and `scripts/report` work on a simulated run exactly as on a field day, and
// the report's figures can be checked against the evaluation's own.
//
//   DIR/run.yaml      launch lockstep, scenario, seed, configs, git revision (as the recorder's)
//   DIR/path.path     the path followed (control::savePath)
//   DIR/run_0.bag     the topics (lz4); bag time = header stamp, simulator clock + 100 s
//   DIR/counts.csv    the "hand count" of the run, from the simulator's truth
#include <rosbag/bag.h>

#include <memory>
#include <string>
#include <vector>

#include "cotton_rover/common/wheel_odometry.h"
#include "cotton_rover/eval/harvest_run.h"

namespace cotton_rover {
namespace tools {

struct HarvestRecorderOptions {
  std::string run_dir;                  ///< created if missing
  double image_rate = 0.0;              ///< stereo pairs kept per second [Hz]; 0 = no images
  double truth_bolls_period = 10.0;     ///< /ground_truth/bolls every this many seconds [s]
  common::WheelOdometryParams wheel_odometry;  ///< for /wheel_odom (config/wheel_odometry.yaml)
};

/// Writes every step of a lock-step harvest into DIR/run_0.bag.
class HarvestRecorder : public eval::HarvestRunObserver {
 public:
  /// Opens the bag; throws std::runtime_error (naming the file) when it cannot.
  explicit HarvestRecorder(const HarvestRecorderOptions& options);
  ~HarvestRecorder() override;

  void onStart(const sim::World& world, const control::Path& path) override;
  void onStep(const eval::HarvestRunStep& step) override;

  /// Close the bag and write counts.csv from the run's picking table; run.yaml lists
  /// `configs` (copied into DIR/config/ with their sha256) and `fields` (extra "key: value" lines).
  void finish(const eval::HarvestRunResult& result, const std::vector<std::string>& configs,
              const std::vector<std::string>& fields);

  long messages() const { return messages_; }
  const std::string& bagFile() const { return bag_file_; }

 private:
  template <class M>
  void write(const std::string& topic, const M& msg);

  HarvestRecorderOptions options_;
  std::string bag_file_;
  rosbag::Bag bag_;
  bool open_ = false;
  long messages_ = 0;
  std::string imu2_frame_;
  std::vector<double> datum_{0.0, 0.0, 0.0};  ///< field origin: latitude, longitude, altitude
  common::WheelOdometry wheel_odometry_;
  long last_image_period_ = -1;
  double last_truth_bolls_ = -1e9;
  std::string started_;
};

}  // namespace tools
}  // namespace cotton_rover
