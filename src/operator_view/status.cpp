// The status page's model and its JSON (see status.h).
#include "cotton_rover/operator_view/status.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace cotton_rover {
namespace operator_view {

namespace {

std::string number(double v, int decimals) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

/// Age of an arrival at `now` [s]; NaN when it never arrived.
double age(double received, double now) { return std::isfinite(received) ? now - received : kNaN; }

bool stale(double received, double now, double stale_after) {
  return !std::isfinite(received) || now - received > stale_after;
}

}  // namespace

std::string gpsStatusName(int status) {
  switch (status) {
    case -1: return "no fix";
    case 0: return "single";
    case 1: return "float/DGPS";
    case 2: return "RTK fixed";
  }
  return "unknown " + std::to_string(status);
}

void updateDiagnostic(std::vector<Problem>& list, const std::string& source, int level,
                      const std::string& text, size_t max_entries) {
  for (auto it = list.begin(); it != list.end(); ++it) {
    if (it->source != source) continue;
    list.erase(it);
    break;
  }
  if (level <= 0) return;  // OK (0) clears it
  list.push_back({source, level == 1 ? "WARN" : "ERROR", text});
  while (list.size() > max_entries) list.erase(list.begin());
}

void addEvent(std::deque<std::string>& events, const std::string& text, size_t max_events) {
  events.push_back(text);
  while (events.size() > max_events) events.pop_front();
}

bool listedEvent(int type) { return type >= 2; }

std::string eventLine(const std::string& type_name, const std::string& text) {
  if (text.compare(0, type_name.size(), type_name) == 0) return text;
  return type_name + ": " + text;
}

std::vector<Problem> currentProblems(const RoverStatus& s, double now, double stale_after) {
  std::vector<Problem> out;
  if (s.harvest.estop) out.push_back({"harvest", "ERROR", "e-stop engaged"});
  if (!s.harvest.fault.empty()) out.push_back({"harvest", "ERROR", s.harvest.fault});
  if (s.navigation.state == "FAULT")
    out.push_back({"navigation", "ERROR", s.navigation.message.empty() ? "fault" : s.navigation.message});
  if (s.preflight_ok == 0)
    out.push_back({"preflight", "ERROR", s.preflight_summary.empty() ? "not passed" : s.preflight_summary});
  out.insert(out.end(), s.diagnostics.begin(), s.diagnostics.end());
  const struct {
    const char* name;
    double received;
  } inputs[] = {{"harvest/state", s.harvest_received},
                {"navigation/status", s.navigation.received},
                {"gps/fix", s.gps.received},
                {"pose", s.speed_received}};
  for (const auto& in : inputs) {
    if (!stale(in.received, now, stale_after)) continue;
    std::ostringstream t;
    if (std::isfinite(in.received))
      t << "silent for " << number(now - in.received, 0) << " s";
    else
      t << "nothing received";
    out.push_back({in.name, "WARN", t.str()});
  }
  return out;
}

std::string jsonString(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (u < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", u);
          out += buf;
        } else if (c == '<') {
          out += "\\u003c";  // never "</script>" even if the JSON is ever inlined
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string statusJson(const RoverStatus& s, double now, double stale_after, bool control) {
  const auto& h = s.harvest;
  const auto& n = s.navigation;
  const auto& g = s.gps;
  std::ostringstream j;
  const auto flag = [](bool b) { return b ? "true" : "false"; };
  j << "{\"control\":" << flag(control);
  j << ",\"harvest\":{\"age\":" << number(age(s.harvest_received, now), 1)
    << ",\"state\":" << jsonString(h.state) << ",\"reason\":" << jsonString(h.last_transition_reason)
    << ",\"running\":" << flag(h.running) << ",\"paused\":" << flag(h.paused)
    << ",\"estop\":" << flag(h.estop) << ",\"fault\":" << jsonString(h.fault)
    << ",\"detected\":" << h.bolls_detected << ",\"attempted\":" << h.bolls_attempted
    << ",\"picked\":" << h.bolls_picked << ",\"failed\":" << h.bolls_failed
    << ",\"dropped\":" << h.bolls_dropped << ",\"uncertain\":" << h.bolls_uncertain
    << ",\"distance\":" << number(h.distance_travelled, 1)
    << ",\"elapsed\":" << number(h.elapsed, 0) << "}";
  j << ",\"navigation\":{\"age\":" << number(age(n.received, now), 1)
    << ",\"state\":" << jsonString(n.state) << ",\"progress\":" << number(n.progress, 1)
    << ",\"path_length\":" << number(n.path_length, 1)
    << ",\"cross_track\":" << number(n.cross_track, 3)
    << ",\"speed_command\":" << number(n.speed_command, 2)
    << ",\"message\":" << jsonString(n.message) << "}";
  j << ",\"speed\":" << number(stale(s.speed_received, now, stale_after) ? kNaN : s.speed, 2);
  j << ",\"gps\":{\"age\":" << number(age(g.received, now), 1) << ",\"status\":" << g.status
    << ",\"fix\":" << jsonString(stale(g.received, now, stale_after) ? "no data" : gpsStatusName(g.status))
    << ",\"latitude\":" << number(g.latitude, 7) << ",\"longitude\":" << number(g.longitude, 7)
    << ",\"sigma_h\":" << number(g.sigma_h, 3) << "}";
  j << ",\"preflight\":{\"ok\":" << (s.preflight_ok < 0 ? "null" : flag(s.preflight_ok == 1))
    << ",\"summary\":" << jsonString(s.preflight_summary) << "}";
  j << ",\"problems\":[";
  const auto problems = currentProblems(s, now, stale_after);
  for (size_t i = 0; i < problems.size(); ++i)
    j << (i ? "," : "") << "{\"source\":" << jsonString(problems[i].source)
      << ",\"level\":" << jsonString(problems[i].level) << ",\"text\":" << jsonString(problems[i].text)
      << "}";
  j << "],\"events\":[";
  for (size_t i = 0; i < s.events.size(); ++i) j << (i ? "," : "") << jsonString(s.events[i]);
  j << "]}";
  return j.str();
}

}  // namespace operator_view
}  // namespace cotton_rover
