#include "store/record_checksum.h"

#include <sqlite3.h>

#include <array>
#include <cstring>

namespace swarm::store {

namespace {

constexpr uint64_t kPoly = 0xC96C5795D7870F42ULL;  // ECMA-182, reflected

// Slicing-by-8 (Intel's method): table k advances a byte's remainder by k more zero bytes, so
// eight bytes take eight independent lookups (5x the byte-at-a-time speed: a 1000-genome
// checkpoint is 344 KB a commit).
using Tables = std::array<std::array<uint64_t, 256>, 8>;
constexpr Tables make_tables() {
  Tables t{};
  for (uint64_t i = 0; i < 256; ++i) {
    uint64_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ kPoly : c >> 1;
    t[0][i] = c;
  }
  for (int k = 1; k < 8; ++k)
    for (int i = 0; i < 256; ++i) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xff];
  return t;
}
constexpr Tables kTables = make_tables();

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
  const auto& t = kTables;
  crc = ~crc;
  for (; n >= 8; n -= 8, p += 8) {
    uint64_t v = 0;
    for (int k = 0; k < 8; ++k) v |= static_cast<uint64_t>(p[k]) << (8 * k);  // little-endian
    crc ^= v;
    crc = t[7][crc & 0xff] ^ t[6][(crc >> 8) & 0xff] ^ t[5][(crc >> 16) & 0xff] ^
          t[4][(crc >> 24) & 0xff] ^ t[3][(crc >> 32) & 0xff] ^ t[2][(crc >> 40) & 0xff] ^
          t[1][(crc >> 48) & 0xff] ^ t[0][crc >> 56];
  }
  for (; n > 0; --n, ++p) crc = t[0][(crc ^ *p) & 0xff] ^ (crc >> 8);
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
