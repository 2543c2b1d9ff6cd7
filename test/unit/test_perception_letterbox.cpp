// Letterbox geometry and box mapping; letterbox keeps a round boll round where stretch does not.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "cotton_rover/perception/letterbox.h"

using namespace cotton_rover::perception;

namespace {
/// Bounding box of the pixels brighter than 200 (all channels).
cv::Rect whiteBox(const cv::Mat& bgr) {
  cv::Mat grey, mask;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::threshold(grey, mask, 200, 255, cv::THRESH_BINARY);
  return cv::boundingRect(mask);
}
}  // namespace

TEST(Letterbox, WideFrameIntoSquareInputIsScaledUniformlyAndCentred) {
  const Letterbox lb = computeLetterbox(cv::Size(1280, 720), cv::Size(416, 416));
  ASSERT_TRUE(lb.valid());
  EXPECT_DOUBLE_EQ(lb.scale, 416.0 / 1280.0);
  EXPECT_EQ(lb.resized, cv::Size(416, 234));
  EXPECT_DOUBLE_EQ(lb.pad_x, 0.0);
  EXPECT_DOUBLE_EQ(lb.pad_y, 91.0);  // (416 - 234) / 2
  // Same aspect ratio: no padding at all.
  const Letterbox same = computeLetterbox(cv::Size(1280, 720), cv::Size(512, 288));
  EXPECT_DOUBLE_EQ(same.scale, 0.4);
  EXPECT_DOUBLE_EQ(same.pad_x, 0.0);
  EXPECT_DOUBLE_EQ(same.pad_y, 0.0);
  // A tall frame pads the sides.
  const Letterbox tall = computeLetterbox(cv::Size(300, 600), cv::Size(416, 416));
  EXPECT_EQ(tall.resized, cv::Size(208, 416));
  EXPECT_DOUBLE_EQ(tall.pad_x, 104.0);
}

TEST(Letterbox, BoxesMapBothWaysAndClip) {
  for (const char* mode : {"letterbox", "stretch"}) {
    const Letterbox lb = computeResize(cv::Size(1280, 720), cv::Size(416, 416), mode);
    const cv::Rect2d box(1000.5, 200.25, 64.0, 48.0);
    const cv::Rect2d back = toImage(lb, toNet(lb, box));
    EXPECT_NEAR(back.x, box.x, 1e-9) << mode;
    EXPECT_NEAR(back.y, box.y, 1e-9) << mode;
    EXPECT_NEAR(back.width, box.width, 1e-9) << mode;
    EXPECT_NEAR(back.height, box.height, 1e-9) << mode;
  }
  const Letterbox lb = computeLetterbox(cv::Size(1280, 720), cv::Size(416, 416));
  // A box reaching into the top padding comes back clipped at the image top.
  const cv::Rect2d clipped = toImage(lb, cv::Rect2d(10, 80, 20, 20));
  EXPECT_DOUBLE_EQ(clipped.y, 0.0);
  EXPECT_NEAR(clipped.height, (100.0 - 91.0) / lb.scale_y, 1e-9);
  // Non-finite boxes give an empty box.
  EXPECT_EQ(toImage(lb, cv::Rect2d(NAN, 0, 10, 10)).area(), 0.0);
}

TEST(Letterbox, PaddingIsGreyAndBadInputGivesEmpty) {
  const cv::Mat frame(720, 1280, CV_8UC3, cv::Scalar(10, 20, 30));
  const Letterbox lb = computeLetterbox(frame.size(), cv::Size(416, 416));
  const cv::Mat net = applyLetterbox(frame, lb);
  ASSERT_EQ(net.size(), cv::Size(416, 416));
  EXPECT_EQ(net.at<cv::Vec3b>(10, 200), cv::Vec3b(127, 127, 127));    // top padding
  EXPECT_EQ(net.at<cv::Vec3b>(405, 200), cv::Vec3b(127, 127, 127));   // bottom padding
  EXPECT_EQ(net.at<cv::Vec3b>(208, 200), cv::Vec3b(10, 20, 30));      // image
  EXPECT_TRUE(applyLetterbox(cv::Mat(), lb).empty());
  EXPECT_TRUE(applyLetterbox(cv::Mat(100, 100, CV_8UC3), lb).empty());  // wrong size
  EXPECT_FALSE(computeLetterbox(cv::Size(0, 720), cv::Size(416, 416)).valid());
}

