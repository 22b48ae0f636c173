// Tests for server/store: the SQLite store (persistence, checkpoints, opening checks) and the
// job life cycle.
#include "store/store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include "store/backup.h"
#include "store/record_checksum.h"
#include "store/replay_run_codec.h"

namespace swarm::store {
namespace {

std::filesystem::path fresh_dir(const std::string& name) {
  const auto d = std::filesystem::path(::testing::TempDir()) /
                 ("swarmmap_store_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  return d;
}

// Runs `sql` on the database file directly, through a connection of its own (as another process
// or a damaged disk would change it).
void exec_on(const std::filesystem::path& dir, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "swarmmap.db").c_str(), &db), SQLITE_OK);
  sqlite3_busy_timeout(db, 5000);
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK)
      << sqlite3_errmsg(db);
  sqlite3_close(db);
}

// Opens the database file directly and runs `sql` after taking it back to schema version 4
// (without checksums, their columns and triggers, and without the specs' identities), as older
// swarmmapd versions wrote it.
void as_version_4_then(const std::filesystem::path& dir, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "swarmmap.db").c_str(), &db), SQLITE_OK);
  std::string unseal;
  sqlite3_stmt* q = nullptr;
  sqlite3_prepare_v2(db, "SELECT name FROM sqlite_master WHERE type = 'trigger'", -1, &q, nullptr);
  while (sqlite3_step(q) == SQLITE_ROW)
    unseal += std::string("DROP TRIGGER ") +
              reinterpret_cast<const char*>(sqlite3_column_text(q, 0)) + ";";
  sqlite3_finalize(q);
  for (const char* t :
       {"counters", "jobs", "generations", "generation_results", "replays", "replay_runs"})
    unseal += std::string("ALTER TABLE ") + t + " DROP COLUMN crc;";
  unseal +=
      "DROP TABLE checkpoint_chunks; DROP TABLE validations; DROP TABLE archive_changes;"
      "DROP TABLE generation_recordings; DROP TABLE replay_recordings;"
      "ALTER TABLE jobs DROP COLUMN checkpoint_crc; DROP INDEX jobs_by_spec_hash;"
      "ALTER TABLE jobs DROP COLUMN spec_hash; ALTER TABLE jobs DROP COLUMN spec_version;"
      "PRAGMA user_version=4;";
  ASSERT_EQ(sqlite3_exec(db, (unseal + sql).c_str(), nullptr, nullptr, nullptr), SQLITE_OK)
      << sqlite3_errmsg(db);
  sqlite3_close(db);
}

GenerationRecord generation(int g, double best) {
  GenerationRecord r;
  r.generation = g;
  r.best = best;
  r.mean = best / 2;
  r.worst = 0.0;
  r.std = 0.1;
  r.wall_s = 0.5;
  r.evals_per_s = 1000;
  r.best_index = g;
  r.best_genes = {static_cast<double>(g), 0.5};
  r.metrics_json = "{}";
  return r;
}

TEST(JobState, LegalTransitionsOnly) {
  using A = JobAction;
  using S = JobState;
  EXPECT_EQ(apply(A::kPause, S::kRunning), S::kPaused);
  EXPECT_EQ(apply(A::kPause, S::kQueued), S::kPaused);
  EXPECT_EQ(apply(A::kResume, S::kPaused), S::kQueued);
  EXPECT_EQ(apply(A::kCancel, S::kPaused), S::kCancelled);
  EXPECT_EQ(apply(A::kCancel, S::kRunning), S::kCancelled);
  EXPECT_EQ(apply(A::kCancel, S::kQueued), S::kCancelled);
  for (S terminal : {S::kSucceeded, S::kFailed, S::kCancelled})
    for (A a : {A::kPause, A::kResume, A::kCancel}) EXPECT_FALSE(apply(a, terminal));
  EXPECT_FALSE(apply(A::kResume, S::kRunning));
  EXPECT_FALSE(apply(A::kResume, S::kQueued));
  EXPECT_FALSE(apply(A::kPause, S::kPaused));
  for (S s : {S::kQueued, S::kRunning, S::kPaused, S::kSucceeded, S::kFailed, S::kCancelled})
    EXPECT_EQ(parse_state(state_name(s)), s);
  EXPECT_FALSE(parse_state("running"));
}

TEST(Store, JobsPersistAcrossReopenWithBitExactCheckpoint) {
  const auto dir = fresh_dir("persist");
  // awkward doubles: a checkpoint must restore every bit
  const std::vector<Genome> pop = {{0.1, 1.0 / 3.0, std::nextafter(1.0, 0.0)}, {0.0, 5e-324, 0.7}};
  {
    auto s = Store::open(dir);
    JobRecord a = s->create_job("a", "{\"spec\":1}", "", 10, "t0");
    JobRecord b = s->create_job("b", "{\"spec\":2}", "req-1", 5, "t1");
    EXPECT_EQ(a.id, "job-000001");
    EXPECT_EQ(b.id, "job-000002");
    EXPECT_LT(a.seq, b.seq);
    s->set_job_state(a.id, JobState::kRunning, "t2", "", "");
    s->commit_generation(a.id, generation(0, 0.25), pop);
    const std::string rec = std::string("MCAP\0bytes", 10);
    s->commit_generation(a.id, generation(1, 0.125), pop, "", "", nullptr, nullptr, &rec);
  }
  auto s = Store::open(dir);
  // a generation's recording survives the reopen byte for byte; one committed without has none
  EXPECT_EQ(s->generation_recording("job-000001", 1), std::string("MCAP\0bytes", 10));
  EXPECT_FALSE(s->generation_recording("job-000001", 0));
  auto a = s->job("job-000001");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->state, JobState::kRunning);
  EXPECT_EQ(a->started_at, "t2");
  EXPECT_EQ(a->generations_done, 2);
  EXPECT_TRUE(a->has_stats);
  EXPECT_EQ(a->best_fitness, 0.25);         // best of all generations
  EXPECT_EQ(a->last_mean_fitness, 0.0625);  // of the latest
  auto cp = s->checkpoint(a->id, 3);
  ASSERT_TRUE(cp);
  ASSERT_EQ(cp->size(), pop.size());
  for (size_t i = 0; i < pop.size(); ++i)
    for (size_t k = 0; k < pop[i].size(); ++k)
      EXPECT_EQ(std::memcmp(&(*cp)[i][k], &pop[i][k], sizeof(double)), 0);
  EXPECT_THROW(s->checkpoint(a->id, 4), StoreError);  // the spec says another length
  EXPECT_EQ(s->best_generation(a->id)->generation, 0);
  auto gens = s->generations(a->id, 1, 10).records;
  ASSERT_EQ(gens.size(), 1u);
  EXPECT_EQ(gens[0].best, 0.125);
  EXPECT_EQ(gens[0].best_genes, (Genome{1.0, 0.5}));
  EXPECT_EQ(s->job_by_request_id("req-1")->id, "job-000002");
  EXPECT_FALSE(s->job_by_request_id("req-2"));
  // a generation is committed once: a second commit of it fails and changes nothing
  EXPECT_THROW(s->commit_generation(a->id, generation(1, 0.9), pop), StoreError);
  EXPECT_EQ(s->job(a->id)->generations_done, 2);
  EXPECT_EQ(s->generation(a->id, 1)->best, 0.125);
}

