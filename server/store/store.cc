#include "store/store.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <type_traits>

#include "store/record_checksum.h"
#include "store/replay_run_codec.h"

namespace swarm::store {

namespace {

constexpr int kApplicationId = 0x53574d50;  // "SWMP"
constexpr int kSchemaVersion = 5;
constexpr const char* kDatabaseFile = "swarmmap.db";

constexpr const char* kSchema = R"sql(
CREATE TABLE counters (name TEXT PRIMARY KEY, value INTEGER NOT NULL) WITHOUT ROWID;
CREATE TABLE jobs (
  id TEXT PRIMARY KEY,
  seq INTEGER NOT NULL UNIQUE,
  name TEXT NOT NULL,
  request_id TEXT UNIQUE,
  state TEXT NOT NULL,
  spec TEXT NOT NULL,
  total_generations INTEGER NOT NULL,
  created_at TEXT NOT NULL,
  started_at TEXT NOT NULL DEFAULT '',
  ended_at TEXT NOT NULL DEFAULT '',
  error TEXT NOT NULL DEFAULT '',
  generations_done INTEGER NOT NULL DEFAULT 0,
  population BLOB,
  optimizer_state BLOB,
  best_fitness REAL,
  last_mean_fitness REAL,
  evals_per_s REAL NOT NULL DEFAULT 0,
  run_wall_s REAL NOT NULL DEFAULT 0
);
CREATE TABLE generations (
  job_id TEXT NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  generation INTEGER NOT NULL,
  best REAL NOT NULL, mean REAL NOT NULL, worst REAL NOT NULL, std REAL NOT NULL,
  wall_s REAL NOT NULL, evals_per_s REAL NOT NULL,
  best_index INTEGER NOT NULL, failed_genomes INTEGER NOT NULL,
  best_genome TEXT NOT NULL,
  metrics TEXT NOT NULL,
  PRIMARY KEY (job_id, generation)
) WITHOUT ROWID;
CREATE TABLE replays (
  id TEXT PRIMARY KEY,
  seq INTEGER NOT NULL UNIQUE,
  state TEXT NOT NULL,
  request TEXT NOT NULL,
  result TEXT NOT NULL DEFAULT '',
  error TEXT NOT NULL DEFAULT '',
  created_at TEXT NOT NULL,
  started_at TEXT NOT NULL DEFAULT '',
  ended_at TEXT NOT NULL DEFAULT ''
);
)sql";

// Added in version 2; version 1 databases get it at start (their generations keep no record:
// their maps answer 404).
constexpr const char* kGenerationResults = R"sql(
CREATE TABLE generation_results (
  job_id TEXT NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  generation INTEGER NOT NULL,
  trial_record BLOB NOT NULL,
  PRIMARY KEY (job_id, generation)
) WITHOUT ROWID;
)sql";

// Added in version 3: a replay run's map and trajectories (replay_run_codec.h), which the
// replay's result (then a summary) held inline before; version 2 databases are split at start.
constexpr const char* kReplayRuns = R"sql(
CREATE TABLE replay_runs (
  replay_id TEXT NOT NULL REFERENCES replays(id) ON DELETE CASCADE,
  run INTEGER NOT NULL,
  map BLOB NOT NULL,
  trajectory BLOB NOT NULL DEFAULT x'',
  PRIMARY KEY (replay_id, run)
);
)sql";

// Added in version 5: a checksum of every record (record_checksum.h), kept by triggers and
// checked on every read. A job has two: its description and progress, and its checkpoint
// (which is large, and read only to resume).
struct Seal {
  const char* table;
  const char* crc;      // the column holding the checksum
  const char* columns;  // the columns it covers
  const char* row;      // the row a trigger reseals
  const char* name;     // the record's name in messages
};
constexpr Seal kSeals[] = {
    {"counters", "crc", "name, value", "name = NEW.name", "'counter ' || name"},
    {"jobs", "crc",
     "id, seq, name, request_id, state, spec, total_generations, created_at, started_at, "
     "ended_at, error, generations_done, best_fitness, last_mean_fitness, evals_per_s, "
     "run_wall_s",
     "rowid = NEW.rowid", "id"},
    {"jobs", "checkpoint_crc", "population, optimizer_state", "rowid = NEW.rowid",
     "id || ' checkpoint'"},
    {"generations", "crc",
     "job_id, generation, best, mean, worst, std, wall_s, evals_per_s, best_index, "
     "failed_genomes, best_genome, metrics",
     "job_id = NEW.job_id AND generation = NEW.generation",
     "job_id || ' generation ' || generation"},
    {"generation_results", "crc", "job_id, generation, trial_record",
     "job_id = NEW.job_id AND generation = NEW.generation",
     "job_id || ' generation ' || generation || ' recorded trial'"},
    {"replays", "crc", "id, seq, state, request, result, error, created_at, started_at, ended_at",
     "rowid = NEW.rowid", "id"},
    {"replay_runs", "crc", "replay_id, run, map, trajectory", "rowid = NEW.rowid",
     "replay_id || ' run ' || run"},
};

