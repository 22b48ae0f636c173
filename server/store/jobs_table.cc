// The jobs and generations tables: a job's record, its state, its committed generations and
// its checkpoint.
#include "store/store.h"

#include <sqlite3.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>

#include "store/store_internal.h"
#include "swarm/base.h"

namespace swarm::store {

namespace {

const std::string kJobColumns =
    "id, seq, name, COALESCE(request_id, ''), state, spec, total_generations, created_at, "
    "started_at, ended_at, error, generations_done, best_fitness, last_mean_fitness, "
    "evals_per_s, run_wall_s, " +
    intact(seal("jobs")) + ", spec_hash, spec_version";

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
  j.spec_hash = s.text(17);
  j.spec_version = s.i32(18);
  return j;
}

const std::string kGenerationColumns =
    "generation, best, mean, worst, std, wall_s, evals_per_s, best_index, failed_genomes, "
    "best_genome, metrics, job_id, " +
    intact(seal("generations"));

// Genes as stored, in a generation's row and in the checkpoint: IEEE doubles, little-endian,
// bit-exact (so that a resumed job continues exactly).
static_assert(sizeof(double) == 8, "IEEE doubles");
void append_genes(std::string& out, const Genome& genes) {
  const size_t at = out.size();
  out.resize(at + genes.size() * 8);
  if (!genes.empty()) std::memcpy(&out[at], genes.data(), genes.size() * 8);
}
Genome genes_at(const void* p, size_t count) {
  Genome g(count);
  if (count > 0) std::memcpy(g.data(), p, count * 8);
  return g;
}

// generations.best_genome: since schema 6 the best genome's genes (a BLOB); before, the whole
// genome file with its job (TEXT), whose genes are read from it as they are (the file was
// written by the job manager itself).
std::string encode_genes(const Genome& genes) {
  std::string out;
  append_genes(out, genes);
  return out;
}

Genome best_genes(const Stmt& s, int c) {
  if (s.is_blob(c)) {
    size_t n = 0;
    const void* p = s.blob(c, n);
    if (n % 8 != 0) throw StoreError("a generation's genes are " + std::to_string(n) + " bytes");
    return genes_at(p, n / 8);
  }
  const nlohmann::json file = nlohmann::json::parse(s.text(c), nullptr, false);
  if (!file.is_object() || !file.contains("genes") || !file["genes"].is_array())
    throw StoreError("a generation's genome file (schema 5) has no genes");
  Genome g;
  for (const auto& v : file["genes"]) g.push_back(v.get<double>());
  return g;
}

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
  g.best_genes = best_genes(s, 9);
  g.metrics_json = s.text(10);
  return g;
}

// The checkpoint: genome count and length (uint32 each, little-endian), then each genome's genes.
// Up to kCheckpointChunkBytes of genes it is one value in jobs.population; a larger one keeps
// only the 8-byte header there and its genes in checkpoint_chunks, about that many bytes a row,
// so that a commit builds one chunk at a time, never the whole population (schema 8).
constexpr size_t kCheckpointChunkBytes = 1 << 20;

std::string population_header(uint32_t n, uint32_t len) {
  std::string out(8, '\0');
  std::memcpy(&out[0], &n, 4);
  std::memcpy(&out[4], &len, 4);
  return out;
}

// Genomes per chunk row for genomes of `len` genes (one at least).
size_t genomes_per_chunk(uint32_t len) {
  return std::max<size_t>(1, kCheckpointChunkBytes / (std::max<uint32_t>(len, 1) * 8));
}

// The genes of genomes [from, to) of `pop`, as stored.
std::string encode_genomes(const std::vector<Genome>& pop, size_t from, size_t to, uint32_t len) {
  std::string out;
  out.reserve((to - from) * len * 8);
  for (size_t i = from; i < to; ++i) {
    if (pop[i].size() != len) throw StoreError("checkpoint: genomes of different lengths");
    append_genes(out, pop[i]);
  }
  return out;
}

}  // namespace

std::string spec_text_hash(std::string_view spec_json) {
  return fnv1a_hex(spec_json);
}

int spec_schema_version(std::string_view spec_json) {
  const nlohmann::json j = nlohmann::json::parse(spec_json, nullptr, false);
  if (!j.is_object() || !j.contains("schema_version") || !j["schema_version"].is_number_integer())
    return 0;
  const int64_t v = j["schema_version"].get<int64_t>();
  return v > 0 && v < (1 << 30) ? static_cast<int>(v) : 0;
}

