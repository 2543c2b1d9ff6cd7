// evaluate detection: the boll detector on labelled images, or the whole perception pipeline on
// simulator stereo pairs against the true boll centroids.  No roscore.
//
//   evaluate_detection --images DIR --labels DIR [--ignore DIR] [--model PREFIX] [--config YAML]
//       [--json OUT] [--threshold T] [--threads N]
//   evaluate_detection --stereo [--scenario YAML] [--frames N] [--seed S] [--model PREFIX]
//       [--config YAML] [--boxes detector|labels|visible] [--boll-radius R] [--json OUT]
//       [--threads N] [--verbose] [--debug-dir DIR]
//
// Images mode: DIR/*.png|jpg with YOLO labels (LABELS/<stem>.txt: "class cx cy w h",
// normalised); prints precision and recall at the threshold, mAP@0.5 (VOC all-point, IoU 0.5)
// and the mean wall time of Detector::detect() per image.  --ignore DIR: "difficult" boxes in the
// same format (render_dataset's ignore/: real bolls the labelling rule does not require); a
// detection on one is neither a true nor a false positive (VOC difficult, COCO ignore).  Default:
// the ignore/ beside the labels directory when it exists; --ignore none counts strictly.
// Stereo mode: renders stereo pairs of a scenario's field (seed S, never used for training) from
// poses along the first row, runs BollPerception, matches its bolls to the renderer's labels
// and prints the 3-D error of the located centroids [m] (median, mean, p90) and the share of
// visible open bolls located within 2 cm.  `--boxes labels|visible` feeds the renderer's boxes
// (full circle / visible part) instead of the detector's, to measure the stereo alone.
// stereo/boll_radius is the config's (the renderer draws an open boll's lint a third of its
// diameter from the centroid towards the left camera); --boll-radius R overrides it.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <dirent.h>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tool_common.h"
#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/perception/boll_perception.h"
#include "cotton_rover/perception/detection_metrics.h"
#include "cotton_rover/sim/camera.h"
#include "cotton_rover/sim/scenario_file.h"
#include "cotton_rover/sim/sensors.h"
#include "cotton_rover/sim/world.h"

using namespace cotton_rover;
using namespace cotton_rover::perception;

namespace {

using cotton_rover::tools::msSince;

const std::string kPackageDir = COTTON_ROVER_SOURCE_DIR;

struct Options {
  std::string images, labels, ignore, model, config = "config/boll_detector.yaml", json, debug_dir;
  std::string scenario = "config/scenarios/paper_picking.yaml", boxes = "detector";
  double threshold = NAN, boll_radius = NAN;
  int threads = 0, frames = 40;
  uint64_t seed = 777001;
  bool stereo = false, verbose = false;
};

int usage(const std::string& error) {
  if (!error.empty()) std::cerr << "evaluate_detection: " << error << "\n";
  std::cerr
      << "usage: evaluate_detection --images DIR --labels DIR [--ignore DIR|none] [--model PREFIX]\n"
         "           [--config YAML] [--json OUT] [--threshold T] [--threads N]\n"
         "       evaluate_detection --stereo [--scenario YAML] [--frames N] [--seed S]\n"
         "           [--model PREFIX] [--config YAML] [--boxes detector|labels|visible]\n"
         "           [--boll-radius R] [--json OUT] [--threads N] [--verbose] [--debug-dir DIR]\n"
         "  PREFIX: PREFIX.cfg, PREFIX.weights, PREFIX.names (default: the config's model,\n"
         "  config/models/boll_tiny).  Relative paths are relative to the package directory.\n"
         "  --ignore: \"difficult\" boxes (YOLO txt), counted neither way; default the ignore/\n"
         "  beside the labels directory when it exists (render_dataset), none = strict.\n";
  return 2;
}

bool hasExtension(const std::string& name, const std::vector<std::string>& exts) {
  std::string lower = name;
  std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
  for (const auto& e : exts)
    if (lower.size() > e.size() && lower.compare(lower.size() - e.size(), e.size(), e) == 0) return true;
  return false;
}

std::vector<std::string> listImages(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d))
      if (hasExtension(e->d_name, {".png", ".jpg", ".jpeg"})) out.push_back(e->d_name);
    closedir(d);
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// YOLO label file -> boxes in pixels; false when the file is missing.
bool readLabels(const std::string& path, cv::Size size, std::vector<cv::Rect2d>& boxes,
                std::vector<int>& classes) {
  std::ifstream in(path);
  if (!in) return false;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    int c;
    double cx, cy, w, h;
    if (!(s >> c >> cx >> cy >> w >> h)) continue;
    boxes.emplace_back((cx - 0.5 * w) * size.width, (cy - 0.5 * h) * size.height, w * size.width,
                       h * size.height);
    classes.push_back(c);
  }
  return true;
}

