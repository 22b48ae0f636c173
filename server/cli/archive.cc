// `swarmmap archive FILE`: a MAP-Elites archive.json (`swarmmap evolve` of a map_elites job)
//   (no flag)                            its figures and cells
//   --front [--descriptors A,B] --out DIR the Pareto front of two descriptors (both maximised;
//                                        default coverage and connected fraction) as genome files
//   --pick 'A>=x,B<y' --maximise C [--out FILE]
//                                        the one cell that meets every condition with the highest
//                                        C (a descriptor or "quality"), printed and written
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>

#include "cli/commands.h"
#include "config/archive_json.h"
#include "swarm/pareto.h"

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

config::GenomeFile genome_of(const config::ArchiveFile& f, int cell, const Elite& e,
                             const std::string& chosen, const std::string& file) {
  config::GenomeFile g{f.job, e.genes, e.quality, e.generation, e.index, {}};
  g.provenance = {{"chosen", chosen},
                  {"archive", file},
                  {"cell", config::archive_cell_json(f.archive, cell, e, false)},
                  {"engine_version", config::kEngineVersion}};
  return g;
}

void write_genome(const std::filesystem::path& path, const config::GenomeFile& g) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << config::genome_to_json(g).dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

void print_cell(const config::ArchiveFile& f, int cell, const Elite& e) {
  std::printf("  cell %5d  quality %.4f ", cell, e.quality);
  for (size_t k = 0; k < e.descriptors.size(); ++k)
    std::printf(" %s %.4f", descriptor_name(f.archive.spec().descriptors[k]), e.descriptors[k]);
  std::printf("  (generation %d, %d evaluations)\n", e.generation, e.evaluations);
}

}  // namespace

int archive_main(const std::vector<std::string>& argv) {
  std::vector<std::string> rest = argv;
  if (rest.empty() || rest[0].rfind("--", 0) == 0)
    throw UsageError("archive: give an archive.json (swarmmap evolve of a map_elites job) first");
  const std::string file = rest[0];
  rest.erase(rest.begin());
  const Args args(rest, {"descriptors", "out", "pick", "maximise"}, {"front"});
  auto loaded = config::load_archive_file(file);
  if (!loaded.ok()) throw UsageError(file + ": " + to_string(loaded.problems.front()));
  const config::ArchiveFile& f = loaded.value;
  const ArchiveSpec& s = f.archive.spec();
  if (args.flag("front") && args.has("pick")) throw UsageError("give --front or --pick, not both");

  if (args.flag("front")) {
    std::string a = "coverage", b = "connected_fraction";
    if (args.has("descriptors")) {
      const std::string text = args.str("descriptors", "");
      const size_t comma = text.find(',');
      if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos)
        throw UsageError("--descriptors: expected two names, A,B");
      a = text.substr(0, comma);
      b = text.substr(comma + 1);
    }
    need_name(s, "descriptors", a);
    need_name(s, "descriptors", b);
    std::vector<int> cells;
    std::vector<Objectives> points;
    for (const auto& [cell, e] : f.archive.cells()) {
      cells.push_back(cell);
      points.push_back({*value_of(s, e, a), *value_of(s, e, b)});
    }
    std::vector<int> front = non_dominated(points);
    std::sort(front.begin(), front.end(), [&](int x, int y) {
      return points[x][0] != points[y][0] ? points[x][0] < points[y][0] : cells[x] < cells[y];
    });
    const std::filesystem::path dir(args.required("out"));
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir))
      throw UsageError("--out: cannot create directory '" + dir.string() + "'");
    std::printf("%s: the front of %s and %s, %zu of %zu cells (both maximised)\n", file.c_str(),
                a.c_str(), b.c_str(), front.size(), cells.size());
    for (size_t k = 0; k < front.size(); ++k) {
      const int cell = cells[front[k]];
      const Elite& e = *f.archive.at(cell);
      print_cell(f, cell, e);
      char name[32];
      std::snprintf(name, sizeof name, "front_%02zu.json", k);
      write_genome(dir / name, genome_of(f, cell, e,
                                         "on the archive's Pareto front of " + a + " and " + b +
                                             " (" + std::to_string(k + 1) + " of " +
                                             std::to_string(front.size()) + ", by " + a + ")",
                                         file));
    }
    std::printf("genome files front_00.json .. in %s\n", dir.c_str());
    return kExitOk;
  }

  if (args.has("pick") || args.has("maximise")) {
    const std::vector<Condition> conditions = parse_conditions(s, args.str("pick", ""));
    const std::string goal = args.str("maximise", "quality");
    need_name(s, "maximise", goal);
    int best = -1;
    for (const auto& [cell, e] : f.archive.cells()) {
      bool ok = true;
      for (const Condition& c : conditions) ok = ok && c.holds(*value_of(s, e, c.name));
      if (ok && (best < 0 || *value_of(s, e, goal) > *value_of(s, *f.archive.at(best), goal)))
        best = cell;
    }
    if (best < 0) {
      std::fprintf(stderr, "%s: no cell meets %s\n", file.c_str(), args.str("pick", "").c_str());
      return kExitFailure;
    }
    const Elite& e = *f.archive.at(best);
    std::printf("%s: the cell with the highest %s%s:\n", file.c_str(), goal.c_str(),
                conditions.empty() ? "" : (" where " + args.str("pick", "")).c_str());
    print_cell(f, best, e);
    const std::filesystem::path out(args.str("out", "picked_genome.json"));
    write_genome(out, genome_of(f, best, e,
                                "picked from the archive: the highest " + goal +
                                    (conditions.empty() ? "" : " where " + args.str("pick", "")),
                                file));
    std::printf("genome file %s\n", out.c_str());
    return kExitOk;
  }

  std::printf("%s: generation %d, %zu of %d cells filled (%.1f%%), qd-score %.4f\n", file.c_str(),
              f.generation, f.archive.cells().size(), f.archive.cell_count(),
              100.0 * f.archive.filled_share(), f.archive.qd_score());
  for (const auto& [cell, e] : f.archive.cells()) print_cell(f, cell, e);
  return kExitOk;
}

}  // namespace swarm::cli
