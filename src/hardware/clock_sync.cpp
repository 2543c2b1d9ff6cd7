// Controller clock -> host clock (see clock_sync.h).
#include "cotton_rover/hardware/clock_sync.h"

#include <algorithm>

namespace cotton_rover {
namespace hardware {

double ClockSync::toHost(uint32_t controller_ms, double receive) {
  if (have_last_) {
    const int32_t step = static_cast<int32_t>(controller_ms - last_ms_);  // wrap-safe
    if (step < 0 || step > 60000) {
      reset();  // reboot or a gap too long to trust: start again
    } else {
      unwrapped_ += step * 1e-3;
    }
  }
  if (!have_last_) {
    have_last_ = true;
    unwrapped_ = controller_ms * 1e-3;
  }
  last_ms_ = controller_ms;

  const double offset = receive - unwrapped_;
  // Monotonic queue of the window's minimum: drop larger offsets behind the new one, old ones
  // in front.
  while (!samples_.empty() && samples_.back().second >= offset) samples_.pop_back();
  samples_.emplace_back(receive, offset);
  while (samples_.size() > 1 && receive - samples_.front().first > window_) samples_.pop_front();
  return std::min(receive, unwrapped_ + samples_.front().second);
}

}  // namespace hardware
}  // namespace cotton_rover
