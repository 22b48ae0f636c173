// A consistent copy of a data directory's database, through SQLite's online backup API: safe
// while swarmmapd runs (the copy is the database as of one committed transaction) and without
// its directory lock.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace swarm::store {

struct BackupResult {
  int64_t bytes = 0;
  int pages = 0;
  int jobs = 0;
  int generations = 0;
  // records copied whose checksum fails (they answer DATA_LOSS in the copy too)
  std::vector<std::string> damaged;
};

// Copies DATA_DIR/swarmmap.db to `dest` (a new file: an existing one is refused), then checks
// the copy (PRAGMA integrity_check) and every record's checksum (schema 5 and later). Throws
// StoreError naming what failed; a failed copy is removed. A copy with damaged records is kept
// (its other records are sound) and names them.
BackupResult backup_database(const std::filesystem::path& data_dir,
                             const std::filesystem::path& dest);

}  // namespace swarm::store
