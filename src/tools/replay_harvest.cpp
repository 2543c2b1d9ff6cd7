// replay_bag --stack harvest: the harvest node's tick on the bag's clock.
#include "replay_harvest.h"

#include <rosbag/view.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "../nodes/task_conversions.h"

namespace cotton_rover {
namespace replay {

namespace ct = cotton_rover::task;

namespace {
constexpr double kMaxGap = 10.0;  // [s]: ticks further behind the clock are skipped
}  // namespace

struct HarvestStack::Impl {
  Impl(const ct::HarvestNodeConfig& c, bool from_recording, OutputBag& o)
      : cfg(c), machine(c.harvest), commander(c.manipulator), start_from_recording(from_recording),
        out(o) {}

  // The node's tick() at instant `now`.
  void tick(double now) {
    const ros::Time stamp(now);
    if (!structure_written) {
      out.write("/harvest/structure", stamp, nodes::toMsg(machine.structure(), stamp));
      structure_written = true;
    }
    inputs.now = now;
    inputs.localization_ok = now - last_pose <= cfg.harvest.input_timeout * 2.0;
    inputs.detection_ok = true;
    inputs.pose = poseAt(now, true);
    ticks_with_pose += inputs.pose.valid;
    if (start_requested) {
      machine.start();
      start_requested = false;
      started = true;
    } else if (!start_from_recording && !started) {
      autoStart();
    }
    const ct::HarvestOutputs o = machine.update(inputs);
    out.write("/manipulator/command", stamp,
              nodes::toMsg(commander.command(o.manip, steps_h, steps_v, busy), stamp));
    if (o.nav) out.write("/navigation/command", stamp, nodes::toMsg(*o.nav, stamp));
    out.write("/harvest/state", stamp, nodes::toMsg(o.status, stamp));
    for (const auto& e : o.events) {
      out.write("/harvest/events", stamp, nodes::toMsg(e, stamp));
      ++events;
    }
    if (o.status.state != last_state) {
      last_state = o.status.state;
      out.write("/harvest/structure", stamp, nodes::toMsg(machine.structure(), stamp));
    }
    status = o.status;
    ++ticks;
  }

  /// odom -> manipulator at `t`: the newest odom pose stamped at or before it (`newest`, as the
  /// node's lookup of the latest transform, within input_timeout), else the one nearest to it.
  ct::ManipulatorPose poseAt(double t, bool newest) const {
    ct::ManipulatorPose p;
    if (motion.empty()) return p;  // (the task reads it only with motion_compensation or retarget_distance)
    auto it = std::upper_bound(motion.begin(), motion.end(), t,
                               [](double v, const std::pair<double, Eigen::Isometry3d>& e) { return v < e.first; });
    if (newest) {
      if (it == motion.begin() || t - std::prev(it)->first > cfg.harvest.input_timeout) return p;
      --it;
    } else {
      if (it == motion.end() || (it != motion.begin() && t - std::prev(it)->first < it->first - t)) --it;
      if (std::fabs(it->first - t) > cfg.harvest.input_timeout) return p;
    }
    p.odom_from_manipulator = it->second * base_from_manip;
    p.valid = p.odom_from_manipulator.matrix().allFinite();
    return p;
  }

  void autoStart() {
    if (!auto_start.due(inputs)) return;
    machine.start();
    started = true;
  }

  // Ticks strictly before t.
  void advance(double t) {
    if (!std::isfinite(t)) return;
    if (!clock_set) {
      next = static_cast<long long>(std::floor(t * cfg.rate)) + 1;
      clock_set = true;
      return;
    }
    if (next / cfg.rate < t - kMaxGap)
      next = static_cast<long long>(std::floor((t - kMaxGap) * cfg.rate)) + 1;
    while (next / cfg.rate < t) tick(next++ / cfg.rate);
  }

