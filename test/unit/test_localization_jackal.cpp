// Real data: the Jackal bag of robot_localization's test_ekf_localization_node_bag2, run through
// our filter in the equivalent configuration (config/localization_jackal.yaml) with the same
// replay code as `evaluate localization`.  robot_localization's own test accepts a final
// position within 0.1383 m of (1.0206, 3.4292, 0.7419); so do we.
#include <gtest/gtest.h>

#include <cmath>

#include "cotton_rover/common/yaml_param_reader.h"
#include "cotton_rover/localization/bag_replay.h"

using namespace cotton_rover::localization;

#ifndef COTTON_ROVER_SOURCE_DIR
#error "COTTON_ROVER_SOURCE_DIR must point at the repository"
#endif

namespace {
const std::string kRoot = COTTON_ROVER_SOURCE_DIR;
}

TEST(LocalizationJackal, FinalPositionAgreesWithRobotLocalization) {
  const auto reader =
      cotton_rover::common::YamlParamReader::fromFile(kRoot + "/config/localization_jackal.yaml");
  LocalizationParams params;
  const auto errors = cotton_rover::common::loadParams(reader, params);
  ASSERT_TRUE(errors.empty()) << cotton_rover::common::joinErrors(errors);

  Replayer replayer(params);
  const long n = replayBag(kRoot + "/test/data/jackal_test2.bag", topicsFromParams(params),
                           replayer);
  EXPECT_EQ(n, 6121);
  EXPECT_EQ(replayer.filter().monitor(SensorId::kImu0).accepted(), 3061);
  EXPECT_EQ(replayer.filter().monitor(SensorId::kOdom0).accepted(), 3060);

  const StateVector& x = replayer.filter().local().state();
  ASSERT_TRUE(std::isfinite(x.sum()));
  const Eigen::Vector3d reference(1.0206, 3.4292, 0.7419);
  const double distance = (x.segment<3>(kX) - reference).norm();
  std::cout << "[ jackal   ] final (" << x(kX) << ", " << x(kY) << ", " << x(kZ)
            << "), distance to robot_localization's reference " << distance << " m\n";
  EXPECT_LT(distance, 0.1383);
}
