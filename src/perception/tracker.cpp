// Boll tracker in odom: greedy global-nearest association with a gate (see tracker.h).
#include "cotton_rover/perception/tracker.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include <Eigen/Dense>

namespace cotton_rover {
namespace perception {

namespace {
/// Covariance used when an observation's is not a finite, positive-definite matrix.
const Eigen::Matrix3d kFallbackCovariance = Eigen::Matrix3d::Identity() * (0.02 * 0.02);

Eigen::Matrix3d usableCovariance(const Eigen::Matrix3d& c) {
  if (!c.allFinite()) return kFallbackCovariance;
  const Eigen::Matrix3d s = 0.5 * (c + c.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(s);
  if (es.info() != Eigen::Success || es.eigenvalues().minCoeff() <= 1e-12) return kFallbackCovariance;
  return s;
}
}  // namespace

BollTracker::BollTracker(const TrackerParams& params) : params_(params) {}

const Track* BollTracker::find(uint32_t id) const {
  if (id == 0) return nullptr;
  for (const auto& t : tracks_)
    if (t.id == id) return &t;
  return nullptr;
}

void BollTracker::remove(uint32_t id) {
  if (id == 0) return;
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(), [id](const Track& t) { return t.id == id; }),
                tracks_.end());
}

std::vector<uint32_t> BollTracker::update(double stamp, const std::vector<Observation>& obs) {
  rejected_ = !std::isfinite(stamp) || stamp < last_stamp_;
  if (rejected_) return {};
  last_stamp_ = stamp;

  // Drop stale tracks.
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const Track& t) { return stamp - t.last_seen > params_.max_age; }),
                tracks_.end());

  // Candidate pairs within the gate, nearest first (ties: track order, then observation order).
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  for (size_t j = 0; j < obs.size(); ++j) {
    if (!obs[j].position.allFinite()) continue;
    for (size_t i = 0; i < tracks_.size(); ++i) {
      const double dist = (tracks_[i].position - obs[j].position).norm();
      if (dist <= params_.gate_distance) pairs.emplace_back(dist, i, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> track_of(obs.size(), -1);
  std::vector<bool> track_used(tracks_.size(), false);
  for (const auto& [dist, i, j] : pairs) {
    (void)dist;
    if (track_used[i] || track_of[j] >= 0) continue;
    track_used[i] = true;
    track_of[j] = static_cast<int>(i);
  }

  std::vector<uint32_t> ids(obs.size(), 0);
  last_times_seen_.assign(obs.size(), 0);
  for (size_t j = 0; j < obs.size(); ++j) {
    if (!obs[j].position.allFinite()) continue;
    const Eigen::Matrix3d R = usableCovariance(obs[j].covariance);
    Track* t = nullptr;
    if (track_of[j] >= 0) {
      t = &tracks_[track_of[j]];
      // Predict (random walk), then fuse.
      const double dt = std::max(0.0, stamp - t->last_seen);
      const Eigen::Matrix3d P =
          t->covariance + Eigen::Matrix3d::Identity() * (params_.process_noise * params_.process_noise * dt);
      const Eigen::Matrix3d K = P * (P + R).inverse();
      const Eigen::Vector3d x = t->position + K * (obs[j].position - t->position);
      const Eigen::Matrix3d Pn = (Eigen::Matrix3d::Identity() - K) * P;
      if (x.allFinite() && Pn.allFinite()) {
        t->position = x;
        t->covariance = 0.5 * (Pn + Pn.transpose());
      }
      t->last_seen = stamp;
      ++t->times_seen;
      t->confidence = std::max(t->confidence, obs[j].confidence);
    } else {
      // A second observation of a boll already matched (or started) in this frame is no new boll.
      bool duplicate = false;
      for (size_t i = 0; params_.merge_duplicates && i < tracks_.size() && !duplicate; ++i) {
        const bool this_frame = i >= track_used.size() || track_used[i];
        duplicate = this_frame && (tracks_[i].position - obs[j].position).norm() <= params_.gate_distance;
      }
      if (duplicate) continue;
      Track n;
      n.position = obs[j].position;
      n.covariance = R;
      n.times_seen = 1;
      n.first_seen = n.last_seen = stamp;
      n.confidence = obs[j].confidence;
      tracks_.push_back(n);
      t = &tracks_.back();
    }
    if (!t->confirmed && t->times_seen >= static_cast<uint32_t>(params_.min_hits)) {
      t->confirmed = true;
      t->id = next_id_++;
    }
    ids[j] = t->id;
    last_times_seen_[j] = t->times_seen;
  }
  return ids;
}

}  // namespace perception
}  // namespace cotton_rover
