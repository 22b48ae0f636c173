#include "swarm/archive.h"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>

#include "state_bytes.h"
#include "swarm/base.h"
#include "swarm/rng.h"

namespace swarm {

Objectives map_elites_objectives(const ArchiveSpec& spec, const GenomeResult& r) {
  if (r.failed_trials > 0 || r.trials.empty()) return {};
  const Elite e = elite_of(spec, {}, r, 0, 0);
  Objectives o{e.quality};
  o.insert(o.end(), e.descriptors.begin(), e.descriptors.end());
  o.push_back(static_cast<double>(e.trials));
  return o;
}

namespace {

class MapElites final : public Optimizer {
 public:
  MapElites(const ArchiveSpec& spec, int batch, uint64_t seed, int genome_length)
      : archive_(spec), batch_(batch), seed_(seed), genome_length_(genome_length) {}

  std::vector<Genome> next(const std::vector<Genome>& evaluated,
                           const std::vector<Objectives>& objectives, int generation) override {
    SWARM_ASSERT(evaluated.size() == objectives.size(), "one objectives list per genome");
    changed_.clear();
    const size_t dims = archive_.spec().descriptors.size();
    for (size_t i = 0; i < evaluated.size(); ++i) {
      const Objectives& o = objectives[i];
      if (o.size() != dims + 2) continue;  // (a failed genome)
      Elite e;
      e.genes = evaluated[i];
      e.quality = o[0];
      e.descriptors.assign(o.begin() + 1, o.begin() + 1 + static_cast<long>(dims));
      e.trials = static_cast<int>(o[dims + 1]);
      e.generation = generation;
      e.index = static_cast<int>(i);
      if (i < slots_.size() && slots_[i] >= 0)
        reevaluated(slots_[i], e);
      else
        offered(e);
    }
    return breed(generation);
  }

  std::string state() const override {
    std::string out;
    archive_.write(out);
    put_bytes<uint32_t>(out, static_cast<uint32_t>(pending_.size()));
    for (const auto& [cell, e] : pending_) {
      put_bytes<int32_t>(out, cell);
      write_elite(out, e);
    }
    put_bytes<uint32_t>(out, static_cast<uint32_t>(slots_.size()));
    for (int s : slots_) put_bytes<int32_t>(out, s);
    return out;
  }

  void restore(const std::string& state) override {
    if (state.empty()) return;  // generation 0
    size_t at = 0;
    uint32_t n = 0;
    bool ok = archive_.read(state, at) && get_bytes(state, at, n);
    pending_.clear();
    for (uint32_t k = 0; ok && k < n; ++k) {
      int32_t cell = 0;
      Elite e;
      ok = get_bytes(state, at, cell) && read_elite(state, at, e);
      pending_[cell] = std::move(e);
    }
    ok = ok && get_bytes(state, at, n) && n <= static_cast<uint32_t>(batch_);
    slots_.assign(ok ? n : 0, -1);
    for (int& s : slots_) ok = ok && get_bytes(state, at, s);
    // (as the pagmo optimisers: a state that does not read is an error of the job, not a crash)
    if (!ok || at != state.size())
      throw std::runtime_error("optimizer state: not a map_elites state of this archive");
  }

  const Archive* archive() const override { return &archive_; }
  std::vector<int> changed_cells() const override {
    std::vector<int> out(changed_.begin(), changed_.end());
    return out;
  }

 private:
  // a new genome: it fills an empty cell; in a filled one it challenges the incumbent
  void offered(const Elite& e) {
    const int cell = archive_.cell_of(e.descriptors);
    const Elite* incumbent = archive_.at(cell);
    if (!incumbent) {
      archive_.put(cell, e);
      changed_.insert(cell);
    } else if (e.quality > incumbent->quality) {
      if (!archive_.spec().reevaluate) {
        archive_.put(cell, e);
        changed_.insert(cell);
        return;
      }
      // the incumbent is evaluated again before it is judged; the best challenger waits
      auto it = pending_.find(cell);
      if (it == pending_.end() || e.quality > it->second.quality) pending_[cell] = e;
    }
  }

