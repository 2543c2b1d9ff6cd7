// Pseudo-terminal pair for the fake hardware, with an optional symlink.
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>

#include "cotton_rover/hardware/serial_port.h"

namespace cotton_rover {
namespace hardware {

bool PtyPair::open(const std::string& link_path) {
  close();
  auto fail = [this](const std::string& what) {
    error_ = what + ": " + std::strerror(errno);
    close();
    return false;
  };
  master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (master_ < 0) return fail("posix_openpt");
  if (::grantpt(master_) != 0) return fail("grantpt");
  if (::unlockpt(master_) != 0) return fail("unlockpt");
  char name[128];
  if (::ptsname_r(master_, name, sizeof(name)) != 0) return fail("ptsname_r");
  slave_path_ = name;
  // Hold the slave open, raw: no echo of early output, no hang-up when a bridge closes it.
  slave_ = ::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (slave_ < 0) return fail(std::string("open ") + name);
  termios t;
  if (::tcgetattr(slave_, &t) != 0) return fail("tcgetattr");
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  ::cfsetispeed(&t, B115200);
  ::cfsetospeed(&t, B115200);
  if (::tcsetattr(slave_, TCSANOW, &t) != 0) return fail("tcsetattr");
  if (!link_path.empty()) {
    struct stat st;
    if (::lstat(link_path.c_str(), &st) == 0) {
      if (!S_ISLNK(st.st_mode)) {
        errno = EEXIST;
        return fail(link_path + " exists and is not a symlink");
      }
      if (::unlink(link_path.c_str()) != 0) return fail("unlink " + link_path);
    }
    if (::symlink(name, link_path.c_str()) != 0) return fail("symlink " + link_path);
    link_path_ = link_path;
  }
  error_.clear();
  return true;
}

void PtyPair::close() {
  if (!link_path_.empty()) {
    char target[256];
    const ssize_t n = ::readlink(link_path_.c_str(), target, sizeof(target) - 1);
    if (n > 0) {
      target[n] = '\0';
      if (slave_path_ == target) ::unlink(link_path_.c_str());
    }
    link_path_.clear();
  }
  if (slave_ >= 0) ::close(slave_);
  if (master_ >= 0) ::close(master_);
  slave_ = master_ = -1;
}

size_t PtyPair::read(std::vector<uint8_t>& out, size_t max) {
  if (master_ < 0) return 0;
  uint8_t buf[512];
  size_t total = 0;
  while (total < max) {
    const ssize_t r = ::read(master_, buf, std::min(sizeof(buf), max - total));
    if (r > 0) {
      out.insert(out.end(), buf, buf + r);
      total += static_cast<size_t>(r);
      continue;
    }
    if (r < 0 && errno == EINTR) continue;
    break;  // EAGAIN (nothing pending) or EIO (no slave open: cannot happen, we hold one)
  }
  return total;
}

size_t PtyPair::write(const uint8_t* data, size_t n) {
  if (master_ < 0) return 0;
  size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(master_, data + done, n - done);
    if (w > 0) {
      done += static_cast<size_t>(w);
      continue;
    }
    if (w < 0 && errno == EINTR) continue;
    break;  // EAGAIN: nobody is reading, the buffer is full
  }
  dropped_ += n - done;
  return done;
}

}  // namespace hardware
}  // namespace cotton_rover
