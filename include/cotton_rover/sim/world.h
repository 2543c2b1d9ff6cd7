#pragma once
/// @file world.h
/// The simulated world: field + rover (drive, articulation, manipulator) + sensors, advanced in
/// fixed steps with time passed in (no wall clock).  Commands go in through the firmware models
/// (or raw actuator inputs when an external firmware emulator drives the hardware); sensor
/// outputs are timestamped plain structs queued until the caller drains them.  Same seed and the
/// same inputs give bit-identical outputs.

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "cotton_rover/common/params.h"
#include "cotton_rover/sim/camera.h"
#include "cotton_rover/sim/drive.h"
#include "cotton_rover/sim/drive_controller.h"
#include "cotton_rover/sim/field.h"
#include "cotton_rover/sim/manipulator.h"
#include "cotton_rover/sim/picking.h"
#include "cotton_rover/sim/sensors.h"

namespace cotton_rover {
namespace sim {

/// Everything a scenario sets.  Zones are lists (`ground_zones/<i>/...`, `gps_zones/<i>/...`) and
/// are loaded by loadWorldParams(), not by visit().
struct WorldParams {
  int seed = 1;
  double step = 0.005;               ///< [s] physics step
  bool noise = true;                 ///< false = every sensor noise and bias off
  std::vector<double> start_pose{-3.0, 0.0, 0.0};  ///< base_link [x, y, yaw] in map
  double start_articulation = 0.0;   ///< [rad]
  double drive_status_rate = 20.0;   ///< [Hz] DriveStatus (encoder ticks) output
  double manipulator_status_rate = 20.0;  ///< [Hz]
  FieldParams field;
  std::vector<GroundZone> ground_zones;
  std::vector<GpsZone> gps_zones;
  DriveParams drive;
  DriveControllerParams drive_controller;
  ManipulatorParams manipulator;
  PickParams pick;
  ImuParams imu1;
  ImuParams imu2;
  GpsParams gps;
  CameraParams camera;

  WorldParams() {
    imu2.frame_id = "imu2_link";
    imu2.position = {0.08, 0.0, 1.32};
  }

  template <class V>
  void visit(V& v) {
    v.integer("seed", seed, 0, 2147483647, "", "random seed: same seed, same run");
    v.number("step", step, 0.0005, 0.05, "s", "physics step");
    v.flag("noise", noise, "sensor noise and biases on");
    v.numbers("start_pose", start_pose, 3, -1e5, 1e5, "m, m, rad", "base_link [x, y, yaw] in map at t = 0");
    v.number("start_articulation", start_articulation, -1.4, 1.4, "rad", "articulation at t = 0");
    v.number("drive_status_rate", drive_status_rate, 1.0, 500.0, "Hz", "drive status (encoders) rate (estimate)");
    v.number("manipulator_status_rate", manipulator_status_rate, 1.0, 500.0, "Hz", "manipulator status rate");
    v.group("field", field);
    v.group("drive", drive);
    v.group("drive_controller", drive_controller);
    v.group("manipulator", manipulator);
    v.group("pick", pick);
    v.group("imu1", imu1);
    v.group("imu2", imu2);
    v.group("gps", gps);
    v.group("camera", camera);
  }
  /// Range checks plus zone checks.
  std::vector<std::string> validate() const;
};

/// Fill `params` from `reader` (keys `prefix + ...`), including the zone lists; returns every
/// missing or bad key.
std::vector<std::string> loadWorldParams(const common::ParamReader& reader, WorldParams& params,
                                         const std::string& prefix = "");

/// Ground truth of the rover at the current time.
struct RoverTruth {
  int64_t stamp_ns = 0;
  DriveState drive;                      ///< poses of both halves, speeds, hydraulics
  Eigen::Isometry3d base_in_map = Eigen::Isometry3d::Identity();  ///< base_link (3-D, with roll/pitch)
  Eigen::Vector3d base_velocity = Eigen::Vector3d::Zero();        ///< map [m/s]
  double horizontal_position = 0.0;      ///< manipulator true axis positions [m]
  double vertical_position = 0.0;
  Eigen::Vector3d nozzle_in_map = Eigen::Vector3d::Zero();
  double suction = 0.0;                  ///< 0..1
  int32_t encoder_left_ticks = 0, encoder_right_ticks = 0;
  std::string ground_zone;               ///< "" = default ground
  FixMode gps_fix = FixMode::kRtkFixed;
  bool gps_outage = false;               ///< no fix can come here (fix none, dropout 1, GPS off)
};

/// Raw sensor readings an external drive-firmware emulator needs.
struct DriveSensorReadings {
  int pot_counts = 512;
  int32_t encoder_left_ticks = 0;
  int32_t encoder_right_ticks = 0;
};

/// The world.
class World {
 public:
  /// Throws std::invalid_argument listing every bad parameter.
  explicit World(const WorldParams& params);
  ~World();

