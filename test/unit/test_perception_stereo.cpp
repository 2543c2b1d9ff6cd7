// Disparity -> depth, camera info, and locating a textured disc shifted by a known disparity.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Eigenvalues>

#include <opencv2/imgproc.hpp>

#include "cotton_rover/perception/stereo.h"

using namespace cotton_rover::perception;

namespace {
StereoCamera zed() {
  StereoCamera c;
  c.fx = c.fy = 700.0;
  c.cx = 640.0;
  c.cy = 360.0;
  c.baseline = 0.12;
  c.width = 1280;
  c.height = 720;
  return c;
}

/// Smooth random texture (blurred noise), CV_32F, values around `mean`.
cv::Mat texture(cv::Size size, uint64_t seed, double mean, double contrast) {
  cv::RNG rng(seed);
  cv::Mat noise(size, CV_32F);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
  cv::Mat smooth;
  cv::GaussianBlur(noise, smooth, cv::Size(0, 0), 1.5);
  cv::Scalar m, s;
  cv::meanStdDev(smooth, m, s);
  return (smooth - m[0]) * (contrast / s[0]) + mean;
}

/// dst(x, y) = src(x + dx, y), sub-pixel (cubic).
cv::Mat shifted(const cv::Mat& src, double dx) {
  const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, 0);
  cv::Mat dst;
  cv::warpAffine(src, dst, m, src.size(), cv::INTER_CUBIC | cv::WARP_INVERSE_MAP, cv::BORDER_REFLECT);
  return dst;
}

/// A textured white disc (radius r at (u, v) in the left image) at disparity d over a textured
/// brown background at disparity d_bg: a rectified BGR pair.  Only the band of rows around the
/// disc is drawn (the rest stays black): the matcher reads nothing else, and the fixture stays fast.
void discPair(double u, double v, double r, double d, double d_bg, cv::Mat& left, cv::Mat& right) {
  const cv::Size size(1280, 720);
  static const cv::Mat fg_full = texture(size, 7, 200.0, 25.0), bg_full = texture(size, 8, 100.0, 20.0);
  const int y0 = std::max(0, static_cast<int>(v - r) - 24);
  const int y1 = std::min(size.height, static_cast<int>(v + r) + 24);
  const cv::Rect band(0, y0, size.width, y1 - y0);
  const cv::Mat fg = fg_full(band), bg = bg_full(band);
  cv::Mat mask = cv::Mat::zeros(band.size(), CV_32F);
  cv::circle(mask,
             cv::Point(static_cast<int>(std::lround(u * 16)), static_cast<int>(std::lround((v - y0) * 16))),
             static_cast<int>(std::lround(r * 16)), cv::Scalar(1.0), cv::FILLED, cv::LINE_AA, 4);
  auto compose = [](const cv::Mat& m, const cv::Mat& f, const cv::Mat& b) {
    std::vector<cv::Mat> ch;
    for (const double tint : {0.6, 0.8, 1.0}) {  // B, G, R: the background is brown, the disc white
      cv::Mat one_minus = 1.0 - m, c;
      cv::Mat mix = m.mul(f) + one_minus.mul(b) * tint;
      mix.convertTo(c, CV_8U);
      ch.push_back(c);
    }
    cv::Mat out;
    cv::merge(ch, out);
    return out;
  };
  left = cv::Mat::zeros(size, CV_8UC3);
  right = cv::Mat::zeros(size, CV_8UC3);
  compose(mask, fg, bg).copyTo(left(band));
  compose(shifted(mask, d), shifted(fg, d), shifted(bg, d_bg)).copyTo(right(band));
}

}  // namespace

TEST(Stereo, DepthIsFocalTimesBaselineOverDisparity) {
  EXPECT_DOUBLE_EQ(depthFromDisparity(700.0, 0.12, 84.0), 1.0);
  EXPECT_DOUBLE_EQ(depthFromDisparity(700.0, 0.12, 56.0), 1.5);
  EXPECT_NEAR(depthFromDisparity(700.0, 0.12, 140.0), 0.6, 1e-12);
  EXPECT_TRUE(std::isnan(depthFromDisparity(700.0, 0.12, 0.0)));
  EXPECT_TRUE(std::isnan(depthFromDisparity(700.0, 0.12, -3.0)));
  EXPECT_TRUE(std::isnan(depthFromDisparity(700.0, 0.12, NAN)));
}

