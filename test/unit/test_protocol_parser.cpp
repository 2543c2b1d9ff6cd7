// Parser robustness: garbage, truncation, wrong lengths, every 1- and 2-bit flip, resync.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "cotton_rover/protocol/protocol.h"

using namespace cotton_rover::protocol;

namespace {

using Bytes = std::vector<uint8_t>;

template <class M>
Bytes frameOf(const M& m) {
  uint8_t buf[kMaxFrameSize];
  const size_t n = encode(m, buf, sizeof(buf));
  EXPECT_GT(n, 0u);
  return Bytes(buf, buf + n);
}

/// Result of feeding a byte stream: delivered frames and error events.
struct Fed {
  std::vector<Frame> frames;
  std::vector<ErrorCode> errors;
};

Fed feedAll(Parser& p, const Bytes& bytes) {
  Fed out;
  for (uint8_t b : bytes) {
    Parser::Event e = p.feed(b);
    while (e != Parser::Event::kNone) {
      if (e == Parser::Event::kFrame) out.frames.push_back(p.frame());
      else out.errors.push_back(p.error());
      e = p.poll();
    }
  }
  return out;
}

/// One valid frame of each type, with payloads that exercise many bits.
std::vector<Bytes> sampleFrames() {
  std::vector<Bytes> v;
  Hello h;
  h.device = Device::kDrive;
  h.firmware_version = 0x0103;
  v.push_back(frameOf(h));
  Heartbeat hb;
  hb.sequence = 0x1234;
  hb.time_ms = 0x89ABCDEF;
  hb.echo_sequence = 0x1233;
  hb.echo_time_ms = 0x01020304;
  v.push_back(frameOf(hb));
  ErrorReply er;
  er.code = ErrorCode::kBadCrc;
  er.rejected_type = 0x11;
  v.push_back(frameOf(er));
  DriveCommand dc;
  dc.sequence = 513;
  dc.flags = DriveCommand::kFlagEnable;
  dc.throttle_permille = 650;
  dc.swashplate_permille = -420;
  dc.articulation_mrad = 333;
  dc.speed_setpoint_mm_s = 900;
  v.push_back(frameOf(dc));
  DriveStatus ds;
  ds.faults = drive_fault::kWatchdog;
  ds.encoder_left_ticks = 123456;
  ds.encoder_right_ticks = -654321;
  ds.articulation_mrad = -12;
  ds.articulation_relay = 1;
  ds.throttle_permille = 100;
  ds.articulation_adc = 512;
  ds.uptime_ms = 987654;
  v.push_back(frameOf(ds));
  ManipulatorCommand mc;
  mc.sequence = 77;
  mc.action = ManipulatorAction::kMove;
  mc.horizontal.steps = 2500;
  mc.horizontal.direction = 1;
  mc.vertical.steps = 9000;
  mc.vertical.direction = -1;
  mc.max_speed_mm_s = 1000;
  mc.flags = ManipulatorCommand::kFlagVacuum;
  v.push_back(frameOf(mc));
  ManipulatorStatus ms;
  ms.flags = ManipulatorStatus::kFlagHomed | ManipulatorStatus::kFlagBusy;
  ms.horizontal_position_steps = 2500;
  ms.vertical_position_steps = 9000;
  ms.uptime_ms = 42;
  v.push_back(frameOf(ms));
  return v;
}

}  // namespace

TEST(ProtocolParser, BackToBackFramesOfEveryType) {
  Bytes stream;
  const auto frames = sampleFrames();
  for (const auto& f : frames) stream.insert(stream.end(), f.begin(), f.end());
  Parser p;
  const Fed r = feedAll(p, stream);
  ASSERT_EQ(r.frames.size(), frames.size());
  EXPECT_TRUE(r.errors.empty());
  EXPECT_EQ(p.stats().frames, frames.size());
  EXPECT_EQ(p.stats().garbage_bytes, 0u);
  EXPECT_EQ(p.stats().bytes, stream.size());
}

