// evaluate detection: the boll detector on labelled images, or the whole perception pipeline on
// simulator stereo pairs against the true boll centroids.  No roscore.
//
//   evaluate_detection --images DIR [--labels DIR] | --data DIR   [--ignore DIR|none]
//       [--config YAML] [--model PREFIX] [--threshold T] [--nms T] [--iou T] [--classes LIST]
//       [--save DIR] [--json OUT] [--threads N]
//   evaluate_detection --stereo [--scenario YAML] [--frames N] [--seed S] [--model PREFIX]
//       [--config YAML] [--boxes detector|labels|visible] [--boll-radius R] [--json OUT]
//       [--threads N] [--verbose] [--debug-dir DIR]
//
// Images mode (src/tools/evaluate_detection_images.cpp): DIR/*.png|jpg with YOLO labels
// (LABELS/<stem>.txt, box lines "class cx cy w h" or segmentation polygons "class x1 y1 ... xn
// yn", normalised; perception/yolo_labels.h); prints the conditions (config, model, confidence,
// NMS, IoU, images) and then precision and recall at the confidence, mAP@IoU (VOC all-point)
// and the mean wall time of Detector::detect() per image; per class when the model has several.
// Only the model's classes (its .names) are evaluated, or those of --classes; label boxes of
// other classes are excluded and counted.  --ignore DIR: "difficult" boxes in the same format
// (render_dataset's ignore/: real bolls the labelling rule does not require); a detection on one
// is neither a true nor a false positive (VOC difficult, COCO ignore).  Default: the ignore/
// beside the labels directory when it exists; --ignore none counts strictly.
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
#include <cstdlib>
#include <cmath>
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

#include "evaluate_detection.h"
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

/// The package directory, symlinks resolved (the workspace links it as .ws/src/cotton_rover).
std::string packageDir() {
  static const std::string dir = [] {
    char* real = realpath(COTTON_ROVER_SOURCE_DIR, nullptr);
    const std::string d = real ? real : COTTON_ROVER_SOURCE_DIR;
    free(real);
    return d;
  }();
  return dir;
}
using Options = tools::EvalOptions;

int usage(const std::string& error) {
  if (!error.empty()) std::cerr << "evaluate_detection: " << error << "\n";
  std::cerr
      << "usage: evaluate_detection --images DIR [--labels DIR] | --data DIR  [--ignore DIR|none]\n"
         "           [--config YAML] [--model PREFIX] [--threshold T] [--nms T] [--iou T]\n"
         "           [--classes LIST] [--save DIR] [--detections DIR] [--sweep T1,T2,..]\n"
         "           [--json OUT] [--threads N]\n"
         "       evaluate_detection --stereo [--scenario YAML] [--frames N] [--seed S]\n"
         "           [--model PREFIX] [--config YAML] [--boxes detector|labels|visible]\n"
         "           [--boll-radius R] [--json OUT] [--threads N] [--verbose] [--debug-dir DIR]\n"
         "  --config: detector parameters (default config/boll_detector.yaml): the model\n"
         "  (detector/model_cfg, model_weights, class_names), confidence_threshold, nms_threshold,\n"
         "  input size, resize mode, classes; --model PREFIX (PREFIX.cfg, .weights, .names),\n"
         "  --threshold and --nms override them.  Relative paths: from the working directory\n"
         "  when they exist there, else from the package directory.\n"
         "  --images DIR: the images; labels in --labels DIR (YOLO txt: box or polygon lines);\n"
         "  without --labels, DIR may be a YOLO set root (DIR/images, DIR/labels) or its images/\n"
         "  (labels/ beside it).  --data DIR = --images DIR/images --labels DIR/labels.\n"
         "  --iou T: IoU of a match (default 0.5).  --classes 0,2: evaluate these class ids only\n"
         "  (default: every class of the model); other label boxes are excluded and counted.\n"
         "  --ignore: \"difficult\" boxes (YOLO txt), counted neither way; default the ignore/\n"
         "  beside the labels directory when it exists (render_dataset), none = strict.\n"
         "  --save DIR: DIR/<stem>.jpg per image: detections green with score, labels blue,\n"
         "  labels of classes not evaluated grey dashed, difficult boxes yellow.\n"
         "  --detections DIR: DIR/<stem>.txt per image: every detection down to confidence 0.005\n"
         "  (the floor mAP needs), one line \"class cx cy w h score\" (YOLO, normalised).\n"
         "  --sweep 0.2,0.25,..: also precision / recall at these confidences, from the same\n"
         "  detections (one run; JSON \"sweep\": threshold, precision, recall, TP, FP).\n";
  return 2;
}

/// Nearest-rank percentile of sorted values.
double percentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return NAN;
  const size_t k = static_cast<size_t>(std::ceil(q * sorted.size()));
  return sorted[std::min(sorted.size() - 1, k == 0 ? 0 : k - 1)];
}

}  // namespace

