#include "store/record_checksum.h"

#include <sqlite3.h>

#include <array>
#include <cstring>

namespace swarm::store {

namespace {

constexpr uint64_t kPoly = 0xC96C5795D7870F42ULL;  // ECMA-182, reflected

constexpr std::array<uint64_t, 256> make_table() {
  std::array<uint64_t, 256> t{};
  for (uint64_t i = 0; i < 256; ++i) {
    uint64_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ kPoly : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr std::array<uint64_t, 256> kTable = make_table();

uint64_t crc_u64(uint64_t v, uint64_t crc) {
  unsigned char b[8];
  for (int k = 0; k < 8; ++k) b[k] = static_cast<unsigned char>(v >> (8 * k));  // little-endian
  return crc64(b, 8, crc);
}

// swarm_crc(v1, ...): each value as its type, then its 8 bytes (integers, doubles' bits) or its
// length and bytes (text, blobs); NULL as its type alone.
void swarm_crc(sqlite3_context* ctx, int argc, sqlite3_value** argv) {
  uint64_t crc = 0;
  for (int i = 0; i < argc; ++i) {
    const int type = sqlite3_value_type(argv[i]);
    const unsigned char tag = static_cast<unsigned char>(type);
    crc = crc64(&tag, 1, crc);
    switch (type) {
      case SQLITE_INTEGER:
        crc = crc_u64(static_cast<uint64_t>(sqlite3_value_int64(argv[i])), crc);
        break;
      case SQLITE_FLOAT: {
        const double d = sqlite3_value_double(argv[i]);
        uint64_t bits = 0;
        std::memcpy(&bits, &d, 8);
        crc = crc_u64(bits, crc);
        break;
      }
      case SQLITE_TEXT:
      case SQLITE_BLOB: {
        const void* p = type == SQLITE_TEXT ? static_cast<const void*>(sqlite3_value_text(argv[i]))
                                            : sqlite3_value_blob(argv[i]);
        const int n = sqlite3_value_bytes(argv[i]);
        crc = crc_u64(static_cast<uint64_t>(n), crc);
        if (p && n > 0) crc = crc64(p, static_cast<size_t>(n), crc);
        break;
      }
      default:
        break;
    }
  }
  sqlite3_result_int64(ctx, static_cast<sqlite3_int64>(crc));
}

}  // namespace

uint64_t crc64(const void* data, size_t n, uint64_t crc) {
  const auto* p = static_cast<const unsigned char*>(data);
  crc = ~crc;
  for (size_t i = 0; i < n; ++i) crc = kTable[(crc ^ p[i]) & 0xff] ^ (crc >> 8);
  return ~crc;
}

void register_checksum_function(sqlite3* db) {
  sqlite3_create_function_v2(db, "swarm_crc", -1,
                             SQLITE_UTF8 | SQLITE_DETERMINISTIC | SQLITE_INNOCUOUS, nullptr,
                             swarm_crc, nullptr, nullptr, nullptr);
}

std::string printable(std::string_view s) {
  static const char* kHex = "0123456789abcdef";
  std::string out;
  for (unsigned char c : s) {
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

}  // namespace swarm::store
