// Routing and access control of the operator's status page (see status_page.h).
#include "cotton_rover/operator_view/status_page.h"

#include <cmath>

namespace cotton_rover {
namespace operator_view {

namespace {

HttpResponse text(int status, const std::string& body) {
  HttpResponse r;
  r.status = status;
  r.body = body + "\n";
  return r;
}

bool parseCommand(const std::string& name, Command& out) {
  for (const Command c : {Command::kPause, Command::kResume, Command::kStop}) {
    if (name == commandName(c)) {
      out = c;
      return true;
    }
  }
  return false;
}

}  // namespace

const char* commandName(Command c) {
  switch (c) {
    case Command::kPause: return "pause";
    case Command::kResume: return "resume";
    case Command::kStop: return "stop";
  }
  return "?";
}

StatusPage::StatusPage(const StatusPageParams& params, std::string token, CommandHandler handler)
    : params_(params), token_(std::move(token)), handler_(std::move(handler)), limiter_(params) {}

HttpResponse StatusPage::handle(const HttpRequest& request, const RoverStatus& status, double now) {
  HttpResponse r;
  const std::string command_prefix = "/api/command/";
  if (request.path.compare(0, command_prefix.size(), command_prefix) == 0) {
    if (request.method != "POST") {
      r = text(405, "commands are POST only");
      r.headers.emplace_back("Allow", "POST");
    } else {
      r = command(request, request.path.substr(command_prefix.size()), now);
    }
  } else if (request.method != "GET" && request.method != "HEAD") {
    r = text(405, "read-only resource");
    r.headers.emplace_back("Allow", "GET");
  } else if (request.path == "/" || request.path == "/index.html") {
    r.content_type = "text/html; charset=utf-8";
    r.body = pageHtml(params_.refresh_period, control());
  } else if (request.path == "/app.js") {
    r.content_type = "application/javascript; charset=utf-8";
    r.body = pageScript();
  } else if (request.path == "/api/status") {
    r.content_type = "application/json";
    r.body = statusJson(status, now, params_.stale_after, control());
  } else {
    r = text(404, "not found");
  }
  r.headers.emplace_back("Cache-Control", "no-store");
  r.headers.emplace_back("X-Content-Type-Options", "nosniff");
  r.headers.emplace_back("Content-Security-Policy",
                         "default-src 'self'; style-src 'self' 'unsafe-inline'; frame-ancestors 'none'");
  return r;
}

HttpResponse StatusPage::command(const HttpRequest& request, const std::string& name, double now) {
  Command cmd;
  if (!parseCommand(name, cmd)) return text(404, "unknown command '" + name + "' (pause, resume, stop)");
  if (!control()) return text(403, "read-only: the rover has no command token configured");
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const double locked = limiter_.lockedFor(request.client, now);
    if (locked > 0.0) {
      HttpResponse r = text(429, "too many wrong tokens: try again in " +
                                     std::to_string(static_cast<int>(std::ceil(locked))) + " s");
      r.headers.emplace_back("Retry-After", std::to_string(static_cast<int>(std::ceil(locked))));
      return r;
    }
    const auto token = presentedToken(request.authorization, request.content_type, request.body);
    if (!token || !constantTimeEquals(*token, token_)) {
      limiter_.recordFailure(request.client, now);
      const double now_locked = limiter_.lockedFor(request.client, now);
      if (now_locked > 0.0) {
        HttpResponse r = text(429, "too many wrong tokens: locked out for " +
                                       std::to_string(static_cast<int>(std::ceil(now_locked))) + " s");
        r.headers.emplace_back("Retry-After", std::to_string(static_cast<int>(std::ceil(now_locked))));
        return r;
      }
      HttpResponse r = text(401, token ? "wrong token" : "a command needs the token");
      r.headers.emplace_back("WWW-Authenticate", "Bearer realm=\"cotton_rover\"");
      return r;
    }
    limiter_.recordSuccess(request.client);
  }
  const CommandResult result = handler_ ? handler_(cmd) : CommandResult{};
  if (!result.reached)
    return text(503, std::string(commandName(cmd)) + ": harvest service not reachable" +
                         (result.message.empty() ? "" : ": " + result.message));
  return text(result.success ? 200 : 409, std::string(commandName(cmd)) + ": " + result.message);
}

}  // namespace operator_view
}  // namespace cotton_rover
