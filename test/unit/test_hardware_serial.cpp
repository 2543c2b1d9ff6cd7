// PtyPair + SerialPort on real file descriptors (no sleeps: poll with a timeout), and the
// SerialLinkRunner driving a DriveLink against a DriveEmulator over a pty with a fake clock:
// loopback both ways, raw bytes, hang-up and vanished symlink detection, reconnect with back-off.
#include <gtest/gtest.h>

#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cotton_rover/hardware/drive_link.h"
#include "cotton_rover/hardware/emulators.h"
#include "cotton_rover/hardware/serial_port.h"

using namespace cotton_rover;
using namespace cotton_rover::hardware;

namespace {

std::string tempLinkPath(const char* tag) {
  return "/tmp/cotton_rover_test_" + std::string(tag) + "_" + std::to_string(::getpid());
}

bool waitFd(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) > 0;
}

/// Read from the master until @p n bytes arrived or 1 s passed.
std::vector<uint8_t> readMaster(PtyPair& pty, size_t n) {
  std::vector<uint8_t> got;
  for (int i = 0; i < 100 && got.size() < n; ++i) {
    if (waitFd(pty.masterFd(), 10)) pty.read(got);
  }
  return got;
}

std::vector<uint8_t> readPort(SerialPort& port, size_t n) {
  std::vector<uint8_t> got;
  for (int i = 0; i < 100 && got.size() < n; ++i) {
    if (port.waitReadable(10)) port.read(got);
  }
  return got;
}

bool exists(const std::string& p) {
  struct stat st;
  return ::lstat(p.c_str(), &st) == 0;
}

}  // namespace

TEST(HardwareSerial, BaudTable) {
  EXPECT_NE(baudToSpeed(115200), 0u);
  EXPECT_NE(baudToSpeed(9600), 0u);
  EXPECT_EQ(baudToSpeed(12345), 0u);
  SerialPort p;
  EXPECT_FALSE(p.open("/dev/null", 12345));
  EXPECT_FALSE(p.open("/nonexistent/tty", 115200));
  EXPECT_FALSE(p.isOpen());
  EXPECT_FALSE(p.lastError().empty());
  EXPECT_FALSE(p.open("/dev/null", 115200));  // not a tty
}

TEST(HardwareSerial, PtyLoopbackBothWaysIsRawAndSymlinked) {
  const std::string link = tempLinkPath("loop");
  PtyPair pty;
  ASSERT_TRUE(pty.open(link)) << pty.lastError();
  EXPECT_EQ(pty.portPath(), link);
  char target[256] = {};
  ASSERT_GT(::readlink(link.c_str(), target, sizeof(target) - 1), 0);
  EXPECT_EQ(pty.slavePath(), target);

  // Bytes written before the bridge opens are flushed by open(), never echoed back.
  const uint8_t early[] = {0xA5, 0x0D, 0x0A, 0x03};
  EXPECT_EQ(pty.write(early, sizeof(early)), sizeof(early));
  EXPECT_FALSE(waitFd(pty.masterFd(), 20));

  SerialPort port;
  ASSERT_TRUE(port.open(link, 115200)) << port.lastError();
  EXPECT_TRUE(port.pathValid());
  std::vector<uint8_t> none;
  EXPECT_EQ(port.read(none), 0);
  EXPECT_TRUE(none.empty());

  // Every byte value passes unchanged in both directions (no CR/LF mapping, no flow control).
  std::vector<uint8_t> all(256);
  for (int i = 0; i < 256; ++i) all[i] = static_cast<uint8_t>(i);
  ASSERT_TRUE(port.writeAll(all));
  EXPECT_EQ(readMaster(pty, 256), all);
  EXPECT_EQ(pty.write(all), 256u);
  EXPECT_EQ(readPort(port, 256), all);
  EXPECT_FALSE(waitFd(pty.masterFd(), 20));  // no echo of what the master wrote

  // Closing and reopening the slave works (the pair holds its own slave fd).
  port.close();
  ASSERT_TRUE(port.open(link, 115200));
  ASSERT_TRUE(port.writeAll(all.data(), 10));
  EXPECT_EQ(readMaster(pty, 10).size(), 10u);

  pty.close();
  EXPECT_FALSE(exists(link));  // symlink removed
}

TEST(HardwareSerial, HangUpAndVanishedPathAreDetected) {
  const std::string link = tempLinkPath("hup");
  auto pty = std::make_unique<PtyPair>();
  ASSERT_TRUE(pty->open(link));
  SerialPort port;
  ASSERT_TRUE(port.open(link, 115200));
  const uint8_t data[] = {1, 2, 3};
  pty->write(data, 3);
  pty.reset();  // fake hardware gone: master closed, symlink removed
  EXPECT_FALSE(port.pathValid());
  std::vector<uint8_t> got;
  ssize_t r = 0;
  for (int i = 0; i < 10 && port.isOpen(); ++i) {
    port.waitReadable(10);
    r = port.read(got);
  }
  EXPECT_FALSE(port.isOpen());
  EXPECT_LE(r, 3);
  EXPECT_FALSE(port.writeAll(data, 3));
  EXPECT_FALSE(port.open(link, 115200));  // nothing there any more

  // A symlink repointed to another pty is a vanished port too.
  PtyPair a, b;
  ASSERT_TRUE(a.open(link));
  ASSERT_TRUE(port.open(link, 115200));
  EXPECT_TRUE(port.pathValid());
  ASSERT_TRUE(b.open(link));  // replaces the symlink
  EXPECT_FALSE(port.pathValid());
  a.close();                  // not ours any more: must not remove b's link
  EXPECT_TRUE(exists(link));
  b.close();
  EXPECT_FALSE(exists(link));
}