  // -- time
  int64_t timeNs() const { return time_ns_; }
  double time() const { return time_ns_ * 1e-9; }
  int64_t stepNs() const { return step_ns_; }
  /// One fixed step.
  void step();
  /// Whole steps covering `seconds` (rounded to the nearest step).
  void advance(double seconds);

  // -- commands through the firmware models (stamped with the current time)
  void setDriveCommand(const DriveCommandInput& cmd);
  void setManipulatorCommand(const ManipulatorCommandInput& cmd);
  void setEstop(bool active);

  // -- hooks for external firmware emulators: bypass a firmware model and drive the hardware
  void useExternalDriveController(bool on) { external_drive_ = on; }
  void setDriveActuators(const DriveActuatorInputs& in) { drive_in_ = in; }
  DriveSensorReadings driveSensors();
  void useExternalManipulatorController(bool on) { external_manip_ = on; }
  void setManipulatorActuators(const ManipulatorActuatorInputs& in) { manip_in_ = in; }
  /// Switch levels as wired to the manipulator controller, the hose beam-break sensor included.
  ManipulatorSwitches manipulatorSwitches() const;

  // -- outputs, oldest first; each drain empties its queue
  std::vector<ImuSample> drainImu();  ///< both IMUs, frame_id tells which
  std::vector<GpsSample> drainGps();
  std::vector<DriveControllerStatus> drainDriveStatus();
  std::vector<ManipulatorControllerStatus> drainManipulatorStatus();
  std::vector<StereoFrame> drainCameraFrames();
  std::vector<PickEvent> drainPickEvents();

  // -- ground truth
  RoverTruth truth() const;
  const Field& field() const { return *field_; }
  Field& mutableField() { return *field_; }
  const GeodeticFrame& geodetic() const { return *geo_; }
  const WorldParams& params() const { return params_; }
  const StereoRenderer* renderer() const { return renderer_.get(); }
  const DrivePhysics& drive() const { return *drive_; }
  const ManipulatorPhysics& manipulator() const { return *manip_; }
  /// Teleport the rover (tests); velocities are kept.
  void setPose(const common::Pose2D& front, double articulation);

 private:
  void sampleSensors();
  Eigen::Isometry3d baseInMap() const;

  WorldParams params_;
  int64_t time_ns_ = 0;
  int64_t step_ns_ = 0;
  std::unique_ptr<Field> field_;
  std::unique_ptr<GeodeticFrame> geo_;
  std::unique_ptr<DrivePhysics> drive_;
  std::unique_ptr<DriveControllerModel> drive_ctrl_;
  std::unique_ptr<ManipulatorPhysics> manip_;
  std::unique_ptr<ManipulatorControllerModel> manip_ctrl_;
  std::unique_ptr<PickModel> pick_;
  std::vector<std::pair<int64_t, int64_t>> hose_pulses_;  ///< beam interrupted over [first, second) [ns]
  std::unique_ptr<ImuModel> imu1_, imu2_;
  std::unique_ptr<GpsModel> gps_;
  std::unique_ptr<StereoRenderer> renderer_;
  Rng pot_rng_;
  bool external_drive_ = false, external_manip_ = false;
  DriveActuatorInputs drive_in_;
  ManipulatorActuatorInputs manip_in_;
  int64_t next_ctrl_ns_ = 0, next_imu1_ns_ = 0, next_imu2_ns_ = 0, next_gps_ns_ = 0, next_cam_ns_ = 0,
          next_dstat_ns_ = 0, next_mstat_ns_ = 0;
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero(), accel_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_ = Eigen::Vector3d::Zero(), alpha_ = Eigen::Vector3d::Zero();
  std::deque<ImuSample> imu_q_;
  std::deque<GpsSample> gps_q_;
  std::deque<DriveControllerStatus> dstat_q_;
  std::deque<ManipulatorControllerStatus> mstat_q_;
  std::deque<StereoFrame> cam_q_;
};

}  // namespace sim
}  // namespace cotton_rover