// A checkpoint over 1 MiB is written a chunk of genomes at a time (checkpoint_chunks, schema 8)
// and reads back bit for bit; each chunk is sealed (a damaged one is DATA_LOSS, named by the
// scan), a smaller checkpoint goes back to one value, and an ended job drops its chunks.
TEST(Store, ALargeCheckpointIsWrittenInChunksAndReadBackExactly) {
  const auto dir = fresh_dir("chunked_checkpoint");
  std::vector<Genome> pop(300, Genome(500));
  for (size_t i = 0; i < pop.size(); ++i)
    for (size_t k = 0; k < pop[i].size(); ++k) pop[i][k] = std::sin(1.0 + i * 500.0 + k) / 3.0;
  auto chunks = [&](const std::string& id) {  // (read as another process would)
    sqlite3* db = nullptr;
    EXPECT_EQ(sqlite3_open((dir / "swarmmap.db").c_str(), &db), SQLITE_OK);
    sqlite3_stmt* q = nullptr;
    sqlite3_prepare_v2(
        db, ("SELECT count(*) FROM checkpoint_chunks WHERE job_id = '" + id + "'").c_str(), -1, &q,
        nullptr);
    sqlite3_step(q);
    const int n = sqlite3_column_int(q, 0);
    sqlite3_finalize(q);
    sqlite3_close(db);
    return n;
  };
  std::string id;
  {
    auto s = Store::open(dir);
    id = s->create_job("big", "{}", "", 9, "t0").id;
    s->commit_generation(id, generation(0, 1.0), pop);  // 300 x 500 x 8 = 1.2 MB
    EXPECT_EQ(chunks(id), 2);                           // 262 genomes a chunk
    EXPECT_TRUE(s->check().empty());
  }
  auto s = Store::open(dir);
  const auto back = s->checkpoint(id, 500);
  ASSERT_TRUE(back);
  ASSERT_EQ(back->size(), pop.size());
  for (size_t i = 0; i < pop.size(); ++i)
    ASSERT_EQ(std::memcmp((*back)[i].data(), pop[i].data(), 500 * sizeof(double)), 0) << i;
  EXPECT_THROW(s->checkpoint(id, 499), StoreError);
  ASSERT_NO_FATAL_FAILURE(exec_on(
      dir, "UPDATE checkpoint_chunks SET crc = crc + 1 WHERE job_id = '" + id + "' AND chunk = 1"));
  EXPECT_EQ(s->check(), (std::vector<std::string>{id + " checkpoint chunk 1"}));
  try {
    s->checkpoint(id, 500);
    ADD_FAILURE() << "a damaged chunk was read as data";
  } catch (const DataLoss& e) {
    EXPECT_EQ(e.record, id + " checkpoint");
  }
  // a small checkpoint is one value again; the chunks are gone
  s->commit_generation(id, generation(1, 1.0), {{0.25, 0.5}});
  EXPECT_EQ(chunks(id), 0);
  EXPECT_EQ(s->checkpoint(id, 2), (std::vector<Genome>{{0.25, 0.5}}));
  s->commit_generation(id, generation(2, 1.0), pop);
  EXPECT_EQ(chunks(id), 2);
  s->set_job_state(id, JobState::kSucceeded, "t0", "t1", "");
  EXPECT_EQ(chunks(id), 0);
}

TEST(Store, TheChampionIsTheBestEligibleValidationAcrossReopenAndADamagedOneIsNamed) {
  const auto dir = fresh_dir("validations");
  auto validation = [](int g, bool eligible, double score, int candidate) {
    ValidationRecord v{g, eligible, score, 0.9, candidate, Genome{0.125 * g, 0.5}, "[]"};
    return v;
  };
  std::string id;
  {
    auto s = Store::open(dir);
    id = s->create_job("validated", "{}", "", 9, "t0").id;
    EXPECT_FALSE(s->champion(id));
    const ValidationRecord v0 = validation(0, true, 0.30, 2), v2 = validation(2, false, 0.80, 0),
                           v3 = validation(3, true, 0.45, -1), v5 = validation(5, true, 0.45, 1);
    s->commit_generation(id, generation(0, 0.9), {{0.5, 0.5}}, "", "", &v0);
    s->commit_generation(id, generation(1, 0.9), {{0.5, 0.5}});
    s->commit_generation(id, generation(2, 0.9), {{0.5, 0.5}}, "", "", &v2);
    s->commit_generation(id, generation(3, 0.1), {{0.5, 0.5}}, "", "", &v3);
    s->commit_generation(id, generation(5, 0.1), {{0.5, 0.5}}, "", "", &v5);
    EXPECT_TRUE(s->check().empty());
  }
  auto s = Store::open(dir);
  // not generation 2 (the highest score, but below the connected floor), and 3 before 5
  auto c = s->champion(id);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->generation, 3);
  EXPECT_EQ(c->candidate, -1);
  EXPECT_EQ(c->genes, (Genome{0.375, 0.5}));
  const auto all = s->validations(id);
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[1].generation, 2);
  EXPECT_FALSE(all[1].eligible);
  EXPECT_TRUE(all[1].genes.empty());  // (a listing leaves the genes out)
  ASSERT_NO_FATAL_FAILURE(exec_on(
      dir, "UPDATE validations SET crc = crc + 1 WHERE job_id = '" + id + "' AND generation = 3"));
  EXPECT_EQ(s->check(), (std::vector<std::string>{id + " generation 3 validation"}));
  try {
    s->champion(id);
    ADD_FAILURE() << "a damaged validation was read as the champion";
  } catch (const DataLoss& e) {
    EXPECT_EQ(e.record, id + " generation 3 validation");
  }
  EXPECT_TRUE(s->delete_job(id));
  EXPECT_TRUE(s->check().empty());
}

