// operator_markers: the operator's rviz view beside the path (launch/operator.launch, on the
// laptop or the rover): the driven track, the detected bolls, the arm and the harvest state as
// text.  Core: cotton_rover::operator_view (TrackRecorder, nozzlePosition, stateText).
//
// Subscribes: ~pose_topic (nav_msgs/Odometry, base_link in map), bolls/detections,
//   manipulator/status, harvest/state.
// Publishes: operator/markers (visualization_msgs/MarkerArray) at ~rate.
// Parameters: config/operator_markers.yaml (struct cotton_rover::operator_view::OperatorMarkersParams).
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>

#include "cotton_rover/operator_view/markers.h"
#include "ros_params.h"
#include "task_conversions.h"

namespace ov = cotton_rover::operator_view;
using visualization_msgs::Marker;

namespace {

Marker marker(const std::string& ns, int type, const std::string& frame, const ros::Time& stamp) {
  Marker m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = 0;
  m.type = type;
  m.action = Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.color.a = 1.0;
  return m;
}

geometry_msgs::Point point(const ov::Point3& p) {
  geometry_msgs::Point g;
  g.x = p.x;
  g.y = p.y;
  g.z = p.z;
  return g;
}

void color(Marker& m, float r, float g, float b) {
  m.color.r = r;
  m.color.g = g;
  m.color.b = b;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "operator_markers");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  ov::OperatorMarkersParams params;
  if (!cotton_rover::nodes::loadParamsOrComplain(pnh, params)) return 1;

  ov::TrackRecorder track(params);
  std::string track_frame = "map";
  cotton_rover::BollDetectionArray::ConstPtr bolls;
  cotton_rover::ManipulatorStatus::ConstPtr arm;
  cotton_rover::task::HarvestStatus harvest;
  bool have_harvest = false;

  ros::Subscriber pose_sub = nh.subscribe<nav_msgs::Odometry>(
      params.pose_topic, 20, [&](const nav_msgs::Odometry::ConstPtr& m) {
        const auto& p = m->pose.pose.position;
        if (!m->header.frame_id.empty()) track_frame = m->header.frame_id;
        track.add({p.x, p.y, p.z});
      });
  ros::Subscriber bolls_sub = nh.subscribe<cotton_rover::BollDetectionArray>(
      "bolls/detections", 2, [&](const cotton_rover::BollDetectionArray::ConstPtr& m) { bolls = m; });
  ros::Subscriber arm_sub = nh.subscribe<cotton_rover::ManipulatorStatus>(
      "manipulator/status", 2, [&](const cotton_rover::ManipulatorStatus::ConstPtr& m) { arm = m; });
  ros::Subscriber state_sub = nh.subscribe<cotton_rover::HarvestState>(
      "harvest/state", 2, [&](const cotton_rover::HarvestState::ConstPtr& m) {
        harvest = cotton_rover::nodes::fromMsg(*m);
        have_harvest = true;
      });
  ros::Publisher pub = nh.advertise<visualization_msgs::MarkerArray>("operator/markers", 2);

  ros::Timer timer = nh.createTimer(ros::Duration(1.0 / params.rate), [&](const ros::TimerEvent&) {
    const ros::Time now = ros::Time::now();
    visualization_msgs::MarkerArray a;
    Marker t = marker("driven_track", Marker::LINE_STRIP, track_frame, now);
    t.scale.x = 0.05;
    color(t, 0.1f, 0.4f, 1.0f);
    for (const auto& p : track.points()) t.points.push_back(point(p));
    if (t.points.size() < 2) t.action = Marker::DELETE;
    a.markers.push_back(t);

    Marker b = marker("bolls", Marker::SPHERE_LIST, bolls ? bolls->header.frame_id : "manipulator_link", now);
    b.scale.x = b.scale.y = b.scale.z = params.boll_diameter;
    color(b, 1.0f, 1.0f, 1.0f);
    if (bolls)
      for (const auto& d : bolls->detections)
        if (d.position_valid && std::isfinite(d.position.x) && std::isfinite(d.position.y) &&
            std::isfinite(d.position.z))
          b.points.push_back(d.position);
    if (b.points.empty()) b.action = Marker::DELETE;
    a.markers.push_back(b);

    // The arm: carriage (vertical bar) and nozzle, from the axes' positions in manipulator_link.
    const ov::Point3 nozzle = arm ? ov::nozzlePosition(arm->horizontal_position, arm->vertical_position)
                                  : ov::Point3{};
    Marker c = marker("arm", Marker::LINE_LIST, "manipulator_link", now);
    c.id = 0;
    c.scale.x = 0.04;
    color(c, 1.0f, 0.6f, 0.0f);
    c.points.push_back(point({0.0, nozzle.y, 0.0}));
    c.points.push_back(point({0.0, nozzle.y, 1.95}));
    Marker n = marker("arm", Marker::SPHERE, "manipulator_link", now);
    n.id = 1;
    n.pose.position = point(nozzle);
    n.scale.x = n.scale.y = n.scale.z = 0.10;
    if (arm && arm->vacuum)
      color(n, 0.0f, 1.0f, 0.0f);
    else
      color(n, 1.0f, 0.3f, 0.0f);
    if (!arm) c.action = n.action = Marker::DELETE;
    a.markers.push_back(c);
    a.markers.push_back(n);

    Marker s = marker("harvest_state", Marker::TEXT_VIEW_FACING, "base_link", now);
    s.pose.position.z = 2.6;
    s.scale.z = params.text_height;
    if (have_harvest && (harvest.estop || !harvest.fault.empty()))
      color(s, 1.0f, 0.2f, 0.2f);
    else
      color(s, 1.0f, 1.0f, 1.0f);
    s.text = have_harvest ? ov::stateText(harvest) : "no harvest/state";
    a.markers.push_back(s);
    pub.publish(a);
  });
  ROS_INFO("operator_markers: track of %s, markers on operator/markers at %.1f Hz", params.pose_topic.c_str(),
           params.rate);
  ros::spin();
  return 0;
}