void Store::fill_spec_identities() {
  std::vector<std::pair<std::string, std::string>> rows;  // (id, spec)
  {
    Stmt q(db_, "SELECT id, spec FROM jobs");
    while (q.step()) rows.emplace_back(q.text(0), q.text(1));
  }
  for (const auto& [id, spec] : rows)
    Stmt(db_, "UPDATE jobs SET spec_hash = ?, spec_version = ? WHERE id = ?")
        .bind(1, spec_text_hash(spec))
        .bind(2, spec_schema_version(spec))
        .bind(3, id)
        .run();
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
    j.spec_hash = spec_text_hash(spec_json);
    j.spec_version = spec_schema_version(spec_json);
    j.total_generations = total_generations;
    j.created_at = now;
    Stmt ins(db_,
             "INSERT INTO jobs(id, seq, name, request_id, state, spec, total_generations, "
             "created_at, spec_hash, spec_version) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    ins.bind(1, j.id).bind(2, j.seq).bind(3, name);
    if (request_id.empty())
      ins.bind_null(4);
    else
      ins.bind(4, request_id);
    ins.bind(5, std::string(state_name(JobState::kQueued)))
        .bind(6, spec_json)
        .bind(7, total_generations)
        .bind(8, now)
        .bind(9, j.spec_hash)
        .bind(10, j.spec_version);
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

Page<JobRecord> Store::jobs(int64_t after_seq, int limit, std::optional<JobState> state,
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
    if (is_terminal(state)) {
      Stmt(db_, "DELETE FROM checkpoint_chunks WHERE job_id = ?").bind(1, id).run();
      vacuum_after_ = true;
    }
  });
}

bool Store::delete_job(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  return tracked_write([&] {
    Stmt(db_, "DELETE FROM generations WHERE job_id = ?").bind(1, id).run();
    Stmt(db_, "DELETE FROM checkpoint_chunks WHERE job_id = ?").bind(1, id).run();
    Stmt(db_, "DELETE FROM generation_results WHERE job_id = ?").bind(1, id).run();
    Stmt(db_, "DELETE FROM generation_recordings WHERE job_id = ?").bind(1, id).run();
    Stmt(db_, "DELETE FROM validations WHERE job_id = ?").bind(1, id).run();
    Stmt(db_, "DELETE FROM archive_changes WHERE job_id = ?").bind(1, id).run();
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
                              const std::string& trial_record, const std::string& optimizer_state,
                              const ValidationRecord* validation,
                              const std::string* archive_changes, const std::string* recording) {
  const uint32_t n = static_cast<uint32_t>(next_population.size());
  const uint32_t len = n ? static_cast<uint32_t>(next_population[0].size()) : 0;
  const bool chunked = static_cast<size_t>(n) * len * 8 > kCheckpointChunkBytes;
  // whole: header and genes; chunked: the header alone (the chunks are written below)
  const std::string blob = population_header(n, len) +
                           (chunked ? std::string() : encode_genomes(next_population, 0, n, len));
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
        .bind_blob(11, encode_genes(g.best_genes))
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
        // (the checkpoint is the largest value a commit writes: bound without a copy)
        .bind_blob_unowned(2, blob.data(), blob.size())
        .bind_blob(3, optimizer_state.data(), optimizer_state.size())
        .bind(4, g.best)
        .bind(5, g.best)
        .bind(6, g.mean)
        .bind(7, g.evals_per_s)
        .bind(8, g.wall_s)
        .bind(9, job_id);
    up.run();
    if (sqlite3_changes(db_) != 1) throw StoreError("commit_generation: no job " + job_id);
    Stmt(db_, "DELETE FROM checkpoint_chunks WHERE job_id = ?").bind(1, job_id).run();
    if (chunked) {
      const size_t per = genomes_per_chunk(len);
      for (size_t from = 0, k = 0; from < n; from += per, ++k) {
        const std::string genes =
            encode_genomes(next_population, from, std::min<size_t>(n, from + per), len);
        Stmt(db_,
             "INSERT INTO checkpoint_chunks(job_id, chunk, genes, crc) "
             "VALUES (?1, ?2, ?3, swarm_crc(?1, ?2, ?3))")
            .bind(1, job_id)
            .bind(2, static_cast<int64_t>(k))
            .bind_blob_unowned(3, genes.data(), genes.size())
            .run();
      }
    }
    if (validation) {
      const std::string genes = encode_genes(validation->genes);
      Stmt(db_,
           "INSERT INTO validations(job_id, generation, eligible, score, connected, candidate, "
           "genes, candidates, crc) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, "
           "swarm_crc(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8))")
          .bind(1, job_id)
          .bind(2, g.generation)
          .bind(3, validation->eligible ? 1 : 0)
          .bind(4, validation->score)
          .bind(5, validation->connected)
          .bind(6, validation->candidate)
          .bind_blob(7, genes.data(), genes.size())
          .bind(8, validation->candidates_json)
          .run();
    }
    if (archive_changes)
      Stmt(db_,
           "INSERT INTO archive_changes(job_id, generation, changes, crc) "
           "VALUES (?1, ?2, ?3, swarm_crc(?1, ?2, ?3))")
          .bind(1, job_id)
          .bind(2, g.generation)
          .bind_blob(3, archive_changes->data(), archive_changes->size())
          .run();
    if (!trial_record.empty())
      Stmt(db_,
           "INSERT INTO generation_results(job_id, generation, trial_record, crc) "
           "VALUES (?1, ?2, ?3, swarm_crc(?1, ?2, ?3))")
          .bind(1, job_id)
          .bind(2, g.generation)
          .bind_blob(3, trial_record.data(), trial_record.size())
          .run();
    if (recording && !recording->empty())
      Stmt(db_,
           "INSERT INTO generation_recordings(job_id, generation, mcap, crc) "
           "VALUES (?1, ?2, ?3, swarm_crc(?1, ?2, ?3))")
          .bind(1, job_id)
          .bind(2, g.generation)
          .bind_blob(3, recording->data(), recording->size())
          .run();
  });
}

