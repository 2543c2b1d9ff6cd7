// Paths: geometry, validation, file format and the recorder core (see path.h).
#include "cotton_rover/control/path.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace cotton_rover {
namespace control {

namespace {

const char* const kFormatLine = "# cotton_rover path v1";
const char* const kColumns = "index,x,y,lat,lon,alt,segment,segment_index";

bool finite2(const PathPoint& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(trim(cur));
  return out;
}

/// "point 12 (line 15)" or "point 12".
std::string pointName(const PathPoint& p, size_t i) {
  std::ostringstream s;
  s << "point " << i;
  if (p.line > 0) s << " (line " << p.line << ")";
  return s.str();
}

std::string fmt(double v, int precision) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", precision, v);
  return buf;
}

/// Signed Menger curvature of three points [1/m]; 0 when degenerate.
double menger(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d u = b - a, w = c - b, q = c - a;
  const double den = u.norm() * w.norm() * q.norm();
  if (den < 1e-12) return 0.0;
  return 2.0 * (u.x() * w.y() - u.y() * w.x()) / den;
}

}  // namespace

const char* segmentTypeName(SegmentType type) {
  return type == SegmentType::kHeadland ? "headland" : "row";
}

bool parseSegmentType(const std::string& text, SegmentType& type) {
  if (text == "row") {
    type = SegmentType::kRow;
    return true;
  }
  if (text == "headland") {
    type = SegmentType::kHeadland;
    return true;
  }
  return false;
}

double minTurningRadius(const common::ArticulatedGeometry& g) {
  return std::fabs(common::turningRadius(g, g.max_articulation));
}

// ---------------------------------------------------------------------------------------------
Path::Path(std::vector<PathPoint> points, double curvature_window)
    : points_(std::move(points)), window_(curvature_window) {
  const size_t n = points_.size();
  s_.assign(n, 0.0);
  curvature_.assign(n, 0.0);
  bool finite = true;
  for (const auto& p : points_) finite = finite && finite2(p);
  if (!finite) return;  // validatePath() reports it; geometry stays zero
  for (size_t i = 1; i < n; ++i) s_[i] = s_[i - 1] + (position(i) - position(i - 1)).norm();
  const double total = length();
  for (size_t i = 1; i + 1 < n; ++i) {
    const double h = std::min({window_, s_[i], total - s_[i]});
    if (h < 0.25 * window_) continue;
    curvature_[i] = menger(positionAt(s_[i] - h), position(i), positionAt(s_[i] + h));
  }
}

size_t Path::segmentAt(double s) const {
  if (points_.size() < 2) return 0;
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  size_t i = it == s_.begin() ? 0 : static_cast<size_t>(it - s_.begin()) - 1;
  return std::min(i, points_.size() - 2);
}

Eigen::Vector2d Path::positionAt(double s) const {
  if (points_.empty()) return Eigen::Vector2d::Zero();
  if (points_.size() == 1) return position(0);
  const size_t i = segmentAt(s);
  const Eigen::Vector2d a = position(i), b = position(i + 1);
  const double len = s_[i + 1] - s_[i];
  if (len < 1e-12) return a;
  return a + (b - a) * ((s - s_[i]) / len);  // extrapolates beyond the end segments
}

double Path::headingAt(double s) const {
  if (points_.size() < 2) return 0.0;
  size_t i = segmentAt(s);
  // Skip zero-length segments (duplicates are a validation error, but stay robust).
  while (i + 2 < points_.size() && s_[i + 1] - s_[i] < 1e-12) ++i;
  const Eigen::Vector2d d = position(i + 1) - position(i);
  return std::atan2(d.y(), d.x());
}

double Path::curvatureAt(double s) const {
  if (points_.empty()) return 0.0;
  if (points_.size() == 1) return curvature_[0];
  const size_t i = segmentAt(s);
  return (s - s_[i] < s_[i + 1] - s) ? curvature_[i] : curvature_[i + 1];
}

