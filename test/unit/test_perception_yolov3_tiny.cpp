// The Detector runs a COCO-style YOLOv3-tiny graph: the darknet yolov3-tiny.cfg layer layout
// (six 2x2 max-pools, the last with stride 1, which darknet pads to keep 13x13; route -4;
// upsample; route -1,8; two [yolo] heads with masks 3,4,5 and 0,1,2 over nine anchors), 416x416
// input, 80 classes - with narrow layers and weights made here, since the real 34 MB weights
// cannot be committed.  The last convolution of each head has zero kernels and fixed biases, so
// every cell predicts a known box and class, and the decoded outputs can be checked exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <tuple>

#include "cotton_rover/perception/darknet_io.h"
#include "cotton_rover/perception/detector.h"

using namespace cotton_rover::perception;

namespace {

constexpr int kClasses = 80, kHeadFilters = 3 * (5 + kClasses);  // 255, as in yolov3-tiny.cfg
constexpr int kClass = 17;                                       // the class every cell predicts
const int kAnchors[6][2] = {{10, 14}, {23, 27}, {37, 58}, {81, 82}, {135, 169}, {344, 319}};

struct Conv {
  int filters, size, in;
  bool bn;
};

std::string conv(const Conv& c) {
  std::ostringstream s;
  s << "[convolutional]\n" << (c.bn ? "batch_normalize=1\n" : "") << "filters=" << c.filters
    << "\nsize=" << c.size << "\nstride=1\npad=1\nactivation=" << (c.bn ? "leaky" : "linear") << "\n\n";
  return s.str();
}

std::string maxpool(int stride) {
  return "[maxpool]\nsize=2\nstride=" + std::to_string(stride) + "\n\n";
}

std::string yolo(const char* mask) {
  return std::string("[yolo]\nmask = ") + mask +
         "\nanchors = 10,14,  23,27,  37,58,  81,82,  135,169,  344,319\nclasses=80\nnum=6\n"
         "jitter=.3\nignore_thresh = .7\ntruth_thresh = 1\nrandom=1\n\n";
}

// yolov3-tiny.cfg's sections in order, narrower (darknet: 16 32 64 128 256 512 1024 256 512 255;
// 128 256 255).  Layer indices as in the original: conv 8 feeds route -1,8; conv 13 route -4.
const Conv kConvs[] = {
    {4, 3, 3, true},   {4, 3, 4, true},  {8, 3, 4, true},  {8, 3, 8, true},  {8, 3, 8, true},
    {8, 3, 8, true},   {8, 3, 8, true},  {8, 1, 8, true},  {8, 3, 8, true},  {kHeadFilters, 1, 8, false},
    {4, 1, 8, true},   {8, 3, 12, true}, {kHeadFilters, 1, 8, false}};

std::string cfgText() {
  std::string s = "[net]\nbatch=1\nsubdivisions=1\nwidth=416\nheight=416\nchannels=3\n\n";
  s += conv(kConvs[0]) + maxpool(2);   // 0, 1
  s += conv(kConvs[1]) + maxpool(2);   // 2, 3
  s += conv(kConvs[2]) + maxpool(2);   // 4, 5
  s += conv(kConvs[3]) + maxpool(2);   // 6, 7
  s += conv(kConvs[4]) + maxpool(2);   // 8, 9
  s += conv(kConvs[5]) + maxpool(1);   // 10, 11: size 2 stride 1
  s += conv(kConvs[6]) + conv(kConvs[7]) + conv(kConvs[8]) + conv(kConvs[9]);  // 12-15
  s += yolo("3,4,5");                  // 16
  s += "[route]\nlayers = -4\n\n";     // 17 -> 13
  s += conv(kConvs[10]);               // 18
  s += "[upsample]\nstride=2\n\n";     // 19
  s += "[route]\nlayers = -1, 8\n\n";  // 20: 4 + 8 channels
  s += conv(kConvs[11]) + conv(kConvs[12]);  // 21, 22
  s += yolo("0,1,2");                  // 23
  return s;
}

/// Per head filter: tx = ty = tw = th = 0, objectness and class kClass logit +5, others -5.
float headBias(int filter) {
  const int k = filter % (5 + kClasses);
  if (k < 4) return 0.0f;
  if (k == 4) return 5.0f;
  return k - 5 == kClass ? 5.0f : -5.0f;
}

std::string writeModel() {
  const std::string prefix = testing::TempDir() + "yolov3_tiny_layout";
  std::ofstream(prefix + ".cfg") << cfgText();
  std::ofstream names(prefix + ".names");
  for (int c = 0; c < kClasses; ++c) names << "class_" << c << "\n";
  names.close();
  std::vector<DarknetConvWeights> layers;
  uint32_t state = 12345;
  auto rnd = [&state] {  // small deterministic values
    state = state * 1664525u + 1013904223u;
    return (static_cast<float>(state >> 8) / 16777216.0f - 0.5f) * 0.2f;
  };
  for (const Conv& c : kConvs) {
    DarknetConvWeights w;
    const bool head = c.filters == kHeadFilters;
    for (int f = 0; f < c.filters; ++f) {
      w.bias.push_back(head ? headBias(f) : rnd());
      if (c.bn) {
        w.bn_scale.push_back(1.0f + rnd());
        w.bn_mean.push_back(rnd());
        w.bn_var.push_back(1.0f + std::fabs(rnd()));
      }
    }
    w.kernel.resize(static_cast<size_t>(c.filters) * c.in * c.size * c.size);
    for (float& k : w.kernel) k = head ? 0.0f : rnd();
    layers.push_back(w);
  }
  EXPECT_TRUE(writeDarknetWeightsFile(prefix + ".weights", layers));
  return prefix;
}

double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

}  // namespace

