#pragma once
/// @file boll_memory.h
/// What the harvest task remembers about each tracked boll: where it is along the row, how
/// often it was seen, how often it was attempted, and whether it was picked.  Positions are
/// kept in row coordinates: `along` = the boll's x in manipulator_link + the navigation
/// progress at the frame's capture time (interpolated), so they stay valid while the rover
/// creeps; h and v are the nozzle targets (h = -y, v = z, plus pick_offset).
///
/// Pick verification: after a retract, the next `verify_frames` fresh frames stamped after
/// `after` that show the boll's place (within verify_view_half_length of the camera) decide: a
/// detection within verify_radius of the boll (or its own track near it) means it is still on
/// the plant; absence in all of them means it left its place.  Whether it left into the hose is
/// the hose sensor's evidence (hoseEvidence()): with it the boll was picked; without it the boll
/// is uncertain (absence from the frames is no evidence of a fall: stereo loses bolls under the
/// camera), after retry_unseen's further attempts.
/// A pick no frame settles within verify_timeout is picked on hose evidence, else uncertain.
/// With hose_sensor false the frames alone decide (absent = picked).

#include <cstdint>
#include <deque>
#include <limits>
#include <vector>

#include "cotton_rover/task/harvest.h"

namespace cotton_rover {
namespace task {

/// One tracked boll.
struct BollRecord {
  enum class Status : uint8_t {
    kCandidate,  ///< may be picked
    kPending,    ///< picked, waiting for verification frames
    kPicked,     ///< confirmed: never again
    kGivenUp,    ///< failed max_attempts times: never again
    kSkipped,    ///< out of the rover's reach for this run (too far behind, path finished)
    kUncertain,  ///< not picked (no hose count) and where it is unknown: never again
  };
  uint32_t id = 0;
  double along = 0.0;       ///< row coordinate [m]
  double horizontal = 0.0;  ///< nozzle h target [m]
  double vertical = 0.0;    ///< nozzle v target [m]
  uint32_t times_seen = 0;  ///< max of the tracker's count and the frames seen here
  uint32_t frames_seen = 0;
  double first_seen = 0.0, last_seen = 0.0;  ///< frame stamps [s]
  int attempts = 0;         ///< dwells on it
  Status status = Status::kCandidate;
  bool counted = false;        ///< counted in bolls_detected
  bool reach_reported = false; ///< "out of reach" event sent
  bool hose_evidence = false;  ///< a boll passed the hose during the current attempt on it
  bool has_odom = false;       ///< `odom` holds the last seen place (the frame had a pose)
  Eigen::Vector3d odom = Eigen::Vector3d::Zero();  ///< last seen place in odom, before pick_offset [m]
};
const char* bollStatusName(BollRecord::Status s);

/// The nozzle targets (h, v) of a place kept in odom, seen from the manipulator at `now`
/// (pick_offset added); false (h, v untouched) without a valid, finite pose.
bool targetsFromOdom(const Eigen::Vector3d& odom, const ManipulatorPose& now, const HarvestParams& params, double& h,
                     double& v);

/// Verification results of one frame.
struct FrameUpdate {
  std::vector<uint32_t> detected;   ///< reached min_times_seen in this frame
  std::vector<uint32_t> confirmed;  ///< left their place: picked (with hose evidence or camera only)
  /// Not at their place in the frames and not through the hose: uncertain (still on the plant
  /// out of the stereo's view, or knocked off; the frames cannot tell which).
  std::vector<uint32_t> unseen;
  std::vector<uint32_t> uncertain;  ///< not settled within verify_timeout, no hose evidence
  /// Settled as gone earlier (picked or uncertain), seen again at their place: the
  /// status they had (the boll is a candidate again, or given up).
  std::vector<std::pair<uint32_t, BollRecord::Status>> reappeared;
  std::vector<uint32_t> retry;      ///< picks failed, boll a candidate again
  std::vector<uint32_t> given_up;   ///< picks failed for the last time
  size_t rejected = 0;              ///< detections dropped (non-finite)
};

class BollMemory {
 public:
  explicit BollMemory(const HarvestParams& params) : params_(params) {}
  /// Forget everything.
  void clear();
  /// Forget the bolls and pending verifications (a new run); keep the progress history.
  void forgetBolls();

