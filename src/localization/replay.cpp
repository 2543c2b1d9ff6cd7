// Offline replay core: stamp-ordered processing, trajectory recording, CSV and JSON output.
#include "cotton_rover/localization/replay.h"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace cotton_rover {
namespace localization {

namespace {

/// JSON number, or null when not finite.
std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

std::string pointJson(const TrajectoryPoint& p) {
  std::ostringstream s;
  s << "{\"stamp\": " << num(p.stamp) << ", \"x\": " << num(p.x(kX)) << ", \"y\": "
    << num(p.x(kY)) << ", \"z\": " << num(p.x(kZ)) << ", \"roll\": " << num(p.x(kRoll))
    << ", \"pitch\": " << num(p.x(kPitch)) << ", \"yaw\": " << num(p.x(kYaw)) << "}";
  return s.str();
}

bool writeTrajectory(const std::string& path, const std::vector<TrajectoryPoint>& points) {
  std::ofstream f(path);
  if (!f) return false;
  f << "stamp,x,y,z,roll,pitch,yaw,vx,vy,vz,vroll,vpitch,vyaw,ax,ay,az\n" << std::setprecision(10);
  for (const auto& p : points) {
    f << p.stamp;
    for (int i = 0; i < kStateSize; ++i) f << "," << p.x(i);
    f << "\n";
  }
  return static_cast<bool>(f);
}

}  // namespace

Replayer::Replayer(const LocalizationParams& params)
    : filter_(params), window_(params.reorder_window) {}

void Replayer::addImu(int index, const ImuSample& imu) {
  Item item;
  item.kind = index == 0 ? 0 : 1;
  item.imu = imu;
  push(imu.stamp, std::move(item));
}

void Replayer::addOdometry(const OdomSample& odom) {
  Item item;
  item.kind = 2;
  item.odom = odom;
  push(odom.stamp, std::move(item));
}

void Replayer::addFix(const FixSample& fix) {
  Item item;
  item.kind = 3;
  item.fix = fix;
  push(fix.stamp, std::move(item));
}

void Replayer::push(double stamp, Item item) {
  ++messages_;
  if (!std::isfinite(stamp)) {  // let the filter reject and count it
    process(item);
    return;
  }
  queue_.emplace(stamp, std::move(item));  // equal stamps keep arrival order
  newest_ = std::max(newest_, stamp);
  processUpTo(newest_ - window_);
}

void Replayer::flush() { processUpTo(1e300); }

void Replayer::processUntil(double now) { processUpTo(now - window_); }

void Replayer::processUpTo(double stamp) {
  while (!queue_.empty() && queue_.begin()->first <= stamp) {
    process(queue_.begin()->second);
    queue_.erase(queue_.begin());
  }
}

void Replayer::process(const Item& item) {
  double stamp = 0.0;
  FilterOutcome outcome;
  switch (item.kind) {
    case 0:
    case 1:
      outcome = filter_.addImu(item.kind, item.imu);
      stamp = item.imu.stamp;
      break;
    case 2:
      outcome = filter_.addOdometry(item.odom);
      stamp = item.odom.stamp;
      break;
    default:
      outcome = filter_.addFix(item.fix);
      stamp = item.fix.stamp;
      break;
  }
  if (observer_) observer_(item.kind, outcome, item.kind == 3 ? &item.fix : nullptr);
  if (!std::isfinite(stamp)) return;
  if (filter_.local().initialized() && std::isfinite(filter_.local().state().sum()))
    local_.push_back({filter_.local().time(), filter_.local().state()});
  if (filter_.gpsFused() && std::isfinite(filter_.global().state().sum()))
    global_.push_back({filter_.global().time(), filter_.global().state()});
  if (filter_.parameters().enabled())
    parameters_.emplace_back(stamp, filter_.parameters().estimate());
}

bool Replayer::writeCsv(const std::string& dir, std::string* error) const {
  if (::mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST) {
    if (error) *error = "cannot create " + dir + ": " + std::strerror(errno);
    return false;
  }
  if (!writeTrajectory(dir + "/local.csv", local_) ||
      (!global_.empty() && !writeTrajectory(dir + "/global.csv", global_))) {
    if (error) *error = "cannot write trajectories into " + dir;
    return false;
  }
  if (!parameters_.empty()) {
    std::ofstream f(dir + "/parameters.csv");
    f << "stamp,odometry_scale,slip_lateral,bias0_x,bias0_y,bias0_z,bias1_x,bias1_y,bias1_z\n"
      << std::setprecision(10);
    for (const auto& p : parameters_) {
      f << p.first;
      for (int i = 0; i < kParamSize; ++i) f << "," << p.second(i);
      f << "\n";
    }
    if (!f) {
      if (error) *error = "cannot write " + dir + "/parameters.csv";
      return false;
    }
  }
  return true;
}

std::string Replayer::summaryJson(double cpu_seconds, const std::string& bag) const {
  std::ostringstream s;
  s << "{\n";
  if (!bag.empty()) s << "  \"bag\": \"" << bag << "\",\n";
  s << "  \"messages\": " << messages_ << ",\n";
  s << "  \"cpu_seconds\": " << num(cpu_seconds) << ",\n";
  s << "  \"messages_per_second\": "
    << num(cpu_seconds > 0.0 ? messages_ / cpu_seconds : 0.0) << ",\n";
  s << "  \"cpu_us_per_message\": " << num(messages_ > 0 ? 1e6 * cpu_seconds / messages_ : 0.0)
    << ",\n";
  s << "  \"final\": {";
  bool first = true;
  if (!local_.empty()) {
    s << "\n    \"local\": " << pointJson(local_.back());
    first = false;
  }
  if (!global_.empty()) s << (first ? "" : ",") << "\n    \"global\": " << pointJson(global_.back());
  s << "\n  },\n";
  const ParameterFilter& pf = filter_.parameters();
  s << "  \"parameters\": {\"enabled\": " << (pf.enabled() ? "true" : "false")
    << ", \"updates\": " << pf.updates() << ", \"odometry_scale\": " << num(pf.odometryScale())
    << ", \"slip_lateral\": " << num(pf.slipLateral()) << ", \"gyro_bias_imu0\": ["
    << num(pf.gyroBias(0).x()) << ", " << num(pf.gyroBias(0).y()) << ", "
    << num(pf.gyroBias(0).z()) << "], \"gyro_bias_imu1\": [" << num(pf.gyroBias(1).x()) << ", "
    << num(pf.gyroBias(1).y()) << ", " << num(pf.gyroBias(1).z()) << "]},\n";
  s << "  \"sensors\": {";
  const char* const* names = kSensorNames;
  for (int i = 0; i < kSensorCount; ++i) {
    const SensorMonitor& m = filter_.monitor(static_cast<SensorId>(i));
    s << (i ? ", " : "") << "\"" << names[i] << "\": {\"accepted\": " << m.accepted()
      << ", \"rejected\": " << m.rejected() << ", \"last_reason\": \""
      << reasonName(m.lastReason()) << "\"}";
  }
  s << "}\n}\n";
  return s.str();
}

}  // namespace localization
}  // namespace cotton_rover
