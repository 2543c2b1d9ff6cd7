// evaluate harvest: the whole harvest in lock-step on the simulated field, faster than real time,
// no ROS (eval::runHarvest: renderer -> detector/stereo/tracker -> harvest state machine ->
// navigator and manipulator controller model); prints the paper's picking table beside its
// navigation table, from the simulator's ground truth.
//
//   evaluate_harvest [--scenario FILE] [--navigation FILE] [--detector FILE] [--harvest FILE]
//       [--set key=value]... [--json OUT] [--timeout S] [--latency S] [--pose filter|truth]
//       [--localization FILE] [--pose-noise M] [--truth-detections] [--log] [--seeds N]
//       [--record DIR [--record-images HZ]]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "harvest_recorder.h"
#include "tool_common.h"
#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/eval/harvest_run.h"
#include "cotton_rover/eval/navigation_run.h"
#include "cotton_rover/eval/override_reader.h"
#include "cotton_rover/localization/dual_filter.h"
#include "cotton_rover/perception/detector_config.h"
#include "cotton_rover/task/harvest_config.h"

namespace cm = cotton_rover::common;
namespace cc = cotton_rover::control;
namespace ev = cotton_rover::eval;
namespace cs = cotton_rover::sim;
namespace cp = cotton_rover::perception;
namespace ct = cotton_rover::task;

