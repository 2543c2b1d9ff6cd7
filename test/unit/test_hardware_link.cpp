// Link state machine without a controller: Hello / version check, STALE, DOWN, back-off,
// reconnect, heartbeat round trip, corrupt bytes, motion gate.  Fake clock, no I/O.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cotton_rover/hardware/link.h"
#include "cotton_rover/protocol/protocol.h"

using namespace cotton_rover;
using namespace cotton_rover::hardware;

namespace {

template <class M>
std::vector<uint8_t> frameOf(const M& m) {
  uint8_t buf[protocol::kMaxFrameSize];
  const size_t n = protocol::encode(m, buf, sizeof(buf));
  return std::vector<uint8_t>(buf, buf + n);
}

std::vector<protocol::Frame> framesIn(const std::vector<uint8_t>& bytes) {
  protocol::Parser p;
  std::vector<protocol::Frame> out;
  for (uint8_t b : bytes) {
    protocol::Parser::Event e = p.feed(b);
    while (e != protocol::Parser::Event::kNone) {
      if (e == protocol::Parser::Event::kFrame) out.push_back(p.frame());
      e = p.poll();
    }
  }
  return out;
}

int countType(const std::vector<protocol::Frame>& fs, protocol::MsgType t) {
  int n = 0;
  for (const auto& f : fs) n += f.type == t ? 1 : 0;
  return n;
}

protocol::Hello controllerHello(uint16_t version = protocol::kProtocolVersion,
                                protocol::Device d = protocol::Device::kDrive) {
  protocol::Hello h;
  h.protocol_version = version;
  h.device = d;
  h.firmware_version = 0x0100;
  h.reset_flags = 1;
  return h;
}

std::vector<uint8_t> someStatus() {
  protocol::DriveStatus s;
  s.encoder_left_ticks = 42;
  return frameOf(s);
}

void feed(Link& l, const std::vector<uint8_t>& b, double t) { l.receive(b.data(), b.size(), t); }

/// A link that has reached UP at t = 0 (the handler counts forwarded frames).
struct UpLink {
  Link link;
  int handled = 0;
  UpLink() {
    link.setFrameHandler([this](const protocol::Frame&, double) { ++handled; });
    link.portOpened(0.0);
    feed(link, frameOf(controllerHello()), 0.0);
    link.takeOutput();
  }
};

}  // namespace

TEST(HardwareLink, StartsDownOpensToConnectingAndAsksHello) {
  Link l;
  EXPECT_EQ(l.state(), LinkState::kDown);
  EXPECT_TRUE(l.reconnectDue(0.0));
  EXPECT_EQ(l.health(0.0).state, LinkState::kDown);
  EXPECT_TRUE(std::isnan(l.health(0.0).round_trip_latency));
  EXPECT_TRUE(std::isinf(l.health(0.0).last_frame_age));
  l.portOpened(1.0);
  EXPECT_EQ(l.state(), LinkState::kConnecting);
  const auto fs = framesIn(l.takeOutput());
  ASSERT_EQ(fs.size(), 1u);
  protocol::Hello h;
  ASSERT_EQ(protocol::decode(fs[0], h), protocol::ErrorCode::kNone);
  EXPECT_EQ(h.device, protocol::Device::kHost);
  EXPECT_EQ(h.protocol_version, protocol::kProtocolVersion);
  // Hello resent every 0.5 s while nobody answers.
  l.update(1.2);
  EXPECT_EQ(l.pendingOutput(), 0u);
  l.update(1.5);
  EXPECT_EQ(countType(framesIn(l.takeOutput()), protocol::MsgType::kHello), 1);
  EXPECT_EQ(l.health(1.5).state, LinkState::kConnecting);
}

TEST(HardwareLink, HelloOfRightVersionBringsItUp) {
  Link l;
  l.portOpened(0.0);
  feed(l, frameOf(controllerHello()), 0.01);
  EXPECT_EQ(l.state(), LinkState::kUp);
  EXPECT_DOUBLE_EQ(l.upSince(), 0.01);
  const LinkHealth h = l.health(0.05);
  EXPECT_EQ(h.protocol_version, protocol::kProtocolVersion);
  EXPECT_EQ(h.firmware_version, 0x0100);
  EXPECT_EQ(h.frames_received, 1u);
  EXPECT_NEAR(h.last_frame_age, 0.04, 1e-6);
  EXPECT_FALSE(h.version_mismatch);
}

