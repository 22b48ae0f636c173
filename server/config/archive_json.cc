#include "config/archive_json.h"

#include "config/field_table.h"
#include "config/job_json.h"

namespace swarm::config {

namespace {

using A = ArchiveSpec;

std::vector<std::string> descriptor_names() {
  return enum_names<Descriptor>(descriptor_name);
}

void read_descriptors(Reader& r, A& out) {
  const json& list = r.at("descriptors");
  if (!list.is_array())
    return r.problem("descriptors", "is required: a list of 1 to 3 of " + descriptor_names_text());
  for (size_t k = 0; k < list.size(); ++k) {
    Descriptor d;
    if (!list[k].is_string() || !parse_descriptor(list[k].get<std::string>(), d))
      r.problem(index("descriptors", k), "must be one of " + descriptor_names_text());
    else
      out.descriptors.push_back(d);
  }
}

void read_bins(Reader& r, A& out) {
  const json& list = r.at("bins");
  if (!list.is_array()) return r.problem("bins", "is required: one bin count per descriptor");
  for (size_t k = 0; k < list.size(); ++k) {
    if (!list[k].is_number_integer() || !kBinsRange.contains(list[k].get<double>())) {
      r.problem(index("bins", k), "must be an integer in " + range_text(kBinsRange));
      out.bins.push_back(1);
    } else {
      out.bins.push_back(list[k].get<int>());
    }
  }
}

void read_ranges(Reader& r, A& out) {
  const json& list = r.at("ranges");
  if (!list.is_array())
    return r.problem("ranges", "must be a list of [min, max], one per descriptor");
  for (size_t k = 0; k < list.size(); ++k) {
    if (!list[k].is_array() || list[k].size() != 2 || !list[k][0].is_number() ||
        !list[k][1].is_number()) {
      r.problem(index("ranges", k), "must be [min, max]");
      continue;
    }
    out.ranges.push_back({list[k][0].get<double>(), list[k][1].get<double>()});
  }
}

// The archive's fields in the order its keys are listed (its counts and the cells they make are
// validate(ArchiveSpec)'s, a rule between fields).
const Table<A>& archive_table() {
  static const Table<A> table = [] {
    Table<A> t;
    t.doc = "MAP-Elites' grid of behaviour descriptors.";
    auto& f = t.fields;
    f.push_back(
        custom<A>(
            "descriptors", "list of names", {},
            {{"type", "array"},
             {"minItems", 1},
             {"maxItems", kMaxDescriptors},
             {"uniqueItems", true},
             {"items", {{"enum", descriptor_names()}}}},
            read_descriptors,
            [](const A& s) {
              json names = json::array();
              for (Descriptor d : s.descriptors) names.push_back(descriptor_name(d));
              return names;
            },
            "1 to 3 behaviour descriptors, each a mean over a genome's trials.")
            .is_required(("is required: a list of 1 to 3 of " + descriptor_names_text()).c_str()));
    Schema bin = value_schema(FieldType::kInteger, kBinsRange, {}, 0);
    f.push_back(
        custom<A>(
            "bins", "list of integers", {},
            {{"type", "array"}, {"minItems", 1}, {"maxItems", kMaxDescriptors}, {"items", bin}},
            read_bins, [](const A& s) { return json(s.bins); },
            ("One count per descriptor; at most " + std::to_string(kMaxCells) + " cells in all.")
                .c_str())
            .is_required("is required: one bin count per descriptor"));
    f.push_back(custom<A>(
        "ranges", "list of [min, max]", {},
        {{"type", "array"},
         {"maxItems", kMaxDescriptors},
         {"items",
          {{"type", "array"}, {"minItems", 2}, {"maxItems", 2}, {"items", {{"type", "number"}}}}}},
        read_ranges,
        [](const A& s) {
          json ranges = json::array();
          for (size_t k = 0; k < s.descriptors.size(); ++k) {
            const auto [lo, hi] = s.range(k);
            ranges.push_back({lo, hi});
          }
          return ranges.empty() ? json() : ranges;
        },
        "[min, max] per descriptor (default: [0, 1] for shares, [0, 2] m^2 for lcn_mean_m2, "
        "[0, 1] m for dispersion_m, [0, 13] m for path_length_m)."));
    Field<A> emitter = custom<A>(
        "emitter", "", {}, {},
        [](Reader& r, A& s) {
          std::string name = emitter_name(s.emitter);
          r.string("emitter", name);
          if (!parse_emitter(name, s.emitter))
            r.problem("emitter", "must be one of gaussian, iso_line; got \"" + name + "\"");
        },
        [](const A& s) { return json(emitter_name(s.emitter)); },
        "How a batch is bred from the elites (iso_line: Vassiliades and Mouret 2018).");
    emitter.type = FieldType::kEnum;
    emitter.names = enum_names<Emitter>(emitter_name);
    f.push_back(std::move(emitter));
    f.push_back(field<A>("sigma", SWARM_AT(sigma),
                         "gaussian: the step per gene; iso_line: the isotropic part.")
                    .in(kArchiveSigmaRange));
    f.push_back(field<A>("line_sigma", SWARM_AT(line_sigma),
                         "iso_line: the step along the line between two elites.")
                    .in(kLineSigmaRange));
    f.push_back(field<A>("reevaluate", SWARM_AT(reevaluate),
                         "A challenged incumbent is evaluated again on fresh seeds before it is "
                         "judged."));
    f.push_back(ranged<A>("resample", SWARM_AT(resample), kResampleRange,
                          "Elites evaluated again on fresh seeds in every batch, the least "
                          "evaluated first, so that none keeps one lucky evaluation (at most "
                          "half the population).")
                    .omitted_when_default());  // (older specs keep their hash)
    return t;
  }();
  return table;
}

}  // namespace

void read_archive(const json& v, const std::string& path, ArchiveSpec& out, Problems& problems) {
  Reader r(v, path, problems);
  read_table(r, archive_table(), out);
}

json archive_to_json(const ArchiveSpec& s) {
  return write_table(archive_table(), s, ArchiveSpec{});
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
  Schema s = table_schema(archive_table(), ArchiveSpec{});
  s.erase("description");  // (the job's archive field has its own)
  return s;
}

}  // namespace swarm::config
