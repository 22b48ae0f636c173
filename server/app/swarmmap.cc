// `swarmmap`: runs the engine headless from the command line.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "app/args.h"
#include "cli/commands.h"
#include "config/arena_json.h"
#include "config/genome_json.h"

namespace swarm::cli {
namespace {

const char* kUsage =
    "usage: swarmmap COMMAND [OPTIONS]\n"
    "\n"
    "commands:\n"
    "  simulate --arena NAME|FILE --robots N --controller constant|braitenberg|random\n"
    "           [--wheels L,R] [--steps K] [--seed S] [--rab on|off] [--rab-range M]\n"
    "           [--wheel-noise F] [--ir-noise F] --out DIR\n"
    "      run one swarm; writes DIR/trajectories.csv and DIR/summary.json\n"
    "  bench [--robots 4,20,100] [--rab on|off] [--mapping on|off [--map-inputs SECTORS\n"
    "        [--map-radius M]]] [--seconds S | --steps K]\n"
    "        [--runs R] [--json]\n"
    "      robot-steps per second on the bench arena, one thread\n"
    "      (any bench: --simd scalar|sse2|avx2 runs the IR kernels at that level, at most the\n"
    "      CPU's; every level gives the same results)\n"
    "  bench --compare enki [--robots 4,20,100,1000] [--seconds S | --steps K] [--runs R]\n"
    "        [--json]\n"
    "      the same workload in Enki and in ours, interleaved in one run, and the ratio\n"
    "  bench --generation JOB.json [--generations G] [--threads N] [--runs R] [--json]\n"
    "        [--compare enki [--seconds S]]\n"
    "        [--evaluator mpi [--mpi-batch N] [--sleep-ms MS]]\n"
    "      time generations 0..G-1 of an evolving job on all cores; under mpirun with\n"
    "      --evaluator mpi on the worker ranks (--threads each), with the bytes per genome, the\n"
    "      coordinator's CPU and the workers' busy share; --sleep-ms: workers sleep MS per\n"
    "      genome instead of evaluating (to study scheduling at scale); --compare enki\n"
    "      [--seconds S]: after each generation Enki runs the bench workload (N = 4, one\n"
    "      thread, S s, default 2), and each generation's rate is given as a ratio to it\n"
    "  bench --http URL [--paths /healthz,/v1/jobs] [--rate R] [--seconds S] [--connections C]\n"
    "      a fixed-rate GET load on a running swarmmapd: latency quantiles from each request's\n"
    "      scheduled time, statuses, listen overflows (exit 1 if any answer was not 2xx)\n"
    "  validate FILE [FILE...] [--as job|arena|genome|suite|robot-model|server-config|\n"
    "                              replay-request]\n"
    "      check job files (or another kind); exit 2 listing every problem by path\n"
    "  schema job|arena|genome|suite|server-config|robot-model|replay-request [--markdown]\n"
    "      a kind's JSON Schema, made from its field table or reader (as /v1/schemas/KIND.json\n"
    "      serves it), or its field table in the docs (file-formats.md, operations.md)\n"
    "  evolve JOB.json --out DIR [--threads N] [--seed S] [--generations G] [--quiet]\n"
    "         [--dds] [--dds-domain N] [--dds-config URI] [--evaluator threads|mpi]\n"
    "         [--mpi-batch N]\n"
    "      evolve a controller; writes job.json, generations.csv, best_genome.json,\n"
    "      best_map.png, best_metrics.json (JOB may be a preset: report, coverage, quick,\n"
    "      explore, explore_ga, explore_map, explore_nsga2, explore_tether, swarm100);\n"
    "      with --dds also publishes progress and maps as swarmmapd does; under\n"
    "      mpirun -np K with --evaluator mpi, ranks 1..K-1 evaluate (--threads each) and rank 0\n"
    "      writes the outputs and mpi_stats.json, bit-identical to the thread pool\n"
    "  replay GENOME.json|--controller BASELINE --arena NAME|FILE [--robots N]\n"
    "         [--steps K] [--seeds S1,S2,...] [--engine ours|enki [--enki-ir distance|value]]\n"
    "         [--localisation ground_truth|odometry|odometry_rab]\n"
    "         [--connectivity none|tether|k_nearest|JSON]\n"
    "         [--from-step K [--then GENOME|BASELINE] [--branches N]] --out DIR\n"
    "      run a genome (or a baseline) on several seeds; maps, trajectories, metrics;\n"
    "      --engine enki moves the robots and senses IR in Enki (libenki-dev), the rest ours;\n"
    "      --localisation: the poses the robots map from (default: the job's);\n"
    "      --from-step K: branches from each run's state at step K (seed_S/branch_B/): other\n"
    "      controllers from K on (--then), or N draws of the noise after K (--branches)\n"
    "  benchmark GENOME.json|--controller BASELINE [--suite NAME|FILE]\n"
    "            [--baselines B1,B2,...] [--job PRESET] [--json FILE]\n"
    "            [--compare enki [--enki-ir distance|value]] [--localisation MODE]\n"
    "            [--connectivity none|tether|k_nearest|JSON]\n"
    "      the held-out benchmark (default suite: heldout; others: heldout8, heldout16,\n"
    "      validation, validation_floors, validation8, validation16): per arena and overall\n"
    "      mean +- std of coverage, occupied recall, connected fraction, coverage while\n"
    "      connected, LCN (mean, final), overlap rate, T50/T90, and exact paired tests\n"
    "      (Wilcoxon signed-rank, sign) against each baseline (default braitenberg, random,\n"
    "      cohesive); --compare enki adds the controller run in Enki and tests the gap;\n"
    "      --connectivity runs every contender under that connectivity layer (default: the\n"
    "      genome as evolved, the baselines bare) and adds the layer's share of steps\n"
    "      BASELINE: braitenberg, random, cohesive, frontier, frontier_connected,\n"
    "                frontier_tethered\n"
    "  sub --topic progress|map|poses|ros-progress|ros-map|ros-poses [--job ID] [--once]\n"
    "      [--count N] [--until-done] [--generation N] [--png FILE] [--json FILE]\n"
    "      [--timeout S] [--domain N] [--dds-config URI] [--quiet]\n"
    "      receive a DDS topic; exit 0 with what was asked, 3 on timeout\n"
    "  render map MAP.json [--arena NAME|FILE] [--trajectories CSV] [--size PX]\n"
    "         [--overlay on|off] --out PNG\n"
    "  render fitness generations.csv [--width W] [--height H] --out PNG\n"
    "  render arena NAME|FILE [--robots N] [--seed S] [--width W] [--height H] --out PNG\n"
    "      the server's images from result files (off-screen OpenGL, OSMesa)\n"
    "  arenas [NAME|FILE]\n"
    "      list the built-in arenas, or validate one and print its resolved JSON\n"
    "  genomes [NAME]\n"
    "      list the shipped genomes (configs/genomes), or print one; a NAME works wherever\n"
    "      a GENOME.json does (replay, benchmark)\n"
    "  diverge A B [--tolerance-m M] [--tolerance-rad R] [--json]\n"
    "      two runs' trajectories.csv (or the directories holding them): the first step whose\n"
    "      poses or IR readings differ and the largest pose differences; exit 0 when they\n"
    "      have the same steps and every pose is within the tolerances (default 0: the same\n"
    "      poses), 1 when not\n"
    "  export GENOME.json|NAME --target epuck2 --out DIR\n"
    "      the genome as a C99 module for the e-puck2's main processor (float32, no heap):\n"
    "      swarm_controller.{h,c}, a ChibiOS main_example.c and README.md\n"
    "  archive ARCHIVE.json [--front [--descriptors A,B] --out DIR]\n"
    "          [--pick 'A>=x,B<y' [--maximise C] [--out FILE]]\n"
    "          [--validate S1,S2 [--seeds N] [--threads T]]\n"
    "      a MAP-Elites archive (evolve of a map_elites job): its cells; the Pareto front of\n"
    "      two descriptors (default coverage, connected_fraction) as genome files; or the one\n"
    "      cell meeting the conditions with the highest C (a descriptor or quality); with\n"
    "      --validate, chosen on every elite run again on those suites (validation.csv)\n"
    "  calibrate FILE.csv --out MODEL.json [--name NAME]\n"
    "      re-fit the IR table and the R&B range from measured pairs (kind,distance_m,reading)\n"
    "      into a robot-model file a job names with \"robot_model\"\n"
    "  help\n"
    "\n"
    "exit codes: 0 ok, 1 failure while running, 2 bad arguments or input, 3 sub timed out\n";

int arenas(const std::vector<std::string>& args) {
  if (args.size() > 1) throw UsageError("arenas takes at most one NAME or FILE");
  if (args.empty()) {
    for (const auto& f : config::builtin_arena_files()) {
      auto a = config::parse_arena(f.text);
      const size_t n = a.value.obstacles.size();
      std::printf("%-16s %5.2f x %4.2f m, %zu %s\n", f.name.c_str(),
                  a.value.x_max_m - a.value.x_min_m, a.value.y_max_m - a.value.y_min_m, n,
                  n == 1 ? "obstacle" : "obstacles");
    }
    return kExitOk;
  }
  auto a = config::load_arena(args[0]);
  if (!a.ok()) {
    std::string msg;
    for (const auto& p : a.problems) msg += (msg.empty() ? "" : "\n  ") + to_string(p);
    throw UsageError(msg);
  }
  std::printf("%s\n", config::arena_to_json(a.value).dump(2).c_str());
  return kExitOk;
}

int genomes(const std::vector<std::string>& args) {
  if (args.size() > 1) throw UsageError("genomes takes at most one NAME");
  if (args.empty()) {
    for (const auto& name : config::builtin_genome_names()) {
      auto g = config::load_builtin_genome(name);
      if (!g.ok()) continue;
      const NetworkShape& n = g.value.job.network;
      const std::vector<int>& sizes = g.value.job.robot_counts;
      const std::string robots =
          sizes.empty() ? std::to_string(g.value.job.sim.robots)
                        : std::to_string(*std::min_element(sizes.begin(), sizes.end())) + "-" +
                              std::to_string(g.value.job.sim.robots);
      const std::string inputs = std::string(" (IR") + (n.rab_inputs ? " + R&B" : "") +
                                 (n.map.sectors > 0 ? " + map" : "") + ")";
      std::printf("%-12s %-12s fitness %.4f (%s)  %s %d-%d-%d%s  %s robots  gen %d, seed %llu\n",
                  name.c_str(), g.value.job.name.c_str(), g.value.fitness,
                  fitness_name(g.value.job.fitness.kind), network_type_name(n.type), n.inputs,
                  n.hidden, n.outputs, inputs.c_str(), robots.c_str(), g.value.generation,
                  static_cast<unsigned long long>(g.value.job.seed));
    }
    return kExitOk;
  }
  auto g = config::load_builtin_genome(args[0]);
  if (!g.ok()) throw UsageError(to_string(g.problems.front()));
  std::printf("%s\n", config::genome_to_json(g.value).dump(2).c_str());
  return kExitOk;
}

}  // namespace

int arenas_main(const std::vector<std::string>& args) {
  return arenas(args);
}

}  // namespace swarm::cli

