#pragma once
/// @file harvest_demo.h
/// The demo's harvest report: while the harvest node picks its way along the simulated row,
/// collect the true pose (path error, distance) and the bolls' fates from the simulator's ground
/// truth, then print the paper's picking table beside its navigation table (Table 2).  The field
/// is rebuilt from the scenario file (same seed, same bolls), so the report knows each boll's
/// size, adhesion and whether the manipulator can reach it at all.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cotton_rover/common/articulated_kinematics.h"
#include "cotton_rover/common/params.h"
#include "cotton_rover/control/path.h"
#include "cotton_rover/demo/navigation_demo.h"
#include "cotton_rover/eval/picking_table.h"
#include "cotton_rover/sim/field.h"
#include "cotton_rover/sim/world.h"

namespace cotton_rover {
namespace demo {

/// Targets of issue 8 (the paper's figures are printed beside ours).
struct HarvestDemoParams {
  double timeout = 900.0;               ///< give up after this much sim time [s]
  double mrr_reachable_target = 0.99;   ///< reached / bolls inside the workspace
  double asr_ceiling_target = 0.95;     ///< ASR / the end-effector model's ceiling
  double seconds_per_boll_target = 2.0; ///< harvest time / bolls picked [s]
  NavigationDemoParams navigation;

  HarvestDemoParams() {
    navigation.row_mean_target = 0.05;
    navigation.max_target = 0.25;
  }
  template <class V>
  void visit(V& v) {
    v.number("timeout", timeout, 10.0, 36000.0, "s", "demo time limit (sim time)");
    v.number("mrr_reachable_target", mrr_reachable_target, 0.0, 1.0, "1",
             "lowest acceptable MRR over the bolls inside the workspace");
    v.number("asr_ceiling_target", asr_ceiling_target, 0.0, 1.0, "1",
             "lowest acceptable ASR as a fraction of the end-effector model's ceiling");
    v.number("seconds_per_boll_target", seconds_per_boll_target, 0.1, 100.0, "s",
             "highest acceptable harvest time per picked boll");
    v.group("navigation", navigation);
  }
  std::vector<std::string> validate() const { return common::validateParams(*this); }
};

class HarvestDemo {
 public:
  /// `world`: the scenario the simulator runs (its field is rebuilt here); `reach` and
  /// `attempts`: the harvest's workspace and max_attempts; `row`: the row the harvest works.
  HarvestDemo(const sim::WorldParams& world, std::shared_ptr<const control::Path> path,
              const HarvestDemoParams& params, const eval::ReachEnvelope& reach, int attempts,
              int row = 0);

  /// The harvest started at `time` [s] (sim time).
  void start(double time);
  bool started() const { return started_; }
  /// A true base_link pose at `time` (path error; the distance covered is the farthest point
  /// reached along the row from its start, as the paper's 5.3 m).
  void addPose(double time, const common::Pose2D& truth);
  /// Boll states from the simulator's truth (id, state); unknown ids are ignored.
  void setBollStates(const std::vector<std::pair<uint32_t, sim::BollState>>& states);
  /// The picking table at `time`.
  eval::PickingTable table(double time) const;
  /// Both tables and the verdict; `outcome` says how the harvest ended.
  std::string summary(const std::string& outcome, double time) const;
  /// The picking targets and the navigation targets met.
  bool targetsMet(double time) const;
  const HarvestDemoParams& params() const { return params_; }

 private:
  HarvestDemoParams params_;
  eval::ReachEnvelope reach_;
  int attempts_ = 2;
  sim::PickParams pick_;
  sim::Field field_;
  std::vector<sim::BollState> start_states_;
  int row_ = 0;
  NavigationDemo navigation_;
  bool started_ = false;
  double start_time_ = 0.0;
  double covered_ = 0.0;  // [m] along the row from its start
};

}  // namespace demo
}  // namespace cotton_rover
