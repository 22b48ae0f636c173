// The replays table and a replay's runs.
#include "store/store.h"

#include <sqlite3.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "store/replay_run_codec.h"
#include "store/store_internal.h"

namespace swarm::store {

namespace {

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

}  // namespace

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

Page<ReplayRecord> Store::replays(int64_t after_seq, int limit, std::optional<JobState> state,
                                  bool newest_first) {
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
    Stmt(db_, "DELETE FROM replay_recordings WHERE replay_id = ?").bind(1, id).run();
    for (size_t k = 0; k < runs.size(); ++k) {
      Stmt(db_,
           "INSERT INTO replay_runs(replay_id, run, map, trajectory, crc) "
           "VALUES (?1, ?2, ?3, ?4, swarm_crc(?1, ?2, ?3, ?4))")
          .bind(1, id)
          .bind(2, static_cast<int64_t>(k))
          .bind_blob(3, runs[k].map)
          .bind_blob(4, runs[k].trajectory)
          .run();
      if (!runs[k].recording.empty())
        Stmt(db_,
             "INSERT INTO replay_recordings(replay_id, run, mcap, crc) "
             "VALUES (?1, ?2, ?3, swarm_crc(?1, ?2, ?3))")
            .bind(1, id)
            .bind(2, static_cast<int64_t>(k))
            .bind_blob(3, runs[k].recording)
            .run();
    }
  });
}

std::optional<std::string> Store::replay_recording(const std::string& id, int run) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(db_, ("SELECT mcap, " + intact(seal("replay_recordings")) +
               " FROM replay_recordings WHERE replay_id = ? AND run = ?")
                  .c_str());
  q.bind(1, id).bind(2, static_cast<int64_t>(run));
  if (!q.step()) return std::nullopt;
  if (!q.i64(1)) damaged(id + " run " + std::to_string(run) + " recording");
  return q.blob(0);
}

std::optional<ReplayRunBlobs> Store::replay_run(const std::string& id, int run) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(db_, ("SELECT map, trajectory, " + intact(seal("replay_runs")) +
               " FROM replay_runs WHERE replay_id = ? AND run = ?")
                  .c_str());
  q.bind(1, id).bind(2, static_cast<int64_t>(run));
  if (!q.step()) return std::nullopt;
  if (!q.i64(2)) damaged(id + " run " + std::to_string(run));
  return ReplayRunBlobs{q.blob(0), q.blob(1), {}};
}

std::vector<std::string> Store::damaged_runs(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(db_, ("SELECT run FROM replay_runs WHERE replay_id = ? AND NOT " +
               intact(seal("replay_runs")) + " ORDER BY run")
                  .c_str());
  q.bind(1, id);
  std::vector<std::string> out;
  while (q.step()) out.push_back(printable(id + " run " + std::to_string(q.i64(0))));
  for (const std::string& r : out) note_damaged(r);
  return out;
}

}  // namespace swarm::store
