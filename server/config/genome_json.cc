#include "config/genome_json.h"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "config/job_json.h"
#include "config/json_reader.h"
#include "swarm/base.h"

namespace swarm::config {

std::string spec_hash(const Experiment& e) {
  return fnv1a_hex(job_to_json(e).dump());
}

namespace {
std::string input_scaling_text(const NetworkShape& s) {
  if (!s.rab_inputs && s.map.sectors == 0) return "ir_raw / 4095";
  std::string t = "inputs 0-7: ir_raw / 4095";
  int next = kNumIr;
  if (s.rab_inputs) {
    t += "; 8-11: per R&B bearing sector (front, left, back, right, 90 degrees each) 1 - range / "
         "R&B range of the nearest team-mate heard, 0 if none; 12: team-mates heard / (robots - 1)";
    next += kRabInputs;
  }
  if (s.map.sectors > 0) {
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "; %d-%d: per map sector (%d sectors from straight ahead, counter-clockwise) "
                  "the share of unknown map within %.3g m",
                  next, next + s.map.sectors - 1, s.map.sectors, s.map.radius_m);
    t += buf;
  }
  return t;
}
}  // namespace

nlohmann::json genome_to_json(const GenomeFile& g) {
  const NetworkShape& s = g.job.network;
  json j;
  j["format"] = "swarmmap.genome";
  j["schema_version"] = 1;
  j["engine_version"] = kEngineVersion;
  const bool elman = s.type == NetworkType::kElman;
  j["network"] = {
      {"type", network_type_name(s.type)},
      {"inputs", s.inputs},
      {"hidden", s.hidden},
      {"outputs", s.outputs},
      {"activation", "sigmoid"},
      {"weight_bounds", {s.weight_min, s.weight_max}},
      {"input_scaling", input_scaling_text(s)},
      {"wheels", "left = (o0 - o1) x max, right = (o2 - o3) x max"},
      {"layout", elman ? "per hidden unit: weights from inputs 0..n-1, then from the previous "
                         "step's hidden 0..h-1 (0 at the start of a trial), then bias; per "
                         "output unit: weights from hidden 0..h-1 then bias"
                       : "per hidden unit: weights from inputs 0..n-1 then bias; per output "
                         "unit: weights from hidden 0..h-1 then bias"}};
  if (s.rab_inputs) j["network"]["rab_inputs"] = true;
  if (s.map.sectors > 0)
    j["network"]["map_inputs"] = {{"sectors", s.map.sectors}, {"radius_m", s.map.radius_m}};
  j["genes"] = g.genes;
  j["weights"] = weights_from_genes(s, g.genes);
  j["fitness"] = g.fitness;
  j["fitness_function"] = fitness_name(g.job.fitness.kind);
  j["generation"] = g.generation;
  j["index"] = g.index;
  j["seed"] = g.job.seed;
  j["spec_hash"] = spec_hash(g.job);
  j["job"] = job_to_json(g.job);
  if (!g.provenance.is_null()) j["provenance"] = g.provenance;
  return j;
}

bool read_genes(Reader& r, const char* key, const NetworkShape& network, Genome& out) {
  const int n = weight_count(network);
  if (!r.has(key) || !r.at(key).is_array()) {
    r.problem(key, "must be an array of numbers in [0, 1]");
    return false;
  }
  const json& genes = r.at(key);
  if (static_cast<int>(genes.size()) != n) {
    r.problem(key, "must have " + std::to_string(n) + " values for this network, got " +
                       std::to_string(genes.size()));
    return false;
  }
  out.clear();
  for (size_t k = 0; k < genes.size(); ++k) {
    if (!genes[k].is_number() || !std::isfinite(genes[k].get<double>()) ||
        genes[k].get<double>() < 0.0 || genes[k].get<double>() > 1.0) {
      r.problem(index(key, k), "must be a number in [0, 1]");
      continue;
    }
    out.push_back(genes[k].get<double>());
  }
  return static_cast<int>(out.size()) == n;
}

Result<GenomeFile> genome_from_json(const json& j, bool allow_arena_files) {
  Result<GenomeFile> res;
  Problems& pr = res.problems;
  Reader r(j, "", pr);
  if (!r.expect_object({"format", "schema_version", "engine_version", "network", "genes", "weights",
                        "fitness", "fitness_function", "generation", "index", "seed", "spec_hash",
                        "job", "provenance"}))
    return res;
  std::string format;
  r.string("format", format, true);
  if (r.has("format") && r.at("format").is_string() && format != "swarmmap.genome")
    r.problem("format", "must be \"swarmmap.genome\"");
  if (!r.has("job")) {
    r.problem("job", "is required");
    return res;
  }
  auto job = job_from_json(r.at("job"), allow_arena_files);
  for (Problem p : job.problems) {
    p.path = "job" + (p.path.empty() ? "" : "." + p.path);
    pr.push_back(p);
  }
  if (!job.ok()) return res;
  res.value.job = job.value;
  if (r.has("provenance")) {
    const json& p = r.at("provenance");
    if (!p.is_object() || p.size() > 16)
      r.problem("provenance", "must be an object of at most 16 keys");
    else
      res.value.provenance = p;
  }
  r.number("fitness", res.value.fitness);
  int64_t v = 0;
  r.integer_in("generation", v, 0, kMaxGenerations);
  res.value.generation = static_cast<int>(v);
  v = 0;
  r.integer_in("index", v, 0, kMaxPopulation);
  res.value.index = static_cast<int>(v);
  if (!read_genes(r, "genes", res.value.job.network, res.value.genes)) return res;
  // the genes are what runs; weights written beside them must be theirs (an edited weight
  // would otherwise be ignored without a word)
  if (pr.empty() && r.has("weights")) {
    const json& w = r.at("weights");
    const std::vector<double> expected = weights_from_genes(res.value.job.network, res.value.genes);
    if (!w.is_array() || w.size() != expected.size()) {
      r.problem("weights", "must be the " + std::to_string(expected.size()) +
                               " weights the genes give (or left out: the genes are what runs)");
      return res;
    }
    const double bound = std::max(std::abs(res.value.job.network.weight_min),
                                  std::abs(res.value.job.network.weight_max));
    for (size_t k = 0; k < w.size(); ++k)
      if (!w[k].is_number() || std::abs(w[k].get<double>() - expected[k]) > 1e-9 * bound) {
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      "disagrees with genes[%zu], which gives %.17g: the genes are what runs; "
                      "leave weights out or make them agree",
                      k, expected[k]);
        r.problem(index("weights", k), buf);
        return res;
      }
  }
  return res;
}

Result<GenomeFile> load_genome(const std::string& arg) {
  if (!names_a_file(arg)) return load_builtin_genome(arg, "; or give a path to a .json file");
  Result<GenomeFile> res;
  std::string text;
  if (!read_text_file(arg, "genome", text, res.problems)) return res;
  const DocumentFolder folder(arg);  // (its job's files are beside it)
  return parse_with<GenomeFile>(text, [](const json& j) { return genome_from_json(j); });
}

std::vector<std::string> builtin_genome_names() {
  return embedded_names(builtin_genome_files());
}

Result<GenomeFile> load_builtin_genome(const std::string& name, const char* otherwise) {
  if (const EmbeddedFile* f = find_embedded(builtin_genome_files(), name))
    return parse_with<GenomeFile>(f->text, [](const json& j) { return genome_from_json(j); });
  Result<GenomeFile> res;
  res.problems.push_back({"", "unknown genome '" + name + "' (shipped: " +
                                  joined_names(builtin_genome_files()) + otherwise + ")"});
  return res;
}

}  // namespace swarm::config
