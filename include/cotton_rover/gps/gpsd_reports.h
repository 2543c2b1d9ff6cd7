#pragma once
/// @file gpsd_reports.h
/// gpsd's JSON reports (TPV, GST, SKY; gpsd 3.x protocol) -> a NavSatFix-like GpsFix, ROS-free.
///
/// Fix quality from TPV "status" (gpsd >= 3.21: 2 DGPS, 3 RTK fixed, 4 RTK float; absent = plain
/// GPS) and "mode" (0/1 no fix, 2 2-D, 3 3-D).  Covariance, best source first: the receiver's
/// own GST pseudorange error statistics (1 sigma, when a GST arrived within gst_timeout), then
/// TPV epx/epy/epv (gpsd's 95 % estimates from DOP), then eph, then default_sigma_*.  The DOP
/// estimates know nothing of RTK corrections, so in RTK states they are capped (rtk_*_max_sigma).
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "cotton_rover/common/params.h"
#include "cotton_rover/gps/json.h"

namespace cotton_rover {
namespace gps {

/// Fix quality, worst to best.
enum class GpsQuality { kNone = 0, kSingle, kDgps, kRtkFloat, kRtkFixed };

/// "none", "single", "dgps", "rtk_float", "rtk_fixed".
const char* qualityName(GpsQuality q);

/// sensor_msgs/NavSatStatus.status for `q`: none -1 (NO_FIX), single 0 (FIX), DGPS and RTK float
/// 1 (SBAS_FIX: differentially corrected, not integer-fixed), RTK fixed 2 (GBAS_FIX).
int8_t navSatStatus(GpsQuality q);

/// Parameters of gps_node (config/gps.yaml).
struct GpsParams {
  std::string host = "localhost";  ///< gpsd host
  int port = 2947;                 ///< gpsd TCP port
  std::string device = "any";       ///< watch only this receiver ("any" = every device gpsd has)
  int baud = 0;                    ///< ask gpsd to switch `device` to this rate (0 = leave it)
  std::string frame_id = "gps_link";
  double gst_timeout = 1.5;        ///< [s] a GST older than this is not used for the covariance
  double default_sigma_h = 10.0;   ///< [m] horizontal sigma when gpsd gives no estimate
  double default_sigma_v = 20.0;   ///< [m] vertical sigma when gpsd gives no estimate
  double min_sigma = 0.005;        ///< [m] floor of every sigma
  double rtk_fixed_max_sigma = 0.05;  ///< [m] cap of DOP-based sigmas while RTK fixed
  double rtk_float_max_sigma = 0.5;   ///< [m] cap of DOP-based sigmas while RTK float
  double stale_timeout = 2.0;      ///< [s] no fix report for this long: diagnostic ERROR (stale)
  double reconnect_interval = 1.0; ///< [s] between attempts to reach gpsd
  double diagnostic_period = 1.0;  ///< [s] /diagnostics period
  double warn_period = 5.0;        ///< [s] at most one warning per kind per this period

