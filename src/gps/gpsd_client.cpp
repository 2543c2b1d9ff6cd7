// Non-blocking TCP client of gpsd's JSON protocol (gpsd_client.h).
#include "cotton_rover/gps/gpsd_client.h"

#include <errno.h>
#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>

namespace cotton_rover {
namespace gps {

namespace {
constexpr size_t kMaxLine = 64 * 1024;  // gpsd's longest report is a few kB; more is garbage

std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) out += c;
  }
  return out + "\"";
}
}  // namespace

GpsdClient::GpsdClient(std::string host, int port, std::string device, int baud)
    : host_(std::move(host)), port_(port), device_(std::move(device)), baud_(baud) {}

GpsdClient::~GpsdClient() { close(); }

void GpsdClient::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  buffer_.clear();
}

std::string GpsdClient::watchRequest() const {
  std::string w = "?WATCH={\"enable\":true,\"json\":true";
  if (!device_.empty()) w += ",\"device\":" + jsonString(device_);
  w += "};\n";
  if (!device_.empty() && baud_ > 0)
    w += "?DEVICE={\"path\":" + jsonString(device_) + ",\"bps\":" + std::to_string(baud_) + "};\n";
  return w;
}

bool GpsdClient::connect(double timeout, std::string* error) {
  close();
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const int rc = getaddrinfo(host_.c_str(), std::to_string(port_).c_str(), &hints, &res);
  if (rc != 0) {
    if (error) *error = "cannot resolve " + host_ + ": " + gai_strerror(rc);
    return false;
  }
  std::string last = "no address";
  for (addrinfo* a = res; a && fd_ < 0; a = a->ai_next) {
    const int fd = socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) {
      last = std::strerror(errno);
      continue;
    }
    int r = ::connect(fd, a->ai_addr, a->ai_addrlen);
    if (r < 0 && errno == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      r = ::poll(&p, 1, static_cast<int>(timeout * 1000.0));
      int so = 0;
      socklen_t len = sizeof so;
      if (r == 1 && getsockopt(fd, SOL_SOCKET, SO_ERROR, &so, &len) == 0 && so == 0)
        r = 0;
      else {
        errno = r == 0 ? ETIMEDOUT : (so ? so : errno);
        r = -1;
      }
    }
    if (r == 0)
      fd_ = fd;
    else {
      last = std::strerror(errno);
      ::close(fd);
    }
  }
  freeaddrinfo(res);
  if (fd_ < 0) {
    if (error) *error = host_ + ":" + std::to_string(port_) + ": " + last;
    return false;
  }
  const std::string w = watchRequest();
  if (::send(fd_, w.data(), w.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(w.size())) {
    if (error) *error = std::string("cannot send the watch request: ") + std::strerror(errno);
    close();
    return false;
  }
  return true;
}

bool GpsdClient::poll(std::vector<std::string>& lines, std::string* error) {
  if (fd_ < 0) {
    if (error) *error = "not connected";
    return false;
  }
  char chunk[4096];
  while (true) {
    const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
    if (n > 0) {
      buffer_.append(chunk, static_cast<size_t>(n));
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
    if (n < 0 && errno == EINTR) continue;
    if (error) *error = n == 0 ? "gpsd closed the connection" : std::string(std::strerror(errno));
    close();
    return false;
  }
  size_t start = 0;
  for (size_t nl; (nl = buffer_.find('\n', start)) != std::string::npos; start = nl + 1) {
    std::string line = buffer_.substr(start, nl - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) lines.push_back(std::move(line));
  }
  buffer_.erase(0, start);
  if (buffer_.size() > kMaxLine) {
    lines.push_back(buffer_.substr(0, 80));  // reported as garbage by the converter
    buffer_.clear();
  }
  return true;
}

}  // namespace gps
}  // namespace cotton_rover