const Seal& seal(const char* table, const char* crc = "crc") {
  for (const Seal& s : kSeals)
    if (std::strcmp(s.table, table) == 0 && std::strcmp(s.crc, crc) == 0) return s;
  throw std::logic_error(std::string("no seal for ") + table);
}

// The expression a read selects beside a record: 1 when its checksum holds.
std::string intact(const Seal& s) {
  return std::string("(") + s.crc + " IS swarm_crc(" + s.columns + "))";
}

// 4 -> 5: a checksum column and its triggers per seal, then every existing row sealed. A
// statement may compute the checksum itself (the large rows of commit_generation and
// finish_replay: a trigger's second UPDATE writes the whole row again, a checkpoint of 1000
// genomes made a commit 10x slower); the triggers seal only rows whose statement did not.
std::string sealing_sql() {
  std::string sql;
  for (const Seal& s : kSeals) {
    const std::string set = std::string("UPDATE ") + s.table + " SET " + s.crc + " = swarm_crc(" +
                            s.columns + ") WHERE " + s.row + "; END;\n";
    const std::string trigger = std::string("CREATE TRIGGER seal_") + s.table + "_" + s.crc;
    sql += std::string("ALTER TABLE ") + s.table + " ADD COLUMN " + s.crc + " INTEGER;\n";
    // (NEW.a, NEW.b, ...: the row as the statement left it)
    std::string fresh;
    for (size_t at = 0, end; at < std::strlen(s.columns); at = end + 2) {
      end = std::string(s.columns).find(", ", at);
      if (end == std::string::npos) end = std::strlen(s.columns);
      fresh += (fresh.empty() ? "NEW." : ", NEW.") + std::string(s.columns).substr(at, end - at);
    }
    // an insert that brings no checksum is sealed; an update whose row's checksum no longer
    // holds is resealed (checked once more: an UPDATE cannot tell which columns it set)
    sql += trigger + "_insert AFTER INSERT ON " + s.table + " WHEN NEW." + s.crc +
           " IS NULL BEGIN " + set;
    sql += trigger + "_update AFTER UPDATE OF " + s.columns + " ON " + s.table + " WHEN NEW." +
           s.crc + " IS NOT swarm_crc(" + fresh + ") BEGIN " + set;
    sql +=
        std::string("UPDATE ") + s.table + " SET " + s.crc + " = swarm_crc(" + s.columns + ");\n";
  }
  return sql;
}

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

