// replay_bag: re-run the ROS-free cores offline over a recorded bag (see docs/replay.md).
//
//   replay_bag BAG|RUN_DIR [BAG...] --out NEW.bag [--stack localization|perception|harvest]
//       localization: [--config FILE] [--imu TOPIC]... [--odom TOPIC] [--gps TOPIC]
//                     [--static-tf "parent child x y z roll pitch yaw"]...
//       perception:   [--config FILE] [--left TOPIC] [--right TOPIC]
//       harvest:      the localization options, [--detector-config FILE] [--harvest-config FILE]
#include <iostream>
#include <string>
#include <vector>

#include "replay_run.h"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  return cotton_rover::replay::runReplay(args, std::cout, std::cerr);
}
