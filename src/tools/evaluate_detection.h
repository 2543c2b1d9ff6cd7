#pragma once
// evaluate_detection's two modes share these (src/tools/evaluate_detection.cpp: options, config,
// stereo mode; src/tools/evaluate_detection_images.cpp: labelled images mode).
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "cotton_rover/perception/boll_perception.h"

namespace cotton_rover {
namespace tools {

struct EvalOptions {
  std::string images, labels, ignore, data, model, config = "config/boll_detector.yaml", json, debug_dir;
  std::string save_dir, classes;
  std::string detections_dir;  ///< --detections: per image YOLO txt of the detections (down to 0.005), with their scores
  std::vector<double> sweep;  ///< --sweep: further confidence thresholds reported from the same run
  std::string scenario = "config/scenarios/paper_picking.yaml", boxes = "detector";
  double threshold = NAN, nms = NAN, iou = 0.5, boll_radius = NAN;
  int threads = 0, frames = 40;
  uint64_t seed = 777001;
  bool stereo = false, verbose = false;
};

/// A path the user gave: as given when absolute or present from the working directory, else
/// relative to the package directory (where the configs and models are).
std::string userPath(const std::string& path);

/// The config file's perception parameters with --model, --threshold, --nms applied and the
/// model paths resolved; false (and a message) on a bad file.  `config_path` receives the file read.
bool loadConfig(const EvalOptions& o, perception::BollPerceptionParams& params, std::string* config_path = nullptr);

/// Write {"key": value, ...} (values are JSON already); nothing when `path` is empty.
void writeJson(const std::string& path, const std::vector<std::pair<std::string, std::string>>& kv);

/// A number as JSON (null when not finite).
std::string num(double v);

/// Labelled images mode.
int runImages(const EvalOptions& o);

}  // namespace tools
}  // namespace cotton_rover