void exec(sqlite3* db, const char* sql) {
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

const std::string kJobColumns =
    "id, seq, name, COALESCE(request_id, ''), state, spec, total_generations, created_at, "
    "started_at, ended_at, error, generations_done, best_fitness, last_mean_fitness, "
    "evals_per_s, run_wall_s, " +
    intact(seal("jobs"));

// A record whose checksum fails, named as stored (printable: the name may be what is damaged).
[[noreturn]] void damaged(const std::string& name) {
  throw DataLoss(printable(name));
}

JobRecord read_job(const Stmt& s) {
  if (!s.i64(16)) damaged(s.text(0));
  JobRecord j;
  j.id = s.text(0);
  j.seq = s.i64(1);
  j.name = s.text(2);
  j.request_id = s.text(3);
  j.state = parse_state(s.text(4)).value_or(JobState::kFailed);
  j.spec_json = s.text(5);
  j.total_generations = s.i32(6);
  j.created_at = s.text(7);
  j.started_at = s.text(8);
  j.ended_at = s.text(9);
  j.error = s.text(10);
  j.generations_done = s.i32(11);
  j.has_stats = !s.is_null(12);
  j.best_fitness = s.real(12);
  j.last_mean_fitness = s.real(13);
  j.evals_per_s = s.real(14);
  j.run_wall_s = s.real(15);
  return j;
}

const std::string kGenerationColumns =
    "generation, best, mean, worst, std, wall_s, evals_per_s, best_index, failed_genomes, "
    "best_genome, metrics, job_id, " +
    intact(seal("generations"));

GenerationRecord read_generation(const Stmt& s) {
  if (!s.i64(12)) damaged(s.text(11) + " generation " + std::to_string(s.i64(0)));
  GenerationRecord g;
  g.generation = s.i32(0);
  g.best = s.real(1);
  g.mean = s.real(2);
  g.worst = s.real(3);
  g.std = s.real(4);
  g.wall_s = s.real(5);
  g.evals_per_s = s.real(6);
  g.best_index = s.i32(7);
  g.failed_genomes = s.i32(8);
  g.best_genome_json = s.text(9);
  g.metrics_json = s.text(10);
  return g;
}

const std::string kReplayColumns =
    "id, seq, state, request, result, error, created_at, started_at, ended_at, " +
    intact(seal("replays"));

ReplayRecord read_replay(const Stmt& s) {
  if (!s.i64(9)) damaged(s.text(0));
  ReplayRecord r;
  r.id = s.text(0);
  r.seq = s.i64(1);
  r.state = parse_state(s.text(2)).value_or(JobState::kFailed);
  r.request_json = s.text(3);
  r.result_json = s.text(4);
  r.error = s.text(5);
  r.created_at = s.text(6);
  r.started_at = s.text(7);
  r.ended_at = s.text(8);
  return r;
}

// The checkpoint: genome count and length (uint32 each), then the genes as IEEE doubles, all
// little-endian: bit-exact, so a resumed job continues exactly.
std::string encode_population(const std::vector<Genome>& pop) {
  static_assert(sizeof(double) == 8, "IEEE doubles");
  const uint32_t n = static_cast<uint32_t>(pop.size());
  const uint32_t len = n ? static_cast<uint32_t>(pop[0].size()) : 0;
  std::string out(8 + static_cast<size_t>(n) * len * 8, '\0');
  std::memcpy(&out[0], &n, 4);
  std::memcpy(&out[4], &len, 4);
  size_t at = 8;
  for (const Genome& g : pop) {
    if (g.size() != len) throw StoreError("checkpoint: genomes of different lengths");
    std::memcpy(&out[at], g.data(), len * 8);
    at += len * 8;
  }
  return out;
}

// What a database at `db` lacks of what the ledger acknowledged.
std::string lost_since(const Ledger& acked, const Ledger& db) {
  std::string s = std::to_string(acked.commits) + " commits were acknowledged";
  if (db.commits > 0 || acked.commits == db.commits)
    s += ", the database holds " + std::to_string(db.commits);
  if (acked.job_seq > db.job_seq)
    s += "; jobs " + record_id("job", db.job_seq + 1) +
         (acked.job_seq > db.job_seq + 1 ? " to " + record_id("job", acked.job_seq) : "") +
         " are missing";
  if (acked.replay_seq > db.replay_seq)
    s += "; replays " + record_id("replay", db.replay_seq + 1) +
         (acked.replay_seq > db.replay_seq + 1 ? " to " + record_id("replay", acked.replay_seq)
                                               : "") +
         " are missing";
  if (acked.job_seq <= db.job_seq && acked.replay_seq <= db.replay_seq)
    s += "; every job is there, but later generations or state changes of some are not";
  return s;
}

std::string restore_hint(const std::filesystem::path& dir) {
  return ". Stop the server and copy a backup (made by swarmmapd --backup FILE) to " +
         (dir / kDatabaseFile).string() + ", removing its -wal and -shm files";
}

// A SQLite file whose header carries our application id (big-endian at offset 68).
bool looks_like_ours(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char header[72] = {};
  in.read(header, sizeof header);
  if (in.gcount() < 72 || std::memcmp(header, "SQLite format 3", 16) != 0) return false;
  const auto* b = reinterpret_cast<const unsigned char*>(header + 68);
  return ((uint32_t{b[0]} << 24) | (uint32_t{b[1]} << 16) | (uint32_t{b[2]} << 8) | b[3]) ==
         static_cast<uint32_t>(kApplicationId);
}

}  // namespace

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