TEST(ProtocolParser, GarbageBeforeBetweenAndAfterFrames) {
  std::mt19937 rng(1);
  const auto frames = sampleFrames();
  Bytes stream;
  for (int rep = 0; rep < 20; ++rep) {
    for (int i = 0; i < 37; ++i) stream.push_back(static_cast<uint8_t>(rng()));
    stream.push_back(kStartByte);  // lone start bytes in the garbage
    const auto& f = frames[rep % frames.size()];
    stream.insert(stream.end(), f.begin(), f.end());
  }
  Parser p;
  const Fed r = feedAll(p, stream);
  ASSERT_EQ(r.frames.size(), 20u);
  for (size_t i = 0; i < r.frames.size(); ++i) {
    EXPECT_EQ(static_cast<uint8_t>(r.frames[i].type), frames[i % frames.size()][2]);
  }
  EXPECT_GT(p.stats().garbage_bytes, 0u);
}

TEST(ProtocolParser, PureRandomGarbageYieldsNoFrame) {
  std::mt19937 rng(7);
  Bytes junk(200000);
  for (auto& b : junk) b = static_cast<uint8_t>(rng());
  Parser p;
  const Fed r = feedAll(p, junk);
  // A random 3-byte header matches a (type, len) pair with p ~ 7/65536 and then needs a 16-bit
  // CRC match: expected false frames in 200 kB ~ 200000/256 * 7/65536 / 65536 << 1.
  EXPECT_EQ(r.frames.size(), 0u);
  EXPECT_EQ(p.stats().bytes, junk.size());
  EXPECT_LE(p.buffered(), kMaxFrameSize);
}

TEST(ProtocolParser, TruncatedFrameThenValidFrameResyncs) {
  const auto frames = sampleFrames();
  for (const auto& victim : frames) {
    for (size_t cut = 1; cut < victim.size(); ++cut) {
      Bytes stream(victim.begin(), victim.begin() + cut);
      const auto& good = frames[4];  // drive status, the longest
      stream.insert(stream.end(), good.begin(), good.end());
      Parser p;
      const Fed r = feedAll(p, stream);
      ASSERT_EQ(r.frames.size(), 1u) << "cut " << cut;
      EXPECT_EQ(r.frames[0].type, MsgType::kDriveStatus);
      EXPECT_EQ(p.buffered(), 0u);
    }
  }
}

TEST(ProtocolParser, WrongLengthAndUnknownTypeAreRejectedEarly) {
  Parser p;
  Fed r = feedAll(p, {kStartByte, 5, static_cast<uint8_t>(MsgType::kDriveCommand)});
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0], ErrorCode::kBadLength);
  EXPECT_EQ(p.stats().length_errors, 1u);
  r = feedAll(p, {kStartByte, 6, 0x04});
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0], ErrorCode::kBadType);
  r = feedAll(p, {kStartByte, 255, 0x03});
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0], ErrorCode::kBadLength);
  // A well-formed frame of a valid (type, len) whose CRC is wrong.
  Bytes f = sampleFrames()[0];
  f.back() ^= 0x01;
  r = feedAll(p, f);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0], ErrorCode::kBadCrc);
  EXPECT_TRUE(r.frames.empty());
  EXPECT_EQ(p.stats().errors(), 4u);
}

TEST(ProtocolParser, FrameHiddenInsideCorruptCandidateIsRecovered) {
  // A bogus header claims a 32-byte drive status; a real heartbeat follows inside the window.
  const Bytes hb = sampleFrames()[1];
  Bytes stream = {kStartByte, 32, static_cast<uint8_t>(MsgType::kDriveStatus), 0x00};
  stream.insert(stream.end(), hb.begin(), hb.end());
  for (int i = 0; i < 40; ++i) stream.push_back(0x00);  // padding, no start bytes
  Parser p;
  const Fed r = feedAll(p, stream);
  ASSERT_EQ(r.frames.size(), 1u);
  EXPECT_EQ(r.frames[0].type, MsgType::kHeartbeat);
  EXPECT_EQ(p.stats().crc_errors, 1u);
}

