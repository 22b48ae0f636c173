#include "store/replay_run_codec.h"

#include <zlib.h>

#include <cstring>
#include <stdexcept>

namespace swarm::store {

namespace {
constexpr char kMapMagic[4] = {'R', 'M', 'A', 'P'};
constexpr char kTextMagic[4] = {'Z', 'T', 'X', 'T'};
constexpr uint32_t kMapFormat = 1;
constexpr uint64_t kMaxRawBytes = uint64_t(1) << 32;  // a map of 4 G cells is no map of ours
constexpr size_t kMapFields = 2 * 4 + 3 * 8;

// magic, then the raw size (uint64), then the deflated raw bytes
std::string pack(const char magic[4], const std::string& raw) {
  uLongf packed = compressBound(raw.size());
  std::string out(12 + packed, '\0');
  if (compress2(reinterpret_cast<Bytef*>(&out[12]), &packed,
                reinterpret_cast<const Bytef*>(raw.data()), raw.size(), 1) != Z_OK)
    throw std::runtime_error("replay run: compression failed");
  out.resize(12 + packed);
  std::memcpy(&out[0], magic, 4);
  const uint64_t n = raw.size();
  std::memcpy(&out[4], &n, 8);
  return out;
}

// into any byte container (a map's cells are inflated in place: no second copy of them)
template <class Bytes>
bool unpack_into(const char magic[4], std::string_view bytes, Bytes& raw) {
  if (bytes.size() < 12 || std::memcmp(bytes.data(), magic, 4) != 0) return false;
  uint64_t n = 0;
  std::memcpy(&n, bytes.data() + 4, 8);
  if (n > kMaxRawBytes) return false;
  raw.resize(n);
  uLongf got = n;
  return uncompress(reinterpret_cast<Bytef*>(raw.data()), &got,
                    reinterpret_cast<const Bytef*>(bytes.data() + 12), bytes.size() - 12) == Z_OK &&
         got == n;
}

template <class T>
void put(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
T get(const std::vector<int8_t>& s, size_t& at) {
  T v;
  std::memcpy(&v, s.data() + at, sizeof v);
  at += sizeof v;
  return v;
}
}  // namespace

RosMap ros_map_of(const OccupancyGrid& grid) {
  RosMap m;
  m.width = grid.width;
  m.height = grid.height;
  m.resolution_m = grid.resolution_m;
  m.origin_x_m = grid.origin_x_m;
  m.origin_y_m = grid.origin_y_m;
  m.cells = ros_map(grid);
  return m;
}

std::string encode_ros_map(const RosMap& map) {
  std::string raw;
  raw.reserve(4 + kMapFields + map.cells.size());
  put<uint32_t>(raw, kMapFormat);
  put<int32_t>(raw, map.width);
  put<int32_t>(raw, map.height);
  put<double>(raw, map.resolution_m);
  put<double>(raw, map.origin_x_m);
  put<double>(raw, map.origin_y_m);
  raw.append(reinterpret_cast<const char*>(map.cells.data()), map.cells.size());
  return pack(kMapMagic, raw);
}

std::optional<RosMap> decode_ros_map(std::string_view bytes) {
  RosMap m;
  std::vector<int8_t>& raw = m.cells;  // the header, then the cells
  if (!unpack_into(kMapMagic, bytes, raw) || raw.size() < 4 + kMapFields) return std::nullopt;
  size_t at = 0;
  if (get<uint32_t>(raw, at) != kMapFormat) return std::nullopt;
  m.width = get<int32_t>(raw, at);
  m.height = get<int32_t>(raw, at);
  m.resolution_m = get<double>(raw, at);
  m.origin_x_m = get<double>(raw, at);
  m.origin_y_m = get<double>(raw, at);
  if (m.width < 1 || m.height < 1 || !(m.resolution_m > 0) ||
      static_cast<uint64_t>(m.width) * static_cast<uint64_t>(m.height) != raw.size() - at)
    return std::nullopt;
  raw.erase(raw.begin(), raw.begin() + static_cast<std::ptrdiff_t>(at));
  for (int8_t c : m.cells)
    if (c < -1 || c > 100) return std::nullopt;
  return m;
}

std::string deflate_text(std::string_view text) {
  return pack(kTextMagic, std::string(text));
}

std::optional<std::string> inflate_text(std::string_view bytes) {
  std::string raw;
  if (!unpack_into(kTextMagic, bytes, raw)) return std::nullopt;
  return raw;
}

bool inflate_text_to(std::string_view bytes, const std::function<bool(std::string_view)>& out) {
  if (bytes.size() < 12 || std::memcmp(bytes.data(), kTextMagic, 4) != 0) return false;
  uint64_t n = 0;
  std::memcpy(&n, bytes.data() + 4, 8);
  z_stream z{};
  if (inflateInit(&z) != Z_OK) return false;
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data() + 12));
  z.avail_in = static_cast<uInt>(bytes.size() - 12);
  std::string piece(64 * 1024, '\0');
  uint64_t total = 0;
  int rc = Z_OK;
  while (rc == Z_OK) {
    z.next_out = reinterpret_cast<Bytef*>(piece.data());
    z.avail_out = static_cast<uInt>(piece.size());
    rc = inflate(&z, Z_NO_FLUSH);
    const size_t got = piece.size() - z.avail_out;
    total += got;
    if ((rc != Z_OK && rc != Z_STREAM_END) || total > n ||
        (got > 0 && !out(std::string_view(piece.data(), got)))) {
      inflateEnd(&z);
      return false;
    }
  }
  inflateEnd(&z);
  return rc == Z_STREAM_END && total == n;
}

}  // namespace swarm::store
