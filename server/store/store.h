// Crash-safe persistence of jobs, their generations, checkpoints and replays: one SQLite
// database in the data directory (WAL, synchronous=FULL). A generation's statistics, best genome
// and the checkpoint to resume after it are committed in one transaction, so a crash at any
// moment leaves either the whole generation or none of it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "store/job_state.h"
#include "store/ledger.h"
#include "swarm/optimizer.h"

struct sqlite3;

namespace swarm::store {

class Stmt;  // (sqlite_statement.h)

struct JobRecord {
  std::string id;
  int64_t seq = 0;  // submission order: the queue and the listing follow it
  std::string name;
  std::string request_id;  // "" = none
  JobState state = JobState::kQueued;
  std::string spec_json;  // the fully resolved spec
  // who the spec is: FNV-1a (64 bits, 16 hex digits) of spec_json's text, which is what a
  // genome file's spec_hash says of its job; and the spec's schema_version (0: unreadable)
  std::string spec_hash;
  int spec_version = 0;
  int total_generations = 0;
  std::string created_at, started_at, ended_at;  // RFC 3339, "" = not yet
  std::string error;                             // when FAILED
  int generations_done = 0;                      // = the generation a resume starts at
  bool has_stats = false;                        // at least one generation done
  double best_fitness = 0.0;                     // best of any generation so far
  double last_mean_fitness = 0.0;                // of the latest generation
  double evals_per_s = 0.0;                      // trials per second, latest generation
  double run_wall_s = 0.0;                       // time spent evaluating, all generations
};

// JobRecord::spec_hash and spec_version of a stored spec's text.
std::string spec_text_hash(std::string_view spec_json);
int spec_schema_version(std::string_view spec_json);

struct GenerationRecord {
  int generation = 0;
  double best = 0.0, mean = 0.0, worst = 0.0, std = 0.0;
  double wall_s = 0.0, evals_per_s = 0.0;
  int best_index = 0;
  int failed_genomes = 0;
  // the best genome's genes; the genome file (with the job) is made only when exported
  Genome best_genes;
  std::string metrics_json;  // the best genome's metrics
};

// A validated generation (evolution.validation): its best candidate and every candidate's scores.
struct ValidationRecord {
  int generation = 0;
  bool eligible = true;  // its mean connected fraction reached the job's floor
  double score = 0.0;    // mean coverage while connected on the validation suite
  double connected = 0.0;
  int candidate = 0;  // its genome index in the generation (-1: the samples' centroid)
  Genome genes;       // (empty where a listing leaves them out)
  // [{"index", "fitness", "score", "connected", "eligible"}, ...] of every candidate
  std::string candidates_json;
};

struct ReplayRecord {
  std::string id;
  int64_t seq = 0;
  JobState state = JobState::kQueued;
  std::string request_json;  // the resolved request
  std::string result_json;   // when SUCCEEDED: the summary (runs without maps and trajectories)
  std::string error;
  std::string created_at, started_at, ended_at;
};

// A replay run's large parts, encoded (replay_run_codec.h): its map and, if recorded, its
// trajectories (empty if not).
struct ReplayRunBlobs {
  std::string map;
  std::string trajectory;
  // the run as an MCAP file (server/mcap/; "" = none): stored in its own table, so replay_run()
  // leaves it empty; replay_recording() reads it
  std::string recording;
};

// Opening failures (a foreign or corrupt database, a locked directory) and failed writes.
// `code` is SQLite's primary result code when SQLite failed (0 otherwise).
struct StoreError : std::runtime_error {
  explicit StoreError(const std::string& what, int code = 0)
      : std::runtime_error(what), code(code) {}
  int code;
  // The disk or the quota is full (HTTP 507); the storage cannot be written for another reason
  // (I/O error, read-only): both pass when the storage recovers, unlike a corrupt database.
  bool full() const;
  bool storage_unavailable() const;
};

// A record whose checksum does not match what is stored (a flipped byte on disk, a write the
// storage lost): it is never served as data. `record` names it ("job-000002 generation 3").
struct DataLoss : StoreError {
  explicit DataLoss(const std::string& record)
      : StoreError(record +
                   " is damaged: its checksum does not match what is stored; restore "
                   "the data directory from a --backup copy"),
        record(record) {}
  std::string record;
};

// A page of a list (jobs, replays, a job's generations): its intact records in order, the
// damaged ones met on the way (left out, named), and where the next page starts. A damaged
// record never ends a list early: paging goes on past it.
template <class Record>
struct Page {
  std::vector<Record> records;
  std::vector<std::string> damaged;
  int64_t last_key = 0;  // seq (generation) of the last row this page read, intact or not
  bool more = false;     // rows follow last_key
};

// Whether the last write reached the database (/healthz reports degraded while writes fail).
struct WriteHealth {
  bool ok = true;
  std::string reason;  // of the last failed write
  std::string since;   // RFC 3339: the first failure of the current run of failures
};

class Store {
 public:
  // Creates the directory and the database if missing, else checks that the database is ours
  // and intact; holds an exclusive lock on the directory while open. Throws StoreError. A
  // database file of 0 bytes, one whose last user did not close it and whose write-ahead log
  // is gone (the latest commits with it), a missing one where a server kept one, and one older
  // than the ledger (LEDGER, ledger.h) says was acknowledged, are refused unless `init`: then
  // it starts empty, or as the file is, with the id counters raised to those acknowledged.
  static std::unique_ptr<Store> open(const std::filesystem::path& data_dir, bool init = false);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  const std::filesystem::path& database_path() const { return db_path_; }
  // What opening found and did that an operator should hear of (a damaged ledger, a rolled-back
  // database started with init).
  std::vector<std::string> open_notes() const;
  // Whether opening found damaged indexes and rebuilt them (REINDEX; also in open_notes()).
  bool rebuilt_indexes() const { return reindexed_; }