std::unique_ptr<Store> Store::open(const std::filesystem::path& data_dir, bool init) {
  std::unique_ptr<Store> s(new Store());
  std::error_code ec;
  std::filesystem::create_directories(data_dir, ec);
  if (!std::filesystem::is_directory(data_dir))
    throw StoreError("data directory " + data_dir.string() + ": cannot create it (" + ec.message() +
                     ")");
  s->dir_ = data_dir;
  s->db_path_ = data_dir / kDatabaseFile;
  // one server per directory: two writers would interleave their jobs' histories
  const std::string lock = (data_dir / "LOCK").string();
  s->lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (s->lock_fd_ < 0) throw StoreError("data directory: cannot open " + lock);
  if (flock(s->lock_fd_, LOCK_EX | LOCK_NB) != 0)
    throw StoreError("data directory " + data_dir.string() +
                     " is in use by another swarmmapd (lock " + lock + ")");

  const bool existed = std::filesystem::exists(s->db_path_);
  if (existed && !std::filesystem::is_regular_file(s->db_path_))
    throw StoreError(s->db_path_.string() + " is not a regular file");
  s->ledger_.open(data_dir / "LEDGER");
  const bool acknowledged =
      s->ledger_.state() == LedgerFile::State::kOk && s->ledger_.last().commits > 0;
  // (the marker and the log outlive a database deleted under them, as the ledger does)
  const bool had_one = acknowledged || std::filesystem::exists(data_dir / "OPEN") ||
                       std::filesystem::exists(s->db_path_.string() + "-wal");
  if (!existed && had_one && !init)
    throw StoreError(
        s->db_path_.string() + " is missing, but " +
        (acknowledged ? "this directory's ledger says " + lost_since(s->ledger_.last(), Ledger{})
                      : std::string("a server left its OPEN marker or write-ahead "
                                    "log here")) +
        restore_hint(data_dir) +
        ", or start with --init to begin with an empty database (ids go on after "
        "the last ones handed out)");
  // Two ways a database loses data silently, because SQLite opens both without complaint: a
  // file truncated to nothing (it would start as a new, empty database) and a write-ahead log
  // removed after a crash (every generation committed since the last checkpoint is in it).
  s->open_marker_ = data_dir / "OPEN";
  if (existed && !init) {
    const std::string db = s->db_path_.string();
    if (std::filesystem::file_size(s->db_path_, ec) == 0 && !ec)
      throw StoreError(db +
                       " is empty (0 bytes): its jobs are gone. Restore it from a backup, or "
                       "start with --init to begin with an empty database");
    if (std::filesystem::exists(s->open_marker_) && !std::filesystem::exists(db + "-wal"))
      throw StoreError(
          "the last swarmmapd did not close " + db + " and its write-ahead log (" + db +
          "-wal) is missing: the generations committed since its last checkpoint are in it. "
          "Restore the file, or start with --init to go on from the database as it is");
  }
  if (sqlite3_open_v2(s->db_path_.c_str(), &s->db_,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK)
    throw StoreError(s->db_path_.string() + ": cannot open (" +
                     (s->db_ ? sqlite3_errmsg(s->db_) : "out of memory") + ")");
  sqlite3_busy_timeout(s->db_, 5000);
  sqlite3_extended_result_codes(s->db_, 1);
  register_checksum_function(s->db_);
  const std::string where = s->db_path_.string();
  int app_id = 0, version = 0;
  try {
    {
      Stmt q(s->db_, "PRAGMA application_id");
      if (q.step()) app_id = q.i32(0);
    }
    {
      Stmt q(s->db_, "PRAGMA user_version");
      if (q.step()) version = q.i32(0);
    }
  } catch (const StoreError& e) {
    if (acknowledged || looks_like_ours(s->db_path_))
      throw StoreError(where + " is a damaged swarmmap database (" + e.what() +
                       "): it was cut short or overwritten" + restore_hint(data_dir) +
                       ", or move it away and start with --init to begin with an empty one");
    throw StoreError(where + " is not a swarmmap database (" + e.what() +
                     "); move it away to start with an empty one");
  }
  int64_t tables = 0;
  {
    Stmt q(s->db_, "SELECT count(*) FROM sqlite_master");
    if (q.step()) tables = q.i64(0);
  }
  if (tables == 0 && app_id == 0 && version == 0) {
    // new (or empty) database; auto_vacuum must precede the first table
    exec(s->db_, "PRAGMA auto_vacuum=INCREMENTAL");
    exec(s->db_, "PRAGMA journal_mode=WAL");
    Transaction t(s->db_);
    exec(s->db_, kSchema);
    exec(s->db_, kGenerationResults);
    exec(s->db_, kReplayRuns);
    exec(s->db_, sealing_sql().c_str());
    exec(s->db_, ("PRAGMA application_id=" + std::to_string(kApplicationId)).c_str());
    exec(s->db_, ("PRAGMA user_version=" + std::to_string(kSchemaVersion)).c_str());
    t.commit();
  } else {
    if (app_id != kApplicationId)
      throw StoreError(where + " is a SQLite database of another program (application_id " +
                       std::to_string(app_id) + "); move it away to start with an empty one");
    if (version == 1) {
      Transaction t(s->db_);
      exec(s->db_, kGenerationResults);
      exec(s->db_, "PRAGMA user_version=2");
      t.commit();
      version = 2;
    }
    if (version == 2) {
      Transaction t(s->db_);
      exec(s->db_, kReplayRuns);
      s->split_replay_results();
      exec(s->db_, "PRAGMA user_version=3");
      t.commit();
      version = 3;
    }
    if (version == 3) {
      // 4: the optimiser's state beside the population (CMA-ES, xNES)
      Transaction t(s->db_);
      bool has = false;
      {
        Stmt q(s->db_, "SELECT count(*) FROM pragma_table_info('jobs') WHERE name = ?");
        q.bind(1, std::string("optimizer_state"));
        has = q.step() && q.i64(0) > 0;
      }
      if (!has) exec(s->db_, "ALTER TABLE jobs ADD COLUMN optimizer_state BLOB");
      exec(s->db_, "PRAGMA user_version=4");
      t.commit();
      version = 4;
    }
    if (version == 4) {
      // 5: a checksum of every record (what is there now is taken as it is)
      Transaction t(s->db_);
      exec(s->db_, sealing_sql().c_str());
      exec(s->db_, "PRAGMA user_version=5");
      t.commit();
      version = 5;
    }
    if (version != kSchemaVersion)
      throw StoreError(where + " has schema version " + std::to_string(version) +
                       ", this swarmmapd reads version " + std::to_string(kSchemaVersion));
    std::string result = "no answer";
    {
      // (finished before the journal mode changes: a live statement is an open transaction,
      // and a database in another mode, such as a --backup copy, could not be switched)
      Stmt q(s->db_, "PRAGMA quick_check");
      if (q.step()) result = q.text(0);
    }
    if (result != "ok") throw StoreError(where + " is corrupt (quick_check: " + result + ")");
    exec(s->db_, "PRAGMA journal_mode=WAL");
  }
  // a committed generation survives a crash of the process and of the machine
  exec(s->db_, "PRAGMA synchronous=FULL");
  exec(s->db_, "PRAGMA foreign_keys=ON");
  s->check_ledger(init);
  // until the destructor closes the database (a crash leaves it: see above)
  {
    const int fd = ::open(s->open_marker_.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
    if (fd >= 0) ::close(fd);
  }
  return s;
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

JobRecord Store::create_job(const std::string& name, const std::string& spec_json,
                            const std::string& request_id, int total_generations,
                            const std::string& now) {
  std::lock_guard<std::mutex> lock(mu_);
  return tracked_write([&] {
    JobRecord j;
    j.seq = next_seq("job");
    ledger_pending_.job_seq = j.seq;
    char id[32];
    std::snprintf(id, sizeof id, "job-%06lld", static_cast<long long>(j.seq));
    j.id = id;
    j.name = name;
    j.request_id = request_id;
    j.spec_json = spec_json;
    j.total_generations = total_generations;
    j.created_at = now;
    Stmt ins(db_,
             "INSERT INTO jobs(id, seq, name, request_id, state, spec, total_generations, "
             "created_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
    ins.bind(1, j.id).bind(2, j.seq).bind(3, name);
    if (request_id.empty())
      ins.bind_null(4);
    else
      ins.bind(4, request_id);
    ins.bind(5, std::string(state_name(JobState::kQueued)))
        .bind(6, spec_json)
        .bind(7, total_generations)
        .bind(8, now);
    ins.run();
    return j;
  });
}

std::optional<JobRecord> Store::job(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(db_, (std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = ?").c_str());
  q.bind(1, id);
  if (!q.step()) return std::nullopt;
  return read_job(q);
}

std::optional<JobRecord> Store::job_by_request_id(const std::string& request_id) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(db_, (std::string("SELECT ") + kJobColumns + " FROM jobs WHERE request_id = ?").c_str());
  q.bind(1, request_id);
  if (!q.step()) return std::nullopt;
  return read_job(q);
}

template <class Record, class Read>
std::vector<Record> Store::page(const std::string& columns, const char* table, int64_t after_seq,
                                int limit, std::optional<JobState> state, bool newest_first,
                                Read read) {
  std::lock_guard<std::mutex> lock(mu_);
  std::string sql =
      "SELECT " + columns + " FROM " + table + " WHERE seq " + (newest_first ? "< ?" : "> ?");
  if (state) sql += " AND state = ?";
  sql += newest_first ? " ORDER BY seq DESC LIMIT ?" : " ORDER BY seq LIMIT ?";
  Stmt q(db_, sql.c_str());
  int k = 1;
  q.bind(k++, newest_first && after_seq <= 0 ? INT64_MAX : after_seq);
  if (state) q.bind(k++, std::string(state_name(*state)));
  q.bind(k++, limit);
  std::vector<Record> out;
  while (q.step()) {
    try {
      out.push_back(read(q));
    } catch (const DataLoss& e) {
      note_damaged(e.record);  // (left out of the list, named in damaged_records())
    }
  }
  return out;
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

std::vector<JobRecord> Store::jobs(int64_t after_seq, int limit, std::optional<JobState> state,
                                   bool newest_first) {
  return page<JobRecord>(kJobColumns, "jobs", after_seq, limit, state, newest_first, read_job);
}

int64_t Store::count_jobs(std::optional<JobState> state) {
  return count_in("jobs", state);
}

int64_t Store::count_unfinished_jobs() {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(db_, "SELECT count(*) FROM jobs WHERE state IN (?, ?, ?)");
  q.bind(1, std::string(state_name(JobState::kQueued)))
      .bind(2, std::string(state_name(JobState::kRunning)))
      .bind(3, std::string(state_name(JobState::kPaused)));
  q.step();
  return q.i64(0);
}

void Store::set_job_state(const std::string& id, JobState state, const std::string& started_at,
                          const std::string& ended_at, const std::string& error) {
  std::lock_guard<std::mutex> lock(mu_);
  return tracked_write([&] {
    // a finished job never resumes: its checkpoint (a whole population) is dropped
    Stmt(db_,
         is_terminal(state)
             ? "UPDATE jobs SET state = ?, started_at = ?, ended_at = ?, error = ?, population = "
               "NULL, optimizer_state = NULL WHERE id = ?"
             : "UPDATE jobs SET state = ?, started_at = ?, ended_at = ?, error = ? WHERE id = ?")
        .bind(1, std::string(state_name(state)))
        .bind(2, started_at)
        .bind(3, ended_at)
        .bind(4, error)
        .bind(5, id)
        .run();
    if (is_terminal(state)) vacuum_after_ = true;
  });
}

bool Store::delete_job(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  return tracked_write([&] {
    Stmt(db_, "DELETE FROM generations WHERE job_id = ?").bind(1, id).run();
    Stmt(db_, "DELETE FROM generation_results WHERE job_id = ?").bind(1, id).run();
    Stmt(db_, "DELETE FROM jobs WHERE id = ?").bind(1, id).run();
    const bool deleted = sqlite3_changes(db_) > 0;
    // give the freed pages back to the file system (databases made before auto_vacuum was set
    // keep them for reuse until a VACUUM)
    vacuum_after_ = true;
    return deleted;
  });
}

void Store::commit_generation(const std::string& job_id, const GenerationRecord& g,
                              const std::vector<Genome>& next_population,
                              const std::string& trial_record, const std::string& optimizer_state) {
  const std::string blob = encode_population(next_population);
  std::lock_guard<std::mutex> lock(mu_);
  return tracked_write([&] {
    Stmt(db_,
         "INSERT INTO generations(job_id, generation, best, mean, worst, std, wall_s, "
         "evals_per_s, best_index, failed_genomes, best_genome, metrics, crc) "
         "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, "
         "swarm_crc(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12))")
        .bind(1, job_id)
        .bind(2, g.generation)
        .bind(3, g.best)
        .bind(4, g.mean)
        .bind(5, g.worst)
        .bind(6, g.std)
        .bind(7, g.wall_s)
        .bind(8, g.evals_per_s)
        .bind(9, g.best_index)
        .bind(10, g.failed_genomes)
        .bind(11, g.best_genome_json)
        .bind(12, g.metrics_json)
        .run();
    Stmt up(db_,
            // (the new values' checksums, as the seals list the columns: old values on the right)
            "UPDATE jobs SET generations_done = ?1, population = ?2, optimizer_state = ?3, "
            "best_fitness = max(COALESCE(best_fitness, ?4), ?5), last_mean_fitness = ?6, "
            "evals_per_s = ?7, run_wall_s = run_wall_s + ?8, "
            "crc = swarm_crc(id, seq, name, request_id, state, spec, total_generations, "
            "created_at, started_at, ended_at, error, ?1, max(COALESCE(best_fitness, ?4), ?5), "
            "?6, ?7, run_wall_s + ?8), checkpoint_crc = swarm_crc(?2, ?3) WHERE id = ?9");
    up.bind(1, g.generation + 1)
        .bind_blob(2, blob.data(), blob.size())
        .bind_blob(3, optimizer_state.data(), optimizer_state.size())
        .bind(4, g.best)
        .bind(5, g.best)
        .bind(6, g.mean)
        .bind(7, g.evals_per_s)
        .bind(8, g.wall_s)
        .bind(9, job_id);
    up.run();
    if (sqlite3_changes(db_) != 1) throw StoreError("commit_generation: no job " + job_id);
    if (!trial_record.empty())
      Stmt(db_,
           "INSERT INTO generation_results(job_id, generation, trial_record, crc) "
           "VALUES (?1, ?2, ?3, swarm_crc(?1, ?2, ?3))")
          .bind(1, job_id)
          .bind(2, g.generation)
          .bind_blob(3, trial_record.data(), trial_record.size())
          .run();
  });
}

std::optional<std::string> Store::trial_record(const std::string& job_id, int generation) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(db_, ("SELECT trial_record, " + intact(seal("generation_results")) +
               " FROM generation_results WHERE job_id = ? AND generation = ?")
                  .c_str());
  q.bind(1, job_id).bind(2, generation);
  if (!q.step()) return std::nullopt;
  if (!q.i64(1)) damaged(job_id + " generation " + std::to_string(generation) + " recorded trial");
  size_t n = 0;
  const void* p = q.blob(0, n);
  return std::string(static_cast<const char*>(p), n);
}

std::optional<std::vector<Genome>> Store::checkpoint(const std::string& job_id, int genome_length) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(db_, ("SELECT population, " + intact(seal("jobs", "checkpoint_crc")) +
               " FROM jobs WHERE id = ?")
                  .c_str());
  q.bind(1, job_id);
  if (!q.step()) return std::nullopt;
  if (!q.i64(1)) damaged(job_id + " checkpoint");
  if (q.is_null(0)) return std::nullopt;
  size_t n = 0;
  const auto* p = static_cast<const unsigned char*>(q.blob(0, n));
  uint32_t count = 0, len = 0;
  if (n < 8) throw StoreError("checkpoint of " + job_id + " is truncated");
  std::memcpy(&count, p, 4);
  std::memcpy(&len, p + 4, 4);
  if (static_cast<int>(len) != genome_length || n != 8 + static_cast<size_t>(count) * len * 8)
    throw StoreError("checkpoint of " + job_id + " does not match its spec");
  std::vector<Genome> pop(count, Genome(len));
  for (uint32_t i = 0; i < count; ++i)
    std::memcpy(pop[i].data(), p + 8 + static_cast<size_t>(i) * len * 8, len * 8);
  return pop;
}

std::string Store::optimizer_state(const std::string& job_id) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(db_, ("SELECT optimizer_state, " + intact(seal("jobs", "checkpoint_crc")) +
               " FROM jobs WHERE id = ?")
                  .c_str());
  q.bind(1, job_id);
  if (!q.step()) return {};
  if (!q.i64(1)) damaged(job_id + " checkpoint");
  if (q.is_null(0)) return {};
  size_t n = 0;
  const void* p = q.blob(0, n);
  return std::string(static_cast<const char*>(p), n);
}

std::vector<GenerationRecord> Store::generations(const std::string& job_id, int from, int limit) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(db_, (std::string("SELECT ") + kGenerationColumns +
               " FROM generations WHERE job_id = ? AND generation >= ? ORDER BY generation "
               "LIMIT ?")
                  .c_str());
  q.bind(1, job_id).bind(2, from).bind(3, limit);
  std::vector<GenerationRecord> out;
  while (q.step()) out.push_back(read_generation(q));
  return out;
}

std::optional<GenerationRecord> Store::generation(const std::string& job_id, int generation) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(db_, (std::string("SELECT ") + kGenerationColumns +
               " FROM generations WHERE job_id = ? AND generation = ?")
                  .c_str());
  q.bind(1, job_id).bind(2, generation);
  if (!q.step()) return std::nullopt;
  return read_generation(q);
}

std::optional<GenerationRecord> Store::best_generation(const std::string& job_id) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(db_, (std::string("SELECT ") + kGenerationColumns +
               " FROM generations WHERE job_id = ? ORDER BY best DESC, generation LIMIT 1")
                  .c_str());
  q.bind(1, job_id);
  if (!q.step()) return std::nullopt;
  return read_generation(q);
}

