// A run recorded as an MCAP file of ROS 2 messages (profile ros2, schemas ros2msg, messages
// cdr, as rosbag2 writes them), made as the run steps: a step observer. Log time is simulated
// time from the run's start (step k at k control periods). Topics:
//   /poses        geometry_msgs/msg/PoseArray   where the robots believe they are (frame map)
//   /tf           tf2_msgs/msg/TFMessage        map -> robot_K/base_link, the same poses
//   /tf_static    tf2_msgs/msg/TFMessage        robot_K/base_link -> robot_K/ps0..ps7, at 0
//   /robot_K/ir   sensor_msgs/msg/Range         8 per recorded step, one per sensor frame:
//                                               the reading's distance by the IR table
//   /truth/poses  geometry_msgs/msg/PoseArray   the true poses (localisation on only)
//   /rab/links    visualization_msgs/msg/MarkerArray  a line per pair of robots that heard
//                                               each other (green) or one the other (orange)
//   /rab/connected_fraction  std_msgs/msg/Float64    the share of steps so far connected
//   /map          nav_msgs/msg/OccupancyGrid    the shared map every second and at the end
// (the R&B topics when R&B is on, the map when the run builds one), and a metadata record
// "swarmmap.run" with the run's identity.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mcap/mcap_writer.h"
#include "swarm/simulation.h"

namespace swarm::mcap {

struct RecordingOptions {
  Compression compression = Compression::kZstd;
  // poses, tf, IR, links and the connected fraction after every k-th step; the map after
  // every map_every_steps-th (0: every simulated second). The last step is always recorded.
  int64_t every_steps = 1;
  int64_t map_every_steps = 0;
  // bounds (0: none): the strides grow, as bounded_options() makes them for the run's swarm,
  // length and map, so that about max_poses robot poses and max_map_cells map cells are recorded
  int64_t max_poses = 0;
  int64_t max_map_cells = 0;
};

// The strides that keep a recording of `robots` x `steps` within about `max_poses` recorded
// poses and `max_map_cells` recorded map cells.
RecordingOptions bounded_options(int robots, int64_t steps, double control_period_s,
                                 int64_t map_cells, int64_t max_poses, int64_t max_map_cells);

// What the server stores of a run (a generation's recorded trial, a replay run): zstd, within
// about 100,000 recorded poses and 2e7 recorded map cells.
RecordingOptions stored_recording_options();

// A genome's weights as a metadata value: comma-separated, each to 17 significant digits (read
// back exactly)
std::string genes_text(const std::vector<double>& genes);

class RunRecorder final : public StepObserver {
 public:
  // `steps`: the steps the run is to take (its last, or the one a failure ends it at, is
  // recorded whatever the strides); `identity` goes to the metadata record beside what the
  // recorder knows (arena, robots, steps, seed, control period, localisation).
  RunRecorder(Writer::Sink sink, RecordingOptions options, int64_t steps, Metadata identity);
  ~RunRecorder() override;
  void on_step(const Simulation& sim) override;
  // After the run: closes the file. False when the sink could not write it.
  bool finish();
  uint64_t bytes() const;

 private:
  struct Channels;
  void start(const Simulation& sim);
  void record_step(const Simulation& sim, uint64_t ns);
  void record_map(const Simulation& sim, uint64_t ns);

  std::unique_ptr<Writer> writer_;
  RecordingOptions options_;
  int64_t steps_;
  Metadata identity_;
  std::unique_ptr<Channels> ch_;
  int64_t connected_steps_ = 0, seen_steps_ = 0;
  std::vector<int> scratch_;
};

// A run recorded into memory (what the server stores): a recorder writing into a string.
class MemoryRecording {
 public:
  MemoryRecording(RecordingOptions options, int64_t steps, Metadata identity);
  MemoryRecording(const MemoryRecording&) = delete;  // (the recorder writes through `this`)
  MemoryRecording& operator=(const MemoryRecording&) = delete;
  StepObserver* observer() { return &recorder_; }
  // After the run: the file, closed.
  std::string finish();

 private:
  std::string bytes_;
  RunRecorder recorder_;
};

}  // namespace swarm::mcap