TEST(Store, ArchiveChangesAreKeptInOrderSealedAndAVersion9DatabaseGainsTheirTable) {
  const auto dir = fresh_dir("archive_changes");
  std::string id;
  {
    auto s = Store::open(dir);
    id = s->create_job("qd", "{}", "", 9, "t0").id;
    const std::string c0 = "gen0-changes", c2 = std::string("gen2\0changes", 12);
    s->commit_generation(id, generation(0, 0.5), {{0.5, 0.5}}, "", "", nullptr, &c0);
    s->commit_generation(id, generation(1, 0.5), {{0.5, 0.5}});
    s->commit_generation(id, generation(2, 0.5), {{0.5, 0.5}}, "", "", nullptr, &c2);
    EXPECT_TRUE(s->check().empty());
  }
  {
    auto s = Store::open(dir);
    EXPECT_EQ(s->archive_changes(id, 5),
              (std::vector<std::string>{"gen0-changes", std::string("gen2\0changes", 12)}));
    EXPECT_EQ(s->archive_changes(id, 1), std::vector<std::string>{"gen0-changes"});
  }
  ASSERT_NO_FATAL_FAILURE(exec_on(dir, "UPDATE archive_changes SET crc = crc + 1 WHERE job_id = '" +
                                           id + "' AND generation = 2"));
  {
    auto s = Store::open(dir);
    EXPECT_EQ(s->check(), (std::vector<std::string>{id + " generation 2 archive"}));
    EXPECT_THROW(s->archive_changes(id, 5), DataLoss);
    EXPECT_EQ(s->archive_changes(id, 1).size(), 1u);  // (what comes before it is intact)
    EXPECT_TRUE(s->delete_job(id));
  }
  // a version 9 database (before MAP-Elites): it gains the table and keeps its jobs
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((dir / "swarmmap.db").c_str(), &db), SQLITE_OK);
    std::string sql;
    sqlite3_stmt* q = nullptr;
    sqlite3_prepare_v2(db,
                       "SELECT name FROM sqlite_master WHERE type = 'trigger' AND tbl_name IN "
                       "('archive_changes', 'generation_recordings', 'replay_recordings')",
                       -1, &q, nullptr);
    while (sqlite3_step(q) == SQLITE_ROW)
      sql += std::string("DROP TRIGGER ") +
             reinterpret_cast<const char*>(sqlite3_column_text(q, 0)) + ";";
    sqlite3_finalize(q);
    sqlite3_close(db);
    ASSERT_NO_FATAL_FAILURE(
        exec_on(dir, sql + "DROP TABLE archive_changes; DROP TABLE generation_recordings; "
                           "DROP TABLE replay_recordings; PRAGMA user_version=9;"));
  }
  auto s = Store::open(dir);
  const std::string kept = s->create_job("after", "{}", "", 3, "t1").id;
  const std::string c = "changes";
  s->commit_generation(kept, generation(0, 0.5), {{0.5, 0.5}}, "", "", nullptr, &c);
  EXPECT_EQ(s->archive_changes(kept, 0), std::vector<std::string>{"changes"});
  // (and, through version 10, the recordings' tables)
  const std::string rec = "recording";
  s->commit_generation(kept, generation(1, 0.5), {{0.5, 0.5}}, "", "", nullptr, nullptr, &rec);
  EXPECT_EQ(s->generation_recording(kept, 1), std::optional<std::string>("recording"));
  EXPECT_TRUE(s->check().empty());
}

TEST(Store, FinishedJobsDropTheirCheckpointAndDeletesShrinkTheFile) {
  const auto dir = fresh_dir("prune");
  const std::vector<Genome> pop(2000, Genome(100, 0.5));  // 1.6 MB of genes
  auto size_after_close = [&] {
    return std::filesystem::file_size(dir / "swarmmap.db");  // a clean close checkpoints
  };
  {
    auto s = Store::open(dir);
    const JobRecord a = s->create_job("a", "{}", "", 10, "t");
    s->set_job_state(a.id, JobState::kRunning, "t", "", "");
    s->commit_generation(a.id, generation(0, 0.5), pop);
  }
  const auto with_checkpoint = size_after_close();
  EXPECT_GT(with_checkpoint, 1'600'000u);
  {
    auto s = Store::open(dir);
    ASSERT_TRUE(s->checkpoint("job-000001", 100));
    s->set_job_state("job-000001", JobState::kSucceeded, "t", "t", "");
    EXPECT_FALSE(s->checkpoint("job-000001", 100));        // nothing to resume from
    EXPECT_EQ(s->generation("job-000001", 0)->best, 0.5);  // the history stays
  }
  const auto finished = size_after_close();
  EXPECT_LT(finished, with_checkpoint - 1'500'000) << finished;
  {
    auto s = Store::open(dir);
    s->create_job("b", "{}", "", 10, "t");
    s->set_job_state("job-000002", JobState::kRunning, "t", "", "");
    s->commit_generation("job-000002", generation(0, 0.5), pop);
  }
  const auto two = size_after_close();
  Store::open(dir)->delete_job("job-000002");
  EXPECT_LT(size_after_close(), two - 1'500'000);
}

TEST(Store, ListsPageInSubmissionOrderAndFilterByState) {
  auto s = Store::open(fresh_dir("list"));
  for (int i = 0; i < 5; ++i) s->create_job("j" + std::to_string(i), "{}", "", 1, "t");
  s->set_job_state("job-000002", JobState::kCancelled, "", "t", "");
  s->set_job_state("job-000004", JobState::kCancelled, "", "t", "");
  auto first = s->jobs(0, 2, std::nullopt);
  ASSERT_EQ(first.records.size(), 2u);
  EXPECT_EQ(first.records[1].id, "job-000002");
  EXPECT_TRUE(first.more);
  EXPECT_EQ(first.last_key, first.records.back().seq);
  auto next = s->jobs(first.last_key, 10, std::nullopt);
  ASSERT_EQ(next.records.size(), 3u);
  EXPECT_FALSE(next.more);
  EXPECT_EQ(next.records[0].id, "job-000003");
  auto cancelled = s->jobs(0, 10, JobState::kCancelled).records;
  ASSERT_EQ(cancelled.size(), 2u);
  EXPECT_EQ(cancelled[1].id, "job-000004");
  EXPECT_EQ(s->count_jobs(JobState::kQueued), 3);
  EXPECT_EQ(s->count_jobs(std::nullopt), 5);
}

