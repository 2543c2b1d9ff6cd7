// benchmark_localization: the localisation cores in the simulator's paper field against ground
// truth (no ROS).  The rover follows the field path with the steering core on the true pose
// (row 0 east, the turn in the wet east headland, row 1 back); the recorded sensor stream (two
// IMUs, RTK-GPS, wheel odometry from the encoders) is replayed through DualFilter:
//   1. RTK fix throughout: global position error RMS (target <= 3 cm);
//   2. a 10 s GPS outage mid-row: max error (target <= 0.5 m);
//   3. the wet headland, parameter filter on vs off: a 10 s outage in the headland, and a
//      scripted drive started in the headland (local-filter drift, outage error);
//   4. throughput: messages per second and CPU microseconds per message.
//
//   benchmark_localization [--scenario FILE] [--config FILE] [--wheel-odometry FILE]
//       [--outage-x X] [--json OUT]
// Exits 1 when target 1 or 2 is missed.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/localization/sim_benchmark.h"
#include "cotton_rover/sim/scenario_file.h"

using namespace cotton_rover;
using namespace cotton_rover::localization;

namespace {

int usage(const std::string& error) {
  if (!error.empty()) std::cerr << "benchmark_localization: " << error << "\n";
  std::cerr << "usage: benchmark_localization [--scenario FILE] [--config FILE]\n"
               "         [--wheel-odometry FILE] [--outage-x X] [--json OUT]\n"
               "  defaults: config/scenarios/paper_field.yaml, config/localization.yaml,\n"
               "  config/wheel_odometry.yaml (run from the package directory); the mid-row\n"
               "  outage starts when the rover passes x = X m on row 0 (default 4).\n";
  return 2;
}

template <class P>
bool loadYaml(const std::string& file, P& params) {
  try {
    const auto reader = common::YamlParamReader::fromFile(file);
    const auto errors = common::loadParams(reader, params);
    if (errors.empty()) return true;
    std::cerr << "benchmark_localization: bad " << file << ":\n"
              << common::joinErrors(errors) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "benchmark_localization: " << e.what() << "\n";
  }
  return false;
}

std::string fmt(double v, int digits = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario = "config/scenarios/paper_field.yaml", config = "config/localization.yaml",
              wheel = "config/wheel_odometry.yaml", json;
  double outage_x = 4.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    std::string v;
    bool ok = true;
    if (a == "--scenario") ok = value(scenario);
    else if (a == "--config") ok = value(config);
    else if (a == "--wheel-odometry") ok = value(wheel);
    else if (a == "--json") ok = value(json);
    else if (a == "--outage-x") {
      ok = value(v);
      if (ok) outage_x = std::atof(v.c_str());
    } else if (a == "-h" || a == "--help") return usage("");
    else return usage("unknown argument " + a);
    if (!ok) return usage(a + " needs a value");
  }

