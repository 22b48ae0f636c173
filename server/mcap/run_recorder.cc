#include "mcap/run_recorder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "mcap/ros2_messages.h"
#include "swarm/mapping.h"

namespace swarm::mcap {

namespace {

// rosbag2's QoS of a recorded topic (Humble's YAML): reliable, volatile or transient local
std::string qos_yaml(bool transient_local) {
  const char* never = "\n    sec: 2147483647\n    nsec: 4294967295";
  return std::string("- history: 3\n  depth: 0\n  reliability: 1\n  durability: ") +
         (transient_local ? "1" : "2") + "\n  deadline:" + never + "\n  lifespan:" + never +
         "\n  liveliness: 1\n  liveliness_lease_duration:" + never +
         "\n  avoid_ros_namespace_conventions: false";
}

constexpr float kIrFieldOfView_rad = 0.26f;  // for display: the simulated sensor is one ray

std::vector<ros2::Pose2D> pose2d(const std::vector<Pose2>& poses) {
  std::vector<ros2::Pose2D> out;
  out.reserve(poses.size());
  for (const Pose2& p : poses) out.push_back({p.x_m, p.y_m, p.yaw_rad});
  return out;
}

// control steps in a simulated second (the map's default stride)
int64_t steps_per_second(double control_period_s) {
  return std::max<int64_t>(1, std::llround(1.0 / control_period_s));
}

std::string robot_frame(int k) {
  return "robot_" + std::to_string(k) + "/base_link";
}

}  // namespace

struct RunRecorder::Channels {
  uint16_t poses = 0, tf = 0, tf_static = 0, truth = 0, links = 0, connected = 0, map = 0;
  std::vector<uint16_t> ir;                              // per robot
  std::vector<std::string> robot_frames, sensor_frames;  // robot_K/base_link; robot_K/psN
  uint64_t period_ns = 0;
  int64_t map_every = 1;
  float ir_min_m = 0, ir_max_m = 0;
  double ir_far_m = 0;  // the table's far end, as ir_distance_from_raw() gives it
  IrTable ir_table;
};

std::string genes_text(const std::vector<double>& genes) {
  std::string out;
  for (double g : genes) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%.17g", out.empty() ? "" : ",", g);
    out += buf;
  }
  return out;
}

RecordingOptions bounded_options(int robots, int64_t steps, double control_period_s,
                                 int64_t map_cells, int64_t max_poses, int64_t max_map_cells) {
  RecordingOptions o;
  const int64_t poses = std::max<int64_t>(1, robots) * std::max<int64_t>(1, steps);
  o.every_steps = std::max<int64_t>(1, (poses + max_poses - 1) / max_poses);
  const int64_t second = steps_per_second(control_period_s);
  const int64_t maps = steps / second + 1;
  const int64_t fit = std::max<int64_t>(1, max_map_cells / std::max<int64_t>(1, map_cells));
  o.map_every_steps = maps <= fit ? second : second * ((maps + fit - 1) / fit);
  return o;
}

RecordingOptions stored_recording_options() {
  RecordingOptions o;
  o.max_poses = 100'000;
  o.max_map_cells = 20'000'000;
  return o;
}

RunRecorder::RunRecorder(Writer::Sink sink, RecordingOptions options, int64_t steps,
                         Metadata identity)
    : options_(options), steps_(steps), identity_(std::move(identity)) {
  WriterOptions w;
  w.compression = options_.compression;
  writer_ = std::make_unique<Writer>(std::move(sink), w);
  options_.every_steps = std::max<int64_t>(1, options_.every_steps);
}

RunRecorder::~RunRecorder() = default;

uint64_t RunRecorder::bytes() const {
  return writer_->bytes_written();
}