TEST(Store, DeleteRemovesGenerationsAndIdsAreNeverReused) {
  auto s = Store::open(fresh_dir("delete"));
  JobRecord a = s->create_job("a", "{}", "", 3, "t");
  s->commit_generation(a.id, generation(0, 0.5), {{0.5}});
  EXPECT_TRUE(s->delete_job(a.id));
  EXPECT_FALSE(s->delete_job(a.id));
  EXPECT_FALSE(s->job(a.id));
  EXPECT_TRUE(s->generations(a.id, 0, 10).records.empty());
  EXPECT_EQ(s->create_job("b", "{}", "", 3, "t").id, "job-000002");
}

TEST(Store, ReplaysKeepTheirRequestAndResult) {
  auto s = Store::open(fresh_dir("replay"));
  ReplayRecord r = s->create_replay("{\"seeds\":[1]}", "t0");
  EXPECT_EQ(r.id, "replay-000001");
  EXPECT_EQ(s->replays_in_state(JobState::kQueued).size(), 1u);
  s->start_replay(r.id, "t1");
  EXPECT_EQ(s->replays_in_state(JobState::kRunning).size(), 1u);
  s->finish_replay(r.id, JobState::kSucceeded, "{\"mean\":{}}",
                   {{"map0", std::string("traj\0bytes", 10), "rec0"}, {"map1", "", ""}}, "", "t2");
  auto back = s->replay(r.id);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->state, JobState::kSucceeded);
  EXPECT_EQ(back->request_json, "{\"seeds\":[1]}");
  EXPECT_EQ(back->result_json, "{\"mean\":{}}");
  EXPECT_EQ(back->ended_at, "t2");
  // the runs' parts, one at a time, as bytes
  EXPECT_EQ(s->replay_run(r.id, 0)->map, "map0");
  EXPECT_EQ(s->replay_run(r.id, 0)->trajectory, std::string("traj\0bytes", 10));
  EXPECT_EQ(s->replay_run(r.id, 1)->trajectory, "");
  EXPECT_FALSE(s->replay_run(r.id, 2));
  // the recordings apart: run 0's, none for run 1 (nothing was given)
  EXPECT_EQ(s->replay_run(r.id, 0)->recording, "") << "replay_run() does not read the recording";
  EXPECT_EQ(s->replay_recording(r.id, 0), std::optional<std::string>("rec0"));
  EXPECT_FALSE(s->replay_recording(r.id, 1));
  // a second finish (the replay ran again after a restart) replaces them
  s->finish_replay(r.id, JobState::kSucceeded, "{}", {{"again", "", "rec again"}}, "", "t3");
  EXPECT_EQ(s->replay_run(r.id, 0)->map, "again");
  EXPECT_EQ(s->replay_recording(r.id, 0), std::optional<std::string>("rec again"));
  EXPECT_FALSE(s->replay_run(r.id, 1));
  EXPECT_TRUE(s->delete_replay(r.id));
  EXPECT_FALSE(s->replay_run(r.id, 0));  // deleted with it
  EXPECT_FALSE(s->replay_recording(r.id, 0));
}

TEST(Store, Version2ReplayResultsAreSplitIntoSummariesAndRuns) {
  const auto dir = fresh_dir("replay_v2");
  std::string id;
  {
    auto s = Store::open(dir);
    id = s->create_replay("{}", "t0").id;
  }
  // a version 2 database: the result holds each run's map and trajectory inline
  const std::string result = R"({"mean": {"coverage": 0.5}, "runs": [
      {"seed": 1, "coverage": 0.5, "map": {"convention": "ros", "frame": "map",
       "resolution_m": 0.5, "origin_m": [-1.0, 2.0], "width": 2, "height": 2,
       "cells": [-1, 0, 100, 42]},
       "trajectory": {"robots": 1, "steps": 1, "poses": [[[0.1, 0.2, 0.3]]]}}]})";
  as_version_4_then(dir,
                    "DROP TABLE replay_runs; PRAGMA user_version=2; UPDATE replays SET "
                    "state = 'SUCCEEDED', result = '" +
                        result + "';");
  auto s = Store::open(dir);
  const nlohmann::json summary = nlohmann::json::parse(s->replay(id)->result_json);
  EXPECT_EQ(summary["mean"]["coverage"], 0.5);
  EXPECT_EQ(summary["runs"][0]["seed"], 1);
  EXPECT_FALSE(summary["runs"][0].contains("map"));
  EXPECT_FALSE(summary["runs"][0].contains("trajectory"));
  const auto run = s->replay_run(id, 0);
  ASSERT_TRUE(run);
  const auto map = decode_ros_map(run->map);
  ASSERT_TRUE(map);
  EXPECT_EQ(map->width, 2);
  EXPECT_EQ(map->resolution_m, 0.5);
  EXPECT_EQ(map->origin_x_m, -1.0);
  EXPECT_EQ(map->origin_y_m, 2.0);
  EXPECT_EQ(map->cells, (std::vector<int8_t>{-1, 0, 100, 42}));
  EXPECT_EQ(nlohmann::json::parse(*inflate_text(run->trajectory))["poses"][0][0][2], 0.3);
}