ReplayRecord Store::create_replay(const std::string& request_json, const std::string& now) {
  std::lock_guard<std::mutex> lock(mu_);
  return tracked_write([&] {
    ReplayRecord r;
    r.seq = next_seq("replay");
    ledger_pending_.replay_seq = r.seq;
    char id[32];
    std::snprintf(id, sizeof id, "replay-%06lld", static_cast<long long>(r.seq));
    r.id = id;
    r.request_json = request_json;
    r.created_at = now;
    Stmt(db_, "INSERT INTO replays(id, seq, state, request, created_at) VALUES (?, ?, ?, ?, ?)")
        .bind(1, r.id)
        .bind(2, r.seq)
        .bind(3, std::string(state_name(JobState::kQueued)))
        .bind(4, request_json)
        .bind(5, now)
        .run();
    return r;
  });
}

std::optional<ReplayRecord> Store::replay(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(db_, (std::string("SELECT ") + kReplayColumns + " FROM replays WHERE id = ?").c_str());
  q.bind(1, id);
  if (!q.step()) return std::nullopt;
  return read_replay(q);
}

std::vector<ReplayRecord> Store::replays(int64_t after_seq, int limit,
                                         std::optional<JobState> state, bool newest_first) {
  return page<ReplayRecord>(kReplayColumns, "replays", after_seq, limit, state, newest_first,
                            read_replay);
}

