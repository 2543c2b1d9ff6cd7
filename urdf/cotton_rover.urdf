<?xml version="1.0"?>
<!--
  cotton_rover: the centre-articulated cotton harvesting rover of Fue et al. (the seed paper).
  Plain URDF (xacro is not packaged in Debian).  Dimensions and their sources:
    front half 1.45 m, rear half 1.95 m long (paper: 340 cm overall); axles 0.91 m from the
    articulation joint (paper: Lf = 91 cm); wheel radius 0.3048 m, tyre width 0.30 m, overall
    width 2.12 m (track 1.82 m); ground clearance 0.91 m; articulation +-45 deg.
    IMU 1 0.95 m high, 0.31 m behind the front; IMU 2 1.32 m high, 0.46 m behind the front;
    GPS antenna 2.46 m high, 0.30 m behind the front; ZED stereo camera 1.83 m high at the
    front, looking down, 0.12 m baseline; manipulator at the front, 0.27 m ground clearance,
    horizontal axis 0.60 m and vertical axis 1.90 m of travel.
  Frames (REP-103/105): base_link = front axle centre projected on the ground, x forward along
  the front half, y left, z up.  The front of the vehicle is 1.45 - 0.91 = 0.54 m ahead of the
  front axle, so a mount "d m behind the front" sits at x = 0.54 - d.
  rear_link hangs on articulation_joint (positive = front half turned left of the rear half).
