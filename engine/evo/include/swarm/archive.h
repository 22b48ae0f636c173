// The MAP-Elites archive and the optimizer that fills it.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "swarm/base.h"
#include "swarm/evaluation.h"
#include "swarm/optimizer.h"

namespace swarm {

// ---------------------------------------------------------------------------------------------
// A MAP-Elites archive (Mouret and Clune 2015): a grid over 1 to 3 behaviour descriptors that
// keeps the best genome found in each cell. A genome's descriptors and quality are the means
// over its trials (and, once re-evaluated, over all its evaluations: see the MAP-Elites section);
// the quality is the job's fitness.

// What a behaviour is described by, each a mean over a genome's trials.
enum class Descriptor {
  kConnectedFraction,  // share of steps the swarm's R&B graph was connected, [0, 1]
  kCoverage,           // share of the free floor mapped, [0, 1]
  kLcnMean,            // mean largest connected network's mapped area, m^2
  kOverlapRate,        // share of re-visits among the cells the robots swept, [0, 1]
  kDispersion,         // mean distance of a robot to the swarm's centroid, m
  kPathLength,         // mean distance a robot drove, m: how much the swarm moves at all
};
const char* descriptor_name(Descriptor d);
bool parse_descriptor(const std::string& name, Descriptor& d);
std::string descriptor_names_text();  // "connected_fraction, coverage, ..." for messages
// the range a descriptor's bins span unless a job gives one
std::pair<double, double> natural_range(Descriptor d);
double descriptor_of(const TrialResult& t, Descriptor d);

enum class Emitter {
  kGaussian,  // a random elite plus N(0, sigma) per gene
  kIsoLine,   // Vassiliades and Mouret 2018: x + sigma N(0, I) + line_sigma N(0, 1) (y - x)
};
const char* emitter_name(Emitter e);
bool parse_emitter(const std::string& name, Emitter& e);

struct ArchiveSpec {
  std::vector<Descriptor> descriptors;            // 1 to 3
  std::vector<int> bins;                          // per descriptor
  std::vector<std::pair<double, double>> ranges;  // per descriptor (empty: natural_range)
  Emitter emitter = Emitter::kIsoLine;
  double sigma = 0.01;      // gaussian: per gene; iso_line: the isotropic part
  double line_sigma = 0.2;  // iso_line: along the line between two elites
  bool reevaluate = true;  // a challenged incumbent is evaluated again first (see MAP-Elites below)
  int resample = 0;        // elites evaluated again per batch, the least evaluated first
  std::pair<double, double> range(size_t k) const {
    return k < ranges.size() ? ranges[k] : natural_range(descriptors[k]);
  }
};

constexpr int kMaxDescriptors = 3;
constexpr int kMaxBinsPerDescriptor = 100;
constexpr int kMaxCells = 10000;
constexpr int kMaxResample = 1000;  // (and at most half the batch: evaluation.cc)
// what validate() accepts (the job file's schema and docs state the same ranges)
constexpr Range kBinsRange = closed(1, kMaxBinsPerDescriptor);
constexpr Range kArchiveSigmaRange = closed(1e-6, 1);
constexpr Range kLineSigmaRange = closed(0, 2);
constexpr Range kResampleRange = closed(0, kMaxResample);

Problems validate(const ArchiveSpec& s);

struct Elite {
  Genome genes;
  double quality = 0.0;             // mean over its evaluations
  std::vector<double> descriptors;  // means, per descriptor
  int generation = 0;               // the generation it was found in
  int index = 0;                    // and its index in that generation's batch
  int evaluations = 1;              // how often it was evaluated
  int trials = 0;                   // over how many trials in all
};

// A genome's evaluation as the archive takes it: the job's fitness and the trials' means.
Elite elite_of(const ArchiveSpec& s, const Genome& genes, const GenomeResult& r, int generation,
               int index);

// A cell as a generation left it (what a store keeps per generation, and replays).
struct ArchiveChange {
  int cell = 0;
  bool filled = true;  // false: the cell was emptied (its elite moved on re-evaluation)
  Elite elite;         // the cell's elite now (when filled)
};

// One elite as bytes appended to `out`, and read back (false on bytes that end too soon).
void write_elite(std::string& out, const Elite& e);
bool read_elite(const std::string& in, size_t& at, Elite& e);
// A generation's changes as bytes, and back (false on damaged bytes, or on a cell outside an
// archive of `cell_count` cells: another spec's changes).
std::string encode_changes(const std::vector<ArchiveChange>& changes);
bool decode_changes(const std::string& bytes, int cell_count, std::vector<ArchiveChange>& out);

class Archive {
 public:
  explicit Archive(ArchiveSpec spec);
  const ArchiveSpec& spec() const { return spec_; }
  int cell_count() const { return cells_total_; }
  // the cell of a point (each descriptor clamped into its range; the top edge in the last bin)
  int cell_of(const std::vector<double>& descriptors) const;
  std::vector<int> bins_of(int cell) const;  // per descriptor, 0-based
  const std::map<int, Elite>& cells() const { return cells_; }
  const Elite* at(int cell) const;

