// `swarmmap archive FILE`: a MAP-Elites archive.json (`swarmmap evolve` of a map_elites job)
//   (no flag)                            its figures and cells
//   --front [--descriptors A,B] --out DIR the Pareto front of two descriptors (both maximised;
//                                        default coverage and connected fraction) as genome files
//   --pick 'A>=x,B<y' --maximise C [--out FILE]
//                                        the one cell that meets every condition with the highest
//                                        C (a descriptor or "quality"), printed and written
//   --validate S1,S2 [--seeds N] [--threads T]  with --front or --pick: every elite run again on
//                                        the suites (all their seeds, or the first N), and the
//                                        front or the pick chosen on those figures, not on the
//                                        training evaluations (the front writes validation.csv)
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>

#include "cli/commands.h"
#include "config/archive_json.h"
#include "config/job_json.h"
#include "config/suite_json.h"
#include "jobs/generation_loop.h"
#include "swarm/benchmark.h"
#include "swarm/optimizer.h"

namespace swarm::cli {

namespace {

// A cell's value by name: a descriptor of the archive, or "quality".
std::optional<double> value_of(const ArchiveSpec& s, const Elite& e, const std::string& name) {
  if (name == "quality") return e.quality;
  for (size_t k = 0; k < s.descriptors.size(); ++k)
    if (name == descriptor_name(s.descriptors[k])) return e.descriptors[k];
  return std::nullopt;
}

std::string names_of(const ArchiveSpec& s) {
  std::string out = "quality";
  for (Descriptor d : s.descriptors) out += std::string(", ") + descriptor_name(d);
  return out;
}

void need_name(const ArchiveSpec& s, const std::string& flag, const std::string& name) {
  Elite probe;
  probe.descriptors.assign(s.descriptors.size(), 0.0);
  if (!value_of(s, probe, name))
    throw UsageError("--" + flag + ": '" + name + "' is not among this archive's " + names_of(s));
}

struct Condition {
  std::string name;
  std::string op;  // >=, <=, >, <
  double value = 0.0;
  bool holds(double v) const {
    return op == ">=" ? v >= value : op == "<=" ? v <= value : op == ">" ? v > value : v < value;
  }
};

std::vector<Condition> parse_conditions(const ArchiveSpec& s, const std::string& text) {
  std::vector<Condition> out;
  if (text.empty()) return out;  // (--maximise alone: over every cell)
  size_t at = 0;
  while (at <= text.size()) {
    size_t end = text.find(',', at);
    if (end == std::string::npos) end = text.size();
    const std::string part = text.substr(at, end - at);
    const size_t op = part.find_first_of("<>");
    if (op == std::string::npos || op == 0)
      throw UsageError("--pick: expected NAME>=VALUE (or <=, >, <), got '" + part + "'");
    Condition c;
    c.name = part.substr(0, op);
    const bool eq = op + 1 < part.size() && part[op + 1] == '=';
    c.op = part.substr(op, eq ? 2 : 1);
    need_name(s, "pick", c.name);
    c.value = parse_number(part.substr(op + c.op.size()), "--pick", -1e300, 1e300);
    out.push_back(c);
    at = end + 1;
  }
  return out;
}

// The archive's elites run again on validation suites (--validate): their figures per suite
// and as one (the mean of the suites' means), by cell.
struct Validated {
  std::vector<BenchmarkSuite> suites;
  std::map<int, std::vector<Elite>> per_suite;
  std::map<int, Elite> mean;  // genes, generation and evaluations as in training
};

Validated validate_cells(const config::ArchiveFile& f, const Args& args) {
  Validated v;
  const int seeds = static_cast<int>(args.integer("seeds", kMaxSuiteSeeds, 1, kMaxSuiteSeeds));
  for (const std::string& name : args.names("validate", "", kMaxValidationSuites)) {
    auto suite = config::load_suite(name);
    if (!suite.ok()) throw UsageError("--validate: " + to_string(suite.problems.front()));
    BenchmarkSuite s = std::move(suite.value);
    if (static_cast<int>(s.seeds.size()) > seeds) s.seeds.resize(static_cast<size_t>(seeds));
    for (int a = 0; a < s.arenas.size(); ++a)
      for (Problem p : validate(suite_experiment(f.job, s, s.arenas.at(a)))) {
        p.path = config::job_path(p.path);
        throw UsageError("--validate: suite " + s.name + ", arena " + s.arenas.at(a).name + ": " +
                         to_string(p));
      }
    v.suites.push_back(std::move(s));
  }
  if (v.suites.empty()) throw UsageError("--validate: give 1 to 4 suites, S1,S2");
  std::vector<int> cells;
  std::vector<Genome> genomes;
  size_t runs = 0;
  for (const BenchmarkSuite& s : v.suites) runs += s.arenas.size() * s.seeds.size();
  for (const auto& [cell, e] : f.archive.cells()) {
    cells.push_back(cell);
    genomes.push_back(e.genes);
  }
  std::fprintf(stderr, "validating %zu elites on %zu suites (%zu runs each)...\n", cells.size(),
               v.suites.size(), runs);
  const int threads = static_cast<int>(args.integer("threads", 0, 0, 256));
  const std::vector<std::vector<Elite>> figures =
      validate_elites(f.job, v.suites, genomes,
                      [threads](const auto& tasks) { jobs::run_on_threads(tasks, threads); });
  for (size_t k = 0; k < cells.size(); ++k) {
    const Elite& trained = *f.archive.at(cells[k]);
    Elite m = mean_over_suites(figures[k]);
    m.generation = trained.generation;
    m.index = trained.index;
    m.evaluations = trained.evaluations;
    v.mean[cells[k]] = std::move(m);
    v.per_suite[cells[k]] = figures[k];
  }
  return v;
}

nlohmann::json figures_json(const ArchiveSpec& s, const Elite& e) {
  return {{"quality", e.quality},
          {"descriptors", config::archive_descriptors_json(s, e.descriptors)},
          {"trials", e.trials}};
}

config::GenomeFile genome_of(const config::ArchiveFile& f, int cell, const Elite& e,
                             const std::string& chosen, const std::string& file,
                             const Validated* v) {
  const Elite& trained = *f.archive.at(cell);
  config::GenomeFile g{f.job, e.genes, trained.quality, e.generation, e.index, {}};
  g.provenance = {{"chosen", chosen},
                  {"archive", file},
                  {"cell", config::archive_cell_json(f.archive, cell, trained, false)},
                  {"engine_version", config::kEngineVersion}};
  if (v) {
    const ArchiveSpec& s = f.archive.spec();
    nlohmann::json per_suite = nlohmann::json::array();
    for (size_t k = 0; k < v->suites.size(); ++k) {
      nlohmann::json j = figures_json(s, v->per_suite.at(cell)[k]);
      j["suite"] = v->suites[k].name;
      j["seeds"] = v->suites[k].seeds.size();
      per_suite.push_back(j);
    }
    g.provenance["validation"] = {{"mean", figures_json(s, e)}, {"per_suite", per_suite}};
  }
  return g;
}

// validation.csv: per cell, its training figures, then the validated mean and each suite's
void write_validation_csv(const std::filesystem::path& path, const config::ArchiveFile& f,
                          const Validated& v) {
  const ArchiveSpec& s = f.archive.spec();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  auto columns = [&](const std::string& prefix) {
    out << "," << prefix << "quality";
    for (Descriptor d : s.descriptors) out << "," << prefix << descriptor_name(d);
  };
  out << "cell,generation,evaluations";
  columns("training_");
  columns("validation_");
  for (const BenchmarkSuite& suite : v.suites) columns(suite.name + "_");
  out << "\n";
  auto values = [&](const Elite& e) {
    out << "," << format_double(e.quality);
    for (double d : e.descriptors) out << "," << format_double(d);
  };
  for (const auto& [cell, e] : f.archive.cells()) {
    out << cell << "," << e.generation << "," << e.evaluations;
    values(e);
    values(v.mean.at(cell));
    for (const Elite& per : v.per_suite.at(cell)) values(per);
    out << "\n";
  }
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

void write_genome(const std::filesystem::path& path, const config::GenomeFile& g) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << config::genome_to_json(g).dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

void print_figures(const config::ArchiveFile& f, const Elite& e) {
  std::printf("quality %.4f ", e.quality);
  for (size_t k = 0; k < e.descriptors.size(); ++k)
    std::printf(" %s %.4f", descriptor_name(f.archive.spec().descriptors[k]), e.descriptors[k]);
}

// a cell's figures (validated: those, then its training ones)
void print_cell(const config::ArchiveFile& f, int cell, const Elite& e, const Validated* v) {
  std::printf("  cell %5d  ", cell);
  print_figures(f, e);
  if (v) {
    std::printf("  (validated; training ");
    print_figures(f, *f.archive.at(cell));
    std::printf(")");
  }
  std::printf("  (generation %d, %d evaluations)\n", e.generation, e.evaluations);
}

}  // namespace

int archive_main(const std::vector<std::string>& argv) {
  std::vector<std::string> rest = argv;
  if (rest.empty() || rest[0].rfind("--", 0) == 0)
    throw UsageError("archive: give an archive.json (swarmmap evolve of a map_elites job) first");
  const std::string file = rest[0];
  rest.erase(rest.begin());
  const Args args(rest, {"descriptors", "out", "pick", "maximise", "validate", "seeds", "threads"},
                  {"front"});
  auto loaded = config::load_archive_file(file);
  if (!loaded.ok()) throw UsageError(file + ": " + to_string(loaded.problems.front()));
  const config::ArchiveFile& f = loaded.value;
  const ArchiveSpec& s = f.archive.spec();
  const bool pick = args.has("pick") || args.has("maximise");
  if (args.flag("front") && pick) throw UsageError("give --front or --pick, not both");
  if ((args.has("seeds") || args.has("threads")) && !args.has("validate"))
    throw UsageError("--seeds and --threads go with --validate");
  if (args.has("validate") && !args.flag("front") && !pick)
    throw UsageError("--validate: give it with --front or --pick");
  // every name is checked before --validate runs for minutes
  std::string a = "coverage", b = "connected_fraction";
  if (args.has("descriptors")) {
    const std::vector<std::string> names = args.names("descriptors", "", 3);
    if (names.size() != 2) throw UsageError("--descriptors: expected two names, A,B");
    a = names[0];
    b = names[1];
  }
  need_name(s, "descriptors", a);
  need_name(s, "descriptors", b);
  const std::vector<Condition> conditions = parse_conditions(s, args.str("pick", ""));
  const std::string goal = args.str("maximise", "quality");
  need_name(s, "maximise", goal);
  std::filesystem::path dir;
  if (args.flag("front")) {  // (made before --validate runs)
    dir = args.required("out");
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir))
      throw UsageError("--out: cannot create directory '" + dir.string() + "'");
  }
  // the figures a front or a pick is chosen on: the training ones, or those of --validate
  std::optional<Validated> validated;
  if (args.has("validate")) validated = validate_cells(f, args);
  const Validated* v = validated ? &*validated : nullptr;
  const std::map<int, Elite>& cells = v ? v->mean : f.archive.cells();
  const std::string on = v ? " on " + args.str("validate", "") : "";

