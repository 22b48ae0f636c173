// An MCAP file writer (the published specification, https://mcap.dev/spec): the header, schema
// and channel records, messages in chunks (zstd, lz4 or none) each followed by its message
// indexes, metadata records, the data end with its CRC, then the summary (schemas, channels,
// statistics, metadata and chunk indexes), its offsets and the footer with the summary's CRC.
// Bytes go to a sink as they are made, so a long run is never held whole.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace swarm::mcap {

enum class Compression { kNone, kZstd, kLz4 };
const char* compression_name(Compression c);  // "", "zstd", "lz4" (the spec's names)
// from "none", "zstd" or "lz4"; false for anything else
bool parse_compression(std::string_view text, Compression* out);

using Metadata = std::map<std::string, std::string>;

struct WriterOptions {
  std::string profile = "ros2";  // the well-known profile the channels follow
  std::string library = "swarmmap";
  Compression compression = Compression::kZstd;
  uint64_t chunk_bytes = 1 << 20;  // a chunk is closed once its records reach this size
};

class Writer {
 public:
  // `sink` gets the file's bytes in order; it returns false when it could not write them (the
  // writer then stops writing and ok() turns false).
  using Sink = std::function<bool(std::string_view bytes)>;
  Writer(Sink sink, WriterOptions options);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // ids count from 1 (schema 0 means "no schema" in the spec)
  uint16_t add_schema(const std::string& name, const std::string& encoding,
                      const std::string& data);
  uint16_t add_channel(uint16_t schema_id, const std::string& topic,
                       const std::string& message_encoding, const Metadata& metadata = {});
  // log_time and publish_time in nanoseconds; each channel's sequence counts from 0
  void write_message(uint16_t channel_id, uint64_t log_time_ns, const std::string& data);
  void write_metadata(const std::string& name, const Metadata& metadata);
  // Closes the last chunk and writes the data end, the summary and the footer. Once only.
  void finish();

  bool ok() const { return ok_; }
  uint64_t bytes_written() const { return offset_; }
  uint64_t message_count() const { return message_count_; }

 private:
  struct ChunkIndex;
  void emit(std::string_view bytes);
  void close_chunk();

  Sink sink_;
  WriterOptions options_;
  bool ok_ = true;
  bool finished_ = false;
  uint64_t offset_ = 0;
  uint32_t data_crc_ = 0;
  std::vector<std::string> schema_records_, channel_records_;
  std::vector<uint32_t> sequence_;  // per channel id - 1
  std::vector<uint64_t> channel_counts_;
  // the open chunk: its records, its messages' (log time, offset) per channel, its times
  std::string chunk_;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;
  uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::vector<ChunkIndex> chunks_;
  std::vector<std::string> metadata_indexes_;
  uint64_t message_count_ = 0, start_ns_ = 0, end_ns_ = 0;
  uint32_t metadata_count_ = 0;
};

}  // namespace swarm::mcap