TEST(HardwareSerial, RefusesToReplaceARegularFile) {
  const std::string path = tempLinkPath("file");
  FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fclose(f);
  PtyPair pty;
  EXPECT_FALSE(pty.open(path));
  EXPECT_TRUE(exists(path));
  ::unlink(path.c_str());
}

namespace {

/// Fake hardware side: an emulator behind a PtyPair, advanced on the test's fake clock.
struct FakeArduino {
  PtyPair pty;
  DriveEmulator emu;
  std::vector<uint8_t> buf;
  void pump(uint32_t ms) {
    buf.clear();
    pty.read(buf);
    emu.receive(buf.data(), buf.size());
    emu.runUntil(ms);
    pty.write(emu.takeOutput());
  }
};

}  // namespace

TEST(HardwareSerial, RunnerDrivesALinkOverAPtyAndReconnects) {
  const std::string link = tempLinkPath("runner");
  auto hw = std::make_unique<FakeArduino>();
  ASSERT_TRUE(hw->pty.open(link));
  DriveLink bridge;
  SerialLinkRunner runner(bridge.link(), link, 115200);
  uint32_t ms = 0;
  // One bridge cycle per 5 fake ms; between cycles wait (bounded) for the other side's bytes.
  auto cycle = [&](FakeArduino* arduino) {
    ms += 5;
    const double now = ms * 0.001;
    if (arduino) arduino->pump(ms);
    if (runner.port().isOpen()) runner.port().waitReadable(arduino ? 2 : 0);
    runner.pollInput(now);
    bridge.update(now);
    runner.flushOutput(now);
    if (arduino && waitFd(arduino->pty.masterFd(), 0)) arduino->pump(ms);
  };
  for (int i = 0; i < 40 && !bridge.link().isUp(); ++i) cycle(hw.get());
  ASSERT_EQ(bridge.link().state(), LinkState::kUp) << runner.lastError();

  DriveCommandSi c;
  c.enable = true;
  c.throttle = 0.25;
  ASSERT_EQ(bridge.command(c, ms * 0.001, ms * 0.001), CommandResult::kAccepted);
  for (int i = 0; i < 40; ++i) cycle(hw.get());
  EXPECT_EQ(hw->emu.outputs().throttle_us, 1250);
  DriveStatusSi s = bridge.status(ms * 0.001);
  EXPECT_TRUE(s.valid);
  EXPECT_FLOAT_EQ(s.throttle, 0.25f);
  EXPECT_EQ(s.link.frame_errors, 0u);

  // Fake hardware dies: DOWN at once (EIO / vanished path), FAULT_LINK, motion refused.
  hw.reset();
  cycle(nullptr);
  cycle(nullptr);
  EXPECT_EQ(bridge.link().state(), LinkState::kDown);
  const uint32_t down_ms = ms;
  EXPECT_TRUE(bridge.status(ms * 0.001).faults & protocol::drive_fault::kLink);
  EXPECT_FALSE(bridge.motionCommanded(ms * 0.001));
  // Attempts at +0.5 s, then +1 s, +2 s ... while the port is missing.
  while (ms < down_ms + 1200) cycle(nullptr);
  EXPECT_DOUBLE_EQ(bridge.link().reconnectDelay(), 1.0);
  EXPECT_FALSE(runner.lastError().empty());
  // It comes back (a new pty at the same path): reconnected within the back-off, UP, gate shut.
  hw = std::make_unique<FakeArduino>();
  ASSERT_TRUE(hw->pty.open(link));
  for (int i = 0; i < 400 && !bridge.link().isUp(); ++i) cycle(hw.get());
  ASSERT_EQ(bridge.link().state(), LinkState::kUp);
  EXPECT_LE(ms - down_ms, 1600u + 100u);
  s = bridge.status(ms * 0.001);
  EXPECT_EQ(s.link.reconnects, 1u);
  EXPECT_FALSE(bridge.motionCommanded(ms * 0.001));
  for (int i = 0; i < 20; ++i) cycle(hw.get());
  EXPECT_EQ(hw->emu.outputs().throttle_us, 1000);  // not resumed without a fresh command
  ASSERT_EQ(bridge.command(c, ms * 0.001, ms * 0.001), CommandResult::kAccepted);
  for (int i = 0; i < 20; ++i) cycle(hw.get());
  EXPECT_EQ(hw->emu.outputs().throttle_us, 1250);
}