-->
<robot name="cotton_rover">
  <material name="red"><color rgba="0.75 0.1 0.1 1"/></material>
  <material name="black"><color rgba="0.1 0.1 0.1 1"/></material>
  <material name="grey"><color rgba="0.6 0.6 0.6 1"/></material>

  <!-- Front half: carries every sensor and the manipulator. -->
  <link name="base_link">
    <visual>
      <!-- frame beam from the joint (x = -0.91) to the front (x = +0.54), above the clearance -->
      <origin xyz="-0.185 0 1.06" rpy="0 0 0"/>
      <geometry><box size="1.45 2.12 0.30"/></geometry>
      <material name="red"/>
    </visual>
    <collision>
      <origin xyz="-0.185 0 1.06" rpy="0 0 0"/>
      <geometry><box size="1.45 2.12 0.30"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.185 0 1.0" rpy="0 0 0"/>
      <mass value="350"/>
      <inertia ixx="160" ixy="0" ixz="0" iyy="90" iyz="0" izz="190"/>
    </inertial>
  </link>

  <!-- Articulation joint, 0.91 m behind the front axle. -->
  <joint name="articulation_joint" type="revolute">
    <parent link="base_link"/>
    <child link="rear_link"/>
    <origin xyz="-0.91 0 0" rpy="0 0 0"/>
    <!-- child = rear half; yaw_rear = yaw_front - gamma, so the rear rotates by -gamma -->
    <axis xyz="0 0 -1"/>
    <limit lower="-0.7854" upper="0.7854" effort="20000" velocity="0.3"/>
  </joint>

  <!-- Rear half, 1.95 m long behind the joint; engine and pumps. -->
  <link name="rear_link">
    <visual>
      <origin xyz="-0.975 0 1.06" rpy="0 0 0"/>
      <geometry><box size="1.95 2.12 0.30"/></geometry>
      <material name="red"/>
    </visual>
    <collision>
      <origin xyz="-0.975 0 1.06" rpy="0 0 0"/>
      <geometry><box size="1.95 2.12 0.30"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.975 0 1.0" rpy="0 0 0"/>
      <mass value="450"/>
      <inertia ixx="200" ixy="0" ixz="0" iyy="160" iyz="0" izz="300"/>
    </inertial>
  </link>

  <!-- Wheels: radius 0.3048 m, width 0.30 m, track 1.82 m. -->
  <link name="front_left_wheel">
    <visual><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.3048" length="0.30"/></geometry><material name="black"/></visual>
    <collision><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.3048" length="0.30"/></geometry></collision>
    <inertial><mass value="25"/><inertia ixx="0.77" ixy="0" ixz="0" iyy="1.16" iyz="0" izz="0.77"/></inertial>
  </link>
  <joint name="front_left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="front_left_wheel"/>
    <origin xyz="0 0.91 0.3048" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <link name="front_right_wheel">
    <visual><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.3048" length="0.30"/></geometry><material name="black"/></visual>
    <collision><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.3048" length="0.30"/></geometry></collision>
    <inertial><mass value="25"/><inertia ixx="0.77" ixy="0" ixz="0" iyy="1.16" iyz="0" izz="0.77"/></inertial>
  </link>
  <joint name="front_right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="front_right_wheel"/>
    <origin xyz="0 -0.91 0.3048" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <link name="rear_left_wheel">
    <visual><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.3048" length="0.30"/></geometry><material name="black"/></visual>
    <collision><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.3048" length="0.30"/></geometry></collision>
    <inertial><mass value="25"/><inertia ixx="0.77" ixy="0" ixz="0" iyy="1.16" iyz="0" izz="0.77"/></inertial>
  </link>
  <joint name="rear_left_wheel_joint" type="continuous">
    <parent link="rear_link"/><child link="rear_left_wheel"/>
    <origin xyz="-0.91 0.91 0.3048" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <link name="rear_right_wheel">
    <visual><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.3048" length="0.30"/></geometry><material name="black"/></visual>
    <collision><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.3048" length="0.30"/></geometry></collision>
    <inertial><mass value="25"/><inertia ixx="0.77" ixy="0" ixz="0" iyy="1.16" iyz="0" izz="0.77"/></inertial>
  </link>
  <joint name="rear_right_wheel_joint" type="continuous">
    <parent link="rear_link"/><child link="rear_right_wheel"/>
    <origin xyz="-0.91 -0.91 0.3048" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>

  <!-- Sensors (x = 0.54 - distance behind the front). -->
  <link name="imu1_link"/>
  <joint name="imu1_joint" type="fixed">
    <parent link="base_link"/><child link="imu1_link"/>
    <origin xyz="0.23 0 0.95" rpy="0 0 0"/>
  </joint>
  <link name="imu2_link"/>
  <joint name="imu2_joint" type="fixed">
    <parent link="base_link"/><child link="imu2_link"/>
    <origin xyz="0.08 0 1.32" rpy="0 0 0"/>
  </joint>
  <link name="gps_link">
    <visual><geometry><cylinder radius="0.08" length="0.04"/></geometry><material name="grey"/></visual>
  </link>
  <joint name="gps_joint" type="fixed">
    <parent link="base_link"/><child link="gps_link"/>
    <origin xyz="0.24 0 2.46" rpy="0 0 0"/>
  </joint>

  <!-- Stereo camera at the front, 1.83 m high, optical axis straight down.
       camera_link: x along the optical axis (down), y left, z forward. -->
  <link name="camera_link">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.03 0.175 0.03"/></geometry><material name="grey"/></visual>
  </link>
  <joint name="camera_joint" type="fixed">
    <parent link="base_link"/><child link="camera_link"/>
    <origin xyz="0.54 0 1.83" rpy="0 1.5707963267948966 0"/>
  </joint>
  <!-- Optical frames (z along the optical axis, x right in the image, y down in the image):
       image right = rover right, image top = forward; the right lens is 0.12 m to the
       rover's right of the left lens. -->
  <link name="camera_left_optical_frame"/>
  <joint name="camera_left_optical_joint" type="fixed">
    <parent link="camera_link"/><child link="camera_left_optical_frame"/>
    <origin xyz="0 0.06 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
  <link name="camera_right_optical_frame"/>
  <joint name="camera_right_optical_joint" type="fixed">
    <parent link="camera_link"/><child link="camera_right_optical_frame"/>
    <origin xyz="0 -0.06 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>

  <!-- Cartesian manipulator at the front, 0.27 m ground clearance (pulley: 20 teeth on the 3 mm
       belt = 60 mm/rev = 6666.7 steps/m).  manipulator_link is the nozzle at home: under the
       camera's x, 0.27 m above the ground, 0.30 m left of the centre line.  The horizontal axis
       moves the carriage across the row to the right (-y) over 0.60 m, the vertical axis moves
       the end-effector up over 1.90 m: nozzle = (0.54, 0.30 - h, 0.27 + v) in base_link. -->
  <link name="manipulator_link">
    <visual><origin xyz="0 -0.30 0.95" rpy="0 0 0"/><geometry><box size="0.05 0.70 0.05"/></geometry><material name="grey"/></visual>
  </link>
  <joint name="manipulator_joint" type="fixed">
    <parent link="base_link"/><child link="manipulator_link"/>
    <origin xyz="0.54 0.30 0.27" rpy="0 0 0"/>
  </joint>
  <link name="manipulator_carriage">
    <visual><origin xyz="0 0 0.95" rpy="0 0 0"/><geometry><box size="0.05 0.05 1.95"/></geometry><material name="grey"/></visual>
    <inertial><mass value="8"/><inertia ixx="2.5" ixy="0" ixz="0" iyy="2.5" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="manipulator_horizontal_joint" type="prismatic">
    <parent link="manipulator_link"/><child link="manipulator_carriage"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="0.0" upper="0.60" effort="200" velocity="1.5"/>
  </joint>
  <link name="end_effector_link">
    <visual><origin xyz="0 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.04" length="0.20"/></geometry><material name="black"/></visual>
    <inertial><mass value="3"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="manipulator_vertical_joint" type="prismatic">
    <parent link="manipulator_carriage"/><child link="end_effector_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0.0" upper="1.90" effort="200" velocity="1.5"/>
  </joint>
</robot>
