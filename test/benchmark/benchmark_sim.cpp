// Simulated-to-wall-clock ratio of the field simulator on one core: the paper field headless
// (no images) and with both cameras rendered at 10 Hz.  A small pure-pursuit driver takes the rover
// along row 0, through an omega turn in the wet east headland and back along row 1.
//
// Usage: benchmark_sim <paper_field.yaml> [headless_seconds] [camera_seconds]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "cotton_rover/common/articulated_kinematics.h"
#include "cotton_rover/sim/world.h"
#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/sim/scenario_file.h"

using namespace cotton_rover;
using namespace cotton_rover::sim;

namespace {
// Row 0 east, omega turn (three arcs of radius r), row 1 west.
std::vector<Eigen::Vector2d> paperPath(const Field& f) {
  std::vector<Eigen::Vector2d> pts;
  const double r = 2.5, sp = f.params().row_spacing, xe = f.rowEnd(0).x();
  for (double x = f.rowStart(0).x() - 3.0; x < xe; x += 0.1) pts.emplace_back(x, 0.0);
  const Eigen::Vector2d c1(xe, r), c3(xe, -sp - r);
  const double d = std::sqrt(4 * r * r - std::pow(0.5 * (c1.y() - c3.y()), 2));
  const Eigen::Vector2d c2(xe + d, 0.5 * (c1.y() + c3.y()));
  auto arc = [&](const Eigen::Vector2d& c, double a0, double a1, int dir) {
    double span = a1 - a0;
    while (dir > 0 && span < 0) span += 2 * M_PI;
    while (dir < 0 && span > 0) span -= 2 * M_PI;
    const int n = static_cast<int>(std::fabs(span) * r / 0.1);
    for (int i = 1; i <= n; ++i) {
      const double a = a0 + span * i / n;
      pts.push_back(c + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
  };
  auto ang = [](const Eigen::Vector2d& v) { return std::atan2(v.y(), v.x()); };
  arc(c1, -M_PI / 2, ang(c2 - c1), +1);
  arc(c2, ang(c1 - c2), ang(c3 - c2), -1);
  arc(c3, ang(c2 - c3), M_PI / 2, +1);
  for (double x = xe; x > f.rowStart(1).x() - 3.0; x -= 0.1) pts.emplace_back(x, -sp);
  return pts;
}

struct Driver {
  std::vector<Eigen::Vector2d> path;
  size_t closest = 0;
  bool done = false;
  DriveCommandInput command(const RoverTruth& t, const common::ArticulatedGeometry& g) {
    const Eigen::Vector2d p(t.drive.front.x, t.drive.front.y);
    for (size_t i = closest; i < std::min(path.size(), closest + 50); ++i)
      if ((path[i] - p).norm() < (path[closest] - p).norm()) closest = i;
    size_t goal = closest;
    while (goal + 1 < path.size() && (path[goal] - p).norm() < 3.0) ++goal;
    done = closest + 2 >= path.size();
    const Eigen::Vector2d d = path[goal] - p;
    const double alpha = common::wrapAngle(std::atan2(d.y(), d.x()) - t.drive.front.yaw);
    const double kappa = 2.0 * std::sin(alpha) / std::max(0.5, d.norm());
    DriveCommandInput c;
    c.enable = !done;
    c.throttle = 1.0;
    c.swashplate = 0.6;
    c.articulation = common::articulationFromCurvature(g, kappa);
    return c;
  }
};

struct Result {
  double sim = 0, wall = 0, distance = 0;
  long frames = 0, imu = 0, gps = 0;
};

Result run(WorldParams p, double seconds, bool camera) {
  p.camera.enabled = camera;
  World w(p);
  Driver drv;
  drv.path = paperPath(w.field());
  Result r;
  const auto t0 = std::chrono::steady_clock::now();
  const int ticks = static_cast<int>(std::lround(seconds * 10));
  for (int i = 0; i < ticks; ++i) {  // 10 Hz control loop, as the paper's best setting
    w.setDriveCommand(drv.command(w.truth(), p.drive.geometry));
    ManipulatorCommandInput keep;
    w.setManipulatorCommand(keep);
    for (int k = 0; k < 2; ++k) {
      w.advance(0.05);
      r.imu += static_cast<long>(w.drainImu().size());
      r.gps += static_cast<long>(w.drainGps().size());
      w.drainDriveStatus();
      w.drainManipulatorStatus();
      r.frames += static_cast<long>(w.drainCameraFrames().size());
    }
  }
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.sim = w.time();
  r.distance = w.truth().drive.distance;
  return r;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s <paper_field.yaml> [headless_seconds=120] [camera_seconds=20]\n", argv[0]);
    return 2;
  }
  cv::setNumThreads(1);  // one core
  WorldParams p;
  const auto errors = loadScenarioFile(argv[1], p);
  if (!errors.empty()) {
    std::fprintf(stderr, "%s\n", common::joinErrors(errors).c_str());
    return 1;
  }
  const double headless_s = argc > 2 ? std::atof(argv[2]) : 120.0;
  const double camera_s = argc > 3 ? std::atof(argv[3]) : 20.0;
  const Result a = run(p, headless_s, false);
  std::printf("headless (no images): %.1f s simulated in %.3f s wall -> %.1fx real time "
              "(%.1f m driven, %ld IMU samples, %ld GPS fixes)\n",
              a.sim, a.wall, a.sim / a.wall, a.distance, a.imu, a.gps);
  const Result b = run(p, camera_s, true);
  std::printf("with stereo %dx%d at %.0f Hz: %.1f s simulated in %.3f s wall -> %.2fx real time "
              "(%ld stereo pairs, %.1f ms per pair incl. physics)\n",
              p.camera.width, p.camera.height, p.camera.rate, b.sim, b.wall, b.sim / b.wall, b.frames,
              1e3 * b.wall / std::max(1L, b.frames));
  const bool ok = a.sim / a.wall >= 20.0 && b.sim / b.wall >= 2.0;
  std::printf("targets (>= 20x headless, >= 2x with images): %s\n", ok ? "met" : "NOT met");
  return ok ? 0 : 1;
}
