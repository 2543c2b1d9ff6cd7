#pragma once
// Fakes for the harvest tests: a tiny kinematic world (two belt axes with a speed and an
// acceleration limit, a rover that follows / pauses / creeps along a straight row, a 10 Hz
// camera with latency that reports the bolls in manipulator_link, a vacuum with a 0.5 s time
// constant, a boll that disappears after the nozzle dwelt on it with suction) and a fake clock.
// Deterministic: no random numbers, no wall clock.

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "cotton_rover/task/harvest.h"
#include "cotton_rover/task/manipulator_commander.h"

namespace task_fakes {

using cotton_rover::task::BollTarget;
using cotton_rover::task::HarvestInputs;
using cotton_rover::task::HarvestMachine;
using cotton_rover::task::HarvestOutputs;
using cotton_rover::task::HarvestParams;
using cotton_rover::task::ManipulatorRequest;
using cotton_rover::task::NavigationRequest;
using cotton_rover::task::NavState;

struct FakeBoll {
  uint32_t id = 0;
  double s = 0.0;  ///< along the row [m] (rover progress at which it is under the nozzle)
  double h = 0.3;  ///< nozzle horizontal position that reaches it [m]
  double v = 0.6;  ///< nozzle height that reaches it [m]
  bool sticky = false;       ///< never comes off
  double ghost_after = -1.0; ///< > 0: re-detected (same id, same place) this long after its pick
  bool picked = false;       ///< off the plant (into the hose, or knocked off)
  bool knocked = false;      ///< knocked to the ground: never passed the hose
  double picked_at = -1.0;
  double dwell = 0.0;
  uint32_t seen = 0;
};

struct FakeWorldParams {
  double dt = 0.02;             ///< harvest tick [s] (50 Hz)
  int substeps = 4;
  double axis_speed = 1.5;      ///< [m/s]
  double axis_accel = 3.0;      ///< [m/s^2]
  double home_speed = 0.5;      ///< [m/s]
  double rover_accel = 0.5;     ///< [m/s^2]
  double rover_decel = 1.0;     ///< [m/s^2]
  double follow_default = 0.5;  ///< [m/s]
  double creep_default = 0.15;  ///< [m/s]
  double creep_settle = 0.2;    ///< standing this long after arriving before CREEP_DONE [s]
  double path_length = 30.0;    ///< [m]
  double frame_period = 0.1;    ///< [s]
  double frame_latency = 0.05;  ///< capture -> delivery [s]
  double view = 0.8;            ///< bolls with |x| below this are in the image [m]
  double noise = 0.002;         ///< deterministic position jitter amplitude [m]
  double capture = 0.0725;      ///< nozzle centre within this of a boll centre engages it (sim: 0.04 m to the surface of a 0.065 m boll) [m]
  double engage_time = 0.5;     ///< engaged this long with suction = picked [s]
  double vacuum_tau = 0.5;      ///< [s]
  double hose_transit = 0.15;   ///< a picked boll reaches the hose sensor this much later [s]
  double blind = 0.0;           ///< bolls with |x| below this are not placed (stereo's gap under the camera) [m]
  double drift_per_metre = 0.0; ///< the rover moves this far away from the row (+y) per metre driven [m/m]
  /// > 0: the node's chain as on the rover: each MOVE_TO goes through a ManipulatorCommander
  /// (steps relative to the reported position, or to its last goal while the status says busy)
  /// and reaches the controller, which adds it to its target, this much later, while the
  /// status still shows the arm as it was [s]
  double arm_latency = 0.0;
};

class FakeWorld {
 public:
  explicit FakeWorld(FakeWorldParams p = FakeWorldParams()) : p_(p) {}