/// Nearest-rank percentile of sorted values.
double percentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return NAN;
  const size_t k = static_cast<size_t>(std::ceil(q * sorted.size()));
  return sorted[std::min(sorted.size() - 1, k == 0 ? 0 : k - 1)];
}

bool loadConfig(const Options& o, BollPerceptionParams& params) {
  try {
    const auto reader = common::YamlParamReader::fromFile(resolvePath(o.config, kPackageDir));
    const auto errors = common::loadParams(reader, params);
    if (!errors.empty()) {
      std::cerr << "evaluate_detection: bad config " << o.config << ":\n" << common::joinErrors(errors) << "\n";
      return false;
    }
  } catch (const std::exception& e) {
    std::cerr << "evaluate_detection: " << e.what() << "\n";
    return false;
  }
  if (!o.model.empty()) {
    params.detector.model_cfg = o.model + ".cfg";
    params.detector.model_weights = o.model + ".weights";
    params.detector.class_names = o.model + ".names";
  }
  params.detector = resolveModelPaths(params.detector, kPackageDir);
  if (std::isfinite(o.boll_radius)) params.stereo.boll_radius = o.boll_radius;
  return true;
}

void writeJson(const std::string& path, const std::vector<std::pair<std::string, std::string>>& kv) {
  if (path.empty()) return;
  std::ofstream out(path);
  out << "{\n";
  for (size_t i = 0; i < kv.size(); ++i)
    out << "  \"" << kv[i].first << "\": " << kv[i].second << (i + 1 < kv.size() ? "," : "") << "\n";
  out << "}\n";
  if (!out) std::cerr << "evaluate_detection: cannot write " << path << "\n";
}

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// ------------------------------------------------------------------------------- images mode
int runImages(const Options& o) {
  BollPerceptionParams params;
  if (!loadConfig(o, params)) return 1;
  const double threshold = std::isfinite(o.threshold) ? o.threshold : params.detector.confidence_threshold;
  std::unique_ptr<Detector> det;
  try {
    det.reset(new Detector(params.detector));
  } catch (const std::exception& e) {
    std::cerr << "evaluate_detection: " << e.what() << "\n";
    return 1;
  }
  const auto names = listImages(o.images);
  if (names.empty()) {
    std::cerr << "evaluate_detection: no .png/.jpg images in " << o.images << "\n";
    return 1;
  }
  std::vector<ImageDetections> all;
  double total_ms = 0.0;
  int timed = 0, missing_labels = 0, difficult = 0;
  const double floor = std::min(threshold, 0.005);  // AP needs the low-scoring boxes too
  for (size_t i = 0; i < names.size(); ++i) {
    const cv::Mat img = cv::imread(o.images + "/" + names[i], cv::IMREAD_COLOR);
    if (img.empty()) {
      std::cerr << "evaluate_detection: cannot read " << names[i] << ", skipped\n";
      continue;
    }
    ImageDetections im;
    const std::string stem = names[i].substr(0, names[i].find_last_of('.'));
    if (!readLabels(o.labels + "/" + stem + ".txt", img.size(), im.truth, im.truth_class)) ++missing_labels;
    if (!o.ignore.empty()) readLabels(o.ignore + "/" + stem + ".txt", img.size(), im.ignore, im.ignore_class);
    difficult += static_cast<int>(im.ignore.size());
    if (i == 0) det->detect(img, floor);  // warm-up: first-frame allocations are not timed
    const auto t0 = std::chrono::steady_clock::now();
    im.detections = det->detect(img, floor);
    total_ms += msSince(t0);
    ++timed;
    all.push_back(im);
  }
  const DetectionMetrics m = evaluateDetections(all, threshold);
  const double ms = timed ? total_ms / timed : NAN;
  std::cout << "images " << m.images << ", ground-truth boxes " << m.truths << ", model "
            << params.detector.model_cfg << " (" << det->inputSize().width << "x"
            << det->inputSize().height << ", " << params.detector.resize_mode << ", "
            << det->backendDescription() << ")\n"
            << "precision " << m.precision << ", recall " << m.recall << " at confidence " << threshold
            << " (TP " << m.true_positives << ", FP " << m.false_positives << ")\n";
  if (!o.ignore.empty())
    std::cout << "difficult boxes " << difficult << " (" << o.ignore << "): " << m.ignored
              << " detections on them, counted neither way\n";
  std::cout << "mAP@0.5 " << m.map50 << "\n"
            << "ms per frame " << ms << " (mean wall time of detect(), OpenCV threads "
            << cv::getNumThreads() << ")\n";
  if (missing_labels) std::cout << missing_labels << " images had no label file (no boll)\n";
  writeJson(o.json, {{"precision", num(m.precision)}, {"recall", num(m.recall)}, {"map50", num(m.map50)},
                     {"ms_per_frame", num(ms)}, {"images", std::to_string(m.images)},
                     {"truths", std::to_string(m.truths)}, {"true_positives", std::to_string(m.true_positives)},
                     {"false_positives", std::to_string(m.false_positives)}, {"threshold", num(threshold)},
                     {"difficult", std::to_string(difficult)}, {"ignored", std::to_string(m.ignored)},
                     {"threads", std::to_string(cv::getNumThreads())},
                     {"input_width", std::to_string(det->inputSize().width)},
                     {"input_height", std::to_string(det->inputSize().height)},
                     {"resize_mode", tools::jsonString(params.detector.resize_mode)}});
  return 0;
}