  template <class V>
  void visit(V& v) {
    v.text("host", host, {}, "gpsd host name or address");
    v.integer("port", port, 1, 65535, "", "gpsd TCP port");
    v.text("device", device, {}, "receiver device to watch ('any' = every device of gpsd)");
    v.integer("baud", baud, 0, 4000000, "baud", "ask gpsd to set the receiver's rate (0 = leave)");
    v.text("frame_id", frame_id, {}, "frame of the antenna");
    v.number("gst_timeout", gst_timeout, 0.1, 10.0, "s", "GST age limit for the covariance");
    v.number("default_sigma_h", default_sigma_h, 0.01, 1000.0, "m", "horizontal sigma without estimate");
    v.number("default_sigma_v", default_sigma_v, 0.01, 1000.0, "m", "vertical sigma without estimate");
    v.number("min_sigma", min_sigma, 0.0, 1.0, "m", "floor of every sigma");
    v.number("rtk_fixed_max_sigma", rtk_fixed_max_sigma, 0.001, 10.0, "m", "DOP sigma cap, RTK fixed");
    v.number("rtk_float_max_sigma", rtk_float_max_sigma, 0.001, 100.0, "m", "DOP sigma cap, RTK float");
    v.number("stale_timeout", stale_timeout, 0.2, 60.0, "s", "no fix report this long = stale");
    v.number("reconnect_interval", reconnect_interval, 0.1, 60.0, "s", "gpsd reconnect period");
    v.number("diagnostic_period", diagnostic_period, 0.1, 60.0, "s", "/diagnostics period");
    v.number("warn_period", warn_period, 0.1, 600.0, "s", "warning throttle");
  }
  std::vector<std::string> validate() const;
  /// `device` with "any" mapped to "" (every device).
  std::string watchedDevice() const { return device == "any" ? std::string() : device; }
};

/// One position report (what sensor_msgs/NavSatFix carries, plus gpsd's extras).
struct GpsFix {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double receive_time = 0.0;  ///< [s] caller's clock when the report arrived
  double gps_time = kNaN;     ///< [s since 1970, UTC] the receiver's time of the fix, NaN = none
  std::string device;         ///< gpsd's device path
  int mode = 0;               ///< gpsd mode: 0/1 no fix, 2 2-D, 3 3-D
  GpsQuality quality = GpsQuality::kNone;
  double latitude = kNaN;     ///< [deg], NaN without a fix
  double longitude = kNaN;    ///< [deg]
  double altitude = kNaN;     ///< [m] above the WGS-84 ellipsoid (altHAE), NaN on a 2-D fix
  std::array<double, 9> covariance{};  ///< ENU [m^2], row-major, diagonal
  /// sensor_msgs/NavSatFix covariance type: 0 unknown, 1 approximated, 2 diagonal known.
  uint8_t covariance_type = 0;
  std::string sigma_source;   ///< "gst", "epx/epy", "eph", "default" or "" (no fix)
  double speed = kNaN;        ///< [m/s] over ground
  double track = kNaN;        ///< [deg] course over ground, from north clockwise
  bool hasFix() const { return quality != GpsQuality::kNone; }
};

/// What one line did.
struct FeedResult {
  enum class Kind { kFix, kInfo, kIgnored, kRejected };
  Kind kind = Kind::kIgnored;
  std::optional<GpsFix> fix;   ///< kFix: the report (also no-fix TPVs: quality kNone)
  std::string reason;          ///< kRejected / kIgnored: why
};

/// Health for the diagnostic: 0 OK, 1 WARN, 2 ERROR (diagnostic_msgs levels).
struct GpsHealth {
  int level = 2;
  std::string message;
  std::vector<std::pair<std::string, std::string>> values;
};

/// Parse ISO 8601 UTC "YYYY-MM-DDThh:mm:ss[.fff]Z" to seconds since 1970; nullopt if malformed.
std::optional<double> parseIsoTime(const std::string& text);

/// Turns gpsd's report lines into fixes and keeps the statistics for the diagnostic.
class GpsdReportConverter {
 public:
  explicit GpsdReportConverter(const GpsParams& params);

  /// One line from gpsd's socket (without the newline), arrived at `now` [s].
  FeedResult feed(const std::string& line, double now);
  /// Connection state, reported by the caller (affects health()).
  void setConnected(bool connected, const std::string& detail = {});
  GpsHealth health(double now) const;

  uint64_t fixes() const { return fixes_; }
  uint64_t rejected() const { return rejected_; }
  const std::optional<GpsFix>& lastFix() const { return last_fix_; }

 private:
  FeedResult tpv(const JsonValue& r, double now);
  void covariance(const JsonValue& r, double now, GpsFix& fix) const;

  GpsParams params_;
  bool connected_ = false;
  std::string connection_detail_ = "not connected yet";
  double last_gst_time_ = -1e300;
  double gst_sigma_[3] = {0, 0, 0};  // east (lon), north (lat), up
  int sats_used_ = -1, sats_visible_ = -1;
  double hdop_ = GpsFix::kNaN;
  std::optional<GpsFix> last_fix_;      // last TPV (any quality)
  double last_position_time_ = -1e300;  // last TPV with a position
  uint64_t fixes_ = 0, rejected_ = 0, garbage_ = 0;
  std::string last_reject_;
};

}  // namespace gps
}  // namespace cotton_rover
