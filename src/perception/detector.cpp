// YOLOv3-family darknet detector over OpenCV DNN (see detector.h).
#include "cotton_rover/perception/detector.h"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "cotton_rover/perception/darknet_io.h"

namespace cotton_rover {
namespace perception {

struct Detector::Impl {
  cv::dnn::Net net;
  std::vector<std::string> out_names;
};

std::vector<std::string> DetectorParams::validate() const {
  std::vector<std::string> errors = common::validateParams(*this);
  if (input_width % 32 != 0)
    errors.push_back("input_width = " + std::to_string(input_width) +
                     " is not a multiple of 32 (0 = from the cfg)");
  if (input_height % 32 != 0)
    errors.push_back("input_height = " + std::to_string(input_height) +
                     " is not a multiple of 32 (0 = from the cfg)");
  for (size_t i = 0; i < extra_input_widths.size(); ++i)
    if (std::isfinite(extra_input_widths[i]) &&
        std::fmod(extra_input_widths[i], 32.0) != 0.0)
      errors.push_back("extra_input_widths[" + std::to_string(i) + "] = " +
                       std::to_string(extra_input_widths[i]) + " is not a multiple of 32");
  for (size_t i = 0; i < classes.size(); ++i)
    if (std::isfinite(classes[i]) && classes[i] != std::floor(classes[i]))
      errors.push_back("classes[" + std::to_string(i) + "] = " + std::to_string(classes[i]) +
                       " is not a whole class id");
  return errors;
}

std::string resolvePath(const std::string& path, const std::string& base_dir) {
  if (path.empty() || path.front() == '/' || base_dir.empty()) return path;
  return base_dir.back() == '/' ? base_dir + path : base_dir + "/" + path;
}

DetectorParams resolveModelPaths(const DetectorParams& params, const std::string& base_dir) {
  DetectorParams p = params;
  p.model_cfg = resolvePath(p.model_cfg, base_dir);
  p.model_weights = resolvePath(p.model_weights, base_dir);
  p.class_names = resolvePath(p.class_names, base_dir);
  return p;
}

namespace {

// [1] The weakest box kept for the fusion of several passes (each pass keeps its boxes down to
// this score) and for box voting (candidates down to it vote), whatever the confidence asked
// for: evaluate_detection runs at this floor and filters, so its figures are the node's.
constexpr double kWeakFloor = 0.005;

void requireReadable(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(std::string("Detector: cannot open ") + what + " '" + path + "'");
}

int backendId(const std::string& b) {
  if (b == "opencv") return cv::dnn::DNN_BACKEND_OPENCV;
  if (b == "cuda") return cv::dnn::DNN_BACKEND_CUDA;
  return cv::dnn::DNN_BACKEND_DEFAULT;
}
int targetId(const std::string& t) {
  if (t == "cuda") return cv::dnn::DNN_TARGET_CUDA;
  if (t == "cuda_fp16") return cv::dnn::DNN_TARGET_CUDA_FP16;
  return cv::dnn::DNN_TARGET_CPU;
}

}  // namespace

Detector::Detector(const DetectorParams& params) : params_(params), impl_(new Impl) {
  const auto errors = params.validate();
  if (!errors.empty()) throw std::runtime_error("Detector: bad parameters: " + common::joinErrors(errors));
  requireReadable(params.model_cfg, "model cfg");
  requireReadable(params.model_weights, "model weights");
  const DarknetCfgInfo info = readDarknetCfg(params.model_cfg);
  const std::string files = "'" + params.model_cfg + "' + '" + params.model_weights + "'";
  // OpenCV reads a .weights file of the wrong size without noticing; check it first.
  if (info.weight_floats >= 0) {
    std::ifstream w(params.model_weights, std::ios::binary | std::ios::ate);
    const int64_t bytes = static_cast<int64_t>(w.tellg());
    const int64_t need = darknetWeightsHeaderBytes(params.model_weights) + 4 * info.weight_floats;
    if (bytes != need)
      throw std::runtime_error("Detector: '" + params.model_weights + "' has " + std::to_string(bytes) +
                               " bytes, '" + params.model_cfg + "' needs " + std::to_string(need) +
                               " (weights and cfg do not belong together)");
  }
  try {
    impl_->net = cv::dnn::readNetFromDarknet(params.model_cfg, params.model_weights);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("Detector: cannot load darknet model " + files + ": " + e.what());
  }
  if (impl_->net.empty()) throw std::runtime_error("Detector: empty network from " + files);
  impl_->out_names = impl_->net.getUnconnectedOutLayersNames();
  if (impl_->out_names.empty()) throw std::runtime_error("Detector: no output layers in " + files);

  input_size_ = cv::Size(params.input_width > 0 ? params.input_width : info.width,
                         params.input_height > 0 ? params.input_height : info.height);
  if (input_size_.width <= 0 || input_size_.height <= 0)
    throw std::runtime_error("Detector: no [net] width/height in '" + params.model_cfg +
                             "' and none configured");

  // The passes: the configured input, then each extra width (height scaled alike), each also
  // mirrored with flip_pass.
  std::vector<cv::Size> sizes{input_size_};
  for (const double w : params.extra_input_widths) {
    const int width = static_cast<int>(w);
    const double h = input_size_.height * (w / input_size_.width);
    const int height = std::max(32, static_cast<int>(std::lround(h / 32.0)) * 32);
    sizes.emplace_back(width, height);
  }
  for (const cv::Size& size : sizes) {
    passes_.push_back({size, false});
    if (params.flip_pass) passes_.push_back({size, true});
  }

  if (!params.class_names.empty()) {
    class_names_ = readClassNames(params.class_names);
    for (const int c : info.yolo_classes)
      if (c != static_cast<int>(class_names_.size()))
        throw std::runtime_error("Detector: '" + params.class_names + "' lists " +
                                 std::to_string(class_names_.size()) + " classes but '" +
                                 params.model_cfg + "' has classes=" + std::to_string(c));
  }
  if (!params.classes.empty()) {
    int n = 0;
    for (const double c : params.classes) n = std::max(n, static_cast<int>(c) + 1);
    keep_class_.assign(n, false);
    for (const double c : params.classes) keep_class_[static_cast<int>(c)] = true;
  }

  // Backend / target, falling back to the CPU when this OpenCV build lacks the requested one.
  const int want_backend = backendId(params.backend), want_target = targetId(params.target);
  bool available = want_backend == cv::dnn::DNN_BACKEND_DEFAULT && want_target == cv::dnn::DNN_TARGET_CPU;
  for (const auto& bt : cv::dnn::getAvailableBackends())
    if ((want_backend == cv::dnn::DNN_BACKEND_DEFAULT || bt.first == want_backend) &&
        bt.second == want_target)
      available = true;
  if (available) {
    impl_->net.setPreferableBackend(want_backend);
    impl_->net.setPreferableTarget(want_target);
    backend_description_ = params.backend + "/" + params.target;
  } else {
    impl_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    impl_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
    backend_description_ = "opencv/cpu (requested " + params.backend + "/" + params.target +
                           " is not available in this OpenCV build)";
  }

  // One forward pass per input size now (a mirrored pass runs at its size too): a cfg/weights
  // mismatch or an unsupported layer fails here, at load, instead of on the first frame.
  for (const cv::Size& size : sizes) {
    try {
      cv::Mat probe(size, CV_8UC3, cv::Scalar::all(127));
      forward(probe, size, nullptr);
    } catch (const cv::Exception& e) {
      throw std::runtime_error("Detector: model " + files + " does not run at " +
                               std::to_string(size.width) + "x" + std::to_string(size.height) +
                               ": " + e.what());
    }
  }
}

Detector::~Detector() = default;

std::string Detector::passesDescription() const {
  std::string text;
  if (passes_.size() == 1) {
    text = "1 pass";
  } else {
    text = std::to_string(passes_.size()) + " passes fused:";
    for (size_t i = 0; i < passes_.size(); ++i)
      text += (i ? ", " : " ") + std::to_string(passes_[i].input.width) + "x" +
              std::to_string(passes_[i].input.height) + (passes_[i].mirrored ? " mirrored" : "");
    if (params_.fusion_power != 1.0) {
      char buf[48];
      std::snprintf(buf, sizeof buf, " (scores: power mean, exponent %.2f)", params_.fusion_power);
      text += buf;
    }
  }
  if (params_.box_voting_iou > 0.0) {
    char buf[48];
    std::snprintf(buf, sizeof buf, ", box voting at IoU %.2f", params_.box_voting_iou);
    text += buf;
  }
  return text;
}

std::string Detector::className(int class_id) const {
  if (class_id >= 0 && class_id < static_cast<int>(class_names_.size())) return class_names_[class_id];
  return "class_" + std::to_string(class_id);
}

std::vector<cv::Mat> Detector::forward(const cv::Mat& image, Letterbox* lb_out) {
  return forward(image, input_size_, lb_out);
}

std::vector<cv::Mat> Detector::forward(const cv::Mat& image, cv::Size input_size, Letterbox* lb_out) {
  std::vector<cv::Mat> outs;
  if (image.empty() || image.depth() != CV_8U) return outs;
  cv::Mat bgr;
  if (image.channels() == 3) bgr = image;
  else if (image.channels() == 1) cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  else if (image.channels() == 4) cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
  else return outs;
  const Letterbox lb = computeResize(bgr.size(), input_size, params_.resize_mode);
  const cv::Mat input = applyLetterbox(bgr, lb);
  if (input.empty()) return outs;
  const cv::Mat blob = cv::dnn::blobFromImage(input, 1.0 / 255.0, cv::Size(), cv::Scalar(),
                                              /*swapRB=*/true, /*crop=*/false);
  impl_->net.setInput(blob);
  impl_->net.forward(outs, impl_->out_names);
  if (lb_out) *lb_out = lb;
  return outs;
}

std::vector<Detection> Detector::detect(const cv::Mat& bgr) {
  return detect(bgr, params_.confidence_threshold);
}

std::vector<Detection> Detector::detect(const cv::Mat& bgr, double confidence_threshold) {
  if (passes_.size() == 1) return detectPass(bgr, passes_.front(), confidence_threshold);
  // Each pass keeps its weak boxes too: a box another pass is sure of gets their mean.
  const double pass_floor = std::min(confidence_threshold, kWeakFloor);
  std::vector<std::vector<Detection>> per_pass;
  for (const Pass& pass : passes_) per_pass.push_back(detectPass(bgr, pass, pass_floor));
  return fusePasses(per_pass, params_.nms_threshold, params_.fusion_iou, confidence_threshold,
                    params_.fusion_power);
}

std::vector<Detection> Detector::detectPass(const cv::Mat& frame, const Pass& pass,
                                            double confidence_threshold) {
  cv::Mat mirrored;
  if (pass.mirrored && !frame.empty()) cv::flip(frame, mirrored, 1);
  const cv::Mat& bgr = pass.mirrored ? mirrored : frame;
  Letterbox lb;
  const std::vector<cv::Mat> outs = forward(bgr, pass.input, &lb);
  std::vector<Detection> candidates;
  const bool voting = params_.box_voting_iou > 0.0;
  const double candidate_floor = voting ? std::min(confidence_threshold, kWeakFloor) : confidence_threshold;
  const double nw = pass.input.width, nh = pass.input.height;
  for (const cv::Mat& out : outs) {
    if (out.dims != 2 || out.type() != CV_32F || out.cols < 6) continue;
    const int classes = out.cols - 5;
    for (int r = 0; r < out.rows; ++r) {
      const float* row = out.ptr<float>(r);
      int best = -1;
      float score = 0.0f;
      for (int c = 0; c < classes; ++c) {
        if (!keep_class_.empty() && (c >= static_cast<int>(keep_class_.size()) || !keep_class_[c]))
          continue;
        if (row[5 + c] > score) {  // false for NaN
          score = row[5 + c];
          best = c;
        }
      }
      if (best < 0 || !(score >= candidate_floor) || !std::isfinite(score)) continue;
      const double cx = row[0] * nw, cy = row[1] * nh, w = row[2] * nw, h = row[3] * nh;
      if (!std::isfinite(cx) || !std::isfinite(cy) || !std::isfinite(w) || !std::isfinite(h) ||
          w <= 0 || h <= 0)
        continue;
      cv::Rect2d box = toImage(lb, cv::Rect2d(cx - 0.5 * w, cy - 0.5 * h, w, h));
      if (box.width <= 0 || box.height <= 0) continue;
      if (pass.mirrored) box.x = bgr.cols - box.x - box.width;
      candidates.push_back({box, std::min(1.0f, score), best});
    }
  }
  std::vector<Detection> kept = nms(candidates, params_.nms_threshold);
  if (!voting) return kept;
  kept = voteBoxes(kept, candidates, params_.box_voting_iou);
  std::vector<Detection> out;
  for (const auto& d : kept)
    if (d.confidence >= confidence_threshold) out.push_back(d);
  return out;
}

}  // namespace perception
}  // namespace cotton_rover
