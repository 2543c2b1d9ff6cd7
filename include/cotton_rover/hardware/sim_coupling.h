#pragma once
/// @file sim_coupling.h
/// Wires the fake Arduinos (emulators.h) to the field simulator (sim::World) through the
/// World's external-controller hooks, so the firmware logic, not the World's own firmware
/// models, drives the simulated hardware.  The only file of cotton_rover_hardware that needs the
/// simulator (Eigen, OpenCV, GeographicLib via sim/world.h).
///
/// Adapters (the sim structs do not carry pin levels):
///  - drive outputs: servo pulse widths -> DriveActuatorInputs.throttle (0..1 over idle..full)
///    and .swashplate (-1..1 over neutral -/+ span, sign per swash_reverse, dead-band mapping
///    already applied by the firmware), relay -1/0/+1 -> relay_right / relay_left;
///  - drive inputs: DriveSensorReadings -> DriveInputs (encoder counts since the emulator's boot;
///    the pot reading is, by default, re-expressed in the firmware's calibration, because the
///    World's default pot gain (300 counts/rad) differs from the one the firmware assumes
///    (1.96 mrad/count = 510 counts/rad); with rescale_pot = false counts pass through raw and
///    the World's drive/pot parameters must match the firmware's);
///  - manipulator: cumulative signed STEP pulses and the vacuum / brush outputs ->
///    ManipulatorActuatorInputs; ManipulatorSwitches -> firmware::Switches (same fields).

#include <cstdint>

#include "cotton_rover/hardware/emulators.h"
#include "cotton_rover/sim/world.h"

namespace cotton_rover {
namespace hardware {

/// Settings of the emulated hardware.
struct EmulatedHardwareConfig {
  firmware::DriveConfig drive;
  firmware::ManipulatorConfig manipulator;
  bool rescale_pot = true;  ///< map the World's pot calibration onto the firmware's
  bool drive_enabled = true;        ///< emulate the drive controller (else the World's model)
  bool manipulator_enabled = true;  ///< emulate the manipulator controller
};

/// Firmware drive outputs -> the World's actuator inputs.
sim::DriveActuatorInputs driveActuatorsFromOutputs(const firmware::DriveOutputs& out,
                                                   const firmware::DriveConfig& cfg);
/// Pot counts of the World's pot -> the counts the firmware's calibration expects (0..1023).
uint16_t potCountsForFirmware(int world_counts, const sim::PotParams& world_pot,
                              const firmware::ArticulationConfig& fw);
/// The World's switch levels -> firmware::Switches.
firmware::Switches switchesFromSim(const sim::ManipulatorSwitches& sw);

/// Both emulators attached to one World.  Each step(): sample the World's sensors, run both
/// emulators up to the World's current time (1 ms resolution), apply their outputs, then
/// World::step().  Serial bytes go through drive() / manipulator() (receive / takeOutput), e.g.
/// to PtyPairs.
class EmulatedHardware {
 public:
  /// Switches @p world to external controllers; @p world must outlive this object.
  explicit EmulatedHardware(sim::World& world, const EmulatedHardwareConfig& config = EmulatedHardwareConfig());
  EmulatedHardware(const EmulatedHardware&) = delete;
  EmulatedHardware& operator=(const EmulatedHardware&) = delete;

  /// One World step with the emulators in the loop.
  void step();
  /// Steps until the World's time reaches @p seconds (whole steps).
  void advanceTo(double seconds);
  /// E-stop loop open (both controllers).
  void setEstop(bool active);

  DriveEmulator& drive() { return drive_; }
  ManipulatorEmulator& manipulator() { return manip_; }
  sim::World& world() { return world_; }
  /// Emulator millis() now.
  uint32_t millis() const;

 private:
  void runEmulators();

  sim::World& world_;
  EmulatedHardwareConfig cfg_;
  DriveEmulator drive_;
  ManipulatorEmulator manip_;
  int64_t boot_ns_;
  int32_t ticks0_left_, ticks0_right_;
  bool estop_ = false;
};

}  // namespace hardware
}  // namespace cotton_rover