// ------------------------------------------------------------------------------- stereo mode
int runStereo(const Options& o) {
  BollPerceptionParams params;
  if (!loadConfig(o, params)) return 1;
  // The renderer draws an open boll's lint a third of its diameter from the centroid towards the
  // left camera, as config/boll_detector.yaml's stereo/boll_radius assumes; --boll-radius
  // overrides it.
  sim::WorldParams world;
  try {
    const auto errors = sim::loadScenarioFile(resolvePath(o.scenario, kPackageDir), world);
    if (!errors.empty()) {
      std::cerr << "evaluate_detection: bad scenario " << o.scenario << ":\n"
                << common::joinErrors(errors) << "\n";
      return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "evaluate_detection: " << e.what() << "\n";
    return 1;
  }
  std::unique_ptr<BollPerception> perception;
  try {
    if (o.boxes == "detector") perception.reset(new BollPerception(params));
    else perception.reset(new BollPerception(params, nullptr));
  } catch (const std::exception& e) {
    std::cerr << "evaluate_detection: " << e.what() << "\n";
    return 1;
  }
  const sim::Field field(world.field, world.ground_zones, world.gps_zones, o.seed);
  sim::CameraParams cam_params = world.camera;
  cam_params.labels = true;
  const sim::StereoRenderer renderer(cam_params, o.seed);
  const sim::CameraInfo li = sim::makeCameraInfo(cam_params, false), ri = sim::makeCameraInfo(cam_params, true);
  const StereoCamera cam = StereoCamera::fromCameraInfo(li.K.data(), ri.P.data(), li.width, li.height);
  const Eigen::Isometry3d left_in_base = sim::opticalInBase(cam_params, false);
  Eigen::Isometry3d manip_in_base = Eigen::Isometry3d::Identity();
  manip_in_base.translation() = Eigen::Vector3d(world.manipulator.base_position[0],
                                                world.manipulator.base_position[1],
                                                world.manipulator.base_position[2]);
  const Eigen::Isometry3d target_from_left = manip_in_base.inverse() * left_in_base;
  std::map<uint32_t, size_t> boll_index;
  for (size_t i = 0; i < field.bolls().size(); ++i) boll_index[field.bolls()[i].id] = i;

  // Poses: the camera swept along the first row, with a little lateral offset and yaw.
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> lateral(-0.08, 0.08), yaw_noise(-0.04, 0.04);
  const Eigen::Vector2d start = field.rowStart(0), dir = field.rowDirection(), left_dir = field.rowLeft();
  const double length = (field.rowEnd(0) - start).norm();
  const double min_visible = 0.5;
  std::vector<double> errors;
  int truths = 0, detections = 0, matched = 0, stereo_valid = 0, within_2cm_truths = 0;
  double pipeline_ms = 0.0;
  std::map<uint32_t, std::set<uint32_t>> ids_of_boll;  // true boll -> confirmed track ids
  for (int k = 0; k < o.frames; ++k) {
    const double along = 0.2 + (length - 0.4) * (o.frames > 1 ? static_cast<double>(k) / (o.frames - 1) : 0.5);
    const double yaw = std::atan2(dir.y(), dir.x()) + yaw_noise(rng);
    const Eigen::Vector2d cam_xy = start + dir * along + left_dir * lateral(rng);
    const Eigen::Vector2d heading(std::cos(yaw), std::sin(yaw));
    const Eigen::Vector2d base_xy = cam_xy - heading * cam_params.position[0];
    double roll = 0.0, pitch = 0.0;
    field.attitude(base_xy.x(), base_xy.y(), yaw, roll, pitch);
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.linear() = sim::rotationFromRpy(roll, pitch, yaw);
    base.translation() = Eigen::Vector3d(base_xy.x(), base_xy.y(), field.height(base_xy.x(), base_xy.y()));
    const int64_t stamp_ns = static_cast<int64_t>(k) * 100000000LL;
    const sim::StereoFrame frame = renderer.render(field, base, stamp_ns);
    const Eigen::Isometry3d odom_from_left = base * left_in_base;  // odom = map here

    std::vector<const sim::BollLabel*> open;
    for (const auto& l : frame.left_labels)
      if (l.state == sim::BollState::kOpen && l.visible_fraction >= min_visible) open.push_back(&l);
    truths += static_cast<int>(open.size());

    const auto t0 = std::chrono::steady_clock::now();
    FrameResult result;
    if (o.boxes == "detector") {
      result = perception->process(k * 0.1, frame.left, frame.right, cam, odom_from_left, target_from_left);
    } else {
      std::vector<Detection> boxes;
      for (const auto* l : open) {
        const cv::Rect2d b = o.boxes == "visible" ? cv::Rect2d(l->visible_box) : l->box;
        boxes.push_back({b, 1.0f, 0});
      }
      result = perception->processDetections(k * 0.1, boxes, frame.left, frame.right, cam, odom_from_left,
                                             target_from_left);
    }
    pipeline_ms += msSince(t0);
    if (!result.ok) {
      std::cerr << "evaluate_detection: frame " << k << " rejected: " << result.error << "\n";
      continue;
    }
    detections += static_cast<int>(result.bolls.size());
    if (!o.debug_dir.empty()) {
      char name[64];
      std::snprintf(name, sizeof(name), "/frame_%04d.png", k);
      const int nearest = nearestIndex(result, Eigen::Vector3d::Zero());
      cv::imwrite(o.debug_dir + name, drawDetections(frame.left, result, nearest));
    }
    std::set<uint32_t> located_2cm;
    for (const BollResult& b : result.bolls) {
      // The label this detection is of: best IoU with the visible or the full box.
      const sim::BollLabel* best = nullptr;
      double best_iou = 0.3;
      for (const auto* l : open) {
        const double o2 = std::max(iou(b.box, cv::Rect2d(l->visible_box)), iou(b.box, l->box));
        if (o2 > best_iou) {
          best_iou = o2;
          best = l;
        }
      }
      if (!best) continue;
      ++matched;
      const Eigen::Vector3d truth =
          odom_from_left.inverse() * field.bolls()[boll_index[best->boll_id]].position;
      double right_visible = 0.0;
      for (const auto& l : frame.right_labels)
        if (l.boll_id == best->boll_id) right_visible = l.visible_fraction;
      if (o.verbose)
        std::cout << "frame " << k << " boll " << best->boll_id << " box " << b.box << " visible "
                  << best->visible_fraction << " right " << right_visible << " true z " << truth.z()
                  << " true d "
                  << cam.fx * cam.baseline / truth.z() << (b.stereo_valid ? " d " : " failed ")
                  << (b.stereo_valid ? std::to_string(b.disparity) : b.stereo_reason) << " score "
                  << b.stereo_score
                  << (b.stereo_valid ? " error " + std::to_string((b.position_optical - truth).norm()) : "")
                  << "\n";
      if (!b.stereo_valid) continue;
      ++stereo_valid;
      const double e = (b.position_optical - truth).norm();
      errors.push_back(e);
      if (e <= 0.02) located_2cm.insert(best->boll_id);
      if (b.track_id) ids_of_boll[best->boll_id].insert(b.track_id);
    }
    within_2cm_truths += static_cast<int>(located_2cm.size());
  }
  std::sort(errors.begin(), errors.end());
  double mean = 0.0;
  for (const double e : errors) mean += e;
  mean = errors.empty() ? NAN : mean / errors.size();
  const double median = errors.empty() ? NAN
                        : errors.size() % 2 ? errors[errors.size() / 2]
                                            : 0.5 * (errors[errors.size() / 2 - 1] + errors[errors.size() / 2]);
  const double p90 = percentile(errors, 0.9);
  const double share_2cm = errors.empty() ? NAN
      : static_cast<double>(std::upper_bound(errors.begin(), errors.end(), 0.02) - errors.begin()) /
            errors.size();
  const double recall_2cm = truths ? static_cast<double>(within_2cm_truths) / truths : NAN;
  double ids_sum = 0.0;
  for (const auto& kv : ids_of_boll) ids_sum += kv.second.size();
  const double ids_per_boll = ids_of_boll.empty() ? NAN : ids_sum / ids_of_boll.size();
  const double ms = o.frames ? pipeline_ms / o.frames : NAN;

  std::cout << "frames " << o.frames << " (scenario " << o.scenario << ", seed " << o.seed << ", boxes "
            << o.boxes << ", boll_radius " << params.stereo.boll_radius << " m)\n"
            << "visible open bolls " << truths << " (visible fraction >= " << min_visible << "), detections "
            << detections << ", matched " << matched << ", with a 3-D point " << stereo_valid << "\n"
            << "3-D error of the centroid [m]: median " << median << ", mean " << mean << ", p90 " << p90
            << "\n"
            << "within 2 cm: " << share_2cm << " of the located, recall at 2 cm " << recall_2cm << "\n"
            << "track ids per tracked boll " << ids_per_boll << " (1 = every boll kept one id)\n"
            << "ms per frame " << ms << " (" << (o.boxes == "detector" ? "detect + " : "")
            << "stereo + tracking, OpenCV threads " << cv::getNumThreads() << ")\n";
  writeJson(o.json, {{"median_error", num(median)}, {"mean_error", num(mean)}, {"p90_error", num(p90)},
                     {"matched", std::to_string(matched)}, {"frames", std::to_string(o.frames)},
                     {"stereo_valid", std::to_string(stereo_valid)}, {"truths", std::to_string(truths)},
                     {"detections", std::to_string(detections)}, {"within_2cm", num(share_2cm)},
                     {"recall_2cm", num(recall_2cm)}, {"ids_per_boll", num(ids_per_boll)},
                     {"ms_per_frame", num(ms)}, {"boxes", tools::jsonString(o.boxes)},
                     {"boll_radius", num(params.stereo.boll_radius)}, {"seed", std::to_string(o.seed)}});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    std::string v;
    bool ok = true;
    try {
      if (a == "--images") ok = value(o.images);
      else if (a == "--labels") ok = value(o.labels);
      else if (a == "--ignore") ok = value(o.ignore);
      else if (a == "--model") ok = value(o.model);
      else if (a == "--config") ok = value(o.config);
      else if (a == "--json") ok = value(o.json);
      else if (a == "--scenario") ok = value(o.scenario);
      else if (a == "--boxes") ok = value(o.boxes);
      else if (a == "--debug-dir") ok = value(o.debug_dir);
      else if (a == "--threshold") { ok = value(v); if (ok) o.threshold = std::stod(v); }
      else if (a == "--boll-radius") { ok = value(v); if (ok) o.boll_radius = std::stod(v); }
      else if (a == "--threads") { ok = value(v); if (ok) o.threads = std::stoi(v); }
      else if (a == "--frames") { ok = value(v); if (ok) o.frames = std::stoi(v); }
      else if (a == "--seed") { ok = value(v); if (ok) o.seed = std::stoull(v); }
      else if (a == "--stereo") o.stereo = true;
      else if (a == "--verbose") o.verbose = true;
      else if (a == "-h" || a == "--help") return usage("");
      else return usage("unknown argument " + a);
    } catch (const std::exception&) {
      return usage("bad number for " + a);
    }
    if (!ok) return usage(a + " needs a value");
  }
  if (o.threads > 0) cv::setNumThreads(o.threads);
  if (o.boxes != "detector" && o.boxes != "labels" && o.boxes != "visible")
    return usage("--boxes must be detector, labels or visible");
  if (o.frames < 1 || o.frames > 100000) return usage("--frames must be in [1, 100000]");
  if (o.stereo) return runStereo(o);
  if (o.images.empty() || o.labels.empty()) return usage("--images and --labels are required (or --stereo)");
  // render_dataset's layout DIR/{images,labels,ignore}: the difficult boxes beside the labels are
  // used unless --ignore names others or is "none" (strict: every unmatched detection is false).
  if (o.ignore.empty()) {
    const std::string sibling = tools::dirName(o.labels) + "/ignore";
    if (tools::exists(sibling)) o.ignore = sibling;
  } else if (o.ignore == "none") {
    o.ignore.clear();
  }
  return runImages(o);
}
