#include "config/archive_json.h"

#include "config/job_json.h"

namespace swarm::config {

void read_archive(const json& v, const std::string& path, ArchiveSpec& out, Problems& problems) {
  Reader r(v, path, problems);
  if (!r.expect_object({"descriptors", "bins", "ranges", "emitter", "sigma", "line_sigma",
                        "reevaluate", "resample"}))
    return;
  if (!r.has("descriptors") || !r.at("descriptors").is_array()) {
    r.problem("descriptors", "is required: a list of 1 to 3 of " + descriptor_names_text());
  } else {
    const json& list = r.at("descriptors");
    for (size_t k = 0; k < list.size(); ++k) {
      Descriptor d;
      if (!list[k].is_string() || !parse_descriptor(list[k].get<std::string>(), d))
        r.problem(index("descriptors", k), "must be one of " + descriptor_names_text());
      else
        out.descriptors.push_back(d);
    }
  }
  if (!r.has("bins") || !r.at("bins").is_array()) {
    r.problem("bins", "is required: one bin count per descriptor");
  } else {
    const json& list = r.at("bins");
    for (size_t k = 0; k < list.size(); ++k) {
      if (!list[k].is_number_integer() || list[k].get<int64_t>() < 1 ||
          list[k].get<int64_t>() > kMaxBinsPerDescriptor) {
        r.problem(index("bins", k),
                  "must be an integer in [1, " + std::to_string(kMaxBinsPerDescriptor) + "]");
        out.bins.push_back(1);
      } else {
        out.bins.push_back(list[k].get<int>());
      }
    }
  }
  if (r.has("ranges")) {
    const json& list = r.at("ranges");
    if (!list.is_array()) {
      r.problem("ranges", "must be a list of [min, max], one per descriptor");
    } else {
      for (size_t k = 0; k < list.size(); ++k) {
        if (!list[k].is_array() || list[k].size() != 2 || !list[k][0].is_number() ||
            !list[k][1].is_number()) {
          r.problem(index("ranges", k), "must be [min, max]");
          continue;
        }
        out.ranges.push_back({list[k][0].get<double>(), list[k][1].get<double>()});
      }
    }
  }
  std::string emitter = emitter_name(out.emitter);
  r.string("emitter", emitter);
  if (!parse_emitter(emitter, out.emitter))
    r.problem("emitter", "must be one of gaussian, iso_line; got \"" + emitter + "\"");
  r.number("sigma", out.sigma);
  r.number("line_sigma", out.line_sigma);
  r.boolean("reevaluate", out.reevaluate);
  int64_t resample = out.resample;
  r.integer_in("resample", resample, 0, kMaxResample);
  out.resample = static_cast<int>(resample);
}

json archive_to_json(const ArchiveSpec& s) {
  json names = json::array(), ranges = json::array();
  for (size_t k = 0; k < s.descriptors.size(); ++k) {
    names.push_back(descriptor_name(s.descriptors[k]));
    const auto [lo, hi] = s.range(k);
    ranges.push_back({lo, hi});
  }
  json out = {{"descriptors", names},      {"bins", s.bins},
              {"ranges", ranges},          {"emitter", emitter_name(s.emitter)},
              {"sigma", s.sigma},          {"line_sigma", s.line_sigma},
              {"reevaluate", s.reevaluate}};
  if (s.resample != 0) out["resample"] = s.resample;  // (older specs keep their hash)
  return out;
}

json archive_descriptors_json(const ArchiveSpec& s, const std::vector<double>& values) {
  json out = json::object();
  for (size_t k = 0; k < s.descriptors.size() && k < values.size(); ++k)
    out[descriptor_name(s.descriptors[k])] = values[k];
  return out;
}

json archive_cell_json(const Archive& a, int cell, const Elite& e, bool genes) {
  json j = {{"index", cell},
            {"bin", a.bins_of(cell)},
            {"descriptors", archive_descriptors_json(a.spec(), e.descriptors)},
            {"quality", e.quality},
            {"generation", e.generation},
            {"genome_index", e.index},
            {"evaluations", e.evaluations},
            {"trials", e.trials}};
  if (genes) j["genes"] = e.genes;
  return j;
}

json archive_cells_json(const Archive& a, bool genes) {
  json out = json::array();
  for (const auto& [cell, e] : a.cells()) out.push_back(archive_cell_json(a, cell, e, genes));
  return out;
}

json archive_file_json(const Experiment& job, const Archive& a, int generation) {
  return {{"schema_version", 1},
          {"kind", "archive"},
          {"generation", generation},
          {"archive", archive_to_json(a.spec())},
          {"cell_count", a.cell_count()},
          {"filled", a.cells().size()},
          {"filled_share", a.filled_share()},
          {"qd_score", a.qd_score()},
          {"job", job_to_json(job)},
          {"cells", archive_cells_json(a, true)}};
}

Result<ArchiveFile> archive_file_from_json(const json& doc) {
  Result<ArchiveFile> res;
  Problems& pr = res.problems;
  Reader r(doc, "", pr);
  if (!r.expect_object({"schema_version", "kind", "generation", "archive", "cell_count", "filled",
                        "filled_share", "qd_score", "job", "cells"}))
    return res;
  if (!r.has("job") || !r.has("cells") || !r.at("cells").is_array()) {
    r.problem(r.has("job") ? "cells" : "job", "is required (an archive.json of swarmmap evolve)");
    return res;
  }
  Result<Experiment> job = job_from_json(r.at("job"), false);
  for (Problem p : job.problems) {
    p.path = join("job", p.path);
    pr.push_back(p);
  }
  if (!job.ok()) return res;
  if (!job.value.archive) {
    r.problem("job", "is not a map_elites job (no evolution.archive)");
    return res;
  }
  ArchiveFile f;
  f.job = job.value;
  f.archive = Archive(*f.job.archive);
  int64_t generation = 0;
  r.integer_in("generation", generation, 0, kMaxGenerations);
  f.generation = static_cast<int>(generation);
  const ArchiveSpec& spec = f.archive.spec();
  const size_t genes = static_cast<size_t>(weight_count(f.job.network));
  const json& cells = r.at("cells");
  for (size_t k = 0; k < cells.size(); ++k) {
    const std::string at = index("cells", k);
    Reader c(cells[k], at, pr);
    if (!c.expect_object({"index", "bin", "descriptors", "quality", "generation", "genome_index",
                          "evaluations", "trials", "genes"}))
      continue;
    int64_t cell = 0, found = 0, genome = 0, evaluations = 1, trials = 0;
    Elite e;
    c.integer_in("index", cell, 0, f.archive.cell_count() - 1, true);
    c.number("quality", e.quality, true);
    c.integer_in("generation", found, 0, kMaxGenerations);
    c.integer_in("genome_index", genome, 0, 1 << 30);
    c.integer_in("evaluations", evaluations, 1, 1 << 30);
    c.integer_in("trials", trials, 0, 1 << 30);
    e.generation = static_cast<int>(found);
    e.index = static_cast<int>(genome);
    e.evaluations = static_cast<int>(evaluations);
    e.trials = static_cast<int>(trials);
    if (!c.has("descriptors") || !c.at("descriptors").is_object()) {
      c.problem("descriptors", "is required: {name: value} per descriptor");
    } else {
      for (Descriptor d : spec.descriptors) {
        const json& v = c.at("descriptors");
        if (!v.contains(descriptor_name(d)) || !v[descriptor_name(d)].is_number())
          c.problem(join("descriptors", descriptor_name(d)), "is required: a number");
        else
          e.descriptors.push_back(v[descriptor_name(d)].get<double>());
      }
    }
    if (!c.has("genes") || !c.at("genes").is_array() || c.at("genes").size() != genes) {
      c.problem("genes", "must be " + std::to_string(genes) + " numbers in [0, 1] (the network's)");
    } else {
      for (const json& g : c.at("genes")) {
        if (!g.is_number() || !(g.get<double>() >= 0.0 && g.get<double>() <= 1.0)) {
          c.problem("genes", "must be numbers in [0, 1]");
          break;
        }
        e.genes.push_back(g.get<double>());
      }
    }
    if (f.archive.at(static_cast<int>(cell))) c.problem("index", "is given twice");
    f.archive.put(static_cast<int>(cell), std::move(e));
  }
  if (pr.empty()) res.value = std::move(f);
  return res;
}

Result<ArchiveFile> load_archive_file(const std::string& path) {
  Result<ArchiveFile> res;
  std::string text;
  // (a 20 x 20 archive of a 172-gene network is ~1.5 MB)
  if (!read_text_file(path, "archive", text, res.problems, kMaxArchiveFileBytes)) return res;
  json doc;
  if (!parse_document(text, doc, res.problems, kMaxArchiveFileBytes, 20 * kMaxDocumentValues))
    return res;
  return archive_file_from_json(doc);
}

Schema archive_schema() {
  static const Schema schema = Schema::parse(R"json({
 "type": "object",
 "additionalProperties": false,
 "required": [
  "descriptors",
  "bins"
 ],
 "properties": {
  "descriptors": {
   "type": "array",
   "minItems": 1,
   "maxItems": 3,
   "uniqueItems": true,
   "items": {
    "enum": [
     "connected_fraction",
     "coverage",
     "lcn_mean_m2",
     "overlap_rate",
     "dispersion_m",
     "path_length_m"
    ]
   }
  },
  "bins": {
   "type": "array",
   "minItems": 1,
   "maxItems": 3,
   "items": {
    "type": "integer",
    "minimum": 1,
    "maximum": 100
   },
   "description": "One count per descriptor; at most 10000 cells in all."
  },
  "ranges": {
   "type": "array",
   "maxItems": 3,
   "items": {
    "type": "array",
    "minItems": 2,
    "maxItems": 2,
    "items": {
     "type": "number"
    }
   },
   "description": "[min, max] per descriptor (default: [0, 1] for shares, [0, 2] m^2 for lcn_mean_m2, [0, 1] m for dispersion_m, [0, 13] m for path_length_m)."
  },
  "emitter": {
   "enum": [
    "gaussian",
    "iso_line"
   ],
   "description": "How a batch is bred from the elites (default iso_line: Vassiliades and Mouret 2018)."
  },
  "sigma": {
   "type": "number",
   "minimum": 1e-06,
   "maximum": 1,
   "description": "gaussian: the step per gene; iso_line: the isotropic part (default 0.01)."
  },
  "line_sigma": {
   "type": "number",
   "minimum": 0,
   "maximum": 2,
   "description": "iso_line: the step along the line between two elites (default 0.2)."
  },
  "reevaluate": {
   "type": "boolean",
   "description": "A challenged incumbent is evaluated again on fresh seeds before it is judged (default true)."
  },
  "resample": {
   "type": "integer",
   "minimum": 0,
   "maximum": 1000,
   "description": "Elites evaluated again on fresh seeds in every batch, the least evaluated first, so that none keeps one lucky evaluation (default 0; at most half the population)."
  }
 }
})json");
  return schema;
}

}  // namespace swarm::config