TEST(HardwareLink, VersionMismatchIsRefusedAndNeverActedOn) {
  Link l;
  int handled = 0;
  l.setFrameHandler([&](const protocol::Frame&, double) { ++handled; });
  l.portOpened(0.0);
  feed(l, frameOf(controllerHello(protocol::kProtocolVersion + 1)), 0.01);
  feed(l, someStatus(), 0.02);
  EXPECT_EQ(l.state(), LinkState::kConnecting);
  EXPECT_EQ(handled, 0);
  const LinkHealth h = l.health(0.02);
  EXPECT_TRUE(h.version_mismatch);
  EXPECT_EQ(h.protocol_version, protocol::kProtocolVersion + 1);
  // Still refused after a while; a reflashed controller with the right version is accepted.
  for (double t = 0.0; t < 2.0; t += 0.01) l.update(t);
  EXPECT_EQ(l.state(), LinkState::kConnecting);
  feed(l, frameOf(controllerHello()), 2.0);
  EXPECT_EQ(l.state(), LinkState::kUp);
  EXPECT_FALSE(l.health(2.0).version_mismatch);
  feed(l, someStatus(), 2.01);
  EXPECT_EQ(handled, 1);
}

TEST(HardwareLink, VersionChangeWhileUpDropsBackToConnecting) {
  UpLink u;
  feed(u.link, frameOf(controllerHello(7)), 0.1);
  EXPECT_EQ(u.link.state(), LinkState::kConnecting);
  feed(u.link, someStatus(), 0.11);
  EXPECT_EQ(u.handled, 0);
}

TEST(HardwareLink, WrongDeviceIsRefused) {
  Link l;  // expects the drive controller
  l.portOpened(0.0);
  feed(l, frameOf(controllerHello(protocol::kProtocolVersion, protocol::Device::kManipulator)), 0.01);
  EXPECT_EQ(l.state(), LinkState::kConnecting);
  EXPECT_TRUE(l.health(0.01).wrong_device);
}

TEST(HardwareLink, SilenceMakesItStaleAndFramesBringItBack) {
  UpLink u;
  const uint32_t epoch = u.link.upEpoch();
  u.link.update(0.2);
  EXPECT_EQ(u.link.state(), LinkState::kUp);  // 0.2 s is still fine
  u.link.update(0.201);
  EXPECT_EQ(u.link.state(), LinkState::kStale);
  EXPECT_EQ(u.link.health(0.201).state, LinkState::kStale);
  feed(u.link, someStatus(), 0.5);
  EXPECT_EQ(u.link.state(), LinkState::kUp);
  EXPECT_EQ(u.link.upEpoch(), epoch + 1);  // a new epoch: the motion gate wants a fresh command
  EXPECT_DOUBLE_EQ(u.link.upSince(), 0.5);
  EXPECT_EQ(u.handled, 1);
}

TEST(HardwareLink, StatusesKeepItUp) {
  UpLink u;
  for (double t = 0.05; t < 3.0; t += 0.05) {
    feed(u.link, someStatus(), t);
    u.link.update(t + 0.01);
    EXPECT_EQ(u.link.state(), LinkState::kUp) << t;
  }
}

TEST(HardwareLink, PortGoneGoesDownWithDoublingBackoff) {
  UpLink u;
  Link& l = u.link;
  l.portClosed(1.0);
  EXPECT_EQ(l.state(), LinkState::kDown);
  EXPECT_EQ(l.pendingOutput(), 0u);
  l.update(1.1);
  l.send(protocol::Heartbeat());
  EXPECT_EQ(l.pendingOutput(), 0u);  // nothing is queued for a closed port
  EXPECT_FALSE(l.reconnectDue(1.49));
  EXPECT_TRUE(l.reconnectDue(1.5));
  // Attempts fail: 0.5, 1, 2, 4, 5, 5 s.
  double t = 1.5;
  const double expected[] = {1.0, 2.0, 4.0, 5.0, 5.0};
  for (double d : expected) {
    l.openFailed(t);
    EXPECT_DOUBLE_EQ(l.reconnectDelay(), d);
    EXPECT_FALSE(l.reconnectDue(t + d - 0.001));
    EXPECT_TRUE(l.reconnectDue(t + d));
    t += d;
  }
  EXPECT_EQ(l.health(t).state, LinkState::kDown);
  EXPECT_DOUBLE_EQ(l.health(t).reconnect_delay, 5.0);
  // Reconnect: CONNECTING, then UP; reconnects counted; the next loss starts again at 0.5 s.
  l.portOpened(t);
  EXPECT_EQ(l.state(), LinkState::kConnecting);
  EXPECT_EQ(l.health(t).reconnects, 1u);
  feed(l, frameOf(controllerHello()), t + 0.01);
  EXPECT_EQ(l.state(), LinkState::kUp);
  l.portClosed(t + 1.0);
  EXPECT_DOUBLE_EQ(l.reconnectDelay(), 0.5);
}

