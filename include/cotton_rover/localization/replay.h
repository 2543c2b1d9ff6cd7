#pragma once
/// @file replay.h
/// ROS-free offline replay: samples in, sorted by stamp over a short window (as the node's
/// queue does), run through a DualFilter; trajectories recorded and written as CSV, a summary
/// as JSON.  The rosbag side is in bag_replay.h.

#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "cotton_rover/localization/dual_filter.h"

namespace cotton_rover {
namespace localization {

/// One recorded estimate.
struct TrajectoryPoint {
  double stamp = 0.0;
  StateVector x = StateVector::Zero();
};

/// Feeds samples to a DualFilter in stamp order and records what comes out.
class Replayer {
 public:
  explicit Replayer(const LocalizationParams& params);

  DualFilter& filter() { return filter_; }
  const DualFilter& filter() const { return filter_; }

  void addImu(int index, const ImuSample& imu);
  void addOdometry(const OdomSample& odom);
  void addFix(const FixSample& fix);
  /// Process everything still queued (call at the end).
  void flush();
  /// Process what is older than `now` - reorder_window, as the node's output timer does when
  /// sensors go quiet (replay_bag calls it at each emulated output tick).
  void processUntil(double now);

  /// Called after each sample went to the filter (in processing order): kind 0, 1 IMU index,
  /// 2 odometry, 3 fix; the fix itself for kind 3 (replay_bag writes /odometry/gps from it).
  using Observer = std::function<void(int kind, const FilterOutcome& outcome, const FixSample* fix)>;
  void setObserver(Observer observer) { observer_ = std::move(observer); }

  long messages() const { return messages_; }
  const std::vector<TrajectoryPoint>& localTrajectory() const { return local_; }
  const std::vector<TrajectoryPoint>& globalTrajectory() const { return global_; }

  /// Write local.csv, global.csv (when GPS was fused) and parameters.csv (when enabled) into
  /// `dir` (created if missing).  False with a message on failure.
  bool writeCsv(const std::string& dir, std::string* error = nullptr) const;
  /// JSON summary: final.local/global, messages, cpu_seconds, messages_per_second, sensors.
  std::string summaryJson(double cpu_seconds, const std::string& bag = "") const;

 private:
  struct Item {
    int kind = 0;  ///< 0, 1 IMU index; 2 odometry; 3 fix
    ImuSample imu;
    OdomSample odom;
    FixSample fix;
  };
  void push(double stamp, Item item);
  void processUpTo(double stamp);
  void process(const Item& item);

  DualFilter filter_;
  double window_;
  std::multimap<double, Item> queue_;
  double newest_ = -1e300;
  long messages_ = 0;
  std::vector<TrajectoryPoint> local_, global_;
  std::vector<std::pair<double, ParamVector>> parameters_;
  Observer observer_;
};

}  // namespace localization
}  // namespace cotton_rover