  // --- truth, public so tests can inject faults
  double t = 0.0;
  double h = 0.1, v = 0.3, hv = 0.0, vv = 0.0, th = 0.1, tv = 0.3, axis_max = 1.5;
  bool homed = false, homing = false;
  bool vacuum = false, brush = false;
  double suction = 0.0;
  uint32_t last_seq = 0;
  bool arm_frozen = false;     ///< ignores MOVE_TO (never completes)
  bool home_broken = false;    ///< HOME runs forever
  uint16_t faults = 0;
  bool link_ok = true;
  bool manip_status_on = true; ///< false: status stops updating (stale)
  double s = 0.0, speed = 0.0;
  NavState nav = NavState::kIdle;
  double nav_max = 0.0, creep_goal = 0.0, settle = 0.0;
  bool nav_frozen = false;     ///< ignores navigation commands
  double nav_latency = 0.0;    ///< navigation commands take effect this much later [s]
  bool nav_status_on = true;
  bool drive_status_on = true;  ///< false: the drive bridge is dead (no drive/status)
  bool drive_ok = true;         ///< false: drive link down or a drive fault
  bool camera_on = true;
  bool pose_on = true;  ///< odom -> manipulator_link inputs (the node's TF lookups)
  double sway = 0.0;    ///< the front half's offset away from the row (+y) now, on top of the drift [m]
  bool detection_ok = true, localization_ok = true;
  std::vector<FakeBoll> bolls;
  std::vector<NavigationRequest> nav_log;
  std::vector<ManipulatorRequest> manip_log;  ///< every new sequence
  std::vector<std::pair<uint32_t, double>> picks;  ///< (id, time)
  bool hose_sensor_on = true;  ///< false: the hose sensor counts nothing (unplugged)
  bool knock_off = false;      ///< picks knock the boll off instead of sucking it in (no hose count)
  uint32_t hose_extra = 0;     ///< counts added to the hose sensor by the test

  /// Apply one tick's outputs (as the node would send them).
  void command(const HarvestOutputs& out) {
    const ManipulatorRequest& m = out.manip;
    vacuum = m.vacuum;
    brush = m.brush;
    if (m.sequence != last_seq && m.action == ManipulatorRequest::kMoveTo && p_.arm_latency > 0.0) {
      last_seq = m.sequence;
      manip_log.push_back(m);
      const HarvestInputs status = inputs();  // what the node last heard from the controller
      const auto c = commander_.command(m, static_cast<int32_t>(std::lround(h * kSteps)),
                                        static_cast<int32_t>(std::lround(v * kSteps)), status.manip.busy);
      if (c.action == cotton_rover::task::ManipulatorCommandOut::kMove) arm_queue_.emplace_back(t + p_.arm_latency, c);
    }
    if (m.sequence != last_seq) {
      last_seq = m.sequence;
      manip_log.push_back(m);
      if (m.action == ManipulatorRequest::kMoveTo && homed && !arm_frozen) {
        th = m.horizontal;
        tv = m.vertical;
        axis_max = m.max_speed > 0.0 ? std::min(m.max_speed, p_.axis_speed) : 0.5;
      } else if (m.action == ManipulatorRequest::kHome) {
        homing = true;
        homed = false;
      } else if (m.action == ManipulatorRequest::kStop) {
        homing = false;
        th = h + hv * std::fabs(hv) / (2.0 * p_.axis_accel);
        tv = v + vv * std::fabs(vv) / (2.0 * p_.axis_accel);
      }
    }
    if (out.nav && !nav_frozen) nav_queue_.emplace_back(t + nav_latency, *out.nav);
    applyNavCommands();
  }

  void advance() {
    applyNavCommands();
    while (!arm_queue_.empty() && arm_queue_.front().first <= t + 1e-9) {  // the controller adds the move
      const auto& c = arm_queue_.front().second;
      if (homed && !arm_frozen) {
        th += c.horizontal_direction * static_cast<double>(c.horizontal_steps) / kSteps;
        tv += c.vertical_direction * static_cast<double>(c.vertical_steps) / kSteps;
        axis_max = c.max_speed > 0.0 ? std::min(c.max_speed, p_.axis_speed) : 0.5;
      }
      arm_queue_.pop_front();
    }
    const double dt = p_.dt / p_.substeps;
    for (int i = 0; i < p_.substeps; ++i) stepPhysics(dt);
    t += p_.dt;
    // camera
    while (camera_on && next_capture_ <= t + 1e-9) {
      capture(next_capture_);
      next_capture_ += p_.frame_period;
    }
    while (!flight_.empty() && flight_.front().first + p_.frame_latency <= t + 1e-9) {
      delivered_stamp_ = flight_.front().first;
      delivered_ = flight_.front().second;
      delivered_s_ = flight_s_.front();
      delivered_lat_ = flight_lat_.front();
      flight_.pop_front();
      flight_s_.pop_front();
      flight_lat_.pop_front();
    }
    if (manip_status_on) manip_stamp_ = t;
    if (drive_status_on) drive_stamp_ = t;
    if (nav_status_on) {
      nav_stamp_ = t;
      nav_progress_ = s;
      nav_state_ = nav;
    }
  }

