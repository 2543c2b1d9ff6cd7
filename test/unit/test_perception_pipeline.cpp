// BollPerception on simulator frames (boxes given, no model): camera -> manipulator transform,
// 3-D position of rendered bolls, tracking while the rover moves, rejections, the debug image.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <set>

#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/perception/boll_perception.h"
#include "cotton_rover/sim/camera.h"
#include "cotton_rover/sim/field.h"

using namespace cotton_rover;
using namespace cotton_rover::perception;

namespace {
/// manipulator_link in base_link (docs/architecture.md: (0.54, 0.30, 0.27), no rotation).
Eigen::Isometry3d manipulatorInBase() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(0.54, 0.30, 0.27);
  return t;
}

/// A bare field (no rows) with the given bolls (map positions).
sim::Field sceneWith(const std::vector<Eigen::Vector3d>& positions) {
  sim::FieldParams fp;
  fp.row_count = 0;
  fp.terrain.amplitude = 0.0;
  sim::Field f(fp, {}, {}, 1);
  std::vector<sim::Boll> bolls;
  for (size_t i = 0; i < positions.size(); ++i) {
    sim::Boll b;
    b.id = static_cast<uint32_t>(i + 1);
    b.position = positions[i];
    b.diameter = 0.065;
    bolls.push_back(b);
  }
  sim::Plant p;
  p.base = Eigen::Vector3d(0.6, 0.0, 0.0);
  p.boll_end = static_cast<int>(bolls.size());
  f.setScene({p}, {}, bolls);
  return f;
}

StereoCamera cameraOf(const sim::CameraParams& c) {
  const sim::CameraInfo l = sim::makeCameraInfo(c, false), r = sim::makeCameraInfo(c, true);
  return StereoCamera::fromCameraInfo(l.K.data(), r.P.data(), l.width, l.height);
}

BollPerceptionParams simParams() {
  BollPerceptionParams p;
  p.stereo.boll_radius = 0.0217;  // the renderer draws the lint a third of the diameter above the centroid
  return p;
}

Eigen::Isometry3d baseAt(double x) {
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  b.translation().x() = x;
  return b;
}
}  // namespace

TEST(Pipeline, CameraToManipulatorTransformOfAPoint) {
  sim::CameraParams cam;
  const Eigen::Isometry3d target_from_left = manipulatorInBase().inverse() * sim::opticalInBase(cam, false);
  // A boll 1.0 m below the camera lens, 0.1 m ahead of it and 0.2 m to the left of the centre
  // line: in base_link (0.64, 0.2, 0.83).  In the left optical frame (x right, y down, z along
  // the view) relative to the left lens at (0.54, 0.06, 1.83): x = -(0.2 - 0.06), y = -0.1, z = 1.0.
  const Eigen::Vector3d in_optical(-0.14, -0.1, 1.0);
  const Eigen::Vector3d in_target = target_from_left * in_optical;
  EXPECT_NEAR(in_target.x(), 0.64 - 0.54, 1e-12);
  EXPECT_NEAR(in_target.y(), 0.2 - 0.30, 1e-12);
  EXPECT_NEAR(in_target.z(), 0.83 - 0.27, 1e-12);
}

