// Every stored record carries a checksum of its own columns, checked whenever it is read: a
// flipped byte inside a row passes SQLite's quick_check and integrity_check (they check the
// file's structure, not what rows hold), and would otherwise be served as data.
//
// The checksum is CRC-64/XZ (ECMA-182 polynomial, reflected) over each value's type, length and
// bytes, computed inside SQLite by the function swarm_crc(v1, v2, ...), which triggers call on
// every insert and update and reads call to compare.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

struct sqlite3;

namespace swarm::store {

// CRC-64/XZ of `n` bytes, continuing from `crc` (start with 0): crc64("123456789") is
// 0x995dc9bbdf1939fa.
uint64_t crc64(const void* data, size_t n, uint64_t crc = 0);

// Registers swarm_crc() on a connection (deterministic: usable in triggers and indexes).
void register_checksum_function(sqlite3* db);

// A record's name for messages and logs: printable ASCII kept, every other byte as \xNN (a
// damaged id may hold any byte).
std::string printable(std::string_view s);

}  // namespace swarm::store
