// The store's own state: the connection's end, record ids, write health and the quota. Its
// layers: sqlite_statement.h (statements, transactions), schema.cc (schema, migrations, checks),
// jobs_table.cc (jobs, generations, checkpoints), replays_table.cc (replays and their runs).
#include "store/store.h"

#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "store/store_internal.h"

namespace swarm::store {

std::string now_rfc3339() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const int ms = static_cast<int>(
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
  return buf;
}

Store::~Store() {
  // the last connection's close checkpoints the log into the database
  const bool closed = db_ && sqlite3_close(db_) == SQLITE_OK;
  if (db_ && !closed) sqlite3_close_v2(db_);
  if (closed && !open_marker_.empty()) {
    std::error_code ec;
    std::filesystem::remove(open_marker_, ec);
  }
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

int64_t Store::next_seq(const char* key) {
  // ids are never reused, even after a delete: a stale link never shows another job
  Stmt(db_,
       "INSERT INTO counters(name, value) VALUES (?, 1) "
       "ON CONFLICT(name) DO UPDATE SET value = value + 1")
      .bind(1, std::string(key))
      .run();
  Stmt q(db_,
         ("SELECT value, " + intact(seal("counters")) + " FROM counters WHERE name = ?").c_str());
  q.bind(1, std::string(key));
  q.step();
  // a damaged counter could hand out an id again
  if (!q.i64(1)) damaged(std::string("counter ") + key);
  return q.i64(0);
}

bool StoreError::full() const {
  return code == SQLITE_FULL;
}

bool StoreError::storage_unavailable() const {
  return code == SQLITE_FULL || code == SQLITE_IOERR || code == SQLITE_READONLY ||
         code == SQLITE_CANTOPEN;
}

WriteHealth Store::write_health() {
  std::lock_guard<std::mutex> lock(health_mu_);
  return health_;
}

void Store::set_max_bytes(int64_t bytes) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(db_, "PRAGMA page_size");
  q.step();
  const int64_t page = std::max<int64_t>(512, q.i64(0));
  // 0 = no quota: SQLite's own maximum
  const int64_t pages = bytes > 0 ? std::max<int64_t>(1, bytes / page) : 4294967294;
  Stmt(db_, ("PRAGMA max_page_count = " + std::to_string(pages)).c_str()).run();
}

int64_t Store::count_in(const char* table, std::optional<JobState> state) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(
      db_,
      (std::string("SELECT count(*) FROM ") + table + (state ? " WHERE state = ?" : "")).c_str());
  if (state) q.bind(1, std::string(state_name(*state)));
  q.step();
  return q.i64(0);
}

}  // namespace swarm::store