namespace {

using cotton_rover::tools::exists;
using cotton_rover::tools::defaultFile;
using cotton_rover::tools::jsonString;

int usage(const std::string& error) {
  if (!error.empty()) std::cerr << "evaluate harvest: " << error << "\n";
  std::cerr << "usage: evaluate harvest [--scenario FILE] [--navigation FILE] [--detector FILE]\n"
               "         [--harvest FILE] [--set key=value]... [--json OUT] [--timeout S]\n"
               "         [--latency S] [--pose filter|truth] [--localization FILE] [--pose-noise M]\n"
               "         [--lead-in M] [--truth-detections] [--log] [--seeds N]\n"
               "         [--record DIR [--record-images HZ]]\n"
               "  --scenario    simulator scenario (default config/scenarios/paper_picking.yaml)\n"
               "  --navigation  navigation parameters (default config/navigation.yaml); the path is\n"
               "                generated from the scenario's rows\n"
               "  --detector    boll detector parameters (default config/boll_detector.yaml)\n"
               "  --harvest     harvest parameters (default config/harvest.yaml)\n"
               "  --set         override a key: harvest/<key>, detector/<key> (e.g.\n"
               "                detector/detector/confidence_threshold=0.4), navigation/<key>,\n"
               "                scenario/<key> (e.g. scenario/seed=7)\n"
               "  --latency     capture-to-task delay of the detections [s] (default 0.1)\n"
               "  --pose        filter (default): the dual EKF in the loop on the simulated IMUs, encoders\n"
               "                and RTK fixes, as on the rover (steer on the global filter, track in the\n"
               "                local filter's odom); truth: the simulator's true pose\n"
               "  --localization  localisation parameters with --pose filter (default\n"
               "                config/localization.yaml; /wheel_odom from config/wheel_odometry.yaml)\n"
               "  --pose-noise  with --pose truth: Gaussian noise on the true pose [m] (default 0)\n"
               "  --lead-in     path before the first row [m] (default 1.2: the rover starts 1 m before it)\n"
               "  --truth-detections  the renderer's boxes of the open bolls (visible >= 0.3) instead\n"
               "                of the detector (stereo and tracker still run): fast tuning runs\n"
               "  --log         print every state transition and event, and one line per boll never\n"
               "                reached (its cause, where it is for the arm, frames it was in view,\n"
               "                its nearest track; the renderer labels every frame, which costs time)\n"
               "  --seeds N     N fields: the scenario's seed, seed+1, ... (rows regenerated for each);\n"
               "                prints each seed's picking table, then mean and worst (default 1)\n"
               "  --record DIR  write the run (first seed) as a field run directory: run.yaml, path.path,\n"
               "                run_0.bag with the rover's topics, counts.csv from the truth, for\n"
               "                scripts/replay and scripts/report (docs/field_runs.md)\n"
               "  --record-images HZ  stereo pairs per second in the bag (default 0: none)\n"
               "  --json OUT    the figures: the first seed's at the top level, and \"mean\", \"worst\"\n"
               "                and \"seeds\" (asr, mrr, mrr_reachable, seconds_per_boll, count_error)\n";
  return 2;
}

std::string packageDir(const std::string& config_file) {
  return cotton_rover::tools::dirName(config_file) + "/..";  // config/<x>.yaml -> the package directory
}

/// Load `file` into `params` with the overrides of `prefix`; appends problems to `errors`.
template <class P>
void loadWith(const std::string& file, const std::string& prefix,
              const std::map<std::string, std::string>& all, std::map<std::string, bool>& used,
              P& params, std::vector<std::string>& errors, bool world = false) {
  std::map<std::string, std::string> mine;
  for (const auto& [k, v] : all)
    if (k.rfind(prefix, 0) == 0) mine[k.substr(prefix.size())] = v;
  const auto base = cm::YamlParamReader::fromFile(file);
  ev::OverrideReader reader(base, mine);
  std::vector<std::string> e;
  if constexpr (std::is_same<P, cs::WorldParams>::value) e = cs::loadWorldParams(reader, params);
  else e = cm::loadParams(reader, params);
  (void)world;
  for (const auto& x : e) errors.push_back(file + ": " + x);
  errors.insert(errors.end(), reader.errors().begin(), reader.errors().end());
  for (const auto& k : reader.used()) used[prefix + k] = true;
}

/// The figures of one seed that --seeds summarises.
struct SeedFigures {
  int seed = 0;
  int present = 0, picked = 0, machine_picked = 0;
  double asr = 0.0, mrr = 0.0, mrr_reachable = 0.0, seconds_per_boll = 0.0;
  double count_error = 0.0;  ///< |machine's picked - true picked| / true picked (0 when both are 0)
  bool finished = false;
  int reachable = 0;         ///< bolls inside the workspace
  int never_in_view = -1;    ///< of those, never reached and never visible >= 0.3 in a left frame (-1: no labels)
  /// MRR of the reachable bolls had every one in view been reached (-1: no labels).
  double mrrInViewBound() const {
    return never_in_view >= 0 && reachable > 0 ? 1.0 - static_cast<double>(never_in_view) / reachable : -1.0;
  }
};

SeedFigures figuresOf(int seed, const ev::HarvestRunResult& r) {
  SeedFigures f;
  f.seed = seed;
  f.present = r.picking.present;
  f.picked = r.picking.picked;
  f.machine_picked = static_cast<int>(r.status.bolls_picked);
  f.asr = r.picking.asr;
  f.mrr = r.picking.mrr;
  f.mrr_reachable = r.picking.mrr_reachable;
  f.seconds_per_boll = r.picking.seconds_per_boll;
  const int diff = std::abs(f.machine_picked - f.picked);
  f.count_error = f.picked > 0 ? static_cast<double>(diff) / f.picked : (diff > 0 ? 1.0 : 0.0);
  f.finished = r.finished;
  f.reachable = r.picking.reachable;
  f.never_in_view = r.reach_causes.never_in_view;
  return f;
}

std::string figuresJson(const SeedFigures& f, bool with_seed) {
  std::ostringstream o;
  o << "{\"asr\": " << f.asr << ", \"mrr\": " << f.mrr << ", \"mrr_reachable\": " << f.mrr_reachable
    << ", \"seconds_per_boll\": " << f.seconds_per_boll << ", \"count_error\": " << f.count_error;
  if (with_seed)
    o << ", \"seed\": " << f.seed << ", \"bolls_present\": " << f.present << ", \"bolls_picked\": " << f.picked
      << ", \"machine_picked\": " << f.machine_picked << ", \"finished\": " << (f.finished ? "true" : "false")
      << ", \"bolls_reachable\": " << f.reachable << ", \"never_in_view\": " << f.never_in_view;
  o << "}";
  return o.str();
}

/// One row of the seeds table; `counts` false leaves the count columns blank (mean, worst).
void printSeedRow(const char* label, const SeedFigures& f, bool counts) {
  auto count = [&](int n) { return counts ? std::to_string(n) : std::string(); };
  std::printf("  %-6s %7s %7s %8s %9.1f %%  %6.1f %%  %6.1f %%  %9.1f %%  %8.2f\n", label, count(f.present).c_str(),
              count(f.picked).c_str(), count(f.machine_picked).c_str(), 100.0 * f.count_error, 100.0 * f.asr,
              100.0 * f.mrr, 100.0 * f.mrr_reachable, f.seconds_per_boll);
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario = defaultFile("config/scenarios/paper_picking.yaml");
  std::string nav_file = defaultFile("config/navigation.yaml");
  std::string det_file = defaultFile("config/boll_detector.yaml");
  std::string harvest_file = defaultFile("config/harvest.yaml");
  std::string json;
  std::vector<std::string> sets;
  ev::HarvestRunOptions opt;
  bool print_log = false;
  double lead_in = 1.2;  // [m] the scenario starts the rover 1 m before the row
  int seeds = 1;
  std::string record_dir;
  double record_images = 0.0;
  std::string pose = "filter", localization_file = defaultFile("config/localization.yaml");
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&](std::string& out) {
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    std::string v;
    if (a == "--scenario" && next(v)) scenario = v;
    else if (a == "--navigation" && next(v)) nav_file = v;
    else if (a == "--detector" && next(v)) det_file = v;
    else if (a == "--harvest" && next(v)) harvest_file = v;
    else if (a == "--json" && next(v)) json = v;
    else if (a == "--set" && next(v)) sets.push_back(v);
    else if (a == "--timeout" && next(v)) opt.timeout = std::stod(v);
    else if (a == "--latency" && next(v)) opt.detection_latency = std::stod(v);
    else if (a == "--pose-noise" && next(v)) opt.pose_noise = std::stod(v);
    else if (a == "--pose" && next(v)) pose = v;
    else if (a == "--localization" && next(v)) localization_file = v;
    else if (a == "--log") print_log = opt.label_frames = true;
    else if (a == "--truth-detections") opt.truth_detections = true;
    else if (a == "--lead-in" && next(v)) lead_in = std::stod(v);
    else if (a == "--seeds" && next(v)) seeds = std::stoi(v);
    else if (a == "--record" && next(v)) record_dir = v;
    else if (a == "--record-images" && next(v)) record_images = std::stod(v);
    else if (a == "-h" || a == "--help") return usage("");
    else return usage("unknown or incomplete argument " + a);
  }

