#pragma once
// Parameter-server side of the core parameter convention (cotton_rover/common/params.h):
// a ParamReader over a ros::NodeHandle, and the "exit at start on a bad or missing key" rule.
#include <ros/ros.h>

#include <string>
#include <vector>

#include "cotton_rover/common/params.h"

namespace cotton_rover {
namespace nodes {

class RosParamReader : public common::ParamReader {
 public:
  explicit RosParamReader(const ros::NodeHandle& nh) : nh_(nh) {}

  bool getNumber(const std::string& key, double& value) const override {
    if (nh_.getParam(key, value)) return true;
    int i = 0;  // YAML "5" arrives as an int
    if (nh_.getParam(key, i)) {
      value = i;
      return true;
    }
    return false;
  }
  bool getInteger(const std::string& key, int& value) const override {
    return nh_.getParam(key, value);
  }
  bool getBool(const std::string& key, bool& value) const override {
    return nh_.getParam(key, value);
  }
  bool getString(const std::string& key, std::string& value) const override {
    return nh_.getParam(key, value);
  }
  bool getNumberList(const std::string& key, std::vector<double>& value) const override {
    XmlRpc::XmlRpcValue list;
    if (!nh_.getParam(key, list) || list.getType() != XmlRpc::XmlRpcValue::TypeArray) return false;
    std::vector<double> out;
    for (int i = 0; i < list.size(); ++i) {
      if (list[i].getType() == XmlRpc::XmlRpcValue::TypeDouble)
        out.push_back(static_cast<double>(list[i]));
      else if (list[i].getType() == XmlRpc::XmlRpcValue::TypeInt)
        out.push_back(static_cast<int>(list[i]));
      else
        return false;
    }
    value = out;
    return true;
  }

 private:
  ros::NodeHandle nh_;
};

/// Load `params` from the node's private namespace; on any missing or bad key log every
/// problem (key and allowed range) and return false: the node must then exit non-zero.
template <class P>
bool loadParamsOrComplain(const ros::NodeHandle& private_nh, P& params) {
  RosParamReader reader(private_nh);
  const std::vector<std::string> errors = common::loadParams(reader, params);
  if (errors.empty()) return true;
  ROS_FATAL("%s: %zu bad or missing parameter(s) in %s:\n%s", ros::this_node::getName().c_str(),
            errors.size(), private_nh.getNamespace().c_str(), common::joinErrors(errors).c_str());
  return false;
}

}  // namespace nodes
}  // namespace cotton_rover
