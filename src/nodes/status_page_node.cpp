// status_page: the operator's status page, served by the rover over plain HTTP (cpp-httplib) on
// the interface of ~bind_address, for a phone or laptop on the rover's own network
// (docs/operator.md).  Core: cotton_rover::operator_view::StatusPage (ROS-free); this node fills
// its status model from the topics, moves requests between httplib and the core, and calls the
// harvest services for the page's commands.
//
// Subscribes: harvest/state, harvest/events, navigation/status, ~gps_topic (NavSatFix),
//   ~pose_topic (Odometry: the measured speed), /diagnostics, preflight/ok, preflight/report.
// Calls: <harvest_ns>/pause, /resume, /stop (std_srvs/Trigger) on an authorised POST.
// Parameters: config/status_page.yaml (struct cotton_rover::operator_view::StatusPageParams).
// The token (first line of ~token_file) is never logged; no token = read-only page.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/NavSatFix.h>
#include <std_msgs/Bool.h>
#include <std_srvs/Trigger.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "cotton_rover/control/navigator.h"
#include "cotton_rover/operator_view/status_page.h"
#include "ros_params.h"
#include "task_conversions.h"
// Last: httplib.h pulls in <resolv.h>, whose `_res` macro breaks Eigen headers included after it.
#include <httplib.h>

namespace ov = cotton_rover::operator_view;

namespace {

static_assert(cotton_rover::HarvestEvent::TRANSITION == 0 && cotton_rover::HarvestEvent::BOLL_DETECTED == 1 &&
                  cotton_rover::HarvestEvent::PICK_STARTED == 2,
              "operator_view::listedEvent follows HarvestEvent.msg's numbering");

double wallNow() { return ros::WallTime::now().toSec(); }

std::string expandHome(const std::string& path) {
  if (path.empty() || path[0] != '~') return path;
  const char* home = std::getenv("HOME");
  return std::string(home ? home : "") + path.substr(1);
}

/// The token of `file` ("" = read-only: "none", missing or empty file).  Warns when others may
/// read the file; never prints the token.
std::string readToken(const std::string& file) {
  if (file == "none") return "";
  const std::string path = expandHome(file);
  std::ifstream in(path);
  if (!in) return "";
  std::stringstream text;
  text << in.rdbuf();
  struct stat st {};
  if (stat(path.c_str(), &st) == 0 && (st.st_mode & 077))
    ROS_WARN("status_page: %s is readable by other users: chmod 600 it", path.c_str());
  return ov::tokenFromFileText(text.str());
}

/// The model, filled by the subscriptions (ROS thread), read by the HTTP threads.
class StatusModel {
 public:
  explicit StatusModel(const ov::StatusPageParams& p) : max_events_(static_cast<size_t>(p.max_events)) {}
  template <class F>
  void update(F&& f) {
    std::lock_guard<std::mutex> lock(mutex_);
    f(status_);
  }
  ov::RoverStatus snapshot() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return status_;
  }
  size_t maxEvents() const { return max_events_; }

 private:
  mutable std::mutex mutex_;
  ov::RoverStatus status_;
  size_t max_events_;
};

void subscribe(ros::NodeHandle& nh, const ov::StatusPageParams& p, StatusModel& model,
               std::vector<ros::Subscriber>& subs) {
  subs.push_back(nh.subscribe<cotton_rover::HarvestState>(
      "harvest/state", 5, [&model](const cotton_rover::HarvestState::ConstPtr& m) {
        model.update([&](ov::RoverStatus& s) {
          s.harvest = cotton_rover::nodes::fromMsg(*m);
          s.harvest_received = wallNow();
        });
      }));
  subs.push_back(nh.subscribe<cotton_rover::HarvestEvent>(
      "harvest/events", 50, [&model](const cotton_rover::HarvestEvent::ConstPtr& m) {
        if (!ov::listedEvent(m->type)) return;
        model.update([&](ov::RoverStatus& s) {
          ov::addEvent(s.events, ov::eventLine(m->type_name, m->text), model.maxEvents());
        });
      }));
  subs.push_back(nh.subscribe<cotton_rover::NavigationStatus>(
      "navigation/status", 5, [&model](const cotton_rover::NavigationStatus::ConstPtr& m) {
        model.update([&](ov::RoverStatus& s) {
          auto& n = s.navigation;
          n.received = wallNow();
          n.state = m->state <= cotton_rover::NavigationStatus::FAULT
                        ? cotton_rover::control::navStateName(static_cast<cotton_rover::control::NavState>(m->state))
                        : "unknown " + std::to_string(m->state);
          n.progress = m->progress;
          n.path_length = m->path_length;
          n.cross_track = m->cross_track_error;
          n.speed_command = m->speed_command;
          n.message = m->message;
        });
      }));
  subs.push_back(nh.subscribe<sensor_msgs::NavSatFix>(
      p.gps_topic, 5, [&model](const sensor_msgs::NavSatFix::ConstPtr& m) {
        model.update([&](ov::RoverStatus& s) {
          auto& g = s.gps;
          g.received = wallNow();
          g.status = m->status.status;
          g.latitude = m->latitude;
          g.longitude = m->longitude;
          const double var = 0.5 * (m->position_covariance[0] + m->position_covariance[4]);
          g.sigma_h = m->position_covariance_type != sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN && var >= 0.0
                          ? std::sqrt(var)
                          : ov::kNaN;
        });
      }));
  subs.push_back(nh.subscribe<nav_msgs::Odometry>(
      p.pose_topic, 5, [&model](const nav_msgs::Odometry::ConstPtr& m) {
        const auto& v = m->twist.twist.linear;
        const double speed = std::hypot(v.x, v.y);
        if (!std::isfinite(speed)) return;
        model.update([&](ov::RoverStatus& s) {
          s.speed = speed;
          s.speed_received = wallNow();
        });
      }));
  subs.push_back(nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 20, [&model](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
        model.update([&](ov::RoverStatus& s) {
          for (const auto& d : m->status) ov::updateDiagnostic(s.diagnostics, d.name, d.level, d.message);
        });
      }));
  subs.push_back(nh.subscribe<std_msgs::Bool>("preflight/ok", 1, [&model](const std_msgs::Bool::ConstPtr& m) {
    model.update([&](ov::RoverStatus& s) { s.preflight_ok = m->data ? 1 : 0; });
  }));
  subs.push_back(nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "preflight/report", 1, [&model](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
        if (m->status.empty()) return;
        model.update([&](ov::RoverStatus& s) { s.preflight_summary = m->status.front().message; });
      }));
}