TEST(DetectorYolov3Tiny, CocoLayoutLoadsAndDecodesBothHeads) {
  const std::string prefix = writeModel();
  const DarknetCfgInfo info = readDarknetCfg(prefix + ".cfg");
  EXPECT_EQ(info.convolutional_layers, 13);
  EXPECT_EQ(info.yolo_classes, (std::vector<int>{80, 80}));
  DetectorParams p;
  p.model_cfg = prefix + ".cfg";
  p.model_weights = prefix + ".weights";
  p.class_names = prefix + ".names";
  p.confidence_threshold = 0.5;
  Detector det(p);  // also checks the .weights size against the cfg (route channel sums)
  EXPECT_EQ(det.inputSize(), cv::Size(416, 416));
  EXPECT_EQ(det.classNames().size(), 80u);

  const cv::Mat frame(720, 1280, CV_8UC3, cv::Scalar(60, 110, 90));
  Letterbox lb;
  const std::vector<cv::Mat> outs = det.forward(frame, &lb);
  ASSERT_EQ(outs.size(), 2u);
  const double score = sigmoid(5.0) * sigmoid(5.0);
  for (const cv::Mat& out : outs) {
    ASSERT_EQ(out.cols, 5 + kClasses);
    // 13x13 (stride 32: the stride-1 max-pool kept the size) or 26x26 (upsampled), 3 anchors.
    const int grid = out.rows == 13 * 13 * 3 ? 13 : 26;
    ASSERT_EQ(out.rows, grid * grid * 3) << "unexpected head size";
    const int first_anchor = grid == 13 ? 3 : 0;
    for (const auto& [x, y, a] : {std::tuple<int, int, int>{0, 0, 0}, {5, 7, 1}, {grid - 1, grid - 1, 2}}) {
      const float* row = out.ptr<float>((y * grid + x) * 3 + a);
      EXPECT_NEAR(row[0], (x + 0.5) / grid, 1e-5);
      EXPECT_NEAR(row[1], (y + 0.5) / grid, 1e-5);
      EXPECT_NEAR(row[2], kAnchors[first_anchor + a][0] / 416.0, 1e-5);
      EXPECT_NEAR(row[3], kAnchors[first_anchor + a][1] / 416.0, 1e-5);
      EXPECT_NEAR(row[4], sigmoid(5.0), 1e-5);
      EXPECT_NEAR(row[5 + kClass], score, 1e-5);
      EXPECT_EQ(row[5], 0.0f);  // below the [yolo] default thresh 0.2: zeroed by OpenCV
    }
  }

  // detect(): every box is class 17 at that score, inside the 1280x720 frame (letterboxed to
  // 416x234 with grey bands).
  const auto dets = det.detect(frame);
  ASSERT_FALSE(dets.empty());
  for (const Detection& d : dets) {
    EXPECT_EQ(d.class_id, kClass);
    EXPECT_NEAR(d.confidence, score, 1e-5);
    EXPECT_GE(d.box.x, 0.0);
    EXPECT_GE(d.box.y, 0.0);
    EXPECT_LE(d.box.br().x, 1280.0 + 1e-6);
    EXPECT_LE(d.box.br().y, 720.0 + 1e-6);
  }
  // Reporting only other classes: nothing scores.
  p.classes = {0, 74};
  Detector only(p);
  EXPECT_TRUE(only.detect(frame, 0.01).empty());
}
