// Darknet .weights round trip: a tiny cfg + weights with known values, loaded through Detector
// (cv::dnn::readNetFromDarknet); the forward pass matches the value computed by hand.  Also
// the load errors and the detector parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "cotton_rover/perception/darknet_io.h"
#include "cotton_rover/perception/detector.h"

using namespace cotton_rover::perception;

namespace {
// 64x32 input, conv 1x1 3->2 (batch-normalised, leaky), conv 1x1 2->6 (linear), one yolo head
// with one anchor and one class: the grid is the input itself (64 x 32 cells).
const char* kCfg = R"([net]
# tiny test network
width=64
height = 32
channels=3

[convolutional]
batch_normalize=1
filters=2
size=1
stride=1
pad=0
activation=leaky

[convolutional]
filters=6
size=1
stride=1
pad=0
activation=linear

[yolo]
mask = 0
anchors = 16,24
classes=1
num=1
)";

const float kK1[2][3] = {{0.5f, -0.25f, 1.0f}, {-1.0f, 0.3f, 0.2f}};  // [filter][R, G, B]
const float kBeta[2] = {0.1f, -0.2f}, kGamma[2] = {2.0f, 0.5f}, kMean[2] = {0.3f, -0.1f},
            kVar[2] = {4.0f, 0.25f};
const float kK2[6][2] = {{0.4f, -0.3f}, {-0.2f, 0.1f}, {0.3f, 0.2f},
                         {-0.1f, 0.25f}, {0.6f, 0.5f}, {0.2f, 0.4f}};
const float kB2[6] = {0.05f, -0.1f, 0.2f, 0.1f, 0.3f, 0.5f};

std::string writeModel(const std::string& stem, const std::string& names = "open_boll\n") {
  const std::string dir = testing::TempDir();
  std::ofstream(dir + stem + ".cfg") << kCfg;
  std::ofstream(dir + stem + ".names") << names;
  DarknetConvWeights l1, l2;
  l1.bias.assign(kBeta, kBeta + 2);
  l1.bn_scale.assign(kGamma, kGamma + 2);
  l1.bn_mean.assign(kMean, kMean + 2);
  l1.bn_var.assign(kVar, kVar + 2);
  for (const auto& f : kK1) l1.kernel.insert(l1.kernel.end(), f, f + 3);
  l2.bias.assign(kB2, kB2 + 6);
  for (const auto& f : kK2) l2.kernel.insert(l2.kernel.end(), f, f + 2);
  EXPECT_TRUE(writeDarknetWeightsFile(dir + stem + ".weights", {l1, l2}));
  return dir + stem;
}

DetectorParams paramsFor(const std::string& prefix) {
  DetectorParams p;
  p.model_cfg = prefix + ".cfg";
  p.model_weights = prefix + ".weights";
  p.class_names = prefix + ".names";
  p.confidence_threshold = 0.25;
  return p;
}

double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

/// The head's six raw outputs for a constant BGR colour, by hand.
std::vector<double> rawHead(double b, double g, double r) {
  const double in[3] = {r / 255.0, g / 255.0, b / 255.0};  // the blob is RGB, scaled 1/255
  double h1[2];
  for (int f = 0; f < 2; ++f) {
    double conv = 0.0;
    for (int c = 0; c < 3; ++c) conv += kK1[f][c] * in[c];
    const double bn = kGamma[f] * (conv - kMean[f]) / std::sqrt(kVar[f]) + kBeta[f];
    h1[f] = bn > 0 ? bn : 0.1 * bn;  // leaky
  }
  std::vector<double> t(6);
  for (int f = 0; f < 6; ++f) t[f] = kB2[f] + kK2[f][0] * h1[0] + kK2[f][1] * h1[1];
  return t;
}
}  // namespace

TEST(DarknetIo, CfgFactsAreParsed) {
  const DarknetCfgInfo info = parseDarknetCfg(kCfg);
  EXPECT_EQ(info.width, 64);
  EXPECT_EQ(info.height, 32);
  EXPECT_EQ(info.channels, 3);
  EXPECT_EQ(info.convolutional_layers, 2);
  EXPECT_EQ(info.yolo_classes, std::vector<int>{1});
  // conv 1: 2 x (beta, gamma, mean, var) + 2 x 3 kernel; conv 2: 6 biases + 6 x 2 kernel.
  EXPECT_EQ(info.weight_floats, 8 + 6 + 6 + 12);
  EXPECT_EQ(info.parameters, 8 + 6 + 6 + 12 - 2 * 2);  // less the running means and variances
}

