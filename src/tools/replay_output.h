#pragma once
// replay_bag's output bag: every message with its header stamp as the bag time (never the wall
// clock), uncompressed, in the order written, so that the same input gives the same file.
#include <rosbag/bag.h>

#include <map>
#include <string>

namespace cotton_rover {
namespace replay {

class OutputBag {
 public:
  /// Opens `path` for writing; throws rosbag::BagException.
  explicit OutputBag(const std::string& path) : bag_(path, rosbag::bagmode::Write) {
    bag_.setCompression(rosbag::compression::Uncompressed);
  }

  /// Writes `msg` on `topic` at `stamp` (stamps before ros::TIME_MIN, e.g. 0, go in at it).
  template <class M>
  void write(const std::string& topic, const ros::Time& stamp, const M& msg) {
    bag_.write(topic, stamp < ros::TIME_MIN ? ros::TIME_MIN : stamp, msg);
    ++counts_[topic];
    ++written_;
  }

  void close() { bag_.close(); }
  long written() const { return written_; }
  /// Messages written per topic.
  const std::map<std::string, long>& counts() const { return counts_; }

 private:
  rosbag::Bag bag_;
  std::map<std::string, long> counts_;
  long written_ = 0;
};

}  // namespace replay
}  // namespace cotton_rover
