#pragma once
/// @file access.h
/// Who may command the rover from the status page (ROS-free): the page's parameters, the token
/// check (constant time), and the limiter of wrong tokens per client address.  Times are the
/// caller's clock [s]; nothing here reads a clock or logs.
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cotton_rover/common/params.h"

namespace cotton_rover {
namespace operator_view {

/// config/status_page.yaml (struct of the status_page node).
struct StatusPageParams {
  std::string bind_address = "127.0.0.1";  ///< IPv4 address of the interface to serve on
  int port = 8080;                          ///< TCP port
  /// File holding the command token (first line); "none" or a missing / empty file = read-only.
  std::string token_file = "~/.ros/cotton_rover/status_page_token";
  int min_token_length = 16;        ///< [characters] a shorter token is refused at start
  int max_wrong_tokens = 5;         ///< wrong tokens per client within wrong_token_window ...
  double wrong_token_window = 60.0; ///< [s] ...
  double lockout = 60.0;            ///< [s] ... then every command of that client gets 429 this long
  int max_clients = 64;             ///< client addresses remembered by the limiter
  double refresh_period = 1.0;      ///< [s] the page fetches the status this often
  double stale_after = 3.0;         ///< [s] an input silent this long is shown as a problem
  std::string harvest_ns = "/harvest";  ///< the harvest node's services (pause, resume, stop)
  std::string pose_topic = "/odometry/global";  ///< nav_msgs/Odometry: the measured speed
  std::string gps_topic = "/gps/fix";           ///< sensor_msgs/NavSatFix: the fix shown
  double service_timeout = 2.0;     ///< [s] wait for a harvest service before answering 503
  int max_events = 8;               ///< harvest/events texts shown

  template <class V>
  void visit(V& v) {
    v.text("bind_address", bind_address, {}, "IPv4 address of the interface served on");
    v.integer("port", port, 1, 65535, "", "TCP port");
    v.text("token_file", token_file, {}, "file with the command token ('none' = read-only)");
    v.integer("min_token_length", min_token_length, 8, 4096, "characters", "shortest token accepted");
    v.integer("max_wrong_tokens", max_wrong_tokens, 1, 1000, "", "wrong tokens per window before lockout");
    v.number("wrong_token_window", wrong_token_window, 1.0, 86400.0, "s", "window of wrong tokens");
    v.number("lockout", lockout, 1.0, 86400.0, "s", "commands refused (429) this long");
    v.integer("max_clients", max_clients, 1, 100000, "", "client addresses remembered");
    v.number("refresh_period", refresh_period, 0.2, 60.0, "s", "page refresh period");
    v.number("stale_after", stale_after, 0.5, 600.0, "s", "silent input shown as a problem");
    v.text("harvest_ns", harvest_ns, {}, "namespace of the harvest services");
    v.text("pose_topic", pose_topic, {}, "odometry of the measured speed");
    v.text("gps_topic", gps_topic, {}, "GPS fix shown");
    v.number("service_timeout", service_timeout, 0.1, 30.0, "s", "wait for a harvest service");
    v.integer("max_events", max_events, 0, 100, "", "harvest events shown");
  }
  /// Ranges, plus: bind_address a dotted IPv4 address.
  std::vector<std::string> validate() const;
};

/// True when `text` is a dotted-quad IPv4 address ("10.42.0.1").
bool isIpv4Address(const std::string& text);

/// `presented == expected` in a time that depends only on presented's length (never on where
/// the first difference is, nor on the expected token).
bool constantTimeEquals(const std::string& presented, const std::string& expected);

/// The token read from a token file's text: its first line, surrounding blanks removed.
std::string tokenFromFileText(const std::string& text);

/// The token a request presents: "Authorization: Bearer <token>", else the `token` field of an
/// application/x-www-form-urlencoded body.  Never from the URL (it would land in histories and
/// logs).  nullopt = no token presented.
std::optional<std::string> presentedToken(const std::string& authorization,
                                          const std::string& content_type, const std::string& body);

/// Value of `field` in an x-www-form-urlencoded body (percent and '+' decoded), nullopt = absent.
std::optional<std::string> formField(const std::string& body, const std::string& field);

/// Wrong tokens per client address: more than max_wrong_tokens within wrong_token_window locks
/// the client out for `lockout` (every command refused, even with the right token).
class WrongTokenLimiter {
 public:
  explicit WrongTokenLimiter(const StatusPageParams& params);
  /// Seconds the client stays locked out at `now` (0 = may try).
  double lockedFor(const std::string& client, double now) const;
  /// Record a wrong token of `client` at `now`.
  void recordFailure(const std::string& client, double now);
  /// Forget a client's failures (after a right token).
  void recordSuccess(const std::string& client);
  size_t clients() const { return clients_.size(); }

 private:
  struct Client {
    std::vector<double> failures;  ///< times within the window
    double locked_until = -1.0;
    double last = 0.0;
  };
  void prune(double now);
  StatusPageParams params_;
  std::map<std::string, Client> clients_;
};

}  // namespace operator_view
}  // namespace cotton_rover
