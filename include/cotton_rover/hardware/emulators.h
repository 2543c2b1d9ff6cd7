#pragma once
/// @file emulators.h
/// The fake Arduinos: the drive and manipulator controllers emulated byte for byte on the host.
/// Each runs the firmware's own logic from firmware/common (DriveCore / ManipulatorCore,
/// LinkHandler, protocol::Parser) with the same main-loop dispatch as
/// firmware/drive_controller and firmware/manipulator_controller (Hello at boot, Hello and
/// heartbeat replies, command handling, rate-limited Error replies, a control step every 10 ms,
/// status every 50 ms; the manipulator's 20 kHz step interrupt and 1 kHz switch check), on a
/// fake millis() clock passed in by the caller.  Bytes from the host go in with receive(), bytes
/// to the host come out of takeOutput(); pins are plain structs (sim coupling: sim_coupling.h).
///
/// Not emulated: UART timing (bytes arrive whole), the 64-byte RX buffer, the Mega's reset on
/// port open (DTR), the AVR watchdog reset.
///
/// Needs firmware/common on the include path.

#include <cstdint>
#include <vector>

#include "cotton_rover/protocol/protocol.h"
#include "drive_core.h"
#include "link_handler.h"
#include "manipulator_core.h"

namespace cotton_rover {
namespace hardware {

/// ByteSink collecting the firmware's Serial.write() output.
class BufferSink : public firmware::ByteSink {
 public:
  void write(const uint8_t* data, uint8_t n) override { buf_.insert(buf_.end(), data, data + n); }
  std::vector<uint8_t> take() {
    std::vector<uint8_t> out;
    out.swap(buf_);
    return out;
  }

 private:
  std::vector<uint8_t> buf_;
};

/// Drive controller emulator.
class DriveEmulator {
 public:
  static constexpr uint32_t kControlPeriodMs = 10;  ///< as firmware/drive_controller
  static constexpr uint32_t kStatusPeriodMs = 50;

  /// Boots at millis() = 0: queues the boot Hello with @p reset_flags (1 = power-on).
  explicit DriveEmulator(const firmware::DriveConfig& config = firmware::DriveConfig(),
                         uint8_t reset_flags = 1);
  DriveEmulator(const DriveEmulator&) = delete;
  DriveEmulator& operator=(const DriveEmulator&) = delete;

  /// Bytes from the host (processed by the next run()).
  void receive(const uint8_t* data, size_t n) { rx_.insert(rx_.end(), data, data + n); }
  /// Sensor inputs (pot, e-stop, encoder counts) sampled by the next control step.
  void setInputs(const firmware::DriveInputs& in) { in_ = in; }
  /// One pass of the firmware's loop() at millis() = @p now_ms (non-decreasing; call at least
  /// every millisecond of fake time for firmware-like timing, e.g. with runUntil()).
  void run(uint32_t now_ms);
  /// run() for every millisecond after the last one up to @p now_ms.
  void runUntil(uint32_t now_ms);
  /// Bytes the firmware wrote to the serial port since the last call.
  std::vector<uint8_t> takeOutput() { return sink_.take(); }

  /// Pin outputs as of the last control step.
  const firmware::DriveOutputs& outputs() const { return out_; }
  const firmware::DriveCore& core() const { return core_; }
  const firmware::DriveConfig& config() const { return cfg_; }
  const protocol::ParserStats& parserStats() const { return parser_.stats(); }
  uint32_t millis() const { return now_ms_; }

 private:
  void handleFrame(const protocol::Frame& f, uint32_t now);

  firmware::DriveConfig cfg_;
  BufferSink sink_;
  firmware::LinkHandler link_;
  firmware::DriveCore core_;
  protocol::Parser parser_;
  std::vector<uint8_t> rx_;
  firmware::DriveInputs in_;
  firmware::DriveOutputs out_;
  uint8_t reset_flags_;
  uint32_t now_ms_ = 0;
  uint32_t last_control_ms_ = 0;
  uint32_t last_status_ms_ = 0;
  bool ran_ = false;
};

/// Manipulator controller emulator.  Step pulses are counted per axis with the sign of the DIR
/// pin, as the stepper drives see them.
class ManipulatorEmulator {
 public:
  static constexpr uint32_t kStatusPeriodMs = 50;
  static constexpr uint32_t kTicksPerMs = firmware::StepperAxis::kTickHz / 1000;  ///< 20

  explicit ManipulatorEmulator(const firmware::ManipulatorConfig& config = firmware::ManipulatorConfig(),
                               uint8_t reset_flags = 1);
  ManipulatorEmulator(const ManipulatorEmulator&) = delete;
  ManipulatorEmulator& operator=(const ManipulatorEmulator&) = delete;

  void receive(const uint8_t* data, size_t n) { rx_.insert(rx_.end(), data, data + n); }
  /// Limit switch levels (true = pressed) seen by the 1 kHz switch check.
  void setSwitches(const firmware::Switches& sw) { switches_ = sw; }
  void setEstop(bool active) { estop_ = active; }
  /// Advance to millis() = @p now_ms: for each elapsed millisecond the loop (serial input,
  /// watchdog / e-stop, status every 50 ms) and 20 ticks of the step interrupt (with the switch
  /// check on its 1 kHz phase).
  void runUntil(uint32_t now_ms);
  std::vector<uint8_t> takeOutput() { return sink_.take(); }

  /// Cumulative signed STEP pulses (DIR high = +).
  int64_t horizontalPulses() const { return pulses_[0]; }
  int64_t verticalPulses() const { return pulses_[1]; }
  /// Relay outputs (as written by the loop).
  bool vacuum() const { return vacuum_; }
  bool brush() const { return brush_; }
  const firmware::ManipulatorCore& core() const { return core_; }
  const protocol::ParserStats& parserStats() const { return parser_.stats(); }
  uint32_t millis() const { return now_ms_; }

 private:
  void loopPass(uint32_t now);
  void isrTick();
  void handleFrame(const protocol::Frame& f, uint32_t now);

  BufferSink sink_;
  firmware::LinkHandler link_;
  firmware::ManipulatorCore core_;
  protocol::Parser parser_;
  std::vector<uint8_t> rx_;
  firmware::Switches switches_;
  bool estop_ = false;
  uint8_t reset_flags_ = 1;
  bool vacuum_ = false, brush_ = false;
  int8_t dir_pin_[2] = {-1, -1};  ///< DIR pin level (+1 high, -1 low); low after setup()
  int64_t pulses_[2] = {0, 0};
  uint8_t switch_divider_ = 5;  ///< as the firmware: switch checks between profile updates
  uint32_t now_ms_ = 0;
  uint32_t last_status_ms_ = 0;
  bool ran_ = false;
};

}  // namespace hardware
}  // namespace cotton_rover
