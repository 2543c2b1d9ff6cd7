// Raw non-blocking tty I/O and the Link runner (reconnect with back-off).
#include "cotton_rover/hardware/serial_port.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>

#include "cotton_rover/hardware/link.h"

namespace cotton_rover {
namespace hardware {

unsigned int baudToSpeed(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    default: return 0;
  }
}

bool SerialPort::fail(const std::string& what) {
  error_ = what + ": " + std::strerror(errno);
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  return false;
}

bool SerialPort::open(const std::string& path, int baud) {
  close();
  path_ = path;
  const speed_t speed = baudToSpeed(baud);
  if (speed == 0) {
    error_ = "unsupported baud rate " + std::to_string(baud);
    return false;
  }
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) return fail("open " + path);
  if (!::isatty(fd_)) {
    errno = ENOTTY;
    return fail(path);
  }
  termios t;
  if (::tcgetattr(fd_, &t) != 0) return fail("tcgetattr " + path);
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS | CSIZE);
  t.c_cflag |= CS8;
  t.c_iflag &= ~(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (::cfsetispeed(&t, speed) != 0 || ::cfsetospeed(&t, speed) != 0) return fail("cfsetspeed");
  if (::tcsetattr(fd_, TCSANOW, &t) != 0) return fail("tcsetattr " + path);
  ::tcflush(fd_, TCIOFLUSH);  // stale bytes from before we opened
  struct stat st;
  if (::fstat(fd_, &st) != 0) return fail("fstat " + path);
  rdev_ = st.st_rdev;
  error_.clear();
  return true;
}

void SerialPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

ssize_t SerialPort::read(std::vector<uint8_t>& out, size_t max) {
  if (fd_ < 0) return -1;
  uint8_t buf[512];
  size_t total = 0;
  while (total < max) {
    const size_t want = std::min(sizeof(buf), max - total);
    const ssize_t r = ::read(fd_, buf, want);
    if (r > 0) {
      out.insert(out.end(), buf, buf + r);
      total += static_cast<size_t>(r);
      continue;
    }
    if (r < 0 && errno == EINTR) continue;
    if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
    if (r == 0) {
      // Nothing pending (VMIN = 0) or end of file: only a hang-up tells them apart.
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 0) > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0) {
        errno = EIO;
      } else {
        break;
      }
    }
    // EIO (pty master closed, hang-up), ENXIO / ENODEV (USB device unplugged), EBADF ...
    error_ = std::string("read ") + path_ + ": " + std::strerror(errno);
    close();
    return total > 0 ? static_cast<ssize_t>(total) : -1;
  }
  return static_cast<ssize_t>(total);
}

bool SerialPort::writeAll(const uint8_t* data, size_t n, int timeout_ms) {
  if (fd_ < 0) return false;
  size_t done = 0;
  int waited = 0;
  while (done < n) {
    const ssize_t w = ::write(fd_, data + done, n - done);
    if (w > 0) {
      done += static_cast<size_t>(w);
      continue;
    }
    if (w < 0 && errno == EINTR) continue;
    if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (waited >= timeout_ms) {
        error_ = "write " + path_ + ": output buffer full, bytes dropped";
        return false;
      }
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 5);
      waited += 5;
      if ((p.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0) {
        errno = EIO;
      } else {
        continue;
      }
    }
    error_ = std::string("write ") + path_ + ": " + std::strerror(errno);
    close();
    return false;
  }
  return true;
}

bool SerialPort::waitReadable(int timeout_ms) const {
  if (fd_ < 0) return false;
  pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) > 0 && p.revents != 0;
}

bool SerialPort::pathValid() const {
  if (fd_ < 0) return false;
  struct stat by_path, by_fd;
  if (::stat(path_.c_str(), &by_path) != 0) return false;
  if (::fstat(fd_, &by_fd) != 0) return false;
  return by_path.st_rdev == rdev_ && by_fd.st_rdev == rdev_;
}

// ---------------------------------------------------------------- SerialLinkRunner

void SerialLinkRunner::lost(double now, const std::string& why) {
  error_ = why;
  port_.close();
  link_.portClosed(now);
}

bool SerialLinkRunner::maintain(double now) {
  if (port_.isOpen()) {
    if (!port_.pathValid()) lost(now, path_ + " vanished");
    return port_.isOpen();
  }
  if (!link_.reconnectDue(now)) return false;
  if (port_.open(path_, baud_)) {
    error_.clear();
    link_.portOpened(now);
    return true;
  }
  error_ = port_.lastError();
  link_.openFailed(now);
  return false;
}

void SerialLinkRunner::pollInput(double now) {
  maintain(now);
  if (!port_.isOpen()) return;
  buf_.clear();
  const ssize_t r = port_.read(buf_);
  if (!buf_.empty()) link_.receive(buf_.data(), buf_.size(), now);
  if (r < 0 || !port_.isOpen()) lost(now, port_.lastError());
}

void SerialLinkRunner::flushOutput(double now) {
  std::vector<uint8_t> out = link_.takeOutput();
  if (out.empty() || !port_.isOpen()) return;
  if (!port_.writeAll(out, 20) && !port_.isOpen()) lost(now, port_.lastError());
}

}  // namespace hardware
}  // namespace cotton_rover