// ---------------------------------------------------------------------------------------------
std::vector<std::string> validatePath(const Path& path, const common::ArticulatedGeometry& g,
                                      const PathCheckParams& params) {
  std::vector<std::string> errors;
  const auto& pts = path.points();
  if (pts.size() < 2) {
    errors.push_back("path has " + std::to_string(pts.size()) + " points, needs at least 2");
    return errors;
  }
  bool all_finite = true;
  for (size_t i = 0; i < pts.size(); ++i) {
    const PathPoint& p = pts[i];
    for (const auto& [name, v] : {std::make_pair("x", p.x), std::make_pair("y", p.y)}) {
      if (!std::isfinite(v)) {
        errors.push_back(pointName(p, i) + ": " + name + " = " + fmt(v, 3) + " is not finite");
        all_finite = false;
      }
    }
    if (std::isinf(p.lat) || std::isinf(p.lon) || std::isinf(p.alt) ||
        (std::isnan(p.lat) != std::isnan(p.lon)))
      errors.push_back(pointName(p, i) + ": lat/lon/alt must be finite, or lat and lon both "
                                         "unknown");
    if (p.segment_index < 0)
      errors.push_back(pointName(p, i) + ": segment_index " + std::to_string(p.segment_index) +
                       " is negative");
    if (i == 0) continue;
    const PathPoint& q = pts[i - 1];
    if (p.segment_index < q.segment_index)
      errors.push_back(pointName(p, i) + ": segment_index " + std::to_string(p.segment_index) +
                       " goes back from " + std::to_string(q.segment_index));
    else if (p.segment_index == q.segment_index && p.segment_type != q.segment_type)
      errors.push_back(pointName(p, i) + ": segment " + std::to_string(p.segment_index) +
                       " changes type from " + segmentTypeName(q.segment_type) + " to " +
                       segmentTypeName(p.segment_type));
    if (finite2(p) && finite2(q)) {
      const double d = std::hypot(p.x - q.x, p.y - q.y);
      if (d < params.min_point_spacing)
        errors.push_back(pointName(p, i) + " duplicates point " + std::to_string(i - 1) + " (" +
                         fmt(d, 4) + " m apart, minimum " + fmt(params.min_point_spacing, 3) +
                         " m)");
      else if (d > params.max_point_spacing)
        errors.push_back(pointName(p, i) + " is " + fmt(d, 2) + " m from point " +
                         std::to_string(i - 1) + " (gap; maximum " +
                         fmt(params.max_point_spacing, 2) + " m)");
    }
  }
  if (!all_finite) return errors;

  // Corners: report each contiguous run of too-sharp points once, at its sharpest point.
  const double r_min = minTurningRadius(g);
  const double limit = params.curvature_tolerance / r_min;
  // Curvature over the configured window (the path may have been built with another).
  const Path checked(pts, params.curvature_window);
  size_t i = 0;
  while (i < pts.size()) {
    if (std::fabs(checked.curvature(i)) <= limit) {
      ++i;
      continue;
    }
    size_t worst = i, j = i;
    while (j < pts.size() && std::fabs(checked.curvature(j)) > limit) {
      if (std::fabs(checked.curvature(j)) > std::fabs(checked.curvature(worst))) worst = j;
      ++j;
    }
    const double k = std::fabs(checked.curvature(worst));
    std::ostringstream s;
    s << pointName(pts[worst], worst) << " at (" << fmt(pts[worst].x, 2) << ", "
      << fmt(pts[worst].y, 2) << "): corner too sharp: curvature " << fmt(k, 3) << " 1/m (radius "
      << fmt(1.0 / k, 2) << " m) exceeds " << fmt(limit, 3) << " 1/m (r_min " << fmt(r_min, 3)
      << " m at the " << fmt(g.max_articulation * 180.0 / M_PI, 1)
      << " deg articulation limit)";
    if (j - i > 1) s << "; points " << i << ".." << (j - 1) << " are too sharp";
    errors.push_back(s.str());
    i = j;
  }
  return errors;
}

