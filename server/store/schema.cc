// The schema and its migrations: the tables of each version, Store::open (which makes or
// upgrades a database, checks it and the ledger), and the checks of an opened database.
#include "store/store.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "store/record_checksum.h"
#include "store/replay_run_codec.h"
#include "store/schema.h"
#include "store/sqlite_statement.h"

namespace swarm::store {

namespace {

constexpr int kApplicationId = 0x53574d50;  // "SWMP"
// 6: generations.best_genome holds the genes (a BLOB) instead of the genome file; rows of
// version 5 keep their text, which reads as before (jobs_table.cc)
// 7: jobs.spec_hash and jobs.spec_version, the spec's identity, filled in for older rows
constexpr int kSchemaVersion = 11;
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
  run_wall_s REAL NOT NULL DEFAULT 0,
  spec_hash TEXT NOT NULL DEFAULT '',
  spec_version INTEGER NOT NULL DEFAULT 0
);
CREATE INDEX jobs_by_spec_hash ON jobs(spec_hash);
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
    {"checkpoint_chunks", "crc", "job_id, chunk, genes",
     "job_id = NEW.job_id AND chunk = NEW.chunk", "job_id || ' checkpoint chunk ' || chunk", 8},
    {"validations", "crc",
     "job_id, generation, eligible, score, connected, candidate, genes, "
     "candidates",
     "job_id = NEW.job_id AND generation = NEW.generation",
     "job_id || ' generation ' || generation || ' validation'", 9},
    {"archive_changes", "crc", "job_id, generation, changes",
     "job_id = NEW.job_id AND generation = NEW.generation",
     "job_id || ' generation ' || generation || ' archive'", 10},
    {"generation_recordings", "crc", "job_id, generation, mcap", "rowid = NEW.rowid",
     "job_id || ' generation ' || generation || ' recording'", 11},
    {"replay_recordings", "crc", "replay_id, run, mcap", "rowid = NEW.rowid",
     "replay_id || ' run ' || run || ' recording'", 11},
};

}  // namespace

const Seal& seal(const char* table, const char* crc) {
  for (const Seal& s : kSeals)
    if (std::strcmp(s.table, table) == 0 && std::strcmp(s.crc, crc) == 0) return s;
  throw std::logic_error(std::string("no seal for ") + table);
}

// The expression a read selects beside a record: 1 when its checksum holds.
std::string intact(const Seal& s) {
  return std::string("(") + s.crc + " IS swarm_crc(" + s.columns + "))";
}

namespace {

// 4 -> 5: a checksum column and its triggers per seal, then every existing row sealed. A
// statement may compute the checksum itself (the large rows of commit_generation and
// finish_replay: a trigger's second UPDATE writes the whole row again, a checkpoint of 1000
// genomes made a commit 10x slower); the triggers seal only rows whose statement did not.
std::string sealing_sql(int from_version, int to_version) {
  std::string sql;
  for (const Seal& s : kSeals) {
    if (s.version <= from_version || s.version > to_version) continue;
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

// What PRAGMA integrity_check finds, one line each (none: the file's structure and every index
// agree with the tables). Finished before it returns: a live statement is an open transaction,
// and a database in another journal mode, such as a --backup copy, could not be switched.
std::vector<std::string> integrity_problems(sqlite3* db) {
  std::vector<std::string> out;
  Stmt q(db, "PRAGMA integrity_check(20)");
  while (q.step()) {
    const std::string line = q.text(0);
    if (line != "ok") out.push_back(line);
  }
  return out;
}

std::string restore_hint(const std::filesystem::path& dir) {
  return ". Stop the server and copy a backup (made by swarmmapd --backup FILE) to " +
         (dir / kDatabaseFile).string() + ", removing its -wal and -shm files";
}

// Added in version 8: a checkpoint's genomes in chunks of about 1 MiB (jobs.population then
// holds its 8-byte header), so that a commit never builds the whole population as one value.
constexpr const char* kCheckpointChunks = R"sql(
CREATE TABLE checkpoint_chunks (
  job_id TEXT NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  chunk INTEGER NOT NULL,
  genes BLOB NOT NULL,
  PRIMARY KEY (job_id, chunk)
) WITHOUT ROWID;
)sql";

// Added in version 9: a validated generation's candidates (evolution.validation) and its best,
// from which the job's champion is chosen.
constexpr const char* kValidations = R"sql(
CREATE TABLE validations (
  job_id TEXT NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  generation INTEGER NOT NULL,
  eligible INTEGER NOT NULL,
  score REAL NOT NULL,
  connected REAL NOT NULL,
  candidate INTEGER NOT NULL,
  genes BLOB NOT NULL,
  candidates TEXT NOT NULL,
  PRIMARY KEY (job_id, generation)
) WITHOUT ROWID;
)sql";

// Added in version 10: what a generation changed in a MAP-Elites archive (evolution.archive):
// the cells it filled, took or emptied, with their elites (swarm::encode_changes); the archive of
// any generation is its changes applied in order.
constexpr const char* kArchiveChanges = R"sql(
CREATE TABLE archive_changes (
  job_id TEXT NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  generation INTEGER NOT NULL,
  changes BLOB NOT NULL,
  PRIMARY KEY (job_id, generation)
) WITHOUT ROWID;
)sql";