std::optional<std::string> Store::generation_recording(const std::string& job_id, int generation) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(db_, ("SELECT mcap, " + intact(seal("generation_recordings")) +
               " FROM generation_recordings WHERE job_id = ? AND generation = ?")
                  .c_str());
  q.bind(1, job_id).bind(2, generation);
  if (!q.step()) return std::nullopt;
  if (!q.i64(1)) damaged(job_id + " generation " + std::to_string(generation) + " recording");
  return q.blob(0);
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
  if (static_cast<int>(len) != genome_length)
    throw StoreError("checkpoint of " + job_id + " does not match its spec");
  std::vector<Genome> pop;
  pop.reserve(count);
  if (n == 8 + static_cast<size_t>(count) * len * 8) {
    for (uint32_t i = 0; i < count; ++i)
      pop.push_back(genes_at(p + 8 + static_cast<size_t>(i) * len * 8, len));
    return pop;
  }
  if (n != 8) throw StoreError("checkpoint of " + job_id + " does not match its spec");
  // in chunks (schema 8): each row sealed on its own, the rows in order, every genome there
  Stmt c(db_, ("SELECT chunk, genes, " + intact(seal("checkpoint_chunks")) +
               " FROM checkpoint_chunks WHERE job_id = ? ORDER BY chunk")
                  .c_str());
  c.bind(1, job_id);
  for (int64_t k = 0; c.step(); ++k) {
    if (!c.i64(2)) damaged(job_id + " checkpoint");
    size_t bytes = 0;
    const auto* g = static_cast<const unsigned char*>(c.blob(1, bytes));
    if (c.i64(0) != k || len == 0 || bytes % (static_cast<size_t>(len) * 8) != 0)
      throw StoreError("checkpoint of " + job_id + " has a chunk missing or cut");
    for (size_t at = 0; at < bytes; at += static_cast<size_t>(len) * 8)
      pop.push_back(genes_at(g + at, len));
  }
  if (pop.size() != count)
    throw StoreError("checkpoint of " + job_id + " holds " + std::to_string(pop.size()) +
                     " genomes of " + std::to_string(count));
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

Page<GenerationRecord> Store::generations(const std::string& job_id, int from, int limit) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(db_, (std::string("SELECT ") + kGenerationColumns +
               " FROM generations WHERE job_id = ? AND generation >= ? ORDER BY generation")
                  .c_str());
  q.bind(1, job_id).bind(2, from);
  return read_page<GenerationRecord>(q, limit, 0, from - 1, read_generation);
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

namespace {
const std::string kValidationColumns =
    "generation, eligible, score, connected, candidate, "
    "candidates, job_id, " +
    intact(seal("validations"));
ValidationRecord read_validation(const Stmt& s) {
  if (!s.i64(7)) damaged(s.text(6) + " generation " + std::to_string(s.i64(0)) + " validation");
  ValidationRecord v;
  v.generation = s.i32(0);
  v.eligible = s.i64(1) != 0;
  v.score = s.real(2);
  v.connected = s.real(3);
  v.candidate = s.i32(4);
  v.candidates_json = s.text(5);
  return v;
}
}  // namespace

std::optional<ValidationRecord> Store::champion(const std::string& job_id) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(db_, ("SELECT " + kValidationColumns +
               ", genes FROM validations WHERE job_id = ? "
               "ORDER BY eligible DESC, score DESC, generation LIMIT 1")
                  .c_str());
  q.bind(1, job_id);
  if (!q.step()) return std::nullopt;
  ValidationRecord v = read_validation(q);
  size_t n = 0;
  const void* p = q.blob(8, n);
  if (n % 8 != 0) damaged(job_id + " generation " + std::to_string(v.generation) + " validation");
  v.genes = genes_at(p, n / 8);
  return v;
}

std::vector<std::string> Store::archive_changes(const std::string& job_id, int up_to) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(db_, ("SELECT generation, changes, job_id, " + intact(seal("archive_changes")) +
               " FROM archive_changes WHERE job_id = ? AND generation <= ? ORDER BY generation")
                  .c_str());
  q.bind(1, job_id).bind(2, up_to);
  std::vector<std::string> out;
  while (q.step()) {
    if (!q.i64(3)) damaged(job_id + " generation " + std::to_string(q.i64(0)) + " archive");
    size_t n = 0;
    const void* p = q.blob(1, n);
    out.emplace_back(static_cast<const char*>(p), n);
  }
  return out;
}

std::vector<ValidationRecord> Store::validations(const std::string& job_id) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt q(db_,
         ("SELECT " + kValidationColumns + " FROM validations WHERE job_id = ? ORDER BY generation")
             .c_str());
  q.bind(1, job_id);
  std::vector<ValidationRecord> out;
  while (q.step()) out.push_back(read_validation(q));
  return out;
}

}  // namespace swarm::store
