// Round trip of every message type, wire helpers, CRC check value, range checks, units.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "cotton_rover/protocol/protocol.h"

using namespace cotton_rover::protocol;

namespace {

/// Encode @p m, parse the bytes back and return the single frame the parser delivers.
template <class M>
Frame roundTripFrame(const M& m, size_t* frame_size = nullptr) {
  uint8_t buf[kMaxFrameSize];
  const size_t n = encode(m, buf, sizeof(buf));
  EXPECT_GT(n, 0u);
  if (frame_size) *frame_size = n;
  Parser p;
  int frames = 0;
  Frame f{};
  for (size_t i = 0; i < n; ++i) {
    Parser::Event e = p.feed(buf[i]);
    while (e != Parser::Event::kNone) {
      EXPECT_EQ(e, Parser::Event::kFrame);
      if (e == Parser::Event::kFrame) {
        f = p.frame();
        ++frames;
      }
      e = p.poll();
    }
  }
  EXPECT_EQ(frames, 1);
  EXPECT_EQ(p.stats().errors(), 0u);
  EXPECT_EQ(p.buffered(), 0u);
  return f;
}

}  // namespace

TEST(ProtocolCrc, CcittFalseCheckValue) {
  const uint8_t s[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc16(s, sizeof(s)), 0x29B1);
  EXPECT_EQ(crc16(s, 0), 0xFFFF);
}

TEST(ProtocolWire, LittleEndianAndSignedExtremes) {
  uint8_t b[4];
  putU16(b, 0x1234);
  EXPECT_EQ(b[0], 0x34);
  EXPECT_EQ(b[1], 0x12);
  putU32(b, 0xA1B2C3D4UL);
  EXPECT_EQ(b[0], 0xD4);
  EXPECT_EQ(b[3], 0xA1);
  EXPECT_EQ(getU32(b), 0xA1B2C3D4UL);
  putU24(b, 0xFFFFFF);
  EXPECT_EQ(getU24(b), 0xFFFFFFu);
  for (int32_t v : {std::numeric_limits<int32_t>::min(), -1, 0, 1, std::numeric_limits<int32_t>::max()}) {
    putI32(b, v);
    EXPECT_EQ(getI32(b), v);
  }
  for (int v = -32768; v <= 32767; v += 127) {
    putI16(b, static_cast<int16_t>(v));
    EXPECT_EQ(getI16(b), v);
  }
  putI16(b, -32768);
  EXPECT_EQ(getI16(b), -32768);
  for (int v = -128; v <= 127; ++v) {
    putI8(b, static_cast<int8_t>(v));
    EXPECT_EQ(getI8(b), v);
  }
}

TEST(ProtocolMessages, TypeCodesHaveEvenParityAndFitTheBuffer) {
  const uint8_t types[] = {0x03, 0x05, 0x0F, 0x11, 0x12, 0x21, 0x22};
  for (uint8_t t : types) {
    EXPECT_EQ(__builtin_popcount(t) % 2, 0) << int(t);
    EXPECT_GE(expectedPayloadLength(t), 0);
    EXPECT_LE(expectedPayloadLength(t), static_cast<int>(kMaxPayload));
  }
  int known = 0;
  for (int t = 0; t < 256; ++t) known += expectedPayloadLength(static_cast<uint8_t>(t)) >= 0;
  EXPECT_EQ(known, 7);
}

TEST(ProtocolMessages, HelloRoundTrip) {
  Hello m;
  m.protocol_version = kProtocolVersion;
  m.device = Device::kManipulator;
  m.firmware_version = 0x0102;
  m.reset_flags = 0x08;
  size_t n = 0;
  const Frame f = roundTripFrame(m, &n);
  EXPECT_EQ(n, kHeaderSize + 6 + kCrcSize);
  Hello d;
  ASSERT_EQ(decode(f, d), ErrorCode::kNone);
  EXPECT_EQ(d.protocol_version, kProtocolVersion);
  EXPECT_EQ(d.device, Device::kManipulator);
  EXPECT_EQ(d.firmware_version, 0x0102);
  EXPECT_EQ(d.reset_flags, 0x08);
}

TEST(ProtocolMessages, HeartbeatRoundTrip) {
  Heartbeat m;
  m.sequence = 65535;
  m.time_ms = 0xFFFFFFF0UL;
  m.echo_sequence = 7;
  m.echo_time_ms = 123456;
  Heartbeat d;
  ASSERT_EQ(decode(roundTripFrame(m), d), ErrorCode::kNone);
  EXPECT_EQ(d.sequence, 65535);
  EXPECT_EQ(d.time_ms, 0xFFFFFFF0UL);
  EXPECT_EQ(d.echo_sequence, 7);
  EXPECT_EQ(d.echo_time_ms, 123456u);
}

