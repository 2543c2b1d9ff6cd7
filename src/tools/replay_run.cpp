// replay_bag's run: arguments, input bags, the chosen stack, the report.
#include "replay_run.h"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <memory>
#include <set>
#include <sstream>

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include "../nodes/perception_conversions.h"
#include "cotton_rover/common/yaml_param_reader.h"
#include "replay_harvest.h"
#include "replay_localization.h"
#include "replay_perception.h"
#include "tool_common.h"

#ifndef COTTON_ROVER_SOURCE_DIR
#error "COTTON_ROVER_SOURCE_DIR must point at the repository"
#endif

namespace cotton_rover {
namespace replay {

namespace {

const char* const kProgram = "replay";

bool isDirectory(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

using tools::exists;

std::string realPath(const std::string& path) {
  char* p = ::realpath(path.c_str(), nullptr);
  if (!p) return path;
  const std::string r = p;
  std::free(p);
  return r;
}

/// A relative path that does not exist here is taken from the repository (the defaults).
std::string userPath(const std::string& path) {
  if (path.empty() || path.front() == '/' || exists(path)) return path;
  const std::string in_repo = std::string(COTTON_ROVER_SOURCE_DIR) + "/" + path;
  return exists(in_repo) ? in_repo : path;
}

int usage(std::ostream& err, const std::string& error) {
  if (!error.empty()) err << kProgram << ": " << error << "\n";
  err << "usage: scripts/replay BAG|RUN_DIR [BAG...] --out NEW.bag [--stack localization|perception|harvest]\n"
         "  several BAGs: the splits of one run, read together in stamp order; a run directory:\n"
         "  its run_N.bag splits.\n"
         "  --stack localization (default): the dual EKF over the IMUs, wheel odometry and GPS;\n"
      << localization::localizationOptionsHelp()
      << "  sensor mounts also come from the bag's /tf_static (--static-tf first).\n"
         "  --stack perception: the boll detector over the stereo pairs; --config FILE (default\n"
         "  config/boll_detector.yaml), --left/--right TOPIC (default /camera/{left,right}/image_raw,\n"
         "  else image_throttled); camera transforms from the bag's /tf and /tf_static.\n"
         "  --stack harvest: localization, then perception on its odom->base_link, then the harvest\n"
         "  task open-loop over the recorded /manipulator/status and /navigation/status (what it\n"
         "  decides; it cannot act); --config is the localization's, --detector-config FILE,\n"
         "  --harvest-config FILE (default config/harvest.yaml).\n";
  return 2;
}

std::string joined(const std::vector<std::string>& files) {
  std::string s;
  for (const auto& f : files) s += (s.empty() ? "" : ", ") + f;
  return s;
}

void printPose(std::ostream& out, const std::string& topic, bool have,
               const nav_msgs::Odometry& m) {
  out << "final " << topic << ": ";
  if (!have) {
    out << "none\n";
    return;
  }
  out << std::fixed << std::setprecision(6) << "x " << m.pose.pose.position.x << " y "
      << m.pose.pose.position.y << " yaw " << yawOf(m.pose.pose.orientation) << " (stamp "
      << std::setprecision(3) << m.header.stamp.toSec() << ")\n";
  out.unsetf(std::ios::floatfield);
}

template <class P>
bool loadConfig(const std::string& file, P& params, std::ostream& err) {
  try {
    const auto reader = common::YamlParamReader::fromFile(file);
    const auto errors = common::loadParams(reader, params);
    if (!errors.empty()) {
      err << kProgram << ": bad config " << file << ":\n" << common::joinErrors(errors) << "\n";
      return false;
    }
  } catch (const std::exception& e) {
    err << kProgram << ": " << e.what() << "\n";
    return false;
  }
  return true;
}

/// The harvest's pose inputs (motion_compensation, retarget_distance) from the replayed
/// localisation, as the node looks them up in TF: odom -> base_link, and the base_link ->
/// detections' frame mount (none: the harvest runs on the frames' places, as a node without the
/// transform would).
void setHarvestMotion(const std::vector<geometry_msgs::TransformStamped>& odom_tfs,
                      const std::vector<localization::StaticTf>& mounts, const std::string& base_frame,
                      const std::vector<cotton_rover::BollDetectionArray>& detections, HarvestStack& harvest,
                      std::ostream& err) {
  if (odom_tfs.empty()) return;
  std::string frame = "manipulator_link";
  for (const auto& d : detections)
    if (!d.header.frame_id.empty()) {
      frame = d.header.frame_id;
      break;
    }
  const auto mount = std::find_if(mounts.begin(), mounts.end(), [&](const localization::StaticTf& m) {
    return m.parent == base_frame && m.child == frame;
  });
  if (mount == mounts.end()) {
    err << kProgram << ": no " << base_frame << " -> " << frame
        << " mount in --static-tf / /tf_static: the harvest replays without motion compensation or re-aim\n";
    return;
  }
  std::vector<std::pair<double, Eigen::Isometry3d>> poses;
  poses.reserve(odom_tfs.size());
  for (const auto& t : odom_tfs) poses.emplace_back(t.header.stamp.toSec(), nodes::toIsometry(t));
  std::stable_sort(poses.begin(), poses.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  harvest.setMotion(std::move(poses), mount->transform);
}

}  // namespace

bool expandBagArguments(const std::vector<std::string>& args, std::vector<std::string>& bags,
                        std::string& error, std::ostream& warn) {
  for (const auto& a : args) {
    if (!isDirectory(a)) {
      if (!exists(a)) {
        error = "no such bag: " + a;
        return false;
      }
      bags.push_back(a);
      continue;
    }
    std::vector<std::pair<long, std::string>> splits;
    DIR* dir = ::opendir(a.c_str());
    if (!dir) {
      error = "cannot list the run directory " + a;
      return false;
    }
    while (const dirent* e = ::readdir(dir)) {
      const std::string name = e->d_name;
      long n = -1;
      char tail[16] = {0};
      if (std::sscanf(name.c_str(), "run_%ld.bag%15s", &n, tail) >= 1 && n >= 0) {
        if (std::string(tail).empty()) splits.emplace_back(n, a + "/" + name);
        else if (std::string(tail) == ".active")
          warn << kProgram << ": warning: skipping the unfinished split " << a << "/" << name
               << " (rosbag reindex it first)\n";
      }
    }
    ::closedir(dir);
    if (splits.empty()) {
      error = "no run_N.bag split in the run directory " + a;
      return false;
    }
    std::sort(splits.begin(), splits.end());
    for (const auto& s : splits) bags.push_back(s.second);
  }
  return true;
}

int runReplay(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::vector<std::string> inputs;
  std::string output, stack = "localization", left, right, error, detector_config,
      harvest_config = "config/harvest.yaml";
  localization::LocalizationOptions loc_options;
  bool config_given = false;
  std::vector<std::string> argv_storage(args);
  std::vector<char*> argv{nullptr};
  for (auto& a : argv_storage) argv.push_back(&a[0]);
  const int argc = static_cast<int>(argv.size());
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config") config_given = true;
    const int ours = localization::parseLocalizationOption(argc, argv.data(), i, loc_options, error);
    if (ours < 0) return usage(err, error);
    if (ours > 0) continue;
    auto value = [&](std::string& v) {
      if (i + 1 >= argc) return false;
      v = argv[++i];
      return true;
    };
    bool ok = true;
    if (a == "--out") ok = value(output);
    else if (a == "--stack") ok = value(stack);
    else if (a == "--left") ok = value(left);
    else if (a == "--right") ok = value(right);
    else if (a == "--detector-config") ok = value(detector_config);
    else if (a == "--harvest-config") ok = value(harvest_config);
    else if (a == "-h" || a == "--help") return usage(err, "");
    else if (!a.empty() && a[0] == '-') return usage(err, "unknown argument " + a);
    else inputs.push_back(a);
    if (!ok) return usage(err, a + " needs a value");
  }
  if (inputs.empty()) return usage(err, "no input bag");
  if (output.empty()) return usage(err, "--out NEW.bag is required");
  if (stack != "localization" && stack != "perception" && stack != "harvest")
    return usage(err, "unknown stack " + stack + " (localization, perception or harvest)");

  std::vector<std::string> files;
  if (!expandBagArguments(inputs, files, error, err)) {
    err << kProgram << ": " << error << "\n";
    return 2;
  }
  for (const auto& f : files) {
    if (exists(output) && realPath(f) == realPath(output)) {
      err << kProgram << ": --out " << output << " is an input bag\n";
      return 2;
    }
  }

  // Open every input, naming the file that fails.
  std::vector<std::unique_ptr<rosbag::Bag>> bags;
  std::set<std::string> topics;
  for (const auto& f : files) {
    try {
      bags.push_back(std::make_unique<rosbag::Bag>(f, rosbag::bagmode::Read));
      rosbag::View all(*bags.back());
      for (const rosbag::ConnectionInfo* c : all.getConnections()) topics.insert(c->topic);
    } catch (const std::exception& e) {  // rosbag::BagException and its kinds
      err << kProgram << ": cannot read " << f << ": " << e.what() << "\n";
      return 2;
    }
  }
  const std::string sources = joined(files);
  auto viewOf = [&](const std::vector<std::string>& wanted) {
    auto v = std::make_unique<rosbag::View>();
    for (auto& b : bags) v->addQuery(*b, rosbag::TopicQuery(wanted));
    return v;
  };

  // The run's map frame: --datum, else the datum its run.yaml names (sim, lock-step and rovers
  // launched with a datum), else the config's (the first good fix).
  if (loc_options.datum.empty()) {
    const std::string run_yaml = cotton_rover::tools::dirName(files.front()) + "/run.yaml";
    if (exists(run_yaml)) {
      try {
        std::vector<double> d;
        if (common::YamlParamReader::fromFile(run_yaml).getNumberList("datum", d) && d.size() == 4) {
          std::ostringstream text;
          text << std::setprecision(12) << d[0] << " " << d[1] << " " << d[2] << " " << d[3];
          loc_options.datum = text.str();
          err << kProgram << ": map frame from " << run_yaml << ": datum " << loc_options.datum << "\n";
        }
      } catch (const std::exception& e) {
        err << kProgram << ": warning: " << run_yaml << " unreadable (" << e.what() << "): datum not taken\n";
      }
    }
  }

  // The stack.
  localization::LocalizationParams loc_params;
  std::vector<localization::StaticTf> static_tfs;
  perception::BollDetectorConfig det_config;
  task::HarvestNodeConfig harvest_cfg;
  StereoTopics stereo;
  const bool with_localization = stack != "perception", with_perception = stack != "localization",
             with_harvest = stack == "harvest";
  if (with_localization) {
    loc_options.config = userPath(loc_options.config);
    const int loaded = localization::loadLocalizationOptions(loc_options, loc_params, static_tfs, error);
    if (loaded == 2) return usage(err, error);
    if (loaded != 0) {
      err << kProgram << ": " << error << "\n";
      return 1;
    }
    int present = 0;
    for (const auto& t : localization::topicList(localization::topicsFromParams(loc_params))) {
      if (topics.count(t)) ++present;
      else err << kProgram << ": warning: no " << t << " in " << sources << "\n";
    }
    if (present == 0) {
      err << kProgram << ": none of the configured sensor topics is in " << sources
          << " (see --imu/--odom/--gps)\n";
      return 2;
    }
  }
  if (with_perception) {
    if (detector_config.empty())
      detector_config = stack == "perception" && config_given ? loc_options.config : "config/boll_detector.yaml";
    if (!loadConfig(userPath(detector_config), det_config, err)) return 1;
    det_config.resolvePaths(COTTON_ROVER_SOURCE_DIR);
    if (!chooseStereoTopics(topics, left, right, stereo, error)) {
      err << kProgram << ": " << sources << ": " << error << "\n";
      return 2;
    }
  }
  if (with_harvest) {
    if (!loadConfig(userPath(harvest_config), harvest_cfg, err)) return 1;
    for (const char* t : {"/manipulator/status", "/navigation/status"}) {
      if (!topics.count(t)) {
        err << kProgram << ": no " << t << " in " << sources << " (the harvest stack replays the task on it)\n";
        return 2;
      }
    }
  }

  std::unique_ptr<OutputBag> out_bag;
  try {
    out_bag = std::make_unique<OutputBag>(output);
  } catch (const rosbag::BagException& e) {
    err << kProgram << ": cannot write " << output << ": " << e.what() << "\n";
    return 1;
  }

  const auto t0 = std::chrono::steady_clock::now();
  long read = 0;
  std::unique_ptr<LocalizationStack> loc_stack;
  std::unique_ptr<PerceptionStack> per_stack;
  std::unique_ptr<HarvestStack> harvest_stack;
  // For the harvest stack: the replayed localization's transforms and pose stamps, the
  // replayed detections.
  std::vector<geometry_msgs::TransformStamped> replayed_tfs;
  std::vector<double> pose_stamps;
  std::vector<cotton_rover::BollDetectionArray> detections;
  try {
    if (with_localization) {
      loc_stack = std::make_unique<LocalizationStack>(loc_params, *out_bag);
      if (with_harvest) {
        loc_stack->on_tf = [&](const geometry_msgs::TransformStamped& t) {
          if (t.child_frame_id == loc_params.base_link_frame) replayed_tfs.push_back(t);
        };
        loc_stack->on_odometry = [&](const std::string& topic, double stamp) {
          if (topic == harvest_cfg.pose_topic) pose_stamps.push_back(stamp);
        };
      }
      if (topics.count("/tf_static")) {  // mounts: --static-tf first, then the bag's
        auto view = viewOf({"/tf_static"});
        for (const auto& tf : localization::staticTfsOf(*view)) static_tfs.push_back(tf);
        read += static_cast<long>(view->size());
      }
      for (const auto& frame : loc_stack->setMounts(static_tfs))
        err << kProgram << ": mount of " << frame << " from --static-tf / /tf_static\n";
      auto view = viewOf(localization::topicList(loc_stack->topics()));
      for (const rosbag::MessageInstance& m : *view) {
        ++read;
        loc_stack->add(m);
      }
      loc_stack->finish();
    }
    if (with_perception) {
      try {
        per_stack = std::make_unique<PerceptionStack>(det_config, stereo, *out_bag);
      } catch (const std::exception& e) {
        err << kProgram << ": cannot load the detector: " << e.what() << "\n";
        out_bag.reset();
        std::remove(output.c_str());
        return 1;
      }
      if (with_harvest) {  // camera poses from the replayed localization
        per_stack->replace_odom_base = true;
        for (const auto& t : replayed_tfs) per_stack->addTransform(t);
        per_stack->on_detections = [&](const cotton_rover::BollDetectionArray& d) {
          detections.push_back(d);
        };
      }
      {
        auto view = viewOf({"/tf", "/tf_static", stereo.left_info, stereo.right_info});
        for (const rosbag::MessageInstance& m : *view) {
          ++read;
          if (!per_stack->addTf(m)) per_stack->addInfo(m);
        }
      }
      auto view = viewOf({stereo.left, stereo.right});
      for (const rosbag::MessageInstance& m : *view) {
        ++read;
        per_stack->addImage(m);
      }
    }
    if (with_harvest) {
      try {
        harvest_stack = std::make_unique<HarvestStack>(harvest_cfg, topics.count("/harvest/state") > 0, *out_bag);
      } catch (const std::exception& e) {
        err << kProgram << ": bad harvest config: " << e.what() << "\n";
        out_bag.reset();
        std::remove(output.c_str());
        return 1;
      }
      setHarvestMotion(replayed_tfs, static_tfs, loc_params.base_link_frame, detections, *harvest_stack, err);
      read += runHarvest(*viewOf({"/manipulator/status", "/navigation/status", "/harvest/state"}),
                         detections, pose_stamps, *harvest_stack);
    }
    out_bag->close();
  } catch (const std::exception& e) {  // rosbag::BagException and its kinds
    err << kProgram << ": error reading " << sources << ": " << e.what() << "\n";
    out_bag.reset();
    std::remove(output.c_str());
    return 2;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  out << "replay: stack " << stack << " over " << files.size() << " bag(s): " << sources << "\n";
  out << "messages read: " << read << ", written: " << out_bag->written() << " to " << output
      << "\n";
  for (const auto& kv : out_bag->counts()) out << "  " << kv.first << ": " << kv.second << "\n";
  out << "wall time: " << std::setprecision(4) << seconds << " s, "
      << std::setprecision(6) << (seconds > 0.0 ? read / seconds : 0.0) << " messages/s\n";
  if (loc_stack) {
    const auto& f = loc_stack->replayer().filter();
    const char* const* names = localization::kSensorNames;
    for (int i = 0; i < localization::kSensorCount; ++i) {
      const auto& m = f.monitor(static_cast<localization::SensorId>(i));
      if (m.accepted() + m.rejected() == 0) continue;
      out << "  " << names[i] << ": " << m.accepted() << " accepted, " << m.rejected()
          << " rejected\n";
    }
    nav_msgs::Odometry odom;
    const bool have_global = loc_stack->finalGlobal(odom);
    printPose(out, "/odometry/global", have_global, odom);
    const bool have_local = loc_stack->finalLocal(odom);
    printPose(out, "/odometry/local", have_local, odom);
  }
  if (per_stack) {
    out << "stereo pairs (" << stereo.left << ", " << stereo.right << "): "
        << per_stack->frames() << " processed, " << per_stack->rejected() << " rejected, "
        << per_stack->unpaired() << " unpaired; " << per_stack->detections() << " detections\n";
    if (!per_stack->lastProblem().empty())
      out << "  last rejection: " << per_stack->lastProblem() << "\n";
    if (!loc_stack)
      out << "final /odometry/global: none (stack perception)\nfinal /odometry/local: none (stack perception)\n";
  }
  if (harvest_stack)
    out << "harvest (open loop, " << harvest_stack->ticks() << " ticks, " << harvest_stack->events()
        << " events, " << harvest_stack->ticksWithPose()
        << " ticks with the odom pose for motion_compensation / retarget_distance): "
        << harvest_stack->summary() << "\n";
  return 0;
}

}  // namespace replay
}  // namespace cotton_rover