TEST(Detector, WeightsRoundTripMatchesTheHandComputedForwardPass) {
  const std::string prefix = writeModel("perception_roundtrip");
  Detector det(paramsFor(prefix));
  EXPECT_EQ(det.inputSize(), cv::Size(64, 32));
  ASSERT_EQ(det.classNames().size(), 1u);
  EXPECT_EQ(det.className(0), "open_boll");

  const cv::Mat image(32, 64, CV_8UC3, cv::Scalar(50, 100, 200));  // BGR
  const auto t = rawHead(50, 100, 200);
  const double obj = sigmoid(t[4]), score = obj * sigmoid(t[5]);
  ASSERT_GT(score, 0.2) << "above the yolo layer's default thresh, else OpenCV zeroes it";

  Letterbox lb;
  const std::vector<cv::Mat> outs = det.forward(image, &lb);
  ASSERT_EQ(outs.size(), 1u);
  const cv::Mat& out = outs[0];
  ASSERT_EQ(out.rows, 64 * 32);
  ASSERT_EQ(out.cols, 6);
  for (const auto& cell : {std::pair<int, int>{0, 0}, {5, 3}, {63, 31}}) {  // (column, row)
    const float* row = out.ptr<float>(cell.second * 64 + cell.first);
    EXPECT_NEAR(row[0], (cell.first + sigmoid(t[0])) / 64.0, 1e-5);
    EXPECT_NEAR(row[1], (cell.second + sigmoid(t[1])) / 32.0, 1e-5);
    EXPECT_NEAR(row[2], std::exp(t[2]) * 16.0 / 64.0, 1e-5);
    EXPECT_NEAR(row[3], std::exp(t[3]) * 24.0 / 32.0, 1e-5);
    EXPECT_NEAR(row[4], obj, 1e-5);
    EXPECT_NEAR(row[5], score, 1e-5);
  }

  // detect() maps boxes back to the image: a frame twice the input size (letterbox scale 0.5).
  const cv::Mat big(64, 128, CV_8UC3, cv::Scalar(50, 100, 200));
  const auto dets = det.detect(big);
  ASSERT_FALSE(dets.empty());
  EXPECT_NEAR(dets[0].confidence, score, 1e-5);
  EXPECT_EQ(dets[0].class_id, 0);
  // Every cell scores the same; the first (cell 0, 0) wins, its box clipped at the image corner.
  const double w = 2.0 * std::exp(t[2]) * 16.0, h = 2.0 * std::exp(t[3]) * 24.0;
  const double cx = 2.0 * sigmoid(t[0]), cy = 2.0 * sigmoid(t[1]);
  EXPECT_NEAR(dets[0].box.x, 0.0, 1e-3);
  EXPECT_NEAR(dets[0].box.y, 0.0, 1e-3);
  EXPECT_NEAR(dets[0].box.width, cx + 0.5 * w, 1e-3);
  EXPECT_NEAR(dets[0].box.height, std::min(64.0, cy + 0.5 * h), 1e-3);
  // Above every score: nothing.
  EXPECT_TRUE(det.detect(big, std::min(1.0, score + 0.01)).empty());
  // Bad images: nothing, no throw.
  EXPECT_TRUE(det.detect(cv::Mat()).empty());
  EXPECT_TRUE(det.detect(cv::Mat(32, 64, CV_32FC3, cv::Scalar::all(0.5))).empty());
  EXPECT_NO_THROW(det.detect(cv::Mat(32, 64, CV_8UC1, cv::Scalar(90))));
}

TEST(Detector, LoadErrorsNameTheFiles) {
  const std::string prefix = writeModel("perception_errors");
  DetectorParams p = paramsFor(prefix);
  p.model_weights = prefix + ".missing.weights";
  try {
    Detector d(p);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p.model_weights), std::string::npos) << e.what();
  }
  // Truncated weights.
  p = paramsFor(prefix);
  {
    std::ifstream in(prefix + ".weights", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(prefix + ".short.weights", std::ios::binary) << bytes.substr(0, 30);
  }
  p.model_weights = prefix + ".short.weights";
  EXPECT_THROW(Detector d(p), std::runtime_error);
  // Weights of another network (one float too many).
  {
    std::ifstream in(prefix + ".weights", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(prefix + ".long.weights", std::ios::binary) << bytes << std::string(4, '\0');
  }
  p.model_weights = prefix + ".long.weights";
  try {
    Detector d(p);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("do not belong together"), std::string::npos) << e.what();
  }
  // .names that does not match the cfg's classes.
  const std::string two = writeModel("perception_names", "open_boll\nclosed_boll\n");
  try {
    Detector d(paramsFor(two));
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(".names"), std::string::npos) << e.what();
  }
}

