#pragma once
/// @file quadrature.h
/// 4x quadrature decoder: call update() with the new A/B levels on every edge of either
/// channel (pin-change ISR).  Plain C++, no Arduino headers.

#include <stdint.h>

namespace cotton_rover {
namespace firmware {

class QuadratureDecoder {
 public:
  /// @param ab  (A << 1) | B, the levels after the edge.
  void update(uint8_t ab) {
    // Index (prev << 2 | now): +1 = A leads B (forward), -1 = reverse, 0 = no change,
    // 2 = both channels changed at once (an edge was missed: illegal).
    static const int8_t kTable[16] = {0, -1, 1, 2, 1, 0, 2, -1, -1, 2, 0, 1, 2, 1, -1, 0};
    const int8_t d = kTable[((prev_ & 3u) << 2) | (ab & 3u)];
    if (d == 2) {
      ++illegal_;
    } else {
      count_ += d;
    }
    prev_ = ab & 3u;
  }
  void reset(uint8_t ab) {
    prev_ = ab & 3u;
    count_ = 0;
    illegal_ = 0;
  }
  int32_t count() const { return count_; }
  uint16_t illegal() const { return illegal_; }

 private:
  uint8_t prev_ = 0;
  int32_t count_ = 0;
  uint16_t illegal_ = 0;
};

}  // namespace firmware
}  // namespace cotton_rover