// Added in version 11: runs recorded as MCAP files (server/mcap/): a generation's recorded trial
// and a replay's runs, each its own row (a download reads one file and nothing else).
constexpr const char* kRecordings = R"sql(
CREATE TABLE generation_recordings (
  job_id TEXT NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  generation INTEGER NOT NULL,
  mcap BLOB NOT NULL,
  PRIMARY KEY (job_id, generation)
);
CREATE TABLE replay_recordings (
  replay_id TEXT NOT NULL REFERENCES replays(id) ON DELETE CASCADE,
  run INTEGER NOT NULL,
  mcap BLOB NOT NULL,
  PRIMARY KEY (replay_id, run)
);
)sql";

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
    exec(s->db_, kCheckpointChunks);
    exec(s->db_, kValidations);
    exec(s->db_, kArchiveChanges);
    exec(s->db_, kRecordings);
    exec(s->db_, sealing_sql(0, kSchemaVersion).c_str());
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
      exec(s->db_, sealing_sql(4, 5).c_str());
      exec(s->db_, "PRAGMA user_version=5");
      t.commit();
      version = 5;
    }
    if (version == 5) {
      // 6: new generation rows store their genes alone (the old rows stay as they are)
      exec(s->db_, "PRAGMA user_version=6");
      version = 6;
    }
    if (version == 6) {
      // 7: the spec's identity beside it, computed from the stored text (which stays as it is)
      Transaction t(s->db_);
      exec(s->db_,
           "ALTER TABLE jobs ADD COLUMN spec_hash TEXT NOT NULL DEFAULT '';\n"
           "ALTER TABLE jobs ADD COLUMN spec_version INTEGER NOT NULL DEFAULT 0;\n"
           "CREATE INDEX IF NOT EXISTS jobs_by_spec_hash ON jobs(spec_hash);");
      s->fill_spec_identities();
      exec(s->db_, "PRAGMA user_version=7");
      t.commit();
      version = 7;
    }
    if (version == 7) {
      // 8: new checkpoints in chunks (a checkpoint stored whole stays as it is until the next)
      Transaction t(s->db_);
      exec(s->db_, kCheckpointChunks);
      exec(s->db_, sealing_sql(7, 8).c_str());
      exec(s->db_, "PRAGMA user_version=8");
      t.commit();
      version = 8;
    }
    if (version == 8) {
      // 9: validations (jobs of before have none: their champion is the best training fitness)
      Transaction t(s->db_);
      exec(s->db_, kValidations);
      exec(s->db_, sealing_sql(8, 9).c_str());
      exec(s->db_, "PRAGMA user_version=9");
      t.commit();
      version = 9;
    }
    if (version == 9) {
      // 10: archive changes (jobs of before are not map_elites: they have none)
      Transaction t(s->db_);
      exec(s->db_, kArchiveChanges);
      exec(s->db_, sealing_sql(9, 10).c_str());
      exec(s->db_, "PRAGMA user_version=10");
      t.commit();
      version = 10;
    }
    if (version == 10) {
      // 11: recordings (what ran before has none: its downloads answer 404)
      Transaction t(s->db_);
      exec(s->db_, kRecordings);
      exec(s->db_, sealing_sql(10, 11).c_str());
      exec(s->db_, "PRAGMA user_version=11");
      t.commit();
      version = 11;
    }
    if (version != kSchemaVersion)
      throw StoreError(where + " has schema version " + std::to_string(version) +
                       ", this swarmmapd reads version " + std::to_string(kSchemaVersion));
    // integrity_check, not quick_check: only it compares each index with its table (a flipped
    // byte in the jobs' id index passed quick_check, and GET of a listed job answered 404).
    // Damage to indexes alone is repaired from the tables, saying so; any other is refused.
    std::vector<std::string> problems = integrity_problems(s->db_);
    if (!problems.empty() && std::all_of(problems.begin(), problems.end(), [](const auto& p) {
          return p.find(" index ") != std::string::npos;
        })) {
      exec(s->db_, "REINDEX");
      s->notes_.push_back(
          "the database's indexes were damaged (integrity_check: " + problems.front() +
          (problems.size() > 1 ? ", ..." : "") + "): rebuilt from the tables with REINDEX");
      s->reindexed_ = true;
      problems = integrity_problems(s->db_);
    }
    if (!problems.empty())
      throw StoreError(where + " is corrupt (integrity_check: " + problems.front() + ")");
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
  // An empty or unreadable ledger beside a database that has commits cannot say whether the
  // database is what was acknowledged (an emptied ledger and a cut write-ahead log handed out
  // an id a second time): refused like a missing database. (No ledger at all is a backup put
  // in a fresh directory, or a database older than the ledger: its counts start the ledger.)
  const LedgerFile::State ls = ledger_.state();
  if ((ls == LedgerFile::State::kEmpty || ls == LedgerFile::State::kDamaged) && db.commits > 0) {
    const std::string what = "the ledger (" + (dir_ / "LEDGER").string() + ") is " +
                             (ls == LedgerFile::State::kEmpty ? "empty" : "damaged");
    if (!init)
      throw StoreError(what + ", so whether " + db_path_.string() +
                       " still holds every commit this server acknowledged cannot be told "
                       "(it holds " +
                       std::to_string(db.commits) + " commits, jobs up to " +
                       record_id("job", db.job_seq) + ")" + restore_hint(dir_) +
                       ", or start with --init to go on from the database as it is");
    notes_.push_back(what + ": started with --init from the database as it is (" +
                     std::to_string(db.commits) +
                     " commits); a rollback before this start "
                     "could not be told");
  }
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
    {
      // (a --backup copy of an older schema has no tables of later ones)
      Stmt t(db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = ?");
      t.bind(1, std::string(seal.table));
      if (!t.step() || t.i64(0) == 0) continue;
    }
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