  // A size quota for the database (0 = none): writes beyond it fail as on a full disk.
  void set_max_bytes(int64_t bytes);
  WriteHealth write_health();

  // Every record's checksum (record_checksum.h): the names of the damaged ones. Reads check
  // the records they read and throw DataLoss for a damaged one; lists leave damaged records out
  // and note them here, with those check() found.
  std::vector<std::string> check();
  std::vector<std::string> damaged_records();

  // Jobs. create_job assigns id and seq.
  JobRecord create_job(const std::string& name, const std::string& spec_json,
                       const std::string& request_id, int total_generations,
                       const std::string& now);
  std::optional<JobRecord> job(const std::string& id);
  std::optional<JobRecord> job_by_request_id(const std::string& request_id);
  // Jobs with seq > after_seq in submission order, at most `limit` intact ones, optionally in
  // one state; `newest_first`: seq < after_seq (0: from the newest), newest first.
  Page<JobRecord> jobs(int64_t after_seq, int limit, std::optional<JobState> state,
                       bool newest_first = false);
  int64_t count_jobs(std::optional<JobState> state);
  // Jobs that have not ended: queued, running or paused.
  int64_t count_unfinished_jobs();
  void set_job_state(const std::string& id, JobState state, const std::string& started_at,
                     const std::string& ended_at, const std::string& error);
  bool delete_job(const std::string& id);

  // One transaction: the generation's row, the job's progress, the checkpoint (the population
  // to evaluate next, as generation g.generation + 1) and the generation's recorded trial
  // (store/trial_record_codec.h; "" = none).
  void commit_generation(const std::string& job_id, const GenerationRecord& g,
                         const std::vector<Genome>& next_population,
                         const std::string& trial_record = "",
                         const std::string& optimizer_state = "",
                         const ValidationRecord* validation = nullptr,
                         const std::string* archive_changes = nullptr,
                         const std::string* recording = nullptr);
  // The generation's recorded trial as an MCAP file (nullopt: none, e.g. from before schema
  // version 11, or a job whose server kept no recordings).
  std::optional<std::string> generation_recording(const std::string& job_id, int generation);
  // The encoded trial record of a generation (nullopt: none, e.g. from schema version 1).
  std::optional<std::string> trial_record(const std::string& job_id, int generation);
  std::optional<std::vector<Genome>> checkpoint(const std::string& job_id, int genome_length);
  // The optimiser's state committed with the checkpoint (empty: none, as for the GA).
  std::string optimizer_state(const std::string& job_id);
  // Generations >= from, at most `limit` intact ones (last_key: a generation number).
  Page<GenerationRecord> generations(const std::string& job_id, int from, int limit);
  std::optional<GenerationRecord> generation(const std::string& job_id, int generation);
  // The generation with the highest best fitness (the earliest on ties).
  std::optional<GenerationRecord> best_generation(const std::string& job_id);
  // The job's champion: the validated generation whose best candidate is eligible and scores
  // highest (the earliest on ties); nullopt when no generation was validated.
  std::optional<ValidationRecord> champion(const std::string& job_id);
  // Every validated generation in order, without genes (the fitness chart's second curve).
  std::vector<ValidationRecord> validations(const std::string& job_id);
  // MAP-Elites: what generations 0..up_to changed in the archive, in order (encoded changes,
  // swarm::decode_changes; applied in turn they give that generation's archive).
  std::vector<std::string> archive_changes(const std::string& job_id, int up_to);

