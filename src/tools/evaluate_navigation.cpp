// evaluate navigation: the navigation core (modified pure pursuit + speed PID) and the field
// simulator in lock-step, faster than real time, no ROS; prints the seed paper's Table 2 layout
// (absolute path error: mean, median, std, min, max; overall, 1st row, turning, 2nd row) next to
// the paper's figures, or the paper's preliminary experiment (--table prelim).
//
//   evaluate_navigation [--scenario FILE] [--config FILE] [--set key=value]... [--json OUT]
//       [--csv OUT] [--path auto|config|scenario|FILE] [--pose-noise M] [--pose-noise-yaw RAD]
//       [--timeout S] [--table table2|prelim] [--pose filter|truth] [--localization FILE]
//       [--seeds N]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "tool_common.h"
#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/control/path.h"
#include "cotton_rover/eval/error_stats.h"
#include "cotton_rover/eval/navigation_run.h"
#include "cotton_rover/eval/navigation_summary.h"
#include "cotton_rover/eval/override_reader.h"
#include "cotton_rover/localization/dual_filter.h"

namespace cc = cotton_rover::control;
namespace cm = cotton_rover::common;
namespace ev = cotton_rover::eval;
namespace cs = cotton_rover::sim;

namespace {

using cotton_rover::tools::exists;
using cotton_rover::tools::defaultFile;
using cotton_rover::tools::dirName;
using cotton_rover::tools::jsonString;
using ev::outageStats;
using ev::rowReversalsPer10m;
using ev::rowStats;
using ev::SeedSummary;
using ev::summarise;

int usage(const std::string& error) {
  if (!error.empty()) std::cerr << "evaluate navigation: " << error << "\n";
  std::cerr
      << "usage: evaluate navigation [--scenario FILE] [--config FILE] [--set key=value]...\n"
         "         [--json OUT] [--csv OUT] [--path auto|config|scenario|FILE]\n"
         "         [--pose-noise M] [--pose-noise-yaw RAD] [--timeout S] [--table table2|prelim]\n"
         "         [--save-path FILE] [--pose filter|truth] [--localization FILE] [--seeds N]\n"
         "         [--fisheye off|on|both] [--fisheye-config FILE] [--fisheye-image PREFIX]\n"
         "  --scenario  simulator scenario (default config/scenarios/paper_field.yaml)\n"
         "  --config    navigation parameters (default config/navigation.yaml)\n"
         "  --set       override a key by its YAML path: navigation keys (steering_rate=10,\n"
         "              pursuit/path_error_gain=0) and scenario keys (scenario/ground_zones/1/\n"
         "              ground/slip_lateral=0); unprefixed keys apply to whichever declares them,\n"
         "              navigation/... and scenario/... to one only\n"
         "  --path      auto (default): the config's path when it lies on the simulated rows,\n"
         "              else one generated from them; config; scenario; or a path file\n"
         "  --save-path write the path followed (e.g. one generated from the scenario's rows)\n"
         "  --table     table2 (default): one run, the paper's Table 2 layout;\n"
         "              prelim: the paper's preliminary experiment, one row per case\n"
         "  --pose      filter (default): steer on the global filter's pose (dual EKF, navsat,\n"
         "              parameter filter over the simulated IMUs, encoders and RTK-GPS, as on the\n"
         "              rover); truth: on the simulator's true pose (a tuning aid)\n"
         "  --localization  localisation parameters (default config/localization.yaml)\n"
         "  --timeout   give up after this much simulated time (default: 900 s, or 4x the path's\n"
         "              length at cruise speed when longer)\n"
         "  --seeds N   N fields (the scenario's seed, seed+1, ...): each seed's table, then the\n"
         "              mean and the worst over the seeds per segment\n"
         "  --fisheye   on: fuse the fisheye row heading (heading0, config/fisheye.yaml) in the\n"
         "              global filter; both: every seed without, then with it, and both summaries;\n"
         "              off (default)\n"
         "              (--json, --csv: the runs without it)\n"
         "  --fisheye-image  write PREFIX_view.png and PREFIX_top.png: the first fisheye frame with a\n"
         "              row direction after 20 s and its top-down reprojection\n";
  return 2;
}

/// Everything one run needs, loaded with the overrides.
struct Setup {
  cs::WorldParams world;
  cc::NavigationConfig nav;
  std::shared_ptr<const cc::Path> path;
  std::string path_description;
  std::vector<std::string> path_warnings;
};

/// Load scenario + config with the overrides and build the path; false and `error` on failure.
bool load(const std::string& scenario, const std::string& config,
          const std::vector<std::string>& sets, const std::string& path_choice, Setup& out,
          std::string& error) {
  std::map<std::string, std::string> nav_over, scen_over;
  std::map<std::string, std::string> all;
  for (const auto& s : sets) {
    std::map<std::string, std::string> one;
    if (!ev::parseOverride(s, one, error)) return false;
    const auto& [key, value] = *one.begin();
    all[key] = value;
    if (key.rfind("scenario/", 0) == 0) {
      scen_over[key.substr(9)] = value;
    } else if (key.rfind("navigation/", 0) == 0) {
      nav_over[key.substr(11)] = value;
    } else {
      nav_over[key] = value;
      scen_over[key] = value;
    }
  }
  std::vector<std::string> errors;
  try {
    const auto nav_file = cm::YamlParamReader::fromFile(config);
    ev::OverrideReader nav_reader(nav_file, nav_over);
    auto e = cm::loadParams(nav_reader, out.nav);
    errors.insert(errors.end(), nav_reader.errors().begin(), nav_reader.errors().end());
    errors.insert(errors.end(), e.begin(), e.end());

    const auto scen_file = cm::YamlParamReader::fromFile(scenario);
    ev::OverrideReader scen_reader(scen_file, scen_over);
    e = cs::loadWorldParams(scen_reader, out.world);
    errors.insert(errors.end(), scen_reader.errors().begin(), scen_reader.errors().end());
    errors.insert(errors.end(), e.begin(), e.end());

    for (const auto& [key, value] : all) {
      bool used = false;
      if (key.rfind("scenario/", 0) == 0) used = scen_reader.used().count(key.substr(9)) > 0;
      else if (key.rfind("navigation/", 0) == 0) used = nav_reader.used().count(key.substr(11)) > 0;
      else used = nav_reader.used().count(key) || scen_reader.used().count(key);
      if (!used)
        errors.push_back("--set " + key + "=" + value +
                         ": no such key in the navigation config or the scenario");
    }
  } catch (const std::exception& ex) {
    error = ex.what();
    return false;
  }
  if (!errors.empty()) {
    error = "bad parameters:\n" + cm::joinErrors(errors);
    return false;
  }
  out.world.camera.enabled = false;  // no images needed: runs far faster than real time

  try {
    const auto from_config = [&]() -> cc::Path {
      if (out.nav.path_source == "field")
        return cc::generateFieldPath(out.nav.field, out.nav.navigator.geometry,
                                     out.nav.navigator.path.curvature_window);
      std::string f = out.nav.path_file;
      if (!f.empty() && f[0] != '/') f = dirName(config) + "/" + f;
      return cc::loadPath(f, out.nav.navigator.geometry, out.nav.navigator.path);
    };
    const std::string config_name =
        out.nav.path_source == "field" ? "config field/* (generated)" : out.nav.path_file;
    if (path_choice == "config") {
      out.path = std::make_shared<cc::Path>(from_config());
      out.path_description = config_name;
    } else if (path_choice == "scenario") {
      out.path = std::make_shared<cc::Path>(ev::pathForScenario(out.world, out.nav));
      out.path_description = "generated from the scenario's rows";
    } else if (path_choice == "auto") {
      auto p = std::make_shared<cc::Path>(from_config());
      const auto problems = ev::checkPathAgainstScenario(*p, out.world, out.nav);
      if (problems.empty()) {
        out.path = p;
        out.path_description = config_name + " (matches the simulated rows)";
      } else {
        out.path = std::make_shared<cc::Path>(ev::pathForScenario(out.world, out.nav));
        out.path_description = "generated from the scenario's rows (" + config_name +
                               " does not match them: " + problems.front() + ")";
      }
    } else {
      out.path = std::make_shared<cc::Path>(
          cc::loadPath(path_choice, out.nav.navigator.geometry, out.nav.navigator.path));
      out.path_description = path_choice;
    }
  } catch (const std::exception& ex) {
    error = std::string("path: ") + ex.what();
    return false;
  }
  out.path_warnings = ev::checkPathAgainstScenario(*out.path, out.world, out.nav);
  return true;
}

std::string jsonStats(const ev::ErrorStats& s) {
  std::ostringstream o;
  o.precision(6);
  o << "{\"mean\": " << s.mean << ", \"median\": " << s.median << ", \"std\": " << s.std
    << ", \"min\": " << s.min << ", \"max\": " << s.max << ", \"count\": " << s.count << "}";
  return o.str();
}

/// The conditions line of the pose the controller steered on.
std::string poseLine(const ev::RunOptions& opt) {
  std::string line = opt.localization
                         ? "pose: the global filter's (localisation in the loop: dual EKF, navsat transform, "
                           "parameter filter over the simulated IMUs, wheel encoders and RTK-GPS)"
                         : "pose: the simulator's ground truth (--pose truth: a tuning aid, not the rover's case)";
  if (opt.pose_noise > 0.0 || opt.pose_noise_yaw > 0.0) {
    char b[128];
    std::snprintf(b, sizeof b, " + Gaussian noise (sigma %.3f m, %.4f rad)", opt.pose_noise, opt.pose_noise_yaw);
    line += b;
  }
  return line;
}

void printTable2(const Setup& s, const ev::RunResult& r, const std::string& scenario,
                 const ev::RunOptions& opt, const std::vector<std::string>& sets) {
  std::printf("evaluate navigation: %s, seed %d, %s\n", scenario.c_str(), s.world.seed,
              s.world.ground_zones.empty() ? "no ground zones" : "ground zones on");
  for (const auto& z : s.world.ground_zones)
    std::printf("  zone %-26s slip long %.2f, lateral %.2f, yaw %.2f\n", z.name.c_str(),
                z.ground.slip_longitudinal, z.ground.slip_lateral, z.ground.slip_yaw);
  std::printf("path: %s, %zu points, %.2f m\n", s.path_description.c_str(), s.path->size(),
              s.path->length());
  for (const auto& w : s.path_warnings) std::printf("  WARNING: %s\n", w.c_str());
  if (!sets.empty()) {
    std::printf("overrides:");
    for (const auto& x : sets) std::printf(" %s", x.c_str());
    std::printf("\n");
  }
  const auto& p = s.nav.navigator;
  std::printf("controller: steering %.1f Hz, loop %.0f Hz, L = clamp(%.2f + %.2f v, %.2f, %.2f) m, "
              "K = %.2f, prediction %.2f s, cruise %.2f m/s\n",
              p.steering_rate, s.nav.update_rate, p.pursuit.lookahead_base,
              p.pursuit.lookahead_gain, p.pursuit.lookahead_min, p.pursuit.lookahead_max,
              p.pursuit.path_error_gain, p.pursuit.prediction_time, p.speed.cruise_speed);
  std::printf("%s\n", poseLine(opt).c_str());
  std::printf("%s", ev::formatFisheye(r).c_str());
  if (r.localization)
    std::printf("localisation in the loop: |steering pose - true base_link| mean %.3f m, max %.3f m over the "
                "counted steps\n", r.pose_error.mean, r.pose_error.max);
  std::printf("result: %s (%s) after %.1f s simulated, %.1f m driven (encoders %.1f m), "
              "%.2f s CPU (%.0fx real time)\n",
              r.finished ? "FINISHED" : r.final_state.c_str(), r.message.c_str(), r.duration,
              r.distance, r.encoder_distance, r.wall_seconds,
              r.wall_seconds > 0 ? r.duration / r.wall_seconds : 0.0);
  std::printf("\nabsolute path error [m] = closest distance of the true base_link to the path "
              "(near the point it follows), one sample per control step (%.0f Hz); %zu samples (%zu before the path start, "
              "%zu past its end not counted)\n\n",
              s.nav.update_rate, r.samples.size(), r.before_start, r.after_end);
  std::printf("%s", ev::formatTable2(r.table).c_str());
  std::vector<double> global;
  for (const auto& e : r.samples) global.push_back(e.global_error);
  const ev::ErrorStats g = ev::computeStats(global);
  std::printf("distance to any part of the path instead (may jump to the other row): mean %.3f, "
              "max %.3f\n", g.mean, g.max);
  std::printf("articulation direction reversals on the rows (0.02 rad hysteresis): %.1f per "
              "10 m (relay chatter; 0 on a quiet straight)\n", rowReversalsPer10m(r, *s.path));
  const ev::ErrorStats out = outageStats(r);
  if (out.count > 0)
    std::printf("while the GPS is out (no fix can come, %.1f s of counted steps): path error mean %.3f m, "
                "max %.3f m (issue 16, gps_outage.yaml: max <= 0.15)\n",
                out.count / s.nav.update_rate, out.mean, out.max);
  const ev::ErrorStats out_yaw = ev::outageYawStats(r);
  if (out.count > 0 && r.localization)
    std::printf("  the global filter's |yaw error| meanwhile: mean %.1f mrad, max %.1f mrad\n", out_yaw.mean * 1e3,
                out_yaw.max * 1e3);
  const ev::ErrorStats rows = rowStats(r);
  std::printf("\ntargets (issue 6): row mean %.3f m (<= 0.05: %s), overall max %.3f m "
              "(<= 0.25: %s)\n",
              rows.mean, rows.mean <= 0.05 ? "met" : "MISSED",
              ev::tableEntry(r.table, "overall").max,
              ev::tableEntry(r.table, "overall").max <= 0.25 ? "met" : "MISSED");
}

void printSummary(const std::vector<int>& seeds, const std::vector<ev::RunResult>& runs,
                  const ev::RunOptions& opt) {
  const SeedSummary sum = summarise(runs);
  std::printf("\nover %zu seeds (%d..%d); %s\n", runs.size(), seeds.front(), seeds.back(), poseLine(opt).c_str());
  std::printf("  absolute path error [m] of the true base_link; \"mean of seeds\" averages each seed's figure,\n"
              "  \"worst seed\" takes the largest\n  %-8s %6s %8s %8s %8s   %8s %8s\n", "segment", "", "mean", "median", "max",
              "mean", "max");
  std::printf("  %-8s %6s %26s   %17s\n", "", "", "---- mean of seeds ----", "-- worst seed --");
  for (const auto& label : sum.labels) {
    const auto& m = sum.mean.at(label);
    const auto& w = sum.worst.at(label);
    std::printf("  %-8s %6s %8.3f %8.3f %8.3f   %8.3f %8.3f\n", label.c_str(), "", m.mean, m.median, m.max, w.mean,
                w.max);
  }
  for (size_t k = 0; k < runs.size(); ++k) {
    const ev::ErrorStats o = ev::tableEntry(runs[k].table, "overall");
    const ev::ErrorStats out = outageStats(runs[k]);
    char outage[64] = "";
    if (out.count > 0) std::snprintf(outage, sizeof outage, ", outage max %.3f", out.max);
    std::printf("  seed %-6d overall mean %.3f max %.3f, rows mean %.3f%s; %s%s\n", seeds[k], o.mean, o.max,
                rowStats(runs[k]).mean, outage, runs[k].finished ? "finished" : "NOT finished: ",
                runs[k].finished ? "" : runs[k].message.c_str());
  }
}

bool writeJson(const std::string& file, const Setup& s, const std::vector<ev::RunResult>& runs,
               const std::vector<int>& seeds, const std::string& scenario, const std::string& config,
               const ev::RunOptions& opt, const std::vector<std::string>& sets) {
  const ev::RunResult& r = runs.front();
  std::ofstream o(file);
  if (!o) return false;
  o.precision(6);
  o << "{\n  \"scenario\": " << jsonString(scenario) << ",\n  \"config\": "
    << jsonString(config) << ",\n  \"overrides\": [";
  for (size_t i = 0; i < sets.size(); ++i) o << (i ? ", " : "") << jsonString(sets[i]);
  o << "],\n  \"path\": " << jsonString(s.path_description) << ",\n  \"path_length\": "
    << r.path_length << ",\n  \"pose_source\": \"" << (r.localization ? "global_filter" : "ground_truth")
    << "\",\n  \"pose_noise\": " << opt.pose_noise << ",\n  \"localization\": "
    << (r.localization ? "true" : "false") << ",\n  \"fisheye\": " << (r.fisheye ? "true" : "false")
    << ",\n  \"pose_error\": " << jsonStats(r.pose_error)
    << ",\n  \"finished\": "
    << (r.finished ? "true" : "false") << ",\n  \"final_state\": " << jsonString(r.final_state)
    << ",\n  \"message\": " << jsonString(r.message) << ",\n  \"duration\": " << r.duration
    << ",\n  \"distance\": " << r.distance << ",\n  \"encoder_distance\": "
    << r.encoder_distance << ",\n  \"cpu_seconds\": " << r.wall_seconds
    << ",\n  \"segments\": {";
  for (size_t i = 0; i < r.table.size(); ++i)
    o << (i ? "," : "") << "\n    " << jsonString(r.table[i].label) << ": "
      << jsonStats(r.table[i].stats);
  o << "\n  },\n  \"row_reversals_per_10m\": " << rowReversalsPer10m(r, *s.path)
    << ",\n  \"rows\": " << jsonStats(rowStats(r)) << ",\n  \"paper\": {";
  const auto& paper = ev::paperTable2();
  for (size_t i = 0; i < paper.size(); ++i)
    o << (i ? "," : "") << "\n    " << jsonString(paper[i].label) << ": "
      << jsonStats(paper[i].stats);
  o << "\n  },\n  \"summary\": {";
  const SeedSummary sum = summarise(runs);
  for (size_t i = 0; i < sum.labels.size(); ++i) {
    const std::string& label = sum.labels[i];
    const auto& m = sum.mean.at(label);
    const auto& w = sum.worst.at(label);
    o << (i ? "," : "") << "\n    " << jsonString(label) << ": {\"mean\": " << m.mean << ", \"median\": " << m.median
      << ", \"std\": " << m.std << ", \"max\": " << w.max << ", \"mean_of_max\": " << m.max
      << ", \"worst_mean\": " << w.mean << "}";
  }
  o << "\n  },\n  \"seeds\": [";
  for (size_t k = 0; k < runs.size(); ++k) {
    o << (k ? "," : "") << "\n    {\"seed\": " << seeds[k] << ", \"finished\": " << (runs[k].finished ? "true" : "false")
      << ", \"pose_error\": " << jsonStats(runs[k].pose_error) << ", \"rows\": " << jsonStats(rowStats(runs[k]))
      << ", \"segments\": {";
    for (size_t i = 0; i < runs[k].table.size(); ++i)
      o << (i ? ", " : "") << jsonString(runs[k].table[i].label) << ": " << jsonStats(runs[k].table[i].stats);
    o << "}}";
  }
  o << "\n  ]\n}\n";
  return static_cast<bool>(o);
}

bool writeCsv(const std::string& file, const ev::RunResult& r) {
  std::ofstream o(file);
  if (!o) return false;
  o << "time,x,y,yaw,articulation,speed,encoder_speed,articulation_command,swashplate,"
       "speed_setpoint,lookahead,cross_track,error,global_error,along,segment_index,sampled,state,"
       "zone\n";
  o.precision(6);
  for (const auto& t : r.trace)
    o << t.time << ',' << t.x << ',' << t.y << ',' << t.yaw << ',' << t.articulation << ','
      << t.speed << ',' << t.encoder_speed << ',' << t.articulation_command << ','
      << t.swashplate << ',' << t.speed_setpoint << ',' << t.lookahead << ',' << t.cross_track
      << ',' << t.error << ',' << t.global_error << ',' << t.along << ',' << t.segment_index << ',' << (t.sampled ? 1 : 0)
      << ',' << t.state << ',' << t.ground_zone << '\n';
  return static_cast<bool>(o);
}

/// Targets the paper's drive firmware queues (estimate: 20 x 0.25 s = 5 s of commands waiting in the
/// host's serial and rosserial buffers; with 8 the 10 Hz case only loses accuracy, see docs/steering.md).
constexpr int kPaperQueue = 20;

struct PrelimCase {
  std::string name;
  std::vector<std::string> sets;
};

int runPrelim(const std::string& scenario, const std::string& config,
              const std::vector<std::string>& base_sets, const std::string& path_choice,
              const ev::RunOptions& opt, const std::string& json) {
  // The paper's six tests varied the ROS rate (10 vs 3 Hz; Fig. 10 (4) ran at 1 Hz), the
  // look-ahead (1 vs 3 m) and K (0 vs 1.5).  The look-ahead is fixed here (gain 0).
  struct Knobs {
    double rate, L, K;
  };
  const std::vector<Knobs> knobs = {{10, 3, 1.5}, {3, 3, 1.5}, {1, 3, 1.5},
                                    {3, 1, 1.5},  {3, 3, 0},   {10, 1, 0}};
  // Both run on the paper's machine: its drive firmware queues the articulation targets and
  // works on each for articulation_move_time (drive_controller/articulation_queue).
  // (--set scenario/drive_controller/articulation_queue=... replaces it; 0 = our firmware).
  bool queue_set = false;
  for (const auto& b : base_sets) queue_set = queue_set || b.find("articulation_queue=") != std::string::npos;
  const std::string machine = queue_set ? base_sets.front()
                                        : "scenario/drive_controller/articulation_queue=" + std::to_string(kPaperQueue);
  const std::vector<std::pair<std::string, std::vector<std::string>>> variants = {
      {"paper's controller (no prediction, no pose smoothing, constant 0.4 m/s, a target every steering update)",
       {machine, "pursuit/prediction_time=0", "speed/articulation_rate_limit=false",
        "speed/turn_speed=0.4", "pose_smoothing=0", "wait_for_drive=false"}},
      {"navigation.yaml as shipped (rate-aware: waits for the drive, speed profile), only rate, L and K changed",
       {machine}},
  };
  std::ofstream jo;
  if (!json.empty()) {
    jo.open(json);
    if (!jo) {
      std::cerr << "evaluate navigation: cannot write " << json << "\n";
      return 1;
    }
    jo << "{\n  \"scenario\": " << jsonString(scenario) << ",\n  \"cases\": [";
  }
  bool first_json = true;
  std::printf("preliminary experiment (paper: 10 Hz vs 3/1 Hz, L = 1 vs 3 m, K = 0 vs 1.5) on "
              "%s; look-ahead fixed (lookahead_gain 0, base = min = max = L)\n%s\n"
              "the paper's machine: its drive firmware queues up to %d articulation targets and works on each "
              "for drive_controller/articulation_move_time (scenario: relay_delay, pot_time_constant, "
              "min_off_time as set there)\n",
              scenario.c_str(), poseLine(opt).c_str(), kPaperQueue);
  if (!base_sets.empty()) {
    std::printf("overrides:");
    for (const auto& x : base_sets) std::printf(" %s", x.c_str());
    std::printf("\n");
  }
  for (const auto& [variant, vsets] : variants) {
    std::printf("\n%s\n", variant.c_str());
    std::printf("%-7s %-5s %-5s %-9s %7s %9s %9s %9s %9s %9s %9s %8s\n", "rate", "L", "K",
                "result", "time", "row mean", "row max", "turn mean", "turn max", "all mean",
                "all max", "rev/10m");
    for (const auto& k : knobs) {
      std::vector<std::string> sets = base_sets;
      sets.insert(sets.end(), vsets.begin(), vsets.end());
      char b[64];
      std::snprintf(b, sizeof b, "steering_rate=%g", k.rate);
      sets.push_back(b);
      for (const char* key : {"lookahead_base", "lookahead_min", "lookahead_max"}) {
        std::snprintf(b, sizeof b, "pursuit/%s=%g", key, k.L);
        sets.push_back(b);
      }
      sets.push_back("pursuit/lookahead_gain=0");
      std::snprintf(b, sizeof b, "pursuit/path_error_gain=%g", k.K);
      sets.push_back(b);
      Setup s;
      std::string error;
      if (!load(scenario, config, sets, path_choice, s, error)) {
        std::cerr << "evaluate navigation: " << error << "\n";
        return 2;
      }
      ev::RunOptions o = opt;
      o.keep_trace = true;
      ev::RunResult r;
      try {
        r = ev::runNavigation(s.world, s.nav, s.path, o);
      } catch (const std::exception& ex) {
        std::cerr << "evaluate navigation: " << ex.what() << "\n";
        return 1;
      }
      const ev::ErrorStats rows = rowStats(r);
      const ev::ErrorStats turn = ev::tableEntry(r.table, "turn_1");
      const ev::ErrorStats all = ev::tableEntry(r.table, "overall");
      const double rev = rowReversalsPer10m(r, *s.path);
      std::printf("%-4g Hz %-5g %-5g %-9s %6.1fs %9.3f %9.3f %9.3f %9.3f %9.3f %9.3f %8.1f\n",
                  k.rate, k.L, k.K, r.finished ? "finished" : r.final_state.c_str(), r.duration,
                  rows.mean, rows.max, turn.mean, turn.max, all.mean, all.max, rev);
      if (!r.finished) std::printf("        (%s)\n", r.message.c_str());
      if (jo) {
        jo << (first_json ? "" : ",") << "\n    {\"variant\": " << jsonString(variant)
           << ", \"steering_rate\": " << k.rate << ", \"lookahead\": " << k.L
           << ", \"path_error_gain\": " << k.K << ", \"finished\": "
           << (r.finished ? "true" : "false") << ", \"duration\": " << r.duration
           << ", \"rows\": " << jsonStats(rows) << ", \"turn_1\": " << jsonStats(turn)
           << ", \"overall\": " << jsonStats(all) << ", \"row_reversals_per_10m\": " << rev
           << "}";
        first_json = false;
      }
    }
  }
  if (jo) jo << "\n  ]\n}\n";
  std::printf("\nrev/10m: articulation direction reversals (0.02 rad hysteresis) per 10 m of "
              "row, a measure of oscillation\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario = defaultFile("config/scenarios/paper_field.yaml");
  std::string config = defaultFile("config/navigation.yaml");
  std::string json, csv, path_choice = "auto", table = "table2", save_path;
  std::vector<std::string> sets;
  ev::RunOptions opt;
  std::string pose = "filter", localization_file = defaultFile("config/localization.yaml");
  double seeds_d = 1.0;
  bool timeout_given = false;
  std::string fisheye = "off", fisheye_file = defaultFile("config/fisheye.yaml"), fisheye_image;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    auto number = [&](double& out) {
      std::string v;
      if (!value(v)) return false;
      char* end = nullptr;
      out = std::strtod(v.c_str(), &end);
      return end && *end == '\0' && std::isfinite(out) && out >= 0.0;
    };
    std::string v;
    bool ok = true;
    if (a == "--scenario") ok = value(scenario);
    else if (a == "--config") ok = value(config);
    else if (a == "--json") ok = value(json);
    else if (a == "--csv") ok = value(csv);
    else if (a == "--path") ok = value(path_choice);
    else if (a == "--save-path") ok = value(save_path);
    else if (a == "--table") ok = value(table) && (table == "table2" || table == "prelim");
    else if (a == "--set") { ok = value(v); sets.push_back(v); }
    else if (a == "--pose-noise") ok = number(opt.pose_noise);
    else if (a == "--pose-noise-yaw") ok = number(opt.pose_noise_yaw);
    else if (a == "--timeout") ok = number(opt.timeout) && opt.timeout > 0.0 && (timeout_given = true);
    else if (a == "--pose") ok = value(pose) && (pose == "filter" || pose == "truth");
    else if (a == "--localization") ok = value(localization_file);
    else if (a == "--seeds") ok = number(seeds_d) && seeds_d >= 1.0 && seeds_d <= 1000.0 && seeds_d == std::floor(seeds_d);
    else if (a == "--fisheye") ok = value(fisheye) && (fisheye == "off" || fisheye == "on" || fisheye == "both");
    else if (a == "--fisheye-config") ok = value(fisheye_file);
    else if (a == "--fisheye-image") ok = value(fisheye_image);
    else if (a == "-h" || a == "--help") return usage("");
    else return usage("unknown argument " + a);
    if (!ok) return usage(a + " needs a valid value");
  }
  cotton_rover::localization::LocalizationParams localization;
  if (pose == "filter") {
    try {
      const auto errors = cm::loadParams(cm::YamlParamReader::fromFile(localization_file), localization);
      const std::string wheel_file = defaultFile("config/wheel_odometry.yaml");
      auto werrors = cm::loadParams(cm::YamlParamReader::fromFile(wheel_file), opt.wheel_odometry);
      if (!errors.empty() || !werrors.empty()) {
        std::cerr << "evaluate navigation: bad parameters in " << localization_file << " / " << wheel_file << ":\n"
                  << cm::joinErrors(errors) << cm::joinErrors(werrors) << "\n";
        return 2;
      }
    } catch (const std::exception& ex) {
      std::cerr << "evaluate navigation: " << ex.what() << "\n";
      return 2;
    }
    opt.localization = &localization;
  }
  ev::FisheyeOptions fisheye_options;
  cotton_rover::localization::LocalizationParams localization_fisheye = localization;
  if (fisheye != "off") {
    if (pose != "filter") return usage("--fisheye needs --pose filter");
    try {
      auto errors = cm::loadParams(cm::YamlParamReader::fromFile(fisheye_file), fisheye_options);
      const auto more = fisheye_options.validate();
      errors.insert(errors.end(), more.begin(), more.end());
      if (!errors.empty()) {
        std::cerr << "evaluate navigation: bad parameters in " << fisheye_file << ":\n" << cm::joinErrors(errors) << "\n";
        return 2;
      }
    } catch (const std::exception& ex) {
      std::cerr << "evaluate navigation: " << ex.what() << "\n";
      return 2;
    }
    localization_fisheye.heading0.enabled = true;
  }
  bool image_saved = fisheye_image.empty();
  auto save_frame = [&](double t, const cv::Mat& image, const cotton_rover::perception::RowHeading& h) {
    if (image_saved || t < 20.0 || !h.valid) return;
    image_saved = true;
    const cotton_rover::perception::RowHeadingEstimator est(fisheye_options.camera, fisheye_options.row_heading);
    cv::imwrite(fisheye_image + "_view.png", image);
    cv::imwrite(fisheye_image + "_top.png", est.topDown(image));
    std::printf("wrote %s_view.png and %s_top.png (t = %.1f s, row direction %.1f mrad, std %.1f mrad)\n",
                fisheye_image.c_str(), fisheye_image.c_str(), t, h.relative_yaw * 1e3, std::sqrt(h.variance) * 1e3);
  };
  if (table == "prelim") return runPrelim(scenario, config, sets, path_choice, opt, json);

  Setup s;
  std::string error;
  if (!load(scenario, config, sets, path_choice, s, error)) {
    std::cerr << "evaluate navigation: " << error << "\n";
    return 2;
  }
  if (!save_path.empty()) {
    try {
      cc::Path p = *s.path;
      p.metadata["frame"] = "map";
      cc::savePath(save_path, p);
      std::printf("saved the path (%zu points, %.2f m) to %s\n", p.size(), p.length(),
                  save_path.c_str());
    } catch (const std::exception& ex) {
      std::cerr << "evaluate navigation: " << ex.what() << "\n";
      return 1;
    }
  }
  if (!timeout_given)  // long fields: four times the time at cruise speed, at least 900 s
    opt.timeout = std::max(900.0, 4.0 * s.path->length() / std::max(0.05, s.nav.navigator.speed.cruise_speed));
  opt.keep_trace = true;
  std::vector<ev::RunResult> runs, runs_fisheye;
  std::vector<int> seeds;
  const int base_seed = s.world.seed;
  bool all_finished = true;
  ev::RunOptions opt_fisheye = opt;
  opt_fisheye.localization = &localization_fisheye;
  opt_fisheye.fisheye = &fisheye_options;
  opt_fisheye.fisheye_frame = save_frame;
  for (int k = 0; k < static_cast<int>(seeds_d); ++k) {
    Setup sk = s;
    sk.world.seed = base_seed + k;
    if (k > 0) std::printf("\n== seed %d\n", sk.world.seed);
    for (int variant = 0; variant < 2; ++variant) {
      const bool with = variant == 1;
      if ((with && fisheye == "off") || (!with && fisheye == "on")) continue;
      if (fisheye == "both") std::printf("\n-- %s the fisheye row heading\n", with ? "with" : "without");
      try {
        (with ? runs_fisheye : runs).push_back(ev::runNavigation(sk.world, sk.nav, sk.path, with ? opt_fisheye : opt));
      } catch (const std::exception& ex) {
        std::cerr << "evaluate navigation: " << ex.what() << "\n";
        return 1;
      }
      const ev::RunResult& last = (with ? runs_fisheye : runs).back();
      printTable2(sk, last, scenario, with ? opt_fisheye : opt, sets);
      all_finished = all_finished && last.finished;
      std::fflush(stdout);
    }
    seeds.push_back(sk.world.seed);
  }
  if (fisheye == "on") runs.swap(runs_fisheye);
  if (seeds.size() > 1) {
    if (fisheye == "both") std::printf("\n== without the fisheye row heading\n");
    printSummary(seeds, runs, fisheye == "on" ? opt_fisheye : opt);
    if (fisheye == "both") {
      std::printf("\n== with the fisheye row heading (%s)\n", fisheye_file.c_str());
      printSummary(seeds, runs_fisheye, opt_fisheye);
    }
  }
  if (fisheye == "both") std::printf("%s", ev::formatFisheyeComparison(runs, runs_fisheye).c_str());
  const ev::RunResult& r = runs.front();
  if (!json.empty() && !writeJson(json, s, runs, seeds, scenario, config, opt, sets)) {
    std::cerr << "evaluate navigation: cannot write " << json << "\n";
    return 1;
  }
  if (!csv.empty() && !writeCsv(csv, r)) {
    std::cerr << "evaluate navigation: cannot write " << csv << "\n";
    return 1;
  }
  return all_finished ? 0 : 3;
}