TEST(Letterbox, LargeShrinkMatchesTheDirectAreaResize) {
  // 1280x720 into the fast model's 640x352 (scale 0.489): halved exactly, then bilinear.  The
  // picture must stay the area-resized one: textured noise and a sharp-edged white square
  // (a boll's lint against leaves), within ~1 grey level on average, a few at the edges.
  cv::Mat frame(720, 1280, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(frame, cv::RNG::UNIFORM, cv::Scalar::all(40), cv::Scalar::all(140));
  cv::GaussianBlur(frame, frame, cv::Size(5, 5), 1.5);
  cv::rectangle(frame, cv::Rect(600, 300, 61, 61), cv::Scalar::all(250), cv::FILLED);
  const Letterbox lb = computeLetterbox(frame.size(), cv::Size(640, 352));
  ASSERT_EQ(lb.resized, cv::Size(626, 352));
  const cv::Mat net = applyLetterbox(frame, lb);
  ASSERT_EQ(net.size(), cv::Size(640, 352));
  cv::Mat direct;
  cv::resize(frame, direct, lb.resized, 0, 0, cv::INTER_AREA);
  const cv::Mat image = net(cv::Rect(static_cast<int>(lb.pad_x), static_cast<int>(lb.pad_y), 626, 352));
  cv::Mat diff;
  cv::absdiff(image, direct, diff);
  const cv::Scalar mean = cv::mean(diff);
  EXPECT_LT((mean[0] + mean[1] + mean[2]) / 3.0, 1.5);
  double worst = 0.0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
  EXPECT_LT(worst, 60.0);
  EXPECT_EQ(net.at<cv::Vec3b>(10, 2), cv::Vec3b(127, 127, 127));  // left padding
}

TEST(Letterbox, BollAtTheFrameEdgeStaysRoundWhereStretchSquashesIt) {
  // A white disc (a boll, 60 px) near the right edge of a wide frame.
  cv::Mat frame(720, 1280, CV_8UC3, cv::Scalar(60, 90, 120));
  const cv::Point2d centre(1245.0, 100.0);
  const double r = 30.0;
  cv::circle(frame, cv::Point(static_cast<int>(centre.x * 16), static_cast<int>(centre.y * 16)),
             static_cast<int>(r * 16), cv::Scalar(255, 255, 255), cv::FILLED, cv::LINE_AA, 4);
  const cv::Rect2d truth(centre.x - r, centre.y - r, 2 * r, 2 * r);

  const Letterbox lb = computeLetterbox(frame.size(), cv::Size(416, 416));
  const cv::Rect in_lb = whiteBox(applyLetterbox(frame, lb));
  EXPECT_NEAR(in_lb.width, in_lb.height, 1.0) << "letterbox keeps the boll round";
  const cv::Rect2d back = toImage(lb, cv::Rect2d(in_lb.x, in_lb.y, in_lb.width, in_lb.height));
  EXPECT_NEAR(back.x + 0.5 * back.width, centre.x, 3.0);
  EXPECT_NEAR(back.y + 0.5 * back.height, centre.y, 3.0);
  EXPECT_NEAR(back.width, truth.width, 5.0);
  EXPECT_NEAR(back.height, truth.height, 5.0);

  const Letterbox st = computeStretch(frame.size(), cv::Size(416, 416));
  const cv::Rect in_st = whiteBox(applyLetterbox(frame, st));
  const double aspect = static_cast<double>(in_st.width) / in_st.height;
  EXPECT_NEAR(aspect, (416.0 / 1280.0) / (416.0 / 720.0), 0.08) << "stretch squashes it to 0.56";
  EXPECT_LT(aspect, 0.7);
}
