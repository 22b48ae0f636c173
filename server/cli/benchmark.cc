// `swarmmap benchmark`: a genome (or a baseline) against the baselines on a held-out suite.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "app/args.h"
#include "cli/commands.h"
#include "cli/connectivity_option.h"
#include "cli/enki_options.h"
#include "cli/localisation_option.h"
#include "config/genome_json.h"
#include "config/job_json.h"
#include "config/suite_json.h"
#include "enki/enki_trial.h"
#include "jobs/benchmark_report.h"
#include "render/benchmark_charts.h"
#include "render/gl_renderer.h"
#include "render/image.h"
#include "swarm/benchmark.h"

namespace swarm::cli {

int benchmark_main(const std::vector<std::string>& argv) {
  std::vector<std::string> rest = argv;
  std::string genome_path;
  if (!rest.empty() && rest[0].rfind("--", 0) != 0) {
    genome_path = rest[0];
    rest.erase(rest.begin());
  }
  const Args args(rest,
                  {"suite", "baselines", "controller", "job", "json", "compare", "enki-ir",
                   "localisation", "plots", "connectivity"},
                  {"quiet"});
  const std::string compare = args.str("compare", "");
  if (args.has("compare") && compare != "enki")
    throw UsageError("--compare: expected enki, got '" + compare + "'");
  const EnkiIr enki_ir = enki_ir_option(args, !compare.empty(), "--compare enki");
  Experiment base;
  std::vector<Contender> contenders;
  if (!genome_path.empty()) {
    if (args.has("controller")) throw UsageError("give either GENOME.json or --controller");
    const config::GenomeFile g = load_genome_or_usage(genome_path);
    base = g.job;
    contenders.push_back(genome_contender(g.genes));
  } else {
    const std::string name = args.required("controller");
    if (!is_baseline(name))
      throw UsageError("--controller: expected " + baseline_names_text() + ", got '" + name + "'");
    auto job = config::load_job(args.str("job", "explore"));
    if (!job.ok()) throw UsageError("--job: " + to_string(job.problems.front()));
    base = job.value;
    contenders.push_back(baseline_contender(name));
  }
  // every contender runs under the same localisation (the genome's job's unless given)
  base.sim.localisation.mode = localisation_option(args, base.sim.localisation.mode);
  // --connectivity: every contender under that layer (else the genome as it was evolved, the
  // baselines bare)
  ConnectivityParams layer;
  if (args.has("connectivity")) {
    layer = connectivity_option(args);
    set_connectivity(base, layer);
    if (!contenders.empty() && contenders.front().name != "genome")
      contenders.front() = baseline_contender(contenders.front().name, layer);
  }
  for (const std::string& b : args.names("baselines", "braitenberg,random,cohesive", 32)) {
    if (!is_baseline(b))
      throw UsageError("--baselines: '" + b + "' is not one of " + baseline_names_text(", "));
    if (b != contenders.front().name) contenders.push_back(baseline_contender(b, layer));
  }
  if (!compare.empty()) {
    // the same controller in Enki, second: the paired test against it is the engines' gap
    Contender other = contenders.front();
    other.name += "@enki";
    other.physics = enki_physics(enki_ir);
    contenders.insert(contenders.begin() + 1, std::move(other));
  }
  auto suite = config::load_suite(args.str("suite", "heldout"));
  if (!suite.ok()) {
    std::string msg = "--suite:";
    for (const auto& p : suite.problems) msg += "\n  " + to_string(p);
    throw UsageError(msg);
  }
  for (int a = 0; a < suite.value.arenas.size(); ++a)
    for (Problem p : validate(suite_experiment(base, suite.value, suite.value.arenas.at(a)))) {
      p.path = config::job_path(p.path);
      throw UsageError("suite arena " + suite.value.arenas.at(a).name + ": " + to_string(p));
    }

  const BenchmarkResults results = run_benchmark(base, suite.value, contenders);
  const BenchmarkSummary summary = summarize(results);
  if (args.has("json")) {
    std::ofstream out(args.str("json", ""));
    nlohmann::json doc = jobs::benchmark_json(results, summary);
    doc["suite"] = config::suite_to_json(suite.value);
    if (!genome_path.empty()) doc["genome"] = genome_path;
    if (!compare.empty()) doc["enki_ir"] = enki_ir_name(enki_ir);
    doc["localisation"] = localisation_name(base.sim.localisation.mode);
    if (args.has("connectivity")) doc["connectivity"] = connectivity_mode_name(layer.mode);
    out << doc.dump(1) << "\n";
    if (!out) throw std::runtime_error("cannot write " + args.str("json", ""));
  }
  if (!args.flag("quiet")) {
    // (without --connectivity a genome runs as evolved, every baseline bare)
    std::string layers = connectivity_mode_name(layer.mode);
    if (!args.has("connectivity") && !genome_path.empty())
      layers = std::string(connectivity_mode_name(base.connectivity.mode)) +
               " (genome), none (baselines)";
    std::printf(
        "suite %s: %d arenas x %zu seeds, %d robots, %d steps, localisation %s, connectivity %s\n",
        suite.value.name.c_str(), suite.value.arenas.size(), suite.value.seeds.size(),
        suite.value.robots, suite.value.steps, localisation_name(base.sim.localisation.mode),
        layers.c_str());
    std::fputs(jobs::benchmark_text(results, summary).c_str(), stdout);
  }
  if (args.has("plots")) {
    // coverage over time and coverage against connected fraction, as PNGs
    const std::string dir = args.str("plots", "");
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw std::runtime_error("--plots: cannot make " + dir + ": " + ec.message());
    std::string error;
    auto gl = render::GlRenderer::create(error);
    if (!gl) throw std::runtime_error("--plots: " + error);
    render::PlotOptions o;
    o.width_px = 1000;
    o.height_px = 600;
    const std::pair<const char*, render::Chart> charts[] = {
        {"coverage_over_time.png", render::coverage_over_time_chart(results)},
        {"coverage_vs_connected.png", render::coverage_against_connected_chart(results)}};
    for (const auto& [name, chart] : charts) {
      const std::string path = (std::filesystem::path(dir) / name).string();
      const std::string bytes = render::encode_png(gl->chart(chart, o));
      std::ofstream f(path, std::ios::binary);
      f << bytes;
      if (!f) throw std::runtime_error("--plots: cannot write " + path);
      if (!args.flag("quiet")) std::printf("wrote %s (%zu bytes)\n", path.c_str(), bytes.size());
    }
  }
  if (summary.total_failed_runs() > 0) {
    std::fprintf(stderr, "error: %d runs of the benchmark failed: it is not a result\n",
                 summary.total_failed_runs());
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace swarm::cli
