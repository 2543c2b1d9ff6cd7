#pragma once
/// @file gpsd_client.h
/// A non-blocking client of gpsd's JSON socket (TCP, default port 2947): connects, asks for
/// JSON reports (?WATCH), optionally sets the receiver's baud rate (?DEVICE), and hands out
/// complete lines.  ROS-free; the caller retries connect() after a failure.
#include <string>
#include <vector>

namespace cotton_rover {
namespace gps {

class GpsdClient {
 public:
  /// `device` "" = watch every device; `baud` 0 = leave the rate alone.
  GpsdClient(std::string host, int port, std::string device = {}, int baud = 0);
  ~GpsdClient();
  GpsdClient(const GpsdClient&) = delete;
  GpsdClient& operator=(const GpsdClient&) = delete;

  /// Connect (at most `timeout` seconds) and send the watch request; false with `error` set.
  bool connect(double timeout, std::string* error);
  bool connected() const { return fd_ >= 0; }
  /// Append every complete line received so far to `lines` (never blocks).  Returns false when
  /// the connection was lost (then connected() is false and `error` says why).
  bool poll(std::vector<std::string>& lines, std::string* error);
  void close();

  /// The request sent after connecting (?WATCH, and ?DEVICE when a baud rate is set).
  std::string watchRequest() const;

 private:
  std::string host_;
  int port_;
  std::string device_;
  int baud_;
  int fd_ = -1;
  std::string buffer_;
};

}  // namespace gps
}  // namespace cotton_rover
