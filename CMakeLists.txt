cmake_minimum_required(VERSION 3.10)
project(cotton_rover)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  diagnostic_msgs
  geometry_msgs
  message_generation
  nav_msgs
  roscpp
  sensor_msgs
  std_msgs
  tf2
  tf2_ros
)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)

add_message_files(FILES
  BollDetection.msg
  BollDetectionArray.msg
  BollTruth.msg
  BollTruthArray.msg
  DriveCommand.msg
  DriveStatus.msg
  HarvestState.msg
  LinkStatus.msg
  ManipulatorCommand.msg
  ManipulatorStatus.msg
  ModelParameters.msg
  NavigationCommand.msg
  NavigationStatus.msg
  StateMachineStructure.msg
)
generate_messages(DEPENDENCIES geometry_msgs sensor_msgs std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_common ${PROJECT_NAME}_config ${PROJECT_NAME}_fake
            ${PROJECT_NAME}_protocol
  CATKIN_DEPENDS diagnostic_msgs geometry_msgs message_runtime nav_msgs roscpp sensor_msgs
                 std_msgs tf2 tf2_ros
  DEPENDS EIGEN3
)

include_directories(include ${EIGEN3_INCLUDE_DIRS})
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

# The developer scripts (setup, test, demo) run from the source tree and are not installed.
#catkin_lint: ignore uninstalled_script

# ---------------------------------------------------------------- core libraries (ROS-free)
# common: parameter convention, articulated-vehicle kinematics
add_library(${PROJECT_NAME}_common
  src/common/articulated_kinematics.cpp
  src/common/params.cpp
)

# config: YAML parameter reader for tests and offline tools (yaml-cpp)
add_library(${PROJECT_NAME}_config
  src/common/yaml_param_reader.cpp
)
target_link_libraries(${PROJECT_NAME}_config ${PROJECT_NAME}_common ${YAML_CPP_LIBRARIES})

# fake: topic-level stand-in for the drive controller + the foundation demo
add_library(${PROJECT_NAME}_fake
  src/fake/drive_demo.cpp
  src/fake/fake_drive.cpp
)
target_link_libraries(${PROJECT_NAME}_fake ${PROJECT_NAME}_common)

# protocol: framed serial protocol shared with the Arduino firmware (no std library, no heap)
add_library(${PROJECT_NAME}_protocol
  src/protocol/crc16.cpp
  src/protocol/frame.cpp
  src/protocol/messages.cpp
)

# firmware_logic: the firmware's control logic (plain C++ from firmware/common), for host tests
# and the fake Arduinos
add_library(${PROJECT_NAME}_firmware_logic
  firmware/common/articulation_controller.cpp
  firmware/common/drive_core.cpp
  firmware/common/link_handler.cpp
  firmware/common/manipulator_core.cpp
  firmware/common/stepper_axis.cpp
)
target_include_directories(${PROJECT_NAME}_firmware_logic PUBLIC firmware/common)
target_link_libraries(${PROJECT_NAME}_firmware_logic ${PROJECT_NAME}_protocol)

# ---------------------------------------------------------------- nodes (thin ROS wrappers)
add_executable(fake_hardware src/nodes/fake_hardware_node.cpp)
target_link_libraries(fake_hardware ${PROJECT_NAME}_fake ${catkin_LIBRARIES})
add_dependencies(fake_hardware ${PROJECT_NAME}_generate_messages_cpp)

add_executable(demo_drive src/nodes/demo_drive_node.cpp)
target_link_libraries(demo_drive ${PROJECT_NAME}_fake ${catkin_LIBRARIES})
add_dependencies(demo_drive ${PROJECT_NAME}_generate_messages_cpp)

# ---------------------------------------------------------------- install
install(TARGETS ${PROJECT_NAME}_common ${PROJECT_NAME}_config ${PROJECT_NAME}_fake
                ${PROJECT_NAME}_firmware_logic ${PROJECT_NAME}_protocol
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
install(TARGETS demo_drive fake_hardware
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)
install(DIRECTORY config launch urdf
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

# ---------------------------------------------------------------- tests
if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  find_package(rostest REQUIRED)

  # Every launch file parses and names only existing packages and files.
  roslaunch_add_file_check(launch IGNORE_UNSET_ARGS)

  # Unit tests: gtest, no roscore.  COTTON_ROVER_SOURCE_DIR lets them find config/.
  catkin_add_gtest(test_common
    test/unit/test_articulated_kinematics.cpp
    test/unit/test_params.cpp
  )
  target_link_libraries(test_common ${PROJECT_NAME}_common GTest::gtest_main)

  catkin_add_gtest(test_fake
    test/unit/test_fake_drive.cpp
  )
  target_link_libraries(test_fake ${PROJECT_NAME}_fake GTest::gtest_main)

  catkin_add_gtest(test_configs
    test/unit/test_configs.cpp
  )
  target_link_libraries(test_configs ${PROJECT_NAME}_config ${PROJECT_NAME}_fake GTest::gtest_main)
  target_compile_definitions(test_configs PRIVATE
    COTTON_ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  catkin_add_gtest(test_protocol
    test/unit/test_protocol_messages.cpp
    test/unit/test_protocol_parser.cpp
  )
  target_link_libraries(test_protocol ${PROJECT_NAME}_protocol GTest::gtest_main)

  catkin_add_gtest(test_firmware
    test/unit/test_firmware_drive.cpp
    test/unit/test_firmware_manipulator.cpp
  )
  target_link_libraries(test_firmware ${PROJECT_NAME}_firmware_logic GTest::gtest_main)

  # rostests: node wiring on a private roscore.
  add_rostest_gtest(test_model_tf test/rostest/model_tf.test test/rostest/test_model_tf.cpp)
  target_link_libraries(test_model_tf ${catkin_LIBRARIES})

  add_rostest_gtest(test_sim_wiring test/rostest/sim_wiring.test test/rostest/test_sim_wiring.cpp)
  target_link_libraries(test_sim_wiring ${catkin_LIBRARIES})
  add_dependencies(test_sim_wiring ${PROJECT_NAME}_generate_messages_cpp fake_hardware)

  add_rostest_gtest(test_bad_params test/rostest/bad_params.test test/rostest/test_bad_params.cpp)
  target_link_libraries(test_bad_params ${catkin_LIBRARIES})
  target_compile_definitions(test_bad_params PRIVATE
    COTTON_ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_bad_params fake_hardware)

  add_rostest_gtest(test_replay_bag test/rostest/replay_bag.test test/rostest/test_replay_bag.cpp)
  target_link_libraries(test_replay_bag ${catkin_LIBRARIES})
endif()
