#pragma once
/// @file detector.h
/// Boll detector: any YOLOv3-family darknet model (YOLOv3, YOLOv3-tiny, ours) run through
/// OpenCV DNN.  The frame is fitted into the network input (letterbox by default), every
/// unconnected output layer is decoded (score = objectness x class probability, as OpenCV's
/// region layer outputs it), boxes are mapped back to the frame and suppressed class-aware.
///
/// Note: OpenCV zeroes scores below the `thresh` of each [yolo] section of the cfg (default
/// 0.2), so a confidence threshold below that has no effect unless the cfg lowers `thresh`.

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "cotton_rover/common/params.h"
#include "cotton_rover/perception/letterbox.h"
#include "cotton_rover/perception/nms.h"

namespace cotton_rover {
namespace perception {

/// Detector settings (group "detector" of config/boll_detector.yaml).
struct DetectorParams {
  std::string model_cfg = "config/models/boll_tiny.cfg";          ///< darknet cfg
  std::string model_weights = "config/models/boll_tiny.weights";  ///< darknet weights
  std::string class_names = "config/models/boll_tiny.names";      ///< one name per line
  std::string backend = "default";    ///< default | opencv | cuda
  std::string target = "cpu";         ///< cpu | cuda | cuda_fp16
  double confidence_threshold = 0.5;  ///< keep detections scoring at least this
  double nms_threshold = 0.45;        ///< IoU above which the weaker box of a class is dropped
  std::string resize_mode = "letterbox";  ///< letterbox | stretch
  int input_width = 0;                ///< [px] network input; 0 = the cfg's [net] width
  int input_height = 0;               ///< [px] 0 = the cfg's [net] height
  std::vector<double> classes;        ///< class ids to keep; empty = all
  bool flip_pass = false;             ///< also run the mirrored frame and fuse (fusePasses)
  std::vector<double> extra_input_widths;  ///< [px] further passes at these input widths
  double fusion_iou = 0.55;           ///< IoU at which boxes of two passes are one object
  double fusion_power = 1.0;          ///< exponent of the power mean of the passes' scores (fusePasses)
  double box_voting_iou = 0.0;        ///< 0 = off; else kept boxes are voted (voteBoxes) at this IoU

  template <class V>
  void visit(V& v) {
    v.text("model_cfg", model_cfg, {},
           "darknet .cfg; a relative path is relative to the package directory");
    v.text("model_weights", model_weights, {},
           "darknet .weights; a relative path is relative to the package directory");
    v.text("class_names", class_names, {},
           ".names file, one class per line; a relative path is relative to the package directory");
    v.text("backend", backend, {"default", "opencv", "cuda"},
           "OpenCV DNN backend (cuda needs an OpenCV built with CUDA, e.g. the Jetson's; "
           "without it the CPU is used)");
    v.text("target", target, {"cpu", "cuda", "cuda_fp16"}, "OpenCV DNN target device");
    v.number("confidence_threshold", confidence_threshold, 0.0, 1.0, "1",
             "keep detections with objectness x class probability at least this");
    v.number("nms_threshold", nms_threshold, 0.0, 1.0, "1",
             "IoU above which the lower-scoring box of the same class is suppressed");
    v.text("resize_mode", resize_mode, {"letterbox", "stretch"},
           "fit the frame into the network input keeping its aspect ratio (padding) or stretched");
    v.integer("input_width", input_width, 0, 4096, "px",
              "network input width, a multiple of 32; 0 = the cfg's [net] width");
    v.integer("input_height", input_height, 0, 4096, "px",
              "network input height, a multiple of 32; 0 = the cfg's [net] height");
    v.numbers("classes", classes, 0, 0.0, 9999.0, "class id",
              "class ids to report; empty = every class");
    v.flag("flip_pass", flip_pass,
           "test-time augmentation: also run the horizontally mirrored frame (at every input "
           "size) and fuse the passes");
    v.numbers("extra_input_widths", extra_input_widths, 0, 32.0, 4096.0, "px",
              "test-time augmentation: further passes at these input widths (multiples of 32; "
              "the height scaled alike, rounded to a multiple of 32); empty = none");
    v.number("fusion_iou", fusion_iou, 0.05, 1.0, "1",
             "with several passes: boxes of two passes overlapping at least this are one object "
             "(its score is the mean over the passes, or their power mean with fusion_power < 1; 0 "
             "for a pass that missed it)");
    v.number("fusion_power", fusion_power, 0.1, 1.0, "1",
             "with several passes: exponent of the power mean that fuses the passes' scores; "
             "1 = arithmetic mean, lower = passes that disagree score less than their mean");
    v.number("box_voting_iou", box_voting_iou, 0.0, 1.0, "1",
             "0 = off; else each box kept by NMS becomes the score-weighted mean of the candidate "
             "boxes (down to a score of 0.005) overlapping it at least this much");
  }
  /// Range checks, plus input sizes that are multiples of 32 and whole class ids.
  std::vector<std::string> validate() const;
};

/// `path` when absolute or when `base_dir` is empty, else base_dir/path.
std::string resolvePath(const std::string& path, const std::string& base_dir);

/// `params` with its three model paths resolved against `base_dir` (the package directory).
DetectorParams resolveModelPaths(const DetectorParams& params, const std::string& base_dir);

/// The detector.  Not thread-safe (one forward pass at a time).
class Detector {
 public:
  /// Loads the model; throws std::runtime_error naming the files when it cannot (missing file,
  /// unparsable cfg, a .weights size other than the cfg's layers need, .names not matching the
  /// cfg's classes, bad params, a network that does not run at its input size).
  explicit Detector(const DetectorParams& params);
  ~Detector();
  Detector(const Detector&) = delete;
  Detector& operator=(const Detector&) = delete;