TEST(Pipeline, RenderedBollsAreLocatedAndTrackedAsTheRoverMoves) {
  sim::CameraParams cam_params;
  cam_params.labels = true;
  cam_params.lighting = "cloud";
  const sim::StereoRenderer renderer(cam_params, 5);
  // Three open bolls at working heights (depth 0.8 - 1.4 m), two of them 10 cm apart.
  const std::vector<Eigen::Vector3d> truth = {{0.70, 0.10, 1.00}, {0.70, 0.20, 1.00}, {0.60, -0.15, 0.45}};
  const sim::Field field = sceneWith(truth);
  const StereoCamera cam = cameraOf(cam_params);
  const Eigen::Isometry3d left_in_base = sim::opticalInBase(cam_params, false);
  const Eigen::Isometry3d target_from_left = manipulatorInBase().inverse() * left_in_base;
  BollPerception perception(simParams(), nullptr);

  std::map<uint32_t, std::set<uint32_t>> ids;  // boll -> track ids
  for (int k = 0; k < 5; ++k) {
    const Eigen::Isometry3d base = baseAt(-0.08 + 0.04 * k);  // 4 cm per frame
    const sim::StereoFrame frame = renderer.render(field, base, k * 100000000LL);
    ASSERT_EQ(frame.left_labels.size(), truth.size());
    std::vector<Detection> boxes;
    for (const auto& l : frame.left_labels) boxes.push_back({l.box, 0.9f, 0});
    const FrameResult r = perception.processDetections(0.1 * k, boxes, frame.left, frame.right, cam,
                                                       base * left_in_base, target_from_left);
    ASSERT_TRUE(r.ok) << r.error;
    ASSERT_EQ(r.bolls.size(), truth.size());
    for (size_t i = 0; i < r.bolls.size(); ++i) {
      const BollResult& b = r.bolls[i];
      const uint32_t boll = frame.left_labels[i].boll_id;
      ASSERT_TRUE(b.stereo_valid) << "boll " << boll << ": " << b.stereo_reason;
      const Eigen::Vector3d in_base = truth[boll - 1] - base.translation();
      EXPECT_LT((b.position_target - manipulatorInBase().inverse() * in_base).norm(), 0.01) << "boll " << boll;
      EXPECT_LT((b.position_odom - truth[boll - 1]).norm(), 0.01) << "boll " << boll;
      EXPECT_TRUE(b.covariance_target.allFinite());
      EXPECT_GT(b.covariance_target.trace(), 0.0);
      EXPECT_EQ(b.times_seen, static_cast<uint32_t>(k + 1));
      if (k >= 2) ids[boll].insert(b.track_id);  // confirmed at the 3rd frame (min_hits)
      else EXPECT_EQ(b.track_id, 0u);
    }
  }
  std::set<uint32_t> all;
  for (const auto& [boll, set] : ids) {
    EXPECT_EQ(set.size(), 1u) << "boll " << boll << " kept one id";
    all.insert(*set.begin());
  }
  EXPECT_EQ(all.size(), truth.size()) << "three bolls, three ids";
}

TEST(Pipeline, ABollHiddenInTheRightViewIsPlacedFromTheLeftCamerasMotion) {
  sim::CameraParams cam_params;
  cam_params.labels = true;
  cam_params.lighting = "cloud";
  const sim::StereoRenderer renderer(cam_params, 5);
  const std::vector<Eigen::Vector3d> truth = {{0.70, 0.10, 1.00}, {0.60, -0.15, 0.45}};
  const sim::Field field = sceneWith(truth);
  const StereoCamera cam = cameraOf(cam_params);
  const Eigen::Isometry3d left_in_base = sim::opticalInBase(cam_params, false);
  const Eigen::Isometry3d target_from_left = manipulatorInBase().inverse() * left_in_base;
  for (const bool motion : {true, false}) {
    BollPerceptionParams params = simParams();
    params.motion.enabled = motion;
    BollPerception perception(params, nullptr);
    int placed = 0;
    uint32_t track = 0;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Isometry3d base = baseAt(-0.15 + 0.05 * k);  // 5 cm per frame
      sim::StereoFrame frame = renderer.render(field, base, k * 100000000LL);
      // A leaf in front of boll 2 in the right view only.
      for (const auto& l : frame.right_labels)
        if (l.boll_id == 2) cv::rectangle(frame.right, l.box, cv::Scalar(40, 110, 50), cv::FILLED);
      std::vector<Detection> boxes;
      for (const auto& l : frame.left_labels) boxes.push_back({l.box, 0.9f, 0});
      const FrameResult r = perception.processDetections(0.1 * k, boxes, frame.left, frame.right, cam,
                                                         base * left_in_base, target_from_left);
      ASSERT_TRUE(r.ok) << r.error;
      for (size_t i = 0; i < r.bolls.size(); ++i) {
        const BollResult& b = r.bolls[i];
        if (frame.left_labels[i].boll_id != 2) {
          EXPECT_TRUE(b.stereo_valid && !b.triangulated) << "boll 1: the stereo pair places it";
          continue;
        }
        EXPECT_FALSE(b.stereo_reason.empty()) << "the pair cannot place boll 2";
        if (!b.stereo_valid) continue;
        EXPECT_TRUE(b.triangulated);
        EXPECT_LT((b.position_odom - truth[1]).norm(), 0.02) << "frame " << k;
        const Eigen::Vector3d in_base = truth[1] - base.translation();
        EXPECT_LT((b.position_target - manipulatorInBase().inverse() * in_base).norm(), 0.02) << "frame " << k;
        ++placed;
        if (b.track_id) track = b.track_id;
      }
    }
    if (motion) {
      EXPECT_EQ(placed, 5) << "from the fourth view on (0.15 m of travel: depth std within motion/max_std)";
      EXPECT_NE(track, 0u) << "and tracked";
    } else {
      EXPECT_EQ(placed, 0) << "without motion/enabled it is never placed";
    }
  }
}

