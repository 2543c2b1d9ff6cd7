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

#include "cotton_rover/localization/bag_replay.h"

using namespace cotton_rover::localization;

namespace {

int usage(const std::string& error) {
  if (!error.empty()) std::cerr << "evaluate localization: " << error << "\n";
  std::cerr << "usage: evaluate localization --bag FILE [--config FILE] [--imu TOPIC]...\n"
               "         [--odom TOPIC] [--gps TOPIC] [--static-tf \"parent child x y z roll "
               "pitch yaw\"]...\n"
               "         [--json OUT] [--csv-dir DIR]\n"
            << localizationOptionsHelp();
  return 2;
}

double cpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

}  // namespace

int main(int argc, char** argv) {
  std::string bag, json, csv_dir, error;
  LocalizationOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const int ours = parseLocalizationOption(argc, argv, i, options, error);
    if (ours < 0) return usage(error);
    if (ours > 0) continue;
    auto value = [&](std::string& out) {
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    bool ok = true;
    if (a == "--bag") ok = value(bag);
    else if (a == "--json") ok = value(json);
    else if (a == "--csv-dir") ok = value(csv_dir);
    else if (a == "-h" || a == "--help") return usage("");
    else return usage("unknown argument " + a);
    if (!ok) return usage(a + " needs a value");
  }
  if (bag.empty()) return usage("--bag is required");

  LocalizationParams params;
  std::vector<StaticTf> static_tfs;
  const int loaded = loadLocalizationOptions(options, params, static_tfs, error);
  if (loaded == 2) return usage(error);
  if (loaded != 0) {
    std::cerr << "evaluate localization: " << error << "\n";
    return 1;
  }

  Replayer replayer(params);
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
