#pragma once
/// @file status.h
/// What the operator's status page shows (ROS-free): a plain model the status_page node fills
/// from the rover's topics, and its JSON for the page's script.  Times are the caller's clock [s].
#include <cstdint>
#include <deque>
#include <limits>
#include <string>
#include <vector>

#include "cotton_rover/task/harvest.h"

namespace cotton_rover {
namespace operator_view {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// navigation/status (cotton_rover/NavigationStatus).
struct NavigationSummary {
  double received = kNaN;
  std::string state;            ///< control::navStateName: "FOLLOWING", "FAULT", ...
  double progress = kNaN;       ///< [m] along the path
  double path_length = kNaN;    ///< [m]
  double cross_track = kNaN;    ///< [m] + = left of the path
  double speed_command = kNaN;  ///< [m/s]
  std::string message;          ///< reason of FAULT / FINISHED
};

/// The GPS receiver's fix (sensor_msgs/NavSatFix on /gps/fix).
struct GpsSummary {
  double received = kNaN;
  int status = -1;          ///< NavSatStatus.status: -1 no fix, 0 fix, 1 SBAS, 2 GBAS
  double latitude = kNaN;   ///< [deg]
  double longitude = kNaN;  ///< [deg]
  double sigma_h = kNaN;    ///< [m] horizontal 1-sigma from the covariance, NaN = unknown
};

/// One problem the operator should see (a diagnostic at WARN/ERROR, a harvest or navigation
/// fault, a failed pre-flight).
struct Problem {
  std::string source;  ///< e.g. "diagnostics gps", "harvest", "preflight"
  std::string level;   ///< "ERROR" or "WARN"
  std::string text;
};

/// Everything the page shows.
struct RoverStatus {
  task::HarvestStatus harvest;   ///< the harvest node's harvest/state
  double harvest_received = kNaN;  ///< its arrival [s], NaN = never
  NavigationSummary navigation;
  GpsSummary gps;
  double speed = kNaN;           ///< [m/s] measured, from the pose topic's twist
  double speed_received = kNaN;  ///< arrival of that pose
  int preflight_ok = -1;         ///< preflight/ok: -1 unknown, 0 false, 1 true
  std::string preflight_summary; ///< first status of preflight/report
  std::vector<Problem> diagnostics;  ///< latest WARN/ERROR entries of /diagnostics, by name
  std::deque<std::string> events;    ///< latest harvest/events texts, newest last
};

/// Names of NavSatStatus.status: "no fix", "single", "float/DGPS", "RTK fixed".
std::string gpsStatusName(int status);

/// Replace the diagnostics entry of the same source (or add it); an OK entry removes it.
/// At most `max_entries` are kept (the oldest dropped).
void updateDiagnostic(std::vector<Problem>& list, const std::string& source, int level,
                      const std::string& text, size_t max_entries = 32);

/// Append one event text, keeping the newest `max_events`.
void addEvent(std::deque<std::string>& events, const std::string& text, size_t max_events);

/// Whether the page lists a harvest/events entry of this type (HarvestEvent.msg numbering): not
/// state transitions (0) nor boll detections (1), too many to read on a phone; picks, skips,
/// faults, commands and warnings are.
bool listedEvent(int type);

/// "type name: text", without repeating the name when the text starts with it.
std::string eventLine(const std::string& type_name, const std::string& text);

/// Every problem to show now: the harvest fault and e-stop, a navigation FAULT, a failed
/// pre-flight, the WARN/ERROR diagnostics, and each input silent for longer than `stale_after`.
std::vector<Problem> currentProblems(const RoverStatus& s, double now, double stale_after);

/// The status as one JSON object for the page's script (non-finite numbers are null; every
/// age in seconds at `now`).  `control` says whether the page accepts commands (a token is set).
std::string statusJson(const RoverStatus& s, double now, double stale_after, bool control);

/// `text` as a JSON string literal (quotes included; control characters escaped).
std::string jsonString(const std::string& text);

}  // namespace operator_view
}  // namespace cotton_rover
