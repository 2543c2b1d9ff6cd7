#pragma once
/// @file preflight.h
/// The pre-flight check's logic (ROS-free): every check turns measured inputs into one table row
/// (OK / WARN / FAIL with the measured value); the preflight node only gathers the inputs.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "cotton_rover/common/params.h"

namespace cotton_rover {
namespace preflight {

enum class Level { kOk = 0, kWarn = 1, kFail = 2 };
const char* levelName(Level l);  ///< "OK", "WARN", "FAIL"

/// One row of the table.
struct CheckResult {
  std::string name;    ///< e.g. "imu1 /imu_link1/data"
  Level level = Level::kFail;
  std::string value;   ///< the measured value, e.g. "98.2 Hz, frame imu1_link"
  std::string detail;  ///< why it is not OK (empty when OK)
};

/// Expected rate and frame of one topic (a group in config/preflight.yaml).
struct TopicCheckParams {
  bool enabled = true;        ///< false: the row is skipped
  std::string topic;          ///< the topic watched
  double min_rate = 1.0;      ///< [Hz] slower fails
  double max_rate = 1000.0;   ///< [Hz] faster warns (a wrong driver setting, a duplicate driver)
  std::string frame_id = "any";  ///< the expected header frame ("any" = not checked)

  template <class V>
  void visit(V& v) {
    v.flag("enabled", enabled, "check this topic");
    v.text("topic", topic, {}, "topic watched");
    v.number("min_rate", min_rate, 0.0, 10000.0, "Hz", "slower fails");
    v.number("max_rate", max_rate, 0.0, 100000.0, "Hz", "faster warns");
    v.text("frame_id", frame_id, {}, "expected header frame ('any' = not checked)");
  }
};

/// What arrived on one topic during the observation window.
struct TopicStats {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  size_t count = 0;          ///< messages in the window
  double first = kNaN;       ///< [s] arrival of the first one
  double last = kNaN;        ///< [s] arrival of the last one
  std::string frame_id;      ///< of the last message ("" for messages without a header)
  bool has_header = true;    ///< false: frame not checked
  /// Record one arrival at `now`.
  void add(double now, const std::string& frame) {
    if (count == 0) first = now;
    last = now;
    frame_id = frame;
    ++count;
  }
};

/// Serial link health as carried by cotton_rover/LinkStatus (state: 0 down, 1 connecting,
/// 2 up, 3 stale).
struct LinkSnapshot {
  bool received = false;   ///< a status message arrived at all
  int state = 0;
  int protocol_version = 0;
  uint32_t faults = 0;     ///< the controller's fault bits
};

/// Everything in config/preflight.yaml.
struct PreflightParams {
  double window = 5.0;           ///< [s] observation window before the table
  bool repeat = true;            ///< keep checking, republishing (and printing on a change) every window
  TopicCheckParams imu1, imu2, gps, left_image, right_image, left_info, right_info, drive_status,
      manipulator_status;
  std::string base_frame = "base_link";
  std::string tf_frames = "imu1_link imu2_link gps_link camera_left_optical_frame camera_right_optical_frame manipulator_link";
  bool require_rtk_fixed = true; ///< GPS not RTK fixed: FAIL (false: WARN)
  std::string navigation_ns = "/navigation";  ///< the navigation node's parameters (the path)
  std::string pose_topic = "/odometry/global";  ///< the rover's pose in map (start distance)
  double max_start_distance = 3.0;  ///< [m] farther from the path's first point fails
  std::string recording_dir = "~/.ros/cotton_rover/runs";
  double min_free_space = 2.0;   ///< [GB] less free space there fails (less than twice: WARN)
  int min_year = 2024;           ///< a system clock before this year fails (no RTC, no NTP)
  double max_clock_offset = 2.0; ///< [s] system clock vs GPS time; more fails

  PreflightParams();
  template <class V>
  void visit(V& v) {
    v.number("window", window, 0.5, 600.0, "s", "observation window before the table");
    v.flag("repeat", repeat, "keep checking every window");
    v.group("imu1", imu1);
    v.group("imu2", imu2);
    v.group("gps", gps);
    v.group("left_image", left_image);
    v.group("right_image", right_image);
    v.group("left_info", left_info);
    v.group("right_info", right_info);
    v.group("drive_status", drive_status);
    v.group("manipulator_status", manipulator_status);
    v.text("base_frame", base_frame, {}, "robot body frame");
    v.text("tf_frames", tf_frames, {}, "space-separated frames that need a transform from base_frame");
    v.flag("require_rtk_fixed", require_rtk_fixed, "GPS not RTK fixed fails (else warns)");
    v.text("navigation_ns", navigation_ns, {}, "namespace of the navigation node's parameters");
    v.text("pose_topic", pose_topic, {}, "nav_msgs/Odometry of base_link in map");
    v.number("max_start_distance", max_start_distance, 0.1, 1000.0, "m", "farthest start from the path");
    v.text("recording_dir", recording_dir, {}, "where the run is recorded");
    v.number("min_free_space", min_free_space, 0.0, 10000.0, "GB", "free space needed there");
    v.integer("min_year", min_year, 2000, 2100, "", "clock before this year fails");
    v.number("max_clock_offset", max_clock_offset, 0.01, 3600.0, "s", "system clock vs GPS time");
  }
  std::vector<std::string> validate() const;
  /// The tf_frames list split at spaces.
  std::vector<std::string> tfFrames() const;
};

/// Rate and frame of one topic seen for `window` seconds.
CheckResult checkTopic(const std::string& name, const TopicCheckParams& p, const TopicStats& s, double window);
/// GPS fix quality from the last NavSatFix status (-1..2; nullopt = none arrived).
CheckResult checkGpsFix(std::optional<int> status, bool require_rtk_fixed);
/// A serial link: up, and the controller's protocol version equal to `expected_version`.
CheckResult checkLink(const std::string& name, const LinkSnapshot& link, int expected_version);
/// TF from base to `frame`: `error` empty = available.
CheckResult checkTransform(const std::string& base, const std::string& frame, const std::string& error);
/// The path: `error` empty = loaded and valid (`description` says which path).
CheckResult checkPath(const std::string& description, const std::string& error);
/// Distance [m] of the rover from the path's start; nullopt = unknown (`why`).
CheckResult checkStartDistance(std::optional<double> distance, double max_distance, const std::string& how,
                               const std::string& why);
/// Free space in `dir` (the nearest existing parent; "~" expanded from $HOME).
CheckResult checkDiskSpace(const std::string& dir, double min_free_gb);
/// The system clock `now` [s since 1970] and, when known, the GPS time of a recent fix.
CheckResult checkClock(double now, std::optional<double> gps_offset, int min_year, double max_offset);

/// Ground distance [m] between two WGS-84 points (spherical, good to ~0.5 % over a field).
double groundDistance(double lat1, double lon1, double lat2, double lon2);
/// "~/x" -> "$HOME/x".
std::string expandHome(const std::string& path);

/// Worst level of `rows` (OK for none).
Level overall(const std::vector<CheckResult>& rows);
/// "name: detail; name: detail" of the FAIL rows (the reason the harvest is blocked).
std::string failReason(const std::vector<CheckResult>& rows);
/// The printed table: one line per check, aligned, with a verdict line.
std::string formatTable(const std::vector<CheckResult>& rows);

}  // namespace preflight
}  // namespace cotton_rover
