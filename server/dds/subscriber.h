// Receives swarmmap's DDS topics (the `swarmmap sub` tool and the tests use it): each sample as
// JSON, maps with their cells, and the type names the matched writers announce.
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dds/options.h"

namespace swarm::dds {

enum class Topic { kProgress, kMap, kPoses, kRosProgress, kRosMap, kRosPoses };

// "progress", "map", "poses", "ros-progress", "ros-map", "ros-poses"
bool parse_topic(const std::string& name, Topic& out);
const char* topic_name(Topic t);  // the DDS topic name

struct Sample {
  nlohmann::json data;        // every field (maps: without the cells)
  std::vector<int8_t> cells;  // maps only
  int64_t received_ns = 0;    // wall clock at reception
};

class Subscriber {
 public:
  static std::unique_ptr<Subscriber> create(const DdsOptions& options, Topic topic,
                                            std::string& error);
  ~Subscriber();
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;

  // Waits up to timeout_s for data and appends what arrived; false when nothing did.
  bool take(double timeout_s, std::vector<Sample>& out);
  // The type names of the writers discovered on the topic so far.
  std::vector<std::string> writer_types();

 private:
  Subscriber() = default;
  struct Entities;
  std::unique_ptr<Entities> e_;
  Topic topic_ = Topic::kProgress;
};

}  // namespace swarm::dds