TEST(Store, AVersion3DatabaseGainsTheOptimizerStateAndKeepsItsJobs) {
  const auto dir = fresh_dir("optimizer_v3");
  std::string id;
  {
    auto s = Store::open(dir);
    id = s->create_job("j", "{}", "", 3, "t0").id;
    s->commit_generation(id, GenerationRecord{}, {{0.25, 0.5}}, "", std::string("\x01\x00z", 3));
    EXPECT_EQ(s->optimizer_state(id), std::string("\x01\x00z", 3));  // bytes, zeros and all
  }
  as_version_4_then(dir, "ALTER TABLE jobs DROP COLUMN optimizer_state; PRAGMA user_version=3;");
  auto s = Store::open(dir);
  ASSERT_TRUE(s->job(id));
  EXPECT_EQ(s->optimizer_state(id), "");  // none yet: the GA's
  EXPECT_EQ(s->checkpoint(id, 2), (std::vector<Genome>{{0.25, 0.5}}));
  GenerationRecord g1;
  g1.generation = 1;
  s->commit_generation(id, g1, {{0.5, 0.5}}, "", "state");
  EXPECT_EQ(s->optimizer_state(id), "state");
}

std::string open_error(const std::filesystem::path& dir) {
  try {
    Store::open(dir);
  } catch (const StoreError& e) {
    return e.what();
  }
  return "";
}

TEST(Store, RefusesAFileThatIsNotADatabase) {
  const auto dir = fresh_dir("garbage");
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "swarmmap.db") << "these are someone's notes, not a database\n";
  const std::string err = open_error(dir);
  EXPECT_NE(err.find("not a swarmmap database"), std::string::npos) << err;
  // and leaves it alone
  std::ifstream in(dir / "swarmmap.db");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "these are someone's notes, not a database");
}

TEST(Store, RefusesAnEmptyFileUnlessToldToStartAfresh) {
  const auto dir = fresh_dir("zero");
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "swarmmap.db");  // truncated to nothing: SQLite would take it as new
  const std::string err = open_error(dir);
  EXPECT_NE(err.find("is empty (0 bytes)"), std::string::npos) << err;
  EXPECT_NE(err.find("--init"), std::string::npos) << err;
  EXPECT_EQ(std::filesystem::file_size(dir / "swarmmap.db"), 0u);  // left alone
  auto s = Store::open(dir, true);
  EXPECT_EQ(s->create_job("a", "{}", "", 1, "t").id, "job-000001");
}

TEST(Store, RefusesADatabaseThatLostItsLogAfterACrash) {
  const auto dir = fresh_dir("walless");
  {
    auto s = Store::open(dir);
    s->create_job("kept", "{}", "", 1, "t");
  }
  // a clean close checkpoints the log and says so: it opens again
  EXPECT_FALSE(std::filesystem::exists(dir / "OPEN"));
  EXPECT_EQ(Store::open(dir)->count_jobs(std::nullopt), 1);
  // a crash leaves the marker and the log; the log then removed (the latest commits with it)
  std::ofstream(dir / "OPEN");
  ASSERT_FALSE(std::filesystem::exists(dir / "swarmmap.db-wal"));
  const std::string err = open_error(dir);
  EXPECT_NE(err.find("write-ahead log"), std::string::npos) << err;
  EXPECT_NE(err.find("--init"), std::string::npos) << err;
  EXPECT_EQ(Store::open(dir, true)->count_jobs(std::nullopt), 1);  // as the file is
  // after a crash that kept its log, it opens (the daemon's kill -9 test goes through this)
  std::ofstream(dir / "OPEN");
  std::ofstream(dir / "swarmmap.db-wal");
  EXPECT_EQ(Store::open(dir)->count_jobs(std::nullopt), 1);
}

TEST(Store, RefusesAnotherProgramsDatabase) {
  const auto dir = fresh_dir("foreign");
  std::filesystem::create_directories(dir);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "swarmmap.db").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE photos(id INTEGER); INSERT INTO photos VALUES (1);",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  const std::string err = open_error(dir);
  EXPECT_NE(err.find("another program"), std::string::npos) << err;
  ASSERT_EQ(sqlite3_open((dir / "swarmmap.db").c_str(), &db), SQLITE_OK);
  sqlite3_stmt* q = nullptr;
  sqlite3_prepare_v2(db, "SELECT count(*) FROM photos", -1, &q, nullptr);
  ASSERT_EQ(sqlite3_step(q), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(q, 0), 1);  // untouched
  sqlite3_finalize(q);
  sqlite3_close(db);
}

TEST(Store, GenerationsKeepTheirRecordAndVersion1DatabasesAreMigrated) {
  const auto dir = fresh_dir("records");
  std::string id;
  {
    auto s = Store::open(dir);
    id = s->create_job("a", "{}", "", 3, "t").id;
    const std::vector<Genome> pop(2, Genome(4, 0.5));
    s->commit_generation(id, generation(0, 1.0), pop, std::string("rec\0ord", 7));
    s->commit_generation(id, generation(1, 1.0), pop);               // none
    EXPECT_EQ(*s->trial_record(id, 0), std::string("rec\0ord", 7));  // bytes, not text
    EXPECT_FALSE(s->trial_record(id, 1));
    EXPECT_FALSE(s->trial_record(id, 2));
  }
  // make it a version 1 database: no generation_results (nor replay_runs) table
  as_version_4_then(dir,
                    "DROP TABLE generation_results; DROP TABLE replay_runs; "
                    "PRAGMA user_version=1;");
  auto s = Store::open(dir);
  EXPECT_FALSE(s->trial_record(id, 0));  // what version 1 had: no record
  EXPECT_EQ(s->generations(id, 0, 10).records.size(), 2u);
  s->commit_generation(id, generation(2, 1.0), std::vector<Genome>(2, Genome(4, 0.5)), "new");
  EXPECT_EQ(*s->trial_record(id, 2), "new");
  EXPECT_TRUE(s->delete_job(id));
  EXPECT_FALSE(s->trial_record(id, 2));
}

TEST(Store, RefusesACorruptDatabase) {
  const auto dir = fresh_dir("corrupt");
  {
    auto s = Store::open(dir);
    for (int i = 0; i < 200; ++i)
      s->create_job("job", std::string(2000, 'x'), "", 1, "t");  // several pages
  }
  // overwrite the middle of the file (past the header page) with junk
  std::fstream f(dir / "swarmmap.db", std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(8192);
  const std::string junk(16384, '\x5a');
  f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  f.close();
  std::filesystem::remove(dir / "swarmmap.db-wal");
  const std::string err = open_error(dir);
  EXPECT_FALSE(err.empty());
  EXPECT_TRUE(err.find("corrupt") != std::string::npos ||
              err.find("malformed") != std::string::npos)
      << err;
}

TEST(Store, OneServerPerDirectory) {
  const auto dir = fresh_dir("lock");
  auto first = Store::open(dir);
  const std::string err = open_error(dir);
  EXPECT_NE(err.find("in use by another swarmmapd"), std::string::npos) << err;
  first.reset();
  EXPECT_NO_THROW(Store::open(dir));
}

}  // namespace
}  // namespace swarm::store