TEST(ProtocolMessages, ErrorReplyRoundTrip) {
  ErrorReply m;
  m.code = ErrorCode::kNotHomed;
  m.rejected_type = static_cast<uint8_t>(MsgType::kManipulatorCommand);
  m.detail = 4242;
  ErrorReply d;
  ASSERT_EQ(decode(roundTripFrame(m), d), ErrorCode::kNone);
  EXPECT_EQ(d.code, ErrorCode::kNotHomed);
  EXPECT_EQ(d.rejected_type, 0x21);
  EXPECT_EQ(d.detail, 4242);
}

TEST(ProtocolMessages, DriveCommandRoundTripAndRanges) {
  DriveCommand m;
  m.sequence = 1000;
  m.flags = DriveCommand::kFlagEnable | DriveCommand::kFlagDeadband;
  m.throttle_permille = 1000;
  m.swashplate_permille = -1000;
  m.articulation_mrad = -785;
  m.speed_setpoint_mm_s = -1200;
  DriveCommand d;
  ASSERT_EQ(decode(roundTripFrame(m), d), ErrorCode::kNone);
  EXPECT_EQ(d.sequence, 1000);
  EXPECT_EQ(d.flags, 3);
  EXPECT_EQ(d.throttle_permille, 1000);
  EXPECT_EQ(d.swashplate_permille, -1000);
  EXPECT_EQ(d.articulation_mrad, -785);
  EXPECT_EQ(d.speed_setpoint_mm_s, -1200);

  uint8_t buf[kMaxFrameSize];
  DriveCommand bad = m;
  bad.throttle_permille = 1001;
  EXPECT_EQ(encode(bad, buf, sizeof(buf)), 0u);
  bad = m;
  bad.articulation_mrad = 786;
  EXPECT_EQ(validate(bad), ErrorCode::kBadValue);
  bad = m;
  bad.swashplate_permille = 1001;
  EXPECT_EQ(validate(bad), ErrorCode::kBadValue);
  bad = m;
  bad.flags = 0x80;
  EXPECT_EQ(validate(bad), ErrorCode::kBadValue);
  EXPECT_EQ(encode(m, buf, 5), 0u) << "buffer too small must fail";
}

TEST(ProtocolMessages, DecodeRejectsOutOfRangeFieldInValidFrame) {
  // A frame with a valid CRC but throttle 2000 must decode as kBadValue (never acted on).
  uint8_t p[11] = {1, 0, DriveCommand::kFlagEnable, 0xD0, 0x07, 0, 0, 0, 0, 0, 0};
  uint8_t buf[kMaxFrameSize];
  const size_t n = encodeFrame(MsgType::kDriveCommand, p, sizeof(p), buf, sizeof(buf));
  ASSERT_GT(n, 0u);
  Parser parser;
  Parser::Event e = Parser::Event::kNone;
  for (size_t i = 0; i < n; ++i) e = parser.feed(buf[i]);
  ASSERT_EQ(e, Parser::Event::kFrame);
  DriveCommand d;
  EXPECT_EQ(decode(parser.frame(), d), ErrorCode::kBadValue);
  Hello h;
  EXPECT_EQ(decode(parser.frame(), h), ErrorCode::kBadType);
  Frame short_frame = parser.frame();
  short_frame.length = 10;
  EXPECT_EQ(decode(short_frame, d), ErrorCode::kBadLength);
}

TEST(ProtocolMessages, DriveStatusRoundTrip) {
  DriveStatus m;
  m.faults = drive_fault::kWatchdog | drive_fault::kEncoder;
  m.flags = DriveStatus::kFlagEstopInput;
  m.last_command_sequence = 999;
  m.encoder_left_ticks = -2000000000;
  m.encoder_right_ticks = 2000000001;
  m.speed_mm_s = -345;
  m.articulation_mrad = 700;
  m.articulation_target_mrad = -700;
  m.articulation_relay = -1;
  m.throttle_permille = 0;
  m.swashplate_permille = 250;
  m.articulation_adc = 1023;
  m.uptime_ms = 86400000UL;
  m.rx_errors = 65535;
  DriveStatus d;
  ASSERT_EQ(decode(roundTripFrame(m), d), ErrorCode::kNone);
  EXPECT_EQ(d.faults, m.faults);
  EXPECT_EQ(d.flags, m.flags);
  EXPECT_EQ(d.last_command_sequence, 999);
  EXPECT_EQ(d.encoder_left_ticks, -2000000000);
  EXPECT_EQ(d.encoder_right_ticks, 2000000001);
  EXPECT_EQ(d.speed_mm_s, -345);
  EXPECT_EQ(d.articulation_mrad, 700);
  EXPECT_EQ(d.articulation_target_mrad, -700);
  EXPECT_EQ(d.articulation_relay, -1);
  EXPECT_EQ(d.throttle_permille, 0);
  EXPECT_EQ(d.swashplate_permille, 250);
  EXPECT_EQ(d.articulation_adc, 1023);
  EXPECT_EQ(d.uptime_ms, 86400000UL);
  EXPECT_EQ(d.rx_errors, 65535);
  DriveStatus bad = m;
  bad.articulation_relay = 2;
  EXPECT_EQ(validate(bad), ErrorCode::kBadValue);
  bad = m;
  bad.faults = 0x80;
  EXPECT_EQ(validate(bad), ErrorCode::kBadValue);
}

