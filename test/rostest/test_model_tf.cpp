// The URDF through robot_state_publisher and tf2: sensor offsets as in the paper, and the
// articulation joint's sign (positive = front half turned left of the rear half).
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <cmath>
#include <memory>

namespace {

std::unique_ptr<tf2_ros::Buffer> buffer;

geometry_msgs::TransformStamped lookup(const std::string& parent, const std::string& child) {
  return buffer->lookupTransform(parent, child, ros::Time(0), ros::Duration(10.0));
}

void expectOffset(const std::string& child, double x, double y, double z) {
  const auto t = lookup("base_link", child).transform.translation;
  EXPECT_NEAR(t.x, x, 1e-6) << child;
  EXPECT_NEAR(t.y, y, 1e-6) << child;
  EXPECT_NEAR(t.z, z, 1e-6) << child;
}

}  // namespace

TEST(ModelTf, SensorOffsetsFromThePaper) {
  // Front of the vehicle at x = 1.45 - 0.91 = 0.54 m ahead of the front axle.
  expectOffset("gps_link", 0.54 - 0.30, 0.0, 2.46);
  expectOffset("imu1_link", 0.54 - 0.31, 0.0, 0.95);
  expectOffset("imu2_link", 0.54 - 0.46, 0.0, 1.32);
  expectOffset("camera_left_optical_frame", 0.54, 0.06, 1.83);
  expectOffset("camera_right_optical_frame", 0.54, -0.06, 1.83);
  expectOffset("manipulator_link", 0.54, 0.30, 0.27);
}

TEST(ModelTf, CameraLooksDownWithImageTopForward) {
  const auto q = lookup("base_link", "camera_left_optical_frame").transform.rotation;
  // Rotate the optical z axis (0,0,1) into base_link: must point straight down.
  const double zx = 2.0 * (q.x * q.z + q.w * q.y);
  const double zy = 2.0 * (q.y * q.z - q.w * q.x);
  const double zz = 1.0 - 2.0 * (q.x * q.x + q.y * q.y);
  EXPECT_NEAR(zx, 0.0, 1e-6);
  EXPECT_NEAR(zy, 0.0, 1e-6);
  EXPECT_NEAR(zz, -1.0, 1e-6);
  // Optical -y (image up) points forward (+x of base_link).
  const double yx = 2.0 * (q.x * q.y - q.w * q.z);
  EXPECT_NEAR(-yx, 1.0, 1e-6);
  // Baseline: the right lens 0.12 m along the left lens's optical +x.
  const auto lr = lookup("camera_left_optical_frame", "camera_right_optical_frame").transform;
  EXPECT_NEAR(lr.translation.x, 0.12, 1e-6);
  EXPECT_NEAR(lr.translation.y, 0.0, 1e-6);
}

TEST(ModelTf, ArticulationSignAndRearAxle) {
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<sensor_msgs::JointState>("joint_states", 1, true);
  const double gamma = 0.3;
  sensor_msgs::JointState js;
  js.name = {"articulation_joint", "front_left_wheel_joint", "front_right_wheel_joint",
             "rear_left_wheel_joint", "rear_right_wheel_joint", "manipulator_horizontal_joint",
             "manipulator_vertical_joint"};
  js.position = {gamma, 0, 0, 0, 0, 0.2, 0.5};
  // Publish until robot_state_publisher's TF for the rear axle reflects the angle.
  geometry_msgs::TransformStamped t;
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(15.0);
  bool ok = false;
  while (ros::WallTime::now() < deadline && !ok) {
    js.header.stamp = ros::Time::now();
    pub.publish(js);
    ros::WallDuration(0.1).sleep();
    try {
      t = buffer->lookupTransform("base_link", "rear_left_wheel", ros::Time(0));
      ok = std::fabs(t.transform.translation.y - 0.91) > 0.05;
    } catch (const tf2::TransformException&) {
    }
  }
  ASSERT_TRUE(ok) << "no articulated TF for rear_left_wheel";
  // Rear axle centre = joint (-0.91, 0) + R(-gamma) (-0.91, 0); left wheel adds R(-gamma)(0, 0.91).
  const double c = std::cos(-gamma), s = std::sin(-gamma);
  const double ax = -0.91 + c * -0.91, ay = s * -0.91;
  EXPECT_NEAR(t.transform.translation.x, ax + -s * 0.91, 1e-3);
  EXPECT_NEAR(t.transform.translation.y, ay + c * 0.91, 1e-3);
  EXPECT_NEAR(t.transform.translation.z, 0.3048, 1e-6);
  // Both halves fold towards the inside of the turn: front turned left -> rear axle to the left.
  EXPECT_GT(t.transform.translation.y, 0.91);
  // Nozzle = (0.54, 0.30 - h, 0.27 + v) in base_link for h = 0.2, v = 0.5.
  const auto ee = lookup("base_link", "end_effector_link").transform.translation;
  EXPECT_NEAR(ee.x, 0.54, 1e-6);
  EXPECT_NEAR(ee.y, 0.10, 1e-6);
  EXPECT_NEAR(ee.z, 0.77, 1e-6);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_model_tf");
  ros::NodeHandle nh;
  buffer.reset(new tf2_ros::Buffer);
  tf2_ros::TransformListener listener(*buffer);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  spinner.stop();
  return rc;
}
