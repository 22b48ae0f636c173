#include "store/backup.h"

#include <sqlite3.h>

#include <memory>
#include <string>
#include <system_error>

#include "store/record_checksum.h"
#include "store/store.h"

namespace swarm::store {

namespace {
struct Closer {
  void operator()(sqlite3* db) const { sqlite3_close(db); }
};
using Db = std::unique_ptr<sqlite3, Closer>;

Db open_db(const std::filesystem::path& path, int flags, const char* what) {
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &db, flags, nullptr);
  Db out(db);
  if (rc != SQLITE_OK)
    throw StoreError(std::string("cannot open ") + what + " " + path.string() + ": " +
                         (db ? sqlite3_errmsg(db) : sqlite3_errstr(rc)),
                     rc);
  sqlite3_busy_timeout(db, 10000);  // the server's commits are short
  return out;
}

int64_t count(sqlite3* db, const char* sql) {
  sqlite3_stmt* st = nullptr;
  int64_t n = -1;
  if (sqlite3_prepare_v2(db, sql, -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW)
    n = sqlite3_column_int64(st, 0);
  sqlite3_finalize(st);
  return n;
}
}  // namespace

BackupResult backup_database(const std::filesystem::path& data_dir,
                             const std::filesystem::path& dest) {
  const std::filesystem::path src_path = data_dir / "swarmmap.db";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(src_path, ec))
    throw StoreError("no database to back up: " + src_path.string() + " is not a file");
  if (std::filesystem::exists(dest, ec))
    throw StoreError("backup destination " + dest.string() +
                     " exists; give a new file name (it is never overwritten)");
  // read-only: a backup never changes the live database (nor creates its WAL)
  Db src = open_db(src_path, SQLITE_OPEN_READONLY, "database");
  Db dst = open_db(dest, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, "backup file");
  auto fail = [&](const std::string& why, int code) {
    dst.reset();
    std::filesystem::remove(dest, ec);
    throw StoreError("backup of " + src_path.string() + " failed: " + why, code);
  };
  sqlite3_backup* b = sqlite3_backup_init(dst.get(), "main", src.get(), "main");
  if (!b) fail(sqlite3_errmsg(dst.get()), sqlite3_errcode(dst.get()));
  // all pages in one step: one read transaction, so the copy is one committed state (a step
  // by step copy restarts whenever the server commits in between)
  int rc = SQLITE_OK;
  for (int attempt = 0; attempt < 100; ++attempt) {
    rc = sqlite3_backup_step(b, -1);
    if (rc != SQLITE_BUSY && rc != SQLITE_LOCKED) break;
    sqlite3_sleep(100);
  }
  BackupResult out;
  out.pages = sqlite3_backup_pagecount(b);
  sqlite3_backup_finish(b);
  if (rc != SQLITE_DONE) fail(sqlite3_errstr(rc), rc);
  // the copy is a plain database (no WAL beside it) that passes SQLite's own check
  sqlite3_exec(dst.get(), "PRAGMA journal_mode=DELETE", nullptr, nullptr, nullptr);
  sqlite3_stmt* st = nullptr;
  std::string check = "no answer";
  if (sqlite3_prepare_v2(dst.get(), "PRAGMA integrity_check", -1, &st, nullptr) == SQLITE_OK &&
      sqlite3_step(st) == SQLITE_ROW)
    check = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
  sqlite3_finalize(st);
  if (check != "ok") fail("the copy does not pass integrity_check: " + check, SQLITE_CORRUPT);
  register_checksum_function(dst.get());
  if (count(dst.get(), "PRAGMA user_version") >= 5) out.damaged = damaged_records_in(dst.get());
  out.jobs = static_cast<int>(count(dst.get(), "SELECT count(*) FROM jobs"));
  out.generations = static_cast<int>(count(dst.get(), "SELECT count(*) FROM generations"));
  dst.reset();
  out.bytes = static_cast<int64_t>(std::filesystem::file_size(dest, ec));
  return out;
}

}  // namespace swarm::store