  // the incumbent of `cell` evaluated again: its means, where they put it, then its challenger
  void reevaluated(int cell, const Elite& again) {
    const Elite* incumbent = archive_.at(cell);
    if (incumbent && incumbent->genes == again.genes) {
      Elite e = *incumbent;
      const double n = e.evaluations;
      e.quality = (e.quality * n + again.quality) / (n + 1.0);
      for (size_t k = 0; k < e.descriptors.size(); ++k)
        e.descriptors[k] = (e.descriptors[k] * n + again.descriptors[k]) / (n + 1.0);
      ++e.evaluations;
      e.trials += again.trials;
      changed_.insert(cell);
      const int moved_to = archive_.cell_of(e.descriptors);
      if (moved_to == cell) {
        archive_.put(cell, std::move(e));
      } else {
        archive_.remove(cell);
        if (archive_.offer(e)) changed_.insert(moved_to);
      }
    }
    auto it = pending_.find(cell);
    if (it == pending_.end()) return;
    const Elite challenger = std::move(it->second);
    pending_.erase(it);
    const Elite* now = archive_.at(cell);
    if (!now || challenger.quality > now->quality) {
      archive_.put(cell, challenger);
      changed_.insert(cell);
    }
  }

  std::vector<Genome> breed(int generation) {
    std::vector<Genome> batch;
    slots_.clear();
    // first the incumbents challenged (by cell, at most half the batch)
    for (const auto& [cell, challenger] : pending_) {
      if (static_cast<int>(batch.size()) >= batch_ / 2) break;
      const Elite* incumbent = archive_.at(cell);
      if (!incumbent) continue;  // (emptied: the challenger takes it when re-offered below)
      batch.push_back(incumbent->genes);
      slots_.push_back(cell);
    }
    // challengers whose cell was emptied meanwhile take it now
    for (auto it = pending_.begin(); it != pending_.end();)
      if (!archive_.at(it->first)) {
        archive_.put(it->first, it->second);
        changed_.insert(it->first);
        it = pending_.erase(it);
      } else {
        ++it;
      }
    // then `resample` elites, the least evaluated first (ties: the higher quality, then the
    // lower cell), so that every elite's figures become means over several evaluations
    std::vector<std::pair<int, const Elite*>> due;
    for (const auto& [cell, e] : archive_.cells())
      if (std::find(slots_.begin(), slots_.end(), cell) == slots_.end()) due.emplace_back(cell, &e);
    std::sort(due.begin(), due.end(), [](const auto& x, const auto& y) {
      if (x.second->evaluations != y.second->evaluations)
        return x.second->evaluations < y.second->evaluations;
      if (x.second->quality != y.second->quality) return x.second->quality > y.second->quality;
      return x.first < y.first;
    });
    for (size_t k = 0; k < due.size() && k < static_cast<size_t>(archive_.spec().resample) &&
                       static_cast<int>(batch.size()) < batch_;
         ++k) {
      batch.push_back(due[k].second->genes);
      slots_.push_back(due[k].first);
    }
    std::vector<const Elite*> elites;
    for (const auto& [cell, e] : archive_.cells()) elites.push_back(&e);
    Rng rng(derive_seed(seed_, {stream_id(Stream::kMapElites), static_cast<uint64_t>(generation)}));
    const ArchiveSpec& s = archive_.spec();
    while (static_cast<int>(batch.size()) < batch_) {
      Genome child(static_cast<size_t>(genome_length_));
      if (elites.empty()) {
        for (double& g : child) g = rng.uniform01();
      } else {
        const Genome& x = elites[rng.below(elites.size())]->genes;
        if (s.emitter == Emitter::kGaussian) {
          for (size_t k = 0; k < child.size(); ++k) child[k] = x[k] + s.sigma * rng.normal();
        } else {
          const Genome& y = elites[rng.below(elites.size())]->genes;
          const double along = s.line_sigma * rng.normal();
          for (size_t k = 0; k < child.size(); ++k)
            child[k] = x[k] + s.sigma * rng.normal() + along * (y[k] - x[k]);
        }
        for (double& g : child) g = std::clamp(g, 0.0, 1.0);
      }
      batch.push_back(std::move(child));
      slots_.push_back(-1);
    }
    return batch;
  }

  Archive archive_;
  int batch_;
  uint64_t seed_;
  int genome_length_;
  std::map<int, Elite> pending_;  // per challenged cell, its best challenger
  std::vector<int> slots_;        // per slot of the batch bred last: the cell it re-evaluates
  std::set<int> changed_;
};

}  // namespace

std::unique_ptr<Optimizer> make_map_elites(const ArchiveSpec& spec, int batch, uint64_t seed,
                                           int genome_length) {
  return std::make_unique<MapElites>(spec, batch, seed, genome_length);
}

}  // namespace swarm
