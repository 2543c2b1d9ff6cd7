// Drive and manipulator controller emulators: the firmware's loop() around firmware/common.
// The dispatch below mirrors firmware/drive_controller/drive_controller.cpp and
// firmware/manipulator_controller/manipulator_controller.cpp line by line (pins aside).
#include "cotton_rover/hardware/emulators.h"

namespace cotton_rover {
namespace hardware {

using protocol::ErrorCode;
using protocol::MsgType;

// ---------------------------------------------------------------- DriveEmulator

constexpr uint32_t DriveEmulator::kControlPeriodMs;
constexpr uint32_t DriveEmulator::kStatusPeriodMs;

DriveEmulator::DriveEmulator(const firmware::DriveConfig& config, uint8_t reset_flags)
    : cfg_(config), link_(protocol::Device::kDrive, sink_), core_(config), reset_flags_(reset_flags) {
  out_ = core_.safeOutputs();  // setup(): applyOutputs(safeOutputs())
  link_.sendHello(reset_flags_);
}

void DriveEmulator::handleFrame(const protocol::Frame& f, uint32_t now) {
  if (link_.handleLinkFrame(f, MsgType::kDriveCommand, reset_flags_, now)) return;
  protocol::DriveCommand c;
  const ErrorCode e = protocol::decode(f, c);
  if (e == ErrorCode::kNone) {
    core_.handleCommand(c, now);
  } else {
    core_.rejectCommand();
    link_.sendError(e, static_cast<uint8_t>(f.type), c.sequence, now);
  }
}

void DriveEmulator::run(uint32_t now) {
  ran_ = true;
  now_ms_ = now;
  for (uint8_t b : rx_) {
    protocol::Parser::Event e = parser_.feed(b);
    while (e != protocol::Parser::Event::kNone) {
      if (e == protocol::Parser::Event::kFrame) {
        handleFrame(parser_.frame(), now);
      } else {
        link_.sendError(parser_.error(), 0, 0, now);
      }
      e = parser_.poll();
    }
  }
  rx_.clear();
  if (now - last_control_ms_ >= kControlPeriodMs) {
    last_control_ms_ = now;
    out_ = core_.update(in_, now);
  }
  if (now - last_status_ms_ >= kStatusPeriodMs) {
    last_status_ms_ = now;
    link_.send(core_.status(now, static_cast<uint16_t>(parser_.stats().errors())));
  }
}

void DriveEmulator::runUntil(uint32_t now_ms) {
  if (!ran_) run(0);
  while (static_cast<int32_t>(now_ms - now_ms_) > 0) run(now_ms_ + 1);
}

// ---------------------------------------------------------------- ManipulatorEmulator

constexpr uint32_t ManipulatorEmulator::kStatusPeriodMs;
constexpr uint32_t ManipulatorEmulator::kTicksPerMs;

ManipulatorEmulator::ManipulatorEmulator(const firmware::ManipulatorConfig& config, uint8_t reset_flags)
    : link_(protocol::Device::kManipulator, sink_), core_(config), reset_flags_(reset_flags) {
  link_.sendHello(reset_flags_);
}

void ManipulatorEmulator::handleFrame(const protocol::Frame& f, uint32_t now) {
  if (link_.handleLinkFrame(f, MsgType::kManipulatorCommand, reset_flags_, now)) return;
  protocol::ManipulatorCommand c;
  ErrorCode e = protocol::decode(f, c);
  if (e == ErrorCode::kNone) {
    e = core_.handleCommand(c, now);
  } else {
    core_.rejectCommand();
  }
  if (e != ErrorCode::kNone) link_.sendError(e, static_cast<uint8_t>(f.type), c.sequence, now);
}

void ManipulatorEmulator::loopPass(uint32_t now) {
  for (uint8_t b : rx_) {
    protocol::Parser::Event e = parser_.feed(b);
    while (e != protocol::Parser::Event::kNone) {
      if (e == protocol::Parser::Event::kFrame) {
        handleFrame(parser_.frame(), now);
      } else {
        link_.sendError(parser_.error(), 0, 0, now);
      }
      e = parser_.poll();
    }
  }
  rx_.clear();
  core_.update(now, estop_);
  vacuum_ = core_.vacuum();
  brush_ = core_.brush();
  if (now - last_status_ms_ >= kStatusPeriodMs) {
    last_status_ms_ = now;
    link_.send(core_.status(now, static_cast<uint16_t>(parser_.stats().errors())));
  }
}

void ManipulatorEmulator::isrTick() {
  // TIMER3_COMPA_vect: DIR from the axis direction (kept when stopped), then STEP.
  for (int a = 0; a < 2; ++a) {
    const int8_t d = core_.axis(static_cast<firmware::ManipulatorCore::Axis>(a)).direction();
    if (d > 0) dir_pin_[a] = 1;
    if (d < 0) dir_pin_[a] = -1;
  }
  const uint8_t steps = core_.stepTick();
  if (steps & 1u) pulses_[0] += dir_pin_[0];
  if (steps & 2u) pulses_[1] += dir_pin_[1];
  if (++switch_divider_ >= firmware::StepperAxis::kProfileDivider) {
    switch_divider_ = 0;
    core_.switchTick(switches_);
  }
}

void ManipulatorEmulator::runUntil(uint32_t now_ms) {
  if (!ran_) {
    ran_ = true;
    loopPass(0);
  }
  while (static_cast<int32_t>(now_ms - now_ms_) > 0) {
    for (uint32_t i = 0; i < kTicksPerMs; ++i) isrTick();
    ++now_ms_;
    loopPass(now_ms_);
  }
}

}  // namespace hardware
}  // namespace cotton_rover
