// benchmark detection: load time and Detector::detect() time per frame of a darknet model on
// synthetic frames (soil-coloured noise with white discs), single-threaded by default.
//
//   benchmark_detection --model PREFIX | --config YAML [--model PREFIX]  [--frames N]
//       [--width 1280 --height 720] [--input WxH] [--resize letterbox|stretch] [--threads N]
//       [--name LABEL] [--json OUT]
//
// --model: PREFIX.cfg and PREFIX.weights (PREFIX.names when present), default detector
// settings.  --config: the detector group of a boll_detector config (model paths relative to the
// package directory, input size, resize mode, classes, thresholds, backend); --model then
// replaces only its model.  --input overrides the network size.  Prints the model's input size,
// parameters and weights size, load ms, first-frame ms, and mean, median, p90 and p95 ms per
// frame of detect() (letterbox, forward pass, decoding, NMS) over N frames after one warm-up.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "tool_common.h"
#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/perception/boll_perception.h"
#include "cotton_rover/perception/darknet_io.h"
#include "cotton_rover/perception/detector.h"

using namespace cotton_rover::perception;

namespace {

using cotton_rover::tools::msSince;

int usage(const std::string& error) {
  if (!error.empty()) std::cerr << "benchmark_detection: " << error << "\n";
  std::cerr << "usage: benchmark_detection --model PREFIX | --config YAML [--model PREFIX]\n"
               "           [--frames N] [--width W --height H] [--input WxH]\n"
               "           [--resize letterbox|stretch] [--threads N] [--name LABEL] [--json OUT]\n"
               "  PREFIX.cfg + PREFIX.weights (+ PREFIX.names when present); --config: the detector\n"
               "  settings of a boll_detector config (model paths relative to the package\n"
               "  directory); threads default 1.\n";
  return 2;
}

/// A canopy-like synthetic frame: brown noise, green blobs, white discs (bolls).
cv::Mat syntheticFrame(cv::Size size, uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat img(size, CV_8UC3);
  rng.fill(img, cv::RNG::NORMAL, cv::Scalar(72, 98, 128), cv::Scalar(20, 20, 20));
  for (int i = 0; i < 25; ++i)
    cv::ellipse(img, cv::Point(rng.uniform(0, size.width), rng.uniform(0, size.height)),
                cv::Size(rng.uniform(30, 90), rng.uniform(20, 60)), rng.uniform(0, 180), 0, 360,
                cv::Scalar(40, rng.uniform(100, 140), 52), cv::FILLED);
  for (int i = 0; i < 12; ++i)
    cv::circle(img, cv::Point(rng.uniform(0, size.width), rng.uniform(0, size.height)), rng.uniform(15, 38),
               cv::Scalar(230, 238, 242), cv::FILLED, cv::LINE_AA);
  return img;
}

/// Nearest-rank percentile of sorted values.
double percentile(const std::vector<double>& sorted, double q) {
  const size_t rank = static_cast<size_t>(std::ceil(q * sorted.size()));
  return sorted[std::min(sorted.size() - 1, rank == 0 ? 0 : rank - 1)];
}

std::string resolved(const std::string& path) {
  return cotton_rover::tools::exists(path) ? path : resolvePath(path, COTTON_ROVER_SOURCE_DIR);
}

}  // namespace