void RunRecorder::start(const Simulation& sim) {
  ch_ = std::make_unique<Channels>();
  Channels& c = *ch_;
  const SimulationSpec& spec = sim.spec();
  Writer& w = *writer_;
  auto schema = [&](const std::string& type) {
    return w.add_schema(type, "ros2msg", ros2::definition(type));
  };
  const Metadata qos{{"offered_qos_profiles", qos_yaml(false)}};
  const uint16_t pose_array = schema("geometry_msgs/msg/PoseArray");
  const uint16_t tf = schema("tf2_msgs/msg/TFMessage");
  const uint16_t range = schema("sensor_msgs/msg/Range");
  c.poses = w.add_channel(pose_array, "/poses", "cdr", qos);
  c.tf = w.add_channel(tf, "/tf", "cdr", qos);
  c.tf_static = w.add_channel(tf, "/tf_static", "cdr", {{"offered_qos_profiles", qos_yaml(true)}});
  if (spec.localisation.mode != Localisation::kGroundTruth)
    c.truth = w.add_channel(pose_array, "/truth/poses", "cdr", qos);
  for (int k = 0; k < sim.num_robots(); ++k) {
    c.ir.push_back(w.add_channel(range, "/robot_" + std::to_string(k) + "/ir", "cdr", qos));
    c.robot_frames.push_back(robot_frame(k));
    for (int s = 0; s < kNumIr; ++s)
      c.sensor_frames.push_back("robot_" + std::to_string(k) + "/ps" + std::to_string(s));
  }
  if (spec.rab.enabled) {
    c.links = w.add_channel(schema("visualization_msgs/msg/MarkerArray"), "/rab/links", "cdr", qos);
    c.connected =
        w.add_channel(schema("std_msgs/msg/Float64"), "/rab/connected_fraction", "cdr", qos);
  }
  if (sim.shared_map())
    c.map = w.add_channel(schema("nav_msgs/msg/OccupancyGrid"), "/map", "cdr",
                          {{"offered_qos_profiles", qos_yaml(true)}});
  c.period_ns = static_cast<uint64_t>(std::llround(spec.physics.control_period_s * 1e9));
  if (options_.max_poses > 0 || options_.max_map_cells > 0) {
    const int64_t cells =
        sim.shared_map() ? static_cast<int64_t>(sim.shared_map()->geometry().size()) : 0;
    // (a bound of 0 is none: its stride is not taken)
    const RecordingOptions b = bounded_options(
        sim.num_robots(), steps_, spec.physics.control_period_s, cells,
        std::max<int64_t>(1, options_.max_poses), std::max<int64_t>(1, options_.max_map_cells));
    if (options_.max_poses > 0)
      options_.every_steps = std::max(options_.every_steps, b.every_steps);
    if (options_.max_map_cells > 0 && options_.map_every_steps == 0)
      options_.map_every_steps = b.map_every_steps;
  }
  c.map_every = options_.map_every_steps > 0 ? options_.map_every_steps
                                             : steps_per_second(spec.physics.control_period_s);
  c.ir_table = spec.ir.table;
  c.ir_min_m = static_cast<float>(c.ir_table.empty() ? webots_ir_table().front().distance_m
                                                     : c.ir_table.front().distance_m);
  c.ir_far_m =
      c.ir_table.empty() ? webots_ir_table().back().distance_m : c.ir_table.back().distance_m;
  c.ir_max_m = static_cast<float>(c.ir_far_m);

  Metadata run = identity_;
  auto given = [&](const char* key, const std::string& value) { run.emplace(key, value); };
  given("arena", spec.arena.name);
  given("robots", std::to_string(spec.robots));
  given("steps", std::to_string(steps_));
  given("seed", std::to_string(spec.seed));
  given("control_period_s", std::to_string(spec.physics.control_period_s));
  given("localisation", localisation_name(spec.localisation.mode));
  given("rab", spec.rab.enabled ? "on" : "off");
  given("record_every_steps", std::to_string(options_.every_steps));
  given("map_every_steps", std::to_string(c.map_every));
  w.write_metadata("swarmmap.run", run);

  // each sensor's frame on its robot, once
  std::vector<ros2::TfEdge> mounts;
  for (int k = 0; k < sim.num_robots(); ++k)
    for (int s = 0; s < kNumIr; ++s) {
      const IrMount& m = epuck_ir_mounts()[s];
      mounts.push_back({c.robot_frames[k],
                        c.sensor_frames[static_cast<size_t>(k) * kNumIr + s],
                        {m.position_m.x, m.position_m.y, m.yaw_rad}});
    }
  w.write_message(c.tf_static, 0, ros2::tf_message(0, mounts));
}

