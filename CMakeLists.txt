cmake_minimum_required(VERSION 3.10)
project(cotton_rover)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  cv_bridge
  diagnostic_msgs
  diagnostic_updater
  geometry_msgs
  image_transport
  message_filters
  message_generation
  nav_msgs
  rosbag
  roscpp
  roslib
  sensor_msgs
  std_msgs
  std_srvs
  tf2
  tf2_ros
  visualization_msgs
)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS calib3d core dnn imgcodecs imgproc)
# GeographicLib ships no CMake config on Debian; it has a find module here.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)

add_message_files(FILES
  BollDetection.msg
  BollDetectionArray.msg
  BollTruth.msg
  BollTruthArray.msg
  DriveCommand.msg
  DriveStatus.msg
  FakeHardwareOutputs.msg
  HarvestEvent.msg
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
  LIBRARIES ${PROJECT_NAME}_common ${PROJECT_NAME}_config ${PROJECT_NAME}_demo
            ${PROJECT_NAME}_protocol ${PROJECT_NAME}_sim ${PROJECT_NAME}_localization
            ${PROJECT_NAME}_control ${PROJECT_NAME}_hardware ${PROJECT_NAME}_localization_sim
            ${PROJECT_NAME}_eval ${PROJECT_NAME}_perception ${PROJECT_NAME}_task
  CATKIN_DEPENDS cv_bridge diagnostic_msgs diagnostic_updater geometry_msgs image_transport
                 message_filters message_runtime nav_msgs rosbag roscpp roslib sensor_msgs std_msgs
                 std_srvs tf2 tf2_ros visualization_msgs
  DEPENDS EIGEN3 GeographicLib OpenCV
)

include_directories(include ${EIGEN3_INCLUDE_DIRS})
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${GeographicLib_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})

# The developer scripts (setup, test, demo) run from the source tree and are not installed.
#catkin_lint: ignore uninstalled_script

# ---------------------------------------------------------------- core libraries (ROS-free)
# common: parameter convention, articulated-vehicle kinematics
add_library(${PROJECT_NAME}_common
  src/common/articulated_kinematics.cpp
  src/common/fisheye_model.cpp
  src/common/params.cpp
  src/common/wheel_odometry.cpp
)

# config: YAML parameter reader for tests and offline tools (yaml-cpp)
add_library(${PROJECT_NAME}_config
  src/common/yaml_param_reader.cpp
)
target_link_libraries(${PROJECT_NAME}_config ${PROJECT_NAME}_common ${YAML_CPP_LIBRARIES})

# demo: the end-to-end demo's state machine (scripts/demo)
add_library(${PROJECT_NAME}_demo
  src/demo/drive_demo.cpp
  src/demo/harvest_demo.cpp
  src/demo/navigation_demo.cpp
)
target_link_libraries(${PROJECT_NAME}_demo ${PROJECT_NAME}_common ${PROJECT_NAME}_eval)

# sim: the field simulator (field, rover hydraulics, manipulator, sensors, stereo renderer)
add_library(${PROJECT_NAME}_sim
  src/sim/camera.cpp
  src/sim/drive.cpp
  src/sim/drive_controller.cpp
  src/sim/field.cpp
  src/sim/fisheye_view.cpp
  src/sim/manipulator.cpp
  src/sim/picking.cpp
  src/sim/scenario_file.cpp
  src/sim/sensors.cpp
  src/sim/world.cpp
)
target_link_libraries(${PROJECT_NAME}_sim ${PROJECT_NAME}_config ${OpenCV_LIBS}
  ${GeographicLib_LIBRARIES})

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

# hardware: host side of the serial links (ports, ptys, link state, bridges' cores) and the
# fake Arduinos (the firmware's own logic behind a pty)
add_library(${PROJECT_NAME}_hardware
  src/hardware/clock_sync.cpp
  src/hardware/drive_link.cpp
  src/hardware/emulators.cpp
  src/hardware/link.cpp
  src/hardware/manipulator_link.cpp
  src/hardware/pty_pair.cpp
  src/hardware/serial_port.cpp
)
target_link_libraries(${PROJECT_NAME}_hardware ${PROJECT_NAME}_firmware_logic)

# hardware_sim: the fake Arduinos attached to the simulator's actuators and sensors
add_library(${PROJECT_NAME}_hardware_sim
  src/hardware/sim_coupling.cpp
)
target_link_libraries(${PROJECT_NAME}_hardware_sim ${PROJECT_NAME}_hardware ${PROJECT_NAME}_sim)

