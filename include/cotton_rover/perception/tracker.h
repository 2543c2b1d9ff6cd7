#pragma once
/// @file tracker.h
/// Boll tracker in the odom frame: bolls do not move, so a boll keeps its position in odom while
/// the rover drives, and one boll seen over several frames is one track.  Each frame, every
/// (track, observation) pair closer than the gate is a candidate; pairs are taken globally
/// nearest first (greedy), one observation per track.  A matched track fuses the observation by
/// its covariance (Kalman update with a random-walk process noise that absorbs odometry drift);
/// an unmatched observation starts a tentative track, unless it lies within the gate of a
/// track matched or started in the same frame: two boxes on one boll (a part of it beside the whole) are
/// one boll, so the second gets id 0 and starts nothing.  A track is confirmed, and gets an id, at
/// `min_hits` observations; ids count up from 1 and are never reused.  Tracks not observed for
/// `max_age` are dropped.  Stamps must not go backwards.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cotton_rover/common/params.h"

namespace cotton_rover {
namespace perception {

/// Tracker settings (group "tracker" of config/boll_detector.yaml).
struct TrackerParams {
  double gate_distance = 0.05;  ///< [m] farthest observation associated with a track
  int min_hits = 3;             ///< observations before a track is confirmed (gets an id)
  double max_age = 3.0;         ///< [s] a track not observed for this long is dropped
  double process_noise = 0.01;  ///< [m/sqrt(s)] random walk of a track's position (smoothing)
  bool merge_duplicates = true; ///< a second observation within the gate of a boll matched this frame is no new boll

  template <class V>
  void visit(V& v) {
    v.number("gate_distance", gate_distance, 0.001, 1.0, "m",
             "farthest observation associated with a track (below the closest boll spacing)");
    v.integer("min_hits", min_hits, 1, 100, "frames", "observations before a track is confirmed");
    v.number("max_age", max_age, 0.01, 3600.0, "s", "a track not observed for this long is dropped");
    v.number("process_noise", process_noise, 0.0, 1.0, "m/sqrt(s)",
             "smoothing: random walk allowed to a track's position in odom (odometry drift); 0 = "
             "average every observation, large = follow the latest");
    v.flag("merge_duplicates", merge_duplicates,
           "an unmatched observation within gate_distance of a track matched or started in the same frame "
           "is a second box on that boll: no id, no new track");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// One boll observation in the odom frame.
struct Observation {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      ///< odom [m]
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity() * 1e-4;  ///< odom [m^2]
  float confidence = 0.0f;
};

/// A tracked boll.
struct Track {
  uint32_t id = 0;   ///< 0 while tentative
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< odom [m]
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  ///< odom [m^2]
  uint32_t times_seen = 0;
  double first_seen = 0.0, last_seen = 0.0;  ///< [s]
  bool confirmed = false;
  float confidence = 0.0f;  ///< highest detector confidence seen
};

/// The tracker.
class BollTracker {
 public:
  explicit BollTracker(const TrackerParams& params = TrackerParams());

  /// Associate one frame's observations.  Returns the track id per observation (0 = tentative
  /// or rejected observation).  A stamp older than the previous one, or a non-finite stamp, is
  /// rejected: nothing changes, the result is empty and rejected() is true.  Observations with
  /// a non-finite position are ignored (id 0).
  std::vector<uint32_t> update(double stamp, const std::vector<Observation>& observations);

  /// Tracks (tentative and confirmed).
  const std::vector<Track>& tracks() const { return tracks_; }
  /// Confirmed track by id, or nullptr.
  const Track* find(uint32_t id) const;
  /// Forget a track (e.g. the boll was picked); its id is never handed out again.
  void remove(uint32_t id);
  /// Drop every track; ids keep counting.
  void clear() { tracks_.clear(); }

  /// The last update() was rejected (stamp out of order or not finite).
  bool rejected() const { return rejected_; }
  /// times_seen of the track of each observation of the last accepted update (0 = ignored).
  const std::vector<uint32_t>& lastTimesSeen() const { return last_times_seen_; }
  double lastStamp() const { return last_stamp_; }
  const TrackerParams& params() const { return params_; }

 private:
  TrackerParams params_;
  std::vector<Track> tracks_;
  uint32_t next_id_ = 1;
  double last_stamp_ = -1e300;
  bool rejected_ = false;
  std::vector<uint32_t> last_times_seen_;
};

}  // namespace perception
}  // namespace cotton_rover