void RunRecorder::on_step(const Simulation& sim) {
  if (!ch_) start(sim);
  const Channels& c = *ch_;
  ++seen_steps_;
  connected_steps_ += comm_connected(sim.frames(), &scratch_);
  const int64_t k = sim.steps_done();
  const bool last = k >= steps_ || sim.health().failed();
  const bool map_step = c.map && (k % c.map_every == 0 || last);
  const uint64_t ns = static_cast<uint64_t>(k) * c.period_ns;
  if (k % options_.every_steps == 0 || last) record_step(sim, ns);
  if (map_step) record_map(sim, ns);
}

void RunRecorder::record_step(const Simulation& sim, uint64_t ns) {
  const Channels& c = *ch_;
  Writer& w = *writer_;
  const std::vector<Pose2>& believed = sim.believed_poses();
  w.write_message(c.poses, ns, ros2::pose_array(ns, "map", pose2d(believed)));
  std::vector<ros2::TfEdge> edges;
  for (size_t k = 0; k < believed.size(); ++k)
    edges.push_back(
        {"map", c.robot_frames[k], {believed[k].x_m, believed[k].y_m, believed[k].yaw_rad}});
  w.write_message(c.tf, ns, ros2::tf_message(ns, edges));
  if (c.truth) w.write_message(c.truth, ns, ros2::pose_array(ns, "map", pose2d(sim.poses())));
  const std::vector<SensorFrame>& frames = sim.frames();
  for (size_t k = 0; k < frames.size(); ++k)
    for (int s = 0; s < kNumIr; ++s) {
      const double d = ir_distance_from_raw(c.ir_table, frames[k].ir_raw[s]);
      // nothing seen: the reading is the table's far end or below (REP 117: +inf)
      const float range =
          d >= c.ir_far_m ? std::numeric_limits<float>::infinity() : static_cast<float>(d);
      w.write_message(c.ir[k], ns,
                      ros2::ir_range(ns, c.sensor_frames[k * kNumIr + s], kIrFieldOfView_rad,
                                     c.ir_min_m, c.ir_max_m, range));
    }
  if (c.links) {
    // a link = a pair; both ways heard or one way, at where the robots are
    std::vector<std::pair<std::pair<int, int>, int>> pairs;  // ((low, high), directions)
    for (size_t k = 0; k < frames.size(); ++k)
      for (const RabMessage& m : frames[k].rab) {
        const std::pair<int, int> p{std::min<int>(k, m.sender), std::max<int>(k, m.sender)};
        auto it = std::find_if(pairs.begin(), pairs.end(), [&](auto& e) { return e.first == p; });
        if (it == pairs.end())
          pairs.push_back({p, 1});
        else
          ++it->second;
      }
    std::sort(pairs.begin(), pairs.end());
    const std::vector<Pose2>& truth = sim.poses();
    std::vector<ros2::Point3> points;
    std::vector<ros2::Rgba> colors;
    for (const auto& [p, ways] : pairs) {
      const ros2::Rgba col = ways > 1 ? ros2::Rgba{0.2f, 0.8f, 0.2f, 1} : ros2::Rgba{1, 0.6f, 0, 1};
      for (int r : {p.first, p.second}) {
        points.push_back({truth[r].x_m, truth[r].y_m, 0.02});
        colors.push_back(col);
      }
    }
    w.write_message(c.links, ns, ros2::line_list(ns, "map", "rab", 0.005, points, colors));
    w.write_message(c.connected, ns,
                    ros2::float64(static_cast<double>(connected_steps_) / seen_steps_));
  }
}

void RunRecorder::record_map(const Simulation& sim, uint64_t ns) {
  const OccupancyGrid& g = sim.shared_map()->grid();
  const std::vector<int8_t> cells = ros_map(g);
  writer_->write_message(ch_->map, ns,
                         ros2::occupancy_grid(ns, "map",
                                              {g.resolution_m, g.origin_x_m, g.origin_y_m,
                                               static_cast<uint32_t>(g.width),
                                               static_cast<uint32_t>(g.height), &cells}));
}

bool RunRecorder::finish() {
  writer_->finish();
  return writer_->ok();
}

MemoryRecording::MemoryRecording(RecordingOptions options, int64_t steps, Metadata identity)
    : recorder_(
          [this](std::string_view b) {
            bytes_.append(b);
            return true;
          },
          options, steps, std::move(identity)) {}

std::string MemoryRecording::finish() {
  recorder_.finish();
  return std::move(bytes_);
}

}  // namespace swarm::mcap
