<?xml version="1.0"?>
<package format="3">
  <name>cotton_rover</name>
  <version>0.1.0</version>
  <description>
    Onboard software of an autonomous cotton-harvesting rover (centre-articulated, hydrostatic
    drive, 2-axis picking manipulator): localisation, steering, boll detection, the harvest task
    state machine, Arduino serial bridges and a fake-hardware simulator for CI.
  </description>
  <maintainer email="dev@cotton-rover.example">cotton_rover developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>std_srvs</depend>
  <depend>nav_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>rosbag</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>visualization_msgs</depend>
  <depend>cv_bridge</depend>
  <depend>image_transport</depend>
  <depend>message_filters</depend>
  <depend>eigen</depend>
  <depend>geographiclib</depend>
  <depend>libopencv-dev</depend>
  <depend>yaml-cpp</depend>

  <exec_depend>robot_state_publisher</exec_depend>
  <!-- gps_node reads gpsd's JSON socket; the gpsd rostest starts gpsd itself -->
  <exec_depend>gpsd</exec_depend>
  <test_depend>gpsd</test_depend>

  <test_depend>roslaunch</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>liburdfdom-tools</test_depend>
  <test_depend>python3-torch</test_depend>

  <export>
  </export>
</package>