  // Puts `e` in its cell when the cell is empty or `e` is better (a higher quality; ties keep
  // the incumbent). True when it took the cell.
  bool offer(const Elite& e);
  void put(int cell, Elite e) {  // (replaces whatever was there)
    SWARM_ASSERT(cell >= 0 && cell < cells_total_, "a cell outside the archive");
    cells_[cell] = std::move(e);
  }
  void remove(int cell) { cells_.erase(cell); }
  // a generation's changes, in order (an archive rebuilt from them is the optimiser's)
  void apply(const std::vector<ArchiveChange>& changes);

  double qd_score() const;  // the sum of the elites' qualities (qualities are >= 0)
  double filled_share() const {
    return cells_total_ ? static_cast<double>(cells_.size()) / cells_total_ : 0.0;
  }

  // The elites as bytes appended to `out` (with the spec's shape, checked on reading), and read
  // back from `in` at `at` (moved past them); false when they do not fit this spec.
  void write(std::string& out) const;
  bool read(const std::string& in, size_t& at);

 private:
  ArchiveSpec spec_;
  int cells_total_ = 1;
  std::map<int, Elite> cells_;  // filled cells by index
};

// ---------------------------------------------------------------------------------------------
// MAP-Elites (evolution.algorithm "map_elites") as an Optimizer: each batch of the job's
// population is bred from the archive's elites by the job's emitter (Gaussian mutation, or
// iso+line, Vassiliades and Mouret 2018), evaluated as any generation is (the same trial seeds
// from identities), and offered to the archive.
//
// Noise-aware elites (evolution.archive.reevaluate, on by default): a genome's first
// evaluation is a few lucky or unlucky trials, and plain MAP-Elites keeps whatever was lucky.
// We take the rule of Justesen et al. 2019 ("MAP-Elites for noisy domains by adaptive
// sampling"): when a new genome beats a cell's incumbent, the incumbent is evaluated again
// first, on fresh trial seeds (a slot of the next batch: its seeds come from that generation
// and slot), and its quality and descriptors become the means over all its evaluations. The
// challenger takes the cell only if it still beats that better estimate; an incumbent whose
// descriptors' mean moves it to another cell moves there (competing as any genome). At most
// half of a batch re-evaluates; challengers beyond wait for the next batch.
//
// The whole state (the archive, the pending challengers, which slots re-evaluate) is in
// state(); every draw comes from a generator seeded by (job seed, generation), so a run is the
// same whatever the threads, the ranks or a resume.

// What MAP-Elites is told of a genome: {fitness, descriptors..., trials}; empty for a genome
// with a failed trial (it is not offered).
Objectives map_elites_objectives(const ArchiveSpec& spec, const GenomeResult& r);

std::unique_ptr<Optimizer> make_map_elites(const ArchiveSpec& spec, int batch, uint64_t seed,
                                           int genome_length);

}  // namespace swarm