  sim::WorldParams world;
  try {
    const auto errors = sim::loadScenarioFile(scenario, world);
    if (!errors.empty()) {
      std::cerr << "benchmark_localization: bad scenario " << scenario << ":\n"
                << common::joinErrors(errors) << "\n";
      return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "benchmark_localization: " << e.what() << "\n";
    return 1;
  }
  LocalizationParams loc;
  common::WheelOdometryParams odom;
  if (!loadYaml(config, loc) || !loadYaml(wheel, odom)) return 1;
  LocalizationParams loc_off = loc;
  loc_off.parameter_estimation.enabled = false;
  LocalizationParams loc_on = loc;
  loc_on.parameter_estimation.enabled = true;

  // ---- 1. the field path, RTK throughout
  DriveOptions drive;
  SimRecording field;
  try {
    field = recordSimRun(world, odom, drive);
  } catch (const std::exception& e) {
    std::cerr << "benchmark_localization: simulation failed: " << e.what() << "\n";
    return 1;
  }
  ReplayOptions rtk;
  const ReplayResult a = replayRecording(field, loc, rtk);

  // ---- 2. a 10 s outage mid-row (row 0)
  ReplayOptions mid;
  mid.outage_start = firstTimeNear(field, outage_x, 0.0, 0.3, rtk.score_from);
  const ReplayResult b = replayRecording(field, loc, mid);

  // ---- 3a. a 10 s outage from the moment the rover enters the wet headland, on vs off
  const std::string wet = "east_headland_wet_grass";
  ReplayOptions head;
  head.outage_start = firstTimeInZone(field, wet, rtk.score_from);
  const ReplayResult c_on = replayRecording(field, loc_on, head);
  const ReplayResult c_off = replayRecording(field, loc_off, head);

  // ---- 3b. a run inside the wet headland: start at its south end, drive north along it
  // (0.28 m/s) with RTK for 34 s, then 10 s without GPS, still inside; local drift over the
  // whole run and the outage error, parameter filter on vs off on the same sensor data.
  sim::WorldParams wet_world = world;
  wet_world.start_pose = {21.0, -6.5, M_PI / 2};
  DriveOptions wet_drive;
  wet_drive.script = {{45.0, 1.0, 0.45, 0.0}};
  SimRecording wet_rec;
  try {
    wet_rec = recordSimRun(wet_world, odom, wet_drive);
  } catch (const std::exception& e) {
    std::cerr << "benchmark_localization: headland simulation failed: " << e.what() << "\n";
    return 1;
  }
  ReplayOptions wet_opt;
  wet_opt.score_from = 1.0;
  wet_opt.outage_start = 34.0;
  const ReplayResult d_on = replayRecording(wet_rec, loc_on, wet_opt);
  const ReplayResult d_off = replayRecording(wet_rec, loc_off, wet_opt);
  int wet_samples = 0, wet_outage = 0, outage_samples = 0;
  for (const auto& t : wet_rec.truth) {
    wet_samples += t.ground_zone == wet;
    if (t.stamp >= wet_opt.outage_start && t.stamp < wet_opt.outage_start + 10.0) {
      ++outage_samples;
      wet_outage += t.ground_zone == wet;
    }
  }

  // ---- 4. throughput (replay only)
  long messages = 0;
  const double cpu = timeReplay(field, loc, 3, &messages);
  const double mps = messages / cpu, us = 1e6 * cpu / messages;

  const bool pass_rtk = a.rtk_rms <= 0.03, pass_outage = b.outage_max <= 0.5;
  std::ostringstream out;
  out << "localization benchmark: " << scenario << " (seed " << world.seed << "), " << config
      << "\n";
  out << "  field path: " << fmt(field.duration, 1) << " s sim"
      << (field.path_finished ? " (path finished)" : " (path NOT finished)") << ", "
      << field.inputs.size() << " messages, simulated in " << fmt(field.sim_cpu_seconds, 2)
      << " s CPU\n";
  out << "  1. RTK fix: global horizontal error RMS " << fmt(a.rtk_rms) << " m (max "
      << fmt(a.rtk_max) << " m, 3-D RMS " << fmt(a.rtk_rms_3d) << " m, " << a.rtk_samples
      << " samples at 50 Hz)  target <= 0.03 m: " << (pass_rtk ? "PASS" : "FAIL") << "\n";
  out << "  2. 10 s GPS outage from t = " << fmt(mid.outage_start, 1) << " s (row 0, x = "
      << fmt(outage_x, 1) << " m): max error " << fmt(b.outage_max) << " m, at its end "
      << fmt(b.outage_end) << " m  target <= 0.5 m: " << (pass_outage ? "PASS" : "FAIL")
      << "\n";
  out << "  3a. 10 s outage entering the wet headland (t = " << fmt(head.outage_start, 1)
      << " s): max error parameter filter on " << fmt(c_on.outage_max) << " m, off "
      << fmt(c_off.outage_max) << " m (scale learnt " << fmt(c_on.final_scale) << ")\n";
  out << "  3b. " << fmt(wet_rec.duration, 0) << " s in the wet headland ("
      << fmt(wet_samples / 50.0, 1) << " s in the zone, " << fmt(d_on.local_distance, 1)
      << " m; slip_longitudinal 0.15 -> true scale 0.85), outage 34..44 s ("
      << (outage_samples ? 100 * wet_outage / outage_samples : 0) << " % in the zone):\n"
      << "      local-filter drift: on " << fmt(d_on.local_drift) << " m, off "
      << fmt(d_off.local_drift) << " m;  outage max error: on " << fmt(d_on.outage_max)
      << " m, off " << fmt(d_off.outage_max) << " m;  RTK RMS on " << fmt(d_on.rtk_rms)
      << " m, off " << fmt(d_off.rtk_rms) << " m;  scale learnt " << fmt(d_on.final_scale)
      << "\n";
  out << "  4. throughput: " << messages << " messages in " << fmt(cpu, 3) << " s CPU: "
      << fmt(mps, 0) << " messages/s, " << fmt(us, 1) << " us CPU per message\n";
  std::cout << out.str();

  if (!json.empty()) {
    std::ofstream f(json);
    f << "{\n"
      << "  \"scenario\": \"" << scenario << "\",\n"
      << "  \"config\": \"" << config << "\",\n"
      << "  \"seed\": " << world.seed << ",\n"
      << "  \"field_duration\": " << field.duration << ",\n"
      << "  \"path_finished\": " << (field.path_finished ? "true" : "false") << ",\n"
      << "  \"rtk\": {\"rms\": " << a.rtk_rms << ", \"max\": " << a.rtk_max
      << ", \"rms_3d\": " << a.rtk_rms_3d << ", \"samples\": " << a.rtk_samples
      << ", \"pass\": " << (pass_rtk ? "true" : "false") << "},\n"
      << "  \"outage\": {\"start\": " << mid.outage_start << ", \"length\": 10, \"max\": "
      << b.outage_max << ", \"end\": " << b.outage_end
      << ", \"pass\": " << (pass_outage ? "true" : "false") << "},\n"
      << "  \"headland_outage\": {\"start\": " << head.outage_start
      << ", \"max_on\": " << c_on.outage_max << ", \"max_off\": " << c_off.outage_max
      << ", \"scale_on\": " << c_on.final_scale << "},\n"
      << "  \"wet_headland_run\": {\"local_drift_on\": " << d_on.local_drift
      << ", \"local_drift_off\": " << d_off.local_drift
      << ", \"distance\": " << d_on.local_distance
      << ", \"outage_max_on\": " << d_on.outage_max << ", \"outage_max_off\": " << d_off.outage_max
      << ", \"rtk_rms_on\": " << d_on.rtk_rms << ", \"rtk_rms_off\": " << d_off.rtk_rms
      << ", \"scale_on\": " << d_on.final_scale << "},\n"
      << "  \"messages\": " << messages << ",\n"
      << "  \"cpu_seconds\": " << cpu << ",\n"
      << "  \"messages_per_second\": " << mps << ",\n"
      << "  \"cpu_us_per_message\": " << us << "\n"
      << "}\n";
    if (!f) {
      std::cerr << "benchmark_localization: cannot write " << json << "\n";
      return 1;
    }
  }
  return pass_rtk && pass_outage ? 0 : 1;  // like benchmark_sim: 1 when a target is missed
}