  if (args.flag("front")) {
    std::vector<int> order;
    std::vector<Objectives> points;
    for (const auto& [cell, e] : cells) {
      order.push_back(cell);
      points.push_back({*value_of(s, e, a), *value_of(s, e, b)});
    }
    std::vector<int> front = non_dominated(points);
    std::sort(front.begin(), front.end(), [&](int x, int y) {
      return points[x][0] != points[y][0] ? points[x][0] < points[y][0] : order[x] < order[y];
    });
    std::printf("%s: the front of %s and %s%s, %zu of %zu cells (both maximised)\n", file.c_str(),
                a.c_str(), b.c_str(), on.c_str(), front.size(), cells.size());
    for (size_t k = 0; k < front.size(); ++k) {
      const int cell = order[front[k]];
      const Elite& e = cells.at(cell);
      print_cell(f, cell, e, v);
      char name[32];
      std::snprintf(name, sizeof name, "front_%02zu.json", k);
      write_genome(dir / name, genome_of(f, cell, e,
                                         "on the archive's Pareto front of " + a + " and " + b +
                                             on + " (" + std::to_string(k + 1) + " of " +
                                             std::to_string(front.size()) + ", by " + a + ")",
                                         file, v));
    }
    std::printf("genome files front_00.json .. in %s\n", dir.c_str());
    if (v) {
      write_validation_csv(dir / "validation.csv", f, *v);
      std::printf("every elite's training and validation figures in %s\n",
                  (dir / "validation.csv").c_str());
    }
    return kExitOk;
  }

