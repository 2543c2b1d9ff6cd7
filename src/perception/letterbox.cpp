// Letterbox / stretch fitting of a frame into the network input (see letterbox.h).
#include "cotton_rover/perception/letterbox.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace cotton_rover {
namespace perception {

namespace {
cv::Rect2d clipTo(const cv::Rect2d& r, cv::Size size) {
  const double x0 = std::max(0.0, std::min<double>(size.width, r.x));
  const double y0 = std::max(0.0, std::min<double>(size.height, r.y));
  const double x1 = std::max(0.0, std::min<double>(size.width, r.x + r.width));
  const double y1 = std::max(0.0, std::min<double>(size.height, r.y + r.height));
  return cv::Rect2d(x0, y0, std::max(0.0, x1 - x0), std::max(0.0, y1 - y0));
}
bool finiteRect(const cv::Rect2d& r) {
  return std::isfinite(r.x) && std::isfinite(r.y) && std::isfinite(r.width) &&
         std::isfinite(r.height);
}
}  // namespace

Letterbox computeLetterbox(cv::Size image, cv::Size net) {
  Letterbox lb;
  if (image.width <= 0 || image.height <= 0 || net.width <= 0 || net.height <= 0) return lb;
  lb.net = net;
  lb.image = image;
  lb.scale = std::min(static_cast<double>(net.width) / image.width,
                      static_cast<double>(net.height) / image.height);
  const int w = std::max(1, std::min(net.width, static_cast<int>(std::lround(image.width * lb.scale))));
  const int h =
      std::max(1, std::min(net.height, static_cast<int>(std::lround(image.height * lb.scale))));
  lb.resized = cv::Size(w, h);
  lb.scale_x = static_cast<double>(w) / image.width;
  lb.scale_y = static_cast<double>(h) / image.height;
  lb.pad_x = (net.width - w) / 2;  // whole pixels: the resized image is copied at this offset
  lb.pad_y = (net.height - h) / 2;
  lb.stretch = false;
  return lb;
}

Letterbox computeStretch(cv::Size image, cv::Size net) {
  Letterbox lb;
  lb.stretch = true;
  if (image.width <= 0 || image.height <= 0 || net.width <= 0 || net.height <= 0) return lb;
  lb.net = net;
  lb.image = image;
  lb.resized = net;
  lb.scale_x = static_cast<double>(net.width) / image.width;
  lb.scale_y = static_cast<double>(net.height) / image.height;
  lb.scale = std::min(lb.scale_x, lb.scale_y);
  lb.pad_x = lb.pad_y = 0.0;
  lb.stretch = true;
  return lb;
}

Letterbox computeResize(cv::Size image, cv::Size net, const std::string& mode) {
  return mode == "stretch" ? computeStretch(image, net) : computeLetterbox(image, net);
}

cv::Mat applyLetterbox(const cv::Mat& bgr, const Letterbox& lb) {
  if (bgr.empty() || !lb.valid() || bgr.size() != lb.image) return cv::Mat();
  // Area interpolation costs in proportion to the source and is slow at a ratio that is not a
  // whole number (~6 ms for 1280x720 -> 626x352 on one core): while the target is at most half
  // the size, halve (by area: OpenCV's fast 2x2 averaging when the size is even); a remaining
  // shrink of at most 4/3 is then bilinear (1 ms; within ~1 grey level of the direct area
  // resize), a larger one by area as before.
  cv::Mat src = bgr;
  bool was_halved = false;
  while (lb.resized.width * 2 <= src.cols && lb.resized.height * 2 <= src.rows) {
    cv::Mat halved;
    cv::resize(src, halved, cv::Size(src.cols / 2, src.rows / 2), 0, 0, cv::INTER_AREA);
    src = halved;
    was_halved = true;
  }
  const bool shrink = lb.resized.width < src.cols || lb.resized.height < src.rows;
  const bool mild = was_halved && lb.resized.width * 4 >= src.cols * 3 && lb.resized.height * 4 >= src.rows * 3;
  const int interp = shrink && !mild ? cv::INTER_AREA : cv::INTER_LINEAR;
  cv::Mat resized;
  if (lb.resized == src.size()) resized = src;  // src is bgr itself when nothing was halved
  else cv::resize(src, resized, lb.resized, 0, 0, interp);
  if (lb.stretch || lb.resized == lb.net) return resized.data == bgr.data ? bgr.clone() : resized;
  cv::Mat out(lb.net, bgr.type(), cv::Scalar::all(127));
  resized.copyTo(out(cv::Rect(static_cast<int>(lb.pad_x), static_cast<int>(lb.pad_y),
                              lb.resized.width, lb.resized.height)));
  return out;
}

cv::Rect2d toImage(const Letterbox& lb, const cv::Rect2d& net_box) {
  if (!lb.valid() || !finiteRect(net_box)) return cv::Rect2d();
  const cv::Rect2d r((net_box.x - lb.pad_x) / lb.scale_x, (net_box.y - lb.pad_y) / lb.scale_y,
                     net_box.width / lb.scale_x, net_box.height / lb.scale_y);
  return clipTo(r, lb.image);
}

cv::Rect2d toNet(const Letterbox& lb, const cv::Rect2d& image_box) {
  if (!lb.valid() || !finiteRect(image_box)) return cv::Rect2d();
  const cv::Rect2d r(image_box.x * lb.scale_x + lb.pad_x, image_box.y * lb.scale_y + lb.pad_y,
                     image_box.width * lb.scale_x, image_box.height * lb.scale_y);
  return clipTo(r, lb.net);
}

}  // namespace perception
}  // namespace cotton_rover