  // Replays.
  ReplayRecord create_replay(const std::string& request_json, const std::string& now);
  std::optional<ReplayRecord> replay(const std::string& id);
  std::vector<ReplayRecord> replays_in_state(JobState state);
  // As jobs(): a page of replays, in submission order or newest first.
  Page<ReplayRecord> replays(int64_t after_seq, int limit, std::optional<JobState> state,
                             bool newest_first = false);
  int64_t count_replays(std::optional<JobState> state);
  // A replay's end: its summary result and, per run, its map and trajectories (kept in
  // replay_runs, read one run at a time with replay_run()).
  void finish_replay(const std::string& id, JobState state, const std::string& summary_json,
                     const std::vector<ReplayRunBlobs>& runs, const std::string& error,
                     const std::string& ended_at);
  std::optional<ReplayRunBlobs> replay_run(const std::string& id, int run);
  // A run as an MCAP file (nullopt: none, e.g. a suite replay's or one from before version 11).
  std::optional<std::string> replay_recording(const std::string& id, int run);
  // The names of a replay's runs whose checksum fails ("replay-000001 run 3"), without
  // reading them out: what a response checks before it starts streaming them.
  std::vector<std::string> damaged_runs(const std::string& id);
  void start_replay(const std::string& id, const std::string& started_at);
  bool delete_replay(const std::string& id);

 private:
  Store() = default;
  int64_t next_seq(const char* key);
  // A page of jobs or replays (store.cc: jobs(), replays()) read with `read`; damaged records
  // are left out and noted. count_in: the rows of `table`, optionally in one state.
  template <class Record, class Read>
  Page<Record> page(const std::string& columns, const char* table, int64_t after_seq, int limit,
                    std::optional<JobState> state, bool newest_first, Read read);
  // The rows of `q` read with `read` into a page of at most `limit` intact records (the row after
  // them only tells that more follow); damaged ones are left out and noted. last_key: the
  // `key_column` of the last row read (start_key when none was).
  template <class Record, class Read>
  Page<Record> read_page(Stmt& q, int limit, int key_column, int64_t start_key, Read read);
  int64_t count_in(const char* table, std::optional<JobState> state);
  void note_damaged(const std::string& record);
  // The counts the database holds (commits, last job and replay ids); the ledger's check at
  // open: a database behind it is refused unless `init`.
  Ledger database_counts();
  void check_ledger(bool init);
  // schema 2 -> 3: results with inline maps and trajectories become summaries and replay_runs
  void split_replay_results();
  // schema 6 -> 7: every job's spec_hash and spec_version from its stored spec
  void fill_spec_identities();
  // Runs a write, noting in write_health() whether the storage took it.
  template <class F>
  auto tracked_write(F&& write);

  std::mutex health_mu_;
  WriteHealth health_;
  std::vector<std::string> damaged_;
  LedgerFile ledger_;
  Ledger ledger_now_, ledger_pending_;  // acknowledged; of the write in progress
  bool vacuum_after_ = false;
  bool reindexed_ = false;
  std::vector<std::string> notes_;

  std::filesystem::path dir_, db_path_;
  int lock_fd_ = -1;
  std::filesystem::path open_marker_;  // exists while a server has the database open
  sqlite3* db_ = nullptr;
  std::mutex mu_;
};

// The names of the records of a swarmmap database (schema 5 or later, swarm_crc registered on
// `db`: record_checksum.h) whose checksum fails; Store::check() on an open store.
std::vector<std::string> damaged_records_in(sqlite3* db);

// "2026-12-12T08:56:54.123Z"
std::string now_rfc3339();

}  // namespace swarm::store