namespace swarm::store {
namespace {

TEST(RecordChecksum, IsCrc64Xz) {
  EXPECT_EQ(crc64("123456789", 9), 0x995dc9bbdf1939faULL);  // the catalogue's check value
  EXPECT_EQ(crc64("", 0), 0u);
  // continuing over a split equals one pass
  EXPECT_EQ(crc64("56789", 5, crc64("1234", 4)), crc64("123456789", 9));
  EXPECT_EQ(printable(std::string("job-1\xff\n\\", 8)), "job-1\\xff\\x0a\\x5c");
}

// Flips one byte of the first occurrence of `marker` in the closed database file, as a disk or
// a careless copy would: SQLite's own checks still pass.
void flip_byte_of(const std::filesystem::path& dir, const std::string& marker) {
  const auto path = dir / "swarmmap.db";
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const size_t at = bytes.find(marker);
  ASSERT_NE(at, std::string::npos) << marker;
  ASSERT_EQ(bytes.find(marker, at + 1), std::string::npos) << "the marker is not unique";
  f.seekp(static_cast<std::streamoff>(at + 3));
  f.put(static_cast<char>(bytes[at + 3] ^ 0x20));
}

TEST(Store, ADamagedRecordIsNeverReadAsData) {
  const auto dir = fresh_dir("damaged");
  std::string id, ok_id;
  {
    auto s = Store::open(dir);
    id = s->create_job("a", "{\"spec\":\"SPEC-MARKER-1\"}", "", 3, "t0").id;
    ok_id = s->create_job("b", "{}", "", 3, "t0").id;
    GenerationRecord g = generation(0, 1.0);
    // (16 bytes of genes that spell the marker)
    g.best_genes.assign(2, 0.0);
    std::memcpy(g.best_genes.data(), "GENOME-MARKER-1", 16);
    const std::string rec = "GENREC-MARKER-1";
    s->commit_generation(id, g, {{0.5}}, "TRIAL-MARKER-1", "", nullptr, nullptr, &rec);
    s->commit_generation(id, generation(1, 0.5), {{0.25}});
    const std::string replay = s->create_replay("{\"r\":\"REPLAY-MARKER-1\"}", "t0").id;
    s->finish_replay(replay, JobState::kSucceeded, "{}", {{"MAP-MARKER-1", "", "RUNREC-MARKER-1"}},
                     "", "t1");
    EXPECT_TRUE(s->check().empty());
  }
  for (const char* m : {"SPEC-MARKER-1", "GENOME-MARKER-1", "TRIAL-MARKER-1", "REPLAY-MARKER-1",
                        "MAP-MARKER-1", "GENREC-MARKER-1", "RUNREC-MARKER-1"})
    flip_byte_of(dir, m);
  {
    // a backup of it passes integrity_check and names the damaged records it copied
    const auto copy = dir.parent_path() / (dir.filename().string() + "_backup.db");
    std::filesystem::remove(copy);
    const BackupResult b = backup_database(dir, copy);
    EXPECT_EQ(b.damaged.size(), 7u);
    EXPECT_EQ(b.jobs, 2);
    std::filesystem::remove(copy);
  }
  auto s = Store::open(dir);  // quick_check passes: the file's structure is intact
  auto expect_loss = [](auto read, const std::string& record) {
    try {
      read();
      ADD_FAILURE() << record << " was read as data";
    } catch (const DataLoss& e) {
      EXPECT_EQ(e.record, record);
      EXPECT_NE(std::string(e.what()).find("--backup"), std::string::npos);
    }
  };
  expect_loss([&] { s->job(id); }, id);
  expect_loss([&] { s->generation(id, 0); }, id + " generation 0");
  expect_loss([&] { s->best_generation(id); }, id + " generation 0");
  expect_loss([&] { s->trial_record(id, 0); }, id + " generation 0 recorded trial");
  expect_loss([&] { s->replay("replay-000001"); }, "replay-000001");
  expect_loss([&] { s->replay_run("replay-000001", 0); }, "replay-000001 run 0");
  expect_loss([&] { s->generation_recording(id, 0); }, id + " generation 0 recording");
  expect_loss([&] { s->replay_recording("replay-000001", 0); }, "replay-000001 run 0 recording");
  // what is intact still reads
  EXPECT_TRUE(s->generation(id, 1));
  EXPECT_EQ(s->checkpoint(id, 1), (std::vector<Genome>{{0.25}}));
  EXPECT_TRUE(s->job(ok_id));
  // a list leaves the damaged job out and notes it
  const auto jobs = s->jobs(0, 10, std::nullopt);
  ASSERT_EQ(jobs.records.size(), 1u);
  EXPECT_EQ(jobs.records[0].id, ok_id);
  EXPECT_EQ(jobs.damaged, (std::vector<std::string>{id}));
  // a page of generations skips the damaged one and names it
  const auto gens = s->generations(id, 0, 10);
  ASSERT_EQ(gens.records.size(), 1u);
  EXPECT_EQ(gens.records[0].generation, 1);
  EXPECT_EQ(gens.damaged, (std::vector<std::string>{id + " generation 0"}));
  EXPECT_EQ(s->damaged_runs("replay-000001"), (std::vector<std::string>{"replay-000001 run 0"}));
  EXPECT_EQ(s->check(), (std::vector<std::string>{
                            id, id + " generation 0", id + " generation 0 recorded trial",
                            "replay-000001", "replay-000001 run 0", id + " generation 0 recording",
                            "replay-000001 run 0 recording"}));
  EXPECT_EQ(s->damaged_records().size(), 7u);
}

// A damaged record never ends a list: paging in either order goes on past it and names it on
// the page that met it (a page of 1 stopped at job-000002 before, job-000003 never reached).
TEST(Store, PagesGoOnPastADamagedRecordAndNameIt) {
  const auto dir = fresh_dir("damaged_paging");
  {
    auto s = Store::open(dir);
    s->create_job("a", "{}", "", 3, "t0");
    const std::string id = s->create_job("b", "{\"spec\":\"PAGE-MARKER-2\"}", "", 3, "t0").id;
    s->create_job("c", "{}", "", 3, "t0");
    for (int g = 0; g < 3; ++g) {
      GenerationRecord r = generation(g, 1.0 + g);
      if (g == 1) {
        r.best_genes.assign(2, 0.0);
        std::memcpy(r.best_genes.data(), "GENOME-MARKER-2", 16);
      }
      s->commit_generation(id, r, {{0.5}});
    }
  }
  flip_byte_of(dir, "PAGE-MARKER-2");
  flip_byte_of(dir, "GENOME-MARKER-2");
  auto s = Store::open(dir);
  for (bool newest : {false, true}) {
    SCOPED_TRACE(newest ? "newest first" : "oldest first");
    const auto first = s->jobs(0, 1, std::nullopt, newest);
    ASSERT_EQ(first.records.size(), 1u);
    EXPECT_EQ(first.records[0].id, newest ? "job-000003" : "job-000001");
    EXPECT_TRUE(first.damaged.empty());
    ASSERT_TRUE(first.more);
    const auto second = s->jobs(first.last_key, 1, std::nullopt, newest);
    ASSERT_EQ(second.records.size(), 1u);
    EXPECT_EQ(second.records[0].id, newest ? "job-000001" : "job-000003");
    EXPECT_EQ(second.damaged, (std::vector<std::string>{"job-000002"}));
    EXPECT_FALSE(second.more);
  }
  // a page of the intact generation 0 does not fail on the damaged generation 1 after it
  const auto g0 = s->generations("job-000002", 0, 1);
  ASSERT_EQ(g0.records.size(), 1u);
  EXPECT_TRUE(g0.damaged.empty());
  EXPECT_TRUE(g0.more);
  const auto g1 = s->generations("job-000002", static_cast<int>(g0.last_key) + 1, 1);
  ASSERT_EQ(g1.records.size(), 1u);
  EXPECT_EQ(g1.records[0].generation, 2);
  EXPECT_EQ(g1.damaged, (std::vector<std::string>{"job-000002 generation 1"}));
  EXPECT_FALSE(g1.more);
}

TEST(Store, AVersion4DatabaseIsSealedAsItStands) {
  const auto dir = fresh_dir("seal_v4");
  std::string id;
  {
    auto s = Store::open(dir);
    id = s->create_job("j", "{}", "", 3, "t0").id;
    s->commit_generation(id, generation(0, 1.0), {{0.5}}, "rec");
  }
  as_version_4_then(dir, "");
  auto s = Store::open(dir);
  EXPECT_TRUE(s->check().empty());
  EXPECT_EQ(s->generation(id, 0)->best_genes, (Genome{0.0, 0.5}));
  EXPECT_EQ(*s->trial_record(id, 0), "rec");
  // and later writes are sealed too
  s->set_job_state(id, JobState::kSucceeded, "t1", "t2", "");
  EXPECT_EQ(s->job(id)->state, JobState::kSucceeded);
  EXPECT_EQ(s->create_job("k", "{}", "", 3, "t3").id, "job-000002");
  EXPECT_TRUE(s->check().empty());
}

}  // namespace
}  // namespace swarm::store