  HarvestInputs inputs() const {
    HarvestInputs in;
    in.now = t;
    in.manip.valid = true;
    in.manip.link_ok = link_ok;
    in.manip.faults = faults;
    in.manip.homed = homed;
    in.manip.busy = homing || std::fabs(h - th) > 1e-4 || std::fabs(v - tv) > 1e-4 || hv != 0.0 || vv != 0.0;
    in.manip.horizontal = h;
    in.manip.vertical = v;
    in.manip.vacuum = vacuum;
    in.manip.brush = brush;
    in.manip.hose_count = hose_extra;
    if (hose_sensor_on)
      for (const auto& b : bolls)
        if (b.picked && !b.knocked && b.picked_at + p_.hose_transit <= manip_stamp_) ++in.manip.hose_count;
    in.manip.stamp = manip_stamp_;
    in.nav.valid = true;
    in.nav.state = nav_state_;
    in.nav.progress = nav_progress_;
    in.nav.path_length = p_.path_length;
    in.nav.stamp = nav_stamp_;
    in.bolls = delivered_;
    in.bolls_stamp = delivered_stamp_;
    if (pose_on) {
      in.pose = poseAt(s, lateral(s));
      in.bolls_pose = poseAt(delivered_s_, delivered_lat_);
    }
    in.localization_ok = localization_ok;
    in.detection_ok = detection_ok;
    in.drive.valid = true;
    in.drive.stamp = drive_stamp_;
    in.drive.ok = drive_ok;
    return in;
  }

  bool allPicked() const {
    for (const auto& b : bolls)
      if (!b.sticky && !b.picked) return false;
    return true;
  }
  const FakeWorldParams& params() const { return p_; }
  /// The rover's offset across the row after `progress`, with the sway now [m].
  double lateral(double progress) const { return p_.drift_per_metre * progress + sway; }

 private:
  cotton_rover::task::ManipulatorPose poseAt(double progress, double offset) const {
    cotton_rover::task::ManipulatorPose pose;
    pose.valid = true;
    pose.odom_from_manipulator = Eigen::Translation3d(progress, offset, 0.0);
    return pose;
  }
  void applyNavCommands() {
    while (!nav_queue_.empty() && nav_queue_.front().first <= t + 1e-9) {
      navCommand(nav_queue_.front().second);
      nav_queue_.pop_front();
    }
  }
  void navCommand(const NavigationRequest& r) {
    nav_log.push_back(r);
    switch (r.command) {
      case NavigationRequest::kFollow:
        if (nav == NavState::kIdle || nav == NavState::kFollowing) start(r.max_speed);
        break;
      case NavigationRequest::kResume:
        if (nav == NavState::kPaused || nav == NavState::kCreepDone || nav == NavState::kFault) start(r.max_speed);
        else if (nav == NavState::kFollowing && r.max_speed > 0.0) nav_max = r.max_speed;  // as the Navigator
        break;
      case NavigationRequest::kPause:
        if (nav == NavState::kFollowing || nav == NavState::kCreeping) nav = NavState::kPaused;
        break;
      case NavigationRequest::kCreep:
        if (nav == NavState::kFollowing || nav == NavState::kPaused || nav == NavState::kCreepDone ||
            nav == NavState::kCreeping) {
          nav = NavState::kCreeping;
          creep_goal = s + r.creep_distance;
          nav_max = r.max_speed > 0.0 ? r.max_speed : p_.creep_default;
          settle = 0.0;
        }
        break;
      case NavigationRequest::kStop:
        nav = NavState::kIdle;
        break;
    }
  }
  void start(double max_speed) {
    nav = NavState::kFollowing;
    nav_max = max_speed > 0.0 ? max_speed : p_.follow_default;
  }