TEST(HardwareLink, PortThatNeverComesUpKeepsBackingOff) {
  Link l;
  l.portOpened(0.0);
  l.portClosed(0.1);  // opened but no Hello: backs off further
  EXPECT_DOUBLE_EQ(l.reconnectDelay(), 1.0);
  l.portOpened(1.1);
  l.portClosed(1.2);
  EXPECT_DOUBLE_EQ(l.reconnectDelay(), 2.0);
}

TEST(HardwareLink, HeartbeatsAtTheirRateWithRoundTripFromEchoes) {
  UpLink u;
  Link& l = u.link;
  // The first heartbeat goes out at once after UP, then every 0.1 s.
  int heartbeats = 0;
  protocol::Heartbeat last;
  for (int ms = 0; ms <= 1000; ++ms) {
    const double t = ms * 0.001;
    if (ms % 50 == 0) feed(l, someStatus(), t);
    l.update(t);
    for (const auto& f : framesIn(l.takeOutput())) {
      if (f.type != protocol::MsgType::kHeartbeat) continue;
      ++heartbeats;
      ASSERT_EQ(protocol::decode(f, last), protocol::ErrorCode::kNone);
    }
  }
  EXPECT_GE(heartbeats, 10);
  EXPECT_LE(heartbeats, 11);
  EXPECT_TRUE(std::isnan(l.health(1.0).round_trip_latency));
  // The controller echoes the last one 12 ms after it was sent.
  protocol::Heartbeat echo;
  echo.sequence = 77;
  echo.time_ms = 5000;
  echo.echo_sequence = last.sequence;
  echo.echo_time_ms = last.time_ms;
  const double sent = last.time_ms * 0.001;
  feed(l, frameOf(echo), sent + 0.012);
  EXPECT_NEAR(l.health(sent + 0.012).round_trip_latency, 0.012, 1e-6);
  // The next heartbeat echoes the controller's.
  l.update(sent + 0.2);
  protocol::Heartbeat next;
  for (const auto& f : framesIn(l.takeOutput()))
    if (f.type == protocol::MsgType::kHeartbeat) {
      ASSERT_EQ(protocol::decode(f, next), protocol::ErrorCode::kNone);
    }
  EXPECT_EQ(next.echo_sequence, 77);
  EXPECT_EQ(next.echo_time_ms, 5000u);
  // An echo of something we never sent is ignored.
  echo.echo_sequence = static_cast<uint16_t>(last.sequence + 100);
  echo.echo_time_ms = 1;
  feed(l, frameOf(echo), sent + 0.3);
  EXPECT_NEAR(l.health(sent + 0.3).round_trip_latency, 0.012, 1e-6);
}

TEST(HardwareLink, RoundTripSurvivesWireClockWrap) {
  UpLink u;
  Link& l = u.link;
  const double t = 4294967.290;  // just below 2^32 ms
  feed(l, someStatus(), t);
  l.update(t);
  protocol::Heartbeat sent;
  for (const auto& f : framesIn(l.takeOutput()))
    if (f.type == protocol::MsgType::kHeartbeat) {
      ASSERT_EQ(protocol::decode(f, sent), protocol::ErrorCode::kNone);
    }
  protocol::Heartbeat echo;
  echo.echo_sequence = sent.sequence;
  echo.echo_time_ms = sent.time_ms;
  feed(l, frameOf(echo), t + 0.020);  // wire clock wrapped in between
  EXPECT_NEAR(l.health(t + 0.02).round_trip_latency, 0.020, 1e-4);
}