  if (pose != "filter" && pose != "truth") return usage("--pose must be filter or truth");
  if (pose == "filter" && opt.pose_noise > 0.0) return usage("--pose-noise needs --pose truth");
  cotton_rover::localization::LocalizationParams localization;
  if (pose == "filter") {
    try {
      const std::string wheel_file = defaultFile("config/wheel_odometry.yaml");
      std::vector<std::string> e = cm::loadParams(cm::YamlParamReader::fromFile(localization_file), localization);
      for (auto& x : e) x = localization_file + ": " + x;
      for (const auto& x : cm::loadParams(cm::YamlParamReader::fromFile(wheel_file), opt.wheel_odometry))
        e.push_back(wheel_file + ": " + x);
      if (!e.empty()) {
        std::cerr << "evaluate harvest: bad localisation parameters:\n" << cm::joinErrors(e) << "\n";
        return 1;
      }
    } catch (const std::exception& ex) {
      std::cerr << "evaluate harvest: " << ex.what() << "\n";
      return 1;
    }
    opt.localization = &localization;
  }
  const std::string pose_text =
      pose == "filter" ? "the dual EKF's (localisation in the loop: " + localization_file +
                             "; steered on the global filter, tracked in the local filter's odom)"
                       : "the simulator's true pose" +
                             (opt.pose_noise > 0.0 ? " + Gaussian noise " + std::to_string(opt.pose_noise) + " m"
                                                   : std::string());
  const std::string pose_short = pose == "filter" ? "pose: dual EKF" : "pose: true";

  std::map<std::string, std::string> all;
  std::string error;
  for (const auto& s : sets)
    if (!ev::parseOverride(s, all, error)) return usage(error);
  std::map<std::string, bool> used;
  std::vector<std::string> errors;
  cs::WorldParams world;
  cc::NavigationConfig nav;
  cp::BollDetectorConfig det;
  ct::HarvestNodeConfig harvest;
  try {
    loadWith(scenario, "scenario/", all, used, world, errors);
    loadWith(nav_file, "navigation/", all, used, nav, errors);
    loadWith(det_file, "detector/", all, used, det, errors);
    loadWith(harvest_file, "harvest/", all, used, harvest, errors);
  } catch (const std::exception& e) {
    std::cerr << "evaluate harvest: " << e.what() << "\n";
    return 1;
  }
  for (const auto& [k, v] : all)
    if (!used.count(k)) errors.push_back("--set " + k + "=" + v + ": no such key (prefix harvest/, detector/, navigation/ or scenario/)");
  if (!errors.empty()) {
    std::cerr << "evaluate harvest: bad parameters:\n" << cm::joinErrors(errors) << "\n";
    return 1;
  }
  det.resolvePaths(packageDir(det_file));

