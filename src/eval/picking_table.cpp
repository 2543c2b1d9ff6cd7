#include "cotton_rover/eval/picking_table.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace cotton_rover {
namespace eval {

Eigen::Vector3d envelopePosition(const sim::Field& field, int row, const Eigen::Vector3d& position,
                                 const ReachEnvelope& env) {
  const Eigen::Vector2d rel = position.head<2>() - field.rowStart(row);
  const double lateral = rel.dot(field.rowLeft());  // + = left of the row centre line
  const double ground = field.height(position.x(), position.y());
  return {rel.dot(field.rowDirection()), env.base_y - lateral, position.z() - ground - env.base_z};
}

bool insideEnvelope(const sim::Field& field, int row, const Eigen::Vector3d& position,
                    const ReachEnvelope& env) {
  const Eigen::Vector3d e = envelopePosition(field, row, position, env);
  const double h = e.y(), height = e.z();
  return h >= 0.0 && h <= env.horizontal_reach && height >= 0.0 && height <= env.vertical_travel;
}

std::vector<BollFate> bollFates(const sim::Field& field, const std::vector<sim::BollState>& start,
                                int row, const ReachEnvelope& env) {
  std::vector<BollFate> out;
  const auto& bolls = field.bolls();
  for (size_t i = 0; i < bolls.size() && i < start.size(); ++i) {
    const sim::Boll& b = bolls[i];
    if (field.plants()[static_cast<size_t>(b.plant)].row != row) continue;
    BollFate f;
    f.id = b.id;
    f.start = start[i];
    f.end = b.state;
    f.position = b.position;
    f.diameter = b.diameter;
    f.adhesion = b.adhesion;
    f.reachable = insideEnvelope(field, row, b.position, env);
    out.push_back(f);
  }
  return out;
}

double pickCeiling(const sim::PickParams& p, double diameter, double adhesion, int attempts) {
  double still_there = 1.0, picked = 0.0;
  for (int k = 0; k < attempts; ++k) {
    const double q = sim::pickProbability(p, 0.0, diameter, adhesion, k, true, 1.0);
    picked += still_there * q;
    still_there *= (1.0 - q) * (1.0 - p.drop_probability);
  }
  return picked;
}

PickingTable pickingTable(const std::vector<BollFate>& fates, const sim::PickParams& pick,
                          int attempts, double duration, double distance) {
  PickingTable t;
  double ceiling = 0.0;
  for (const BollFate& f : fates) {
    if (f.start != sim::BollState::kOpen) continue;
    ++t.present;
    const bool picked = f.end == sim::BollState::kPicked;
    const bool reached = picked || f.end == sim::BollState::kReached || f.end == sim::BollState::kDropped;
    t.picked += picked;
    t.reached += reached;
    t.dropped += f.end == sim::BollState::kDropped;
    if (f.reachable) {
      ++t.reachable;
      t.reachable_picked += picked;
      t.reachable_reached += reached;
      ceiling += std::isfinite(f.adhesion) ? pickCeiling(pick, f.diameter, f.adhesion, attempts)
                                           : std::numeric_limits<double>::quiet_NaN();
    }
  }
  t.left = t.present - t.picked;
  const auto ratio = [](int a, int b) { return b > 0 ? static_cast<double>(a) / b : 0.0; };
  t.asr = ratio(t.picked, t.present);
  t.mrr = ratio(t.reached, t.present);
  t.asr_reachable = ratio(t.reachable_picked, t.reachable);
  t.mrr_reachable = ratio(t.reachable_reached, t.reachable);
  t.asr_ceiling = t.present > 0 ? ceiling / t.present : 0.0;
  t.duration = duration;
  t.distance = distance;
  t.seconds_per_boll = t.picked > 0 ? duration / t.picked : 0.0;
  return t;
}

std::string formatPickingTable(const PickingTable& t) {
  std::ostringstream s;
  char line[200];
  s << "Picking (the paper's Table 3 layout; paper tests: 22 Nov 2019 / 2 Dec 2019)\n";
  std::snprintf(line, sizeof line, "  %-34s %10s %10s %10s\n", "", "ours", "22 Nov", "2 Dec");
  s << line;
  const auto row_i = [&](const char* name, int ours, const char* a, const char* b) {
    std::snprintf(line, sizeof line, "  %-34s %10d %10s %10s\n", name, ours, a, b);
    s << line;
  };
  const auto row_f = [&](const char* name, double ours, const char* a, const char* b, const char* fmt) {
    char v[32];
    std::snprintf(v, sizeof v, fmt, ours);
    std::snprintf(line, sizeof line, "  %-34s %10s %10s %10s\n", name, v, a, b);
    s << line;
  };
  row_i("bolls present", t.present, "84", "115");
  row_i("bolls picked", t.picked, "67", "89");
  row_i("bolls left", t.left, "17", "26");
  row_f("ASR (picked / present) [%]", 100.0 * t.asr, "80", "77", "%.1f");
  row_f("MRR (reached / present) [%]", 100.0 * t.mrr, "94", "96", "%.1f");
  row_f("distance covered [m]", t.distance, "5.3", "5.3", "%.2f");
  row_f("time per picked boll [s]", t.seconds_per_boll, "-", "-", "%.2f");
  row_i("bolls inside the workspace", t.reachable, "-", "-");
  row_f("ASR of those [%]", 100.0 * t.asr_reachable, "-", "-", "%.1f");
  row_f("MRR of those [%]", 100.0 * t.mrr_reachable, "-", "-", "%.1f");
  row_f("end-effector ceiling of ASR [%]", 100.0 * t.asr_ceiling, "-", "-", "%.1f");
  row_i("bolls dropped", t.dropped, "-", "-");
  row_f("harvest time [s]", t.duration, "-", "-", "%.1f");
  return s.str();
}

}  // namespace eval
}  // namespace cotton_rover