namespace swarm::store {
namespace {

std::string open_failure(const std::filesystem::path& dir, bool init = false) {
  try {
    Store::open(dir, init);
  } catch (const StoreError& e) {
    return e.what();
  }
  return "";
}

// A crash image of a running server's directory: the files as they are while it has them open.
void copy_as_crashed(const std::filesystem::path& from, const std::filesystem::path& to) {
  std::filesystem::create_directories(to);
  for (const char* f : {"swarmmap.db", "swarmmap.db-wal", "LEDGER", "OPEN"})
    if (std::filesystem::exists(from / f))
      std::filesystem::copy_file(from / f, to / f,
                                 std::filesystem::copy_options::overwrite_existing);
}

TEST(Store, AWriteAheadLogCutShortAfterACrashIsARollbackAndRefused) {
  const auto dir = fresh_dir("rollback_live"), crashed = fresh_dir("rollback_crashed");
  {
    auto s = Store::open(dir);
    const std::string a = s->create_job("a", "{}", "", 9, "t0").id;
    s->commit_generation(a, generation(0, 1.0), {{0.5}});
    const std::string b = s->create_job("b", "{}", "", 9, "t1").id;
    for (int g = 0; g < 6; ++g) s->commit_generation(b, generation(g, 1.0), {{0.5}});
    copy_as_crashed(dir, crashed);  // every commit is still in the log
  }
  // the log loses its last part: SQLite reads the database as it stood before it
  const auto wal = crashed / "swarmmap.db-wal";
  ASSERT_GT(std::filesystem::file_size(wal), 40000u);
  std::filesystem::resize_file(wal, std::filesystem::file_size(wal) / 3);
  const std::string err = open_failure(crashed);
  EXPECT_NE(err.find("is older than what this server acknowledged"), std::string::npos) << err;
  EXPECT_NE(err.find("9 commits were acknowledged"), std::string::npos) << err;
  EXPECT_NE(err.find("--backup"), std::string::npos) << err;
  EXPECT_NE(err.find("--init"), std::string::npos) << err;
  // the operator says go on: the ids handed out are never handed out again
  auto s = Store::open(crashed, true);
  EXPECT_FALSE(s->open_notes().empty());
  EXPECT_EQ(s->create_job("c", "{}", "", 9, "t2").id, "job-000003");
}

TEST(Store, AnOldCopyPutInPlaceNamesTheJobsItLacks) {
  const auto dir = fresh_dir("rollback_copy"), old = fresh_dir("rollback_old");
  {
    auto s = Store::open(dir);
    s->create_job("a", "{}", "", 9, "t0");
  }
  std::filesystem::create_directories(old);
  std::filesystem::copy_file(dir / "swarmmap.db", old / "swarmmap.db");
  {
    auto s = Store::open(dir);
    s->create_job("b", "{}", "", 9, "t1");
    s->create_job("c", "{}", "", 9, "t1");
  }
  std::filesystem::copy_file(old / "swarmmap.db", dir / "swarmmap.db",
                             std::filesystem::copy_options::overwrite_existing);
  const std::string err = open_failure(dir);
  EXPECT_NE(err.find("jobs job-000002 to job-000003 are missing"), std::string::npos) << err;
  auto s = Store::open(dir, true);
  EXPECT_EQ(s->jobs(0, 10, std::nullopt).records.size(), 1u);
  EXPECT_EQ(s->create_job("d", "{}", "", 9, "t2").id, "job-000004");
}

// An emptied or damaged LEDGER beside a database with commits is refused like a missing
// database (an emptied one plus a cut log started without a word and gave an id out again);
// no LEDGER at all is a backup put in a fresh directory, and opens.
TEST(Store, AnEmptyOrDamagedLedgerIsRefusedUnlessInit) {
  const auto dir = fresh_dir("ledger_emptied");
  {
    auto s = Store::open(dir);
    s->create_job("a", "{}", "", 9, "t0");
    s->create_job("b", "{}", "", 9, "t0");
  }
  std::filesystem::resize_file(dir / "LEDGER", 0);
  std::string err = open_failure(dir);
  EXPECT_NE(err.find("LEDGER) is empty"), std::string::npos) << err;
  EXPECT_NE(err.find("jobs up to job-000002"), std::string::npos) << err;
  EXPECT_NE(err.find("--backup"), std::string::npos) << err;
  EXPECT_NE(err.find("--init"), std::string::npos) << err;
  {
    auto s = Store::open(dir, true);
    ASSERT_EQ(s->open_notes().size(), 1u);
    EXPECT_NE(s->open_notes()[0].find("is empty"), std::string::npos);
    EXPECT_EQ(s->create_job("c", "{}", "", 9, "t1").id, "job-000003");
  }
  {
    // one flipped byte of its 40
    std::fstream f(dir / "LEDGER", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(12);
    f.put('\x5a');
  }
  err = open_failure(dir);
  EXPECT_NE(err.find("LEDGER) is damaged"), std::string::npos) << err;
  std::filesystem::remove(dir / "LEDGER");
  EXPECT_EQ(Store::open(dir)->create_job("d", "{}", "", 9, "t1").id, "job-000004");
}

// A flipped byte inside the jobs' id index (not in any row) passes quick_check; the job stays
// in the list while a GET of it finds nothing. Opening runs integrity_check, rebuilds the
// indexes from the tables and says so.
TEST(Store, ADamagedIndexIsFoundAtOpenAndRebuilt) {
  const auto dir = fresh_dir("damaged_index");
  {
    auto s = Store::open(dir);
    for (const char* n : {"a", "b", "c"}) s->create_job(n, "{}", "", 9, "t0");
  }
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((dir / "swarmmap.db").c_str(), &db), SQLITE_OK);
    int64_t root = 0, page = 0;
    auto one = [&](const char* sql, int64_t& out) {
      sqlite3_stmt* st = nullptr;
      ASSERT_EQ(sqlite3_prepare_v2(db, sql, -1, &st, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
      ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
      out = sqlite3_column_int64(st, 0);
      sqlite3_finalize(st);
    };
    one("SELECT rootpage FROM sqlite_master WHERE name = 'sqlite_autoindex_jobs_1'", root);
    one("PRAGMA page_size", page);
    sqlite3_close(db);
    ASSERT_GT(root, 0);
    std::fstream f(dir / "swarmmap.db", std::ios::in | std::ios::out | std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const std::string index_page = bytes.substr((root - 1) * page, page);
    const size_t at = index_page.find("job-000001");
    ASSERT_NE(at, std::string::npos);
    f.seekp(static_cast<std::streamoff>((root - 1) * page + at + 9));
    f.put('0');  // the index now says job-000000
  }
  auto s = Store::open(dir);
  EXPECT_TRUE(s->rebuilt_indexes());
  ASSERT_EQ(s->open_notes().size(), 1u);
  EXPECT_NE(s->open_notes()[0].find("REINDEX"), std::string::npos) << s->open_notes()[0];
  ASSERT_TRUE(s->job("job-000001"));
  EXPECT_EQ(s->job("job-000001")->name, "a");
  EXPECT_TRUE(s->check().empty());
  s.reset();
  EXPECT_FALSE(Store::open(dir)->rebuilt_indexes());  // repaired for good
}

TEST(Store, ADeletedDatabaseIsRefusedAndATruncatedOneCalledDamaged) {
  const auto dir = fresh_dir("deleted");
  {
    auto s = Store::open(dir);
    s->create_job("a", "{}", "", 9, "t0");
    s->create_job("b", "{}", "", 9, "t0");
  }
  std::filesystem::remove(dir / "swarmmap.db");
  std::string err = open_failure(dir);
  EXPECT_NE(err.find("is missing, but this directory's ledger says"), std::string::npos) << err;
  EXPECT_NE(err.find("jobs job-000001 to job-000002 are missing"), std::string::npos) << err;
  {
    auto s = Store::open(dir, true);  // an empty database, ids going on
    EXPECT_EQ(s->create_job("c", "{}", "", 9, "t1").id, "job-000003");
    for (int k = 0; k < 50; ++k) s->create_job("filler", std::string(2000, 'x'), "", 9, "t1");
  }
  std::filesystem::resize_file(dir / "swarmmap.db", 2048);  // its header and one page left
  err = open_failure(dir);
  EXPECT_NE(err.find("is a damaged swarmmap database"), std::string::npos) << err;
  EXPECT_NE(err.find("--backup"), std::string::npos) << err;
}

}  // namespace
}  // namespace swarm::store

namespace swarm::store {
namespace {

// The sliced loop equals the bitwise definition for every length and alignment.
TEST(RecordChecksum, SlicedEqualsBitwise) {
  auto bitwise = [](const std::string& s) {
    uint64_t c = ~0ULL;
    for (unsigned char b : s) {
      c ^= b;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ 0xC96C5795D7870F42ULL : c >> 1;
    }
    return ~c;
  };
  std::string text;
  for (int i = 0; i < 100; ++i) text += static_cast<char>(i * 37 + 11);
  for (size_t from = 0; from < 9; ++from)
    for (size_t n = 0; from + n <= text.size(); n += 7)
      EXPECT_EQ(crc64(text.data() + from, n), bitwise(text.substr(from, n))) << from << " " << n;
}

}  // namespace
}  // namespace swarm::store