TEST(HardwareLink, CorruptBytesAreCountedAndNeverActedOn) {
  UpLink u;
  Link& l = u.link;
  std::vector<uint8_t> bytes = {0x00, 0xA5, 0xFF, 0x13, 0x37, 0xA5};  // garbage, bad headers
  std::vector<uint8_t> bad = someStatus();
  bad[10] ^= 0x08;  // bit flip in the payload: bad CRC
  bytes.insert(bytes.end(), bad.begin(), bad.end());
  std::vector<uint8_t> truncated = someStatus();
  truncated.resize(truncated.size() - 3);
  bytes.insert(bytes.end(), truncated.begin(), truncated.end());
  feed(l, bytes, 0.05);
  EXPECT_EQ(u.handled, 0);
  const uint32_t errors = l.health(0.05).frame_errors;
  EXPECT_GE(errors, 2u);
  EXPECT_GT(l.health(0.05).garbage_bytes, 0u);
  // A good frame right behind the garbage is still found.
  feed(l, someStatus(), 0.06);
  EXPECT_EQ(u.handled, 1);
  EXPECT_EQ(l.health(0.06).frames_received, 2u);  // hello + status
  // Out-of-range fields inside a valid CRC: a decode error, never acted on.
  const uint8_t payload[6] = {1, 0, 9, 0, 1, 0};  // device 9
  uint8_t buf[protocol::kMaxFrameSize];
  const size_t n = protocol::encodeFrame(protocol::MsgType::kHello, payload, 6, buf, sizeof(buf));
  feed(l, std::vector<uint8_t>(buf, buf + n), 0.07);
  EXPECT_EQ(l.health(0.07).decode_errors, 1u);
  EXPECT_EQ(l.state(), LinkState::kUp);
}

TEST(HardwareLink, ControllerRebootStartsANewEpoch) {
  UpLink u;  // the boot Hello brought it up at t = 0
  const uint32_t epoch = u.link.upEpoch();
  // The reply to our own Hello request (sent at t = 0) is not a reboot.
  feed(u.link, frameOf(controllerHello()), 0.01);
  EXPECT_EQ(u.link.upEpoch(), epoch);
  EXPECT_EQ(u.link.health(0.01).controller_resets, 0u);
  // A Hello long after any request is.
  feed(u.link, frameOf(controllerHello()), 2.0);
  EXPECT_EQ(u.link.upEpoch(), epoch + 1);
  EXPECT_EQ(u.link.health(2.0).controller_resets, 1u);
  EXPECT_EQ(u.link.state(), LinkState::kUp);
}

TEST(HardwareMotionGate, OpensOnlyOnUpPlusFreshCommand) {
  Link l;
  MotionGate g;
  EXPECT_FALSE(g.offer(l, 0.0));  // DOWN
  l.portOpened(0.0);
  EXPECT_FALSE(g.offer(l, 0.0));  // CONNECTING
  feed(l, frameOf(controllerHello()), 1.0);
  EXPECT_FALSE(g.offer(l, 0.9));  // stamped before the link came up
  EXPECT_FALSE(g.open());
  EXPECT_TRUE(g.offer(l, 1.0));
  EXPECT_TRUE(g.open());
  // Link lost: closed, and stays closed after recovery until a fresh command.
  l.update(1.3);
  ASSERT_EQ(l.state(), LinkState::kStale);
  g.update(l);
  EXPECT_FALSE(g.open());
  EXPECT_FALSE(g.offer(l, 1.3));
  feed(l, someStatus(), 2.0);
  ASSERT_EQ(l.state(), LinkState::kUp);
  g.update(l);
  EXPECT_FALSE(g.open());
  EXPECT_FALSE(g.offer(l, 1.5));  // queued during the outage
  EXPECT_TRUE(g.offer(l, 2.0));
}

TEST(HardwareLink, WireMsWraps) {
  EXPECT_EQ(toWireMs(0.0), 0u);
  EXPECT_EQ(toWireMs(1.2345), 1235u);  // rounded
  EXPECT_EQ(toWireMs(4294967.296), 0u);
  EXPECT_EQ(toWireMs(1.7e9), static_cast<uint32_t>(1700000000000ULL % 4294967296ULL));
}
