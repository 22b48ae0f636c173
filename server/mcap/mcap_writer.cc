#include "mcap/mcap_writer.h"

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <cstring>
#include <stdexcept>

#include "codec/bytes.h"

namespace swarm::mcap {

namespace {

constexpr char kMagic[] = "\x89MCAP0\r\n";
constexpr size_t kMagicBytes = 8;

enum Op : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndexOp = 0x08,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// The fields of one record, little-endian (the spec's serialization)
class Fields {
 public:
  template <class T>
  Fields& put(T v) {
    w_.put(v);
    return *this;
  }
  Fields& str(std::string_view s) {  // uint32 length, then the bytes
    w_.put(static_cast<uint32_t>(s.size()));
    w_.bytes().append(s);
    return *this;
  }
  Fields& raw(std::string_view s) {
    w_.bytes().append(s);
    return *this;
  }
  Fields& string_map(const Metadata& m) {  // uint32 byte length, then key and value strings
    Fields inner;
    for (const auto& [k, v] : m) inner.str(k).str(v);
    return str(inner.bytes());
  }
  const std::string& bytes() { return w_.bytes(); }

 private:
  codec::ByteWriter w_;
};

// <opcode><uint64 content length><content>
std::string record(uint8_t op, Fields& f) {
  Fields r;
  r.put(op).put(static_cast<uint64_t>(f.bytes().size())).raw(f.bytes());
  return r.bytes();
}

uint32_t crc32_of(uint32_t crc, std::string_view bytes) {
  // zlib's crc32 is the CRC-32 (ISO-HDLC) the spec names; fed in pieces below 4 GiB
  while (!bytes.empty()) {
    const size_t n = std::min<size_t>(bytes.size(), 1u << 30);
    crc = static_cast<uint32_t>(
        ::crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(n)));
    bytes.remove_prefix(n);
  }
  return crc;
}

std::string compress(Compression c, const std::string& in) {
  std::string out;
  if (c == Compression::kZstd) {
    out.resize(ZSTD_compressBound(in.size()));
    const size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 3);
    if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
    out.resize(n);
  } else if (c == Compression::kLz4) {
    LZ4F_preferences_t prefs{};
    prefs.frameInfo.contentSize = in.size();
    out.resize(LZ4F_compressFrameBound(in.size(), &prefs));
    const size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
    if (LZ4F_isError(n)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(n));
    out.resize(n);
  } else {
    out = in;
  }
  return out;
}

}  // namespace

const char* compression_name(Compression c) {
  switch (c) {
    case Compression::kZstd:
      return "zstd";
    case Compression::kLz4:
      return "lz4";
    case Compression::kNone:
      break;
  }
  return "";
}

bool parse_compression(std::string_view text, Compression* out) {
  if (text == "none")
    *out = Compression::kNone;
  else if (text == "zstd")
    *out = Compression::kZstd;
  else if (text == "lz4")
    *out = Compression::kLz4;
  else
    return false;
  return true;
}

struct Writer::ChunkIndex {
  uint64_t start_ns, end_ns, offset, length;
  std::map<uint16_t, uint64_t> index_offsets;
  uint64_t index_length, compressed, uncompressed;
};

Writer::Writer(Sink sink, WriterOptions options)
    : sink_(std::move(sink)), options_(std::move(options)) {
  emit(std::string_view(kMagic, kMagicBytes));
  Fields h;
  h.str(options_.profile).str(options_.library);
  emit(record(kHeader, h));
}

Writer::~Writer() = default;

void Writer::emit(std::string_view bytes) {
  if (!ok_) return;
  if (!sink_(bytes)) {
    ok_ = false;
    return;
  }
  data_crc_ = crc32_of(data_crc_, bytes);
  offset_ += bytes.size();
}

uint16_t Writer::add_schema(const std::string& name, const std::string& encoding,
                            const std::string& data) {
  if (schema_records_.size() >= 0xFFFE) throw std::length_error("mcap: too many schemas");
  const auto id = static_cast<uint16_t>(schema_records_.size() + 1);
  Fields f;
  f.put(id).str(name).str(encoding).str(data);
  schema_records_.push_back(record(kSchema, f));
  emit(schema_records_.back());
  return id;
}

uint16_t Writer::add_channel(uint16_t schema_id, const std::string& topic,
                             const std::string& message_encoding, const Metadata& metadata) {
  if (channel_records_.size() >= 0xFFFE) throw std::length_error("mcap: too many channels");
  if (schema_id == 0 || schema_id > schema_records_.size())
    throw std::invalid_argument("mcap: no such schema");
  const auto id = static_cast<uint16_t>(channel_records_.size() + 1);
  Fields f;
  f.put(id).put(schema_id).str(topic).str(message_encoding).string_map(metadata);
  channel_records_.push_back(record(kChannel, f));
  sequence_.push_back(0);
  channel_counts_.push_back(0);
  emit(channel_records_.back());
  return id;
}

