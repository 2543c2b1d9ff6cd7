// Manipulator controller firmware (Arduino Mega 2560): two step/direction axes driven from a
// 20 kHz Timer3 interrupt with acceleration limits, limit switches and homing, vacuum relay,
// brush motor, e-stop, 250 ms command watchdog, status at 20 Hz.
// Logic lives in ../common/manipulator_core.*; pin map in docs/protocol.md (Wiring).
#include <Arduino.h>
#include <avr/wdt.h>
#include <util/atomic.h>

#include "link_handler.h"
#include "manipulator_core.h"

using namespace cotton_rover;
using namespace cotton_rover::firmware;

namespace {

// ---- pins (step/dir on PORTA for single-instruction access in the ISR)
constexpr uint8_t kPinHorizontalStep = 26;  // PA4
constexpr uint8_t kPinHorizontalDir = 27;   // PA5, high = + (extend)
constexpr uint8_t kPinVerticalStep = 28;    // PA6
constexpr uint8_t kPinVerticalDir = 29;     // PA7, high = + (up)
constexpr uint8_t kPinEstop = 37;           // PC0, pull-up; closed to GND = run, open = e-stop
constexpr uint8_t kPinHorizontalHome = 32;  // PC5, pull-up; NC switch to GND: high = pressed
constexpr uint8_t kPinHorizontalEnd = 33;   // PC4
constexpr uint8_t kPinVerticalHome = 34;    // PC3
constexpr uint8_t kPinVerticalEnd = 35;     // PC2
constexpr uint8_t kPinHoseBeam = 36;        // PC1, pull-up; IR beam-break receiver (open collector):
                                            // low = beam interrupted, high = clear or unplugged
constexpr uint8_t kPinVacuum = 40;          // PG1, high = vacuum relay on
constexpr uint8_t kPinBrush = 41;           // PG0, high = brush motor on
constexpr uint8_t kPinLed = 13;             // PB7, on = busy

constexpr uint8_t kStepH = _BV(PA4);
constexpr uint8_t kDirH = _BV(PA5);
constexpr uint8_t kStepV = _BV(PA6);
constexpr uint8_t kDirV = _BV(PA7);
constexpr uint32_t kStatusPeriodMs = 50;

class SerialSink : public ByteSink {
 public:
  void write(const uint8_t* data, uint8_t n) override { Serial.write(data, n); }
};

SerialSink g_sink;
LinkHandler g_link(protocol::Device::kManipulator, g_sink);
ManipulatorCore g_core;
protocol::Parser g_parser;
uint32_t g_last_status_ms = 0;
uint8_t g_reset_flags = 0;
uint8_t g_switch_divider = 5;  // switch checks between the two axes' profile updates

Switches readSwitches() {
  const uint8_t c = PINC;
  Switches s;
  s.horizontal_home = (c & _BV(PC5)) != 0;
  s.horizontal_end = (c & _BV(PC4)) != 0;
  s.vertical_home = (c & _BV(PC3)) != 0;
  s.vertical_end = (c & _BV(PC2)) != 0;
  s.hose_beam_blocked = (c & _BV(PC1)) == 0;
  return s;
}

void setupStepTimer() {
  // Timer3 CTC, prescaler 8 (2 MHz), OCR3A = 99 -> 20 kHz.
  TCCR3A = 0;
  TCCR3B = _BV(WGM32) | _BV(CS31);
  OCR3A = static_cast<uint16_t>(F_CPU / 8 / StepperAxis::kTickHz - 1);
  TIMSK3 = _BV(OCIE3A);
}

void handleFrame(const protocol::Frame& f, uint32_t now) {
  if (g_link.handleLinkFrame(f, protocol::MsgType::kManipulatorCommand, g_reset_flags, now)) return;
  protocol::ManipulatorCommand c;
  protocol::ErrorCode e = protocol::decode(f, c);
  if (e == protocol::ErrorCode::kNone) {
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { e = g_core.handleCommand(c, now); }
  } else {
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { g_core.rejectCommand(); }
  }
  if (e != protocol::ErrorCode::kNone) {
    g_link.sendError(e, static_cast<uint8_t>(f.type), c.sequence, now);
  }
}

}  // namespace

ISR(TIMER3_COMPA_vect) {
  PORTA &= static_cast<uint8_t>(~(kStepH | kStepV));  // end of the previous step pulse (50 us)
  const int8_t dh = g_core.axis(ManipulatorCore::kHorizontal).direction();
  const int8_t dv = g_core.axis(ManipulatorCore::kVertical).direction();
  uint8_t a = PORTA;
  if (dh > 0) a |= kDirH;
  if (dh < 0) a &= static_cast<uint8_t>(~kDirH);
  if (dv > 0) a |= kDirV;
  if (dv < 0) a &= static_cast<uint8_t>(~kDirV);
  PORTA = a;
  const uint8_t steps = g_core.stepTick();
  if (steps != 0) PORTA |= static_cast<uint8_t>(((steps & 1u) ? kStepH : 0) | ((steps & 2u) ? kStepV : 0));
  if (++g_switch_divider >= StepperAxis::kProfileDivider) {
    g_switch_divider = 0;
    g_core.switchTick(readSwitches());
  }
}

void setup() {
  g_reset_flags = MCUSR;
  MCUSR = 0;
  wdt_disable();
  const uint8_t outs[] = {kPinHorizontalStep, kPinHorizontalDir, kPinVerticalStep,
                          kPinVerticalDir,    kPinVacuum,        kPinBrush, kPinLed};
  for (uint8_t p : outs) {
    pinMode(p, OUTPUT);
    digitalWrite(p, LOW);
  }
  const uint8_t ins[] = {kPinEstop, kPinHorizontalHome, kPinHorizontalEnd, kPinVerticalHome,
                         kPinVerticalEnd, kPinHoseBeam};
  for (uint8_t p : ins) pinMode(p, INPUT_PULLUP);
  Serial.begin(protocol::kDefaultBaud);
  g_link.sendHello(g_reset_flags);
  setupStepTimer();
  wdt_enable(WDTO_500MS);
}

void loop() {
  wdt_reset();
  const uint32_t now = millis();
  int budget = 64;
  while (budget-- > 0 && Serial.available() > 0) {
    protocol::Parser::Event e = g_parser.feed(static_cast<uint8_t>(Serial.read()));
    while (e != protocol::Parser::Event::kNone) {
      if (e == protocol::Parser::Event::kFrame) {
        handleFrame(g_parser.frame(), now);
      } else {
        g_link.sendError(g_parser.error(), 0, 0, now);
      }
      e = g_parser.poll();
    }
  }
  const bool estop = digitalRead(kPinEstop) == HIGH;
  bool vacuum = false, brush = false, busy = false;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    g_core.update(now, estop);
    vacuum = g_core.vacuum();
    brush = g_core.brush();
    busy = g_core.busy();
  }
  digitalWrite(kPinVacuum, vacuum ? HIGH : LOW);
  digitalWrite(kPinBrush, brush ? HIGH : LOW);
  digitalWrite(kPinLed, busy ? HIGH : LOW);
  if (now - g_last_status_ms >= kStatusPeriodMs) {
    g_last_status_ms = now;
    protocol::ManipulatorStatus s;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
      s = g_core.status(now, static_cast<uint16_t>(g_parser.stats().errors()));
    }
    g_link.send(s);
  }
}
