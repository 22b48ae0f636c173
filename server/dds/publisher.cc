#include "dds/publisher.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "dds/participant.h"
#include "ros2_types.h"
#include "swarmmap.h"

namespace swarm::dds {

int64_t unix_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

struct Publisher::Entities {
  dds_entity_t participant = 0;
  dds_entity_t progress = 0, map = 0, poses = 0;              // writers, own types
  dds_entity_t ros_progress = 0, ros_map = 0, ros_poses = 0;  // writers, ROS 2 types (or 0)
  ~Entities() {
    if (participant > 0) dds_delete(participant);  // deletes its topics and writers too
  }
};

namespace {

dds_entity_t make_writer(dds_entity_t participant, const dds_topic_descriptor_t* desc,
                         const char* name, dds_qos_t* qos, std::string& error) {
  const dds_entity_t topic = dds_create_topic(participant, desc, name, nullptr, nullptr);
  if (topic < 0) {
    error = std::string("DDS topic ") + name + ": " + dds_strretcode(topic);
    return topic;
  }
  const dds_entity_t w = dds_create_writer(participant, topic, qos, nullptr);
  if (w < 0) error = std::string("DDS writer ") + name + ": " + dds_strretcode(w);
  return w;
}

builtin_interfaces_msg_dds__Time_ ros_time(int64_t ns) {
  builtin_interfaces_msg_dds__Time_ t;
  t.sec = static_cast<int32_t>(ns / 1000000000);
  t.nanosec = static_cast<uint32_t>(ns % 1000000000);
  return t;
}

char* c_str(const std::string& s) {
  return const_cast<char*>(s.c_str());
}
char kMapFrame[] = "map";  // header.frame_id of every ROS message

}  // namespace

std::unique_ptr<Publisher> Publisher::create(const DdsOptions& options, std::string& error) {
  std::unique_ptr<Publisher> p(new Publisher());
  p->options_ = options;
  p->e_ = std::make_unique<Entities>();
  Entities& e = *p->e_;
  e.participant = create_participant(options, error);
  if (e.participant < 0) return nullptr;
  dds_qos_t* latched = latched_qos();
  dds_qos_t* stream = stream_qos();
  auto make = [&](const dds_topic_descriptor_t* d, const char* name, dds_qos_t* q,
                  dds_entity_t& out) {
    if (!error.empty()) return;
    out = make_writer(e.participant, d, name, q, error);
  };
  make(&swarmmap_JobProgress_desc, kProgressTopic, latched, e.progress);
  make(&swarmmap_SharedMap_desc, kMapTopic, latched, e.map);
  make(&swarmmap_RobotPoses_desc, kPosesTopic, stream, e.poses);
  if (options.ros2) {
    make(&std_msgs_msg_dds__String__desc, kRosProgressTopic, latched, e.ros_progress);
    make(&nav_msgs_msg_dds__OccupancyGrid__desc, kRosMapTopic, latched, e.ros_map);
    make(&geometry_msgs_msg_dds__PoseArray__desc, kRosPosesTopic, stream, e.ros_poses);
  }
  dds_delete_qos(latched);
  dds_delete_qos(stream);
  if (!error.empty()) return nullptr;
  return p;
}

Publisher::~Publisher() = default;

bool Publisher::check(int rc, const char* topic) {
  if (rc >= 0) return true;
  ++failures_;
  std::fprintf(stderr, "swarmmap: DDS write to %s failed: %s\n", topic, dds_strretcode(rc));
  return false;
}

bool Publisher::publish(const ProgressSample& s) {
  const int64_t now = unix_ns();
  swarmmap_JobProgress m{};
  m.job_id = c_str(s.job_id);
  m.name = c_str(s.name);
  m.state = c_str(s.state);
  m.generation = s.generation;
  m.generations = s.generations;
  m.best = s.best;
  m.mean = s.mean;
  m.worst = s.worst;
  m.best_so_far = s.best_so_far;
  m.evaluations_per_second = s.evaluations_per_second;
  m.champion_generation = s.champion_generation;
  m.champion_score = s.champion_score;
  m.champion_connected_fraction = s.champion_connected_fraction;
  m.qd_score = s.qd_score;
  m.filled_share = s.filled_share;
  m.stamp_ns = now;
  bool ok = check(dds_write(e_->progress, &m), kProgressTopic);
  if (e_->ros_progress > 0) {
    const std::string json = nlohmann::json{
        {"job_id", s.job_id},
        {"name", s.name},
        {"state", s.state},
        {"generation", s.generation},
        {"generations", s.generations},
        {"best", s.best},
        {"mean", s.mean},
        {"worst", s.worst},
        {"best_so_far", s.best_so_far},
        {"evaluations_per_second", s.evaluations_per_second},
        {"champion_generation", s.champion_generation},
        {"champion_score", s.champion_score},
        {"champion_connected_fraction", s.champion_connected_fraction},
        {"qd_score", s.qd_score},
        {"filled_share", s.filled_share},
        {"stamp_ns", now}}.dump();
    std_msgs_msg_dds__String_ r{};
    r.data = c_str(json);
    ok = check(dds_write(e_->ros_progress, &r), kRosProgressTopic) && ok;
  }
  if (ok) ++progress_;
  return ok;
}

bool Publisher::publish(const MapSample& s) {
  const OccupancyGrid& g = *s.grid;
  std::vector<int8_t> cells = ros_map(g);
  const int64_t now = unix_ns();
  swarmmap_SharedMap m{};
  m.job_id = c_str(s.job_id);
  m.generation = s.generation;
  m.genome_index = s.genome_index;
  m.resolution_m = g.resolution_m;
  m.origin_x_m = g.origin_x_m;
  m.origin_y_m = g.origin_y_m;
  m.width = static_cast<uint32_t>(g.width);
  m.height = static_cast<uint32_t>(g.height);
  // points at our buffer: the write serializes it, nothing to free
  m.cells._buffer = cells.data();
  m.cells._length = m.cells._maximum = static_cast<uint32_t>(cells.size());
  m.cells._release = false;
  m.coverage = s.metrics.coverage;
  m.occupied_precision = s.metrics.occupied_precision;
  m.occupied_recall = s.metrics.occupied_recall;
  m.generation_end_ns = s.generation_end_ns;
  m.stamp_ns = now;
  bool ok = check(dds_write(e_->map, &m), kMapTopic);
  if (e_->ros_map > 0) {
    nav_msgs_msg_dds__OccupancyGrid_ r{};
    r.header.stamp = ros_time(now);
    r.header.frame_id = kMapFrame;
    r.info.map_load_time = ros_time(now);
    r.info.resolution = static_cast<float>(g.resolution_m);
    r.info.width = m.width;
    r.info.height = m.height;
    r.info.origin.position.x = g.origin_x_m;
    r.info.origin.position.y = g.origin_y_m;
    r.info.origin.orientation.w = 1.0;  // no rotation (idlc zero-initialises w)
    r.data = m.cells;
    ok = check(dds_write(e_->ros_map, &r), kRosMapTopic) && ok;
  }
  if (ok) ++maps_;
  return ok;
}

bool Publisher::publish(const PosesSample& s) {
  const std::vector<Pose2>& poses = *s.poses;
  std::vector<swarmmap_RobotPose> robots(poses.size());
  for (size_t i = 0; i < poses.size(); ++i)
    robots[i] = {static_cast<int32_t>(i), poses[i].x_m, poses[i].y_m, poses[i].yaw_rad};
  std::vector<swarmmap_RabLink> links;
  if (s.frames)
    for (const SensorFrame& f : *s.frames)
      for (const RabMessage& msg : f.rab) links.push_back({f.robot, msg.sender, msg.range_m});
  const int64_t now = unix_ns();
  swarmmap_RobotPoses m{};
  m.replay_id = c_str(s.replay_id);
  m.run = s.run;
  m.arena = c_str(s.arena);
  m.seed = s.seed;
  m.step = s.step;
  m.robots._buffer = robots.data();
  m.robots._length = m.robots._maximum = static_cast<uint32_t>(robots.size());
  m.links._buffer = links.data();
  m.links._length = m.links._maximum = static_cast<uint32_t>(links.size());
  m.stamp_ns = now;
  bool ok = check(dds_write(e_->poses, &m), kPosesTopic);
  if (e_->ros_poses > 0) {
    std::vector<geometry_msgs_msg_dds__Pose_> rp(poses.size());
    for (size_t i = 0; i < poses.size(); ++i) {
      rp[i] = {};
      rp[i].position.x = poses[i].x_m;
      rp[i].position.y = poses[i].y_m;
      // yaw about z as a unit quaternion
      rp[i].orientation.z = std::sin(poses[i].yaw_rad / 2);
      rp[i].orientation.w = std::cos(poses[i].yaw_rad / 2);
    }
    geometry_msgs_msg_dds__PoseArray_ r{};
    r.header.stamp = ros_time(now);
    r.header.frame_id = kMapFrame;
    r.poses._buffer = rp.data();
    r.poses._length = r.poses._maximum = static_cast<uint32_t>(rp.size());
    ok = check(dds_write(e_->ros_poses, &r), kRosPosesTopic) && ok;
  }
  if (ok) ++poses_;
  return ok;
}

void Publisher::wait_for_acks(double timeout_s) {
  const dds_duration_t t = static_cast<dds_duration_t>(timeout_s * 1e9);
  for (dds_entity_t w : {e_->progress, e_->map, e_->ros_progress, e_->ros_map})
    if (w > 0) dds_wait_for_acks(w, t);
}

PublishCounters Publisher::counters() const {
  return {progress_.load(), maps_.load(), poses_.load(), failures_.load()};
}

}  // namespace swarm::dds
