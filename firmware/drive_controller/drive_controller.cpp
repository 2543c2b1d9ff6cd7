// Drive controller firmware (Arduino Mega 2560): throttle + swashplate servos on Timer1,
// articulation relays closed-loop on the pot, quadrature encoders in interrupts, e-stop,
// 250 ms command watchdog, status at 20 Hz.  Logic lives in ../common/drive_core.*.
// Pin map: docs/protocol.md (Wiring).
#include <Arduino.h>
#include <avr/wdt.h>
#include <util/atomic.h>

#include "drive_core.h"
#include "link_handler.h"
#include "quadrature.h"

using namespace cotton_rover;
using namespace cotton_rover::firmware;

namespace {

// ---- pins
constexpr uint8_t kPinThrottle = 11;    // OC1A (PB5), RC servo pulse
constexpr uint8_t kPinSwashplate = 12;  // OC1B (PB6), linear servo pulse
constexpr uint8_t kPinRelayLeft = 22;   // PA0, high = valve turns front half left
constexpr uint8_t kPinRelayRight = 23;  // PA1, high = valve turns front half right
constexpr uint8_t kPinEstop = 37;       // PC0, pull-up; loop closed to GND = run, open = e-stop
constexpr uint8_t kPinPot = A0;         // PF0, articulation potentiometer
constexpr uint8_t kPinLeftA = 2;        // PE4 / INT4
constexpr uint8_t kPinLeftB = 3;        // PE5 / INT5
constexpr uint8_t kPinRightA = 18;      // PD3 / INT3
constexpr uint8_t kPinRightB = 19;      // PD2 / INT2
constexpr uint8_t kPinLed = 13;         // PB7, on = motion allowed

constexpr uint32_t kControlPeriodMs = 10;
constexpr uint32_t kStatusPeriodMs = 50;

QuadratureDecoder g_left;
QuadratureDecoder g_right;

inline uint8_t leftAb() { return static_cast<uint8_t>((((PINE >> 4) & 1u) << 1) | ((PINE >> 5) & 1u)); }
inline uint8_t rightAb() { return static_cast<uint8_t>((((PIND >> 3) & 1u) << 1) | ((PIND >> 2) & 1u)); }
void leftIsr() { g_left.update(leftAb()); }
void rightIsr() { g_right.update(rightAb()); }

class SerialSink : public ByteSink {
 public:
  void write(const uint8_t* data, uint8_t n) override { Serial.write(data, n); }
};

SerialSink g_sink;
LinkHandler g_link(protocol::Device::kDrive, g_sink);
DriveCore g_core;
protocol::Parser g_parser;
uint32_t g_last_control_ms = 0;
uint32_t g_last_status_ms = 0;
uint8_t g_reset_flags = 0;

void setupServoTimer() {
  // Timer1 fast PWM, TOP = ICR1, prescaler 8: 0.5 us resolution, 20 ms period (50 Hz).
  pinMode(kPinThrottle, OUTPUT);
  pinMode(kPinSwashplate, OUTPUT);
  TCCR1A = _BV(COM1A1) | _BV(COM1B1) | _BV(WGM11);
  TCCR1B = _BV(WGM13) | _BV(WGM12) | _BV(CS11);
  ICR1 = 39999;
}

void applyOutputs(const DriveOutputs& o) {
  OCR1A = static_cast<uint16_t>(o.throttle_us * 2u);
  OCR1B = static_cast<uint16_t>(o.swash_us * 2u);
  // Never both relays: switch the off one first.
  if (o.relay >= 0) digitalWrite(kPinRelayRight, LOW);
  if (o.relay <= 0) digitalWrite(kPinRelayLeft, LOW);
  if (o.relay > 0) digitalWrite(kPinRelayLeft, HIGH);
  if (o.relay < 0) digitalWrite(kPinRelayRight, HIGH);
}

void handleFrame(const protocol::Frame& f, uint32_t now) {
  if (g_link.handleLinkFrame(f, protocol::MsgType::kDriveCommand, g_reset_flags, now)) return;
  protocol::DriveCommand c;
  const protocol::ErrorCode e = protocol::decode(f, c);
  if (e == protocol::ErrorCode::kNone) {
    g_core.handleCommand(c, now);
  } else {
    g_core.rejectCommand();
    g_link.sendError(e, static_cast<uint8_t>(f.type), c.sequence, now);
  }
}

void controlStep(uint32_t now) {
  DriveInputs in;
  in.articulation_adc = static_cast<uint16_t>(analogRead(kPinPot));
  in.estop = digitalRead(kPinEstop) == HIGH;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    in.encoder_left = g_left.count();
    in.encoder_right = g_right.count();
    in.encoder_illegal = static_cast<uint16_t>(g_left.illegal() + g_right.illegal());
  }
  const DriveOutputs out = g_core.update(in, now);
  applyOutputs(out);
  digitalWrite(kPinLed, g_core.motionAllowed() ? HIGH : LOW);
}

}  // namespace

void setup() {
  g_reset_flags = MCUSR;
  MCUSR = 0;
  wdt_disable();
  pinMode(kPinRelayLeft, OUTPUT);
  pinMode(kPinRelayRight, OUTPUT);
  digitalWrite(kPinRelayLeft, LOW);
  digitalWrite(kPinRelayRight, LOW);
  pinMode(kPinEstop, INPUT_PULLUP);
  pinMode(kPinLed, OUTPUT);
  setupServoTimer();
  applyOutputs(g_core.safeOutputs());
  pinMode(kPinLeftA, INPUT_PULLUP);
  pinMode(kPinLeftB, INPUT_PULLUP);
  pinMode(kPinRightA, INPUT_PULLUP);
  pinMode(kPinRightB, INPUT_PULLUP);
  g_left.reset(leftAb());
  g_right.reset(rightAb());
  attachInterrupt(digitalPinToInterrupt(kPinLeftA), leftIsr, CHANGE);
  attachInterrupt(digitalPinToInterrupt(kPinLeftB), leftIsr, CHANGE);
  attachInterrupt(digitalPinToInterrupt(kPinRightA), rightIsr, CHANGE);
  attachInterrupt(digitalPinToInterrupt(kPinRightB), rightIsr, CHANGE);
  Serial.begin(protocol::kDefaultBaud);
  g_link.sendHello(g_reset_flags);
  wdt_enable(WDTO_500MS);  // firmware hang -> reset -> outputs safe at boot
}

void loop() {
  wdt_reset();
  const uint32_t now = millis();
  int budget = 64;  // bound the time spent on input per loop pass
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
  if (now - g_last_control_ms >= kControlPeriodMs) {
    g_last_control_ms = now;
    controlStep(now);
  }
  if (now - g_last_status_ms >= kStatusPeriodMs) {
    g_last_status_ms = now;
    g_link.send(g_core.status(now, static_cast<uint16_t>(g_parser.stats().errors())));
  }
}
