// `swarmmap validate` and `swarmmap evolve`.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/args.h"
#include "app/mpi_run.h"
#include "cli/commands.h"
#include "cli/map_picture.h"
#include "config/archive_json.h"
#include "config/genome_json.h"
#include "config/job_json.h"
#include "config/map_json.h"
#include "dds/best_map.h"
#include "dds/publisher.h"
#include "jobs/generation_loop.h"
#include "jobs/results.h"
#include "jobs/thread_pool_evaluator.h"
#include "render/map_scene.h"
#include "swarm/evolution.h"

namespace swarm::cli {

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_sigint(int) {
  g_stop.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the process at once
}

std::string problems_text(const Problems& problems) {
  std::string msg;
  for (const auto& p : problems) msg += "\n  " + to_string(p);
  return msg;
}

Experiment load_or_usage(const std::string& arg) {
  auto job = config::load_job(arg);
  if (!job.ok()) throw UsageError(arg + ":" + problems_text(job.problems));
  return job.value;
}

// Writes through a temporary file and a rename, so a stop never leaves a half-written file.
void write_atomically(const std::filesystem::path& file, const std::string& text) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, file);
}

std::string format_eta(double s) {
  if (!(s >= 0) || s > 1e7) return "?";
  char buf[32];
  const int t = static_cast<int>(s + 0.5);
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%dh%02dm", t / 3600, (t / 60) % 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%dm%02ds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%ds", t);
  return buf;
}

}  // namespace

