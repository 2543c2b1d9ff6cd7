#pragma once
/// @file serial_port.h
/// POSIX serial I/O for the bridges and the fake hardware (no ROS): a raw, non-blocking tty
/// (SerialPort), a pseudo-terminal pair with an optional stable symlink (PtyPair), and
/// SerialLinkRunner, which ties a SerialPort to a Link (reconnect with back-off, read, write).

#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace cotton_rover {
namespace hardware {

class Link;

/// termios speed constant for @p baud (e.g. 115200 -> B115200), or 0 if unsupported.
unsigned int baudToSpeed(int baud);

/// A tty or pty slave opened raw: cfmakeraw, 8N1, no flow control, CLOCAL | CREAD, VMIN = 0,
/// VTIME = 0, O_NONBLOCK, applied with TCSANOW; pending input and output are flushed on open.
class SerialPort {
 public:
  SerialPort() = default;
  ~SerialPort() { close(); }
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  /// Open @p path (a device or a symlink to one) at @p baud.  @return false (see lastError())
  /// if it does not exist, is not a tty, or the baud rate is unsupported.
  bool open(const std::string& path, int baud);
  void close();
  bool isOpen() const { return fd_ >= 0; }

  /// Read what is available now, appending up to @p max bytes to @p out.
  /// @return bytes read (0 = nothing pending), or -1 when the port is gone (EIO on a pty whose
  /// master closed, hang-up, ENXIO/ENODEV on an unplugged USB device); the port is then closed.
  ssize_t read(std::vector<uint8_t>& out, size_t max = 4096);
  /// Write all @p n bytes, waiting up to @p timeout_ms in total while the kernel buffer is full.
  /// @return false when the port is gone (closed) or the timeout passed (bytes dropped, port
  /// kept open).
  bool writeAll(const uint8_t* data, size_t n, int timeout_ms = 50);
  bool writeAll(const std::vector<uint8_t>& data, int timeout_ms = 50) {
    return writeAll(data.data(), data.size(), timeout_ms);
  }
  /// Wait up to @p timeout_ms for input (poll).  @return true if readable or hung up.
  bool waitReadable(int timeout_ms) const;
  /// False when the path no longer names the device that was opened (removed or repointed
  /// symlink, device gone).  Cheap (stat + fstat).
  bool pathValid() const;

  int fd() const { return fd_; }
  const std::string& path() const { return path_; }
  const std::string& lastError() const { return error_; }

 private:
  bool fail(const std::string& what);

  int fd_ = -1;
  std::string path_;
  std::string error_;
  dev_t rdev_ = 0;
};

/// A pseudo-terminal pair for the fake hardware: the emulator reads and writes the master, the
/// bridge opens slavePath() (or the symlink) as if it were /dev/ttyACM0.  The slave is set raw
/// and kept open by the pair, so the master never sees a hang-up when a bridge closes and
/// reopens the port, and early output is never echoed back.  Master writes never block: bytes
/// that do not fit (nobody reading) are dropped, as a UART would.
class PtyPair {
 public:
  PtyPair() = default;
  ~PtyPair() { close(); }
  PtyPair(const PtyPair&) = delete;
  PtyPair& operator=(const PtyPair&) = delete;

  /// posix_openpt / grantpt / unlockpt; optionally a symlink @p link_path -> slave (an existing
  /// symlink there is replaced; any other file makes open() fail).
  bool open(const std::string& link_path = "");
  /// Close both ends and remove the symlink (only if it still points to our slave).
  void close();
  bool isOpen() const { return master_ >= 0; }

  int masterFd() const { return master_; }
  const std::string& slavePath() const { return slave_path_; }
  const std::string& linkPath() const { return link_path_; }
  /// The path a bridge should open: the symlink if any, else the slave.
  const std::string& portPath() const { return link_path_.empty() ? slave_path_ : link_path_; }

  /// Non-blocking read from the master (bytes the bridge wrote).  @return bytes read.
  size_t read(std::vector<uint8_t>& out, size_t max = 4096);
  /// Non-blocking write to the master.  @return bytes accepted (the rest is dropped).
  size_t write(const uint8_t* data, size_t n);
  size_t write(const std::vector<uint8_t>& data) { return write(data.data(), data.size()); }
  /// Bytes dropped by write() so far.
  uint64_t dropped() const { return dropped_; }
  const std::string& lastError() const { return error_; }

 private:
  int master_ = -1;
  int slave_ = -1;
  std::string slave_path_;
  std::string link_path_;
  std::string error_;
  uint64_t dropped_ = 0;
};

/// Drives one Link over one SerialPort: opens the port when the back-off allows, feeds received
/// bytes, writes the queued output, and reports the port vanishing to the Link.  Call poll()
/// every bridge cycle, after the Link's owner has run its update() (DriveLink / ManipulatorLink).
class SerialLinkRunner {
 public:
  SerialLinkRunner(Link& link, std::string path, int baud)
      : link_(link), path_(std::move(path)), baud_(baud) {}

  /// Read into the Link (before the owner's update()).
  void pollInput(double now);
  /// Write the Link's queued output (after the owner's update()).
  void flushOutput(double now);
  /// Open/reconnect when due; returns true if the port is open afterwards.
  bool maintain(double now);

  SerialPort& port() { return port_; }
  const std::string& path() const { return path_; }
  /// Last open/read/write error ("" if none).
  const std::string& lastError() const { return error_; }

 private:
  void lost(double now, const std::string& why);

  Link& link_;
  std::string path_;
  int baud_;
  SerialPort port_;
  std::vector<uint8_t> buf_;
  std::string error_;
};

}  // namespace hardware
}  // namespace cotton_rover
