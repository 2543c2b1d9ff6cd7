#pragma once
/// @file letterbox.h
/// Fitting a camera frame into the detector's network input.  "letterbox" scales uniformly (the
/// aspect ratio is kept, the rest is padded grey, as darknet does), "stretch" resizes each axis
/// on its own (a plain resize: round bolls become ellipses when the aspect ratios differ, the
/// distortion the seed paper blames for its missed bolls).  Boxes map both ways exactly.

#include <string>

#include <opencv2/core.hpp>

namespace cotton_rover {
namespace perception {

/// How the frame was fitted into the network input: net = image * scale + pad, per axis.
struct Letterbox {
  double scale = 1.0;             ///< uniform scale (letterbox) or the smaller of the two (stretch)
  double pad_x = 0.0, pad_y = 0.0;  ///< [net px] offset of the resized image inside the input
  cv::Size net;                   ///< network input size [px]
  cv::Size image;                 ///< original frame size [px]
  double scale_x = 1.0, scale_y = 1.0;  ///< exact per-axis scales (resized size / image size)
  cv::Size resized;               ///< size of the resized image inside the input [px]
  bool stretch = false;           ///< true: plain resize, no padding
  bool valid() const { return net.area() > 0 && image.area() > 0; }
};

/// Uniform scale = min(net.w / image.w, net.h / image.h), the resized image centred, grey padding.
/// Returns an invalid (empty) Letterbox when either size is empty.
Letterbox computeLetterbox(cv::Size image, cv::Size net);

/// Plain resize of each axis (no padding).
Letterbox computeStretch(cv::Size image, cv::Size net);

/// `mode` is "letterbox" or "stretch" (anything else: letterbox).
Letterbox computeResize(cv::Size image, cv::Size net, const std::string& mode);

/// The network input image: INTER_AREA when shrinking (by halvings first while the target is at
/// most half the size, a remaining shrink of at most 4/3 then bilinear: the same image within ~1
/// grey level, several times cheaper), INTER_LINEAR when enlarging, padding grey 127.  Empty
/// when `bgr` is empty or does not have the size `lb` was computed for.
cv::Mat applyLetterbox(const cv::Mat& bgr, const Letterbox& lb);

/// A box in network-input pixels mapped to image pixels, clipped to the image.
cv::Rect2d toImage(const Letterbox& lb, const cv::Rect2d& net_box);

/// A box in image pixels mapped to network-input pixels, clipped to the network input.
cv::Rect2d toNet(const Letterbox& lb, const cv::Rect2d& image_box);

}  // namespace perception
}  // namespace cotton_rover