TEST(Stereo, CameraFromCameraInfoTakesBaselineFromRightP) {
  const double K[9] = {700, 0, 640, 0, 701, 360, 0, 0, 1};
  const double P[12] = {700, 0, 640, -700 * 0.12, 0, 701, 360, 0, 0, 0, 1, 0};
  const StereoCamera c = StereoCamera::fromCameraInfo(K, P, 1280, 720);
  EXPECT_TRUE(c.valid());
  EXPECT_DOUBLE_EQ(c.fx, 700.0);
  EXPECT_DOUBLE_EQ(c.fy, 701.0);
  EXPECT_DOUBLE_EQ(c.cx, 640.0);
  EXPECT_DOUBLE_EQ(c.cy, 360.0);
  EXPECT_NEAR(c.baseline, 0.12, 1e-12);
  const double P_left[12] = {700, 0, 640, 0, 0, 701, 360, 0, 0, 0, 1, 0};
  EXPECT_FALSE(StereoCamera::fromCameraInfo(K, P_left, 1280, 720).valid()) << "zero baseline";
  EXPECT_FALSE(StereoCamera::fromCameraInfo(nullptr, P, 1280, 720).valid());
}

TEST(Stereo, TexturedDiscIsLocatedWithinAThirdOfAPixel) {
  const StereoCamera cam = zed();
  const double r = 28.0, d_bg = 45.9;  // soil at 1.83 m
  struct Case { double u, v, d; };
  const Case cases[] = {{640.0, 360.0, 84.0}, {400.3, 200.7, 73.4}, {900.0, 600.0, 121.3},
                        {300.0, 500.0, 58.65}, {1100.5, 100.0, 96.25},
                        {150.0, 300.0, 84.0}};  // near the left edge: fewer disparities fit
  for (const char* method : {"sgbm", "zncc"}) {
    StereoParams p;
    p.method = method;
    p.boll_radius = 0.0;
    const StereoLocator loc(p);
    for (const Case& c : cases) {
      cv::Mat left, right;
      discPair(c.u, c.v, r, c.d, d_bg, left, right);
      const cv::Rect2d box(c.u - r, c.v - r, 2 * r, 2 * r);
      const StereoPoint sp = loc.locate(left, right, box, cam);
      ASSERT_TRUE(sp.valid) << method << ": " << sp.reason << " at d = " << c.d;
      EXPECT_NEAR(sp.disparity, c.d, 0.3) << method << ", d = " << c.d;
      EXPECT_GT(sp.mask_fraction, 0.5) << "the white disc pixels are used";
      // The point lies on the box centre's ray at f B / d.
      const double z = 700.0 * 0.12 / sp.disparity;
      EXPECT_NEAR(sp.point.z(), z, 1e-9);
      EXPECT_NEAR(sp.point.x(), (c.u - cam.cx) / cam.fx * z, 1e-9);
      EXPECT_NEAR(sp.point.y(), (c.v - cam.cy) / cam.fy * z, 1e-9);
    }
  }
}

TEST(Stereo, BollHiddenByALeafInTheRightImageIsRejected) {
  cv::Mat left, right;
  discPair(640.0, 360.0, 28.0, 84.0, 45.9, left, right);
  // A leaf (nearer, so farther shifted) covers the boll in the right view only.
  cv::ellipse(right, cv::Point(556, 360), cv::Size(45, 38), 20.0, 0, 360, cv::Scalar(40, 118, 52), cv::FILLED);
  for (const char* method : {"sgbm", "zncc"}) {
    StereoParams p;
    p.method = method;
    const StereoPoint sp = StereoLocator(p).locate(left, right, cv::Rect2d(612, 332, 56, 56), zed());
    EXPECT_FALSE(sp.valid) << method << ": located at d = " << sp.disparity;
    EXPECT_FALSE(sp.reason.empty());
  }
}

TEST(Stereo, BollRadiusMovesThePointAlongTheRay) {
  StereoParams p;
  p.boll_radius = 0.0325;
  const StereoLocator loc(p);
  const StereoCamera cam = zed();
  const StereoPoint a = loc.fromDisparity(640.0, 360.0, 84.0, cam);  // on the axis
  ASSERT_TRUE(a.valid);
  EXPECT_NEAR(a.point.z(), 1.0 + 0.0325, 1e-12);
  EXPECT_NEAR(a.point.x(), 0.0, 1e-12);
  const StereoPoint b = loc.fromDisparity(1040.0, 360.0, 84.0, cam);  // off axis
  const Eigen::Vector3d surface((1040.0 - 640.0) / 700.0, 0.0, 1.0);
  EXPECT_NEAR((b.point - surface).norm(), 0.0325, 1e-12);
  EXPECT_NEAR(b.point.normalized().dot(surface.normalized()), 1.0, 1e-12);
}

