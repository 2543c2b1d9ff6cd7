#pragma once
/// @file command_watchdog.h
/// Command watchdog shared by both controllers: no valid command for the timeout -> expired.
/// Plain C++ (no Arduino headers); time is passed in, wrap-around safe.

#include <stdint.h>

namespace cotton_rover {
namespace firmware {

constexpr uint32_t kCommandTimeoutMs = 250;  ///< issue 4: 250 ms without a valid command

class CommandWatchdog {
 public:
  explicit CommandWatchdog(uint32_t timeout_ms = kCommandTimeoutMs) : timeout_ms_(timeout_ms) {}
  /// A valid command arrived at @p now_ms.
  void feed(uint32_t now_ms) {
    last_ms_ = now_ms;
    fed_ = true;
  }
  /// True before the first command and once the timeout has passed since the last one.
  bool expired(uint32_t now_ms) const {
    return !fed_ || static_cast<uint32_t>(now_ms - last_ms_) > timeout_ms_;
  }
  /// Milliseconds since the last command (0xFFFFFFFF before the first).
  uint32_t age(uint32_t now_ms) const { return fed_ ? now_ms - last_ms_ : 0xFFFFFFFFUL; }

 private:
  uint32_t timeout_ms_;
  uint32_t last_ms_ = 0;
  bool fed_ = false;
};

}  // namespace firmware
}  // namespace cotton_rover