TEST(ProtocolMessages, ManipulatorCommandRoundTripCarriesFourBytesPerAxis) {
  ManipulatorCommand m;
  m.sequence = 12;
  m.action = ManipulatorAction::kMove;
  m.horizontal.steps = 4000;
  m.horizontal.direction = 1;
  m.vertical.steps = AxisCommand::kMaxSteps;
  m.vertical.direction = -1;
  m.max_speed_mm_s = 1500;
  m.flags = ManipulatorCommand::kFlagVacuum | ManipulatorCommand::kFlagBrush;
  uint8_t buf[kMaxFrameSize];
  const size_t n = encode(m, buf, sizeof(buf));
  ASSERT_EQ(n, kHeaderSize + 14 + kCrcSize);
  // Horizontal axis: bytes 3..6 of the payload = steps (u24 LE) + direction.
  EXPECT_EQ(buf[kHeaderSize + 3], 0xA0);
  EXPECT_EQ(buf[kHeaderSize + 4], 0x0F);
  EXPECT_EQ(buf[kHeaderSize + 5], 0x00);
  EXPECT_EQ(buf[kHeaderSize + 6], 0x01);
  EXPECT_EQ(buf[kHeaderSize + 10], 0xFF);  // vertical direction -1
  ManipulatorCommand d;
  ASSERT_EQ(decode(roundTripFrame(m), d), ErrorCode::kNone);
  EXPECT_EQ(d.sequence, 12);
  EXPECT_EQ(d.action, ManipulatorAction::kMove);
  EXPECT_EQ(d.horizontal.steps, 4000u);
  EXPECT_EQ(d.horizontal.direction, 1);
  EXPECT_EQ(d.vertical.steps, AxisCommand::kMaxSteps);
  EXPECT_EQ(d.vertical.direction, -1);
  EXPECT_EQ(d.max_speed_mm_s, 1500);
  EXPECT_EQ(d.flags, 3);

  ManipulatorCommand bad = m;
  bad.horizontal.steps = AxisCommand::kMaxSteps + 1;
  EXPECT_EQ(encode(bad, buf, sizeof(buf)), 0u);
  bad = m;
  bad.vertical.direction = 2;
  EXPECT_EQ(validate(bad), ErrorCode::kBadValue);
  bad = m;
  bad.action = static_cast<ManipulatorAction>(4);
  EXPECT_EQ(validate(bad), ErrorCode::kBadValue);
  bad = m;
  bad.max_speed_mm_s = 1501;
  EXPECT_EQ(validate(bad), ErrorCode::kBadValue);
}

TEST(ProtocolMessages, ManipulatorStatusRoundTrip) {
  ManipulatorStatus m;
  m.faults = manipulator_fault::kNotHomed | manipulator_fault::kLimit;
  m.flags = 0xFF;
  m.last_command_sequence = 77;
  m.horizontal_position_steps = 3999;
  m.vertical_position_steps = -5;
  m.uptime_ms = 5;
  m.rx_errors = 3;
  m.hose_count = 65535;
  ManipulatorStatus d;
  ASSERT_EQ(decode(roundTripFrame(m), d), ErrorCode::kNone);
  EXPECT_EQ(d.hose_count, 65535);
  EXPECT_EQ(d.faults, m.faults);
  EXPECT_EQ(d.flags, 0xFF);
  EXPECT_EQ(d.last_command_sequence, 77);
  EXPECT_EQ(d.horizontal_position_steps, 3999);
  EXPECT_EQ(d.vertical_position_steps, -5);
  EXPECT_EQ(d.uptime_ms, 5u);
  EXPECT_EQ(d.rx_errors, 3);
}

TEST(ProtocolUnits, DriveCommandFromSiClampsAndRejectsNonFinite) {
  DriveCommand c;
  ASSERT_TRUE(driveCommandFromSi(true, 0.5f, -2.0f, 1.0f, 0.8f, false, 9, c));
  EXPECT_EQ(c.flags, DriveCommand::kFlagEnable);
  EXPECT_EQ(c.throttle_permille, 500);
  EXPECT_EQ(c.swashplate_permille, -1000);
  EXPECT_EQ(c.articulation_mrad, 785);
  EXPECT_EQ(c.speed_setpoint_mm_s, 800);
  EXPECT_EQ(c.sequence, 9);
  EXPECT_EQ(validate(c), ErrorCode::kNone);
  EXPECT_FALSE(driveCommandFromSi(true, std::nanf(""), 0, 0, 0, false, 1, c));
  EXPECT_FALSE(driveCommandFromSi(true, 0, std::numeric_limits<float>::infinity(), 0, 0, false, 1, c));
  int32_t v = 0;
  ASSERT_TRUE(scaleToInt(-0.0126f, 1000.0f, -100, 100, v));
  EXPECT_EQ(v, -13);
  EXPECT_FLOAT_EQ(fromMilli(-785), -0.785f);
}
