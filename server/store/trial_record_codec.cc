#include "store/trial_record_codec.h"

#include <zlib.h>

#include <cstring>
#include <stdexcept>

#include "codec/bytes.h"
#include "codec/trial_result_bytes.h"

namespace swarm::store {

namespace {

constexpr char kMagic[4] = {'S', 'W', 'T', 'R'};
constexpr size_t kHeader = 16;  // magic, format, raw size (u64)
constexpr uint64_t kMaxRaw = 64ull << 20;

using Writer = codec::ByteWriter;
using Reader = codec::ByteReader;
using codec::get_field_metrics;
using codec::get_trial_result;
using codec::put_field_metrics;
using codec::put_trial_result;

void put_pose(Writer& w, const Pose2& p) {
  w.put(p.x_m);
  w.put(p.y_m);
  w.put(p.yaw_rad);
}
Pose2 get_pose(Reader& r) {
  Pose2 p;
  p.x_m = r.get<double>();
  p.y_m = r.get<double>();
  p.yaw_rad = r.get<double>();
  return p;
}

}  // namespace

std::string encode_trial_record(const TrialRecord& t) {
  Writer w;
  w.put<int32_t>(t.generation);
  w.put<int32_t>(t.genome_index);
  w.put<int32_t>(t.trial);
  w.put<uint64_t>(t.seed);
  w.put<int64_t>(t.steps);
  w.put<int32_t>(t.path_stride_steps);
  put_trial_result(w, t.result);
  const OccupancyGrid& g = t.grid;
  w.put<double>(g.origin_x_m);
  w.put<double>(g.origin_y_m);
  w.put<double>(g.resolution_m);
  w.put<int32_t>(g.width);
  w.put<int32_t>(g.height);
  w.put_array(g.log_odds.data(), g.log_odds.size());
  w.put_array(g.visited.data(), g.visited.size());
  w.put<uint32_t>(static_cast<uint32_t>(t.paths.size()));
  for (const auto& path : t.paths) {
    w.put<uint32_t>(static_cast<uint32_t>(path.size()));
    for (const Pose2& p : path) {
      w.put<float>(static_cast<float>(p.x_m));
      w.put<float>(static_cast<float>(p.y_m));
      w.put<float>(static_cast<float>(p.yaw_rad));
    }
  }
  w.put<uint32_t>(static_cast<uint32_t>(t.final_poses.size()));
  for (const Pose2& p : t.final_poses) put_pose(w, p);
  put_field_metrics(w, t.result);

  const std::string& raw = w.bytes();
  uLongf packed_size = compressBound(raw.size());
  std::string out(kHeader + packed_size, '\0');
  // level 1: most of the size gain of the default at a third of its time (the commit's budget)
  if (compress2(reinterpret_cast<Bytef*>(&out[kHeader]), &packed_size,
                reinterpret_cast<const Bytef*>(raw.data()), raw.size(), 1) != Z_OK)
    throw std::runtime_error("trial record: compression failed");
  out.resize(kHeader + packed_size);
  std::memcpy(&out[0], kMagic, 4);
  const uint32_t format = kTrialRecordFormat;
  const uint64_t raw_size = raw.size();
  std::memcpy(&out[4], &format, 4);
  std::memcpy(&out[8], &raw_size, 8);
  return out;
}

std::optional<TrialRecord> decode_trial_record(const std::string& bytes) {
  if (bytes.size() < kHeader || std::memcmp(bytes.data(), kMagic, 4) != 0) return std::nullopt;
  uint32_t format = 0;
  uint64_t raw_size = 0;
  std::memcpy(&format, &bytes[4], 4);
  std::memcpy(&raw_size, &bytes[8], 8);
  if (format < 1 || format > kTrialRecordFormat || raw_size > kMaxRaw) return std::nullopt;
  std::string raw(raw_size, '\0');
  uLongf got = raw_size;
  if (uncompress(reinterpret_cast<Bytef*>(raw.data()), &got,
                 reinterpret_cast<const Bytef*>(&bytes[kHeader]), bytes.size() - kHeader) != Z_OK ||
      got != raw_size)
    return std::nullopt;
  Reader r(raw);
  TrialRecord t;
  t.generation = r.get<int32_t>();
  t.genome_index = r.get<int32_t>();
  t.trial = r.get<int32_t>();
  t.seed = r.get<uint64_t>();
  t.steps = r.get<int64_t>();
  t.path_stride_steps = r.get<int32_t>();
  if (!get_trial_result(r, t.result)) return std::nullopt;
  OccupancyGrid& g = t.grid;
  g.origin_x_m = r.get<double>();
  g.origin_y_m = r.get<double>();
  g.resolution_m = r.get<double>();
  g.width = r.get<int32_t>();
  g.height = r.get<int32_t>();
  if (!r.ok() || g.width < 0 || g.height < 0 ||
      static_cast<uint64_t>(g.width) * static_cast<uint64_t>(g.height) > kMaxMapCells)
    return std::nullopt;
  g.log_odds.resize(g.size());
  g.visited.resize(g.size());
  if (!r.get_array(g.log_odds.data(), g.size()) || !r.get_array(g.visited.data(), g.size()))
    return std::nullopt;
  const uint32_t paths = r.get<uint32_t>();
  if (!r.ok() || paths > static_cast<uint32_t>(kMaxRobots)) return std::nullopt;
  t.paths.resize(paths);
  for (auto& path : t.paths) {
    const uint32_t n = r.get<uint32_t>();
    if (!r.ok() || n > kMaxRecordedPoses + 2 * kMaxRobots) return std::nullopt;
    path.resize(n);
    for (Pose2& p : path) {
      p.x_m = r.get<float>();
      p.y_m = r.get<float>();
      p.yaw_rad = r.get<float>();
    }
  }
  const uint32_t finals = r.get<uint32_t>();
  if (!r.ok() || finals > static_cast<uint32_t>(kMaxRobots)) return std::nullopt;
  t.final_poses.resize(finals);
  for (Pose2& p : t.final_poses) p = get_pose(r);
  if (format >= 2 && !get_field_metrics(r, t.result)) return std::nullopt;
  if (!r.ok() || !r.at_end()) return std::nullopt;
  return t;
}

}  // namespace swarm::store
