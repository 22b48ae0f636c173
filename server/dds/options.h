// How swarmmap talks DDS (Cyclone DDS): on or off, the domain, the Cyclone configuration, the
// ROS 2 topics, and how fast replays stream poses.
#pragma once

#include <string>

namespace swarm::dds {

struct DdsOptions {
  bool enabled = true;
  int domain_id = 0;          // ROS_DOMAIN_ID's default too
  std::string config_uri;     // e.g. file:///.../cyclonedds-loopback.xml; "" = $CYCLONEDDS_URI
  bool ros2 = true;           // also the rt/swarmmap/* topics in ROS 2 types
  int poses_every_steps = 1;  // publish a replay's poses every k-th step
  double poses_realtime_factor = 0;  // 1 = at the simulated rate, 0 = as fast as it runs
};

constexpr int kMaxDomainId = 230;  // DDS's port mapping allows 0..232

// The topic names (README.md documents them).
constexpr const char* kProgressTopic = "swarmmap/progress";
constexpr const char* kMapTopic = "swarmmap/map";
constexpr const char* kPosesTopic = "swarmmap/poses";
constexpr const char* kRosMapTopic = "rt/swarmmap/map";
constexpr const char* kRosPosesTopic = "rt/swarmmap/poses";
constexpr const char* kRosProgressTopic = "rt/swarmmap/progress";

}  // namespace swarm::dds