  const ev::ReachEnvelope reach = ev::reachEnvelopeFor(world, harvest.harvest);

  if (seeds < 1 || seeds > 1000) return usage("--seeds must be 1..1000");
  const auto& dp = det.perception.detector;
  char detector_text[600];
  if (opt.truth_detections)
    std::snprintf(detector_text, sizeof detector_text, "none (the renderer's truth boxes, visible >= %.1f)",
                  opt.truth_min_visible);
  else
    std::snprintf(detector_text, sizeof detector_text, "%s (confidence %.2f, NMS %.2f, box voting %s)",
                  dp.model_weights.c_str(), dp.confidence_threshold, dp.nms_threshold,
                  dp.box_voting_iou > 0.0 ? ("at IoU " + std::to_string(dp.box_voting_iou).substr(0, 4)).c_str()
                                          : "off");
  std::printf("evaluate harvest: conditions: %s, seeds %d..%d, lock-step; pose for steering and tracking: "
              "%s; detector: %s; motion triangulation %s\n",
              scenario.c_str(), world.seed, world.seed + seeds - 1, pose_text.c_str(), detector_text,
              det.perception.motion.enabled ? "on" : "off");
  if (!sets.empty()) {
    std::printf("evaluate harvest: overrides:");
    for (const auto& s : sets) std::printf(" %s", s.c_str());
    std::printf("\n");
  }
  std::vector<SeedFigures> figures;
  ev::HarvestRunResult first;
  bool all_finished = true;
  for (int k = 0; k < seeds; ++k) {
    cs::WorldParams wk = world;
    wk.seed = world.seed + k;
    ev::HarvestRunResult r;
    std::shared_ptr<const cc::Path> path;
    try {
      path = std::make_shared<cc::Path>(ev::harvestPathForScenario(wk, nav, lead_in));
      std::printf("\n== seed %d: path %.2f m (the scenario's rows with a lead-in)\n", wk.seed, path->length());
      std::fflush(stdout);
      std::unique_ptr<cotton_rover::tools::HarvestRecorder> recorder;
      ev::HarvestRunOptions ok = opt;
      if (k == 0 && !record_dir.empty()) {
        cotton_rover::tools::HarvestRecorderOptions ro;
        ro.run_dir = record_dir;
        ro.image_rate = record_images;
        const std::string wheel_file = defaultFile("config/wheel_odometry.yaml");
        const auto errors_w = cm::loadParams(cm::YamlParamReader::fromFile(wheel_file), ro.wheel_odometry);
        if (!errors_w.empty()) throw std::invalid_argument(wheel_file + ": " + cm::joinErrors(errors_w));
        recorder = std::make_unique<cotton_rover::tools::HarvestRecorder>(ro);
        ok.observer = recorder.get();
      }
      r = ev::runHarvest(wk, nav, path, det.perception, harvest.harvest, reach, ok);
      if (recorder) {
        const std::string detector = opt.truth_detections ? "truth" : det.perception.detector.model_weights;
        std::vector<std::string> fields{"scenario: \"" + scenario + "\"", "seed: " + std::to_string(wk.seed),
                                        std::string("pose_source: ") + (pose == "filter" ? "global_filter" : "truth"),
                                        "detector: \"" + detector + "\""};
        for (const auto& s : sets) fields.push_back("# --set " + s);
        recorder->finish(r, {scenario, nav_file, det_file, harvest_file}, fields);
        std::printf("evaluate harvest: recorded %ld messages into %s (run directory %s)\n", recorder->messages(),
                    recorder->bagFile().c_str(), record_dir.c_str());
      }
    } catch (const std::exception& e) {
      std::cerr << "evaluate harvest: " << e.what() << "\n";
      return 1;
    }
    if (print_log) {
      for (const auto& t : r.log)
        std::printf("  %8.3f  %-28s --%s--> %-28s %s\n", t.stamp, t.from.c_str(), t.outcome.c_str(), t.to.c_str(),
                    t.reason.c_str());
      std::printf("\nevents (but transitions):\n");
      for (const auto& e : r.events)
        if (e.type != ct::HarvestEvent::kTransition)
          std::printf("  %8.3f  %-10s %s\n", e.stamp, ct::eventTypeName(e.type), e.text.c_str());
      std::printf("\nsimulator's pick attempts (truth: boll index, result, alignment error, probability, boll - "
                  "nozzle in map x y z):\n");
      for (const auto& pe : r.sim_picks)
        std::printf("  %8.3f  boll %3u %-8s error %.3f m  p %.2f  (%+.3f %+.3f %+.3f m)\n", pe.stamp_ns * 1e-9,
                    pe.boll_id, pe.success ? "picked" : "failed", pe.alignment_error, pe.probability, pe.offset.x(),
                    pe.offset.y(), pe.offset.z());
    }
    std::printf("\n%s", ev::formatPickingTable(r.picking).c_str());
    std::printf("%s", ev::formatReachCauses(r.reach_causes, r.picking.present).c_str());
    if (print_log) std::printf("%s", ev::formatUnreachedBolls(r.reach_causes).c_str());
    std::printf("\nNavigation: absolute path error [m] of the true base_link (steered on %s)\n%s",
                r.localization ? "the global filter's pose" : "the true pose", ev::formatTable2(r.navigation).c_str());
    if (r.localization)
      std::printf("localisation in the loop: |steering pose - true base_link| mean %.3f m, max %.3f m over %zu steps; "
                  "%d frames dropped without a finite odom pose\n",
                  r.steering_pose_error.mean, r.steering_pose_error.max, r.steering_pose_error.count,
                  r.frames_without_pose);
    std::printf("\nharvest: %s (state %s: %s) after %.1f s of sim time; the machine counted %u picked (true: %d), "
                "%u dropped, %u uncertain, %u failed, %u attempted of %u detected\n",
                r.finished ? "FINISHED" : "NOT finished", r.final_state.c_str(), r.message.c_str(), r.duration,
                r.status.bolls_picked, r.picking.picked, r.status.bolls_dropped, r.status.bolls_uncertain,
                r.status.bolls_failed, r.status.bolls_attempted, r.status.bolls_detected);
    char phantoms[200] = "";
    const auto& e = r.motion_error_bins;
    std::snprintf(phantoms, sizeof phantoms,
                  " (nearest boll < 2 / 5 / 10 / 20 cm / farther: %d / %d / %d / %d / %d; %d more than %.0f mm from "
                  "every boll)", e[0], e[1], e[2], e[3], e[4], r.motion_phantoms, 1e3 * r.reach_causes.match_radius);
    std::printf("perception: %d frames, %.1f ms per frame (detector + stereo + tracker); %d boxes placed from the "
                "camera's motion%s; %d transitions; run took %.1f s of CPU (%.1fx real time)\n",
                r.frames, r.perception_ms, r.motion_boxes, phantoms, r.transitions, r.wall_seconds,
                r.wall_seconds > 0 ? r.duration / r.wall_seconds : 0.0);
    std::fflush(stdout);
    figures.push_back(figuresOf(wk.seed, r));
    all_finished = all_finished && r.finished;
    if (k == 0) first = std::move(r);
  }
  SeedFigures mean, worst = figures.front();
  for (const auto& f : figures) {
    mean.asr += f.asr / seeds;
    mean.mrr += f.mrr / seeds;
    mean.mrr_reachable += f.mrr_reachable / seeds;
    mean.seconds_per_boll += f.seconds_per_boll / seeds;
    mean.count_error += f.count_error / seeds;
    worst.asr = std::min(worst.asr, f.asr);
    worst.mrr = std::min(worst.mrr, f.mrr);
    worst.mrr_reachable = std::min(worst.mrr_reachable, f.mrr_reachable);
    worst.seconds_per_boll = std::max(worst.seconds_per_boll, f.seconds_per_boll);
    worst.count_error = std::max(worst.count_error, f.count_error);
  }
  std::printf("\nPicking over %d seed(s) (lock-step, %s, detector: %s; figures from the ground truth; \"machine\" "
              "= the harvest's own bolls_picked)\n  %-6s %7s %7s %8s %11s  %8s  %8s  %11s  %8s\n",
              seeds, pose_short.c_str(), opt.truth_detections ? "truth boxes" : cotton_rover::tools::baseName(det.perception.detector.model_weights).c_str(), "seed", "present", "picked", "machine", "count err", "ASR", "MRR", "MRR reach", "s/boll");
  for (const auto& f : figures) printSeedRow(std::to_string(f.seed).c_str(), f, true);
  if (seeds > 1) {
    printSeedRow("mean", mean, false);
    printSeedRow("worst", worst, false);
  }
  if (figures.front().never_in_view >= 0) {
    // What this camera allows: the bolls never in view in any frame count against every policy.
    double sum = 0.0, low = 1.0;
    std::printf("MRR reachable had every boll in view been reached (the bolls never visible >= 0.3 in a left "
                "frame are the rest) [%%]:");
    for (const auto& f : figures) {
      std::printf(" %.1f", 100.0 * f.mrrInViewBound());
      sum += f.mrrInViewBound() / seeds;
      low = std::min(low, f.mrrInViewBound());
    }
    std::printf("; mean %.1f, worst %.1f\n", 100.0 * sum, 100.0 * low);
  }
  if (!json.empty()) {
    std::ofstream o(json);
    o << std::setprecision(10);
    const auto& r = first;
    const auto& t = r.picking;
    o << "{\n  \"scenario\": " << jsonString(scenario) << ",\n  \"seed\": " << world.seed
      << ",\n  \"finished\": " << (r.finished ? "true" : "false") << ",\n  \"message\": " << jsonString(r.message)
      << ",\n  \"asr\": " << t.asr << ",\n  \"mrr\": " << t.mrr << ",\n  \"seconds_per_boll\": " << t.seconds_per_boll
      << ",\n  \"bolls_present\": " << t.present << ",\n  \"bolls_picked\": " << t.picked
      << ",\n  \"bolls_reached\": " << t.reached << ",\n  \"bolls_left\": " << t.left
      << ",\n  \"bolls_reachable\": " << t.reachable << ",\n  \"asr_reachable\": " << t.asr_reachable
      << ",\n  \"mrr_reachable\": " << t.mrr_reachable << ",\n  \"asr_ceiling\": " << t.asr_ceiling
      << ",\n  \"duration\": " << t.duration << ",\n  \"distance\": " << t.distance
      << ",\n  \"navigation_mean\": " << (r.navigation.empty() ? 0.0 : r.navigation.front().stats.mean)
      << ",\n  \"navigation_max\": " << (r.navigation.empty() ? 0.0 : r.navigation.front().stats.max)
      << ",\n  \"navigation\": [";
    for (size_t k = 0; k < r.navigation.size(); ++k) {
      const auto& st = r.navigation[k].stats;
      o << (k ? ", " : "") << "{\"label\": " << jsonString(r.navigation[k].label) << ", \"count\": " << st.count
        << ", \"mean\": " << st.mean << ", \"median\": " << st.median << ", \"std\": " << st.std
        << ", \"min\": " << st.min << ", \"max\": " << st.max << "}";
    }
    o << "]"
      << ",\n  \"frames\": " << r.frames << ",\n  \"perception_ms\": " << r.perception_ms
      << ",\n  \"machine_picked\": " << r.status.bolls_picked << ",\n  \"machine_dropped\": " << r.status.bolls_dropped
      << ",\n  \"machine_uncertain\": " << r.status.bolls_uncertain << ",\n  \"wall_seconds\": " << r.wall_seconds
      << ",\n  \"pose_source\": \"" << (pose == "filter" ? "global_filter" : "ground_truth")
      << (opt.pose_noise > 0.0 ? " + noise" : "") << "\""
      << ",\n  \"steering_pose_error_mean\": " << r.steering_pose_error.mean
      << ",\n  \"steering_pose_error_max\": " << r.steering_pose_error.max
      << ",\n  \"detector\": " << jsonString(opt.truth_detections ? "truth" : det.perception.detector.model_weights)
      << ",\n  \"never_reached\": {\"total\": " << r.reach_causes.never_reached
      << ", \"outside_workspace\": " << r.reach_causes.outside_workspace
      << ", \"never_tracked\": " << r.reach_causes.never_detected
      << ", \"never_in_view\": " << r.reach_causes.never_in_view
      << ", \"picked_at_not_engaged\": " << r.reach_causes.attempted_missed
      << ", \"skipped_behind\": " << r.reach_causes.skipped_behind
      << ", \"skipped_path_end\": " << r.reach_causes.skipped_path_end
      << ", \"judged_out_of_reach\": " << r.reach_causes.skipped_out_of_reach
      << ", \"tracked_not_picked_at\": " << r.reach_causes.detected_not_attempted << "}"
      << ",\n  \"mean\": " << figuresJson(mean, false) << ",\n  \"worst\": " << figuresJson(worst, false)
      << ",\n  \"seeds\": [";
    for (size_t k = 0; k < figures.size(); ++k) o << (k ? ",\n    " : "\n    ") << figuresJson(figures[k], true);
    o << "\n  ]\n}\n";
    if (!o) {
      std::cerr << "evaluate harvest: cannot write " << json << "\n";
      return 1;
    }
  }
  return all_finished ? 0 : 1;
}