int64_t Store::count_replays(std::optional<JobState> state) {
  return count_in("replays", state);
}

std::vector<ReplayRecord> Store::replays_in_state(JobState state) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(db_,
         (std::string("SELECT ") + kReplayColumns + " FROM replays WHERE state = ? ORDER BY seq")
             .c_str());
  q.bind(1, std::string(state_name(state)));
  std::vector<ReplayRecord> out;
  while (q.step()) {
    try {
      out.push_back(read_replay(q));
    } catch (const DataLoss& e) {
      note_damaged(e.record);
    }
  }
  return out;
}

bool Store::delete_replay(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  return tracked_write([&] {
    Stmt(db_, "DELETE FROM replays WHERE id = ?").bind(1, id).run();
    const bool deleted = sqlite3_changes(db_) > 0;
    vacuum_after_ = true;
    return deleted;
  });
}

void Store::start_replay(const std::string& id, const std::string& started_at) {
  std::lock_guard<std::mutex> lock(mu_);
  return tracked_write([&] {
    Stmt(db_, "UPDATE replays SET state = ?, started_at = ? WHERE id = ?")
        .bind(1, std::string(state_name(JobState::kRunning)))
        .bind(2, started_at)
        .bind(3, id)
        .run();
  });
}

void Store::finish_replay(const std::string& id, JobState state, const std::string& summary_json,
                          const std::vector<ReplayRunBlobs>& runs, const std::string& error,
                          const std::string& ended_at) {
  std::lock_guard<std::mutex> lock(mu_);
  return tracked_write([&] {
    Stmt(db_, "UPDATE replays SET state = ?, result = ?, error = ?, ended_at = ? WHERE id = ?")
        .bind(1, std::string(state_name(state)))
        .bind(2, summary_json)
        .bind(3, error)
        .bind(4, ended_at)
        .bind(5, id)
        .run();
    // (a replay that ran again after a restart replaces what an earlier attempt left)
    Stmt(db_, "DELETE FROM replay_runs WHERE replay_id = ?").bind(1, id).run();
    for (size_t k = 0; k < runs.size(); ++k)
      Stmt(db_,
           "INSERT INTO replay_runs(replay_id, run, map, trajectory, crc) "
           "VALUES (?1, ?2, ?3, ?4, swarm_crc(?1, ?2, ?3, ?4))")
          .bind(1, id)
          .bind(2, static_cast<int64_t>(k))
          .bind_blob(3, runs[k].map)
          .bind_blob(4, runs[k].trajectory)
          .run();
  });
}

