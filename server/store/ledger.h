// What the store has acknowledged, kept beside the database in a small file of its own (LEDGER)
// that is synced after every commit: the number of commits and the last job and replay ids
// handed out. SQLite cannot tell an older database from the current one: a write-ahead log cut
// short or damaged after a crash is ignored from the bad frame on, and a database file deleted
// or swapped for an old copy opens without complaint. The ledger tells, at the next start.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace swarm::store {

struct Ledger {
  uint64_t commits = 0;  // write transactions committed, ever
  int64_t job_seq = 0;   // the last job id handed out (job-000042: 42)
  int64_t replay_seq = 0;
};

// The ledger file: one 40-byte record (magic, the three counts, their CRC-64) rewritten in
// place and fdatasync'ed. A torn or damaged record reads as `damaged`, not as zeros.
class LedgerFile {
 public:
  LedgerFile() = default;
  ~LedgerFile();
  LedgerFile(const LedgerFile&) = delete;
  LedgerFile& operator=(const LedgerFile&) = delete;

  // Opens (creating if missing) the file; throws StoreError if it cannot.
  void open(const std::filesystem::path& path);
  // kEmpty: the file is there with no record (0 bytes), which a server that wrote one never
  // leaves: its first record is written before the first commit.
  enum class State { kMissing, kEmpty, kDamaged, kOk };
  // What the file held when opened.
  State state() const { return state_; }
  const Ledger& last() const { return last_; }
  // Rewrites the record and syncs it (throws StoreError when the storage refuses).
  void write(const Ledger& l);

 private:
  int fd_ = -1;
  State state_ = State::kMissing;
  Ledger last_;
};

// "job-000042" for (job, 42), as the store names them.
std::string record_id(const char* kind, int64_t seq);

}  // namespace swarm::store