# localization: 15-state EKF, dual filter (odom + map), navsat transform, parameter filter
add_library(${PROJECT_NAME}_localization
  src/localization/dual_filter.cpp
  src/localization/ekf.cpp
  src/localization/navsat_transform.cpp
  src/localization/parameter_filter.cpp
  src/localization/replay.cpp
  src/localization/sensors.cpp
  src/localization/state.cpp
)
target_link_libraries(${PROJECT_NAME}_localization ${PROJECT_NAME}_common
  ${GeographicLib_LIBRARIES})

# localization_sim: the localisation cores against the simulator's ground truth (benchmark, test)
add_library(${PROJECT_NAME}_localization_sim
  src/localization/sim_benchmark.cpp
  src/localization/sim_inputs.cpp
)
target_link_libraries(${PROJECT_NAME}_localization_sim ${PROJECT_NAME}_localization
  ${PROJECT_NAME}_control ${PROJECT_NAME}_sim ${PROJECT_NAME}_common)

# control: paths, modified pure pursuit, speed PID, creep, the navigator state machine
add_library(${PROJECT_NAME}_control
  src/control/field_path.cpp
  src/control/navigator.cpp
  src/control/path.cpp
  src/control/pose_smoother.cpp
  src/control/pure_pursuit.cpp
  src/control/row_yaw.cpp
  src/control/speed_pid.cpp
)
target_link_libraries(${PROJECT_NAME}_control ${PROJECT_NAME}_common)

# perception: YOLOv3-family detection (OpenCV DNN, letterbox, NMS), stereo 3-D, boll tracker
add_library(${PROJECT_NAME}_perception
  src/perception/boll_perception.cpp
  src/perception/darknet_io.cpp
  src/perception/detection_metrics.cpp
  src/perception/detector.cpp
  src/perception/letterbox.cpp
  src/perception/motion_triangulator.cpp
  src/perception/nms.cpp
  src/perception/row_heading.cpp
  src/perception/stereo.cpp
  src/perception/tracker.cpp
  src/perception/yolo_labels.cpp
)
target_link_libraries(${PROJECT_NAME}_perception ${PROJECT_NAME}_common ${OpenCV_LIBS})

# task: the hand-written task state machine and the harvest behaviour (Algorithm 1)
add_library(${PROJECT_NAME}_task
  src/task/boll_memory.cpp
  src/task/harvest.cpp
  src/task/harvest_crawl.cpp
  src/task/harvest_machine.cpp
  src/task/harvest_states.cpp
  src/task/manipulator_commander.cpp
)
target_link_libraries(${PROJECT_NAME}_task ${PROJECT_NAME}_common)

# eval: controller + simulator in lock-step, path-error statistics (scripts/evaluate navigation),
# the whole harvest in lock-step and the picking table (scripts/evaluate harvest)
add_library(${PROJECT_NAME}_eval
  src/eval/error_stats.cpp
  src/eval/harvest_run.cpp
  src/eval/navigation_run.cpp
  src/eval/navigation_summary.cpp
  src/eval/override_reader.cpp
  src/eval/picking_table.cpp
)
target_link_libraries(${PROJECT_NAME}_eval ${PROJECT_NAME}_config ${PROJECT_NAME}_control
  ${PROJECT_NAME}_perception ${PROJECT_NAME}_sim ${PROJECT_NAME}_task ${PROJECT_NAME}_localization_sim)