TEST(Pipeline, BadFramesAreRejected) {
  sim::CameraParams cam_params;
  const StereoCamera cam = cameraOf(cam_params);
  BollPerception perception(simParams(), nullptr);
  const cv::Mat img(720, 1280, CV_8UC3, cv::Scalar(60, 90, 120));
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  EXPECT_TRUE(perception.processDetections(1.0, {}, img, img, cam, I, I).ok);
  EXPECT_FALSE(perception.processDetections(0.5, {}, img, img, cam, I, I).ok) << "older stamp";
  EXPECT_FALSE(perception.processDetections(2.0, {}, cv::Mat(), img, cam, I, I).ok) << "empty";
  EXPECT_FALSE(perception.processDetections(2.0, {}, img, cv::Mat(360, 640, CV_8UC3), cam, I, I).ok);
  StereoCamera bad = cam;
  bad.width = 640;
  EXPECT_FALSE(perception.processDetections(2.0, {}, img, img, bad, I, I).ok) << "size mismatch";
  Eigen::Isometry3d nan = I;
  nan.translation().x() = NAN;
  EXPECT_FALSE(perception.processDetections(2.0, {}, img, img, cam, nan, I).ok);
  // A NaN box is reported without a 3-D point, not a crash.
  const FrameResult r = perception.processDetections(2.0, {{cv::Rect2d(NAN, 0, 10, 10), 0.9f, 0}}, img, img,
                                                     cam, I, I);
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.bolls.size(), 1u);
  EXPECT_FALSE(r.bolls[0].stereo_valid);
  EXPECT_EQ(r.bolls[0].track_id, 0u);
  // No detector loaded: process() reports it.
  EXPECT_FALSE(perception.process(3.0, img, img, cam, I, I).ok);
}

TEST(Pipeline, ModelLoadFailureNamesTheFile) {
  BollPerceptionParams p = simParams();
  p.detector.model_cfg = "/nonexistent/boll.cfg";
  try {
    BollPerception perception(p);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/boll.cfg"), std::string::npos) << e.what();
  }
  p = simParams();
  p.tracker.min_hits = 0;
  EXPECT_THROW(BollPerception(p, nullptr), std::runtime_error) << "bad parameters";
}

TEST(Pipeline, NearestBollIsHighlightedInTheDebugImage) {
  FrameResult r;
  r.ok = true;
  BollResult a, b, c;
  a.box = cv::Rect2d(100, 100, 40, 40);
  a.stereo_valid = true;
  a.position_target = Eigen::Vector3d(0.3, 0.0, 0.5);
  b.box = cv::Rect2d(300, 100, 40, 40);
  b.stereo_valid = true;
  b.position_target = Eigen::Vector3d(0.05, 0.0, 0.4);
  c.box = cv::Rect2d(500, 100, 40, 40);  // nearest but without a 3-D point
  c.position_target = Eigen::Vector3d::Zero();
  r.bolls = {a, b, c};
  const int nearest = nearestIndex(r, Eigen::Vector3d::Zero());
  EXPECT_EQ(nearest, 1);
  EXPECT_EQ(nearestIndex(FrameResult(), Eigen::Vector3d::Zero()), -1);
  EXPECT_EQ(nearestIndex(r, Eigen::Vector3d(NAN, 0, 0)), -1);

  const cv::Mat left(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  const cv::Mat img = drawDetections(left, r, nearest);
  ASSERT_EQ(img.size(), left.size());
  EXPECT_EQ(img.at<cv::Vec3b>(120, 100), cv::Vec3b(203, 102, 255)) << "pink box edge";
  EXPECT_EQ(img.at<cv::Vec3b>(120, 300), cv::Vec3b(255, 64, 0)) << "blue: the boll to pick";
  EXPECT_EQ(left.at<cv::Vec3b>(120, 100), cv::Vec3b(0, 0, 0)) << "input untouched";
  EXPECT_TRUE(drawDetections(cv::Mat(), r, 0).empty());
}

TEST(Pipeline, ShippedConfigHasEveryCoreKeyInRange) {
  // config/boll_detector.yaml holds the core's groups (the node may add keys of its own).
  const auto reader =
      common::YamlParamReader::fromFile(std::string(COTTON_ROVER_SOURCE_DIR) + "/config/boll_detector.yaml");
  BollPerceptionParams p;
  const auto errors = common::loadParams(reader, p);
  EXPECT_TRUE(errors.empty()) << common::joinErrors(errors);
  EXPECT_TRUE(p.validate().empty()) << common::joinErrors(p.validate());
  EXPECT_EQ(p.detector.model_cfg, "config/models/boll_tiny.cfg") << "package-relative";
}
