// replay_bag --stack localization: the node's outputs from the Replayer, on stamp time.
#include "replay_localization.h"

#include <geometry_msgs/TransformStamped.h>
#include <sensor_msgs/NavSatFix.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>

#include "cotton_rover/ModelParameters.h"
#include "cotton_rover/localization/ros_conversions.h"

namespace cotton_rover {
namespace replay {

namespace loc = localization;
namespace conv = localization::ros_conversions;

namespace {
/// Output instants further than this behind the newest stamp are skipped (a gap in the bag,
/// e.g. between two runs' splits, is not filled with 50 Hz predictions).
constexpr double kMaxGap = 10.0;  // [s]
}  // namespace

double yawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

LocalizationStack::LocalizationStack(const loc::LocalizationParams& params, OutputBag& out)
    : params_(params), replayer_(params), topics_(loc::topicsFromParams(params)), out_(out) {
  replayer_.setObserver([this](int kind, const loc::FilterOutcome& outcome,
                               const loc::FixSample* fix) {
    started_ = started_ || replayer_.filter().local().initialized();
    if (kind != 3 || !fix || outcome.global != loc::RejectReason::kAccepted) return;
    nav_msgs::Odometry m;  // the node's publishGpsOdometry()
    if (conv::toGpsOdometryMsg(replayer_.filter(), *fix, params_.map_frame,
                               params_.base_link_frame, m))
      out_.write("/odometry/gps", m.header.stamp, m);
  });
}

std::vector<std::string> LocalizationStack::setMounts(const std::vector<loc::StaticTf>& tfs) {
  return loc::applyStaticTfs(tfs, replayer_.filter());
}

bool LocalizationStack::add(const rosbag::MessageInstance& m) {
  return loc::feedMessage(m, topics_, replayer_, [this](double stamp) {
    if (std::isfinite(stamp)) ticksBefore(stamp);
  });
}

void LocalizationStack::ticksBefore(double clock) {
  const double f = params_.frequency;
  if (!clock_set_) {  // the first instants after the first stamp
    next_output_ = static_cast<long long>(std::floor(clock * f)) + 1;
    next_parameters_ = static_cast<long long>(std::floor(clock)) + 1;
    clock_set_ = true;
    return;
  }
  const double oldest = clock - kMaxGap;
  if (next_output_ / f < oldest) next_output_ = static_cast<long long>(std::floor(oldest * f)) + 1;
  if (static_cast<double>(next_parameters_) < oldest)
    next_parameters_ = static_cast<long long>(std::floor(oldest)) + 1;
  for (;;) {
    const double t_out = next_output_ / f, t_par = static_cast<double>(next_parameters_);
    const double t = std::min(t_out, t_par);
    if (!(t < clock)) break;
    if (t_out <= t_par) {
      output(t_out);
      ++next_output_;
    } else {
      parameters(t_par);
      ++next_parameters_;
    }
  }
}

// The node's output(): a predicted copy of the filter at instant t.
void LocalizationStack::output(double t) {
  replayer_.processUntil(t);  // sensors that went quiet
  started_ = started_ || replayer_.filter().local().initialized();
  if (!started_ || t <= last_output_) return;
  last_output_ = t;
  loc::DualFilter f = replayer_.filter();
  if (t > f.local().time()) f.predictTo(t);
  nav_msgs::Odometry local, global;
  if (conv::toOdometryMsg(f.local(), params_.odom_frame, params_.base_link_frame, local)) {
    out_.write("/odometry/local", local.header.stamp, local);
    if (on_odometry) on_odometry("/odometry/local", local.header.stamp.toSec());
    last_local_ = local;
    have_local_ = true;
  }
  if (f.global().initialized() &&
      conv::toOdometryMsg(f.global(), params_.map_frame, params_.base_link_frame, global)) {
    out_.write("/odometry/global", global.header.stamp, global);
    if (on_odometry) on_odometry("/odometry/global", global.header.stamp.toSec());
    last_global_ = global;
    have_global_ = true;
  }
  if (params_.publish_tf && f.local().time() > last_tf_) {
    last_tf_ = f.local().time();
    tf2_msgs::TFMessage odom_base, map_odom;  // one transform per message, as the broadcaster
    geometry_msgs::TransformStamped t_msg;
    if (conv::toTransformMsg(f.odomToBase(), f.local().time(), params_.odom_frame,
                             params_.base_link_frame, t_msg)) {
      odom_base.transforms.push_back(t_msg);
      out_.write("/tf", t_msg.header.stamp, odom_base);
      if (on_tf) on_tf(t_msg);
    }
    if (f.global().initialized() &&
        conv::toTransformMsg(f.mapToOdom(), f.local().time(), params_.map_frame,
                             params_.odom_frame, t_msg)) {
      map_odom.transforms.push_back(t_msg);
      out_.write("/tf", t_msg.header.stamp, map_odom);
      if (on_tf) on_tf(t_msg);
    }
  }
  Eigen::Vector3d lla;
  if (f.gpsFused() && f.fusedGeodetic(lla)) {
    sensor_msgs::NavSatFix fix;
    const Eigen::Matrix3d enu_R_world = f.navsat().worldFromEnu().linear().transpose();
    if (conv::toNavSatFixMsg(lla, f.global(), enu_R_world, params_.base_link_frame, fix))
      out_.write("/gps/filtered", fix.header.stamp, fix);
  }
}

// The node's slow timer: publishParameters() of the real (not predicted) filter.
void LocalizationStack::parameters(double t) {
  if (!started_) return;
  cotton_rover::ModelParameters m;
  if (conv::toModelParametersMsg(replayer_.filter().parameters(), t, params_.base_link_frame, m))
    out_.write("/localization/model_parameters", m.header.stamp, m);
}

void LocalizationStack::finish() {
  replayer_.flush();
  started_ = started_ || replayer_.filter().local().initialized();
  const double t = replayer_.filter().local().time();
  if (started_ && std::isfinite(t) && t > last_output_) {
    output(t);
    parameters(t);
  }
}

bool LocalizationStack::finalLocal(nav_msgs::Odometry& msg) const {
  if (have_local_) msg = last_local_;
  return have_local_;
}

bool LocalizationStack::finalGlobal(nav_msgs::Odometry& msg) const {
  if (have_global_) msg = last_global_;
  return have_global_;
}

}  // namespace replay
}  // namespace cotton_rover