// ---------------------------------------------------------------------------------------------
Path parsePath(const std::string& text, const std::string& source, double curvature_window) {
  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  bool have_header = false;
  std::vector<PathPoint> points;
  std::map<std::string, std::string> metadata;
  auto fail = [&](const std::string& msg) {
    throw PathError(source + ":" + std::to_string(line_no) + ": " + msg);
  };
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim(raw);
    if (line.empty()) continue;
    if (line[0] == '#') {
      if (line == kFormatLine || line.rfind("##", 0) == 0) continue;
      const std::string body = trim(line.substr(1));
      const auto colon = body.find(':');
      if (colon != std::string::npos && colon > 0 &&
          body.substr(0, colon).find(' ') == std::string::npos)
        metadata[body.substr(0, colon)] = trim(body.substr(colon + 1));
      continue;
    }
    if (!have_header) {
      if (line != kColumns) fail("expected the column header '" + std::string(kColumns) + "'");
      have_header = true;
      continue;
    }
    const auto f = splitCsv(line);
    const std::string name = "point " + std::to_string(points.size());
    if (f.size() != 8) fail(name + ": " + std::to_string(f.size()) + " fields, expected 8");
    auto number = [&](size_t k, const char* key, bool optional) {
      if (f[k].empty()) {
        if (optional) return std::numeric_limits<double>::quiet_NaN();
        fail(name + ": " + key + " is empty");
      }
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(f[k].c_str(), &end);
      if (end == f[k].c_str() || *end != '\0')
        fail(name + ": " + key + " = '" + f[k] + "' is not a number");
      if (optional && !std::isfinite(v))
        fail(name + ": " + key + " = " + f[k] + " is not finite (leave it empty when unknown)");
      return v;
    };
    const double index = number(0, "index", false);
    if (index != static_cast<double>(points.size()))
      fail(name + ": index " + f[0] + " out of sequence (expected " +
           std::to_string(points.size()) + ")");
    PathPoint p;
    p.x = number(1, "x", false);
    p.y = number(2, "y", false);
    p.lat = number(3, "lat", true);
    p.lon = number(4, "lon", true);
    p.alt = number(5, "alt", true);
    if (!parseSegmentType(f[6], p.segment_type))
      fail(name + ": segment '" + f[6] + "' is not 'row' or 'headland'");
    const double seg = number(7, "segment_index", false);
    if (!(seg >= 0.0 && seg < 1e9) || seg != std::floor(seg))
      fail(name + ": segment_index '" + f[7] + "' is not a non-negative integer");
    p.segment_index = static_cast<int>(seg);
    p.line = line_no;
    points.push_back(p);
  }
  if (!have_header) {
    line_no = 0;
    fail("no column header '" + std::string(kColumns) + "' (not a path file?)");
  }
  Path path(std::move(points), curvature_window);
  path.metadata = std::move(metadata);
  return path;
}

std::string formatPath(const Path& path) {
  std::ostringstream out;
  out << kFormatLine << "\n"
      << "## map frame x, y [m]; WGS-84 lat, lon [deg] and alt [m], empty when unknown;\n"
      << "## segment = row | headland; segment_index counts segments from 0 in path order.\n";
  for (const auto& [key, value] : path.metadata) out << "# " << key << ": " << value << "\n";
  out << kColumns << "\n";
  for (size_t i = 0; i < path.size(); ++i) {
    const PathPoint& p = path.point(i);
    out << i << "," << fmt(p.x, 4) << "," << fmt(p.y, 4) << ",";
    if (p.hasGeodetic()) out << fmt(p.lat, 9) << "," << fmt(p.lon, 9);
    else out << ",";
    out << ",";
    if (std::isfinite(p.alt)) out << fmt(p.alt, 3);
    out << "," << segmentTypeName(p.segment_type) << "," << p.segment_index << "\n";
  }
  return out.str();
}

