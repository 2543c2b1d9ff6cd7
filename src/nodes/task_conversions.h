#pragma once
// Messages <-> harvest task core structs (harvest node).
#include <ros/time.h>

#include <cmath>
#include <string>

#include "cotton_rover/BollDetectionArray.h"
#include "cotton_rover/HarvestEvent.h"
#include "cotton_rover/HarvestState.h"
#include "cotton_rover/ManipulatorCommand.h"
#include "cotton_rover/ManipulatorStatus.h"
#include "cotton_rover/NavigationCommand.h"
#include "cotton_rover/NavigationStatus.h"
#include "cotton_rover/StateMachineStructure.h"
#include "cotton_rover/task/harvest.h"
#include "cotton_rover/task/manipulator_commander.h"

namespace cotton_rover {
namespace nodes {

/// Every fault bit goes to the task, the watchdog's too: set until the first command arrives
/// (the task ignores it when starting), while harvesting it means the controller stopped.
inline task::ManipulatorInput fromMsg(const ManipulatorStatus& m) {
  task::ManipulatorInput in;
  in.valid = true;
  in.link_ok = m.link.state == LinkStatus::STATE_UP;
  in.faults = m.faults;
  in.homed = m.homed;
  in.busy = m.busy;
  in.horizontal = m.horizontal_position;
  in.vertical = m.vertical_position;
  in.vacuum = m.vacuum;
  in.brush = m.brush;
  in.hose_count = m.hose_count;
  in.stamp = m.header.stamp.toSec();
  if (!std::isfinite(in.horizontal) || !std::isfinite(in.vertical)) in.valid = false;
  return in;
}

inline task::NavigationInput fromMsg(const NavigationStatus& m) {
  task::NavigationInput in;
  in.valid = m.state <= NavigationStatus::FAULT;
  in.state = static_cast<task::NavState>(m.state);
  in.progress = std::isfinite(m.progress) ? m.progress : 0.0;
  in.path_length = std::isfinite(m.path_length) ? m.path_length : 0.0;
  in.stamp = m.header.stamp.toSec();
  return in;
}

/// Tracked bolls with a stereo position (untracked and position-less detections are not targets).
inline std::vector<task::BollTarget> targetsFromMsg(const BollDetectionArray& m) {
  std::vector<task::BollTarget> out;
  for (const auto& d : m.detections) {
    if (!d.position_valid || d.id == 0) continue;
    task::BollTarget t;
    t.id = d.id;
    t.position = Eigen::Vector3d(d.position.x, d.position.y, d.position.z);
    t.times_seen = d.times_seen;
    if (t.position.allFinite()) out.push_back(t);
  }
  return out;
}

inline ManipulatorCommand toMsg(const task::ManipulatorCommandOut& c, const ros::Time& stamp) {
  ManipulatorCommand m;
  m.header.stamp = stamp;
  m.action = c.action;
  m.horizontal_steps = c.horizontal_steps;
  m.horizontal_direction = c.horizontal_direction;
  m.vertical_steps = c.vertical_steps;
  m.vertical_direction = c.vertical_direction;
  m.max_speed = std::isfinite(c.max_speed) ? static_cast<float>(c.max_speed) : 0.0f;
  m.vacuum = c.vacuum;
  m.brush = c.brush;
  return m;
}

inline NavigationCommand toMsg(const task::NavigationRequest& r, const ros::Time& stamp) {
  NavigationCommand m;
  m.header.stamp = stamp;
  m.command = r.command;  // same numbering as NavigationCommand
  m.creep_distance = std::isfinite(r.creep_distance) ? static_cast<float>(r.creep_distance) : 0.0f;
  m.max_speed = std::isfinite(r.max_speed) ? static_cast<float>(r.max_speed) : 0.0f;
  return m;
}

inline HarvestState toMsg(const task::HarvestStatus& s, const ros::Time& stamp) {
  HarvestState m;
  m.header.stamp = stamp;
  m.state = s.state;
  m.previous_state = s.previous_state;
  m.last_outcome = s.last_outcome;
  m.last_transition_reason = s.last_transition_reason;
  if (std::isfinite(s.last_transition_stamp) && s.last_transition_stamp > 0.0)
    m.last_transition_stamp = ros::Time(s.last_transition_stamp);
  m.running = s.running;
  m.paused = s.paused;
  m.estop = s.estop;
  m.fault = s.fault;
  m.bolls_detected = s.bolls_detected;
  m.bolls_attempted = s.bolls_attempted;
  m.bolls_picked = s.bolls_picked;
  m.bolls_failed = s.bolls_failed;
  m.bolls_dropped = s.bolls_dropped;
  m.bolls_uncertain = s.bolls_uncertain;
  m.distance_travelled = std::isfinite(s.distance_travelled) ? static_cast<float>(s.distance_travelled) : 0.0f;
  m.elapsed = std::isfinite(s.elapsed) ? static_cast<float>(s.elapsed) : 0.0f;
  return m;
}

/// The inverse of toMsg(HarvestStatus) (the operator's view reads harvest/state back).
inline task::HarvestStatus fromMsg(const HarvestState& m) {
  task::HarvestStatus s;
  s.state = m.state;
  s.previous_state = m.previous_state;
  s.last_outcome = m.last_outcome;
  s.last_transition_reason = m.last_transition_reason;
  s.last_transition_stamp = m.last_transition_stamp.toSec();
  s.running = m.running;
  s.paused = m.paused;
  s.estop = m.estop;
  s.fault = m.fault;
  s.bolls_detected = m.bolls_detected;
  s.bolls_attempted = m.bolls_attempted;
  s.bolls_picked = m.bolls_picked;
  s.bolls_failed = m.bolls_failed;
  s.bolls_dropped = m.bolls_dropped;
  s.bolls_uncertain = m.bolls_uncertain;
  s.distance_travelled = m.distance_travelled;
  s.elapsed = m.elapsed;
  return s;
}

static_assert(int{HarvestEvent::WARNING} == int{task::HarvestEvent::kWarning} &&
                  int{HarvestEvent::PICK_CONFIRMED} == int{task::HarvestEvent::kPickConfirmed},
              "HarvestEvent.msg numbers the event types as task::HarvestEvent");
inline HarvestEvent toMsg(const task::HarvestEvent& e, const ros::Time& stamp) {
  HarvestEvent m;
  m.header.stamp = std::isfinite(e.stamp) && e.stamp > 0.0 ? ros::Time(e.stamp) : stamp;
  m.type = static_cast<uint8_t>(e.type);  // same numbering as HarvestEvent.msg
  m.type_name = task::eventTypeName(e.type);
  m.boll_id = e.boll_id;
  m.text = e.text;
  return m;
}

inline StateMachineStructure toMsg(const task::MachineStructure& s, const ros::Time& stamp) {
  StateMachineStructure m;
  m.header.stamp = stamp;
  m.name = s.name;
  m.states = s.states;
  for (const auto& t : s.transitions) {
    m.transition_from.push_back(t.from);
    m.transition_outcome.push_back(t.outcome);
    m.transition_to.push_back(t.to);
  }
  m.active_state = s.active;
  return m;
}

}  // namespace nodes
}  // namespace cotton_rover
