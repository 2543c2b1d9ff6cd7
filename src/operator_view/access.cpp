// Token check and wrong-token limiter of the status page (see access.h).
#include "cotton_rover/operator_view/access.h"

#include <algorithm>
#include <cctype>

namespace cotton_rover {
namespace operator_view {

std::vector<std::string> StatusPageParams::validate() const {
  std::vector<std::string> errors = common::validateParams(*this);
  if (!isIpv4Address(bind_address))
    errors.push_back("bind_address = '" + bind_address +
                     "' is not an IPv4 address (e.g. 127.0.0.1, or the rover's Wi-Fi address)");
  if (harvest_ns.empty() || harvest_ns[0] != '/')
    errors.push_back("harvest_ns = '" + harvest_ns + "' is not a global namespace (/harvest)");
  return errors;
}

bool isIpv4Address(const std::string& text) {
  int parts = 0;
  size_t i = 0;
  while (i <= text.size()) {
    size_t digits = 0;
    int value = 0;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])) && digits < 4) {
      value = value * 10 + (text[i] - '0');
      ++i;
      ++digits;
    }
    if (digits == 0 || digits > 3 || value > 255) return false;
    ++parts;
    if (i == text.size()) break;
    if (text[i] != '.' || parts == 4) return false;
    ++i;
  }
  return parts == 4;
}

bool constantTimeEquals(const std::string& presented, const std::string& expected) {
  if (expected.empty()) return false;  // no token configured: nothing matches
  unsigned char diff = presented.size() == expected.size() ? 0 : 1;
  // Every presented character is compared (against expected cyclically): the time depends on
  // the presented length only.
  for (size_t i = 0; i < presented.size(); ++i)
    diff |= static_cast<unsigned char>(presented[i] ^ expected[i % expected.size()]);
  volatile unsigned char result = diff;  // keep the loop from being short-circuited
  return result == 0 && !presented.empty();
}

std::string tokenFromFileText(const std::string& text) {
  const std::string line = text.substr(0, text.find('\n'));
  const auto first = line.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  const auto last = line.find_last_not_of(" \t\r");
  return line.substr(first, last - first + 1);
}

std::optional<std::string> formField(const std::string& body, const std::string& field) {
  size_t start = 0;
  while (start <= body.size()) {
    size_t end = body.find('&', start);
    if (end == std::string::npos) end = body.size();
    const std::string pair = body.substr(start, end - start);
    const size_t eq = pair.find('=');
    if (pair.substr(0, eq) == field) {
      const std::string raw = eq == std::string::npos ? "" : pair.substr(eq + 1);
      std::string out;
      for (size_t i = 0; i < raw.size(); ++i) {
        if (raw[i] == '+') {
          out += ' ';
        } else if (raw[i] == '%' && i + 2 < raw.size() && std::isxdigit(static_cast<unsigned char>(raw[i + 1])) &&
                   std::isxdigit(static_cast<unsigned char>(raw[i + 2]))) {
          out += static_cast<char>(std::stoi(raw.substr(i + 1, 2), nullptr, 16));
          i += 2;
        } else {
          out += raw[i];
        }
      }
      return out;
    }
    start = end + 1;
  }
  return std::nullopt;
}

std::optional<std::string> presentedToken(const std::string& authorization,
                                          const std::string& content_type, const std::string& body) {
  const std::string bearer = "Bearer ";
  if (authorization.size() > bearer.size() && authorization.compare(0, bearer.size(), bearer) == 0)
    return tokenFromFileText(authorization.substr(bearer.size()));
  if (content_type.compare(0, 33, "application/x-www-form-urlencoded") == 0) return formField(body, "token");
  return std::nullopt;
}

WrongTokenLimiter::WrongTokenLimiter(const StatusPageParams& params) : params_(params) {}

double WrongTokenLimiter::lockedFor(const std::string& client, double now) const {
  const auto it = clients_.find(client);
  if (it == clients_.end()) return 0.0;
  return std::max(0.0, it->second.locked_until - now);
}

void WrongTokenLimiter::recordFailure(const std::string& client, double now) {
  prune(now);
  if (!clients_.count(client) && clients_.size() >= static_cast<size_t>(params_.max_clients)) {
    // Full: forget the client heard from least recently (never a locked-out one first).
    auto victim = clients_.begin();
    for (auto it = clients_.begin(); it != clients_.end(); ++it) {
      const bool it_locked = it->second.locked_until > now, v_locked = victim->second.locked_until > now;
      if ((it_locked < v_locked) || (it_locked == v_locked && it->second.last < victim->second.last))
        victim = it;
    }
    clients_.erase(victim);
  }
  Client& c = clients_[client];
  c.last = now;
  c.failures.push_back(now);
  if (static_cast<int>(c.failures.size()) > params_.max_wrong_tokens) {
    c.locked_until = now + params_.lockout;
    c.failures.clear();
  }
}

void WrongTokenLimiter::recordSuccess(const std::string& client) { clients_.erase(client); }

void WrongTokenLimiter::prune(double now) {
  for (auto it = clients_.begin(); it != clients_.end();) {
    auto& f = it->second.failures;
    f.erase(std::remove_if(f.begin(), f.end(), [&](double t) { return now - t > params_.wrong_token_window; }),
            f.end());
    if (f.empty() && it->second.locked_until <= now)
      it = clients_.erase(it);
    else
      ++it;
  }
}

}  // namespace operator_view
}  // namespace cotton_rover
