#include "mpi/wire.h"

#include "codec/bytes.h"
#include "codec/trial_result_bytes.h"

namespace swarm::mpi {

namespace {

using codec::ByteReader;
using codec::ByteWriter;

constexpr uint32_t kMagic = 0x324d5753;  // "SWM2": a message of this format

// the store's fields of a trial's result, then those it does not keep (the dispersion: a
// MAP-Elites descriptor)
void put_trial(ByteWriter& w, const TrialResult& t) {
  codec::put_trial_result(w, t);
  codec::put_field_metrics(w, t);
  w.put<int32_t>(t.arena);
  w.put<double>(t.dispersion_m);
}

bool get_trial(ByteReader& r, TrialResult& t) {
  if (!codec::get_trial_result(r, t) || !codec::get_field_metrics(r, t)) return false;
  t.arena = r.get<int32_t>();
  t.dispersion_m = r.get<double>();
  return r.ok();
}

ByteWriter start() {
  ByteWriter w;
  w.put<uint32_t>(kMagic);
  return w;
}

bool started(ByteReader& r) {
  return r.get<uint32_t>() == kMagic && r.ok();
}

// A count read from the message, refused beyond `max`.
bool get_count(ByteReader& r, uint32_t max, uint32_t& n) {
  n = r.get<uint32_t>();
  return r.ok() && n <= max;
}

}  // namespace

std::string encode(const Hello& m) {
  ByteWriter w = start();
  w.put<int32_t>(m.threads);
  w.put_bytes(m.host);
  return std::move(w.bytes());
}

std::optional<Hello> decode_hello(const std::string& bytes) {
  ByteReader r(bytes);
  if (!started(r)) return std::nullopt;
  Hello m;
  m.threads = r.get<int32_t>();
  if (!r.ok() || m.threads < 1) return std::nullopt;
  m.host = r.rest();
  return m;
}

std::string encode(const SpecMessage& m) {
  ByteWriter w = start();
  w.put<uint64_t>(m.spec_id);
  w.put<uint64_t>(m.forget_id);
  w.put_bytes(m.spec_json);
  return std::move(w.bytes());
}

std::optional<SpecMessage> decode_spec(const std::string& bytes) {
  ByteReader r(bytes);
  if (!started(r)) return std::nullopt;
  SpecMessage m;
  m.spec_id = r.get<uint64_t>();
  m.forget_id = r.get<uint64_t>();
  if (!r.ok()) return std::nullopt;
  m.spec_json = r.rest();
  return m;
}

std::string encode(const BatchMessage& m) {
  ByteWriter w = start();
  w.put<uint64_t>(m.batch_id);
  w.put<uint64_t>(m.spec_id);
  w.put<int32_t>(m.generation);
  w.put<uint32_t>(static_cast<uint32_t>(m.genomes.size()));
  for (size_t k = 0; k < m.genomes.size(); ++k) {
    w.put<int32_t>(m.indices[k]);
    w.put<uint32_t>(static_cast<uint32_t>(m.genomes[k].size()));
    w.put_array(m.genomes[k].data(), m.genomes[k].size());
  }
  return std::move(w.bytes());
}

std::optional<BatchMessage> decode_batch(const std::string& bytes) {
  ByteReader r(bytes);
  if (!started(r)) return std::nullopt;
  BatchMessage m;
  m.batch_id = r.get<uint64_t>();
  m.spec_id = r.get<uint64_t>();
  m.generation = r.get<int32_t>();
  uint32_t n = 0;
  if (!get_count(r, kMaxPopulation, n) || m.generation < 0) return std::nullopt;
  m.indices.resize(n);
  m.genomes.resize(n);
  for (uint32_t k = 0; k < n; ++k) {
    m.indices[k] = r.get<int32_t>();
    uint32_t genes = 0;
    // (a genome's size is bounded by the bytes that are there)
    if (!get_count(r, static_cast<uint32_t>(r.remaining() / sizeof(double)), genes) ||
        m.indices[k] < 0 || m.indices[k] >= kMaxPopulation)
      return std::nullopt;
    m.genomes[k].resize(genes);
    if (!r.get_array(m.genomes[k].data(), genes)) return std::nullopt;
  }
  if (!r.ok() || !r.at_end()) return std::nullopt;
  return m;
}

std::string encode(const ResultsMessage& m) {
  ByteWriter w = start();
  w.put<uint64_t>(m.batch_id);
  w.put<uint32_t>(static_cast<uint32_t>(m.results.size()));
  for (size_t k = 0; k < m.results.size(); ++k) {
    const GenomeResult& g = m.results[k];
    w.put<int32_t>(m.indices[k]);
    w.put<double>(m.eval_s[k]);
    w.put<double>(g.fitness);
    w.put<int32_t>(g.failed_trials);
    w.put<uint32_t>(static_cast<uint32_t>(g.trials.size()));
    for (const TrialResult& t : g.trials) put_trial(w, t);
  }
  return std::move(w.bytes());
}

std::optional<ResultsMessage> decode_results(const std::string& bytes) {
  ByteReader r(bytes);
  if (!started(r)) return std::nullopt;
  ResultsMessage m;
  m.batch_id = r.get<uint64_t>();
  uint32_t n = 0;
  if (!get_count(r, kMaxPopulation, n)) return std::nullopt;
  m.indices.resize(n);
  m.results.resize(n);
  m.eval_s.resize(n);
  for (uint32_t k = 0; k < n; ++k) {
    GenomeResult& g = m.results[k];
    m.indices[k] = r.get<int32_t>();
    m.eval_s[k] = r.get<double>();
    g.fitness = r.get<double>();
    g.failed_trials = r.get<int32_t>();
    uint32_t trials = 0;
    if (!get_count(r, kMaxTrials, trials) || m.indices[k] < 0 || m.indices[k] >= kMaxPopulation)
      return std::nullopt;
    g.trials.resize(trials);
    for (TrialResult& t : g.trials)
      if (!get_trial(r, t)) return std::nullopt;
  }
  if (!r.ok() || !r.at_end()) return std::nullopt;
  return m;
}

}  // namespace swarm::mpi
