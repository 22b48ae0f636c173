#include "config/genome_json.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "config/field_table.h"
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

// the network as the file writes it for humans (the job's controller section is what is read)
json network_text(const NetworkShape& s) {
  const bool elman = s.type == NetworkType::kElman;
  json n = {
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
  if (s.rab_inputs) n["rab_inputs"] = true;
  if (s.map.sectors > 0)
    n["map_inputs"] = {{"sectors", s.map.sectors}, {"radius_m", s.map.radius_m}};
  return n;
}
}  // namespace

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

namespace {

using G = GenomeFile;

// the genes are what runs; weights written beside them must be theirs (an edited weight would
// otherwise be ignored without a word)
void read_weights(Reader& r, G& g) {
  if (!r.problems().empty()) return;
  const json& w = r.at("weights");
  const std::vector<double> expected = weights_from_genes(g.job.network, g.genes);
  if (!w.is_array() || w.size() != expected.size())
    return r.problem("weights",
                     "must be the " + std::to_string(expected.size()) +
                         " weights the genes give (or left out: the genes are what runs)");
  const double bound =
      std::max(std::abs(g.job.network.weight_min), std::abs(g.job.network.weight_max));
  for (size_t k = 0; k < w.size(); ++k)
    if (!w[k].is_number() || std::abs(w[k].get<double>() - expected[k]) > 1e-9 * bound) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "disagrees with genes[%zu], which gives %.17g: the genes are what runs; "
                    "leave weights out or make them agree",
                    k, expected[k]);
      return r.problem(index("weights", k), buf);
    }
}

// The file's fields in the order of its keys; read in turn: the job first (the genes need its
// network), then what it gives, the genes, and last the weights they must agree with.
Table<G> make_genome_table(bool allow_arena_files) {
  Table<G> t;
  t.doc =
      "An evolved controller: the genes, the job that evolved them (sensors, swarm and network as "
      "evolved), and where it came from. Written by swarmmap evolve and GET "
      "/v1/jobs/{id}/genomes/...; read by replay and benchmark.";
  auto& f = t.fields;
  f.push_back(custom<G>(
                  "format", kGenomeFormat, {}, {{"const", kGenomeFormat}},
                  [](Reader& r, G&) {
                    std::string format;
                    const size_t before = r.problems().size();
                    r.string("format", format, false);
                    if (r.problems().size() == before && format != kGenomeFormat)
                      r.problem("format", std::string("must be \"") + kGenomeFormat + "\"");
                  },
                  [](const G&) { return json(kGenomeFormat); }, "Always swarmmap.genome.")
                  .is_required());
  f.push_back(informative<G>(
      "schema_version", [](const G&) { return json(1); }, "The file's version (informative)."));
  f.push_back(informative<G>(
      "engine_version", [](const G&) { return json(kEngineVersion); },
      "The engine that wrote it (informative)."));
  f.push_back(informative<G>(
      "network", [](const G& g) { return network_text(g.job.network); },
      "The network as written: inputs, layout, scaling (informative: the job's controller "
      "section is what is read)."));
  f.push_back(
      custom<G>(
          "genes", "list of numbers", {},
          {{"type", "array"}, {"items", {{"type", "number"}, {"minimum", 0}, {"maximum", 1}}}},
          [](Reader& r, G& g) { read_genes(r, "genes", g.job.network, g.genes); },
          [](const G& g) { return json(g.genes); },
          "The genes, each in [0, 1], in the layout network.layout describes.")
          .is_required()
          .read_in_turn(6, true));
  f.push_back(custom<G>(
                  "weights", "list of numbers", {},
                  {{"type", "array"}, {"items", {{"type", "number"}}}}, read_weights,
                  [](const G& g) { return json(weights_from_genes(g.job.network, g.genes)); },
                  "The weights the genes give (optional; must agree with them).")
                  .read_in_turn(7));
  f.push_back(field<G>("fitness", SWARM_AT(fitness), "Its fitness when evolved.").read_in_turn(3));
  f.push_back(informative<G>(
      "fitness_function", [](const G& g) { return json(fitness_name(g.job.fitness.kind)); },
      "The job's fitness function (informative)."));
  f.push_back(ranged<G>("generation", SWARM_AT(generation), closed(0, kMaxGenerations),
                        "The generation it came from.")
                  .read_in_turn(4));
  f.push_back(ranged<G>("index", SWARM_AT(index), closed(0, kMaxPopulation),
                        "Its index in that generation.")
                  .read_in_turn(5));
  f.push_back(informative<G>(
      "seed", [](const G& g) { return json(g.job.seed); },
      "The job seed (informative: the job's seed is what is read)."));
  f.push_back(informative<G>(
      "spec_hash", [](const G& g) { return json(spec_hash(g.job)); },
      "FNV-1a of the resolved job, 16 hex digits (informative)."));
  f.push_back(custom<G>(
                  "job", "job", {}, {{"$ref", "job.json"}},
                  [allow_arena_files](Reader& r, G& g) {
                    auto job = job_from_json(r.at("job"), allow_arena_files);
                    for (Problem p : job.problems) {
                      p.path = "job" + (p.path.empty() ? "" : "." + p.path);
                      r.problems().push_back(p);
                    }
                    if (job.ok()) g.job = job.value;
                  },
                  [](const G& g) { return job_to_json(g.job); },
                  "The job that evolved it, resolved (sensors, swarm and network as evolved).")
                  .is_required()
                  .read_in_turn(1, true));
  f.push_back(custom<G>(
                  "provenance", "object", {}, {{"type", "object"}, {"maxProperties", 16}},
                  [](Reader& r, G& g) {
                    const json& p = r.at("provenance");
                    if (!p.is_object() || p.size() > 16)
                      r.problem("provenance", "must be an object of at most 16 keys");
                    else
                      g.provenance = p;
                  },
                  [](const G& g) { return g.provenance; }, "How it was made (shipped genomes).")
                  .read_in_turn(2));
  return t;
}

const Table<G>& genome_table(bool allow_arena_files) {
  static const Table<G> tables[2] = {make_genome_table(false), make_genome_table(true)};
  return tables[allow_arena_files ? 1 : 0];
}

}  // namespace

nlohmann::json genome_to_json(const GenomeFile& g) {
  return write_table(genome_table(true), g, G{});
}

Result<GenomeFile> genome_from_json(const json& j, bool allow_arena_files) {
  Result<GenomeFile> res;
  Reader r(j, "", res.problems);
  read_table(r, genome_table(allow_arena_files), res.value);
  return res;
}

Schema genome_schema() {
  G shown;  // (genes that fit its network, so that the weights they give can be written)
  shown.genes.assign(static_cast<size_t>(weight_count(shown.job.network)), 0.5);
  return document_schema("genome.json", "swarmmap genome file", genome_table(true), shown);
}

std::string genome_fields_markdown() {
  G shown;
  shown.genes.assign(static_cast<size_t>(weight_count(shown.job.network)), 0.5);
  return fields_markdown(genome_table(true), shown);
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
