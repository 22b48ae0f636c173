// The store's write and page templates, shared by its tables (store.cc, jobs_table.cc,
// replays_table.cc). Internal to store/.
#pragma once

#include <mutex>
#include <string>
#include <type_traits>
#include <vector>

#include "store/schema.h"
#include "store/sqlite_statement.h"
#include "store/store.h"

namespace swarm::store {

template <class F>
auto Store::tracked_write(F&& write) {
  auto note = [this](bool ok, const char* reason) {
    std::lock_guard<std::mutex> lock(health_mu_);
    if (ok) {
      health_ = WriteHealth{};
    } else {
      if (health_.ok) health_.since = now_rfc3339();
      health_.ok = false;
      health_.reason = reason;
    }
  };
  // One transaction per write, which also counts the commit; the ledger follows it.
  vacuum_after_ = false;
  ledger_pending_ = ledger_now_;
  std::string ledger_error;
  auto commit = [&](Transaction& t) {
    ledger_pending_.commits = static_cast<uint64_t>(next_seq("commits"));
    t.commit();
    ledger_now_ = ledger_pending_;
    try {
      ledger_.write(ledger_now_);
    } catch (const StoreError& e) {
      // the commit stands (a ledger behind the database is no rollback); /healthz says so
      ledger_error = e.what();
    }
    // freed pages go back to the file system (databases made before auto_vacuum was set keep
    // them for reuse until a VACUUM)
    if (vacuum_after_) exec(db_, "PRAGMA incremental_vacuum");
  };
  try {
    if constexpr (std::is_void_v<decltype(write())>) {
      Transaction t(db_);
      write();
      commit(t);
      note(ledger_error.empty(), ledger_error.c_str());
    } else {
      Transaction t(db_);
      auto result = write();
      commit(t);
      note(ledger_error.empty(), ledger_error.c_str());
      return result;
    }
  } catch (const StoreError& e) {
    if (e.storage_unavailable()) note(false, e.what());
    throw;
  }
}

template <class Record, class Read>
Page<Record> Store::page(const std::string& columns, const char* table, int64_t after_seq,
                         int limit, std::optional<JobState> state, bool newest_first, Read read) {
  std::lock_guard<std::mutex> lock(mu_);
  std::string sql =
      "SELECT " + columns + " FROM " + table + " WHERE seq " + (newest_first ? "< ?" : "> ?");
  if (state) sql += " AND state = ?";
  // (no LIMIT: damaged rows do not count towards it; the rows are stepped through lazily)
  sql += newest_first ? " ORDER BY seq DESC" : " ORDER BY seq";
  Stmt q(db_, sql.c_str());
  int k = 1;
  q.bind(k++, newest_first && after_seq <= 0 ? INT64_MAX : after_seq);
  if (state) q.bind(k++, std::string(state_name(*state)));
  // (column 1 is seq in both tables)
  return read_page<Record>(q, limit, 1, after_seq, read);
}

template <class Record, class Read>
Page<Record> Store::read_page(Stmt& q, int limit, int key_column, int64_t start_key, Read read) {
  Page<Record> out;
  out.last_key = start_key;
  while (q.step()) {
    if (static_cast<int>(out.records.size()) >= limit) {
      out.more = true;
      break;
    }
    out.last_key = q.i64(key_column);
    try {
      out.records.push_back(read(q));
    } catch (const DataLoss& e) {
      out.damaged.push_back(e.record);
      note_damaged(e.record);  // (also named in damaged_records())
    }
  }
  return out;
}

}  // namespace swarm::store