int evolve_main(const std::vector<std::string>& argv) {
  if (argv.empty() || argv[0].rfind("--", 0) == 0)
    throw UsageError(
        "usage: swarmmap evolve JOB.json --out DIR [--threads N] [--seed S] "
        "[--generations G] [--evaluator threads|mpi [--mpi-batch N]]");
  std::vector<std::string> with_value = {"out",         "threads",    "seed",
                                         "generations", "dds-domain", "dds-config"};
  with_value.insert(with_value.end(), app::kEvaluatorOptions.begin(), app::kEvaluatorOptions.end());
  const Args args(std::vector<std::string>(argv.begin() + 1, argv.end()), with_value,
                  {"quiet", "dds"});
  // with --evaluator mpi: the threads of each worker rank
  const int threads = static_cast<int>(args.integer("threads", 0, 0, 256));
  // Every rank of an MPI run gets here with the same arguments. The workers serve rank 0 and
  // read nothing else: the job file need only be on rank 0's machine (its spec travels).
  app::MpiRun mpi(args);
  if (mpi.worker()) return mpi.serve(threads);
  Experiment e = load_or_usage(argv[0]);
  e.seed = args.u64("seed", e.seed);
  e.generations = static_cast<int>(args.integer("generations", e.generations, 1, kMaxGenerations));
  const bool quiet = args.flag("quiet");
  const std::filesystem::path dir(args.required("out"));
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw UsageError("--out: cannot create directory '" + dir.string() + "'");

  write_atomically(dir / "job.json", config::job_to_json(e).dump(2) + "\n");
  std::ofstream csv(dir / "generations.csv", std::ios::binary | std::ios::trunc);
  csv << "generation,best,mean,worst,std,wall_s\n";
  csv.flush();
  // NSGA-II: every generation's front, and the latest one's genomes to replay
  const bool nsga2 = e.optimizer.algorithm == Algorithm::kNsga2;
  std::ofstream pareto;
  if (nsga2) {
    pareto.open(dir / "pareto.csv", std::ios::binary | std::ios::trunc);
    pareto << "generation,index,coverage,connected_fraction,fitness\n";
  }

  // --dds: the same topics as swarmmapd, as job "cli-<spec hash>"
  std::unique_ptr<dds::Publisher> publisher;
  const std::string job_id = "cli-" + config::spec_hash(e);
  if (args.flag("dds") || args.has("dds-domain") || args.has("dds-config")) {
    dds::DdsOptions o;
    o.domain_id = static_cast<int>(args.integer("dds-domain", 0, 0, dds::kMaxDomainId));
    o.config_uri = args.str("dds-config", "");
    std::string error;
    publisher = dds::Publisher::create(o, error);
    if (!publisher) throw std::runtime_error("DDS: " + error);
    std::printf("DDS: publishing job %s on domain %d\n", job_id.c_str(), o.domain_id);
  }
  // MAP-Elites: the archive, rebuilt from each generation's changes, written as archive.json
  std::optional<Archive> archive;
  if (e.archive) archive.emplace(*e.archive);
  std::optional<ValidationCandidate> champion;  // evolution.validation's, so far
  int champion_generation = 0;
  auto progress = [&](const char* state, const GenerationStats* s, double best_so_far,
                      double evals_per_s) {
    if (!publisher) return;
    dds::ProgressSample p;
    p.job_id = job_id;
    p.name = e.name;
    p.state = state;
    p.generation = s ? s->generation + 1 : 0;
    p.generations = e.generations;
    if (s) p.best = s->best, p.mean = s->mean, p.worst = s->worst;
    p.best_so_far = best_so_far;
    p.evaluations_per_second = evals_per_s;
    if (champion) {
      p.champion_generation = champion_generation;
      p.champion_score = champion->score;
      p.champion_connected_fraction = champion->connected;
    }
    if (archive) p.qd_score = archive->qd_score(), p.filled_share = archive->filled_share();
    publisher->publish(p);
  };
  progress("RUNNING", nullptr, 0.0, 0.0);

  const double evals_per_gen = static_cast<double>(e.ga.population) * e.trials;
  double best_ever = -1.0;
  std::ofstream vcsv;
  if (e.validation) {
    vcsv.open(dir / "validation.csv");
    vcsv << "generation,candidate,score,connected_fraction,eligible\n";
  }
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  // what `evolve` does with each generation: a CSV row, the best genome's files when it
  // improved, DDS samples, a console line
  jobs::CallbackSink sink([&](const GenerationResult& r) {
    const GenerationStats& s = r.stats;
    const double wall = r.wall_s;
    const double total = std::chrono::duration<double>(clock::now() - start).count();
    csv << s.generation << ',' << format_double(s.best) << ',' << format_double(s.mean) << ','
        << format_double(s.worst) << ',' << format_double(s.std) << ',' << format_double(wall)
        << '\n';
    csv.flush();
    if (!csv) throw std::runtime_error("cannot write generations.csv");
    if (nsga2) {
      nlohmann::json genomes = nlohmann::json::array();
      for (const FrontPoint& p : s.front) {
        pareto << s.generation << ',' << p.index << ',' << format_double(p.coverage) << ','
               << format_double(p.connected_fraction) << ',' << format_double(p.fitness) << '\n';
        genomes.push_back({{"coverage", p.coverage},
                           {"connected_fraction", p.connected_fraction},
                           {"genome", config::genome_to_json(
                                          {e, p.genes, p.fitness, s.generation, p.index, {}})}});
      }
      pareto.flush();
      if (!pareto) throw std::runtime_error("cannot write pareto.csv");
      write_atomically(
          dir / "pareto_front.json",
          nlohmann::json{{"generation", s.generation}, {"front", genomes}}.dump(2) + "\n");
    }
    if (!r.reproduced)
      std::fprintf(stderr,
                   "warning: generation %d: the recorded best trial did not reproduce its "
                   "evaluated fitness (nondeterminism)\n",
                   s.generation);
    if (s.best > best_ever) {
      best_ever = s.best;
      config::GenomeFile g{e, s.best_genome, s.best, s.generation, s.best_index, {}};
      g.provenance = {
          {"made_by", "swarmmap evolve " + argv[0] + " --seed " + std::to_string(e.seed) +
                          " --generations " + std::to_string(e.generations)},
          {"generations", e.generations},
          {"chosen", "the best training fitness of any generation so far"},
          {"engine_version", config::kEngineVersion}};
      write_atomically(dir / "best_genome.json", config::genome_to_json(g).dump(2) + "\n");
      nlohmann::json m = jobs::genome_metrics_json(s.best_result);
      m["generation"] = s.generation;
      m["index"] = s.best_index;
      write_atomically(dir / "best_metrics.json", m.dump(2) + "\n");
      // the best genome's map: its first trial, as the generation recorded it
      const OccupancyGrid& grid = r.best_trial.grid;
      // (drawn as the server's map.png of this generation)
      write_map_picture(
          dir / "best_map.png",
          render::recorded_trial_scene(
              r.best_trial, trial_arena_spec(e, r.best_trial.generation, r.best_trial.trial),
              e.sim.epuck.body_radius_m));
      write_atomically(dir / "best_map.json", config::map_to_json(grid).dump() + "\n");
    }
    if (r.validation) {
      // the champion: the best validated candidate so far (an earlier one wins ties)
      const ValidationCandidate& c = r.validation->champion();
      if (!champion || beats(c, s.generation, *champion, champion_generation)) {
        champion = c;
        champion_generation = s.generation;
        config::GenomeFile g{
            e, c.genes, std::isnan(c.fitness) ? 0.0 : c.fitness, s.generation, std::max(0, c.index),
            {}};
        g.provenance = jobs::champion_provenance(*e.validation, s.generation, c.index, c.score,
                                                 c.connected, c.eligible);
        g.provenance["made_by"] = "swarmmap evolve " + argv[0] + " --seed " +
                                  std::to_string(e.seed) + " --generations " +
                                  std::to_string(e.generations);
        g.provenance["generations"] = e.generations;
        g.provenance["engine_version"] = config::kEngineVersion;
        write_atomically(dir / "champion_genome.json", config::genome_to_json(g).dump(2) + "\n");
      }
      vcsv << s.generation << ',' << c.index << ',' << format_double(c.score) << ','
           << format_double(c.connected) << ',' << (c.eligible ? 1 : 0) << '\n';
      vcsv.flush();
      if (!vcsv) throw std::runtime_error("cannot write validation.csv");
      if (!quiet)
        std::printf("gen %4d validation: best candidate %d, cwc %.4f, connected %.3f%s\n",
                    s.generation, c.index, c.score, c.connected,
                    champion_generation == s.generation ? "  (new champion)" : "");
    }
    if (archive && s.archive) {
      archive->apply(s.archive->changes);
      write_atomically(dir / "archive.json",
                       config::archive_file_json(e, *archive, s.generation).dump() + "\n");
      if (!quiet)
        std::printf("gen %4d archive: %zu of %d cells (%.1f%%), qd-score %.4f, %zu changed\n",
                    s.generation, archive->cells().size(), archive->cell_count(),
                    100.0 * archive->filled_share(), archive->qd_score(),
                    s.archive->changes.size());
    }
    if (publisher) {
      progress("RUNNING", &s, std::max(best_ever, s.best), evals_per_gen / wall);
      dds::publish_best_map(*publisher, job_id, r);
    }
    if (!quiet) {
      const int done = s.generation + 1;
      const double eta = total / done * (e.generations - done);
      std::printf(
          "gen %4d [%d/%d]  best %.5f  mean %.5f  worst %.5f  %.0f evals/s  ETA %s%s\n",
          s.generation, done, e.generations, s.best, s.mean, s.worst, evals_per_gen / wall,
          format_eta(eta).c_str(),
          s.failed_genomes ? ("  (" + std::to_string(s.failed_genomes) + " failed)").c_str() : "");
      std::fflush(stdout);
    }
  });

  std::unique_ptr<Evaluator> evaluator;
  if (mpi.mpi()) {
    evaluator = mpi.evaluator(nullptr);  // (Ctrl-C ends after the generation, as with threads)
    std::printf("MPI: evaluating on %s\n", mpi.describe().c_str());
  } else {
    evaluator = std::make_unique<jobs::ThreadPoolEvaluator>(threads);
  }
  Evolution evo(e);
  g_stop = false;
  std::signal(SIGINT, on_sigint);
  const auto evolve_start = clock::now();
  jobs::run_generations(evo, *evaluator, g_stop, sink);
  std::signal(SIGINT, SIG_DFL);
  if (mpi.mpi()) {
    // the figures of the MPI run (README: distributed evaluation)
    const mpi::CoordinatorStats s = mpi.stats();
    const double wall = std::chrono::duration<double>(clock::now() - evolve_start).count();
    const double genomes = std::max<double>(1.0, static_cast<double>(s.genomes));
    const int gens = std::max(1, evo.generation());
    std::printf(
        "MPI: %llu genomes in %llu batches, %.0f B sent and %.0f B received per genome (%llu "
        "specs sent), coordinator thread CPU %.3f ms per generation, workers busy %.1f%%\n",
        static_cast<unsigned long long>(s.genomes), static_cast<unsigned long long>(s.batches),
        static_cast<double>(s.bytes_sent) / genomes,
        static_cast<double>(s.bytes_received) / genomes,
        static_cast<unsigned long long>(s.specs_sent), 1e3 * s.thread_cpu_s / gens,
        wall > 0 ? 100.0 * s.busy_s / (wall * s.worker_threads) : 0.0);
    write_atomically(dir / "mpi_stats.json",
                     nlohmann::json{{"workers", s.workers},
                                    {"worker_threads", s.worker_threads},
                                    {"generations", evo.generation()},
                                    {"genomes", s.genomes},
                                    {"batches", s.batches},
                                    {"specs_sent", s.specs_sent},
                                    {"bytes_sent", s.bytes_sent},
                                    {"bytes_received", s.bytes_received},
                                    {"worker_busy_s", s.busy_s},
                                    {"coordinator_thread_cpu_s", s.thread_cpu_s},
                                    {"wall_s", wall}}
                             .dump(2) +
                         "\n");
  }
  if (g_stop) std::printf("stopped after generation %d (Ctrl-C)\n", evo.generation() - 1);
  if (publisher) {
    dds::ProgressSample p;
    p.job_id = job_id;
    p.name = e.name;
    p.state = evo.done() ? "SUCCEEDED" : "CANCELLED";
    p.generation = evo.generation();
    p.generations = e.generations;
    p.best_so_far = best_ever;
    if (archive) p.qd_score = archive->qd_score(), p.filled_share = archive->filled_share();
    publisher->publish(p);
    // let subscribers get the last samples before the writers go away with the process
    publisher->wait_for_acks(2.0);
  }
  std::printf(
      "outputs in %s: job.json generations.csv best_genome.json best_map.png "
      "best_metrics.json%s%s\n",
      dir.c_str(), nsga2 ? " pareto.csv pareto_front.json" : "",
      e.validation ? " validation.csv champion_genome.json (the job's result)" : "");
  return kExitOk;
}

}  // namespace swarm::cli
