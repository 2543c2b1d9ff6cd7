// Stereo renderer: disparity = f B / Z measured on the images, labels, camera info.
#include <gtest/gtest.h>

#include <cmath>

#include "cotton_rover/sim/camera.h"
#include "cotton_rover/sim/world.h"

using namespace cotton_rover::sim;

namespace {
Field sceneWith(const std::vector<Boll>& bolls, const std::vector<Leaf>& leaves = {}) {
  FieldParams fp;
  fp.row_count = 0;
  fp.terrain.amplitude = 0.0;
  Field f(fp, {}, {}, 1);
  Plant p;
  p.base = Eigen::Vector3d(0.54, 0.0, 0.0);
  p.height = 1.2;
  p.boll_begin = 0;
  p.boll_end = static_cast<int>(bolls.size());
  p.leaf_begin = 0;
  p.leaf_end = static_cast<int>(leaves.size());
  f.setScene({p}, leaves, bolls);
  return f;
}
Boll boll(double x, double y, double z, double d = 0.07) {
  Boll b;
  b.id = 1;
  b.position = Eigen::Vector3d(x, y, z);
  b.diameter = d;
  return b;
}
// Centroid of the white (lint) pixels.
bool whiteCentroid(const cv::Mat& img, double& u, double& v) {
  double su = 0, sv = 0;
  long n = 0;
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c) {
      const cv::Vec3b p = img.at<cv::Vec3b>(r, c);
      if (std::min({p[0], p[1], p[2]}) > 170) {
        su += c;
        sv += r;
        ++n;
      }
    }
  if (n < 10) return false;
  u = su / n;
  v = sv / n;
  return true;
}
CameraParams cam() {
  CameraParams p;
  p.noise = 0.0;
  p.labels = true;
  return p;
}
}  // namespace

// An open boll's lint is drawn at its dome surface, a third of its diameter from the centroid
// towards the left camera: its image centre is the centroid's projection, its disparity f B / Z of
// that surface (on the left ray through the centroid), the label's depth the centroid's.
TEST(StereoCamera, DisparityOfARenderedBollIsFBOverZ) {
  const CameraParams p = cam();
  StereoRenderer r(p, 1);
  const Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  struct Case { double dx, dy, z; };
  for (const Case c : {Case{0.0, 0.0, 0.9}, Case{0.2, -0.3, 0.4}, Case{-0.15, 0.25, 1.3}, Case{0.05, 0.1, 0.7}}) {
    Field f = sceneWith({boll(0.54 + c.dx, c.dy, c.z)});
    const StereoFrame fr = r.render(f, base, 0);
    double ul, vl, ur, vr;
    ASSERT_TRUE(whiteCentroid(fr.left, ul, vl));
    ASSERT_TRUE(whiteCentroid(fr.right, ur, vr));
    // The centroid in the left optical frame (x = rover's right, y = rover's back, z = down).
    const Eigen::Vector3d centroid(-(c.dy - 0.06), -c.dx, 1.83 - c.z);
    const double Z = centroid.z() * (1.0 - f.bolls()[0].diameter / 3.0 / centroid.norm());  // the surface seen
    EXPECT_NEAR(ul - ur, p.fx * p.baseline / Z, 0.5) << "boll at height " << c.z;
    EXPECT_NEAR(vl, vr, 0.2) << "rectified: same row";
    // Image top = forward, image right = rover's right; the lint is centred on the centroid's ray.
    EXPECT_NEAR(ul, p.cx + p.fx * centroid.x() / centroid.z(), 0.5);
    EXPECT_NEAR(vl, p.cy + p.fy * centroid.y() / centroid.z(), 0.5);
    ASSERT_EQ(fr.left_labels.size(), 1u);
    EXPECT_NEAR(fr.left_labels[0].depth, 1.83 - c.z, 1e-9);  // the centroid's
    EXPECT_GT(fr.left_labels[0].visible_fraction, 0.95);
  }
}

TEST(StereoCamera, LeafAboveABollOccludesItsLabel) {
  Leaf big;
  big.position = Eigen::Vector3d(0.54, 0.0, 1.0);
  big.length = 0.12;
  big.width = 0.12;
  Field f = sceneWith({boll(0.54, 0.0, 0.7)}, {big});
  StereoRenderer r(cam(), 1);
  cv::Mat img;
  std::vector<BollLabel> labels;
  const Eigen::Isometry3d left = opticalInBase(cam(), false);
  r.renderView(f, left, 0, img, &labels);
  // The leaf (half size 0.12 m at Z = 0.83) covers the boll seen from the left lens.
  EXPECT_TRUE(labels.empty() || labels[0].visible_fraction < 0.2);
  Field open = sceneWith({boll(0.54, 0.0, 0.7)});
  labels.clear();
  r.renderView(open, left, 0, img, &labels);
  ASSERT_EQ(labels.size(), 1u);
  EXPECT_GT(labels[0].visible_fraction, 0.95);
  EXPECT_GT(labels[0].visible_box.area(), 0.7 * labels[0].box.area());
}

TEST(StereoCamera, CameraInfoAndOpticalFrames) {
  const CameraParams p = cam();
  const CameraInfo l = makeCameraInfo(p, false), r = makeCameraInfo(p, true);
  EXPECT_EQ(l.frame_id, "camera_left_optical_frame");
  EXPECT_DOUBLE_EQ(r.P[3], -p.fx * p.baseline);
  EXPECT_DOUBLE_EQ(l.P[3], 0.0);
  EXPECT_DOUBLE_EQ(l.K[0], p.fx);
  const Eigen::Isometry3d tl = opticalInBase(p, false);
  EXPECT_NEAR((tl.translation() - Eigen::Vector3d(0.54, 0.06, 1.83)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((tl.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((tl.linear() * Eigen::Vector3d::UnitY() - Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(tl.linear().determinant(), 1.0, 1e-12);
}

TEST(StereoCamera, FieldImageHasFoliageBollsAndSoil) {
  WorldParams wp;
  wp.start_pose = {2.0, 0.0, 0.0};
  wp.camera.labels = true;
  World w(wp);
  w.advance(0.1);
  const auto frames = w.drainCameraFrames();
  ASSERT_EQ(frames.size(), 2u);  // 10 Hz: t = 0.005 (first step) and 0.1
  const cv::Mat& img = frames.back().left;
  ASSERT_EQ(img.cols, 1280);
  ASSERT_EQ(img.rows, 720);
  long green = 0, white = 0;
  for (int r = 0; r < img.rows; r += 2)
    for (int c = 0; c < img.cols; c += 2) {
      const cv::Vec3b px = img.at<cv::Vec3b>(r, c);
      if (px[1] > px[2] + 20 && px[1] > px[0] + 20) ++green;
      if (std::min({px[0], px[1], px[2]}) > 170) ++white;
    }
  EXPECT_GT(green, 10000);
  EXPECT_GT(white, 200);
  EXPECT_FALSE(frames.back().left_labels.empty());
}
