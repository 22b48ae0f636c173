// The database's schema: which columns of each table a record's checksum covers (the seals of
// schema version 5), for the reads that check them. Internal to store/; store/schema.cc holds
// the schema itself and its migrations.
#pragma once

#include <string>

namespace swarm::store {

// Added in version 5: a checksum of every record (record_checksum.h), kept by triggers and
// checked on every read. A job has two: its description and progress, and its checkpoint
// (which is large, and read only to resume).
struct Seal {
  const char* table;
  const char* crc;      // the column holding the checksum
  const char* columns;  // the columns it covers
  const char* row;      // the row a trigger reseals
  const char* name;     // the record's name in messages
  int version = 5;      // the schema version that added the table's seal
};

// The seal of a table's checksum column.
const Seal& seal(const char* table, const char* crc = "crc");

// The expression a read selects beside a record: 1 when its checksum holds.
std::string intact(const Seal& s);

}  // namespace swarm::store