  if (pick) {
    int best = -1;
    for (const auto& [cell, e] : cells) {
      bool ok = true;
      for (const Condition& c : conditions) ok = ok && c.holds(*value_of(s, e, c.name));
      if (ok && (best < 0 || *value_of(s, e, goal) > *value_of(s, cells.at(best), goal)))
        best = cell;
    }
    if (best < 0) {
      std::fprintf(stderr, "%s: no cell meets %s%s\n", file.c_str(), args.str("pick", "").c_str(),
                   on.c_str());
      return kExitFailure;
    }
    const Elite& e = cells.at(best);
    const std::string where = conditions.empty() ? "" : " where " + args.str("pick", "");
    std::printf("%s: the cell with the highest %s%s%s:\n", file.c_str(), goal.c_str(),
                where.c_str(), on.c_str());
    print_cell(f, best, e, v);
    const std::filesystem::path out(args.str("out", "picked_genome.json"));
    write_genome(out,
                 genome_of(f, best, e, "picked from the archive: the highest " + goal + where + on,
                           file, v));
    std::printf("genome file %s\n", out.c_str());
    return kExitOk;
  }

  std::printf("%s: generation %d, %zu of %d cells filled (%.1f%%), qd-score %.4f\n", file.c_str(),
              f.generation, f.archive.cells().size(), f.archive.cell_count(),
              100.0 * f.archive.filled_share(), f.archive.qd_score());
  for (const auto& [cell, e] : f.archive.cells()) print_cell(f, cell, e, nullptr);
  return kExitOk;
}

}  // namespace swarm::cli
