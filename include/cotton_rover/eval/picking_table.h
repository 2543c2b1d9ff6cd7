#pragma once
/// @file picking_table.h
/// The paper's picking figures from ground truth: bolls present, picked, left, the Action Success
/// Ratio (ASR = picked / present) and the Manipulator Reaching Ratio (MRR = reached / present,
/// "bolls seen and attempted"), seconds per boll and distance — beside the paper's two tests.
/// Also the same ratios over the bolls the manipulator can reach at all (its workspace from the
/// row centre line), and the ASR ceiling of the end-effector model (sim::PickParams): what
/// perfectly aligned attempts (as many as the harvest allows) on every reachable boll would pick.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cotton_rover/common/params.h"
#include "cotton_rover/sim/field.h"
#include "cotton_rover/sim/picking.h"

namespace cotton_rover {
namespace eval {

/// Where the nozzle can go with base_link on the row centre line, heading along the row.
struct ReachEnvelope {
  double base_y = 0.30;          ///< manipulator_link (nozzle at home) left of base_link [m]
  double base_z = 0.27;          ///< manipulator_link above the ground [m]
  double horizontal_reach = 0.58;  ///< usable horizontal travel towards -y [m]
  double vertical_travel = 1.90;   ///< [m]

  template <class V>
  void visit(V& v) {
    v.number("base_y", base_y, -2.0, 2.0, "m", "manipulator_link left of base_link");
    v.number("base_z", base_z, 0.0, 3.0, "m", "manipulator_link above the ground");
    v.number("horizontal_reach", horizontal_reach, 0.01, 2.0, "m", "usable horizontal travel");
    v.number("vertical_travel", vertical_travel, 0.01, 5.0, "m", "vertical travel");
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

/// One boll at the start and at the end of a run (from the simulator's truth).
struct BollFate {
  uint32_t id = 0;
  sim::BollState start = sim::BollState::kOpen;
  sim::BollState end = sim::BollState::kOpen;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< map, at the start [m]
  double diameter = 0.065;    ///< [m]
  double adhesion = 0.0;      ///< 0..1 (NaN when unknown: no ceiling)
  bool reachable = false;     ///< inside the ReachEnvelope
};

/// The picking table.
struct PickingTable {
  int present = 0;            ///< open at the start
  int picked = 0;             ///< present and picked
  int reached = 0;            ///< present and reached by the end-effector (picked or not)
  int dropped = 0;            ///< knocked to the ground
  int left = 0;               ///< present - picked
  int reachable = 0;          ///< present and inside the workspace
  int reachable_picked = 0;
  int reachable_reached = 0;
  double asr = 0.0;           ///< picked / present
  double mrr = 0.0;           ///< reached / present
  double asr_reachable = 0.0; ///< reachable_picked / reachable
  double mrr_reachable = 0.0; ///< reachable_reached / reachable
  double asr_ceiling = 0.0;   ///< expected ASR of perfectly aligned picks of every reachable boll [1]
  double duration = 0.0;      ///< harvest time [s]
  double distance = 0.0;      ///< distance covered: farthest point of base_link along the row [m]
  double seconds_per_boll = 0.0;  ///< duration / picked (0 when nothing was picked)
};

/// Is a boll at map `position` inside the workspace of a rover centred on row `row` of `field`?
/// Where `position` is for the arm of a rover on row `row`'s centre line: x = along the row from
/// its start, y = the horizontal axis position it needs (h), z = its height above manipulator_link.
Eigen::Vector3d envelopePosition(const sim::Field& field, int row, const Eigen::Vector3d& position,
                                 const ReachEnvelope& env);
bool insideEnvelope(const sim::Field& field, int row, const Eigen::Vector3d& position,
                    const ReachEnvelope& env);

/// Fates of the bolls of `field` given their states at the start (`start[i]` = state of
/// field.bolls()[i] at the start; the rover works row `row`).
std::vector<BollFate> bollFates(const sim::Field& field, const std::vector<sim::BollState>& start,
                                int row, const ReachEnvelope& env);

/// Success probability of perfectly aligned picks (brush on, full suction) within `attempts`
/// attempts, a failed one knocking the boll off with the model's drop probability.
double pickCeiling(const sim::PickParams& p, double diameter, double adhesion, int attempts);

/// Table from fates; `pick` and `attempts` (the harvest's max_attempts) give the ceiling (bolls
/// with NaN adhesion make it NaN).
PickingTable pickingTable(const std::vector<BollFate>& fates, const sim::PickParams& pick,
                          int attempts, double duration, double distance);

/// The table as text, our column beside the paper's two tests (22 Nov / 2 Dec 2019).
std::string formatPickingTable(const PickingTable& t);

}  // namespace eval
}  // namespace cotton_rover