  static void axis(double& x, double& vel, double target, double vmax, double a, double dt) {
    const double d = target - x;
    if (std::fabs(d) < 1e-4 && std::fabs(vel) < a * dt * 1.01) {
      x = target;
      vel = 0.0;
      return;
    }
    const double want = std::copysign(std::min(vmax, std::sqrt(2.0 * a * std::fabs(d))), d);
    const double dv = std::clamp(want - vel, -a * dt, a * dt);
    vel += dv;
    x += vel * dt;
  }

  void stepPhysics(double dt) {
    // arm
    if (homing) {
      axis(h, hv, 0.0, p_.home_speed, p_.axis_accel, dt);
      axis(v, vv, 0.0, p_.home_speed, p_.axis_accel, dt);
      if (h == 0.0 && v == 0.0 && !home_broken) {
        homing = false;
        homed = true;
        th = tv = 0.0;
      }
    } else {
      axis(h, hv, th, axis_max, p_.axis_accel, dt);
      axis(v, vv, tv, axis_max, p_.axis_accel, dt);
    }
    suction += ((vacuum ? 1.0 : 0.0) - suction) * dt / p_.vacuum_tau;
    // rover
    double want = 0.0;
    if (nav == NavState::kFollowing) {
      want = nav_max;
      if (s >= p_.path_length) {
        nav = NavState::kFinished;
        want = 0.0;
      }
    } else if (nav == NavState::kCreeping) {
      const double d = creep_goal - s;
      want = std::copysign(std::min(nav_max, std::sqrt(2.0 * p_.rover_decel * std::fabs(d))), d);
      if (std::fabs(d) < 0.002 && std::fabs(speed) < 0.01) {
        want = 0.0;
        speed = 0.0;
        settle += dt;
        if (settle >= p_.creep_settle) nav = NavState::kCreepDone;
      }
    }
    const double a = std::fabs(want) > std::fabs(speed) ? p_.rover_accel : p_.rover_decel;
    speed += std::clamp(want - speed, -a * dt, a * dt);
    s += speed * dt;
    // picking
    for (auto& b : bolls) {
      if (b.picked) continue;
      const double dx = b.s - s, dy = b.h + lateral(s) - h, dz = b.v - v;
      const bool within = std::sqrt(dx * dx + dy * dy + dz * dz) <= p_.capture;
      if (within && suction >= 0.5) b.dwell += dt;
      else b.dwell = 0.0;
      if (!b.sticky && b.dwell >= p_.engage_time) {
        b.picked = true;
        b.knocked = knock_off;
        b.picked_at = t;
        picks.emplace_back(b.id, t);
      }
    }
  }

  void capture(double stamp) {
    std::vector<BollTarget> frame;
    for (auto& b : bolls) {
      const bool ghost = b.picked && b.ghost_after > 0.0 && stamp >= b.picked_at + b.ghost_after;
      if (b.picked && !ghost) continue;
      const double x = b.s - s;
      if (std::fabs(x) > p_.view || std::fabs(x) < p_.blind) continue;
      ++b.seen;
      // Deterministic jitter from the id and the frame count.
      const double k = std::sin(12.9898 * b.id + 78.233 * b.seen);
      BollTarget d;
      d.id = b.id;
      d.position = Eigen::Vector3d(x + p_.noise * k, -(b.h + lateral(s)) - p_.noise * k, b.v + p_.noise * k);
      d.times_seen = b.seen;
      frame.push_back(d);
    }
    flight_.emplace_back(stamp, frame);
    flight_s_.push_back(s);
    flight_lat_.push_back(lateral(s));
  }