  ct::HarvestNodeConfig cfg;
  ct::HarvestMachine machine;
  ct::ManipulatorCommander commander;
  bool start_from_recording;
  OutputBag& out;
  ct::HarvestInputs inputs;
  ct::HarvestStatus status;
  std::vector<std::pair<double, Eigen::Isometry3d>> motion;  // odom -> base_link
  Eigen::Isometry3d base_from_manip = Eigen::Isometry3d::Identity();
  int32_t steps_h = 0, steps_v = 0;
  bool busy = false;
  double last_pose = -std::numeric_limits<double>::infinity();
  ct::AutoStartRule auto_start{cfg.start_delay};
  bool started = false, start_requested = false, structure_written = false, clock_set = false;
  long long next = 0;
  long ticks = 0, events = 0, ticks_with_pose = 0;
  std::string last_state;
};

HarvestStack::HarvestStack(const ct::HarvestNodeConfig& config, bool start_from_recording,
                           OutputBag& out)
    : impl_(std::make_unique<Impl>(config, start_from_recording, out)) {}

HarvestStack::~HarvestStack() = default;

void HarvestStack::addManipulator(double t, const cotton_rover::ManipulatorStatus& m) {
  impl_->advance(t);
  auto& in = impl_->inputs;
  if (in.manip.valid && in.manip.homed && !m.homed) impl_->commander.reset();
  in.manip = nodes::fromMsg(m);
  in.manip.stamp = t;  // freshness on arrival, as the node
  impl_->steps_h = m.horizontal_position_steps;
  impl_->steps_v = m.vertical_position_steps;
  impl_->busy = m.busy;
}

void HarvestStack::addNavigation(double t, const cotton_rover::NavigationStatus& m) {
  impl_->advance(t);
  impl_->inputs.nav = nodes::fromMsg(m);
  impl_->inputs.nav.stamp = t;
}

void HarvestStack::addDetections(double t, const cotton_rover::BollDetectionArray& m) {
  impl_->advance(t);
  const double stamp = m.header.stamp.toSec();
  if (!(stamp > impl_->inputs.bolls_stamp)) return;  // not after the previous frame: ignored
  impl_->inputs.bolls = nodes::targetsFromMsg(m);
  impl_->inputs.bolls_stamp = stamp;
  impl_->inputs.bolls_pose = impl_->poseAt(stamp, false);
}

void HarvestStack::setMotion(std::vector<std::pair<double, Eigen::Isometry3d>> odom_from_base,
                             const Eigen::Isometry3d& base_from_manipulator) {
  impl_->motion = std::move(odom_from_base);
  impl_->base_from_manip = base_from_manipulator;
}

void HarvestStack::addPose(double t) {
  impl_->advance(t);
  impl_->last_pose = t;
}

void HarvestStack::addRecordedState(double t, const cotton_rover::HarvestState& m) {
  impl_->advance(t);
  if (impl_->start_from_recording && !impl_->started && m.running) impl_->start_requested = true;
}

long runHarvest(rosbag::View& view, const std::vector<cotton_rover::BollDetectionArray>& detections,
                const std::vector<double>& poses, HarvestStack& harvest) {
  size_t d = 0, p = 0;
  long read = 0;
  auto until = [&](double t) {  // the replayed inputs up to t
    for (;;) {
      const double td = d < detections.size() ? detections[d].header.stamp.toSec() : 1e300;
      const double tp = p < poses.size() ? poses[p] : 1e300;
      if (std::min(td, tp) > t) return;
      if (td <= tp) harvest.addDetections(td, detections[d++]);
      else harvest.addPose(poses[p++]);
    }
  };
  for (const rosbag::MessageInstance& m : view) {
    ++read;
    const double t = m.getTime().toSec();
    until(t);
    if (auto s = m.instantiate<cotton_rover::ManipulatorStatus>()) harvest.addManipulator(t, *s);
    else if (auto n = m.instantiate<cotton_rover::NavigationStatus>()) harvest.addNavigation(t, *n);
    else if (auto h = m.instantiate<cotton_rover::HarvestState>()) harvest.addRecordedState(t, *h);
  }
  until(1e299);
  return read;
}

long HarvestStack::ticks() const { return impl_->ticks; }
long HarvestStack::events() const { return impl_->events; }
long HarvestStack::ticksWithPose() const { return impl_->ticks_with_pose; }

std::string HarvestStack::summary() const {
  const ct::HarvestStatus& s = impl_->status;
  std::ostringstream o;
  o << "state " << (s.state.empty() ? "-" : s.state) << (impl_->started ? "" : " (never started)")
    << "; bolls detected " << s.bolls_detected << ", attempted " << s.bolls_attempted
    << ", picked " << s.bolls_picked << ", failed " << s.bolls_failed << ", dropped "
    << s.bolls_dropped << ", uncertain " << s.bolls_uncertain;
  return o.str();
}

}  // namespace replay
}  // namespace cotton_rover
