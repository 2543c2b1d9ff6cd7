// replay.launch with the Jackal bag: /clock drives ros::Time, the IMU and odometry messages
// arrive in stamp order at the bag's rate, and the model's static TF is there in sim time.
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <mutex>

namespace {
std::mutex mutex;
int imu_count = 0, odom_count = 0, out_of_order = 0;
ros::Time last_imu_stamp;

void onImu(const sensor_msgs::Imu::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex);
  if (imu_count > 0 && m->header.stamp < last_imu_stamp) ++out_of_order;
  last_imu_stamp = m->header.stamp;
  ++imu_count;
}
void onOdom(const nav_msgs::Odometry::ConstPtr&) {
  std::lock_guard<std::mutex> lock(mutex);
  ++odom_count;
}
}  // namespace

TEST(ReplayBag, SimTimeAndMessagesFollowTheBag) {
  ros::NodeHandle nh;
  bool use_sim_time = false;
  ASSERT_TRUE(nh.getParam("/use_sim_time", use_sim_time));
  EXPECT_TRUE(use_sim_time);

  ros::Subscriber imu = nh.subscribe("imu/data", 200, onImu);
  ros::Subscriber odom = nh.subscribe("jackal_velocity_controller/odom", 200, onOdom);

  // Wait until the clock runs, then sample 4 s of sim time.
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
  while (ros::Time::now().isZero() && ros::WallTime::now() < deadline)
    ros::WallDuration(0.05).sleep();
  ASSERT_FALSE(ros::Time::now().isZero()) << "no /clock from the bag";
  const ros::Time t0 = ros::Time::now();
  int imu0 = 0;
  {
    std::lock_guard<std::mutex> lock(mutex);
    imu0 = imu_count;
  }
  while ((ros::Time::now() - t0).toSec() < 4.0 && ros::WallTime::now() < deadline + ros::WallDuration(10.0))
    ros::WallDuration(0.05).sleep();
  const double sim_elapsed = (ros::Time::now() - t0).toSec();
  ASSERT_GE(sim_elapsed, 4.0) << "sim time stalled";
  std::lock_guard<std::mutex> lock(mutex);
  const double imu_rate = (imu_count - imu0) / sim_elapsed;
  EXPECT_NEAR(imu_rate, 50.0, 8.0);  // the bag's IMU runs at 50 Hz of its own time
  EXPECT_GT(odom_count, 100);
  EXPECT_EQ(out_of_order, 0);
  // The bag's stamps are the clock: the last IMU stamp is within 0.5 s of now.
  EXPECT_NEAR((ros::Time::now() - last_imu_stamp).toSec(), 0.0, 0.5);
}

TEST(ReplayBag, ModelTfInSimTime) {
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  const auto t = buffer.lookupTransform("base_link", "gps_link", ros::Time(0), ros::Duration(10.0));
  EXPECT_NEAR(t.transform.translation.z, 2.46, 1e-6);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_replay_bag");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  spinner.stop();
  return rc;
}