# ---------------------------------------------------------------- tools (no roscore)
# scripts/evaluate navigation: the paper's Table 2 from a lock-step run
add_executable(evaluate_navigation src/tools/evaluate_navigation.cpp)
target_link_libraries(evaluate_navigation ${PROJECT_NAME}_config ${PROJECT_NAME}_eval)
target_compile_definitions(evaluate_navigation PRIVATE
  COTTON_ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# scripts/evaluate harvest: the whole harvest in lock-step, the paper's picking table
# (--record DIR: the run as a field run directory, src/tools/harvest_recorder.cpp)
add_executable(evaluate_harvest src/tools/evaluate_harvest.cpp src/tools/harvest_recorder.cpp)
target_link_libraries(evaluate_harvest ${PROJECT_NAME}_config ${PROJECT_NAME}_eval ${PROJECT_NAME}_common
  ${catkin_LIBRARIES})
add_dependencies(evaluate_harvest ${PROJECT_NAME}_generate_messages_cpp)
target_compile_definitions(evaluate_harvest PRIVATE
  COTTON_ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# scripts/evaluate detection: precision / recall / mAP on labelled images; stereo 3-D error
add_executable(evaluate_detection src/tools/evaluate_detection.cpp
  src/tools/evaluate_detection_images.cpp)
target_link_libraries(evaluate_detection ${PROJECT_NAME}_config ${PROJECT_NAME}_perception
  ${PROJECT_NAME}_sim)
target_compile_definitions(evaluate_detection PRIVATE
  COTTON_ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# scripts/benchmark detection: ms per frame of a darknet model through the detector
add_executable(benchmark_detection src/tools/benchmark_detection.cpp)
target_link_libraries(benchmark_detection ${PROJECT_NAME}_config ${PROJECT_NAME}_perception
  ${PROJECT_NAME}_sim)
target_compile_definitions(benchmark_detection PRIVATE
  COTTON_ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# render_dataset: labelled training / evaluation images from the simulator's renderer
add_executable(render_dataset src/tools/render_dataset.cpp)
target_link_libraries(render_dataset ${PROJECT_NAME}_config ${PROJECT_NAME}_sim)

# scripts/evaluate localization: the localisation cores over a bag, as fast as they go
add_executable(evaluate_localization src/tools/evaluate_localization.cpp)
target_link_libraries(evaluate_localization ${PROJECT_NAME}_localization ${PROJECT_NAME}_config
  ${catkin_LIBRARIES})
add_dependencies(evaluate_localization ${PROJECT_NAME}_generate_messages_cpp)

# scripts/replay: the cores over a recorded bag, lock-step, outputs into a new bag (docs/replay.md)
add_library(${PROJECT_NAME}_replay STATIC
  src/tools/replay_harvest.cpp
  src/tools/replay_localization.cpp
  src/tools/replay_perception.cpp
  src/tools/replay_run.cpp
)
target_link_libraries(${PROJECT_NAME}_replay ${PROJECT_NAME}_localization
  ${PROJECT_NAME}_perception ${PROJECT_NAME}_task ${PROJECT_NAME}_config ${catkin_LIBRARIES})
target_compile_definitions(${PROJECT_NAME}_replay PRIVATE
  COTTON_ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(${PROJECT_NAME}_replay ${PROJECT_NAME}_generate_messages_cpp)
add_executable(replay_bag src/tools/replay_bag.cpp)
target_link_libraries(replay_bag ${PROJECT_NAME}_replay)

# benchmark localization: the dual EKF in the simulated paper field against ground truth
add_executable(benchmark_localization src/tools/benchmark_localization.cpp)
target_link_libraries(benchmark_localization ${PROJECT_NAME}_localization_sim
  ${PROJECT_NAME}_config)

# ---------------------------------------------------------------- nodes (thin ROS wrappers)
add_executable(navigation src/nodes/navigation_node.cpp)
target_link_libraries(navigation ${PROJECT_NAME}_control ${catkin_LIBRARIES})
add_dependencies(navigation ${PROJECT_NAME}_generate_messages_cpp)

add_executable(path_recorder src/nodes/path_recorder_node.cpp)
target_link_libraries(path_recorder ${PROJECT_NAME}_control ${catkin_LIBRARIES})
add_dependencies(path_recorder ${PROJECT_NAME}_generate_messages_cpp)

add_executable(localization src/nodes/localization_node.cpp)
target_link_libraries(localization ${PROJECT_NAME}_localization ${PROJECT_NAME}_common
  ${catkin_LIBRARIES})
add_dependencies(localization ${PROJECT_NAME}_generate_messages_cpp)

add_executable(drive_bridge src/nodes/drive_bridge_node.cpp)
target_link_libraries(drive_bridge ${PROJECT_NAME}_common ${PROJECT_NAME}_hardware ${catkin_LIBRARIES})
add_dependencies(drive_bridge ${PROJECT_NAME}_generate_messages_cpp)

add_executable(fake_hardware src/nodes/fake_hardware_node.cpp)
target_link_libraries(fake_hardware ${PROJECT_NAME}_hardware_sim ${catkin_LIBRARIES})
add_dependencies(fake_hardware ${PROJECT_NAME}_generate_messages_cpp)

add_executable(field_sim src/nodes/field_sim_node.cpp)
target_link_libraries(field_sim ${PROJECT_NAME}_sim ${catkin_LIBRARIES})
add_dependencies(field_sim ${PROJECT_NAME}_generate_messages_cpp)

add_executable(manipulator_bridge src/nodes/manipulator_bridge_node.cpp)
target_link_libraries(manipulator_bridge ${PROJECT_NAME}_common ${PROJECT_NAME}_hardware
  ${catkin_LIBRARIES})
add_dependencies(manipulator_bridge ${PROJECT_NAME}_generate_messages_cpp)

add_executable(wheel_odometry src/nodes/wheel_odometry_node.cpp)
target_link_libraries(wheel_odometry ${PROJECT_NAME}_common ${catkin_LIBRARIES})
add_dependencies(wheel_odometry ${PROJECT_NAME}_generate_messages_cpp)

# Benchmark: simulated-to-wall-clock ratio (printed; run by scripts/benchmark)
add_executable(benchmark_sim test/benchmark/benchmark_sim.cpp)
target_link_libraries(benchmark_sim ${PROJECT_NAME}_sim)

add_executable(demo_navigation src/nodes/demo_navigation_node.cpp)
target_link_libraries(demo_navigation ${PROJECT_NAME}_demo ${catkin_LIBRARIES})
add_dependencies(demo_navigation ${PROJECT_NAME}_generate_messages_cpp)

add_executable(boll_detector src/nodes/boll_detector_node.cpp)
target_link_libraries(boll_detector ${PROJECT_NAME}_perception ${catkin_LIBRARIES})
add_dependencies(boll_detector ${PROJECT_NAME}_generate_messages_cpp)

add_executable(harvest src/nodes/harvest_node.cpp)
target_link_libraries(harvest ${PROJECT_NAME}_task ${catkin_LIBRARIES})
add_dependencies(harvest ${PROJECT_NAME}_generate_messages_cpp)

add_executable(demo_harvest src/nodes/demo_harvest_node.cpp)
target_link_libraries(demo_harvest ${PROJECT_NAME}_demo ${catkin_LIBRARIES})
add_dependencies(demo_harvest ${PROJECT_NAME}_generate_messages_cpp)

add_executable(demo_drive src/nodes/demo_drive_node.cpp)
target_link_libraries(demo_drive ${PROJECT_NAME}_demo ${catkin_LIBRARIES})
add_dependencies(demo_drive ${PROJECT_NAME}_generate_messages_cpp)

# ---------------------------------------------------------------- install
install(TARGETS ${PROJECT_NAME}_common ${PROJECT_NAME}_config ${PROJECT_NAME}_control
                ${PROJECT_NAME}_demo ${PROJECT_NAME}_eval ${PROJECT_NAME}_firmware_logic ${PROJECT_NAME}_hardware
                ${PROJECT_NAME}_hardware_sim ${PROJECT_NAME}_localization
                ${PROJECT_NAME}_localization_sim ${PROJECT_NAME}_perception ${PROJECT_NAME}_protocol
                ${PROJECT_NAME}_replay ${PROJECT_NAME}_sim ${PROJECT_NAME}_task
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
install(TARGETS benchmark_detection benchmark_localization benchmark_sim boll_detector demo_drive
                demo_harvest demo_navigation drive_bridge evaluate_detection evaluate_harvest
                evaluate_localization evaluate_navigation fake_hardware field_sim harvest
                localization manipulator_bridge navigation path_recorder render_dataset
                replay_bag wheel_odometry
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)
install(DIRECTORY config launch urdf
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)
# the recorder of launch/include/record.launch (rover.launch record:=true)
catkin_install_python(PROGRAMS scripts/record_run scripts/image_throttle
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

# ---------------------------------------------------------------- tests
if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  find_package(rostest REQUIRED)

  # Every launch file parses and names only existing packages and files.
  # (DISPLAY unset: headless, as CI; operator.launch starts rviz only with a display)
  roslaunch_add_file_check(launch IGNORE_UNSET_ARGS DISPLAY=)

  # Unit tests: gtest, no roscore.  COTTON_ROVER_SOURCE_DIR lets them find config/.
  catkin_add_gtest(test_common
    test/unit/test_articulated_kinematics.cpp
    test/unit/test_params.cpp
    test/unit/test_wheel_odometry.cpp
  )
  target_link_libraries(test_common ${PROJECT_NAME}_common GTest::gtest_main)

  catkin_add_gtest(test_demo
    test/unit/test_drive_demo.cpp
  )
  target_link_libraries(test_demo ${PROJECT_NAME}_demo ${PROJECT_NAME}_sim GTest::gtest_main)
  target_compile_definitions(test_demo PRIVATE COTTON_ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  catkin_add_gtest(test_configs
    test/unit/test_configs.cpp
  )
  target_link_libraries(test_configs ${PROJECT_NAME}_config ${PROJECT_NAME}_control
    ${PROJECT_NAME}_demo ${PROJECT_NAME}_localization ${PROJECT_NAME}_perception ${PROJECT_NAME}_sim
    ${PROJECT_NAME}_task GTest::gtest_main)
  target_compile_definitions(test_configs PRIVATE
    COTTON_ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  catkin_add_gtest(test_sim
    test/unit/test_sim_camera.cpp
    test/unit/test_sim_determinism.cpp
    test/unit/test_sim_drive.cpp
    test/unit/test_sim_drive_controller.cpp
    test/unit/test_sim_encoders.cpp
    test/unit/test_sim_field_effects.cpp
    test/unit/test_sim_manipulator.cpp
    test/unit/test_sim_pick.cpp
    test/unit/test_sim_scenarios.cpp
    test/unit/test_sim_sensors.cpp
  )
  target_link_libraries(test_sim ${PROJECT_NAME}_sim GTest::gtest_main)
  target_compile_definitions(test_sim PRIVATE
    COTTON_ROVER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/config/scenarios")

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

  catkin_add_gtest(test_hardware
    test/unit/test_hardware_clock_sync.cpp
    test/unit/test_hardware_drive.cpp
    test/unit/test_hardware_link.cpp
    test/unit/test_hardware_manipulator.cpp
    test/unit/test_hardware_serial.cpp
  )
  target_link_libraries(test_hardware ${PROJECT_NAME}_hardware GTest::gtest_main)

  catkin_add_gtest(test_hardware_sim
    test/unit/test_hardware_sim.cpp
  )
  target_link_libraries(test_hardware_sim ${PROJECT_NAME}_hardware_sim GTest::gtest_main)
  target_compile_definitions(test_hardware_sim PRIVATE
    COTTON_ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  catkin_add_gtest(test_localization
    test/unit/test_localization_dual.cpp
    test/unit/test_localization_ekf.cpp
    test/unit/test_localization_heading.cpp
    test/unit/test_localization_navsat.cpp
  )
  target_link_libraries(test_localization ${PROJECT_NAME}_localization ${PROJECT_NAME}_config
    GTest::gtest_main)
  target_compile_definitions(test_localization PRIVATE
    COTTON_ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # The Jackal bag against robot_localization's expected final position (rosbag API, no roscore).
  catkin_add_gtest(test_localization_jackal
    test/unit/test_localization_jackal.cpp
  )
  target_link_libraries(test_localization_jackal ${PROJECT_NAME}_localization
    ${PROJECT_NAME}_config ${catkin_LIBRARIES} GTest::gtest_main)
  target_compile_definitions(test_localization_jackal PRIVATE
    COTTON_ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_localization_jackal ${PROJECT_NAME}_generate_messages_cpp)

  # scripts/replay: Jackal final pose = evaluate localization's, byte-identical output bags,
  # perception over a rendered stereo bag, a truncated bag's error.
  catkin_add_gtest(test_replay
    test/unit/test_replay.cpp
  )
  target_link_libraries(test_replay ${PROJECT_NAME}_replay ${PROJECT_NAME}_sim GTest::gtest_main)
  target_compile_definitions(test_replay PRIVATE COTTON_ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_replay ${PROJECT_NAME}_generate_messages_cpp)

  catkin_add_gtest(test_localization_sim
    test/unit/test_localization_sim.cpp
  )
  target_link_libraries(test_localization_sim ${PROJECT_NAME}_localization_sim
    ${PROJECT_NAME}_config GTest::gtest_main)
  target_compile_definitions(test_localization_sim PRIVATE
    COTTON_ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  catkin_add_gtest(test_eval
    test/unit/test_eval_harvest.cpp
    test/unit/test_eval_navigation.cpp
    test/unit/test_eval_picking.cpp
  )
  target_link_libraries(test_eval ${PROJECT_NAME}_config ${PROJECT_NAME}_eval GTest::gtest_main)
  target_compile_definitions(test_eval PRIVATE COTTON_ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  catkin_add_gtest(test_row_heading test/unit/test_row_heading.cpp)
  target_link_libraries(test_row_heading ${PROJECT_NAME}_perception ${PROJECT_NAME}_sim
    GTest::gtest_main)

  catkin_add_gtest(test_perception
    test/unit/test_perception_detector.cpp
    test/unit/test_perception_labels.cpp
    test/unit/test_perception_letterbox.cpp
    test/unit/test_perception_metrics.cpp
    test/unit/test_perception_motion.cpp
    test/unit/test_perception_nms.cpp
    test/unit/test_perception_pipeline.cpp
    test/unit/test_perception_stereo.cpp
    test/unit/test_perception_tracker.cpp
    test/unit/test_perception_yolov3_tiny.cpp
  )
  target_link_libraries(test_perception ${PROJECT_NAME}_perception ${PROJECT_NAME}_sim
    GTest::gtest_main)
  target_compile_definitions(test_perception PRIVATE
    COTTON_ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  catkin_add_gtest(test_task
    test/unit/test_task_boll_memory.cpp
    test/unit/test_task_commander.cpp
    test/unit/test_task_config.cpp
    test/unit/test_task_harvest.cpp
    test/unit/test_task_harvest_loop.cpp
    test/unit/test_task_harvest_safety.cpp
    test/unit/test_task_pick_evidence.cpp
    test/unit/test_task_state_machine.cpp
  )
  target_link_libraries(test_task ${PROJECT_NAME}_config ${PROJECT_NAME}_task GTest::gtest_main)
  target_compile_definitions(test_task PRIVATE COTTON_ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  catkin_add_gtest(test_navigation_conversions
    test/unit/test_navigation_conversions.cpp
  )
  target_link_libraries(test_navigation_conversions ${PROJECT_NAME}_control ${catkin_LIBRARIES}
    GTest::gtest_main)
  add_dependencies(test_navigation_conversions ${PROJECT_NAME}_generate_messages_cpp)

  catkin_add_gtest(test_control
    test/unit/test_control_navigator.cpp
    test/unit/test_control_path.cpp
    test/unit/test_control_pose_smoother.cpp
    test/unit/test_control_pursuit.cpp
    test/unit/test_control_row_yaw.cpp
    test/unit/test_control_speed.cpp
  )
  target_link_libraries(test_control ${PROJECT_NAME}_control GTest::gtest_main)
  target_compile_definitions(test_control PRIVATE
    COTTON_ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # rostests: node wiring on a private roscore.
  add_rostest_gtest(test_model_tf test/rostest/model_tf.test test/rostest/test_model_tf.cpp)
  target_link_libraries(test_model_tf ${catkin_LIBRARIES})

  add_rostest_gtest(test_sim_wiring test/rostest/sim_wiring.test test/rostest/test_sim_wiring.cpp)
  target_link_libraries(test_sim_wiring ${catkin_LIBRARIES})
  add_dependencies(test_sim_wiring ${PROJECT_NAME}_generate_messages_cpp field_sim wheel_odometry)

  add_rostest_gtest(test_bad_params test/rostest/bad_params.test test/rostest/test_bad_params.cpp)
  target_link_libraries(test_bad_params ${catkin_LIBRARIES})
  target_compile_definitions(test_bad_params PRIVATE
    COTTON_ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_bad_params field_sim)

  add_rostest_gtest(test_localization_sim_node test/rostest/localization_sim.test
    test/rostest/test_localization_sim_node.cpp)
  target_link_libraries(test_localization_sim_node ${catkin_LIBRARIES})
  add_dependencies(test_localization_sim_node ${PROJECT_NAME}_generate_messages_cpp localization
    drive_bridge fake_hardware field_sim manipulator_bridge wheel_odometry)

  add_rostest_gtest(test_navigation_sim test/rostest/navigation_sim.test
    test/rostest/test_navigation_sim.cpp)
  target_link_libraries(test_navigation_sim ${catkin_LIBRARIES})
  add_dependencies(test_navigation_sim ${PROJECT_NAME}_generate_messages_cpp drive_bridge
    fake_hardware manipulator_bridge navigation wheel_odometry)

  add_rostest_gtest(test_replay_bag test/rostest/replay_bag.test test/rostest/test_replay_bag.cpp)
  target_link_libraries(test_replay_bag ${catkin_LIBRARIES})

  # The bridges against the fake hardware (emulated controllers behind ptys) through sim.launch.
  add_rostest_gtest(test_bridge_fake_hardware test/rostest/bridge_fake_hardware.test
    test/rostest/test_bridge_fake_hardware.cpp)
  target_link_libraries(test_bridge_fake_hardware ${catkin_LIBRARIES})
  add_dependencies(test_bridge_fake_hardware ${PROJECT_NAME}_generate_messages_cpp drive_bridge
    fake_hardware manipulator_bridge wheel_odometry)

  # The bridges against the real firmware images in simavr (.ws/firmware, built by scripts/setup).
  add_rostest_gtest(test_bridge_simavr test/rostest/bridge_simavr.test
    test/rostest/test_bridge_simavr.cpp)
  target_link_libraries(test_bridge_simavr ${catkin_LIBRARIES})
  target_compile_definitions(test_bridge_simavr PRIVATE
    COTTON_ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_bridge_simavr ${PROJECT_NAME}_generate_messages_cpp drive_bridge
    manipulator_bridge)

  # boll_detector on the simulator's stereo stream against the true boll positions.
  add_rostest_gtest(test_boll_detector_sim test/rostest/boll_detector_sim.test
    test/rostest/test_boll_detector_sim.cpp)
  target_link_libraries(test_boll_detector_sim ${catkin_LIBRARIES})
  add_dependencies(test_boll_detector_sim ${PROJECT_NAME}_generate_messages_cpp boll_detector
    field_sim localization navigation wheel_odometry)

  # The whole harvest on a short stretch: bolls picked, the path finished.
  add_rostest_gtest(test_harvest_sim test/rostest/harvest_sim.test
    test/rostest/test_harvest_sim.cpp)
  target_link_libraries(test_harvest_sim ${catkin_LIBRARIES})
  add_dependencies(test_harvest_sim ${PROJECT_NAME}_generate_messages_cpp boll_detector
    drive_bridge fake_hardware harvest localization manipulator_bridge navigation wheel_odometry)

  # The fault matrix (docs/safety.md): sensor faults, pulled cables and killed nodes mid-harvest.
  add_rostest_gtest(test_faults_sim test/rostest/faults_sim.test
    test/rostest/test_faults_sim.cpp)
  target_link_libraries(test_faults_sim ${catkin_LIBRARIES})
  add_dependencies(test_faults_sim ${PROJECT_NAME}_generate_messages_cpp boll_detector
    drive_bridge fake_hardware harvest localization manipulator_bridge navigation wheel_odometry)
endif()

# ---------------------------------------------------------------- Jetson bring-up (issue 17)
# gps: gpsd's JSON reports -> NavSatFix-like fixes, the gpsd socket client (ROS-free)
add_library(${PROJECT_NAME}_gps
  src/gps/gpsd_client.cpp
  src/gps/gpsd_reports.cpp
  src/gps/json.cpp
)
target_link_libraries(${PROJECT_NAME}_gps ${PROJECT_NAME}_common)

# preflight: the pre-flight checks and their table (ROS-free)
add_library(${PROJECT_NAME}_preflight
  src/preflight/preflight.cpp
)
target_link_libraries(${PROJECT_NAME}_preflight ${PROJECT_NAME}_common)

add_executable(gps_node src/nodes/gps_node.cpp)
target_link_libraries(gps_node ${PROJECT_NAME}_gps ${catkin_LIBRARIES})

add_executable(preflight src/nodes/preflight_node.cpp)
target_link_libraries(preflight ${PROJECT_NAME}_preflight ${PROJECT_NAME}_control ${catkin_LIBRARIES})
add_dependencies(preflight ${PROJECT_NAME}_generate_messages_cpp)

install(TARGETS ${PROJECT_NAME}_gps ${PROJECT_NAME}_preflight
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
install(TARGETS gps_node preflight RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(PROGRAMS scripts/check-drivers scripts/install-service
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_gps test/unit/test_gps.cpp)
  target_link_libraries(test_gps ${PROJECT_NAME}_gps GTest::gtest_main)

  catkin_add_gtest(test_preflight test/unit/test_preflight.cpp)
  target_link_libraries(test_preflight ${PROJECT_NAME}_preflight GTest::gtest_main)

  catkin_add_gtest(test_install_service test/unit/test_install_service.cpp)
  target_link_libraries(test_install_service GTest::gtest_main)
  target_compile_definitions(test_install_service PRIVATE COTTON_ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # config/gps.yaml and config/preflight.yaml in the every-config test
  target_link_libraries(test_configs ${PROJECT_NAME}_gps ${PROJECT_NAME}_preflight)

  # gps_node against the real gpsd reading a pty fed with NMEA logs (Debian gpsd, no gpsfake).
  add_rostest(test/rostest/gps_gpsd.test DEPENDENCIES gps_node)
  # rover.launch with nothing attached: the pre-flight table names every missing part.
  add_rostest_gtest(test_preflight_bare test/rostest/preflight_bare.test test/rostest/test_preflight_bare.cpp)
  target_link_libraries(test_preflight_bare ${catkin_LIBRARIES})
  add_dependencies(test_preflight_bare ${PROJECT_NAME}_generate_messages_cpp preflight drive_bridge
    manipulator_bridge gps_node harvest navigation localization boll_detector wheel_odometry)
  # The pre-flight on the simulated rover: every check OK, then the harvest may start.
  add_rostest_gtest(test_preflight_sim test/rostest/preflight_sim.test test/rostest/test_preflight_sim.cpp)
  target_link_libraries(test_preflight_sim ${catkin_LIBRARIES})
  add_dependencies(test_preflight_sim preflight drive_bridge manipulator_bridge fake_hardware harvest
    localization wheel_odometry)
endif()

# ---------------------------------------------------------------- operator's view (issue 18)
# operator_view: the status page's model, JSON, page, token check and wrong-token limiter, and the
# rviz view's track and texts (ROS-free, no HTTP library)
add_library(${PROJECT_NAME}_operator_view
  src/operator_view/access.cpp
  src/operator_view/markers.cpp
  src/operator_view/page.cpp
  src/operator_view/status.cpp
  src/operator_view/status_page.cpp
)
target_link_libraries(${PROJECT_NAME}_operator_view ${PROJECT_NAME}_common ${PROJECT_NAME}_task)

# Debian's cpp-httplib (libcpp-httplib-dev) is a compiled library built with OpenSSL, zlib and
# brotli: its header must be read with the same CPPHTTPLIB_* macros (pkg-config's cflags), else
# httplib::Request's layout differs from the library's.  Without it (Ubuntu 20.04 has no package),
# upstream's single header-only httplib.h on the include path does (no library, no macros).  The
# page itself is plain HTTP.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB IMPORTED_TARGET cpp-httplib)
find_package(Threads REQUIRED)
if(CPP_HTTPLIB_FOUND)
  set(status_page_httplib PkgConfig::CPP_HTTPLIB)
else()
  find_path(HTTPLIB_INCLUDE_DIR httplib.h)
  if(NOT HTTPLIB_INCLUDE_DIR)
    message(FATAL_ERROR "status_page needs cpp-httplib: apt-get install libcpp-httplib-dev, or put "
                        "upstream's header-only httplib.h (github.com/yhirose/cpp-httplib) on the include path")
  endif()
  set(status_page_httplib Threads::Threads)
endif()

add_executable(status_page src/nodes/status_page_node.cpp)
target_link_libraries(status_page ${PROJECT_NAME}_operator_view ${PROJECT_NAME}_control
  ${status_page_httplib} ${catkin_LIBRARIES})
if(NOT CPP_HTTPLIB_FOUND)
  target_include_directories(status_page SYSTEM PRIVATE ${HTTPLIB_INCLUDE_DIR})
endif()
add_dependencies(status_page ${PROJECT_NAME}_generate_messages_cpp)

add_executable(operator_markers src/nodes/operator_markers_node.cpp)
target_link_libraries(operator_markers ${PROJECT_NAME}_operator_view ${catkin_LIBRARIES})
add_dependencies(operator_markers ${PROJECT_NAME}_generate_messages_cpp)

install(TARGETS ${PROJECT_NAME}_operator_view
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
install(TARGETS operator_markers status_page RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_operator_view
    test/unit/test_operator_access.cpp
    test/unit/test_operator_page.cpp
    test/unit/test_operator_status.cpp
  )
  target_link_libraries(test_operator_view ${PROJECT_NAME}_operator_view ${PROJECT_NAME}_gps GTest::gtest_main)
  # config/status_page.yaml and config/operator_markers.yaml in the every-config test
  target_link_libraries(test_configs ${PROJECT_NAME}_operator_view)
endif()
