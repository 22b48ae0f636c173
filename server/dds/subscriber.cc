#include "dds/subscriber.h"

#include <cmath>

#include "dds/participant.h"
#include "dds/publisher.h"
#include "ros2_types.h"
#include "swarmmap.h"

namespace swarm::dds {

namespace {

struct TopicInfo {
  Topic topic;
  const char* arg;
  const char* name;
  const dds_topic_descriptor_t* desc;
  bool latched;
};

const TopicInfo kTopics[] = {
    {Topic::kProgress, "progress", kProgressTopic, &swarmmap_JobProgress_desc, true},
    {Topic::kMap, "map", kMapTopic, &swarmmap_SharedMap_desc, true},
    {Topic::kPoses, "poses", kPosesTopic, &swarmmap_RobotPoses_desc, false},
    {Topic::kRosProgress, "ros-progress", kRosProgressTopic, &std_msgs_msg_dds__String__desc, true},
    {Topic::kRosMap, "ros-map", kRosMapTopic, &nav_msgs_msg_dds__OccupancyGrid__desc, true},
    {Topic::kRosPoses, "ros-poses", kRosPosesTopic, &geometry_msgs_msg_dds__PoseArray__desc, false},
};

const TopicInfo& info(Topic t) {
  for (const auto& i : kTopics)
    if (i.topic == t) return i;
  return kTopics[0];
}

int64_t time_ns(const builtin_interfaces_msg_dds__Time_& t) {
  return static_cast<int64_t>(t.sec) * 1000000000 + t.nanosec;
}

Sample convert(Topic t, const void* raw) {
  Sample s;
  nlohmann::json& j = s.data;
  switch (t) {
    case Topic::kProgress: {
      const auto* m = static_cast<const swarmmap_JobProgress*>(raw);
      j = {{"job_id", m->job_id},
           {"name", m->name},
           {"state", m->state},
           {"generation", m->generation},
           {"generations", m->generations},
           {"best", m->best},
           {"mean", m->mean},
           {"worst", m->worst},
           {"best_so_far", m->best_so_far},
           {"evaluations_per_second", m->evaluations_per_second},
           {"champion_generation", m->champion_generation},
           {"champion_score", m->champion_score},
           {"champion_connected_fraction", m->champion_connected_fraction},
           {"qd_score", m->qd_score},
           {"filled_share", m->filled_share},
           {"stamp_ns", m->stamp_ns}};
      break;
    }
    case Topic::kMap: {
      const auto* m = static_cast<const swarmmap_SharedMap*>(raw);
      s.cells.assign(m->cells._buffer, m->cells._buffer + m->cells._length);
      j = {{"job_id", m->job_id},
           {"generation", m->generation},
           {"genome_index", m->genome_index},
           {"resolution_m", m->resolution_m},
           {"origin_m", {m->origin_x_m, m->origin_y_m}},
           {"width", m->width},
           {"height", m->height},
           {"coverage", m->coverage},
           {"occupied_precision", m->occupied_precision},
           {"occupied_recall", m->occupied_recall},
           {"generation_end_ns", m->generation_end_ns},
           {"stamp_ns", m->stamp_ns}};
      break;
    }
    case Topic::kPoses: {
      const auto* m = static_cast<const swarmmap_RobotPoses*>(raw);
      nlohmann::json robots = nlohmann::json::array(), links = nlohmann::json::array();
      for (uint32_t i = 0; i < m->robots._length; ++i) {
        const auto& r = m->robots._buffer[i];
        robots.push_back({r.robot, r.x_m, r.y_m, r.yaw_rad});
      }
      for (uint32_t i = 0; i < m->links._length; ++i) {
        const auto& l = m->links._buffer[i];
        links.push_back({l.receiver, l.sender, l.range_m});
      }
      j = {{"replay_id", m->replay_id},
           {"run", m->run},
           {"arena", m->arena},
           {"seed", m->seed},
           {"step", m->step},
           {"robots", robots},
           {"links", links},
           {"stamp_ns", m->stamp_ns}};
      break;
    }
    case Topic::kRosProgress: {
      const auto* m = static_cast<const std_msgs_msg_dds__String_*>(raw);
      j = nlohmann::json::parse(m->data ? m->data : "", nullptr, false);
      if (j.is_discarded()) j = {{"data", m->data ? m->data : ""}};
      break;
    }
    case Topic::kRosMap: {
      const auto* m = static_cast<const nav_msgs_msg_dds__OccupancyGrid_*>(raw);
      s.cells.assign(m->data._buffer, m->data._buffer + m->data._length);
      const auto& o = m->info.origin;
      j = {{"frame_id", m->header.frame_id},
           {"stamp_ns", time_ns(m->header.stamp)},
           {"resolution_m", m->info.resolution},
           {"origin_m", {o.position.x, o.position.y}},
           {"orientation", {o.orientation.x, o.orientation.y, o.orientation.z, o.orientation.w}},
           {"width", m->info.width},
           {"height", m->info.height},
           {"data_length", m->data._length}};
      break;
    }
    case Topic::kRosPoses: {
      const auto* m = static_cast<const geometry_msgs_msg_dds__PoseArray_*>(raw);
      nlohmann::json poses = nlohmann::json::array();
      for (uint32_t i = 0; i < m->poses._length; ++i) {
        const auto& p = m->poses._buffer[i];
        poses.push_back(
            {p.position.x, p.position.y, 2 * std::atan2(p.orientation.z, p.orientation.w)});
      }
      j = {{"frame_id", m->header.frame_id},
           {"stamp_ns", time_ns(m->header.stamp)},
           {"poses", poses}};
      break;
    }
  }
  return s;
}

}  // namespace

bool parse_topic(const std::string& name, Topic& out) {
  for (const auto& i : kTopics)
    if (name == i.arg) {
      out = i.topic;
      return true;
    }
  return false;
}

const char* topic_name(Topic t) {
  return info(t).name;
}

struct Subscriber::Entities {
  dds_entity_t participant = 0, reader = 0, publications = 0, waitset = 0;
  ~Entities() {
    if (participant > 0) dds_delete(participant);
  }
};

std::unique_ptr<Subscriber> Subscriber::create(const DdsOptions& options, Topic topic,
                                               std::string& error) {
  std::unique_ptr<Subscriber> s(new Subscriber());
  s->topic_ = topic;
  s->e_ = std::make_unique<Entities>();
  Entities& e = *s->e_;
  e.participant = create_participant(options, error);
  if (e.participant < 0) return nullptr;
  const TopicInfo& t = info(topic);
  const dds_entity_t tp = dds_create_topic(e.participant, t.desc, t.name, nullptr, nullptr);
  if (tp < 0) {
    error = std::string("DDS topic ") + t.name + ": " + dds_strretcode(tp);
    return nullptr;
  }
  dds_qos_t* q = t.latched ? latched_qos() : stream_qos();
  if (!t.latched) dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1000);  // the reader keeps up
  e.reader = dds_create_reader(e.participant, tp, q, nullptr);
  dds_delete_qos(q);
  if (e.reader < 0) {
    error = std::string("DDS reader ") + t.name + ": " + dds_strretcode(e.reader);
    return nullptr;
  }
  e.publications =
      dds_create_reader(e.participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  e.waitset = dds_create_waitset(e.participant);
  const dds_entity_t cond = dds_create_readcondition(e.reader, DDS_ANY_STATE);
  dds_waitset_attach(e.waitset, cond, 0);
  return s;
}

Subscriber::~Subscriber() = default;

bool Subscriber::take(double timeout_s, std::vector<Sample>& out) {
  const size_t before = out.size();
  const dds_duration_t timeout = static_cast<dds_duration_t>(timeout_s * 1e9);
  if (dds_waitset_wait(e_->waitset, nullptr, 0, timeout) <= 0) return false;
  constexpr int kBatch = 64;
  void* samples[kBatch] = {nullptr};
  dds_sample_info_t infos[kBatch];
  for (;;) {
    const int n = dds_take(e_->reader, samples, infos, kBatch, kBatch);
    if (n <= 0) break;
    const int64_t now = unix_ns();
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      Sample s = convert(topic_, samples[i]);
      s.received_ns = now;
      out.push_back(std::move(s));
    }
    dds_return_loan(e_->reader, samples, n);
    if (n < kBatch) break;
  }
  return out.size() > before;
}

std::vector<std::string> Subscriber::writer_types() {
  std::vector<std::string> types;
  constexpr int kMax = 1024;
  std::vector<void*> samples(kMax, nullptr);
  std::vector<dds_sample_info_t> infos(kMax);
  const int n = dds_read(e_->publications, samples.data(), infos.data(), kMax, kMax);
  for (int i = 0; i < n; ++i) {
    const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
    if (infos[i].valid_data && ep->topic_name && ep->type_name &&
        std::string(ep->topic_name) == topic_name(topic_))
      types.push_back(ep->type_name);
  }
  if (n > 0) dds_return_loan(e_->publications, samples.data(), n);
  return types;
}

}  // namespace swarm::dds
