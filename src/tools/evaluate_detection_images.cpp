// evaluate_detection, labelled images mode (usage in evaluate_detection.cpp): the detector on
// YOLO-labelled images; precision, recall, mAP at an IoU threshold, per class; the images with
// detections and labels drawn for a person to look at (--save).
#include <dirent.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "evaluate_detection.h"
#include "tool_common.h"
#include "cotton_rover/perception/darknet_io.h"
#include "cotton_rover/perception/detection_metrics.h"
#include "cotton_rover/perception/detector.h"
#include "cotton_rover/perception/yolo_labels.h"

namespace cotton_rover {
namespace tools {

namespace {

using namespace cotton_rover::perception;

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

/// What the label files held.
struct LabelStats {
  int files = 0, missing = 0, boxes = 0, polygons = 0, malformed = 0;
  std::string first_malformed;  ///< "FILE line N"
};

/// One label file -> boxes in pixels of an image of `size`; false when the file is missing.
bool readLabels(const std::string& path, cv::Size size, std::vector<cv::Rect2d>& boxes,
                std::vector<int>& classes, LabelStats& stats) {
  YoloLabelFile f;
  if (!readYoloLabelFile(path, f)) return false;
  ++stats.files;
  stats.boxes += f.boxes;
  stats.polygons += f.polygons;
  if (f.malformed && !stats.malformed) stats.first_malformed = path + " line " + std::to_string(f.first_malformed_line);
  stats.malformed += f.malformed;
  for (const YoloLabel& l : f.labels) {
    boxes.push_back(toPixels(l.box, size));
    classes.push_back(l.class_id);
  }
  return true;
}

/// "0,2, 5" -> {0, 2, 5}; false on anything but whole numbers >= 0.
bool parseClassList(const std::string& text, std::vector<int>& out) {
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item.empty() || item.find_first_not_of("0123456789") != std::string::npos || item.size() > 6)
      return false;
    out.push_back(std::stoi(item));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return !out.empty();
}

void dashedRect(cv::Mat& img, const cv::Rect2d& r, const cv::Scalar& colour, int thickness) {
  const cv::Point2d c[4] = {r.tl(), cv::Point2d(r.br().x, r.y), r.br(), cv::Point2d(r.x, r.br().y)};
  const double on = 6.0 * thickness, off = 4.0 * thickness;
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d a = c[k], b = c[(k + 1) % 4];
    const double len = cv::norm(b - a);
    if (len <= 0) continue;
    const cv::Point2d u = (b - a) / len;
    for (double s = 0.0; s < len; s += on + off)
      cv::line(img, a + u * s, a + u * std::min(len, s + on), colour, thickness, cv::LINE_AA);
  }
}

/// Text with a dark backing at `org` (baseline-left), kept inside the image.
void label(cv::Mat& img, const std::string& text, cv::Point org, double scale, const cv::Scalar& colour) {
  int base = 0;
  const int thickness = std::max(1, static_cast<int>(std::lround(scale * 1.5)));
  const cv::Size s = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &base);
  org.x = std::max(0, std::min(org.x, img.cols - s.width));
  org.y = std::max(s.height + 2, std::min(org.y, img.rows - base));
  cv::rectangle(img, cv::Rect(org.x, org.y - s.height - 2, s.width, s.height + base + 2), cv::Scalar::all(0),
                cv::FILLED);
  cv::putText(img, text, org, cv::FONT_HERSHEY_SIMPLEX, scale, colour, thickness, cv::LINE_AA);
}

