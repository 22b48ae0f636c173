#include "swarm/archive.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "state_bytes.h"
#include "swarm/base.h"

namespace swarm {

namespace {
constexpr EnumName<Descriptor> kDescriptorNames[] = {
    {Descriptor::kConnectedFraction, "connected_fraction"},
    {Descriptor::kCoverage, "coverage"},
    {Descriptor::kLcnMean, "lcn_mean_m2"},
    {Descriptor::kOverlapRate, "overlap_rate"},
    {Descriptor::kDispersion, "dispersion_m"},
    {Descriptor::kPathLength, "path_length_m"}};
constexpr EnumName<Emitter> kEmitterNames[] = {{Emitter::kGaussian, "gaussian"},
                                               {Emitter::kIsoLine, "iso_line"}};

}  // namespace

const char* descriptor_name(Descriptor d) {
  return name_of(kDescriptorNames, d);
}
bool parse_descriptor(const std::string& name, Descriptor& d) {
  return value_of(kDescriptorNames, name, d);
}
std::string descriptor_names_text() {
  std::string out;
  for (const std::string& n : names_of(kDescriptorNames)) out += (out.empty() ? "" : ", ") + n;
  return out;
}
const char* emitter_name(Emitter e) {
  return name_of(kEmitterNames, e);
}
bool parse_emitter(const std::string& name, Emitter& e) {
  return value_of(kEmitterNames, name, e);
}

std::pair<double, double> natural_range(Descriptor d) {
  switch (d) {
    case Descriptor::kLcnMean:
      return {0.0, 2.0};  // (a 4-robot network's discs cover at most ~0.8 m^2; 16 robots more)
    case Descriptor::kDispersion:
      return {0.0, 1.0};  // (0.6 m R&B range: a connected swarm's robots are within ~1 m)
    case Descriptor::kPathLength:
      return {0.0, 13.0};  // (the e-puck's top speed, 0.129 m/s, for 100 s)
    default:
      return {0.0, 1.0};  // shares
  }
}

double descriptor_of(const TrialResult& t, Descriptor d) {
  switch (d) {
    case Descriptor::kConnectedFraction:
      return t.connected_fraction;
    case Descriptor::kCoverage:
      return t.map.coverage;
    case Descriptor::kLcnMean:
      return t.field.lcn_mean_m2;
    case Descriptor::kOverlapRate:
      return t.field.overlap_rate;
    case Descriptor::kDispersion:
      return t.dispersion_m;
    case Descriptor::kPathLength: {
      double sum = 0.0;
      for (double p : t.path_length_m) sum += p;
      return t.path_length_m.empty() ? 0.0 : sum / static_cast<double>(t.path_length_m.size());
    }
  }
  return 0.0;
}

Problems validate(const ArchiveSpec& s) {
  Problems out;
  const size_t n = s.descriptors.size();
  if (n < 1 || n > kMaxDescriptors)
    out.push_back({"descriptors", "must name 1 to " + std::to_string(kMaxDescriptors) +
                                      " descriptors (" + descriptor_names_text() + ")"});
  for (size_t a = 0; a < n; ++a)
    for (size_t b = a + 1; b < n; ++b)
      if (s.descriptors[a] == s.descriptors[b])
        out.push_back(
            {"descriptors", std::string("names ") + descriptor_name(s.descriptors[a]) + " twice"});
  if (s.bins.size() != n) {
    out.push_back({"bins", "must give one count per descriptor"});
  } else {
    int64_t cells = 1;
    for (size_t k = 0; k < n; ++k) {
      check_in(out, "bins[" + std::to_string(k) + "]", s.bins[k], kBinsRange);
      cells *= std::max(1, s.bins[k]);
    }
    if (cells > kMaxCells)
      out.push_back({"bins", "make " + std::to_string(cells) + " cells; at most " +
                                 std::to_string(kMaxCells)});
  }
  if (!s.ranges.empty() && s.ranges.size() != n)
    out.push_back({"ranges", "must give one [min, max] per descriptor (or none)"});
  for (size_t k = 0; k < s.ranges.size(); ++k)
    if (!std::isfinite(s.ranges[k].first) || !std::isfinite(s.ranges[k].second) ||
        !(s.ranges[k].first < s.ranges[k].second))
      out.push_back({"ranges[" + std::to_string(k) + "]", "must be [min, max] with min < max"});
  check_in(out, "sigma", s.sigma, kArchiveSigmaRange);
  check_in(out, "line_sigma", s.line_sigma, kLineSigmaRange);
  check_in(out, "resample", s.resample, kResampleRange);
  return out;
}

Elite elite_of(const ArchiveSpec& s, const Genome& genes, const GenomeResult& r, int generation,
               int index) {
  Elite e;
  e.genes = genes;
  e.quality = r.fitness;
  e.generation = generation;
  e.index = index;
  e.trials = static_cast<int>(r.trials.size());
  e.descriptors.assign(s.descriptors.size(), 0.0);
  for (const TrialResult& t : r.trials)
    for (size_t k = 0; k < s.descriptors.size(); ++k)
      e.descriptors[k] += descriptor_of(t, s.descriptors[k]);
  for (double& d : e.descriptors) d /= std::max<double>(1.0, static_cast<double>(e.trials));
  return e;
}

Archive::Archive(ArchiveSpec spec) : spec_(std::move(spec)) {
  for (int b : spec_.bins) cells_total_ *= std::max(1, b);
}

int Archive::cell_of(const std::vector<double>& d) const {
  SWARM_ASSERT(d.size() == spec_.descriptors.size(), "one value per descriptor");
  int cell = 0;
  for (size_t k = 0; k < spec_.descriptors.size(); ++k) {
    const auto [lo, hi] = spec_.range(k);
    const int bins = spec_.bins[k];
    const double v = k < d.size() && std::isfinite(d[k]) ? d[k] : lo;
    const int b =
        std::clamp(static_cast<int>(std::floor((v - lo) / (hi - lo) * bins)), 0, bins - 1);
    cell = cell * bins + b;  // the first descriptor varies slowest
  }
  return cell;
}

std::vector<int> Archive::bins_of(int cell) const {
  SWARM_ASSERT(cell >= 0 && cell < cells_total_, "a cell outside the archive");
  std::vector<int> out(spec_.descriptors.size());
  for (size_t k = out.size(); k-- > 0;) {
    out[k] = cell % spec_.bins[k];
    cell /= spec_.bins[k];
  }
  return out;
}

const Elite* Archive::at(int cell) const {
  const auto it = cells_.find(cell);
  return it == cells_.end() ? nullptr : &it->second;
}

bool Archive::offer(const Elite& e) {
  const int cell = cell_of(e.descriptors);
  auto it = cells_.find(cell);
  if (it != cells_.end() && !(e.quality > it->second.quality)) return false;
  cells_[cell] = e;
  return true;
}

void Archive::apply(const std::vector<ArchiveChange>& changes) {
  for (const ArchiveChange& c : changes) {
    SWARM_ASSERT(c.cell >= 0 && c.cell < cells_total_, "a change outside the archive");
    if (c.filled)
      cells_[c.cell] = c.elite;
    else
      cells_.erase(c.cell);
  }
}

double Archive::qd_score() const {
  double sum = 0.0;
  for (const auto& [cell, e] : cells_) sum += e.quality;
  return sum;
}

void write_elite(std::string& out, const Elite& e) {
  put_bytes<double>(out, e.quality);
  put_bytes<uint32_t>(out, static_cast<uint32_t>(e.descriptors.size()));
  for (double d : e.descriptors) put_bytes<double>(out, d);
  put_bytes<int32_t>(out, e.generation);
  put_bytes<int32_t>(out, e.index);
  put_bytes<int32_t>(out, e.evaluations);
  put_bytes<int32_t>(out, e.trials);
  put_bytes<uint32_t>(out, static_cast<uint32_t>(e.genes.size()));
  for (double g : e.genes) put_bytes<double>(out, g);
}

bool read_elite(const std::string& in, size_t& at, Elite& e) {
  uint32_t dims = 0, genes = 0;
  if (!get_bytes(in, at, e.quality) || !get_bytes(in, at, dims) || dims > kMaxDescriptors)
    return false;
  e.descriptors.resize(dims);
  for (double& d : e.descriptors)
    if (!get_bytes(in, at, d)) return false;
  if (!get_bytes(in, at, e.generation) || !get_bytes(in, at, e.index) ||
      !get_bytes(in, at, e.evaluations) || !get_bytes(in, at, e.trials) ||
      !get_bytes(in, at, genes) || genes > (in.size() - at) / 8)
    return false;
  e.genes.resize(genes);
  for (double& g : e.genes)
    if (!get_bytes(in, at, g)) return false;
  return true;
}

std::string encode_changes(const std::vector<ArchiveChange>& changes) {
  std::string out;
  put_bytes<uint32_t>(out, static_cast<uint32_t>(changes.size()));
  for (const ArchiveChange& c : changes) {
    put_bytes<int32_t>(out, c.cell);
    put_bytes<uint8_t>(out, c.filled ? 1 : 0);
    if (c.filled) write_elite(out, c.elite);
  }
  return out;
}

bool decode_changes(const std::string& in, int cell_count, std::vector<ArchiveChange>& out) {
  size_t at = 0;
  uint32_t n = 0;
  if (!get_bytes(in, at, n) || n > static_cast<uint32_t>(kMaxCells) * 2) return false;
  out.assign(n, {});
  for (ArchiveChange& c : out) {
    uint8_t filled = 0;
    if (!get_bytes(in, at, c.cell) || c.cell < 0 || c.cell >= cell_count ||
        !get_bytes(in, at, filled) || filled > 1)
      return false;
    c.filled = filled != 0;
    if (c.filled && !read_elite(in, at, c.elite)) return false;
  }
  return at == in.size();
}

void Archive::write(std::string& out) const {
  put_bytes<uint32_t>(out, static_cast<uint32_t>(cells_.size()));
  for (const auto& [cell, e] : cells_) {
    put_bytes<int32_t>(out, cell);
    write_elite(out, e);
  }
}

bool Archive::read(const std::string& in, size_t& at) {
  uint32_t count = 0;
  if (!get_bytes(in, at, count) || count > static_cast<uint32_t>(cells_total_)) return false;
  std::map<int, Elite> cells;
  for (uint32_t k = 0; k < count; ++k) {
    int32_t cell = 0;
    Elite e;
    if (!get_bytes(in, at, cell) || cell < 0 || cell >= cells_total_ || !read_elite(in, at, e) ||
        e.descriptors.size() != spec_.descriptors.size())
      return false;
    cells[cell] = std::move(e);
  }
  cells_ = std::move(cells);
  return true;
}

}  // namespace swarm
