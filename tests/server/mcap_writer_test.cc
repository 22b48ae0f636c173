// The MCAP writer, CDR and the ROS 2 message types against the specification's layout, read back
// by a walker of the records written here (the npm readers check the files too:
// tests/mcap/read_recording.mjs).
#include <gtest/gtest.h>
#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "mcap/cdr.h"
#include "mcap/mcap_writer.h"
#include "mcap/ros2_messages.h"

namespace swarm::mcap {
namespace {

template <class T>
T at(const std::string& b, size_t off) {
  T v{};
  EXPECT_LE(off + sizeof(T), b.size());
  if (off + sizeof(T) <= b.size()) std::memcpy(&v, b.data() + off, sizeof(T));
  return v;
}

struct Record {
  uint8_t op;
  size_t offset;  // of the opcode
  std::string content;
};

// the records of `b` from `from` to `to` (opcode, uint64 length, content)
std::vector<Record> walk(const std::string& b, size_t from, size_t to) {
  std::vector<Record> out;
  while (from < to) {
    const uint8_t op = static_cast<uint8_t>(b[from]);
    const uint64_t len = at<uint64_t>(b, from + 1);
    EXPECT_LE(from + 9 + len, to) << "record at " << from << " runs past its section";
    if (from + 9 + len > to) break;
    out.push_back({op, from, b.substr(from + 9, len)});
    from += 9 + len;
  }
  return out;
}

std::string file_of(Compression c, uint64_t chunk_bytes, int messages) {
  std::string file;
  WriterOptions o;
  o.compression = c;
  o.chunk_bytes = chunk_bytes;
  Writer w(
      [&](std::string_view s) {
        file.append(s);
        return true;
      },
      o);
  const uint16_t s = w.add_schema("std_msgs/msg/Float64", "ros2msg", "float64 data\n");
  const uint16_t a = w.add_channel(s, "/a", "cdr");
  const uint16_t b = w.add_channel(s, "/b", "cdr", {{"k", "v"}});
  w.write_metadata("run", {{"seed", "7"}});
  for (int k = 0; k < messages; ++k) w.write_message(k % 3 ? a : b, 100u * k, ros2::float64(k));
  w.finish();
  EXPECT_TRUE(w.ok());
  EXPECT_EQ(w.bytes_written(), file.size());
  return file;
}

constexpr char kMagic[] = "\x89MCAP0\r\n";

TEST(McapWriter, AFileIsMagicHeaderDataSummaryFooterMagicWithItsCrcs) {
  const std::string f = file_of(Compression::kNone, 1 << 20, 10);
  ASSERT_GT(f.size(), 16u);
  EXPECT_EQ(f.substr(0, 8), std::string(kMagic, 8));
  EXPECT_EQ(f.substr(f.size() - 8), std::string(kMagic, 8));
  // footer: opcode, length 20, summary_start, summary_offset_start, summary_crc
  const size_t footer = f.size() - 8 - 29;
  ASSERT_EQ(static_cast<uint8_t>(f[footer]), 0x02);
  EXPECT_EQ(at<uint64_t>(f, footer + 1), 20u);
  const uint64_t summary = at<uint64_t>(f, footer + 9);
  const uint64_t offsets = at<uint64_t>(f, footer + 17);
  const uint32_t crc = at<uint32_t>(f, footer + 25);
  const uint32_t want = static_cast<uint32_t>(
      ::crc32(0, reinterpret_cast<const Bytef*>(f.data() + summary), footer + 25 - summary));
  EXPECT_EQ(crc, want) << "the summary CRC covers the summary up to the footer's CRC";
  // the data section ends with Data End, whose CRC covers everything before it
  const std::vector<Record> data = walk(f, 8, summary);
  ASSERT_FALSE(data.empty());
  EXPECT_EQ(data.front().op, 0x01);
  EXPECT_EQ(data.back().op, 0x0F);
  const uint32_t data_crc = static_cast<uint32_t>(
      ::crc32(0, reinterpret_cast<const Bytef*>(f.data()), data.back().offset));
  EXPECT_EQ(at<uint32_t>(data.back().content, 0), data_crc);
  // the summary is grouped by opcode, and each summary offset names its group
  const std::vector<Record> sum = walk(f, summary, offsets);
  std::vector<uint8_t> ops;
  for (const Record& r : sum)
    if (ops.empty() || ops.back() != r.op) ops.push_back(r.op);
  EXPECT_EQ(ops, (std::vector<uint8_t>{0x03, 0x04, 0x0B, 0x0D, 0x08}));
  const std::vector<Record> groups = walk(f, offsets, footer);
  ASSERT_EQ(groups.size(), ops.size());
  for (size_t g = 0; g < groups.size(); ++g) {
    EXPECT_EQ(groups[g].op, 0x0E);
    const uint8_t op = static_cast<uint8_t>(groups[g].content[0]);
    EXPECT_EQ(op, ops[g]);
    const uint64_t start = at<uint64_t>(groups[g].content, 1);
    EXPECT_EQ(static_cast<uint8_t>(f[start]), op);
  }
  // statistics: 10 messages, 1 schema, 2 channels, 1 metadata, 1 chunk, times 0..900
  const std::string& st = sum[3].content;
  ASSERT_EQ(sum[3].op, 0x0B);
  EXPECT_EQ(at<uint64_t>(st, 0), 10u);
  EXPECT_EQ(at<uint16_t>(st, 8), 1u);
  EXPECT_EQ(at<uint32_t>(st, 10), 2u);
  EXPECT_EQ(at<uint32_t>(st, 18), 1u);
  EXPECT_EQ(at<uint32_t>(st, 22), 1u);
  EXPECT_EQ(at<uint64_t>(st, 26), 0u);
  EXPECT_EQ(at<uint64_t>(st, 34), 900u);
}

TEST(McapWriter, EachChunkIndexPointsAtItsChunkAndItsMessageIndexes) {
  const std::string f = file_of(Compression::kNone, 200, 60);  // small chunks: several
  const size_t footer = f.size() - 8 - 29;
  const uint64_t summary = at<uint64_t>(f, footer + 9);
  int chunks = 0, indexed = 0;
  for (const Record& r : walk(f, summary, at<uint64_t>(f, footer + 17))) {
    if (r.op != 0x08) continue;
    ++chunks;
    const uint64_t offset = at<uint64_t>(r.content, 16), length = at<uint64_t>(r.content, 24);
    ASSERT_EQ(static_cast<uint8_t>(f[offset]), 0x06);
    EXPECT_EQ(at<uint64_t>(f, offset + 1) + 9, length);
    const std::string chunk = f.substr(offset + 9, length - 9);
    // the chunk's records: after start, end, uncompressed size, crc, compression "", length
    const std::string records = chunk.substr(8 + 8 + 8 + 4 + 4 + 8);
    EXPECT_EQ(at<uint32_t>(chunk, 24),
              static_cast<uint32_t>(
                  ::crc32(0, reinterpret_cast<const Bytef*>(records.data()), records.size())));
    // message_index_offsets: channel -> the offset of its Message Index record
    const uint32_t map_bytes = at<uint32_t>(r.content, 32);
    for (uint32_t k = 0; k < map_bytes; k += 10) {
      const uint64_t idx = at<uint64_t>(r.content, 36 + k + 2);
      ASSERT_EQ(static_cast<uint8_t>(f[idx]), 0x07);
      const std::string mi = f.substr(idx + 9, at<uint64_t>(f, idx + 1));
      EXPECT_EQ(at<uint16_t>(mi, 0), at<uint16_t>(r.content, 36 + k));
      const uint32_t entries = at<uint32_t>(mi, 2) / 16;
      for (uint32_t e = 0; e < entries; ++e) {
        const uint64_t t = at<uint64_t>(mi, 6 + 16 * e), off = at<uint64_t>(mi, 14 + 16 * e);
        ASSERT_EQ(static_cast<uint8_t>(records[off]), 0x05) << "an index entry not at a message";
        EXPECT_EQ(at<uint16_t>(records, off + 9), at<uint16_t>(mi, 0));
        EXPECT_EQ(at<uint64_t>(records, off + 9 + 6), t);
        ++indexed;
      }
    }
  }
  EXPECT_GT(chunks, 3);
  EXPECT_EQ(indexed, 60);
}

TEST(McapWriter, CompressedChunksHoldTheSameRecords) {
  auto first_chunk = [](const std::string& f) {
    for (const Record& r : walk(f, 8, f.size() - 8))
      if (r.op == 0x06) return r.content;
    return std::string();
  };
  const std::string plain = first_chunk(file_of(Compression::kNone, 1 << 20, 40));
  const std::string records = plain.substr(40);
  for (Compression c : {Compression::kZstd, Compression::kLz4}) {
    const std::string ch = first_chunk(file_of(c, 1 << 20, 40));
    ASSERT_FALSE(ch.empty());
    EXPECT_EQ(at<uint64_t>(ch, 16), records.size());
    EXPECT_EQ(at<uint32_t>(ch, 24), at<uint32_t>(plain, 24));  // the uncompressed records' CRC
    const uint32_t name = at<uint32_t>(ch, 28);
    EXPECT_EQ(ch.substr(32, name), compression_name(c));
    const std::string packed = ch.substr(32 + name + 8);
    std::string out(records.size(), '\0');
    if (c == Compression::kZstd) {
      EXPECT_EQ(ZSTD_decompress(out.data(), out.size(), packed.data(), packed.size()), out.size());
    } else {
      LZ4F_dctx* d = nullptr;
      ASSERT_FALSE(LZ4F_isError(LZ4F_createDecompressionContext(&d, LZ4F_VERSION)));
      size_t dst = out.size(), src = packed.size();
      EXPECT_EQ(LZ4F_decompress(d, out.data(), &dst, packed.data(), &src, nullptr), 0u);
      EXPECT_EQ(dst, out.size());
      LZ4F_freeDecompressionContext(d);
    }
    EXPECT_EQ(out, records) << compression_name(c);
  }
}

TEST(McapWriter, RefusesWhatTheSpecDoesNotAllow) {
  Writer w([](std::string_view) { return true; }, {});
  EXPECT_THROW(w.add_channel(1, "/x", "cdr"), std::invalid_argument);  // no schema 1 yet
  const uint16_t s = w.add_schema("t", "ros2msg", "");
  EXPECT_THROW(w.write_message(s + 1, 0, ""), std::invalid_argument);  // no such channel
  w.finish();
  EXPECT_THROW(w.write_message(1, 0, ""), std::logic_error);
  Compression c;
  EXPECT_FALSE(parse_compression("gzip", &c));
  EXPECT_TRUE(parse_compression("none", &c));
  EXPECT_EQ(c, Compression::kNone);
}

TEST(McapWriter, AFailingSinkTurnsTheWriterNotOk) {
  int calls = 0;
  Writer w([&](std::string_view) { return ++calls < 3; }, {});
  const uint16_t s = w.add_schema("t", "ros2msg", "");
  w.add_channel(s, "/x", "cdr");
  w.finish();
  EXPECT_FALSE(w.ok());
}

TEST(Cdr, AlignsEachPrimitiveToItsSizeFromAfterTheHeader) {
  CdrWriter w;
  w.put(uint8_t{7}).put(3.5).str("ab").put(int32_t{-2});
  const std::string& b = w.bytes();
  EXPECT_EQ(b.substr(0, 4), std::string("\x00\x01\x00\x00", 4));  // CDR_LE
  EXPECT_EQ(static_cast<uint8_t>(b[4]), 7);
  EXPECT_EQ(at<double>(b, 4 + 8), 3.5);    // padded to 8 after the header
  EXPECT_EQ(at<uint32_t>(b, 4 + 16), 3u);  // "ab" and its NUL
  EXPECT_EQ(b.substr(4 + 20, 3), std::string("ab\0", 3));
  EXPECT_EQ(at<int32_t>(b, 4 + 24), -2);  // 23 -> 24
  EXPECT_EQ(b.size(), 4u + 28u);
}

TEST(Ros2Messages, ADefinitionHoldsEachTypeItUsesOnce) {
  const std::string d = ros2::definition("visualization_msgs/msg/MarkerArray");
  EXPECT_EQ(d.rfind("visualization_msgs/Marker[] markers\n", 0), 0u);
  auto count = [&](const std::string& s) {
    size_t n = 0;
    for (size_t p = d.find(s); p != std::string::npos; p = d.find(s, p + 1)) ++n;
    return n;
  };
  for (const char* t : {"MSG: visualization_msgs/Marker\n", "MSG: std_msgs/Header\n",
                        "MSG: builtin_interfaces/Time\n", "MSG: geometry_msgs/Pose\n",
                        "MSG: sensor_msgs/CompressedImage\n", "MSG: visualization_msgs/MeshFile\n"})
    EXPECT_EQ(count(t), 1u) << t;
  EXPECT_EQ(count(std::string(80, '=') + "\n"), count("MSG: "));
  EXPECT_THROW(ros2::definition("nav_msgs/msg/Odometry"), std::invalid_argument);
  EXPECT_THROW(ros2::definition("not a type"), std::invalid_argument);
}

TEST(Ros2Messages, APoseArrayIsItsHeaderThenPointAndQuaternionPerPose) {
  const std::string b = ros2::pose_array(1'500'000'000, "map", {{1, 2, 0.5}, {-1, 0, 0}});
  EXPECT_EQ(at<int32_t>(b, 4), 1);              // stamp: 1 s
  EXPECT_EQ(at<uint32_t>(b, 8), 500'000'000u);  // ... and 0.5 s
  EXPECT_EQ(at<uint32_t>(b, 12), 4u);           // "map" and its NUL
  EXPECT_EQ(at<uint32_t>(b, 20), 2u);           // two poses (offset 16 from the data)
  EXPECT_EQ(at<double>(b, 4 + 24), 1.0);        // aligned to 8 from the data
  EXPECT_EQ(at<double>(b, 4 + 32), 2.0);
  EXPECT_EQ(at<double>(b, 4 + 40), 0.0);
  EXPECT_DOUBLE_EQ(at<double>(b, 4 + 64), std::sin(0.25));
  EXPECT_DOUBLE_EQ(at<double>(b, 4 + 72), std::cos(0.25));
  EXPECT_EQ(b.size(), 4u + 24u + 2u * 56u);
}

}  // namespace
}  // namespace swarm::mcap