  /// A navigation status (stamp increasing) for the progress history.
  void addProgress(double stamp, double progress);
  /// Progress at `stamp`, interpolated in the history (clamped to its ends); NaN if empty.
  double progressAt(double stamp) const;
  /// Newest progress; NaN if none.
  double progressNow() const;
  /// Stamp since which the progress has stayed within `tolerance` of the newest sample
  /// (-inf if empty).
  double stillSince(double tolerance) const;
  /// Largest minus smallest progress stamped in [t0, t1]; +inf when fewer than two samples
  /// fall in it or none is as old as t0 (the history does not cover the window).
  double progressSpan(double t0, double t1) const;

  /// Integrate a fresh frame (stamp newer than the last; otherwise ignored).  With a valid
  /// `pose` (odom -> manipulator_link at the capture) each boll's place is also kept in odom.
  FrameUpdate addFrame(const std::vector<BollTarget>& bolls, double stamp, const ManipulatorPose& pose = {});
  /// Motion compensation: the candidates kept in odom get the nozzle targets (h, v) of their
  /// place seen from the manipulator `now`; their along stays the row coordinate.  Nothing
  /// happens without a valid, finite pose.
  void compensate(const ManipulatorPose& now);
  double lastFrameStamp() const { return last_frame_; }

  BollRecord* find(uint32_t id);
  const BollRecord* find(uint32_t id) const;
  const std::vector<BollRecord>& records() const { return records_; }

  /// Along offset of a boll from the nozzle now [m] (+ ahead).
  double relativeX(const BollRecord& r) const { return r.along - progressNow(); }
  /// Seen enough, recently, and still to be picked (reach not checked).
  bool isCandidate(const BollRecord& r) const;
  /// Within the arm's travel.
  bool inReach(const BollRecord& r) const;
  /// Candidates in reach.
  std::vector<const BollRecord*> candidates() const;
  /// A track in the newest frame, in reach, between lo and hi along x of the nozzle, still
  /// seen fewer than min_times_seen times.
  bool maturing(double lo, double hi) const;

  /// Start verifying a pick: frames stamped after `after` decide.
  void startVerification(uint32_t id, double after);
  /// A new attempt on this boll starts: forget the last attempt's hose evidence.
  void beginAttempt(uint32_t id);
  /// A boll passed the hose during the attempt on this boll.
  void hoseEvidence(uint32_t id);
  /// A further boll passed the hose during the attempt on `id`: the nearest candidate within
  /// `radius` of it went in too and is marked picked.  @return its id, 0 if none is that close.
  uint32_t claimNeighbour(uint32_t id, double radius);
  bool verificationPending() const { return !pending_.empty(); }
  /// Never consider this boll again in this run.
  void markSkipped(uint32_t id);
  /// A dwell on this boll started.
  void countAttempt(uint32_t id);

  /// Deepest nozzle h for a path through the along interval [lo, hi] and the heights
  /// [v_lo, v_hi] that touches no boll still on the plant (but `except`): nozzle and boll are
  /// discs of combined radius clearance_window in (along, height), so a boll at distance d
  /// from that box limits h to its own h - sqrt(c^2 - d^2).  +inf when none is in the way.
  double clearDepth(double lo, double hi, double v_lo, double v_hi, uint32_t except) const;

 private:
  /// The record a new track `id` at (along, h, v) continues (a lost and re-found boll), re-keyed
  /// to `id`; nullptr when none lies within verify_radius.
  BollRecord* adoptTrack(uint32_t id, double along, double h, double v, const std::vector<BollTarget>& frame);

  struct Pending {
    uint32_t id;
    double along, horizontal, vertical;
    double after;
    int absent = 0;
    bool hose = false;  ///< hose evidence for this attempt
  };
  HarvestParams params_;
  std::vector<BollRecord> records_;
  std::deque<std::pair<double, double>> progress_;  // (stamp, progress)
  std::vector<Pending> pending_;
  std::vector<std::pair<uint32_t, BollRecord::Status>> reappeared_;  ///< filled during addFrame()
  /// A record settled as gone is seen again: a candidate again (or given up), noted in reappeared_.
  void reconsider(BollRecord& r);
  double last_frame_ = -std::numeric_limits<double>::infinity();
};

}  // namespace task
}  // namespace cotton_rover