Path loadPath(const std::string& file, const common::ArticulatedGeometry& g,
              const PathCheckParams& params) {
  std::ifstream in(file);
  if (!in) throw PathError(file + ": cannot open path file");
  std::stringstream buf;
  buf << in.rdbuf();
  Path path = parsePath(buf.str(), file, params.curvature_window);
  const auto errors = validatePath(path, g, params);
  if (!errors.empty()) {
    std::string msg = file + ": invalid path (" + std::to_string(errors.size()) + " problems):";
    for (const auto& e : errors) msg += "\n  " + e;
    throw PathError(msg);
  }
  return path;
}

void savePath(const std::string& file, const Path& path) {
  std::ofstream out(file);
  if (!out) throw PathError(file + ": cannot write path file");
  out << formatPath(path);
  out.flush();
  if (!out) throw PathError(file + ": write failed");
}

Path tagSegmentsByCurvature(const Path& path, double threshold, double min_length) {
  std::vector<PathPoint> pts = path.points();
  const size_t n = pts.size();
  std::vector<bool> turn(n);
  for (size_t i = 0; i < n; ++i) turn[i] = std::fabs(path.curvature(i)) > threshold;
  // Join turning runs separated by less than min_length (a bulb turn's curvature reversals),
  // then drop turning runs shorter than min_length.
  for (bool value : {false, true}) {
    size_t i = 0;
    while (i < n) {
      size_t j = i;
      while (j < n && turn[j] == turn[i]) ++j;
      const bool inner = i > 0 && j < n;
      if (turn[i] == value && (value || inner) &&
          path.arcLength(j - 1) - path.arcLength(i) < min_length)
        for (size_t k = i; k < j; ++k) turn[k] = !value;
      i = j;
    }
  }
  int index = 0;
  for (size_t k = 0; k < n; ++k) {
    if (k > 0 && turn[k] != turn[k - 1]) ++index;
    pts[k].segment_type = turn[k] ? SegmentType::kHeadland : SegmentType::kRow;
    pts[k].segment_index = index;
  }
  Path out(std::move(pts), path.curvatureWindow());
  out.metadata = path.metadata;
  return out;
}

// ---------------------------------------------------------------------------------------------
PathRecorder::PathRecorder(const PathRecorderParams& params) : params_(params) {}

PathRecorder::Result PathRecorder::addPose(double time, double x, double y, double lat,
                                           double lon, double alt) {
  if (!std::isfinite(time) || !std::isfinite(x) || !std::isfinite(y)) return Result::kNotFinite;
  if (!(time > last_time_)) return Result::kTimeNotIncreasing;
  PathPoint p;
  p.x = x;
  p.y = y;
  if (std::isfinite(lat) && std::isfinite(lon)) {
    p.lat = lat;
    p.lon = lon;
  }
  if (std::isfinite(alt)) p.alt = alt;
  p.segment_type = type_;
  p.segment_index = index_;
  if (!points_.empty()) {
    const double d = std::hypot(x - points_.back().x, y - points_.back().y);
    if (d > params_.max_jump) return Result::kJump;
    last_time_ = time;
    if (d < params_.min_spacing) {
      pending_ = p;
      has_pending_ = true;
      return Result::kTooClose;
    }
    length_ += d;
  }
  last_time_ = time;
  points_.push_back(p);
  has_pending_ = false;
  return Result::kKept;
}

void PathRecorder::setSegment(SegmentType type) {
  if (type == type_) return;
  type_ = type;
  if (!points_.empty()) ++index_;
}

void PathRecorder::finish() {
  if (!has_pending_ || points_.empty()) return;
  const double d = std::hypot(pending_.x - points_.back().x, pending_.y - points_.back().y);
  if (d >= 0.5 * params_.min_spacing) {
    points_.push_back(pending_);
    length_ += d;
  }
  has_pending_ = false;
}

void PathRecorder::clear() {
  points_.clear();
  has_pending_ = false;
  last_time_ = -std::numeric_limits<double>::infinity();
  length_ = 0.0;
  type_ = SegmentType::kRow;
  index_ = 0;
}

}  // namespace control
}  // namespace cotton_rover
