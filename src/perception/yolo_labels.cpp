// YOLO label files: box and polygon lines (see yolo_labels.h).
#include "cotton_rover/perception/yolo_labels.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace cotton_rover {
namespace perception {

namespace {
/// A whole token as a finite number (strtod accepts "nan" and "inf": rejected here).
bool toNumber(const std::string& token, double& out) {
  const char* begin = token.c_str();
  char* end = nullptr;
  errno = 0;
  out = std::strtod(begin, &end);
  return end != begin && *end == '\0' && errno != ERANGE && std::isfinite(out);
}
}  // namespace

YoloLineKind parseYoloLabelLine(const std::string& line, YoloLabel& out) {
  std::istringstream in(line);
  std::vector<double> v;
  std::string token;
  while (in >> token) {
    double x = 0.0;
    if (!toNumber(token, x)) return YoloLineKind::kMalformed;
    v.push_back(x);
  }
  if (v.empty()) return YoloLineKind::kEmpty;
  const double cls = v[0];
  if (cls < 0.0 || cls != std::floor(cls) || cls > 1e6) return YoloLineKind::kMalformed;
  if (v.size() == 5) {
    const double cx = v[1], cy = v[2], w = v[3], h = v[4];
    if (!(w > 0.0) || !(h > 0.0)) return YoloLineKind::kMalformed;
    out.class_id = static_cast<int>(cls);
    out.box = cv::Rect2d(cx - 0.5 * w, cy - 0.5 * h, w, h);
    out.polygon = false;
    return YoloLineKind::kBox;
  }
  if (v.size() >= 7 && v.size() % 2 == 1) {
    double x0 = v[1], x1 = v[1], y0 = v[2], y1 = v[2];
    for (size_t i = 1; i + 1 < v.size(); i += 2) {
      x0 = std::min(x0, v[i]);
      x1 = std::max(x1, v[i]);
      y0 = std::min(y0, v[i + 1]);
      y1 = std::max(y1, v[i + 1]);
    }
    // Exporters leave vertices a hair outside the image; the object ends at its border.
    x0 = std::max(0.0, x0);
    y0 = std::max(0.0, y0);
    x1 = std::min(1.0, x1);
    y1 = std::min(1.0, y1);
    if (!(x1 > x0) || !(y1 > y0)) return YoloLineKind::kMalformed;
    out.class_id = static_cast<int>(cls);
    out.box = cv::Rect2d(x0, y0, x1 - x0, y1 - y0);
    out.polygon = true;
    return YoloLineKind::kPolygon;
  }
  return YoloLineKind::kMalformed;
}

YoloLabelFile parseYoloLabels(const std::string& text) {
  YoloLabelFile f;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    YoloLabel label;
    switch (parseYoloLabelLine(line, label)) {
      case YoloLineKind::kEmpty:
        break;
      case YoloLineKind::kBox:
        ++f.boxes;
        f.labels.push_back(label);
        break;
      case YoloLineKind::kPolygon:
        ++f.polygons;
        f.labels.push_back(label);
        break;
      case YoloLineKind::kMalformed:
        if (!f.malformed) f.first_malformed_line = number;
        ++f.malformed;
        break;
    }
  }
  return f;
}

bool readYoloLabelFile(const std::string& path, YoloLabelFile& out) {
  std::ifstream in(path);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  out = parseYoloLabels(s.str());
  return true;
}

cv::Rect2d toPixels(const cv::Rect2d& normalised, cv::Size size) {
  return cv::Rect2d(normalised.x * size.width, normalised.y * size.height, normalised.width * size.width,
                    normalised.height * size.height);
}

}  // namespace perception
}  // namespace cotton_rover
