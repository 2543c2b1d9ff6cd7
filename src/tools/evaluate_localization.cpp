// evaluate localization: replay a rosbag through the localisation cores (no roscore), as fast
// as possible; write trajectories as CSV and a JSON summary.
//
//   evaluate_localization --bag FILE [--config FILE] [--imu TOPIC]... [--odom TOPIC]
//       [--gps TOPIC] [--static-tf "parent child x y z roll pitch yaw"]... [--json OUT]
//       [--csv-dir DIR]
#include <ctime>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/localization/bag_replay.h"

using namespace cotton_rover::localization;

namespace {

int usage(const std::string& error) {
  if (!error.empty()) std::cerr << "evaluate localization: " << error << "\n";
  std::cerr << "usage: evaluate localization --bag FILE [--config FILE] [--imu TOPIC]...\n"
               "         [--odom TOPIC] [--gps TOPIC] [--static-tf \"parent child x y z roll "
               "pitch yaw\"]...\n"
               "         [--json OUT] [--csv-dir DIR]\n"
               "  --config defaults to config/localization.yaml; --imu/--odom/--gps override its\n"
               "  topics (and enable those sensors); --static-tf gives sensor mounts.\n";
  return 2;
}

double cpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

}  // namespace

int main(int argc, char** argv) {
  std::string bag, config = "config/localization.yaml", json, csv_dir, odom, gps;
  std::vector<std::string> imus, tfs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    std::string v;
    bool ok = true;
    if (a == "--bag") ok = value(bag);
    else if (a == "--config") ok = value(config);
    else if (a == "--json") ok = value(json);
    else if (a == "--csv-dir") ok = value(csv_dir);
    else if (a == "--odom") ok = value(odom);
    else if (a == "--gps") ok = value(gps);
    else if (a == "--imu") { ok = value(v); imus.push_back(v); }
    else if (a == "--static-tf") { ok = value(v); tfs.push_back(v); }
    else if (a == "-h" || a == "--help") return usage("");
    else return usage("unknown argument " + a);
    if (!ok) return usage(a + " needs a value");
  }
  if (bag.empty()) return usage("--bag is required");
  if (imus.size() > 2) return usage("at most two --imu topics");

  LocalizationParams params;
  try {
    const auto reader = cotton_rover::common::YamlParamReader::fromFile(config);
    const auto errors = cotton_rover::common::loadParams(reader, params);
    if (!errors.empty()) {
      std::cerr << "evaluate localization: bad config " << config << ":\n"
                << cotton_rover::common::joinErrors(errors) << "\n";
      return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "evaluate localization: " << e.what() << "\n";
    return 1;
  }
  if (!imus.empty()) {
    params.imu0.enabled = true;
    params.imu0.topic = imus[0];
    params.imu1.enabled = imus.size() > 1;
    if (imus.size() > 1) params.imu1.topic = imus[1];
  }
  if (!odom.empty()) {
    params.odom0.enabled = true;
    params.odom0.topic = odom;
  }
  if (!gps.empty()) {
    params.gps0.enabled = true;
    params.gps0.topic = gps;
  }

  Replayer replayer(params);
  std::vector<StaticTf> static_tfs;
  for (const auto& text : tfs) {
    StaticTf tf;
    std::string error;
    if (!parseStaticTf(text, tf, &error)) return usage(error);
    static_tfs.push_back(tf);
  }
  for (const auto& frame : applyStaticTfs(static_tfs, replayer.filter()))
    std::cerr << "mount of " << frame << " from --static-tf\n";

  const double cpu0 = cpuSeconds();
  long n = 0;
  try {
    n = replayBag(bag, topicsFromParams(params), replayer);
  } catch (const std::exception& e) {
    std::cerr << "evaluate localization: cannot read " << bag << ": " << e.what() << "\n";
    return 1;
  }
  const double cpu = cpuSeconds() - cpu0;
  if (n == 0) std::cerr << "evaluate localization: warning: no message on the configured topics\n";

  const std::string summary = replayer.summaryJson(cpu, bag);
  if (!json.empty()) {
    std::ofstream f(json);
    f << summary;
    if (!f) {
      std::cerr << "evaluate localization: cannot write " << json << "\n";
      return 1;
    }
  }
  if (!csv_dir.empty()) {
    std::string error;
    if (!replayer.writeCsv(csv_dir, &error)) {
      std::cerr << "evaluate localization: " << error << "\n";
      return 1;
    }
  }
  std::cout << summary;
  return 0;
}
