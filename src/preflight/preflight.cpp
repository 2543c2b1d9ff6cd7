// Pre-flight checks: measured inputs -> OK / WARN / FAIL rows, and the printed table.
#include "cotton_rover/preflight/preflight.h"

#include <sys/statvfs.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <sstream>

namespace cotton_rover {
namespace preflight {

namespace {

std::string fmt(double v, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

CheckResult row(std::string name, Level level, std::string value, std::string detail = {}) {
  return CheckResult{std::move(name), level, std::move(value), std::move(detail)};
}

TopicCheckParams topic(const char* t, double lo, double hi, const char* frame) {
  TopicCheckParams p;
  p.topic = t;
  p.min_rate = lo;
  p.max_rate = hi;
  p.frame_id = frame;
  return p;
}

}  // namespace

const char* levelName(Level l) {
  switch (l) {
    case Level::kOk: return "OK";
    case Level::kWarn: return "WARN";
    case Level::kFail: break;
  }
  return "FAIL";
}

PreflightParams::PreflightParams()
    : imu1(topic("/imu_link1/data", 50.0, 1000.0, "imu1_link")),
      imu2(topic("/imu_link2/data", 50.0, 1000.0, "imu2_link")),
      gps(topic("/gps/fix", 0.8, 50.0, "gps_link")),
      left_image(topic("camera/left/image_raw", 5.0, 120.0, "camera_left_optical_frame")),
      right_image(topic("camera/right/image_raw", 5.0, 120.0, "camera_right_optical_frame")),
      left_info(topic("camera/left/camera_info", 5.0, 120.0, "camera_left_optical_frame")),
      right_info(topic("camera/right/camera_info", 5.0, 120.0, "camera_right_optical_frame")),
      drive_status(topic("drive/status", 10.0, 1000.0, "any")),
      manipulator_status(topic("manipulator/status", 10.0, 1000.0, "any")) {}

std::vector<std::string> PreflightParams::validate() const {
  std::vector<std::string> e = common::validateParams(*this);
  const std::pair<const char*, const TopicCheckParams*> topics[] = {
      {"imu1", &imu1}, {"imu2", &imu2}, {"gps", &gps}, {"left_image", &left_image}, {"right_image", &right_image},
      {"left_info", &left_info}, {"right_info", &right_info}, {"drive_status", &drive_status},
      {"manipulator_status", &manipulator_status}};
  for (const auto& [name, t] : topics)
    if (t->max_rate < t->min_rate) e.push_back(std::string(name) + "/max_rate must be >= min_rate");
  return e;
}

std::vector<std::string> PreflightParams::tfFrames() const {
  std::vector<std::string> out;
  std::istringstream s(tf_frames);
  for (std::string f; s >> f;) out.push_back(f);
  return out;
}

CheckResult checkTopic(const std::string& name, const TopicCheckParams& p, const TopicStats& s, double window) {
  const std::string label = name + " " + p.topic;
  if (s.count == 0) return row(label, Level::kFail, "no message", "nothing on " + p.topic + " for " + fmt(window, 1) + " s");
  // Rate from the spacing of the messages when there are several, else from the window.
  const double rate = s.count >= 2 && s.last > s.first ? (s.count - 1) / (s.last - s.first) : s.count / window;
  std::string value = fmt(rate, 1) + " Hz";
  if (s.has_header && p.frame_id != "any") value += ", frame '" + s.frame_id + "'";
  if (s.has_header && p.frame_id != "any" && s.frame_id != p.frame_id)
    return row(label, Level::kFail, value, "frame '" + s.frame_id + "', expected '" + p.frame_id + "'");
  if (rate < p.min_rate)
    return row(label, Level::kFail, value, "slower than " + fmt(p.min_rate, 1) + " Hz");
  if (rate > p.max_rate)
    return row(label, Level::kWarn, value, "faster than " + fmt(p.max_rate, 1) + " Hz (two drivers?)");
  return row(label, Level::kOk, value);
}

CheckResult checkGpsFix(std::optional<int> status, bool require_rtk_fixed) {
  const std::string label = "gps fix quality";
  if (!status) return row(label, Level::kFail, "no fix message", "no NavSatFix arrived (gps_node, gpsd, receiver?)");
  static const char* names[] = {"no fix", "single", "dgps/rtk float (SBAS_FIX)", "rtk fixed (GBAS_FIX)"};
  const int s = std::clamp(*status, -1, 2);
  const std::string value = names[s + 1];
  if (s == 2) return row(label, Level::kOk, value);
  return row(label, require_rtk_fixed ? Level::kFail : Level::kWarn, value,
             "not RTK fixed: check the base station / corrections (docs/jetson.md)");
}

CheckResult checkLink(const std::string& name, const LinkSnapshot& link, int expected_version) {
  const std::string label = name + " link";
  if (!link.received) return row(label, Level::kFail, "no status", "the bridge publishes nothing (not running?)");
  static const char* states[] = {"down", "connecting", "up", "stale"};
  const std::string state = link.state >= 0 && link.state <= 3 ? states[link.state] : "state " + std::to_string(link.state);
  std::string value = state + ", protocol v" + std::to_string(link.protocol_version);
  if (link.state != 2) return row(label, Level::kFail, value, "link " + state + ": controller not connected (port, cable, power?)");
  if (link.protocol_version != expected_version)
    return row(label, Level::kFail, value,
               "firmware speaks protocol v" + std::to_string(link.protocol_version) + ", this software v" +
                   std::to_string(expected_version) + ": reflash (firmware/README.md)");
  if (link.faults != 0) {
    value += ", faults 0x" + [&] { char b[16]; std::snprintf(b, sizeof b, "%x", link.faults); return std::string(b); }();
    return row(label, Level::kWarn, value, "controller reports faults");
  }
  return row(label, Level::kOk, value);
}

CheckResult checkTransform(const std::string& base, const std::string& frame, const std::string& error) {
  const std::string label = "tf " + base + " -> " + frame;
  if (error.empty()) return row(label, Level::kOk, "available");
  return row(label, Level::kFail, "missing", error);
}

CheckResult checkPath(const std::string& description, const std::string& error) {
  if (error.empty()) return row("path", Level::kOk, description);
  return row("path", Level::kFail, description.empty() ? "not loaded" : description, error);
}

CheckResult checkStartDistance(std::optional<double> distance, double max_distance, const std::string& how,
                               const std::string& why) {
  const std::string label = "distance to path start";
  if (!distance) return row(label, Level::kFail, "unknown", why);
  const std::string value = fmt(*distance, 2) + " m (" + how + ")";
  if (!(*distance <= max_distance))
    return row(label, Level::kFail, value, "farther than " + fmt(max_distance, 1) + " m: drive the rover to the start");
  return row(label, Level::kOk, value);
}

std::string expandHome(const std::string& path) {
  if (path.empty() || path[0] != '~') return path;
  const char* home = std::getenv("HOME");
  return std::string(home ? home : "") + path.substr(1);
}

CheckResult checkDiskSpace(const std::string& dir, double min_free_gb) {
  const std::string label = "disk space " + dir;
  std::string p = expandHome(dir);
  struct statvfs st {};
  // The directory may not exist yet (created by the first recording): use its nearest parent.
  while (statvfs(p.c_str(), &st) != 0) {
    const size_t slash = p.find_last_of('/');
    if (slash == std::string::npos || p == "/") return row(label, Level::kFail, "unknown", "cannot stat " + dir);
    p = slash == 0 ? "/" : p.substr(0, slash);
  }
  const double free_gb = static_cast<double>(st.f_bavail) * static_cast<double>(st.f_frsize) / 1e9;
  const std::string value = fmt(free_gb, 1) + " GB free";
  if (free_gb < min_free_gb)
    return row(label, Level::kFail, value, "less than " + fmt(min_free_gb, 1) + " GB for the recording");
  if (free_gb < 2.0 * min_free_gb) return row(label, Level::kWarn, value, "less than twice the minimum");
  return row(label, Level::kOk, value);
}

CheckResult checkClock(double now, std::optional<double> gps_offset, int min_year, double max_offset) {
  const std::string label = "system clock";
  const time_t t = static_cast<time_t>(now);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  std::string value = b;
  if (tm.tm_year + 1900 < min_year)
    return row(label, Level::kFail, value, "before " + std::to_string(min_year) + ": set the clock (NTP / GPS, docs/jetson.md)");
  if (!gps_offset) return row(label, Level::kWarn, value + ", no GPS time", "not compared with GPS time");
  value += ", GPS " + std::string(*gps_offset >= 0 ? "+" : "") + fmt(*gps_offset, 3) + " s";
  if (!(std::fabs(*gps_offset) <= max_offset))
    return row(label, Level::kFail, value, "differs from GPS time by more than " + fmt(max_offset, 2) + " s");
  return row(label, Level::kOk, value);
}

double groundDistance(double lat1, double lon1, double lat2, double lon2) {
  constexpr double kR = 6371008.8;
  const double d2r = M_PI / 180.0;
  const double p1 = lat1 * d2r, p2 = lat2 * d2r;
  const double a = std::pow(std::sin((p2 - p1) / 2), 2) + std::cos(p1) * std::cos(p2) * std::pow(std::sin((lon2 - lon1) * d2r / 2), 2);
  return 2.0 * kR * std::asin(std::min(1.0, std::sqrt(a)));
}

Level overall(const std::vector<CheckResult>& rows) {
  Level l = Level::kOk;
  for (const auto& r : rows) l = std::max(l, r.level);
  return l;
}

std::string failReason(const std::vector<CheckResult>& rows) {
  std::string out;
  for (const auto& r : rows)
    if (r.level == Level::kFail) out += (out.empty() ? "" : "; ") + r.name + ": " + (r.detail.empty() ? r.value : r.detail);
  return out;
}

std::string formatTable(const std::vector<CheckResult>& rows) {
  size_t wn = 5, wv = 8;
  for (const auto& r : rows) {
    wn = std::max(wn, r.name.size());
    wv = std::max(wv, std::min<size_t>(r.value.size(), 48));
  }
  std::ostringstream s;
  auto pad = [](const std::string& t, size_t w) { return t.size() >= w ? t : t + std::string(w - t.size(), ' '); };
  s << pad("check", wn) << "  " << pad("result", 6) << "  " << pad("measured", wv) << "  detail\n";
  s << std::string(wn + wv + 24, '-') << "\n";
  size_t n[3] = {0, 0, 0};
  for (const auto& r : rows) {
    ++n[static_cast<int>(r.level)];
    s << pad(r.name, wn) << "  " << pad(levelName(r.level), 6) << "  " << pad(r.value, wv) << "  " << r.detail << "\n";
  }
  const Level l = overall(rows);
  s << "pre-flight " << (l == Level::kFail ? "FAILED" : "PASSED") << ": " << n[0] << " OK, " << n[1] << " WARN, "
    << n[2] << " FAIL" << (l == Level::kFail ? " - the harvest will not start" : "") << "\n";
  return s.str();
}

}  // namespace preflight
}  // namespace cotton_rover