/// The image with its evaluation drawn: labels of evaluated classes blue, of other classes grey
/// dashed, difficult boxes yellow, detections at the threshold green with their score.
cv::Mat drawEvaluation(const cv::Mat& image, const ImageDetections& im, const std::set<int>& evaluated,
                       const DetectionEvalOptions& opt, const Detector& det, bool multi_class,
                       const std::string& stem) {
  cv::Mat out = image.clone();
  const int t = std::max(1, static_cast<int>(std::lround(std::min(out.cols, out.rows) / 500.0)));
  const double fs = std::max(0.4, std::min(out.cols, out.rows) / 1400.0);
  const cv::Scalar blue(255, 80, 0), grey(170, 170, 170), yellow(0, 230, 255), green(0, 220, 0);
  for (size_t k = 0; k < im.ignore.size(); ++k) cv::rectangle(out, im.ignore[k], yellow, t, cv::LINE_AA);
  for (size_t k = 0; k < im.truth.size(); ++k) {
    if (evaluated.count(im.truth_class[k])) cv::rectangle(out, im.truth[k], blue, t, cv::LINE_AA);
    else dashedRect(out, im.truth[k], grey, t);
  }
  for (const Detection& d : im.detections) {
    if (d.confidence < opt.confidence_threshold) continue;
    cv::rectangle(out, d.box, green, t, cv::LINE_AA);
    char score[32];
    std::snprintf(score, sizeof(score), "%.2f", d.confidence);
    label(out, (multi_class ? det.className(d.class_id) + " " : std::string()) + score,
          cv::Point(static_cast<int>(d.box.x), static_cast<int>(d.box.y) - 2), fs, green);
  }
  const DetectionMetrics m = evaluateDetections({im}, opt);
  std::ostringstream head;
  head << stem << ": TP " << m.true_positives << " FP " << m.false_positives << " FN "
       << m.truths - m.true_positives << " (conf " << opt.confidence_threshold << ", IoU " << opt.iou_threshold << ")";
  const int line = static_cast<int>(30 * fs);
  label(out, head.str(), cv::Point(4, 4 + line), fs, cv::Scalar::all(255));
  label(out, "green detection, blue label", cv::Point(4, 8 + 2 * line), fs, cv::Scalar::all(255));
  label(out, "grey dashed: class not evaluated, yellow: difficult", cv::Point(4, 12 + 3 * line), fs,
        cv::Scalar::all(255));
  return out;
}

// One image's detections as YOLO txt with the score: "class cx cy w h score", normalised.
bool writeDetections(const std::string& path, const std::vector<perception::Detection>& detections, cv::Size size) {
  std::ofstream f(path);
  if (!f) return false;
  char line[160];
  for (const auto& d : detections) {
    std::snprintf(line, sizeof line, "%d %.6f %.6f %.6f %.6f %.5f\n", d.class_id,
                  (d.box.x + d.box.width / 2) / size.width, (d.box.y + d.box.height / 2) / size.height,
                  d.box.width / size.width, d.box.height / size.height, d.confidence);
    f << line;
  }
  return static_cast<bool>(f);
}

std::string jsonClass(const ClassMetrics& c, const std::string& name) {
  std::ostringstream s;
  s << "{\"name\": " << jsonString(name) << ", \"truths\": " << c.truths << ", \"detections\": " << c.detections
    << ", \"true_positives\": " << c.true_positives << ", \"false_positives\": " << c.false_positives
    << ", \"ignored\": " << c.ignored << ", \"precision\": " << num(c.precision) << ", \"recall\": "
    << num(c.recall) << ", \"ap\": " << num(c.ap) << "}";
  return s.str();
}

std::string iouTag(double iou) {
  std::ostringstream s;
  s << "@" << iou;
  return s.str();
}

}  // namespace

