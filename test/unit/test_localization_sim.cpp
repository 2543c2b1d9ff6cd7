// The localisation cores in the simulator's paper field (config/scenarios/paper_field.yaml,
// seed 2019, default noise) with the paper's sensor configuration (config/localization.yaml):
// short deterministic runs of the targets (the full figures: benchmark_localization).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/localization/sim_benchmark.h"
#include "cotton_rover/sim/scenario_file.h"

namespace cm = cotton_rover::common;
namespace cs = cotton_rover::sim;
using namespace cotton_rover::localization;

namespace {

const std::string kSource = COTTON_ROVER_SOURCE_DIR;

struct Configs {
  cs::WorldParams world;
  LocalizationParams loc;
  cm::WheelOdometryParams odom;
  Configs() {
    const auto werr = cs::loadScenarioFile(kSource + "/config/scenarios/paper_field.yaml", world);
    EXPECT_TRUE(werr.empty()) << cm::joinErrors(werr);
    auto lerr =
        cm::loadParams(cm::YamlParamReader::fromFile(kSource + "/config/localization.yaml"), loc);
    EXPECT_TRUE(lerr.empty()) << cm::joinErrors(lerr);
    auto oerr = cm::loadParams(
        cm::YamlParamReader::fromFile(kSource + "/config/wheel_odometry.yaml"), odom);
    EXPECT_TRUE(oerr.empty()) << cm::joinErrors(oerr);
  }
};

/// 30 s along row 0 with the steering core on the true pose (~0.39 m/s, stays in the row).
const SimRecording& rowRun() {
  static const SimRecording rec = [] {
    Configs s;
    DriveOptions d;
    d.max_duration = 30.0;
    return recordSimRun(s.world, s.odom, d);
  }();
  return rec;
}

}  // namespace

TEST(LocalizationSim, RecordingIsOrderedAndComplete) {
  const SimRecording& rec = rowRun();
  ASSERT_GT(rec.inputs.size(), 30u * 200u);  // 2 x 100 Hz IMU + 20 Hz odometry + 5 Hz GPS
  for (size_t i = 1; i < rec.inputs.size(); ++i)
    ASSERT_LE(rec.inputs[i - 1].stamp, rec.inputs[i].stamp);
  EXPECT_GT(rec.truth.back().position.x(), 6.0);
  EXPECT_LT(rec.truth.back().position.x(), 18.5);  // still in the row
}

TEST(LocalizationSim, RtkFixGlobalErrorWithin3cmRms) {
  Configs s;
  ReplayOptions o;
  o.score_from = 5.0;
  const ReplayResult r = replayRecording(rowRun(), s.loc, o);
  EXPECT_TRUE(r.all_finite);
  EXPECT_GT(r.rtk_samples, 1000);
  EXPECT_LE(r.rtk_rms, 0.03) << "max " << r.rtk_max;
  EXPECT_EQ(r.rejected[static_cast<int>(SensorId::kGps0)], 0);
}

TEST(LocalizationSim, TenSecondGpsOutageStaysWithinHalfAMetre) {
  Configs s;
  ReplayOptions o;
  o.score_from = 5.0;
  o.outage_start = 15.0;
  o.outage_length = 10.0;
  const ReplayResult r = replayRecording(rowRun(), s.loc, o);
  EXPECT_TRUE(r.all_finite);
  EXPECT_GT(r.outage_max, 0.0);
  EXPECT_LE(r.outage_max, 0.5);
}

// Wet headland (slip_longitudinal 0.15: the encoders over-read by 1/0.85): driving inside it,
// the parameter filter learns the scale; without it the odometry drifts.
TEST(LocalizationSim, ParameterFilterHelpsInTheWetHeadland) {
  Configs s;
  cs::WorldParams w = s.world;
  w.start_pose = {21.0, -6.5, M_PI / 2};
  DriveOptions d;
  d.script = {{45.0, 1.0, 0.45, 0.0}};
  const SimRecording rec = recordSimRun(w, s.odom, d);
  for (const auto& t : rec.truth) ASSERT_EQ(t.ground_zone, "east_headland_wet_grass");
  ReplayOptions o;
  o.score_from = 1.0;
  o.outage_start = 34.0;
  LocalizationParams on = s.loc, off = s.loc;
  on.parameter_estimation.enabled = true;
  off.parameter_estimation.enabled = false;
  const ReplayResult a = replayRecording(rec, on, o);
  const ReplayResult b = replayRecording(rec, off, o);
  EXPECT_NEAR(a.final_scale, 0.85, 0.03);
  EXPECT_LT(a.local_drift, 0.5 * b.local_drift);
  EXPECT_LT(a.outage_max, 0.5 * b.outage_max);
  EXPECT_LE(a.outage_max, 0.2);
}
