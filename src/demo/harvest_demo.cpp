// The demo's harvest report (see harvest_demo.h).
#include "cotton_rover/demo/harvest_demo.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>

namespace cotton_rover {
namespace demo {

HarvestDemo::HarvestDemo(const sim::WorldParams& world, std::shared_ptr<const control::Path> path,
                         const HarvestDemoParams& params, const eval::ReachEnvelope& reach,
                         int attempts, int row)
    : params_(params),
      reach_(reach),
      attempts_(attempts),
      pick_(world.pick),
      field_(world.field, world.ground_zones, world.gps_zones, static_cast<uint64_t>(world.seed)),
      row_(row),
      navigation_(path, params.navigation) {
  for (const auto& b : field_.bolls()) start_states_.push_back(b.state);
}

void HarvestDemo::start(double time) {
  if (started_) return;
  started_ = true;
  start_time_ = time;
}

void HarvestDemo::addPose(double time, const common::Pose2D& truth) {
  navigation_.addPose(time, truth);
  if (!started_) return;
  const Eigen::Vector2d rel = Eigen::Vector2d(truth.x, truth.y) - field_.rowStart(row_);
  covered_ = std::max(covered_, rel.dot(field_.rowDirection()));
}

void HarvestDemo::setBollStates(const std::vector<std::pair<uint32_t, sim::BollState>>& states) {
  std::unordered_map<uint32_t, size_t> index;
  auto& bolls = field_.bolls();
  for (size_t i = 0; i < bolls.size(); ++i) index[bolls[i].id] = i;
  for (const auto& s : states) {
    const auto it = index.find(s.first);
    if (it != index.end()) bolls[it->second].state = s.second;
  }
}

eval::PickingTable HarvestDemo::table(double time) const {
  const auto fates = eval::bollFates(field_, start_states_, row_, reach_);
  return eval::pickingTable(fates, pick_, attempts_, started_ ? time - start_time_ : 0.0,
                            covered_);
}

bool HarvestDemo::targetsMet(double time) const {
  const auto t = table(time);
  return t.reachable > 0 && t.picked > 0 && t.mrr_reachable >= params_.mrr_reachable_target &&
         t.asr >= params_.asr_ceiling_target * t.asr_ceiling &&
         t.seconds_per_boll <= params_.seconds_per_boll_target && navigation_.targetsMet();
}

std::string HarvestDemo::summary(const std::string& outcome, double time) const {
  const auto t = table(time);
  std::string out = "=== cotton_rover demo: a simulated harvest of the paper's picking row ===\n";
  out += "fake Arduinos behind ptys, the serial bridges, the dual EKF, the boll detector (stereo\n"
         "YOLO), the harvest state machine and the navigation node; figures from the simulator's\n"
         "ground truth.\n\n";
  out += eval::formatPickingTable(t);
  out += "\nabsolute path error [m] of the true base_link:\n";
  out += eval::formatTable2(navigation_.table());
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "\ntargets: MRR of the reachable bolls %.1f %% (>= %.1f), ASR %.1f %% = %.1f %% of the "
                "end-effector ceiling %.1f %% (>= %.0f %%), %.2f s per boll (<= %.2f), row mean %.3f m "
                "(<= %.3f): %s\nharvest: %s\n",
                100.0 * t.mrr_reachable, 100.0 * params_.mrr_reachable_target, 100.0 * t.asr,
                t.asr_ceiling > 0 ? 100.0 * t.asr / t.asr_ceiling : 0.0, 100.0 * t.asr_ceiling,
                100.0 * params_.asr_ceiling_target, t.seconds_per_boll, params_.seconds_per_boll_target,
                navigation_.rowMean(), params_.navigation.row_mean_target,
                targetsMet(time) ? "met" : "NOT met", outcome.c_str());
  return out + buf;
}

}  // namespace demo
}  // namespace cotton_rover
