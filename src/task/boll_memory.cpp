// Tracked-boll memory of the harvest task (see boll_memory.h).
#include "cotton_rover/task/boll_memory.h"

#include <algorithm>
#include <cmath>

namespace cotton_rover {
namespace task {

namespace {
constexpr size_t kMaxProgressSamples = 400;  // 20 s at 20 Hz
constexpr size_t kMaxRecords = 2000;
constexpr double kForgetAfter = 30.0;        // [s] unseen candidates are dropped

/// Distance of two places in row coordinates (along, h, v) [m].
double rowDistance(double a1, double h1, double v1, double a2, double h2, double v2) {
  return std::sqrt((a1 - a2) * (a1 - a2) + (h1 - h2) * (h1 - h2) + (v1 - v2) * (v1 - v2));
}

/// The nozzle targets of a place in manipulator_link (pick_offset added).
void nozzleTargets(const Eigen::Vector3d& in_manip, const HarvestParams& params, double& h, double& v) {
  h = -(in_manip.y() + params.pick_offset[1]);
  v = in_manip.z() + params.pick_offset[2];
}

/// The nozzle targets of a place in odom through manipulator_link <- odom; false if not finite.
bool targetsIn(const Eigen::Isometry3d& manip_from_odom, const Eigen::Vector3d& odom, const HarvestParams& params,
               double& h, double& v) {
  const Eigen::Vector3d p = manip_from_odom * odom;
  if (!p.allFinite()) return false;
  nozzleTargets(p, params, h, v);
  return true;
}

bool validPose(const ManipulatorPose& pose) {
  return pose.valid && pose.odom_from_manipulator.matrix().allFinite();
}
}  // namespace

const char* bollStatusName(BollRecord::Status s) {
  switch (s) {
    case BollRecord::Status::kCandidate: return "candidate";
    case BollRecord::Status::kPending: return "pending";
    case BollRecord::Status::kPicked: return "picked";
    case BollRecord::Status::kGivenUp: return "given up";
    case BollRecord::Status::kSkipped: return "skipped";
    case BollRecord::Status::kUncertain: return "uncertain";
  }
  return "?";
}

void BollMemory::clear() {
  records_.clear();
  progress_.clear();
  pending_.clear();
  last_frame_ = -std::numeric_limits<double>::infinity();
}

void BollMemory::addProgress(double stamp, double progress) {
  if (!std::isfinite(stamp) || !std::isfinite(progress)) return;
  if (!progress_.empty() && stamp <= progress_.back().first) return;
  progress_.emplace_back(stamp, progress);
  while (progress_.size() > kMaxProgressSamples) progress_.pop_front();
}

double BollMemory::progressAt(double stamp) const {
  if (progress_.empty()) return std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(stamp) || stamp >= progress_.back().first) return progress_.back().second;
  if (stamp <= progress_.front().first) return progress_.front().second;
  const auto it = std::lower_bound(progress_.begin(), progress_.end(), stamp,
                                   [](const std::pair<double, double>& s, double t) { return s.first < t; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double f = (stamp - a.first) / (b.first - a.first);
  return a.second + f * (b.second - a.second);
}

void BollMemory::forgetBolls() {
  records_.clear();
  pending_.clear();
}

double BollMemory::progressNow() const {
  return progress_.empty() ? std::numeric_limits<double>::quiet_NaN() : progress_.back().second;
}

double BollMemory::stillSince(double tolerance) const {
  if (progress_.empty()) return -std::numeric_limits<double>::infinity();
  const double last = progress_.back().second;
  double since = progress_.back().first;
  for (auto it = progress_.rbegin(); it != progress_.rend(); ++it) {
    if (std::fabs(it->second - last) > tolerance) break;
    since = it->first;
  }
  return since;
}

double BollMemory::progressSpan(double t0, double t1) const {
  const double inf = std::numeric_limits<double>::infinity();
  if (progress_.size() < 2 || progress_.front().first > t0) return inf;
  double lo = inf, hi = -inf;
  int n = 0;
  for (auto it = progress_.rbegin(); it != progress_.rend(); ++it) {
    if (it->first > t1) continue;
    if (it->first < t0) {  // the sample in force at t0 counts too
      lo = std::min(lo, it->second);
      hi = std::max(hi, it->second);
      ++n;
      break;
    }
    lo = std::min(lo, it->second);
    hi = std::max(hi, it->second);
    ++n;
  }
  return n >= 2 ? hi - lo : inf;
}

BollRecord* BollMemory::find(uint32_t id) {
  for (auto& r : records_)
    if (r.id == id) return &r;
  return nullptr;
}

const BollRecord* BollMemory::find(uint32_t id) const {
  for (const auto& r : records_)
    if (r.id == id) return &r;
  return nullptr;
}

bool targetsFromOdom(const Eigen::Vector3d& odom, const ManipulatorPose& now, const HarvestParams& params, double& h,
                     double& v) {
  return validPose(now) && targetsIn(now.odom_from_manipulator.inverse(), odom, params, h, v);
}

void BollMemory::compensate(const ManipulatorPose& now) {
  if (!validPose(now)) return;  // no pose: nothing changes
  const Eigen::Isometry3d manip_from_odom = now.odom_from_manipulator.inverse();
  for (BollRecord& r : records_)
    if (r.status == BollRecord::Status::kCandidate && r.has_odom &&
        !targetsIn(manip_from_odom, r.odom, params_, r.horizontal, r.vertical))
      return;
}

FrameUpdate BollMemory::addFrame(const std::vector<BollTarget>& bolls, double stamp, const ManipulatorPose& pose) {
  FrameUpdate out;
  if (!std::isfinite(stamp) || stamp <= last_frame_) return out;
  last_frame_ = stamp;
  reappeared_.clear();
  double s0 = progressAt(stamp);
  if (!std::isfinite(s0)) s0 = 0.0;
  const bool with_pose = validPose(pose);
  struct Det {
    uint32_t id;
    double along, h, v;
  };
  std::vector<Det> dets;
  dets.reserve(bolls.size());
  for (const auto& b : bolls) {
    if (!b.position.allFinite() || b.position.cwiseAbs().maxCoeff() > 100.0) {
      ++out.rejected;
      continue;
    }
    const double along = b.position.x() + params_.pick_offset[0] + s0;
    double h = 0.0, v = 0.0;
    nozzleTargets(b.position, params_, h, v);
    dets.push_back({b.id, along, h, v});
    BollRecord* r = find(b.id);
    // A new track may be a lost boll re-found; a settled boll's own track seen again is left as
    // it is (a tracker ghost).
    if (!r) r = adoptTrack(b.id, along, h, v, bolls);
    if (!r) {
      records_.emplace_back();
      r = &records_.back();
      r->id = b.id;
      r->first_seen = stamp;
    }
    r->last_seen = stamp;
    ++r->frames_seen;
    r->times_seen = std::max({r->times_seen, b.times_seen, r->frames_seen});
    if (r->status == BollRecord::Status::kCandidate) {  // pending/picked bolls keep their place
      r->along = along;
      r->horizontal = h;
      r->vertical = v;
      r->has_odom = with_pose;
      if (with_pose) r->odom = pose.odom_from_manipulator * b.position;
    }
    if (!r->counted && static_cast<int>(r->times_seen) >= params_.min_times_seen) {
      r->counted = true;
      out.detected.push_back(r->id);
    }
  }
  // Verification of finished picks.
  for (size_t k = 0; k < pending_.size();) {
    Pending& p = pending_[k];
    if (stamp < p.after) {
      ++k;
      continue;
    }
    bool present = false;
    for (const auto& d : dets) {
      const double dist = rowDistance(d.along, d.h, d.v, p.along, p.horizontal, p.vertical);
      if (dist <= params_.verify_radius || (d.id == p.id && dist <= 2.0 * params_.verify_radius)) {
        present = true;
        break;
      }
    }
    BollRecord* r = find(p.id);
    const bool evidence = p.hose || (r && r->hose_evidence);
    if (!present && stamp - p.after > params_.verify_timeout) {
      // No frame showed the place in time: the hose alone decides.
      const bool picked = evidence && params_.hose_sensor;
      if (r) r->status = picked ? BollRecord::Status::kPicked : BollRecord::Status::kUncertain;
      (picked ? out.confirmed : out.uncertain).push_back(p.id);
      pending_.erase(pending_.begin() + static_cast<long>(k));
      continue;
    }
    // A frame says nothing about a place it does not show.
    if (!present && std::fabs(p.along - s0) > params_.verify_view_half_length) {
      ++k;
      continue;
    }
    if (present) {
      if (r) {
        if (r->attempts >= params_.max_attempts) {
          r->status = BollRecord::Status::kGivenUp;
          out.given_up.push_back(p.id);
        } else {
          r->status = BollRecord::Status::kCandidate;
          out.retry.push_back(p.id);
        }
      }
      pending_.erase(pending_.begin() + static_cast<long>(k));
      continue;
    }
    if (++p.absent >= params_.verify_frames) {
      const bool picked = evidence || !params_.hose_sensor;
      if (picked) {
        if (r) r->status = BollRecord::Status::kPicked;
        out.confirmed.push_back(p.id);
      } else if (r && params_.retry_unseen && r->attempts < params_.max_attempts) {
        // Not in the hose and not seen: stereo mostly loses a boll right under the camera, so
        // it is most likely still there: try again at its remembered place.
        r->status = BollRecord::Status::kCandidate;
        out.retry.push_back(p.id);
      } else {
        if (r) r->status = BollRecord::Status::kUncertain;
        out.unseen.push_back(p.id);
      }
      pending_.erase(pending_.begin() + static_cast<long>(k));
      continue;
    }
    ++k;
  }
  out.reappeared = reappeared_;
  // Forget candidates unseen for long; keep the table bounded.
  records_.erase(std::remove_if(records_.begin(), records_.end(),
                                [&](const BollRecord& r) {
                                  return r.status == BollRecord::Status::kCandidate &&
                                         stamp - r.last_seen > kForgetAfter;
                                }),
                 records_.end());
  while (records_.size() > kMaxRecords) {
    auto oldest = records_.end();
    for (auto it = records_.begin(); it != records_.end(); ++it)
      if (it->status != BollRecord::Status::kPending &&
          (oldest == records_.end() || it->last_seen < oldest->last_seen))
        oldest = it;
    if (oldest == records_.end()) break;
    records_.erase(oldest);
  }
  return out;
}

BollRecord* BollMemory::adoptTrack(uint32_t id, double along, double h, double v,
                                   const std::vector<BollTarget>& frame) {
  // The tracker may lose a boll (stereo fails for a while) and start a new track for it: the
  // nearest record within verify_radius that is not in this frame is the same boll.
  const double radius = params_.verify_radius;
  BollRecord* best = nullptr;
  double best_d = radius;
  for (auto& r : records_) {
    if (!std::isfinite(r.along)) continue;
    const double d = rowDistance(r.along, r.horizontal, r.vertical, along, h, v);
    if (d > best_d) continue;
    bool in_frame = false;
    for (const auto& b : frame)
      if (b.id == r.id) in_frame = true;
    if (in_frame) continue;
    best = &r;
    best_d = d;
  }
  if (!best) return nullptr;
  for (auto& p : pending_)
    if (p.id == best->id) p.id = id;
  best->id = id;
  reconsider(*best);
  return best;
}

bool BollMemory::isCandidate(const BollRecord& r) const {
  return r.status == BollRecord::Status::kCandidate &&
         static_cast<int>(r.times_seen) >= params_.min_times_seen &&
         last_frame_ - r.last_seen <= params_.candidate_max_age && std::isfinite(r.along) &&
         std::isfinite(r.horizontal) && std::isfinite(r.vertical);
}

bool BollMemory::inReach(const BollRecord& r) const {
  return r.horizontal >= 0.0 && r.horizontal <= params_.horizontal_reach &&
         r.vertical >= params_.vertical_min && r.vertical <= params_.vertical_max;
}

std::vector<const BollRecord*> BollMemory::candidates() const {
  std::vector<const BollRecord*> out;
  if (!std::isfinite(progressNow())) return out;
  for (const auto& r : records_)
    if (isCandidate(r) && inReach(r)) out.push_back(&r);
  return out;
}

bool BollMemory::maturing(double lo, double hi) const {
  for (const auto& r : records_) {
    if (r.status != BollRecord::Status::kCandidate || r.last_seen < last_frame_) continue;
    if (static_cast<int>(r.times_seen) >= params_.min_times_seen || !inReach(r)) continue;
    const double x = relativeX(r);
    if (x >= lo && x <= hi) return true;
  }
  return false;
}

void BollMemory::startVerification(uint32_t id, double after) {
  BollRecord* r = find(id);
  if (!r) return;
  r->status = BollRecord::Status::kPending;
  for (auto& p : pending_)
    if (p.id == id) {
      p.after = after;
      p.absent = 0;
      return;
    }
  pending_.push_back({id, r->along, r->horizontal, r->vertical, after, 0, r->hose_evidence});
}

void BollMemory::reconsider(BollRecord& r) {
  // A boll settled as gone but seen again at its place is still there: retry or give up.
  using S = BollRecord::Status;
  if (r.status != S::kPicked && r.status != S::kUncertain) return;
  reappeared_.emplace_back(r.id, r.status);
  r.status = r.attempts >= params_.max_attempts ? S::kGivenUp : S::kCandidate;
}

void BollMemory::beginAttempt(uint32_t id) {
  if (BollRecord* r = find(id)) r->hose_evidence = false;
  for (auto& p : pending_)
    if (p.id == id) p.hose = false;
}

void BollMemory::hoseEvidence(uint32_t id) {
  if (BollRecord* r = find(id)) r->hose_evidence = true;
  for (auto& p : pending_)
    if (p.id == id) p.hose = true;
}

uint32_t BollMemory::claimNeighbour(uint32_t id, double radius) {
  const BollRecord* t = find(id);
  if (!t) return 0;
  BollRecord* best = nullptr;
  double best_d = radius;
  for (auto& r : records_) {
    if (r.id == id || r.status != BollRecord::Status::kCandidate) continue;
    const double d = rowDistance(r.along, r.horizontal, r.vertical, t->along, t->horizontal, t->vertical);
    if (d <= best_d) {
      best = &r;
      best_d = d;
    }
  }
  if (!best) return 0;
  best->status = BollRecord::Status::kPicked;
  best->hose_evidence = true;
  return best->id;
}

void BollMemory::markSkipped(uint32_t id) {
  if (BollRecord* r = find(id)) r->status = BollRecord::Status::kSkipped;
}

void BollMemory::countAttempt(uint32_t id) {
  if (BollRecord* r = find(id)) ++r->attempts;
}

double BollMemory::clearDepth(double lo, double hi, double v_lo, double v_hi, uint32_t except) const {
  if (lo > hi) std::swap(lo, hi);
  if (v_lo > v_hi) std::swap(v_lo, v_hi);
  const double c = params_.clearance_window;
  double depth = std::numeric_limits<double>::infinity();
  for (const auto& r : records_) {
    if (r.id == except || r.status == BollRecord::Status::kPicked || !std::isfinite(r.along)) continue;
    if (r.horizontal < 0.0) continue;  // left of the nozzle's home: never in the way
    // Distance from the boll to the swept box in the (along, height) plane.
    const double dx = std::max({lo - r.along, 0.0, r.along - hi});
    const double dv = std::max({v_lo - r.vertical, 0.0, r.vertical - v_hi});
    const double d2 = dx * dx + dv * dv;
    if (d2 >= c * c) continue;
    depth = std::min(depth, r.horizontal - std::sqrt(c * c - d2));  // nozzle and boll just touch
  }
  return depth;
}

}  // namespace task
}  // namespace cotton_rover