  static constexpr double kSteps = 400.0 / (20 * 0.003);  ///< ManipulatorAxes' default steps per metre
  FakeWorldParams p_;
  cotton_rover::task::ManipulatorCommander commander_{cotton_rover::task::ManipulatorAxes()};
  std::deque<std::pair<double, cotton_rover::task::ManipulatorCommandOut>> arm_queue_;
  double next_capture_ = 0.0;
  std::deque<std::pair<double, std::vector<BollTarget>>> flight_;
  std::deque<double> flight_s_;  ///< progress at each capture in flight
  std::deque<double> flight_lat_;  ///< the offset across the row at each capture in flight
  double delivered_lat_ = 0.0;
  double delivered_s_ = 0.0;
  std::deque<std::pair<double, NavigationRequest>> nav_queue_;
  std::vector<BollTarget> delivered_;
  double delivered_stamp_ = -1e9;
  double manip_stamp_ = 0.0, nav_stamp_ = 0.0, nav_progress_ = 0.0, drive_stamp_ = 0.0;
  NavState nav_state_ = NavState::kIdle;
};

/// The harvest machine in lock-step with a FakeWorld.
struct Loop {
  explicit Loop(HarvestParams hp = HarvestParams(), FakeWorldParams wp = FakeWorldParams())
      : machine(hp), world(wp) {}
  HarvestMachine machine;
  FakeWorld world;
  HarvestOutputs last;
  std::vector<cotton_rover::task::HarvestEvent> events;
  std::vector<std::string> states;  ///< every distinct active state seen, in order

  void step() {
    last = machine.update(world.inputs());
    events.insert(events.end(), last.events.begin(), last.events.end());
    if (states.empty() || states.back() != last.status.state) states.push_back(last.status.state);
    world.command(last);
    world.advance();
  }
  /// Step until `done` or `seconds` of simulated time pass; true if `done`.
  bool runUntil(const std::function<bool()>& done, double seconds) {
    const double end = world.t + seconds;
    while (world.t < end) {
      step();
      if (done()) return true;
    }
    return false;
  }
  bool runUntilState(const std::string& prefix, double seconds) {
    return runUntil([&] { return last.status.state.rfind(prefix, 0) == 0; }, seconds);
  }
  /// Start and get through homing.
  void startHarvest() {
    machine.start();
    runUntilState("HARVEST", 30.0);
  }
  bool sawTransition(const std::string& from_prefix, const std::string& outcome,
                     const std::string& to_prefix) const {
    for (const auto& r : machine.transitionLog())
      if (r.from.rfind(from_prefix, 0) == 0 && r.outcome == outcome && r.to.rfind(to_prefix, 0) == 0)
        return true;
    return false;
  }
  int count(cotton_rover::task::HarvestEvent::Type type) const {
    int n = 0;
    for (const auto& e : events) n += e.type == type;
    return n;
  }
  bool sawState(const std::string& s) const {
    for (const auto& x : states)
      if (x == s) return true;
    return false;
  }
};

/// BollMemory settings of the memory tests: long candidate age, 4 cm verify radius, 2 frames,
/// 2 attempts.
inline HarvestParams memoryParams() {
  HarvestParams p;
  p.candidate_max_age = 20.0;
  p.verify_radius = 0.04;
  p.verify_frames = 2;
  p.max_attempts = 2;
  return p;
}

/// A boll under the nozzle at row position s, reached with the nozzle at (h, v).
inline FakeBoll boll(uint32_t id, double s, double h, double v) {
  FakeBoll b;
  b.id = id;
  b.s = s;
  b.h = h;
  b.v = v;
  return b;
}

/// A homed arm at (0, v) so HOMING is skipped and the arm starts at a known height.
inline void homedAt(FakeWorld& w, double v) {
  w.homed = true;
  w.h = w.th = 0.0;
  w.v = w.tv = v;
}

/// A tracked boll at row position `along` seen from a rover whose progress is `progress`
/// (BollMemory's input; h and v are the nozzle targets).
inline BollTarget at(uint32_t id, double along, double progress, double h, double v) {
  BollTarget b;
  b.id = id;
  b.position = Eigen::Vector3d(along - progress, -h, v);
  b.times_seen = 5;
  return b;
}

}  // namespace task_fakes
