#pragma once
/// @file clock_sync.h
/// Map a controller's millisecond clock (its status `uptime_ms`) onto host time, so a status is
/// stamped when the controller sampled it rather than when the bridge happened to read it.
/// Host time = controller time + offset, where the offset is the minimum of
/// (receive time - controller time) over a sliding window: the least-delayed frame sets it, so
/// serial and scheduling jitter do not reach the stamps, and the window follows clock drift.

#include <cstdint>
#include <deque>
#include <utility>

namespace cotton_rover {
namespace hardware {

class ClockSync {
 public:
  /// @param window  how long a low offset is remembered [s] (drift of a 16 MHz crystal: < 1 ms).
  explicit ClockSync(double window = 10.0) : window_(window) {}

  /// Host time [s] of a sample taken at controller time `controller_ms`, received at host time
  /// `receive` [s].  A controller clock that runs backwards (reboot, wrap) restarts the mapping.
  /// Never later than `receive`.
  double toHost(uint32_t controller_ms, double receive);

  void reset() { samples_.clear(); have_last_ = false; }

 private:
  double window_;
  std::deque<std::pair<double, double>> samples_;  ///< (receive time, offset), offsets ascending
  bool have_last_ = false;
  uint32_t last_ms_ = 0;
  double unwrapped_ = 0.0;  ///< controller time [s], continuous across 32-bit wrap
};

}  // namespace hardware
}  // namespace cotton_rover
