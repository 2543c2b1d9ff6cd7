// The simulated world (see world.h).
#include "cotton_rover/sim/world.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cotton_rover {
namespace sim {

namespace {
int64_t periodNs(double rate) { return static_cast<int64_t>(std::llround(1e9 / rate)); }

// True when a periodic output is due at t; advances its schedule (rates above the step rate are
// capped at one sample per step).
bool due(int64_t t, int64_t& next, double rate) {
  if (t < next) return false;
  next += periodNs(rate);
  if (next <= t) next = t + periodNs(rate);
  return true;
}

template <class T>
std::vector<T> drain(std::deque<T>& q) {
  std::vector<T> out(std::make_move_iterator(q.begin()), std::make_move_iterator(q.end()));
  q.clear();
  return out;
}

template <class T>
void pushBounded(std::deque<T>& q, T&& v, size_t cap) {
  if (q.size() >= cap) q.pop_front();  // the caller is not draining: drop the oldest
  q.push_back(std::move(v));
}

common::Pose2D poseFrom(const std::vector<double>& v) {
  common::Pose2D p;
  if (v.size() == 3) {
    p.x = v[0];
    p.y = v[1];
    p.yaw = v[2];
  }
  return p;
}
}  // namespace

std::vector<std::string> WorldParams::validate() const {
  auto errors = common::validateParams(*this);
  for (size_t i = 0; i < ground_zones.size(); ++i)
    for (const auto& e : ground_zones[i].validate()) errors.push_back("ground_zones/" + std::to_string(i) + "/" + e);
  for (size_t i = 0; i < gps_zones.size(); ++i)
    for (const auto& e : gps_zones[i].validate()) errors.push_back("gps_zones/" + std::to_string(i) + "/" + e);
  if (drive_controller.articulation_off_error > drive_controller.articulation_on_error)
    errors.push_back("drive_controller/articulation_off_error must not exceed articulation_on_error");
  if (field.boll_height_max < field.boll_height_min)
    errors.push_back("field/boll_height_max must not be below field/boll_height_min");
  return errors;
}

std::vector<std::string> loadWorldParams(const common::ParamReader& reader, WorldParams& params,
                                         const std::string& prefix) {
  common::detail::Loader loader(reader, prefix);
  params.visit(loader);
  std::vector<std::string> errors = loader.errors;
  // Zone lists: indices 0, 1, ... until one has no name.
  params.ground_zones.clear();
  params.gps_zones.clear();
  std::string name;
  for (int i = 0; reader.getString(prefix + "ground_zones/" + std::to_string(i) + "/name", name); ++i) {
    GroundZone z;
    common::detail::Loader zl(reader, prefix + "ground_zones/" + std::to_string(i) + "/");
    z.visit(zl);
    errors.insert(errors.end(), zl.errors.begin(), zl.errors.end());
    params.ground_zones.push_back(z);
  }
  for (int i = 0; reader.getString(prefix + "gps_zones/" + std::to_string(i) + "/name", name); ++i) {
    GpsZone z;
    common::detail::Loader zl(reader, prefix + "gps_zones/" + std::to_string(i) + "/");
    z.visit(zl);
    errors.insert(errors.end(), zl.errors.begin(), zl.errors.end());
    params.gps_zones.push_back(z);
  }
  const auto range = params.validate();
  errors.insert(errors.end(), range.begin(), range.end());
  return errors;
}

World::World(const WorldParams& params) : params_(params), pot_rng_(static_cast<uint64_t>(params.seed), kStreamPot) {
  const auto errors = params_.validate();
  if (!errors.empty()) throw std::invalid_argument("bad simulator parameters:\n" + common::joinErrors(errors));
  const uint64_t seed = static_cast<uint64_t>(params_.seed);
  step_ns_ = std::max<int64_t>(1, static_cast<int64_t>(std::llround(params_.step * 1e9)));
  field_ = std::make_unique<Field>(params_.field, params_.ground_zones, params_.gps_zones, seed);
  geo_ = std::make_unique<GeodeticFrame>(params_.field.latitude, params_.field.longitude, params_.field.altitude);
  drive_ = std::make_unique<DrivePhysics>(params_.drive, poseFrom(params_.start_pose), params_.start_articulation,
                                          seed);
  drive_ctrl_ = std::make_unique<DriveControllerModel>(params_.drive_controller);
  manip_ = std::make_unique<ManipulatorPhysics>(params_.manipulator);
  manip_ctrl_ = std::make_unique<ManipulatorControllerModel>(params_.manipulator);
  pick_ = std::make_unique<PickModel>(params_.pick, seed);
  imu1_ = std::make_unique<ImuModel>(params_.imu1, params_.noise, seed, kStreamImu1);
  imu2_ = std::make_unique<ImuModel>(params_.imu2, params_.noise, seed, kStreamImu2);
  gps_ = std::make_unique<GpsModel>(params_.gps, *geo_, params_.noise, seed);
  if (params_.camera.enabled) {
    CameraParams cp = params_.camera;
    if (!params_.noise) cp.noise = 0.0;
    renderer_ = std::make_unique<StereoRenderer>(cp, seed);
  }
  drive_->settle(*field_);
}

World::~World() = default;

void World::setPose(const common::Pose2D& front, double articulation) {
  drive_->setPose(front, articulation);
  drive_->settle(*field_);
}

void World::setDriveCommand(const DriveCommandInput& cmd) { drive_ctrl_->command(cmd, time_ns_); }

void World::setManipulatorCommand(const ManipulatorCommandInput& cmd) { manip_ctrl_->command(cmd, time_ns_); }

void World::setEstop(bool active) {
  drive_ctrl_->setEstop(active);
  manip_ctrl_->setEstop(active);
}

DriveSensorReadings World::driveSensors() {
  DriveSensorReadings r;
  r.pot_counts = drive_->potCounts(pot_rng_);
  r.encoder_left_ticks = drive_->encoderTicksLeft();
  r.encoder_right_ticks = drive_->encoderTicksRight();
  return r;
}

Eigen::Isometry3d World::baseInMap() const {
  const DriveState& s = drive_->state();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotationFromRpy(s.roll, s.pitch, s.front.yaw);
  t.translation() = Eigen::Vector3d(s.front.x, s.front.y, s.z);
  return t;
}

void World::step() {
  const double dt = step_ns_ * 1e-9;
  // Firmware loops run on the time at the start of the step.
  if (!external_drive_ && time_ns_ >= next_ctrl_ns_) {
    const int pot = drive_->potCounts(pot_rng_);
    drive_in_ = drive_ctrl_->update(time_ns_, pot, drive_->encoderTicksLeft(), drive_->encoderTicksRight());
    next_ctrl_ns_ += drive_ctrl_->periodNs();
    if (next_ctrl_ns_ <= time_ns_) next_ctrl_ns_ = time_ns_ + drive_ctrl_->periodNs();
  }
  if (!external_manip_) manip_in_ = manip_ctrl_->update(time_ns_, dt, manipulatorSwitches());

  // Physics.
  const Eigen::Vector3d p0(drive_->state().front.x, drive_->state().front.y, drive_->state().z);
  drive_->step(drive_in_, *field_, dt);
  manip_->step(manip_in_, dt);
  time_ns_ += step_ns_;

  // Rigid-body motion of the front half for the IMUs.
  const DriveState& s = drive_->state();
  const Eigen::Vector3d p1(s.front.x, s.front.y, s.z);
  const Eigen::Vector3d v1 = (p1 - p0) / dt;
  accel_ = (v1 - velocity_) / dt;
  velocity_ = v1;
  const double sr = std::sin(s.roll), cr = std::cos(s.roll), sp = std::sin(s.pitch), cp = std::cos(s.pitch);
  const Eigen::Vector3d w(s.roll_rate - s.yaw_rate * sp, s.pitch_rate * cr + s.yaw_rate * sr * cp,
                          -s.pitch_rate * sr + s.yaw_rate * cr * cp);
  alpha_ = (w - omega_) / dt;
  omega_ = w;

  // End-effector against the bolls.
  const size_t picked_before = pick_->successes();
  pick_->step(time_ns_, dt, truth().nozzle_in_map, manip_->suction(), manip_->brush(), *field_);
  // Each picked boll interrupts the hose's beam once, after its transit; bolls queue in the hose.
  const int64_t transit = static_cast<int64_t>(std::llround(params_.manipulator.hose_transit_time * 1e9));
  const int64_t pulse = static_cast<int64_t>(std::llround(params_.manipulator.hose_pulse_time * 1e9));
  for (size_t k = picked_before; k < pick_->successes(); ++k) {
    int64_t start = time_ns_ + transit;
    if (!hose_pulses_.empty()) start = std::max(start, hose_pulses_.back().second + pulse);
    hose_pulses_.emplace_back(start, start + pulse);
  }
  while (!hose_pulses_.empty() && hose_pulses_.front().second <= time_ns_) hose_pulses_.erase(hose_pulses_.begin());
  sampleSensors();
}

ManipulatorSwitches World::manipulatorSwitches() const {
  ManipulatorSwitches s = manip_->switches();
  for (const auto& p : hose_pulses_)
    if (time_ns_ >= p.first && time_ns_ < p.second) s.hose_beam_blocked = true;
  return s;
}

void World::advance(double seconds) {
  if (!(seconds > 0.0) || !std::isfinite(seconds)) return;
  const int64_t n = static_cast<int64_t>(std::llround(seconds * 1e9 / step_ns_));
  for (int64_t i = 0; i < n; ++i) step();
}

void World::sampleSensors() {
  const int64_t t = time_ns_;
  BodyMotion m;
  m.rotation = baseInMap().linear();
  m.angular_velocity = omega_;
  m.angular_acceleration = alpha_;
  m.acceleration = accel_;
  if (params_.imu1.enabled && due(t, next_imu1_ns_, params_.imu1.rate))
    pushBounded(imu_q_, imu1_->sample(t, m), 10000);
  if (params_.imu2.enabled && due(t, next_imu2_ns_, params_.imu2.rate))
    pushBounded(imu_q_, imu2_->sample(t, m), 10000);
  if (params_.gps.enabled && due(t, next_gps_ns_, params_.gps.rate)) {
    const DriveState& s = drive_->state();
    const Eigen::Vector3d antenna = baseInMap() * Eigen::Vector3d(params_.gps.position[0], params_.gps.position[1],
                                                                  params_.gps.position[2]);
    FixMode mode = fixModeFromString(params_.gps.fix);
    double dropout = params_.gps.dropout_probability;
    double multipath = 0.0, multipath_tau = 1.0;
    if (const GpsZone* z = field_->gpsZoneAt(s.front.x, s.front.y)) {
      mode = std::max(mode, fixModeFromString(z->fix));
      dropout = std::max(dropout, z->dropout_probability);
      multipath = z->multipath_std;
      multipath_tau = z->multipath_time_constant;
    }
    GpsSample g;
    if (gps_->sample(t, antenna, mode, dropout, g, multipath, multipath_tau)) pushBounded(gps_q_, std::move(g), 10000);
  }
  if (due(t, next_dstat_ns_, params_.drive_status_rate)) {
    DriveControllerStatus st = drive_ctrl_->status();
    st.stamp_ns = t;
    // The firmware reads its interrupt-driven counters when it sends the status.
    st.encoder_left_ticks = drive_->encoderTicksLeft();
    st.encoder_right_ticks = drive_->encoderTicksRight();
    pushBounded(dstat_q_, std::move(st), 10000);
  }
  if (due(t, next_mstat_ns_, params_.manipulator_status_rate)) {
    ManipulatorControllerStatus st = manip_ctrl_->status();
    st.stamp_ns = t;
    pushBounded(mstat_q_, std::move(st), 10000);
  }
  if (renderer_ && due(t, next_cam_ns_, params_.camera.rate))
    pushBounded(cam_q_, renderer_->render(*field_, baseInMap(), t), 4);
}

std::vector<ImuSample> World::drainImu() { return drain(imu_q_); }
std::vector<GpsSample> World::drainGps() { return drain(gps_q_); }
std::vector<DriveControllerStatus> World::drainDriveStatus() { return drain(dstat_q_); }
std::vector<ManipulatorControllerStatus> World::drainManipulatorStatus() { return drain(mstat_q_); }
std::vector<StereoFrame> World::drainCameraFrames() { return drain(cam_q_); }
std::vector<PickEvent> World::drainPickEvents() { return pick_->drainEvents(); }

RoverTruth World::truth() const {
  RoverTruth t;
  t.stamp_ns = time_ns_;
  t.drive = drive_->state();
  t.base_in_map = baseInMap();
  t.base_velocity = velocity_;
  t.horizontal_position = manip_->horizontalPosition();
  t.vertical_position = manip_->verticalPosition();
  double ny, nz;
  manip_->nozzle(ny, nz);
  const auto& b = params_.manipulator.base_position;
  t.nozzle_in_map = t.base_in_map * Eigen::Vector3d(b[0], b[1] + ny, b[2] + nz);
  t.suction = manip_->suction();
  t.encoder_left_ticks = drive_->encoderTicksLeft();
  t.encoder_right_ticks = drive_->encoderTicksRight();
  t.ground_zone = field_->groundZoneName(t.drive.front.x, t.drive.front.y);
  FixMode mode = fixModeFromString(params_.gps.fix);
  double dropout = params_.gps.dropout_probability;
  if (const GpsZone* z = field_->gpsZoneAt(t.drive.front.x, t.drive.front.y)) {
    mode = std::max(mode, fixModeFromString(z->fix));
    dropout = std::max(dropout, z->dropout_probability);
  }
  t.gps_fix = mode;
  t.gps_outage = !params_.gps.enabled || mode == FixMode::kNone || dropout >= 1.0;
  return t;
}

}  // namespace sim
}  // namespace cotton_rover