namespace cotton_rover {
namespace tools {

std::string userPath(const std::string& path) {
  if (path.empty() || path.front() == '/' || exists(path)) return path;
  return resolvePath(path, packageDir());
}

bool loadConfig(const EvalOptions& o, BollPerceptionParams& params, std::string* config_path) {
  const std::string file = userPath(o.config);
  if (config_path) *config_path = file;
  try {
    const auto reader = common::YamlParamReader::fromFile(file);
    const auto errors = common::loadParams(reader, params);
    if (!errors.empty()) {
      std::cerr << "evaluate_detection: bad config " << file << ":\n" << common::joinErrors(errors) << "\n";
      return false;
    }
  } catch (const std::exception& e) {
    std::cerr << "evaluate_detection: " << e.what() << "\n";
    return false;
  }
  // The config's model paths are relative to the package directory (as the node reads them);
  // a --model prefix from the command line is the user's path.
  params.detector = resolveModelPaths(params.detector, packageDir());
  if (!o.model.empty()) {
    const std::string prefix = exists(o.model + ".cfg") ? o.model : userPath(o.model);
    params.detector.model_cfg = prefix + ".cfg";
    params.detector.model_weights = prefix + ".weights";
    params.detector.class_names = exists(prefix + ".names") ? prefix + ".names" : "";
  }
  if (std::isfinite(o.threshold)) params.detector.confidence_threshold = o.threshold;
  if (std::isfinite(o.nms)) params.detector.nms_threshold = o.nms;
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

}  // namespace tools
}  // namespace cotton_rover

namespace {

using tools::loadConfig;
using tools::num;
using tools::userPath;
using tools::writeJson;

// ------------------------------------------------------------------------------- stereo mode
int runStereo(const Options& o) {
  BollPerceptionParams params;
  if (!loadConfig(o, params)) return 1;
  // The renderer draws an open boll's lint a third of its diameter from the centroid towards the
  // left camera, as config/boll_detector.yaml's stereo/boll_radius assumes; --boll-radius
  // overrides it.
  sim::WorldParams world;
  try {
    const auto errors = sim::loadScenarioFile(userPath(o.scenario), world);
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
      else if (a == "--data") ok = value(o.data);
      else if (a == "--save") ok = value(o.save_dir);
      else if (a == "--detections") ok = value(o.detections_dir);
      else if (a == "--classes") ok = value(o.classes);
      else if (a == "--ignore") ok = value(o.ignore);
      else if (a == "--model") ok = value(o.model);
      else if (a == "--config") ok = value(o.config);
      else if (a == "--json") ok = value(o.json);
      else if (a == "--scenario") ok = value(o.scenario);
      else if (a == "--boxes") ok = value(o.boxes);
      else if (a == "--debug-dir") ok = value(o.debug_dir);
      else if (a == "--threshold") { ok = value(v); if (ok) o.threshold = std::stod(v); }
      else if (a == "--sweep") {
        ok = value(v);
        for (size_t at = 0; ok && at < v.size();) {
          const size_t end = std::min(v.find(',', at), v.size());
          o.sweep.push_back(std::stod(v.substr(at, end - at)));
          at = end + 1;
        }
      }
      else if (a == "--nms") { ok = value(v); if (ok) o.nms = std::stod(v); }
      else if (a == "--iou") { ok = value(v); if (ok) o.iou = std::stod(v); }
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
  if (!(o.iou > 0.0 && o.iou <= 1.0)) return usage("--iou must be in (0, 1]");
  if (std::isfinite(o.threshold) && !(o.threshold >= 0.0 && o.threshold <= 1.0))
    return usage("--threshold must be in [0, 1]");
  if (std::isfinite(o.nms) && !(o.nms >= 0.0 && o.nms <= 1.0)) return usage("--nms must be in [0, 1]");
  for (const double t : o.sweep)
    if (!(t >= 0.0 && t <= 1.0)) return usage("--sweep: every threshold must be in [0, 1]");
  // The YOLO layout: --data DIR, or --images naming the set's root or its images/.
  if (!o.data.empty()) {
    if (!o.images.empty() || !o.labels.empty()) return usage("--data replaces --images and --labels");
    o.images = o.data + "/images";
    o.labels = o.data + "/labels";
  } else if (!o.images.empty() && o.labels.empty()) {
    std::string root = o.images;
    while (root.size() > 1 && root.back() == '/') root.pop_back();
    if (tools::exists(root + "/images") && tools::exists(root + "/labels")) {
      o.images = root + "/images";
      o.labels = root + "/labels";
    } else if (tools::exists(tools::dirName(root) + "/labels")) {
      o.labels = tools::dirName(root) + "/labels";
    }
  }
  if (o.images.empty() || o.labels.empty())
    return usage("--images DIR and --labels DIR (or a YOLO set: --data DIR, with DIR/images and DIR/labels) "
                 "are required, or --stereo");
  for (const std::string* dir : {&o.images, &o.labels})
    if (!tools::exists(*dir)) {
      std::cerr << "evaluate_detection: no directory " << *dir << "\n";
      return 1;
    }
  // render_dataset's layout DIR/{images,labels,ignore}: the difficult boxes beside the labels are
  // used unless --ignore names others or is "none" (strict: every unmatched detection is false).
  if (o.ignore.empty()) {
    const std::string sibling = tools::dirName(o.labels) + "/ignore";
    if (tools::exists(sibling)) o.ignore = sibling;
  } else if (o.ignore == "none") {
    o.ignore.clear();
  }
  return tools::runImages(o);
}
