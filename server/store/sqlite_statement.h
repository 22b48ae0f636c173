// The statements and transactions layer of the store: a prepared statement, a transaction that
// rolls back unless committed, and the error for a record whose checksum fails. Internal to
// store/.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <string>

#include "store/record_checksum.h"
#include "store/store.h"

namespace swarm::store {

// A prepared statement, finalized on scope exit; binds are 1-based as in SQLite.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK)
      throw StoreError(std::string("database: ") + sqlite3_errmsg(db), sqlite3_errcode(db) & 0xff);
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt& bind(int i, const std::string& v) {
    check(sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Stmt& bind(int i, int64_t v) {
    check(sqlite3_bind_int64(s_, i, v));
    return *this;
  }
  Stmt& bind(int i, int v) { return bind(i, static_cast<int64_t>(v)); }
  Stmt& bind(int i, double v) {
    check(sqlite3_bind_double(s_, i, v));
    return *this;
  }
  Stmt& bind_blob(int i, const void* data, size_t n) {
    check(sqlite3_bind_blob64(s_, i, data, n, SQLITE_TRANSIENT));
    return *this;
  }
  // Without SQLite's own copy: `data` must outlive the statement's last step.
  Stmt& bind_blob_unowned(int i, const void* data, size_t n) {
    check(sqlite3_bind_blob64(s_, i, data, n, SQLITE_STATIC));
    return *this;
  }
  Stmt& bind_blob(int i, const std::string& bytes) {
    return bind_blob(i, bytes.data(), bytes.size());
  }
  Stmt& bind_null(int i) {
    check(sqlite3_bind_null(s_, i));
    return *this;
  }
  // true while there is a row
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw StoreError(std::string("database: ") + sqlite3_errmsg(db_), rc & 0xff);
  }
  void run() {
    while (step()) {
    }
  }
  std::string text(int c) const {
    const auto* p = sqlite3_column_text(s_, c);
    return p ? std::string(reinterpret_cast<const char*>(p),
                           static_cast<size_t>(sqlite3_column_bytes(s_, c)))
             : std::string();
  }
  int64_t i64(int c) const { return sqlite3_column_int64(s_, c); }
  int i32(int c) const { return static_cast<int>(sqlite3_column_int64(s_, c)); }
  double real(int c) const { return sqlite3_column_double(s_, c); }
  bool is_null(int c) const { return sqlite3_column_type(s_, c) == SQLITE_NULL; }
  bool is_blob(int c) const { return sqlite3_column_type(s_, c) == SQLITE_BLOB; }
  std::string blob(int c) const {
    size_t n = 0;
    const void* p = blob(c, n);
    return p ? std::string(static_cast<const char*>(p), n) : std::string();
  }
  const void* blob(int c, size_t& n) const {
    const void* p = sqlite3_column_blob(s_, c);
    n = static_cast<size_t>(sqlite3_column_bytes(s_, c));
    return p;
  }

 private:
  void check(int rc) {
    if (rc != SQLITE_OK)
      throw StoreError(std::string("database: ") + sqlite3_errmsg(db_), rc & 0xff);
  }
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

inline void exec(sqlite3* db, const char* sql) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql, nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    std::string msg = err ? err : sqlite3_errmsg(db);
    sqlite3_free(err);
    throw StoreError("database: " + msg, rc & 0xff);
  }
}

// Commits on commit(), rolls back otherwise (an exception mid-way leaves nothing behind).
class Transaction {
 public:
  explicit Transaction(sqlite3* db) : db_(db) { exec(db_, "BEGIN IMMEDIATE"); }
  ~Transaction() {
    if (!done_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  void commit() {
    exec(db_, "COMMIT");
    done_ = true;
  }

 private:
  sqlite3* db_;
  bool done_ = false;
};

// A record whose checksum fails, named as stored (printable: the name may be what is damaged).
[[noreturn]] inline void damaged(const std::string& name) {
  throw DataLoss(printable(name));
}

}  // namespace swarm::store