/// Call <harvest_ns>/<command> (std_srvs/Trigger).
ov::CommandResult callHarvest(const ov::StatusPageParams& p, ov::Command c) {
  ov::CommandResult r;
  const std::string service = p.harvest_ns + "/" + ov::commandName(c);
  if (!ros::service::waitForService(service, ros::Duration(p.service_timeout))) {
    r.message = service + " is not advertised";
    return r;
  }
  std_srvs::Trigger t;
  if (!ros::service::call(service, t)) {
    r.message = "calling " + service + " failed";
    return r;
  }
  r.reached = true;
  r.success = t.response.success;
  r.message = t.response.message;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "status_page");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  ov::StatusPageParams params;
  if (!cotton_rover::nodes::loadParamsOrComplain(pnh, params)) return 1;
  if (const auto errors = params.validate(); !errors.empty()) {
    ROS_FATAL("status_page: bad parameter(s) in %s:\n%s", pnh.getNamespace().c_str(),
              cotton_rover::common::joinErrors(errors).c_str());
    return 1;
  }
  const std::string token = readToken(params.token_file);
  if (!token.empty() && static_cast<int>(token.size()) < params.min_token_length) {
    ROS_FATAL("status_page: the token in token_file %s has %zu characters, fewer than min_token_length %d",
              params.token_file.c_str(), token.size(), params.min_token_length);
    return 1;
  }

  StatusModel model(params);
  std::vector<ros::Subscriber> subs;
  subscribe(nh, params, model, subs);
  ov::StatusPage page(params, token, [&params](ov::Command c) { return callHarvest(params, c); });

  httplib::Server server;
  server.set_payload_max_length(4096);  // a command's form is a few bytes
  server.set_read_timeout(5, 0);
  server.set_write_timeout(5, 0);
  const auto serve = [&](const httplib::Request& req, httplib::Response& res) {
    ov::HttpRequest in;
    in.method = req.method;
    in.path = req.path;
    in.client = req.remote_addr;
    in.authorization = req.get_header_value("Authorization");
    in.content_type = req.get_header_value("Content-Type");
    in.body = req.body;
    const ov::HttpResponse out = page.handle(in, model.snapshot(), wallNow());
    res.status = out.status;
    for (const auto& h : out.headers) res.set_header(h.first, h.second);
    res.set_content(out.body, out.content_type.c_str());
    if (req.method == "POST" && out.status == 200)
      ROS_INFO("status_page: %s from %s accepted", req.path.c_str(), req.remote_addr.c_str());
    else if (req.method == "POST")  // never the token nor the body
      ROS_WARN_THROTTLE(2.0, "status_page: %s from %s refused (%d)", req.path.c_str(), req.remote_addr.c_str(),
                        out.status);
  };
  server.Get(".*", serve);
  server.Post(".*", serve);
  server.Put(".*", serve);
  server.Delete(".*", serve);
  server.Patch(".*", serve);
  if (!server.bind_to_port(params.bind_address.c_str(), params.port)) {
    ROS_FATAL("status_page: cannot listen on bind_address %s port %d (address not on this machine, or the "
              "port in use)", params.bind_address.c_str(), params.port);
    return 1;
  }
  std::thread http([&server] { server.listen_after_bind(); });
  ROS_INFO("status_page: http://%s:%d/ (%s; plain HTTP, the rover's own network only)", params.bind_address.c_str(),
           params.port, token.empty() ? "read-only: no token in token_file" : "commands need the token");
  ros::spin();
  server.stop();
  http.join();
  return 0;
}
