// Proof against the REAL firmware images in simavr: a host program talks to the drive and the
// manipulator controllers over the harness's pty with the protocol library, checks that commands
// produce the right outputs and status, and that > 250 ms of silence trips the watchdog.
//   sim_proof <build_dir>     (expects simavr_harness, drive_controller.elf,
//                              manipulator_controller.elf in build_dir); exit 0 = all passed.
#include <fcntl.h>
#include <signal.h>
#include <sys/select.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "cotton_rover/protocol/protocol.h"

using namespace cotton_rover::protocol;
namespace {

int g_failures = 0;
#define CHECK(cond, ...)                                              \
  do {                                                                \
    if (cond) {                                                       \
      std::printf("  ok   ");                                         \
    } else {                                                          \
      std::printf("  FAIL ");                                         \
      ++g_failures;                                                   \
    }                                                                 \
    std::printf(__VA_ARGS__);                                         \
    std::printf("\n");                                                \
  } while (0)

double nowS() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

/// The harness process: line commands on its stdin, replies on its stdout.
class Harness {
 public:
  Harness(const std::string& exe, const std::string& elf) {
    int in[2], out[2];
    if (pipe(in) != 0 || pipe(out) != 0) std::exit(2);
    pid_ = fork();
    if (pid_ == 0) {
      dup2(in[0], 0);
      dup2(out[1], 1);
      close(in[1]);
      close(out[0]);
      execl(exe.c_str(), exe.c_str(), elf.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    close(in[0]);
    close(out[1]);
    to_ = fdopen(in[1], "w");
    from_ = fdopen(out[0], "r");
    for (std::string l = line(); !l.empty(); l = line()) {
      if (l.rfind("pty ", 0) == 0) pty_ = l.substr(4);
      if (l == "ready") break;
    }
  }
  ~Harness() {
    std::fprintf(to_, "quit\n");
    std::fflush(to_);
    int st = 0;
    waitpid(pid_, &st, 0);
  }
  std::string line() {
    char buf[512];
    if (!std::fgets(buf, sizeof(buf), from_)) return "";
    std::string s(buf);
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    return s;
  }
  std::string cmd(const std::string& c) {
    std::fprintf(to_, "%s\n", c.c_str());
    std::fflush(to_);
    return line();
  }
  /// Integer after "key=" (or the last word) of a reply.
  long value(const std::string& c, const std::string& key = "") {
    const std::string r = cmd(c);
    if (key.empty()) return std::strtol(r.substr(r.rfind(' ') + 1).c_str(), nullptr, 10);
    const size_t p = r.find(key + "=");
    return p == std::string::npos ? -1 : std::strtol(r.c_str() + p + key.size() + 1, nullptr, 10);
  }
  const std::string& pty() const { return pty_; }

 private:
  pid_t pid_ = -1;
  FILE* to_ = nullptr;
  FILE* from_ = nullptr;
  std::string pty_;
};

/// Host side of the serial link over the pty.
class Link {
 public:
  explicit Link(const std::string& path) {
    fd_ = open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    termios t{};
    tcgetattr(fd_, &t);
    cfmakeraw(&t);
    tcsetattr(fd_, TCSANOW, &t);
  }
  ~Link() { close(fd_); }
  bool ok() const { return fd_ >= 0; }
  template <class M>
  void send(const M& m) {
    uint8_t b[kMaxFrameSize];
    const size_t n = encode(m, b, sizeof(b));
    if (n == 0 || write(fd_, b, n) != static_cast<ssize_t>(n)) std::printf("  (send failed)\n");
    last_send_s = nowS();
  }
  double last_send_s = 0;
  void sendRaw(const uint8_t* b, size_t n) { (void)!write(fd_, b, n); }
  /// Read and dispatch frames for @p seconds.
  void pump(double seconds) {
    const double end = nowS() + seconds;
    for (;;) {
      const double left = end - nowS();
      if (left <= 0) break;
      fd_set s;
      FD_ZERO(&s);
      FD_SET(fd_, &s);
      timeval tv{0, static_cast<suseconds_t>(left > 0.01 ? 10000 : left * 1e6)};
      if (select(fd_ + 1, &s, nullptr, nullptr, &tv) <= 0) continue;
      uint8_t buf[256];
      const ssize_t r = read(fd_, buf, sizeof(buf));
      for (ssize_t i = 0; i < r; ++i) {
        for (Parser::Event e = parser_.feed(buf[i]); e != Parser::Event::kNone; e = parser_.poll()) {
          if (e == Parser::Event::kFrame) dispatch(parser_.frame());
        }
      }
    }
  }
  int hellos = 0, drive_status = 0, manip_status = 0, errors = 0, heartbeats = 0;
  Hello hello;
  Heartbeat heartbeat;
  ErrorReply error;
  DriveStatus ds;
  ManipulatorStatus ms;
  double heartbeat_rx_s = 0;
  const Parser& parser() const { return parser_; }

 private:
  void dispatch(const Frame& f) {
    if (decode(f, ds) == ErrorCode::kNone) ++drive_status;
    else if (decode(f, ms) == ErrorCode::kNone) ++manip_status;
    else if (decode(f, hello) == ErrorCode::kNone) ++hellos;
    else if (decode(f, error) == ErrorCode::kNone) ++errors;
    else if (decode(f, heartbeat) == ErrorCode::kNone) { ++heartbeats; heartbeat_rx_s = nowS(); }
  }
  int fd_ = -1;
  Parser parser_;
};

uint32_t hostMs() { return static_cast<uint32_t>(nowS() * 1000.0); }

void commonLinkChecks(Link& link, Device device) {
  link.pump(0.3);
  CHECK(link.hellos >= 1 && link.hello.device == device && link.hello.protocol_version == kProtocolVersion,
        "boot hello: device %d, protocol version %u", static_cast<int>(link.hello.device),
        link.hello.protocol_version);
  Hello h;
  const int before = link.hellos;
  link.send(h);
  link.pump(0.1);
  CHECK(link.hellos == before + 1, "hello request answered");
  Heartbeat hb;
  hb.sequence = 321;
  hb.time_ms = hostMs();
  const double sent = nowS();
  link.send(hb);
  link.pump(0.15);
  CHECK(link.heartbeats == 1 && link.heartbeat.echo_sequence == 321 && link.heartbeat.echo_time_ms == hb.time_ms,
        "heartbeat echoed (seq %u), round trip %.1f ms", link.heartbeat.echo_sequence,
        (link.heartbeat_rx_s - sent) * 1000.0);
}

void driveProof(const std::string& dir) {
  std::printf("drive_controller.elf\n");
  Harness sim(dir + "/simavr_harness", dir + "/drive_controller.elf");
  CHECK(!sim.pty().empty(), "harness pty %s", sim.pty().c_str());
  Link link(sim.pty());
  sim.cmd("pin C0 0");     // e-stop loop closed
  sim.cmd("adc 0 2500");   // pot at centre (ADC 512 = 0 mrad)
  commonLinkChecks(link, Device::kDrive);
  link.pump(0.1);
  CHECK(link.ds.faults & drive_fault::kWatchdog, "before any command: WATCHDOG fault (faults=0x%x)", link.ds.faults);

  DriveCommand c;
  c.sequence = 10;
  c.flags = DriveCommand::kFlagEnable;
  c.throttle_permille = 500;
  c.swashplate_permille = 400;
  c.articulation_mrad = 300;
  for (int i = 0; i < 10; ++i) {
    link.send(c);
    link.pump(0.05);
  }
  CHECK(link.ds.faults == 0 && (link.ds.flags & DriveStatus::kFlagMotionAllowed),
        "command accepted: faults=0x%x motion_allowed=%d", link.ds.faults, link.ds.flags & 1);
  CHECK(link.ds.last_command_sequence == 10 && link.ds.throttle_permille == 500 &&
            link.ds.swashplate_permille == 400 && link.ds.articulation_target_mrad == 300,
        "status echoes seq %u throttle %u swash %d target %d", link.ds.last_command_sequence,
        link.ds.throttle_permille, link.ds.swashplate_permille, link.ds.articulation_target_mrad);
  CHECK(sim.value("ocr1", "a_us") == 1500 && sim.value("ocr1", "b_us") == 1700,
        "servo pulses: throttle %ld us, swashplate %ld us", sim.value("ocr1", "a_us"), sim.value("ocr1", "b_us"));
  CHECK(link.ds.articulation_relay == 1 && sim.value("get A0") == 1 && sim.value("get A1") == 0,
        "articulation error +300 mrad: left relay on (PA0=%ld, PA1=%ld)", sim.value("get A0"), sim.value("get A1"));
  sim.cmd("adc 0 3250");  // ADC 665 -> +299 mrad: inside the off band, relay must drop
  for (int i = 0; i < 4; ++i) { link.send(c); link.pump(0.05); }
  CHECK(link.ds.articulation_relay == 0 && sim.value("get A0") == 0 && link.ds.articulation_mrad > 280,
        "target reached (%d mrad): relays off", link.ds.articulation_mrad);

  sim.cmd("quad E4 E5 400 8000");
  for (int i = 0; i < 3; ++i) { link.send(c); link.pump(0.05); }
  sim.cmd("quad D3 D2 -200 8000");
  for (int i = 0; i < 3; ++i) { link.send(c); link.pump(0.05); }
  CHECK(link.ds.encoder_left_ticks == 400 && link.ds.encoder_right_ticks == -200,
        "encoders: left %d (400 edges), right %d (-200 edges)", link.ds.encoder_left_ticks,
        link.ds.encoder_right_ticks);

  // Bad command (throttle 2000, valid CRC) -> error reply, not acted on.
  uint8_t p[11] = {11, 0, DriveCommand::kFlagEnable, 0xD0, 0x07, 0, 0, 0, 0, 0, 0};
  uint8_t raw[kMaxFrameSize];
  link.sendRaw(raw, encodeFrame(MsgType::kDriveCommand, p, sizeof(p), raw, sizeof(raw)));
  link.pump(0.08);
  CHECK(link.errors >= 1 && link.error.code == ErrorCode::kBadValue && (link.ds.faults & drive_fault::kBadCommand) &&
            link.ds.throttle_permille == 500,
        "out-of-range command: error reply code %d, BAD_COMMAND fault, throttle still %u",
        static_cast<int>(link.error.code), link.ds.throttle_permille);
  // Garbage and a corrupt frame: counted, not acted on, link keeps working.
  uint8_t junk[64];
  for (size_t i = 0; i < sizeof(junk); ++i) junk[i] = static_cast<uint8_t>(i * 37 + 0xA5);
  link.sendRaw(junk, sizeof(junk));
  c.sequence = 12;
  c.throttle_permille = 900;
  uint8_t good[kMaxFrameSize];
  const size_t gn = encode(c, good, sizeof(good));
  good[5] ^= 0x10;  // corrupt copy first
  link.sendRaw(good, gn);
  c.throttle_permille = 600;
  for (int i = 0; i < 4; ++i) { link.send(c); link.pump(0.05); }
  CHECK(link.ds.throttle_permille == 600 && link.ds.rx_errors > 0 && !(link.ds.faults & drive_fault::kBadCommand),
        "after garbage + corrupt frame: throttle %u (never 900), firmware rx_errors %u",
        link.ds.throttle_permille, link.ds.rx_errors);

  // Silence: the watchdog must put the outputs in the safe state 250 ms (+ one 10 ms control
  // step) after the last command.  Measured in simulated time (the firmware's own clock), so a
  // loaded host that slows the simulation does not skew it; wall time is printed for reference.
  link.send(c);  // the last command; its simulated send time is the reference
  const long sim_sent_us = sim.value("time");
  const double last_cmd = link.last_send_s;
  long idle_us = -1, trip_uptime_ms = -1;
  while (nowS() - last_cmd < 0.7) {
    link.pump(0.003);
    if (trip_uptime_ms < 0 && (link.ds.faults & drive_fault::kWatchdog)) trip_uptime_ms = link.ds.uptime_ms;
    if (idle_us < 0 && sim.value("ocr1", "a_us") == 1000) idle_us = sim.value("time");
  }
  const double idle_ms = (idle_us - sim_sent_us) / 1000.0;
  CHECK(idle_us > 0 && idle_ms > 240 && idle_ms < 300,
        "silence: throttle servo back to idle %.0f ms (simulated) after the last command", idle_ms);
  CHECK(trip_uptime_ms > 0 && trip_uptime_ms * 1000.0 - sim_sent_us < 320000.0,
        "silence: first status with WATCHDOG stamped %.0f ms after the last command (20 Hz status)",
        trip_uptime_ms - sim_sent_us / 1000.0);
  CHECK(sim.value("ocr1", "a_us") == 1000 && sim.value("ocr1", "b_us") == 1500 && sim.value("get A0") == 0 &&
            sim.value("get A1") == 0 && link.ds.throttle_permille == 0 && !(link.ds.flags & 1),
        "watchdog outputs: throttle %ld us (idle), swashplate %ld us (neutral), relays off",
        sim.value("ocr1", "a_us"), sim.value("ocr1", "b_us"));
  c.sequence = 13;
  for (int i = 0; i < 3; ++i) { link.send(c); link.pump(0.05); }
  CHECK(link.ds.faults == 0 && sim.value("ocr1", "a_us") == 1600, "fresh command: motion resumes (%ld us)",
        sim.value("ocr1", "a_us"));
  sim.cmd("pin C0 1");
  for (int i = 0; i < 3; ++i) { link.send(c); link.pump(0.05); }
  CHECK((link.ds.faults & drive_fault::kEstop) && sim.value("ocr1", "a_us") == 1000, "e-stop input: safe outputs");
}

void manipulatorProof(const std::string& dir) {
  std::printf("manipulator_controller.elf\n");
  Harness sim(dir + "/simavr_harness", dir + "/manipulator_controller.elf");
  Link link(sim.pty());
  for (const char* pin : {"C0", "C5", "C4", "C3", "C2"}) sim.cmd(std::string("pin ") + pin + " 0");
  sim.cmd("pin C1 1");  // hose beam clear
  commonLinkChecks(link, Device::kManipulator);
  ManipulatorCommand c;
  c.sequence = 1;
  c.action = ManipulatorAction::kMove;
  c.horizontal = {100, 1};
  link.send(c);
  link.pump(0.1);
  CHECK(link.errors >= 1 && link.error.code == ErrorCode::kNotHomed && (link.ms.faults & manipulator_fault::kNotHomed),
        "move before homing refused (error %d)", static_cast<int>(link.error.code));

  c.sequence = 2;
  c.action = ManipulatorAction::kHome;
  for (int i = 0; i < 6; ++i) { link.send(c); link.pump(0.05); }
  CHECK((link.ms.flags & ManipulatorStatus::kFlagBusy) && link.ms.vertical_position_steps < 0,
        "homing: busy, axes running towards home (v=%d)", link.ms.vertical_position_steps);
  sim.cmd("pin C5 1");
  sim.cmd("pin C3 1");
  for (int i = 0; i < 3; ++i) { link.send(c); link.pump(0.05); }
  sim.cmd("pin C5 0");
  sim.cmd("pin C3 0");
  CHECK((link.ms.flags & ManipulatorStatus::kFlagHomed) && !(link.ms.flags & ManipulatorStatus::kFlagBusy) &&
            link.ms.horizontal_position_steps == 0 && link.ms.vertical_position_steps == 0,
        "home switches: homed, positions zeroed, faults=0x%x", link.ms.faults);

  const unsigned hose0 = link.ms.hose_count;
  for (int boll = 0; boll < 2; ++boll) {  // two bolls through the hose, 50 ms each
    sim.cmd("pin C1 0");
    link.send(c);
    link.pump(0.05);
    sim.cmd("pin C1 1");
    link.send(c);
    link.pump(0.05);
  }
  link.send(c);
  link.pump(0.1);
  CHECK(link.ms.hose_count - hose0 == 2u, "hose beam-break on PC1: %u bolls counted, 2 passed",
        static_cast<unsigned>(link.ms.hose_count - hose0));

  const long h0 = sim.value("count A4"), v0 = sim.value("count A6");
  c.sequence = 3;
  c.action = ManipulatorAction::kMove;
  c.horizontal = {1000, 1};
  c.vertical = {2000, 1};
  c.max_speed_mm_s = 1000;
  c.flags = ManipulatorCommand::kFlagVacuum | ManipulatorCommand::kFlagBrush;
  for (int i = 0; i < 30 && (i < 3 || (link.ms.flags & ManipulatorStatus::kFlagBusy)); ++i) {
    link.send(c);
    link.pump(0.05);
  }
  const long hs = sim.value("count A4") - h0, vs = sim.value("count A6") - v0;
  CHECK(link.ms.horizontal_position_steps == 1000 && link.ms.vertical_position_steps == 2000 && hs == 1000 &&
            vs == 2000 && sim.value("get A5") == 1 && sim.value("get A7") == 1,
        "move +1000/+2000: status %d/%d, STEP pulses counted %ld/%ld, DIR high", link.ms.horizontal_position_steps,
        link.ms.vertical_position_steps, hs, vs);
  CHECK((link.ms.flags & ManipulatorStatus::kFlagVacuum) && sim.value("get G1") == 1 && sim.value("get G0") == 1,
        "vacuum relay (PG1) and brush (PG0) on");

  c.sequence = 4;
  c.horizontal = {0, 0};
  c.vertical = {9000, 1};
  for (int i = 0; i < 4; ++i) { link.send(c); link.pump(0.05); }
  link.send(c);  // the last command; its simulated send time is the reference
  const long sim_sent_us = sim.value("time");
  const double last_cmd = link.last_send_s;
  CHECK(link.ms.flags & ManipulatorStatus::kFlagBusy, "long move running (v=%d)", link.ms.vertical_position_steps);
  long trip_uptime_ms = -1, last_step_us = sim_sent_us;
  long prev_count = sim.value("count A6");
  while (nowS() - last_cmd < 0.6) {
    link.pump(0.003);
    if (trip_uptime_ms < 0 && (link.ms.faults & manipulator_fault::kWatchdog)) trip_uptime_ms = link.ms.uptime_ms;
    const long cnt = sim.value("count A6");
    if (cnt != prev_count) last_step_us = sim.value("time");
    prev_count = cnt;
  }
  const long steps_a = sim.value("count A6");
  link.pump(0.3);
  const long steps_b = sim.value("count A6");
  const double last_step_ms = (last_step_us - sim_sent_us) / 1000.0;
  CHECK(last_step_ms > 200 && last_step_ms < 300,
        "silence: last vertical STEP pulse %.0f ms (simulated) after the last command", last_step_ms);
  CHECK(trip_uptime_ms > 0 && trip_uptime_ms * 1000.0 - sim_sent_us < 320000.0 &&
            !(link.ms.flags & ManipulatorStatus::kFlagBusy),
        "silence: WATCHDOG status stamped %.0f ms after the last command, not busy, stopped at v=%d",
        trip_uptime_ms - sim_sent_us / 1000.0, link.ms.vertical_position_steps);
  CHECK(steps_a == steps_b && sim.value("get G1") == 0 && sim.value("get G0") == 0,
        "no STEP pulses after the trip (%ld == %ld), vacuum and brush off", steps_a, steps_b);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s <build_dir>\n", argv[0]);
    return 2;
  }
  signal(SIGPIPE, SIG_IGN);
  driveProof(argv[1]);
  manipulatorProof(argv[1]);
  std::printf("%s: %d failure(s)\n", g_failures == 0 ? "PASS" : "FAIL", g_failures);
  return g_failures == 0 ? 0 : 1;
}
