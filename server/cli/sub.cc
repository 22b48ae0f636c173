// `swarmmap sub`: subscribes to one of swarmmap's DDS topics and prints what arrives; saves a
// received map as PNG or JSON. Exits 0 once it has what was asked, 3 on timeout.
#include <chrono>
#include <cstdio>
#include <fstream>

#include "app/args.h"
#include "cli/commands.h"
#include "dds/subscriber.h"
#include "render/map_png.h"

namespace swarm::cli {

namespace {

constexpr int kExitTimeout = 3;

bool is_terminal(const std::string& state) {
  return state == "SUCCEEDED" || state == "FAILED" || state == "CANCELLED";
}

double ms(int64_t ns) {
  return static_cast<double>(ns) / 1e6;
}

void print(dds::Topic t, const dds::Sample& s) {
  const nlohmann::json& d = s.data;
  switch (t) {
    case dds::Topic::kProgress:
    case dds::Topic::kRosProgress:
      std::printf(
          "progress %s %s generation %d/%d best %.6g mean %.6g best_so_far %.6g "
          "latency_ms %.3f",
          d.value("job_id", "?").c_str(), d.value("state", "?").c_str(), d.value("generation", 0),
          d.value("generations", 0), d.value("best", 0.0), d.value("mean", 0.0),
          d.value("best_so_far", 0.0), ms(s.received_ns - d.value("stamp_ns", int64_t{0})));
      // (the validation champion, the job's result, once a generation is validated)
      if (d.value("champion_generation", -1) >= 0)
        std::printf(" champion generation %d score %.6g connected %.4g",
                    d.value("champion_generation", -1), d.value("champion_score", 0.0),
                    d.value("champion_connected_fraction", 0.0));
      std::printf("\n");
      break;
    case dds::Topic::kMap:
      std::printf(
          "map %s generation %d %dx%d coverage %.4f precision %.4f recall %.4f "
          "latency_ms %.3f since_generation_end_ms %.3f\n",
          d.value("job_id", "?").c_str(), d.value("generation", 0), d.value("width", 0),
          d.value("height", 0), d.value("coverage", 0.0), d.value("occupied_precision", 0.0),
          d.value("occupied_recall", 0.0), ms(s.received_ns - d.value("stamp_ns", int64_t{0})),
          ms(s.received_ns - d.value("generation_end_ns", int64_t{0})));
      break;
    case dds::Topic::kRosMap:
      std::printf("ros-map frame %s %dx%d resolution %.4g data %d latency_ms %.3f\n",
                  d.value("frame_id", "?").c_str(), d.value("width", 0), d.value("height", 0),
                  d.value("resolution_m", 0.0), d.value("data_length", 0),
                  ms(s.received_ns - d.value("stamp_ns", int64_t{0})));
      break;
    case dds::Topic::kPoses:
      std::printf("poses %s run %d %s seed %lld step %lld robots %zu links %zu\n",
                  d.value("replay_id", "?").c_str(), d.value("run", 0),
                  d.value("arena", "?").c_str(), static_cast<long long>(d.value("seed", 0LL)),
                  static_cast<long long>(d.value("step", 0LL)), d["robots"].size(),
                  d["links"].size());
      break;
    case dds::Topic::kRosPoses:
      std::printf("ros-poses frame %s poses %zu\n", d.value("frame_id", "?").c_str(),
                  d["poses"].size());
      break;
  }
}

// The sample as a file: maps as the map JSON of the REST API (ROS convention), others as is.
bool save(dds::Topic t, const dds::Sample& s, const std::string& json_path,
          const std::string& png_path) {
  const bool is_map = t == dds::Topic::kMap || t == dds::Topic::kRosMap;
  if (!json_path.empty()) {
    nlohmann::json doc = s.data;
    if (is_map) {
      doc["convention"] = "ros";
      doc["frame"] = "map";
      doc["cells"] = nlohmann::json::array();
      for (int8_t c : s.cells) doc["cells"].push_back(static_cast<int>(c));
    }
    std::ofstream out(json_path, std::ios::binary);
    out << doc.dump() << "\n";
    if (!out) {
      std::fprintf(stderr, "swarmmap sub: cannot write %s\n", json_path.c_str());
      return false;
    }
  }
  if (!png_path.empty()) {
    std::string error;
    if (!render::write_ros_map_png(s.data.value("width", 0), s.data.value("height", 0), s.cells,
                                   png_path, &error)) {
      std::fprintf(stderr, "swarmmap sub: %s\n", error.c_str());
      return false;
    }
  }
  return true;
}

}  // namespace

int sub_main(const std::vector<std::string>& argv) {
  const Args args(
      argv,
      {"topic", "job", "count", "generation", "png", "json", "timeout", "domain", "dds-config"},
      {"once", "until-done", "quiet"});
  dds::Topic topic;
  const std::string name = args.required("topic");
  if (!dds::parse_topic(name, topic))
    throw UsageError(
        "--topic: expected progress, map, poses, ros-progress, ros-map or "
        "ros-poses, got '" +
        name + "'");
  const std::string job = args.str("job", "");
  const int64_t count = args.integer("count", args.flag("once") ? 1 : 0, 1, 1000000000);
  const bool until_done = args.flag("until-done");
  const int64_t generation = args.integer("generation", -1, 0, 1000000);
  // --until-done waits as long as the job runs (a queued job may wait long for its turn);
  // otherwise 30 s. --timeout 0: no limit.
  const double timeout = args.number("timeout", until_done ? 0 : 30, 0, 31536000);
  const std::string png = args.str("png", ""), json = args.str("json", "");
  const bool is_map = topic == dds::Topic::kMap || topic == dds::Topic::kRosMap;
  const bool is_progress = topic == dds::Topic::kProgress || topic == dds::Topic::kRosProgress;
  if (!png.empty() && !is_map) throw UsageError("--png: only for map topics");
  if (until_done && !is_progress) throw UsageError("--until-done: only for progress topics");
  if (generation >= 0 && topic != dds::Topic::kMap && !is_progress)
    throw UsageError("--generation: only for map and progress topics");
  dds::DdsOptions options;
  options.domain_id = static_cast<int>(args.integer("domain", 0, 0, dds::kMaxDomainId));
  options.config_uri = args.str("dds-config", "");
  const bool quiet = args.flag("quiet");

  std::string error;
  auto sub = dds::Subscriber::create(options, topic, error);
  if (!sub) {
    std::fprintf(stderr, "swarmmap sub: %s\n", error.c_str());
    return kExitFailure;
  }
  // (a line a script or test can wait on: from here on, writers are discovered)
  std::fprintf(stderr, "swarmmap sub: reading %s on domain %d\n", dds::topic_name(topic),
               options.domain_id);
  using clock = std::chrono::steady_clock;
  const auto deadline = timeout > 0 ? clock::now() + std::chrono::duration_cast<clock::duration>(
                                                         std::chrono::duration<double>(timeout))
                                    : clock::time_point::max();
  // --until-done without --job follows the first job it hears of that has not ended, and says
  // which (it ended at the first sample of any job, often another than the one submitted)
  std::string following = job;
  const bool ros = topic == dds::Topic::kRosMap || topic == dds::Topic::kRosPoses ||
                   topic == dds::Topic::kRosProgress;
  bool told_type = false;
  auto tell_types = [&] {
    for (const std::string& t : sub->writer_types()) {
      std::printf("writer on %s: type %s\n", dds::topic_name(topic), t.c_str());
      told_type = true;
    }
    std::fflush(stdout);
  };
  int64_t got = 0;
  dds::Sample last;
  std::vector<dds::Sample> samples;
  while (clock::now() < deadline) {
    const double left =
        timeout > 0 ? std::chrono::duration<double>(deadline - clock::now()).count() : 1.0;
    samples.clear();
    sub->take(std::min(left, 0.25), samples);
    if (!told_type) tell_types();
    for (const dds::Sample& s : samples) {
      // ROS maps and poses carry no job id: every sample counts
      const std::string id = s.data.value(topic == dds::Topic::kPoses ? "replay_id" : "job_id", "");
      if (until_done && following.empty()) {
        if (is_terminal(s.data.value("state", ""))) continue;  // (an ended job, heard late)
        following = id;
        std::fprintf(stderr, "swarmmap sub: following %s until it ends (--job names one)\n",
                     id.c_str());
      }
      if (!following.empty() && !(ros && !is_progress) && id != following) continue;
      if (!quiet) print(topic, s);
      std::fflush(stdout);
      last = s;
      ++got;
      bool done = count > 0 && got >= count;
      if (until_done && is_terminal(s.data.value("state", ""))) done = true;
      if (generation >= 0 && s.data.value("generation", -1) >= generation) done = true;
      if (done) {
        if (ros && !told_type) tell_types();
        return save(topic, last, json, png) ? kExitOk : kExitFailure;
      }
    }
  }
  const bool asked = count > 0 || until_done || generation >= 0;
  if (!asked && got > 0) return save(topic, last, json, png) ? kExitOk : kExitFailure;
  std::fprintf(stderr, "swarmmap sub: timed out after %g s on %s (%lld samples%s)\n", timeout,
               dds::topic_name(topic), static_cast<long long>(got),
               job.empty() ? "" : (" for " + job).c_str());
  return kExitTimeout;
}

}  // namespace swarm::cli