TEST(Stereo, CovarianceFollowsTheDisparityStd) {
  StereoParams p;
  p.boll_radius = 0.0;
  p.disparity_std = 0.5;
  p.centre_std = 1.0;
  const StereoLocator loc(p);
  const StereoPoint s = loc.fromDisparity(640.0, 360.0, 70.0, zed());
  ASSERT_TRUE(s.valid);
  const double z = 700.0 * 0.12 / 70.0;
  EXPECT_NEAR(std::sqrt(s.covariance(2, 2)), z * z / (700.0 * 0.12) * 0.5, 1e-6);
  EXPECT_NEAR(std::sqrt(s.covariance(0, 0)), z / 700.0 * 1.0, 1e-6);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(s.covariance);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
}

TEST(Stereo, BadInputIsRejectedWithAReason) {
  const StereoLocator loc;
  const StereoCamera cam = zed();
  cv::Mat left, right;
  discPair(640.0, 360.0, 28.0, 84.0, 45.9, left, right);
  const cv::Rect2d box(612, 332, 56, 56);
  struct Case { cv::Mat l, r; cv::Rect2d b; StereoCamera c; const char* what; };
  StereoCamera bad = cam;
  bad.baseline = NAN;
  const Case cases[] = {
      {cv::Mat(), right, box, cam, "empty left"},
      {left, cv::Mat(720, 640, CV_8UC3), box, cam, "size mismatch"},
      {left, right, cv::Rect2d(NAN, 332, 56, 56), cam, "NaN box"},
      {left, right, cv::Rect2d(612, 332, -5, 56), cam, "negative box"},
      {left, right, cv::Rect2d(5000, 332, 56, 56), cam, "box outside"},
      {left, right, cv::Rect2d(640, 360, 4, 4), cam, "tiny box"},
      {left, right, cv::Rect2d(100, 100, 800, 500), cam, "huge box"},
      {left, right, cv::Rect2d(2, 332, 56, 56), cam, "patch leaves the right image"},
      {left, right, box, bad, "bad camera"},
      {cv::Mat(720, 1280, CV_8UC3, cv::Scalar::all(128)), cv::Mat(720, 1280, CV_8UC3, cv::Scalar::all(128)),
       box, cam, "flat"},
      {cv::Mat(720, 1280, CV_16UC1), cv::Mat(720, 1280, CV_16UC1), box, cam, "16-bit"},
  };
  for (const Case& c : cases) {
    const StereoPoint sp = loc.locate(c.l, c.r, c.b, c.c);
    EXPECT_FALSE(sp.valid) << c.what;
    EXPECT_FALSE(sp.reason.empty()) << c.what;
  }
  EXPECT_FALSE(loc.fromDisparity(640, 360, 0.0, cam).valid);
  EXPECT_FALSE(loc.fromDisparity(NAN, 360, 80.0, cam).valid);
}

TEST(Stereo, ArbitraryBoxesNeverCrashAndValidPointsAreFinite) {
  cv::Mat left, right;
  discPair(640.0, 360.0, 28.0, 84.0, 45.9, left, right);
  cv::RNG rng(11);
  const StereoCamera cam = zed();
  for (const char* method : {"sgbm", "zncc"}) {
    StereoParams p;
    p.method = method;
    const StereoLocator loc(p);
    for (int i = 0; i < 40; ++i) {
      const cv::Rect2d box(rng.uniform(-300.0, 1500.0), rng.uniform(-300.0, 900.0), rng.uniform(-10.0, 400.0),
                           rng.uniform(-10.0, 400.0));
      StereoPoint sp;
      ASSERT_NO_THROW(sp = loc.locate(left, right, box, cam)) << method << " " << box;
      if (sp.valid) {
        EXPECT_TRUE(sp.point.allFinite());
        EXPECT_TRUE(sp.covariance.allFinite());
        EXPECT_GT(sp.point.z(), 0.0);
      } else {
        EXPECT_FALSE(sp.reason.empty());
      }
    }
  }
}

TEST(Stereo, ParamsRejectAnEmptyDisparityRange) {
  StereoParams p;
  EXPECT_TRUE(p.validate().empty());
  p.min_disparity = 150.0;
  p.max_disparity = 100.0;
  EXPECT_EQ(p.validate().size(), 1u);
  p.max_disparity = 200.0;
  p.block_size = 4;
  EXPECT_EQ(p.validate().size(), 1u);
  // A locator with bad parameters refuses to locate.
  cv::Mat left, right;
  discPair(640.0, 360.0, 28.0, 84.0, 45.9, left, right);
  EXPECT_FALSE(StereoLocator(p).locate(left, right, cv::Rect2d(612, 332, 56, 56), zed()).valid);
}
