// gpsd JSON reports -> GpsFix; the covariance rules and the health summary (gpsd_reports.h).
#include "cotton_rover/gps/gpsd_reports.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <sstream>

namespace cotton_rover {
namespace gps {

namespace {
// gpsd's ep* estimates are 95 % confidence; a 2-D 95 % radius is ~2.45 sigma, one axis 1.96.
constexpr double kEp95ToSigma = 1.0 / 1.96;
constexpr double kEph95ToSigma = 1.0 / 2.45;

std::string fmt(double v, int decimals = 3) {
  if (!std::isfinite(v)) return "n/a";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}
}  // namespace

const char* qualityName(GpsQuality q) {
  switch (q) {
    case GpsQuality::kSingle: return "single";
    case GpsQuality::kDgps: return "dgps";
    case GpsQuality::kRtkFloat: return "rtk_float";
    case GpsQuality::kRtkFixed: return "rtk_fixed";
    case GpsQuality::kNone: break;
  }
  return "none";
}

int8_t navSatStatus(GpsQuality q) {
  switch (q) {
    case GpsQuality::kSingle: return 0;
    case GpsQuality::kDgps:
    case GpsQuality::kRtkFloat: return 1;
    case GpsQuality::kRtkFixed: return 2;
    case GpsQuality::kNone: break;
  }
  return -1;
}

std::vector<std::string> GpsParams::validate() const {
  std::vector<std::string> e = common::validateParams(*this);
  if (rtk_float_max_sigma < rtk_fixed_max_sigma)
    e.push_back("rtk_float_max_sigma must be >= rtk_fixed_max_sigma");
  return e;
}

std::optional<double> parseIsoTime(const std::string& text) {
  int y, mo, d, h, mi;
  double s;
  char z = 0;
  int n = 0;
  if (std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%lf%c%n", &y, &mo, &d, &h, &mi, &s, &z, &n) != 7 ||
      z != 'Z' || static_cast<size_t>(n) != text.size())
    return std::nullopt;
  if (y < 1970 || y > 2200 || mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 || !(s >= 0.0) || s >= 61.0)
    return std::nullopt;
  std::tm tm{};
  tm.tm_year = y - 1900;
  tm.tm_mon = mo - 1;
  tm.tm_mday = d;
  tm.tm_hour = h;
  tm.tm_min = mi;
  tm.tm_sec = 0;
  const time_t t = timegm(&tm);
  if (t == static_cast<time_t>(-1)) return std::nullopt;
  return static_cast<double>(t) + s;
}

GpsdReportConverter::GpsdReportConverter(const GpsParams& params) : params_(params) {}

void GpsdReportConverter::setConnected(bool connected, const std::string& detail) {
  connected_ = connected;
  connection_detail_ = detail;
}

FeedResult GpsdReportConverter::feed(const std::string& line, double now) {
  FeedResult res;
  const auto doc = parseJson(line);
  if (!doc || doc->type != JsonValue::Type::kObject) {
    ++garbage_;
    ++rejected_;
    res.kind = FeedResult::Kind::kRejected;
    res.reason = "not a JSON object: '" + line.substr(0, 60) + "'";
    last_reject_ = res.reason;
    return res;
  }
  const auto cls = doc->textAt("class");
  if (!cls) {
    ++rejected_;
    res.kind = FeedResult::Kind::kRejected;
    res.reason = "report without a class";
    last_reject_ = res.reason;
    return res;
  }
  const auto device = doc->textAt("device");
  const std::string watched = params_.watchedDevice();
  if (!watched.empty() && device && *device != watched) {
    res.reason = "report of another device " + *device;
    return res;
  }
  if (*cls == "TPV") return tpv(*doc, now);
  if (*cls == "GST") {
    const auto lat = doc->numberAt("lat"), lon = doc->numberAt("lon"), alt = doc->numberAt("alt");
    if (lat && lon && *lat >= 0.0 && *lon >= 0.0) {
      gst_sigma_[0] = *lon;
      gst_sigma_[1] = *lat;
      gst_sigma_[2] = alt && *alt >= 0.0 ? *alt : std::max(*lat, *lon) * 2.0;
      last_gst_time_ = now;
    }
    res.kind = FeedResult::Kind::kInfo;
    return res;
  }
  if (*cls == "SKY") {
    if (const JsonValue* sats = doc->find("satellites"); sats && sats->type == JsonValue::Type::kArray) {
      int used = 0;
      for (const auto& s : sats->array)
        if (const JsonValue* u = s.find("used"); u && u->type == JsonValue::Type::kBool && u->boolean) ++used;
      sats_used_ = used;
      sats_visible_ = static_cast<int>(sats->array.size());
    } else if (const auto u = doc->numberAt("uSat")) {
      sats_used_ = static_cast<int>(*u);
    }
    if (const auto h = doc->numberAt("hdop")) hdop_ = *h;
    res.kind = FeedResult::Kind::kInfo;
    return res;
  }
  res.reason = "class " + *cls;  // VERSION, DEVICES, WATCH, DEVICE, PPS, ...: nothing to do
  return res;
}

FeedResult GpsdReportConverter::tpv(const JsonValue& r, double now) {
  FeedResult res;
  GpsFix fix;
  fix.receive_time = now;
  fix.device = r.textAt("device").value_or("");
  const auto mode = r.numberAt("mode");
  if (!mode || *mode < 0 || *mode > 3 || *mode != std::floor(*mode)) {
    ++rejected_;
    res.kind = FeedResult::Kind::kRejected;
    res.reason = "TPV without a valid mode";
    last_reject_ = res.reason;
    return res;
  }
  fix.mode = static_cast<int>(*mode);
  if (const auto t = r.textAt("time")) fix.gps_time = parseIsoTime(*t).value_or(GpsFix::kNaN);
  if (fix.mode >= 2) {
    const auto lat = r.numberAt("lat"), lon = r.numberAt("lon");
    if (!lat || !lon || std::fabs(*lat) > 90.0 || std::fabs(*lon) > 180.0) {
      ++rejected_;
      res.kind = FeedResult::Kind::kRejected;
      res.reason = "TPV with a fix but no valid lat/lon";
      last_reject_ = res.reason;
      return res;
    }
    fix.latitude = *lat;
    fix.longitude = *lon;
    if (fix.mode == 3) {
      auto alt = r.numberAt("altHAE");
      if (!alt) alt = r.numberAt("alt");  // gpsd < 3.20: alt is the only altitude
      if (alt && std::fabs(*alt) < 1e5) fix.altitude = *alt;
    }
    // gpsd status: absent or 1 plain GPS, 2 DGPS, 3 RTK fixed, 4 RTK float, 5 dead reckoning
    // only, 6 GNSS + DR, 7 time only, 8 simulated, 9 PPS.
    const int status = static_cast<int>(r.numberAt("status").value_or(1.0));
    switch (status) {
      case 2: fix.quality = GpsQuality::kDgps; break;
      case 3: fix.quality = GpsQuality::kRtkFixed; break;
      case 4: fix.quality = GpsQuality::kRtkFloat; break;
      case 1: case 6: case 9: fix.quality = GpsQuality::kSingle; break;
      default: fix.quality = GpsQuality::kNone; break;
    }
    if (const auto s = r.numberAt("speed"); s && *s >= 0.0) fix.speed = *s;
    if (const auto t = r.numberAt("track")) fix.track = *t;
  }
  if (fix.hasFix()) {
    covariance(r, now, fix);
    last_position_time_ = now;
  } else {
    fix.latitude = fix.longitude = fix.altitude = GpsFix::kNaN;
  }
  ++fixes_;
  last_fix_ = fix;
  res.kind = FeedResult::Kind::kFix;
  res.fix = fix;
  return res;
}

void GpsdReportConverter::covariance(const JsonValue& r, double now, GpsFix& fix) const {
  double se = params_.default_sigma_h, sn = params_.default_sigma_h, su = params_.default_sigma_v;
  bool from_dop = false;
  if (now - last_gst_time_ <= params_.gst_timeout) {
    se = gst_sigma_[0];
    sn = gst_sigma_[1];
    su = gst_sigma_[2];
    fix.sigma_source = "gst";
  } else if (const auto epx = r.numberAt("epx"), epy = r.numberAt("epy"); epx && epy && *epx >= 0 && *epy >= 0) {
    se = *epx * kEp95ToSigma;
    sn = *epy * kEp95ToSigma;
    if (const auto epv = r.numberAt("epv"); epv && *epv >= 0) su = *epv * kEp95ToSigma;
    fix.sigma_source = "epx/epy";
    from_dop = true;
  } else if (const auto eph = r.numberAt("eph"); eph && *eph >= 0) {
    se = sn = *eph * kEph95ToSigma;
    if (const auto epv = r.numberAt("epv"); epv && *epv >= 0) su = *epv * kEp95ToSigma;
    else su = 2.0 * se;
    fix.sigma_source = "eph";
    from_dop = true;
  } else {
    fix.sigma_source = "default";
  }
  if (from_dop) {
    double cap = std::numeric_limits<double>::infinity();
    if (fix.quality == GpsQuality::kRtkFixed) cap = params_.rtk_fixed_max_sigma;
    if (fix.quality == GpsQuality::kRtkFloat) cap = params_.rtk_float_max_sigma;
    se = std::min(se, cap);
    sn = std::min(sn, cap);
    su = std::min(su, 2.0 * cap);
  }
  se = std::max(se, params_.min_sigma);
  sn = std::max(sn, params_.min_sigma);
  su = std::max(su, params_.min_sigma);
  fix.covariance.fill(0.0);
  fix.covariance[0] = se * se;
  fix.covariance[4] = sn * sn;
  fix.covariance[8] = su * su;
  fix.covariance_type = fix.sigma_source == "default" ? 0 : (fix.sigma_source == "gst" ? 2 : 1);
}

GpsHealth GpsdReportConverter::health(double now) const {
  GpsHealth h;
  const double age = now - last_position_time_;
  h.values.push_back({"gpsd", params_.host + ":" + std::to_string(params_.port)});
  h.values.push_back({"connected", connected_ ? "yes" : "no (" + connection_detail_ + ")"});
  h.values.push_back({"quality", last_fix_ ? qualityName(last_fix_->quality) : "none"});
  h.values.push_back({"mode", last_fix_ ? std::to_string(last_fix_->mode) : "n/a"});
  h.values.push_back({"fix age [s]", age < 1e299 ? fmt(age, 2) : "never"});
  h.values.push_back({"satellites used", sats_used_ >= 0 ? std::to_string(sats_used_) : "n/a"});
  h.values.push_back({"satellites visible", sats_visible_ >= 0 ? std::to_string(sats_visible_) : "n/a"});
  h.values.push_back({"hdop", fmt(hdop_, 2)});
  if (last_fix_ && last_fix_->hasFix()) {
    h.values.push_back({"sigma east/north/up [m]", fmt(std::sqrt(last_fix_->covariance[0])) + " / " +
                                                       fmt(std::sqrt(last_fix_->covariance[4])) + " / " +
                                                       fmt(std::sqrt(last_fix_->covariance[8]))});
    h.values.push_back({"sigma source", last_fix_->sigma_source});
  }
  h.values.push_back({"reports", std::to_string(fixes_)});
  h.values.push_back({"rejected lines", std::to_string(rejected_) + " (" + std::to_string(garbage_) + " not JSON)"});
  if (!last_reject_.empty()) h.values.push_back({"last rejected", last_reject_});
  const double report_age = last_fix_ ? now - last_fix_->receive_time : 1e300;
  h.level = 2;
  if (!connected_) {
    h.message = "gpsd not reachable: " + connection_detail_;
  } else if (!last_fix_) {
    h.message = "no report from the receiver";
  } else if (!(report_age <= params_.stale_timeout)) {
    h.message = "stale: no report for " + fmt(report_age, 1) + " s";
  } else if (!last_fix_->hasFix()) {
    h.message = "no fix (receiver reports mode " + std::to_string(last_fix_->mode) + ")";
  } else if (last_fix_->quality == GpsQuality::kRtkFixed) {
    h.level = 0;
    h.message = "RTK fixed";
  } else {
    h.level = 1;
    h.message = std::string("fix but not RTK fixed: ") + qualityName(last_fix_->quality);
  }
  return h;
}

}  // namespace gps
}  // namespace cotton_rover
