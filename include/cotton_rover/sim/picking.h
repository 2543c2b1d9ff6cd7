#pragma once
/// @file picking.h
/// End-effector / boll interaction: when the nozzle comes within reach of an open boll the boll is
/// REACHED; with suction on, after a dwell the pick resolves with a probability that falls with
/// the alignment error and with the boll's size and adhesion.  A failed pick leaves the boll
/// REACHED on the plant (the paper's main failure: "could not be pulled into the vacuum") or,
/// rarely, knocks it to the ground (DROPPED).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "cotton_rover/common/params.h"
#include "cotton_rover/sim/field.h"
#include "cotton_rover/sim/rng.h"

namespace cotton_rover {
namespace sim {

/// Pick success model (calibrated to the paper: ASR 78.5 %, MRR 95 %).
struct PickParams {
  double capture_distance = 0.04;   ///< [m] nozzle centre to boll surface that engages the boll
  double dwell_time = 0.5;          ///< [s] engaged time before the pick resolves
  double max_success = 0.97;        ///< success at zero error, small boll, brush on
  double alignment_std = 0.05;      ///< [m] success x exp(-0.5 (e / std)^2)
  double nozzle_diameter = 0.076;   ///< [m] 3 in hose (paper)
  double oversize_slope = 3.0;      ///< success loss per unit of (diameter / nozzle - 0.8)
  double adhesion_weight = 0.15;    ///< success x (1 - w adhesion)
  double brush_off_factor = 0.3;    ///< success factor with the brush roll off
  double retry_factor = 0.6;        ///< success factor per earlier failed attempt
  double drop_probability = 0.05;   ///< a failed pick knocks the boll off

  template <class V>
  void visit(V& v) {
    v.number("capture_distance", capture_distance, 0.0, 0.5, "m",
             "nozzle centre to boll surface distance at which suction engages the boll (estimate)");
    v.number("dwell_time", dwell_time, 0.0, 10.0, "s", "engaged time before the pick resolves (estimate)");
    v.number("max_success", max_success, 0.0, 1.0, "1", "success probability at zero error (calibrated)");
    v.number("alignment_std", alignment_std, 0.001, 1.0, "m", "alignment error scale (calibrated)");
    v.number("nozzle_diameter", nozzle_diameter, 0.01, 0.3, "m", "vacuum hose diameter (paper: 3 in)");
    v.number("oversize_slope", oversize_slope, 0.0, 100.0, "1",
             "success loss per unit of diameter/nozzle above 0.8 (estimate)");
    v.number("adhesion_weight", adhesion_weight, 0.0, 1.0, "1", "success loss for a firmly held boll (estimate)");
    v.number("brush_off_factor", brush_off_factor, 0.0, 1.0, "1", "success factor without the brush roll (estimate)");
    v.number("retry_factor", retry_factor, 0.0, 1.0, "1", "success factor per earlier failed attempt (estimate)");
    v.number("drop_probability", drop_probability, 0.0, 1.0, "1",
             "probability a failed pick knocks the boll to the ground (estimate)");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// Success probability of one pick attempt.
double pickProbability(const PickParams& p, double alignment_error, double diameter, double adhesion,
                       int previous_attempts, bool brush, double suction);

/// One resolved pick attempt (for logs and tests).
struct PickEvent {
  int64_t stamp_ns = 0;
  uint32_t boll_id = 0;
  bool success = false;
  double alignment_error = 0.0;  ///< [m]
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< boll centre - nozzle at that error, map [m]
  double probability = 0.0;
  BollState result = BollState::kReached;
};

/// Tracks engagements and resolves picks.
class PickModel {
 public:
  PickModel(const PickParams& params, uint64_t seed);
  /// Advance by dt with the nozzle at `nozzle_map` [m]; mutates boll states in `field`.
  void step(int64_t now_ns, double dt, const Eigen::Vector3d& nozzle_map, double suction, bool brush,
            Field& field);
  /// Resolved attempts since the last call.
  std::vector<PickEvent> drainEvents();
  /// Successful picks so far (each sends one boll up the hose).
  size_t successes() const { return successes_; }

 private:
  struct Engagement {
    int boll = -1;
    double time = 0.0;
    double min_error = 1e9;
    Eigen::Vector3d min_offset = Eigen::Vector3d::Zero();
    bool resolved = false;  // attempt made; a retry needs the nozzle to leave and come back
  };
  PickParams params_;
  Rng rng_;
  std::vector<Engagement> engaged_;
  std::vector<PickEvent> events_;
  size_t successes_ = 0;
};

}  // namespace sim
}  // namespace cotton_rover