int main(int argc, char** argv) {
  using namespace swarm::cli;
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    return kExitUsage;
  }
  const std::string cmd = argv[1];
  const std::vector<std::string> rest(argv + 2, argv + argc);
  try {
    if (cmd == "simulate") return simulate_main(rest);
    if (cmd == "bench") return bench_main(rest);
    if (cmd == "arenas") return arenas_main(rest);
    if (cmd == "genomes") return genomes(rest);
    if (cmd == "validate") return validate_main(rest);
    if (cmd == "schema") return schema_main(rest);
    if (cmd == "evolve") return evolve_main(rest);
    if (cmd == "replay") return replay_main(rest);
    if (cmd == "diverge") return diverge_main(rest);
    if (cmd == "export") return export_main(rest);
    if (cmd == "archive") return archive_main(rest);
    if (cmd == "calibrate") return calibrate_main(rest);
    if (cmd == "benchmark") return benchmark_main(rest);
    if (cmd == "sub") return sub_main(rest);
    if (cmd == "render") return render_main(rest);
    if (cmd == "help" || cmd == "--help" || cmd == "-h") {
      std::fputs(kUsage, stdout);
      return kExitOk;
    }
    throw UsageError("unknown command '" + cmd + "'");
  } catch (const UsageError& e) {
    std::cerr << "swarmmap " << cmd << ": " << e.what() << "\n(run 'swarmmap help' for usage)\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "swarmmap " << cmd << ": error: " << e.what() << "\n";
    return kExitFailure;
  }
}
