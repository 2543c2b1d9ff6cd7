// Pick success model (see picking.h).
#include "cotton_rover/sim/picking.h"

#include <algorithm>
#include <cmath>

namespace cotton_rover {
namespace sim {

double pickProbability(const PickParams& p, double alignment_error, double diameter, double adhesion,
                       int previous_attempts, bool brush, double suction) {
  if (!std::isfinite(alignment_error) || !std::isfinite(diameter)) return 0.0;
  const double e = alignment_error / p.alignment_std;
  double prob = p.max_success * std::exp(-0.5 * e * e);
  const double over = diameter / p.nozzle_diameter - 0.8;
  if (over > 0.0) prob *= std::max(0.0, 1.0 - p.oversize_slope * over);
  prob *= 1.0 - p.adhesion_weight * std::min(1.0, std::max(0.0, adhesion));
  if (!brush) prob *= p.brush_off_factor;
  prob *= std::pow(p.retry_factor, std::max(0, previous_attempts));
  prob *= std::min(1.0, std::max(0.0, suction));
  return std::min(1.0, std::max(0.0, prob));
}

PickModel::PickModel(const PickParams& params, uint64_t seed) : params_(params), rng_(seed, kStreamPick) {}

void PickModel::step(int64_t now_ns, double dt, const Eigen::Vector3d& nozzle, double suction, bool brush,
                     Field& field) {
  auto& bolls = field.bolls();
  const double reach = params_.capture_distance + 0.1;  // coarse pre-filter [m]
  for (size_t i = 0; i < bolls.size(); ++i) {
    Boll& b = bolls[i];
    if (b.state != BollState::kOpen && b.state != BollState::kReached) continue;
    const Eigen::Vector3d d = b.position - nozzle;
    if (std::fabs(d.x()) > reach || std::fabs(d.y()) > reach || std::fabs(d.z()) > reach) continue;
    const double err = d.norm();
    auto it = std::find_if(engaged_.begin(), engaged_.end(),
                           [&](const Engagement& e) { return e.boll == static_cast<int>(i); });
    const bool within = err <= params_.capture_distance + 0.5 * b.diameter;
    if (within) {
      b.reached = true;
      if (b.state == BollState::kOpen) b.state = BollState::kReached;
      if (suction < 0.5) continue;  // touched, but nothing pulls it in
      if (it == engaged_.end()) {
        engaged_.push_back(Engagement{static_cast<int>(i), 0.0, err, d, false});
        it = engaged_.end() - 1;
      }
      if (it->resolved) continue;
      it->time += dt;
      if (err < it->min_error) {
        it->min_error = err;
        it->min_offset = d;
      }
    }
  }
  // Resolve engagements that dwelt long enough; drop those the nozzle left.
  for (size_t k = 0; k < engaged_.size();) {
    Engagement& e = engaged_[k];
    Boll& b = bolls[e.boll];
    const double err = (b.position - nozzle).norm();
    const bool within = err <= params_.capture_distance + 0.5 * b.diameter;
    if (e.resolved) {
      if (!within) engaged_.erase(engaged_.begin() + static_cast<long>(k));
      else ++k;
    } else if (e.time >= params_.dwell_time) {
      PickEvent ev;
      ev.stamp_ns = now_ns;
      ev.boll_id = b.id;
      ev.alignment_error = e.min_error;
      ev.offset = e.min_offset;
      ev.probability = pickProbability(params_, e.min_error, b.diameter, b.adhesion, b.attempts, brush, suction);
      ev.success = rng_.bernoulli(ev.probability);
      ++b.attempts;
      if (ev.success) {
        b.state = BollState::kPicked;
        ++successes_;
      }
      else if (rng_.bernoulli(params_.drop_probability)) b.state = BollState::kDropped;
      else b.state = BollState::kReached;
      ev.result = b.state;
      events_.push_back(ev);
      e.resolved = true;
      ++k;
    } else if (!within || suction < 0.5) {
      engaged_.erase(engaged_.begin() + static_cast<long>(k));
    } else {
      ++k;
    }
  }
}

std::vector<PickEvent> PickModel::drainEvents() {
  std::vector<PickEvent> out;
  out.swap(events_);
  return out;
}

}  // namespace sim
}  // namespace cotton_rover