int main(int argc, char** argv) {
  std::string model, config, json, name, resize;
  int frames = 50, width = 1280, height = 720, threads = 1, in_w = 0, in_h = 0;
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
      if (a == "--model") ok = value(model);
      else if (a == "--config") ok = value(config);
      else if (a == "--name") ok = value(name);
      else if (a == "--json") ok = value(json);
      else if (a == "--resize") ok = value(resize);
      else if (a == "--frames") { ok = value(v); if (ok) frames = std::stoi(v); }
      else if (a == "--width") { ok = value(v); if (ok) width = std::stoi(v); }
      else if (a == "--height") { ok = value(v); if (ok) height = std::stoi(v); }
      else if (a == "--threads") { ok = value(v); if (ok) threads = std::stoi(v); }
      else if (a == "--input") {
        ok = value(v);
        if (ok && std::sscanf(v.c_str(), "%dx%d", &in_w, &in_h) != 2) return usage("--input must be WxH");
      } else if (a == "-h" || a == "--help") return usage("");
      else return usage("unknown argument " + a);
    } catch (const std::exception&) {
      return usage("bad number for " + a);
    }
    if (!ok) return usage(a + " needs a value");
  }
  if (model.empty() && config.empty()) return usage("--model or --config is required");
  if (!resize.empty() && resize != "letterbox" && resize != "stretch")
    return usage("--resize must be letterbox or stretch");
  if (frames < 1 || width < 16 || height < 16 || threads < 0)
    return usage("bad --frames/--width/--height/--threads");
  if (threads > 0) cv::setNumThreads(threads);

  DetectorParams p;
  if (!config.empty()) {
    BollPerceptionParams all;
    try {
      const auto errors = cotton_rover::common::loadParams(
          cotton_rover::common::YamlParamReader::fromFile(resolved(config)), all);
      if (!errors.empty()) {
        std::cerr << "benchmark_detection: bad config " << config << ":\n"
                  << cotton_rover::common::joinErrors(errors) << "\n";
        return 1;
      }
    } catch (const std::exception& e) {
      std::cerr << "benchmark_detection: " << e.what() << "\n";
      return 1;
    }
    p = resolveModelPaths(all.detector, COTTON_ROVER_SOURCE_DIR);
  }
  if (!model.empty()) {
    const std::string prefix = cotton_rover::tools::exists(model + ".cfg") ? model : resolved(model);
    p.model_cfg = prefix + ".cfg";
    p.model_weights = prefix + ".weights";
    p.class_names = std::ifstream(prefix + ".names") ? prefix + ".names" : "";
  }
  if (!resize.empty()) p.resize_mode = resize;
  if (in_w > 0) p.input_width = in_w;
  if (in_h > 0) p.input_height = in_h;
  if (name.empty()) name = model.empty() ? config : model;
  const auto t_load = std::chrono::steady_clock::now();
  std::unique_ptr<Detector> det;
  try {
    det.reset(new Detector(p));
  } catch (const std::exception& e) {
    std::cerr << "benchmark_detection: " << e.what() << "\n";
    return 1;
  }
  const double load_ms = msSince(t_load);

  std::vector<cv::Mat> images;
  for (int i = 0; i < std::min(frames, 8); ++i)
    images.push_back(syntheticFrame(cv::Size(width, height), 100 + i));
  const auto t_first = std::chrono::steady_clock::now();
  size_t detections = det->detect(images[0]).size();
  const double first_ms = msSince(t_first);
  std::vector<double> ms;
  for (int k = 0; k < frames; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    detections += det->detect(images[k % images.size()]).size();
    ms.push_back(msSince(t0));
  }
  double mean = 0.0;
  for (const double m : ms) mean += m;
  mean /= ms.size();
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted.size() % 2 ? sorted[sorted.size() / 2]
                                          : 0.5 * (sorted[sorted.size() / 2 - 1] + sorted[sorted.size() / 2]);
  const double p90 = percentile(sorted, 0.90), p95 = percentile(sorted, 0.95);
  const DarknetCfgInfo info = readDarknetCfg(p.model_cfg);
  const int64_t weights_bytes = static_cast<int64_t>(std::ifstream(p.model_weights, std::ios::binary | std::ios::ate).tellg());

  std::cout << "model " << name << ": " << p.model_cfg << " (network input " << det->inputSize().width << "x"
            << det->inputSize().height << ", " << p.resize_mode << ", " << det->passesDescription() << ", "
            << det->backendDescription()
            << ", OpenCV threads " << cv::getNumThreads() << ")\n"
            << "parameters " << info.parameters << ", weights " << weights_bytes / 1e6 << " MB\n"
            << "load " << load_ms << " ms (includes one forward pass), first frame " << first_ms << " ms\n"
            << "detect() on " << frames << " synthetic " << width << "x" << height << " frames: mean " << mean
            << " ms, median " << median << " ms, p90 " << p90 << " ms, p95 " << p95 << " ms per frame\n";
  if (!json.empty()) {
    using cotton_rover::tools::jsonString;
    std::ofstream out(json);
    out << "{\n  \"name\": " << jsonString(name) << ",\n  \"model\": " << jsonString(p.model_cfg)
        << ",\n  \"config\": " << (config.empty() ? "null" : jsonString(config))
        << ",\n  \"input_width\": " << det->inputSize().width
        << ",\n  \"input_height\": " << det->inputSize().height
        << ",\n  \"passes\": " << det->passes().size() << ",\n  \"parameters\": " << info.parameters
        << ",\n  \"weights_bytes\": " << weights_bytes << ",\n  \"classes\": " << det->classNames().size()
        << ",\n  \"threads\": " << cv::getNumThreads() << ",\n  \"frame_width\": " << width
        << ",\n  \"frame_height\": " << height << ",\n  \"frames\": " << frames
        << ",\n  \"load_ms\": " << load_ms << ",\n  \"first_frame_ms\": " << first_ms
        << ",\n  \"ms_per_frame\": " << mean << ",\n  \"median_ms\": " << median << ",\n  \"p90_ms\": " << p90
        << ",\n  \"p95_ms\": " << p95 << ",\n  \"detections\": " << detections << "\n}\n";
    if (!out) {
      std::cerr << "benchmark_detection: cannot write " << json << "\n";
      return 1;
    }
  }
  return 0;
}
