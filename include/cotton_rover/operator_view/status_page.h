#pragma once
/// @file status_page.h
/// The operator's status page (ROS-free and HTTP-library-free): routes a request to the page,
/// its script, the status JSON or a command, and decides who may command.  The status_page node
/// only moves requests between cpp-httplib and handle(), and commands to the harvest services.
///
/// Routes: GET / (the page), GET /app.js, GET /api/status (statusJson), POST /api/command/NAME
/// with NAME pause | resume | stop.  A command needs the token ("Authorization: Bearer TOKEN" or
/// a form field `token`): 403 when the rover has no token (read-only), 401 for a missing or wrong
/// token, 429 while the client is locked out for wrong tokens, 503 when the harvest service is
/// not there; the command handler is called only after the token matched.
#include <functional>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "cotton_rover/operator_view/access.h"
#include "cotton_rover/operator_view/status.h"

namespace cotton_rover {
namespace operator_view {

/// What the node passes in from the HTTP server.
struct HttpRequest {
  std::string method;         ///< "GET", "POST", ...
  std::string path;           ///< without the query
  std::string client;         ///< remote address (the limiter's key)
  std::string authorization;  ///< the Authorization header ("" = none)
  std::string content_type;
  std::string body;
};

struct HttpResponse {
  int status = 200;
  std::string content_type = "text/plain; charset=utf-8";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
};

enum class Command { kPause, kResume, kStop };
const char* commandName(Command c);  ///< "pause", "resume", "stop" (= the harvest service)

/// The harvest service's answer; reached = false when the service could not be called.
struct CommandResult {
  bool reached = false;
  bool success = false;
  std::string message;
};
using CommandHandler = std::function<CommandResult(Command)>;

class StatusPage {
 public:
  /// `token` empty = read-only (every command 403).  `handler` runs the command.
  StatusPage(const StatusPageParams& params, std::string token, CommandHandler handler);

  /// Answer one request at `now` [s] with the status `status`.  Thread-safe.
  HttpResponse handle(const HttpRequest& request, const RoverStatus& status, double now);

  bool control() const { return !token_.empty(); }

 private:
  HttpResponse command(const HttpRequest& request, const std::string& name, double now);

  StatusPageParams params_;
  std::string token_;
  CommandHandler handler_;
  std::mutex mutex_;  ///< guards limiter_
  WrongTokenLimiter limiter_;
};

/// The page's HTML (the figures are filled by /app.js); `refresh_period` [s] goes in its
/// data-refresh-ms, `control` shows or disables the buttons.
std::string pageHtml(double refresh_period, bool control);

/// The page's script: fetches /api/status every data-refresh-ms, sends the commands.
const std::string& pageScript();

}  // namespace operator_view
}  // namespace cotton_rover