TEST(Detector, ParamsAreChecked) {
  DetectorParams p;
  EXPECT_TRUE(p.validate().empty());
  p.input_width = 500;
  p.backend = "tensorrt";
  p.classes = {0.5};
  EXPECT_EQ(p.validate().size(), 3u);
  EXPECT_EQ(resolvePath("config/models/a.cfg", "/pkg"), "/pkg/config/models/a.cfg");
  EXPECT_EQ(resolvePath("/abs/a.cfg", "/pkg"), "/abs/a.cfg");
  EXPECT_EQ(resolveModelPaths(DetectorParams(), "/pkg/").model_weights, "/pkg/config/models/boll_tiny.weights");
}

TEST(Detector, MirroredPassFindsTheSameBollInTheFramesPixels) {
  // The 1x1 network scores each pixel by its colour alone: white 0.473, black 0.354.  One
  // white pixel at column 10 of a black frame: both passes see it, the mirrored one at column
  // 53, mapped back to column 10, so the fused object keeps the white score.  Mapped back wrongly
  // it would meet only black boxes (fused mean below the threshold) and nothing would be found.
  const std::string prefix = writeModel("perception_flip");
  DetectorParams p = paramsFor(prefix);
  p.confidence_threshold = 0.42;
  p.flip_pass = true;
  Detector det(p);
  ASSERT_EQ(det.passes().size(), 2u);
  EXPECT_FALSE(det.passes()[0].mirrored);
  EXPECT_TRUE(det.passes()[1].mirrored);
  cv::Mat frame(32, 64, CV_8UC3, cv::Scalar::all(0));
  frame.at<cv::Vec3b>(16, 30) = cv::Vec3b(255, 255, 255);
  const auto t = rawHead(255, 255, 255);
  const double white = sigmoid(t[4]) * sigmoid(t[5]);
  ASSERT_GT(white, p.confidence_threshold);
  const auto dets = det.detect(frame);
  ASSERT_EQ(dets.size(), 1u);
  EXPECT_NEAR(dets[0].confidence, white, 1e-4);
  // The passes put the centre at 30 + s and 30 + 1 - s (s = sigmoid(tx)); the fused box at the mean.
  EXPECT_NEAR(dets[0].box.x + 0.5 * dets[0].box.width, 30.5, 0.05);
  // Extra input sizes: the height follows the width's scale, each also mirrored.
  p.extra_input_widths = {128};
  Detector two_sizes(p);
  ASSERT_EQ(two_sizes.passes().size(), 4u);
  EXPECT_EQ(two_sizes.passes()[2].input, cv::Size(128, 64));
  EXPECT_EQ(two_sizes.passesDescription(), "4 passes fused: 64x32, 64x32 mirrored, 128x64, 128x64 mirrored");
  p.box_voting_iou = 0.5;  // the tools print the conditions of every figure: voting among them
  EXPECT_EQ(Detector(p).passesDescription(),
            "4 passes fused: 64x32, 64x32 mirrored, 128x64, 128x64 mirrored, box voting at IoU 0.50");
  p.fusion_power = 0.5;
  EXPECT_EQ(Detector(p).passesDescription(),
            "4 passes fused: 64x32, 64x32 mirrored, 128x64, 128x64 mirrored (scores: power mean, "
            "exponent 0.50), box voting at IoU 0.50");
  // The white pixel both passes of one size see at one score keeps it under the power mean too.
  DetectorParams flip_only = p;
  flip_only.extra_input_widths.clear();
  const auto powered = Detector(flip_only).detect(frame);
  ASSERT_EQ(powered.size(), 1u);
  EXPECT_NEAR(powered[0].confidence, white, 1e-4);
  p.extra_input_widths = {100};
  p.fusion_power = 0.0;
  EXPECT_EQ(p.validate().size(), 2u);
}