std::optional<ReplayRunBlobs> Store::replay_run(const std::string& id, int run) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(db_, ("SELECT map, trajectory, " + intact(seal("replay_runs")) +
               " FROM replay_runs WHERE replay_id = ? AND run = ?")
                  .c_str());
  q.bind(1, id).bind(2, static_cast<int64_t>(run));
  if (!q.step()) return std::nullopt;
  if (!q.i64(2)) damaged(id + " run " + std::to_string(run));
  return ReplayRunBlobs{q.blob(0), q.blob(1)};
}

Ledger Store::database_counts() {
  Ledger l;
  Stmt q(db_, "SELECT name, value FROM counters");
  while (q.step()) {
    const std::string name = q.text(0);
    if (name == "commits") l.commits = static_cast<uint64_t>(q.i64(1));
    if (name == "job") l.job_seq = q.i64(1);
    if (name == "replay") l.replay_seq = q.i64(1);
  }
  return l;
}

void Store::check_ledger(bool init) {
  Ledger db = database_counts();
  if (ledger_.state() == LedgerFile::State::kDamaged)
    notes_.push_back("the ledger (" + (dir_ / "LEDGER").string() +
                     ") was damaged: it is written again from the database, so a rollback "
                     "before this start could not be told");
  const Ledger& acked = ledger_.last();
  if (ledger_.state() == LedgerFile::State::kOk && db.commits < acked.commits) {
    if (!init)
      throw StoreError(db_path_.string() +
                       " is older than what this server acknowledged: " + lost_since(acked, db) +
                       ". A write-ahead log cut short or damaged after a crash, or an old copy "
                       "put in its place, does this" +
                       restore_hint(dir_) +
                       ", or start with --init to go on from the database as it is (a backup "
                       "you restored on purpose also needs --init once)");
    // going on as it is: ids stay unique, and the count goes on from what was acknowledged
    notes_.push_back("started on a rolled-back database (--init): " + lost_since(acked, db));
    Transaction t(db_);
    for (const auto& [name, value] : {std::pair<const char*, int64_t>{"job", acked.job_seq},
                                      {"replay", acked.replay_seq},
                                      {"commits", static_cast<int64_t>(acked.commits)}})
      Stmt(db_,
           "INSERT INTO counters(name, value) VALUES (?, ?) "
           "ON CONFLICT(name) DO UPDATE SET value = max(value, excluded.value)")
          .bind(1, std::string(name))
          .bind(2, value)
          .run();
    t.commit();
    db = database_counts();
  }
  ledger_now_ = db;
  ledger_.write(ledger_now_);
}