void Writer::write_message(uint16_t channel_id, uint64_t log_time_ns, const std::string& data) {
  if (finished_) throw std::logic_error("mcap: a message after finish()");
  if (channel_id == 0 || channel_id > channel_records_.size())
    throw std::invalid_argument("mcap: no such channel");
  if (chunk_index_.empty()) chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  // (written in place: a recording is mostly small messages)
  const uint32_t sequence = sequence_[channel_id - 1]++;
  const uint64_t length = 2 + 4 + 8 + 8 + data.size();
  char head[1 + 8 + 2 + 4 + 8 + 8];
  head[0] = static_cast<char>(kMessage);
  std::memcpy(head + 1, &length, 8);
  std::memcpy(head + 9, &channel_id, 2);
  std::memcpy(head + 11, &sequence, 4);
  std::memcpy(head + 15, &log_time_ns, 8);
  std::memcpy(head + 23, &log_time_ns, 8);
  chunk_.append(head, sizeof head);
  chunk_ += data;
  if (message_count_ == 0) start_ns_ = end_ns_ = log_time_ns;
  start_ns_ = std::min(start_ns_, log_time_ns);
  end_ns_ = std::max(end_ns_, log_time_ns);
  ++message_count_;
  ++channel_counts_[channel_id - 1];
  if (chunk_.size() >= options_.chunk_bytes) close_chunk();
}

void Writer::close_chunk() {
  if (chunk_index_.empty()) return;
  ChunkIndex ci{};
  ci.start_ns = chunk_start_ns_;
  ci.end_ns = chunk_end_ns_;
  ci.offset = offset_;
  ci.uncompressed = chunk_.size();
  const std::string packed = compress(options_.compression, chunk_);
  ci.compressed = packed.size();
  Fields c;
  c.put(chunk_start_ns_).put(chunk_end_ns_).put(static_cast<uint64_t>(chunk_.size()));
  c.put(crc32_of(0, chunk_)).str(compression_name(options_.compression));
  c.put(static_cast<uint64_t>(packed.size())).raw(packed);
  const std::string chunk = record(kChunk, c);
  ci.length = chunk.size();
  emit(chunk);
  const uint64_t indexes_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    Fields m;
    m.put(channel).put(static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [t, at] : entries) m.put(t).put(at);
    ci.index_offsets[channel] = offset_;
    emit(record(kMessageIndex, m));
  }
  ci.index_length = offset_ - indexes_start;
  chunks_.push_back(std::move(ci));
  chunk_.clear();
  chunk_index_.clear();
}

void Writer::write_metadata(const std::string& name, const Metadata& metadata) {
  if (finished_) throw std::logic_error("mcap: metadata after finish()");
  Fields f;
  f.str(name).string_map(metadata);
  const std::string r = record(kMetadata, f);
  Fields idx;
  idx.put(offset_).put(static_cast<uint64_t>(r.size())).str(name);
  metadata_indexes_.push_back(record(kMetadataIndex, idx));
  ++metadata_count_;
  emit(r);
}

void Writer::finish() {
  if (finished_) return;
  close_chunk();
  finished_ = true;
  Fields end;
  end.put(data_crc_);
  emit(record(kDataEnd, end));

  // the summary: each group of one opcode, and where each group starts
  const uint64_t summary_start = offset_;
  std::string summary;
  std::vector<std::string> offsets;
  auto group = [&](uint8_t op, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const uint64_t start = summary_start + summary.size();
    for (const auto& r : records) summary += r;
    Fields o;
    o.put(op).put(start).put(static_cast<uint64_t>(summary_start + summary.size() - start));
    offsets.push_back(record(kSummaryOffset, o));
  };
  group(kSchema, schema_records_);
  group(kChannel, channel_records_);
  Fields st;
  st.put(message_count_).put(static_cast<uint16_t>(schema_records_.size()));
  st.put(static_cast<uint32_t>(channel_records_.size())).put(uint32_t{0}).put(metadata_count_);
  st.put(static_cast<uint32_t>(chunks_.size())).put(start_ns_).put(end_ns_);
  Fields counts;
  for (size_t c = 0; c < channel_counts_.size(); ++c)
    counts.put(static_cast<uint16_t>(c + 1)).put(channel_counts_[c]);
  st.str(counts.bytes());
  group(kStatistics, {record(kStatistics, st)});
  group(kMetadataIndex, metadata_indexes_);
  std::vector<std::string> chunk_indexes;
  for (const ChunkIndex& ci : chunks_) {
    Fields f;
    f.put(ci.start_ns).put(ci.end_ns).put(ci.offset).put(ci.length);
    Fields offs;
    for (const auto& [channel, at] : ci.index_offsets) offs.put(channel).put(at);
    f.str(offs.bytes()).put(ci.index_length).str(compression_name(options_.compression));
    f.put(ci.compressed).put(ci.uncompressed);
    chunk_indexes.push_back(record(kChunkIndexOp, f));
  }
  group(kChunkIndexOp, chunk_indexes);
  const uint64_t offsets_start = summary_start + summary.size();
  for (const auto& o : offsets) summary += o;

  // the footer's CRC covers the summary, its offsets and the footer up to its last field
  Fields foot;  // (its length counts the CRC that follows)
  foot.put(static_cast<uint8_t>(kFooter)).put(uint64_t{20}).put(summary_start).put(offsets_start);
  const uint32_t crc = crc32_of(crc32_of(0, summary), foot.bytes());
  Fields tail;
  tail.put(crc);
  emit(summary);
  emit(foot.bytes());
  emit(tail.bytes());
  emit(std::string_view(kMagic, kMagicBytes));
}

}  // namespace swarm::mcap