int runImages(const EvalOptions& o) {
  perception::BollPerceptionParams params;
  std::string config_file;
  if (!loadConfig(o, params, &config_file)) return 1;
  DetectorParams& dp = params.detector;
  std::vector<int> requested;
  if (!o.classes.empty()) {
    if (!parseClassList(o.classes, requested)) {
      std::cerr << "evaluate_detection: --classes wants class ids such as 0 or 0,2 (got '" << o.classes << "')\n";
      return 2;
    }
    dp.classes.assign(requested.begin(), requested.end());  // the detector reports only these
  }
  std::unique_ptr<Detector> det;
  try {
    det.reset(new Detector(dp));
  } catch (const std::exception& e) {
    std::cerr << "evaluate_detection: " << e.what() << " (config " << config_file << ")\n";
    return 1;
  }
  // The model's classes: its .names, else its cfg's classes=.
  int model_classes = static_cast<int>(det->classNames().size());
  if (model_classes == 0) {
    const auto info = readDarknetCfg(dp.model_cfg);
    for (const int c : info.yolo_classes) model_classes = std::max(model_classes, c);
  }
  std::set<int> evaluated;
  for (const double c : dp.classes) evaluated.insert(static_cast<int>(c));
  if (evaluated.empty())
    for (int c = 0; c < model_classes; ++c) evaluated.insert(c);
  for (const int c : evaluated)
    if (c >= model_classes) {
      std::cerr << "evaluate_detection: class " << c << " is not one of the model's " << model_classes
                << " classes (0.." << model_classes - 1 << ")\n";
      return 2;
    }
  const bool multi_class = evaluated.size() > 1;
  DetectionEvalOptions opt;
  opt.confidence_threshold = dp.confidence_threshold;
  opt.iou_threshold = o.iou;
  opt.classes = evaluated;
  const auto names = listImages(o.images);

  // The conditions first, next to the numbers that follow.
  std::ostringstream classes_text;
  int shown = 0;
  for (const int c : evaluated) {
    if (shown++ == 12) {
      classes_text << " ... (" << evaluated.size() << " classes)";
      break;
    }
    classes_text << (shown > 1 ? ", " : "") << c << " " << det->className(c);
  }
  const std::string src_conf = std::isfinite(o.threshold) ? "--threshold" : "config";
  const std::string src_nms = std::isfinite(o.nms) ? "--nms" : "config";
  std::cout << "config      " << config_file << (o.model.empty() ? "" : " (model from --model)") << "\n"
            << "model       " << dp.model_cfg << " (" << model_classes << (model_classes == 1 ? " class" : " classes")
            << "; input " << det->inputSize().width << "x" << det->inputSize().height << ", " << dp.resize_mode
            << ", " << det->passesDescription() << ", " << det->backendDescription() << ")\n"
            << "confidence  " << opt.confidence_threshold << " (" << src_conf << "), NMS " << dp.nms_threshold << " ("
            << src_nms << "), IoU " << opt.iou_threshold << "\n"
            << "classes     " << classes_text.str() << (o.classes.empty() ? "" : " (--classes)") << "\n"
            << "images      " << names.size() << " in " << o.images << ", labels " << o.labels << ", difficult boxes "
            << (o.ignore.empty() ? std::string("none") : o.ignore) << "\n";
  if (names.empty()) {
    std::cerr << "evaluate_detection: no .png/.jpg images in " << o.images << "\n";
    return 1;
  }
  if (!o.save_dir.empty() && !makeDirs(o.save_dir)) {
    std::cerr << "evaluate_detection: cannot create " << o.save_dir << "\n";
    return 1;
  }
  if (!o.detections_dir.empty() && !makeDirs(o.detections_dir)) {
    std::cerr << "evaluate_detection: cannot create " << o.detections_dir << "\n";
    return 1;
  }

  std::vector<ImageDetections> all;
  LabelStats labels, ignore_stats;
  double total_ms = 0.0;
  int timed = 0, difficult = 0, saved = 0;
  double floor = std::min(opt.confidence_threshold, 0.005);
  for (const double t : o.sweep) floor = std::min(floor, t);  // AP needs the low-scoring boxes too
  for (size_t i = 0; i < names.size(); ++i) {
    const cv::Mat img = cv::imread(o.images + "/" + names[i], cv::IMREAD_COLOR);
    if (img.empty()) {
      std::cerr << "evaluate_detection: cannot read " << names[i] << ", skipped\n";
      continue;
    }
    ImageDetections im;
    const std::string stem = names[i].substr(0, names[i].find_last_of('.'));
    if (!readLabels(o.labels + "/" + stem + ".txt", img.size(), im.truth, im.truth_class, labels)) ++labels.missing;
    if (!o.ignore.empty())
      readLabels(o.ignore + "/" + stem + ".txt", img.size(), im.ignore, im.ignore_class, ignore_stats);
    difficult += static_cast<int>(im.ignore.size());
    if (timed == 0) det->detect(img, floor);  // warm-up: first-frame allocations are not timed
    const auto t0 = std::chrono::steady_clock::now();
    im.detections = det->detect(img, floor);
    total_ms += msSince(t0);
    ++timed;
    if (!o.save_dir.empty()) {
      const cv::Mat drawn = drawEvaluation(img, im, evaluated, opt, *det, multi_class, stem);
      if (cv::imwrite(o.save_dir + "/" + stem + ".jpg", drawn, {cv::IMWRITE_JPEG_QUALITY, 90})) ++saved;
      else std::cerr << "evaluate_detection: cannot write " << o.save_dir << "/" << stem << ".jpg\n";
    }
    if (!o.detections_dir.empty() && !writeDetections(o.detections_dir + "/" + stem + ".txt", im.detections, img.size()))
      std::cerr << "evaluate_detection: cannot write " << o.detections_dir << "/" << stem << ".txt\n";
    all.push_back(std::move(im));
  }
  const DetectionMetrics m = evaluateDetections(all, opt);
  const double ms = timed ? total_ms / timed : NAN;
  const std::string at = iouTag(opt.iou_threshold);

  std::cout << "labels      " << labels.boxes + labels.polygons << " (" << labels.boxes << " box lines, "
            << labels.polygons << " polygons as their bounding boxes) in " << labels.files << " files";
  if (labels.missing) std::cout << "; " << labels.missing << " images had no label file (no object)";
  std::cout << "\n";
  if (labels.malformed + ignore_stats.malformed)
    std::cout << "warning: " << labels.malformed + ignore_stats.malformed << " malformed label lines skipped (first: "
              << (labels.malformed ? labels.first_malformed : ignore_stats.first_malformed) << ")\n";
  if (!m.excluded_truths.empty()) {
    std::cout << "excluded    label boxes of classes not evaluated (not counted):";
    const char* sep = " ";
    for (const auto& [cls, n] : m.excluded_truths) {
      std::cout << sep << "class " << cls << ": " << n;
      sep = ", ";
    }
    std::cout << "\n";
  }
  if (multi_class) {
    char row[256];
    std::snprintf(row, sizeof(row), "%-24s %7s %6s %6s %9s %7s %8s\n", "class", "truths", "TP", "FP", "precision",
                  "recall", ("AP" + at).c_str());
    std::cout << row;
    int quiet = 0;
    for (const auto& [cls, c] : m.per_class) {
      if (c.truths == 0 && c.detections == 0) {
        ++quiet;
        continue;
      }
      const std::string name = std::to_string(cls) + " " + det->className(cls);
      std::snprintf(row, sizeof(row), "%-24.24s %7d %6d %6d %9.4f %7.4f %8.4f\n", name.c_str(), c.truths,
                    c.true_positives, c.false_positives, c.precision, c.recall, c.ap);
      std::cout << row;
    }
    if (quiet) std::cout << "(" << quiet << " more classes with neither labels nor detections at the confidence)\n";
  }
  std::cout << (multi_class ? "overall: " : "") << "precision " << m.precision << ", recall " << m.recall
            << " at confidence " << opt.confidence_threshold << ", IoU " << opt.iou_threshold << " (TP "
            << m.true_positives << ", FP " << m.false_positives << ", FN " << m.truths - m.true_positives << ")\n";
  if (!o.ignore.empty())
    std::cout << "difficult boxes " << difficult << " (" << o.ignore << "): " << m.ignored
              << " detections on them, counted neither way\n";
  std::cout << "mAP" << at << " " << m.map;
  if (multi_class) {
    int with_truth = 0;
    for (const auto& kv : m.per_class) with_truth += kv.second.truths > 0;
    std::cout << " (mean over the " << with_truth << " classes with labels)";
  }
  std::ostringstream sweep_json;
  sweep_json << "[";
  for (size_t k = 0; k < o.sweep.size(); ++k) {
    DetectionEvalOptions at_t = opt;
    at_t.confidence_threshold = o.sweep[k];
    const DetectionMetrics s = evaluateDetections(all, at_t);
    std::cout << "\nsweep: confidence " << o.sweep[k] << ": precision " << s.precision
              << ", recall " << s.recall << " (TP " << s.true_positives << ", FP " << s.false_positives << ")";
    sweep_json << (k ? ", " : "") << "{\"threshold\": " << num(o.sweep[k]) << ", \"precision\": " << num(s.precision)
               << ", \"recall\": " << num(s.recall) << ", \"true_positives\": " << s.true_positives
               << ", \"false_positives\": " << s.false_positives << ", \"truths\": " << s.truths << "}";
  }
  sweep_json << "]";
  std::cout << "\nms per frame " << ms << " (mean wall time of detect(), OpenCV threads " << cv::getNumThreads()
            << ")\n";
  if (!o.save_dir.empty()) std::cout << "saved " << saved << " drawn images to " << o.save_dir << "\n";

  std::ostringstream per_class, excluded, classes_json;
  per_class << "{";
  for (auto it = m.per_class.begin(); it != m.per_class.end(); ++it)
    per_class << (it == m.per_class.begin() ? "" : ", ") << "\"" << it->first
              << "\": " << jsonClass(it->second, det->className(it->first));
  per_class << "}";
  excluded << "{";
  for (auto it = m.excluded_truths.begin(); it != m.excluded_truths.end(); ++it)
    excluded << (it == m.excluded_truths.begin() ? "" : ", ") << "\"" << it->first << "\": " << it->second;
  excluded << "}";
  classes_json << "[";
  for (auto it = evaluated.begin(); it != evaluated.end(); ++it)
    classes_json << (it == evaluated.begin() ? "" : ", ") << *it;
  classes_json << "]";
  std::vector<std::pair<std::string, std::string>> kv = {
      {"precision", num(m.precision)}, {"recall", num(m.recall)}, {"map", num(m.map)},
      {"iou_threshold", num(opt.iou_threshold)}};
  if (opt.iou_threshold == 0.5) kv.push_back({"map50", num(m.map)});  // the name before --iou existed
  kv.insert(kv.end(), {{"ms_per_frame", num(ms)}, {"images", std::to_string(m.images)},
                       {"truths", std::to_string(m.truths)}, {"true_positives", std::to_string(m.true_positives)},
                       {"false_positives", std::to_string(m.false_positives)},
                       {"threshold", num(opt.confidence_threshold)}, {"nms_threshold", num(dp.nms_threshold)},
                       {"difficult", std::to_string(difficult)}, {"ignored", std::to_string(m.ignored)},
                       {"threads", std::to_string(cv::getNumThreads())},
                       {"input_width", std::to_string(det->inputSize().width)},
                       {"input_height", std::to_string(det->inputSize().height)},
                       {"resize_mode", jsonString(dp.resize_mode)},
                       {"passes", std::to_string(det->passes().size())},
                       {"passes_description", jsonString(det->passesDescription())},
                       {"config", jsonString(config_file)},
                       {"model_cfg", jsonString(dp.model_cfg)}, {"model_weights", jsonString(dp.model_weights)},
                       {"model_classes", std::to_string(model_classes)}, {"classes", classes_json.str()},
                       {"per_class", per_class.str()}, {"excluded_truths", excluded.str()},
                       {"excluded_detections", std::to_string(m.excluded_detections)},
                       {"label_boxes", std::to_string(labels.boxes)},
                       {"label_polygons", std::to_string(labels.polygons)},
                       {"malformed_lines", std::to_string(labels.malformed + ignore_stats.malformed)},
                       {"missing_label_files", std::to_string(labels.missing)},
                       {"images_dir", jsonString(o.images)}, {"labels_dir", jsonString(o.labels)},
                       {"ignore_dir", o.ignore.empty() ? "null" : jsonString(o.ignore)},
                       {"saved_dir", o.save_dir.empty() ? "null" : jsonString(o.save_dir)},
                       {"sweep", sweep_json.str()}});
  writeJson(o.json, kv);
  return 0;
}

}  // namespace tools
}  // namespace cotton_rover