std::vector<std::string> Store::open_notes() const {
  return notes_;
}

void Store::note_damaged(const std::string& record) {
  std::lock_guard<std::mutex> lock(health_mu_);
  if (std::find(damaged_.begin(), damaged_.end(), record) == damaged_.end())
    damaged_.push_back(record);
}

std::vector<std::string> Store::damaged_records() {
  std::lock_guard<std::mutex> lock(health_mu_);
  return damaged_;
}

std::vector<std::string> damaged_records_in(sqlite3* db) {
  std::vector<std::string> out;
  for (const Seal& seal : kSeals) {
    Stmt q(db, (std::string("SELECT ") + seal.name + " FROM " + seal.table + " WHERE NOT " +
                intact(seal))
                   .c_str());
    while (q.step()) out.push_back(printable(q.text(0)));
  }
  return out;
}

std::vector<std::string> Store::check() {
  std::vector<std::string> out;
  {
    std::lock_guard<std::mutex> lock(mu_);
    out = damaged_records_in(db_);
  }
  for (const std::string& r : out) note_damaged(r);
  return out;
}

void Store::split_replay_results() {
  std::vector<std::pair<std::string, std::string>> rows;
  {
    Stmt q(db_, "SELECT id, result FROM replays WHERE result != ''");
    while (q.step()) rows.emplace_back(q.text(0), q.text(1));
  }
  for (auto& [id, text] : rows) {
    nlohmann::json result = nlohmann::json::parse(text, nullptr, false);
    if (!result.is_object() || !result.contains("runs") || !result["runs"].is_array()) continue;
    int k = 0;
    for (auto& run : result["runs"]) {
      ReplayRunBlobs b;
      if (run.contains("map")) {
        const nlohmann::json& m = run["map"];
        RosMap map;
        map.width = m.value("width", 0);
        map.height = m.value("height", 0);
        map.resolution_m = m.value("resolution_m", 0.0);
        map.origin_x_m = m["origin_m"][0].get<double>();
        map.origin_y_m = m["origin_m"][1].get<double>();
        for (const auto& c : m["cells"]) map.cells.push_back(static_cast<int8_t>(c.get<int>()));
        b.map = encode_ros_map(map);
        run.erase("map");
      }
      if (run.contains("trajectory")) {
        b.trajectory = deflate_text(run["trajectory"].dump());
        run.erase("trajectory");
      }
      Stmt(db_, "INSERT INTO replay_runs(replay_id, run, map, trajectory) VALUES (?, ?, ?, ?)")
          .bind(1, id)
          .bind(2, static_cast<int64_t>(k++))
          .bind_blob(3, b.map)
          .bind_blob(4, b.trajectory)
          .run();
    }
    Stmt(db_, "UPDATE replays SET result = ? WHERE id = ?")
        .bind(1, result.dump())
        .bind(2, id)
        .run();
  }
}

}  // namespace swarm::store