TEST(ProtocolParser, EverySingleBitFlipIsRejected) {
  for (const auto& f : sampleFrames()) {
    for (size_t bit = 0; bit < f.size() * 8; ++bit) {
      Bytes g = f;
      g[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
      Parser p;
      const Fed r = feedAll(p, g);
      EXPECT_TRUE(r.frames.empty()) << "type " << int(f[2]) << " bit " << bit;
    }
  }
}

TEST(ProtocolParser, EveryDoubleBitFlipIsRejected) {
  size_t cases = 0;
  for (const auto& f : sampleFrames()) {
    const size_t bits = f.size() * 8;
    for (size_t a = 0; a < bits; ++a) {
      for (size_t b = a + 1; b < bits; ++b) {
        Bytes g = f;
        g[a / 8] ^= static_cast<uint8_t>(1u << (a % 8));
        g[b / 8] ^= static_cast<uint8_t>(1u << (b % 8));
        Parser p;
        const Fed r = feedAll(p, g);
        ++cases;
        ASSERT_TRUE(r.frames.empty()) << "type " << int(f[2]) << " bits " << a << "," << b;
      }
    }
  }
  EXPECT_GT(cases, 50000u);
}

TEST(ProtocolParser, BitFlipFollowedByValidFrameStillDeliversTheValidOne) {
  const auto frames = sampleFrames();
  const Bytes& f = frames[3];
  const Bytes& good = frames[5];
  for (size_t bit = 0; bit < f.size() * 8; ++bit) {
    Bytes g = f;
    g[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    g.insert(g.end(), good.begin(), good.end());
    Parser p;
    const Fed r = feedAll(p, g);
    ASSERT_EQ(r.frames.size(), 1u) << "bit " << bit;
    EXPECT_EQ(r.frames[0].type, MsgType::kManipulatorCommand);
  }
}

TEST(ProtocolParser, RandomCorruptionNeverDeliversAlteredFrame) {
  // Random streams of valid frames with random byte damage: every delivered frame must be
  // byte-identical to one of the frames that was sent undamaged.
  std::mt19937 rng(3);
  const auto frames = sampleFrames();
  Bytes stream;
  size_t intact = 0;
  for (int i = 0; i < 5000; ++i) {
    Bytes f = frames[rng() % frames.size()];
    if (rng() % 4 == 0) {
      f[rng() % f.size()] ^= static_cast<uint8_t>(1 + rng() % 255);
    } else if (rng() % 8 == 0) {
      f.resize(rng() % f.size());
    } else {
      ++intact;
    }
    stream.insert(stream.end(), f.begin(), f.end());
  }
  Parser p;
  const Fed r = feedAll(p, stream);
  for (const auto& fr : r.frames) {
    Bytes re(kMaxFrameSize);
    re.resize(encodeFrame(fr.type, fr.payload, fr.length, re.data(), re.size()));
    bool found = false;
    for (const auto& f : frames) found = found || f == re;
    ASSERT_TRUE(found);
  }
  // Each damaged/truncated frame may also take its successor down with it only if the damage
  // hides it; almost all intact frames must come through.
  EXPECT_GE(r.frames.size(), intact * 95 / 100);
  EXPECT_LE(r.frames.size(), intact);
}

TEST(ProtocolParser, ResetClearsCountersAndBuffer) {
  Parser p;
  feedAll(p, {kStartByte, 6});
  EXPECT_EQ(p.buffered(), 2u);
  p.reset();
  EXPECT_EQ(p.buffered(), 0u);
  EXPECT_EQ(p.stats().bytes, 0u);
}
