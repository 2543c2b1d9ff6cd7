// Same seed and inputs -> bit-identical outputs; another seed -> different outputs.
#include <gtest/gtest.h>

#include <cstring>

#include "cotton_rover/sim/world.h"

using namespace cotton_rover::sim;

namespace {
struct Hash {
  uint64_t h = 1469598103934665603ULL;
  void bytes(const void* p, size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ULL;
  }
  template <class T>
  void pod(const T& v) { bytes(&v, sizeof(v)); }
  void vec(const Eigen::Vector3d& v) { bytes(v.data(), 3 * sizeof(double)); }
};

uint64_t runScenario(int seed, bool push_back = false) {
  WorldParams wp;
  wp.seed = seed;
  wp.camera.width = 320;
  wp.camera.height = 180;
  wp.camera.fx = wp.camera.fy = 175.0;
  wp.camera.cx = 160.0;
  wp.camera.cy = 90.0;
  wp.camera.labels = true;
  GroundZone wet;
  wet.name = "wet";
  wet.polygon = {4.0, -5.0, 30.0, 5.0};
  wet.ground.slip_longitudinal = 0.2;
  wet.ground.slip_lateral = 0.3;
  wet.ground.slip_yaw = 0.2;
  wp.ground_zones = {wet};
  GpsZone fl;
  fl.name = "float";
  fl.polygon = {0.0, -5.0, 3.0, 5.0};
  fl.dropout_probability = 0.2;
  wp.gps_zones = {fl};
  wp.start_pose = {-1.0, 0.0, 0.0};
  if (push_back) {  // issue 16's fields that push back and the slow hydraulics, all on
    wp.field.slope.cross_slope = 0.05;
    wp.field.slope.drift_gain = 0.15;
    wp.field.ruts.rate = 1.0;
    wp.field.ruts.heading_std = 0.02;
    wp.field.ruts.lateral_std = 0.02;
    wp.field.row_slip_std = 0.03;
    wp.gps_zones[0].multipath_std = 0.1;
    wp.drive.relay_delay = 0.15;
    wp.drive.pot_time_constant = 0.05;
    wp.drive_controller.min_off_time = 0.1;
    wp.drive_controller.articulation_queue = 8;
  }
  World w(wp);
  Hash h;
  ManipulatorCommandInput home;
  home.action = ManipulatorCommandInput::kHome;
  w.setManipulatorCommand(home);
  for (int i = 0; i < 300; ++i) {  // 15 s
    DriveCommandInput c;
    c.enable = true;
    c.throttle = 1.0;
    c.swashplate = 0.8;
    c.articulation = 0.3 * std::sin(i * 0.05);
    w.setDriveCommand(c);
    ManipulatorCommandInput m;
    m.vacuum = true;
    m.brush = true;
    w.setManipulatorCommand(m);
    w.advance(0.05);
    for (const auto& s : w.drainImu()) {
      h.pod(s.stamp_ns);
      h.vec(s.angular_velocity);
      h.vec(s.linear_acceleration);
      h.bytes(s.orientation.coeffs().data(), 4 * sizeof(double));
    }
    for (const auto& s : w.drainGps()) {
      h.pod(s.stamp_ns);
      h.pod(s.latitude);
      h.pod(s.longitude);
      h.pod(s.altitude);
    }
    for (const auto& s : w.drainDriveStatus()) {
      h.pod(s.encoder_left_ticks);
      h.pod(s.articulation);
      h.pod(s.speed);
    }
    for (const auto& s : w.drainManipulatorStatus()) h.pod(s.vertical_position_steps);
    for (const auto& f : w.drainCameraFrames()) {
      h.bytes(f.left.data, f.left.total() * f.left.elemSize());
      h.bytes(f.right.data, f.right.total() * f.right.elemSize());
      for (const auto& l : f.left_labels) h.pod(l.boll_id);
    }
  }
  const RoverTruth t = w.truth();
  h.pod(t.drive.front.x);
  h.pod(t.drive.front.y);
  h.pod(t.drive.front.yaw);
  for (const auto& b : w.field().bolls()) h.vec(b.position);
  return h.h;
}
}  // namespace

TEST(Determinism, SameSeedReplaysBitIdentically) {
  const uint64_t a = runScenario(42);
  const uint64_t b = runScenario(42);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, runScenario(43));
}

TEST(Determinism, FieldsThatPushBackReplayWithTheSeed) {
  const uint64_t a = runScenario(42, true);
  EXPECT_EQ(a, runScenario(42, true));
  EXPECT_NE(a, runScenario(43, true));
  EXPECT_NE(a, runScenario(42, false));
}