  /// Detections in image pixels, best first, at the configured confidence threshold.  Empty for
  /// an empty image or a depth other than 8 bit; 1- and 4-channel images are converted.  With
  /// several passes (flip_pass, extra_input_widths) the passes' fusion (fusePasses in nms.h).
  std::vector<Detection> detect(const cv::Mat& bgr);
  /// Same with another confidence threshold (evaluation: AP needs low-scoring boxes too).
  std::vector<Detection> detect(const cv::Mat& bgr, double confidence_threshold);

  /// Raw output blobs of the unconnected output layers for `bgr` (rows: cx, cy, w, h normalised
  /// to the network input, objectness, per-class scores).  `lb` receives the fitting used.
  std::vector<cv::Mat> forward(const cv::Mat& bgr, Letterbox* lb = nullptr);
  /// Same at another input size (a multiple of 32).
  std::vector<cv::Mat> forward(const cv::Mat& bgr, cv::Size input, Letterbox* lb);

  cv::Size inputSize() const { return input_size_; }
  /// Every pass detect() runs: input size and mirroring (one entry without test-time
  /// augmentation).
  struct Pass {
    cv::Size input;
    bool mirrored = false;
  };
  const std::vector<Pass>& passes() const { return passes_; }
  /// "1 pass", or "4 passes fused: 896x896, 896x896 mirrored, 608x608, 608x608 mirrored", then
  /// ", box voting at IoU 0.50" when box_voting_iou is set.
  std::string passesDescription() const;
  const std::vector<std::string>& classNames() const { return class_names_; }
  /// Name of a class id ("class_<id>" when unknown).
  std::string className(int class_id) const;
  const DetectorParams& params() const { return params_; }
  /// Human-readable backend / target in use, including a fallback to the CPU when the
  /// requested backend is not available in this OpenCV build.
  const std::string& backendDescription() const { return backend_description_; }

 private:
  struct Impl;  // the cv::dnn::Net (keeps opencv2/dnn.hpp out of this header)
  DetectorParams params_;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> class_names_;
  std::vector<bool> keep_class_;  // empty = keep all
  cv::Size input_size_;
  std::vector<Pass> passes_;
  std::string backend_description_;

  // One pass: decoded, mapped to `bgr`'s pixels, suppressed.
  std::vector<Detection> detectPass(const cv::Mat& bgr, const Pass& pass, double confidence_threshold);
};

}  // namespace perception
}  // namespace cotton_rover
