// Fake Arduinos <-> sim::World external-controller hooks.
#include "cotton_rover/hardware/sim_coupling.h"

#include <cmath>

namespace cotton_rover {
namespace hardware {

sim::DriveActuatorInputs driveActuatorsFromOutputs(const firmware::DriveOutputs& out,
                                                   const firmware::DriveConfig& cfg) {
  sim::DriveActuatorInputs in;
  const double span = static_cast<double>(cfg.throttle_full_us) - cfg.throttle_idle_us;
  in.throttle = span > 0 ? (static_cast<double>(out.throttle_us) - cfg.throttle_idle_us) / span : 0.0;
  if (in.throttle < 0.0) in.throttle = 0.0;
  if (in.throttle > 1.0) in.throttle = 1.0;
  double swash = cfg.swash_span_us > 0
                     ? (static_cast<double>(out.swash_us) - cfg.swash_neutral_us) / cfg.swash_span_us
                     : 0.0;
  if (cfg.swash_reverse) swash = -swash;  // the servo is mounted reversed: undo for the physics
  in.swashplate = swash < -1.0 ? -1.0 : swash > 1.0 ? 1.0 : swash;
  in.relay_left = out.relay > 0;
  in.relay_right = out.relay < 0;
  return in;
}

uint16_t potCountsForFirmware(int world_counts, const sim::PotParams& world_pot,
                              const firmware::ArticulationConfig& fw) {
  const double angle = (world_counts - world_pot.centre_counts) / world_pot.counts_per_rad;  // [rad]
  const double counts_per_rad = 1000.0 * 100.0 / fw.mrad_per_100_counts;
  const double c = std::round(fw.adc_center + angle * counts_per_rad);
  return static_cast<uint16_t>(c < 0.0 ? 0.0 : c > 1023.0 ? 1023.0 : c);
}

firmware::Switches switchesFromSim(const sim::ManipulatorSwitches& sw) {
  firmware::Switches s;
  s.horizontal_home = sw.horizontal_home;
  s.horizontal_end = sw.horizontal_end;
  s.vertical_home = sw.vertical_home;
  s.vertical_end = sw.vertical_end;
  s.hose_beam_blocked = sw.hose_beam_blocked;
  return s;
}

EmulatedHardware::EmulatedHardware(sim::World& world, const EmulatedHardwareConfig& config)
    : world_(world),
      cfg_(config),
      drive_(config.drive),
      manip_(config.manipulator),
      boot_ns_(world.timeNs()) {
  world_.useExternalDriveController(cfg_.drive_enabled);
  world_.useExternalManipulatorController(cfg_.manipulator_enabled);
  const sim::DriveSensorReadings r = world_.driveSensors();
  ticks0_left_ = r.encoder_left_ticks;  // the firmware counts from its boot
  ticks0_right_ = r.encoder_right_ticks;
}

uint32_t EmulatedHardware::millis() const {
  return static_cast<uint32_t>((world_.timeNs() - boot_ns_) / 1000000);
}

void EmulatedHardware::runEmulators() {
  const uint32_t now_ms = millis();
  if (cfg_.drive_enabled) {
    const sim::DriveSensorReadings r = world_.driveSensors();
    firmware::DriveInputs in;
    in.articulation_adc = cfg_.rescale_pot
                              ? potCountsForFirmware(r.pot_counts, world_.params().drive.pot,
                                                     cfg_.drive.articulation)
                              : static_cast<uint16_t>(r.pot_counts < 0 ? 0 : r.pot_counts > 1023 ? 1023 : r.pot_counts);
    in.estop = estop_;
    in.encoder_left = r.encoder_left_ticks - ticks0_left_;
    in.encoder_right = r.encoder_right_ticks - ticks0_right_;
    drive_.setInputs(in);
    drive_.runUntil(now_ms);
    world_.setDriveActuators(driveActuatorsFromOutputs(drive_.outputs(), cfg_.drive));
  }
  if (cfg_.manipulator_enabled) {
    manip_.setSwitches(switchesFromSim(world_.manipulatorSwitches()));
    manip_.setEstop(estop_);
    manip_.runUntil(now_ms);
    sim::ManipulatorActuatorInputs a;
    a.horizontal_steps = manip_.horizontalPulses();
    a.vertical_steps = manip_.verticalPulses();
    a.vacuum = manip_.vacuum();
    a.brush = manip_.brush();
    world_.setManipulatorActuators(a);
  }
}

void EmulatedHardware::step() {
  runEmulators();
  world_.step();
}

void EmulatedHardware::advanceTo(double seconds) {
  const int64_t target = static_cast<int64_t>(std::llround(seconds * 1e9));
  while (world_.timeNs() + world_.stepNs() / 2 < target) step();
}

void EmulatedHardware::setEstop(bool active) {
  estop_ = active;
  world_.setEstop(active);
}

}  // namespace hardware
}  // namespace cotton_rover
