// Tests for server/mpi and --evaluator mpi: the message format (no MPI needed), and the
// binaries under `mpirun --oversubscribe -np 3 --mca btl tcp,self` on loopback (skipped, saying so,
// only where mpirun is absent): the CLI's generations and best genome equal the thread pool's for
// any worker count and batch size; swarmmapd under mpirun serves the API and finishes a job
// with the thread pool's history; a cancel mid-generation frees the workers at once; SIGKILL of
// the whole run, or of one worker, and a restart resume with the uninterrupted history.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <regex>

#include "app/mpi_run.h"
#include "child_process.h"
#include "daemon_helpers.h"
#include "mpi/wire.h"

namespace {

using nlohmann::json;
using swarm::testing::read_file;
using swarm::testing::run_command;
using namespace swarm::testing::daemon;
using namespace swarm::mpi;

// ---- the message format ----

swarm::GenomeResult sample_result(int trials, int robots, double base) {
  swarm::GenomeResult g;
  g.fitness = base;
  g.failed_trials = 1;
  for (int t = 0; t < trials; ++t) {
    swarm::TrialResult r;
    r.fitness = base + t + 1e-17;
    r.failure = t == 0 ? swarm::TrialFailure::kEscaped : swarm::TrialFailure::kNone;
    r.mapped = t % 2 == 1;
    r.map = {0.1 * t + 1.0 / 3.0, 0.2, 0.3, 40 + t, 50};
    r.coverage_while_connected = std::nextafter(0.5, 1.0);
    r.arena = t;
    r.connected_fraction = 0.25;
    for (int k = 0; k < robots; ++k) r.path_length_m.push_back(0.01 * k + std::sqrt(2.0));
    r.health = {1, 2, 3, 4, 5e-9, 6, 7};
    g.trials.push_back(r);
  }
  return g;
}

void expect_same_bits(double a, double b) {
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << a << " " << b;
}

TEST(MpiWire, ResultsRoundTripBitForBit) {
  ResultsMessage m;
  m.batch_id = 1ull << 40;
  m.indices = {7, 3};
  m.results = {sample_result(3, 4, 0.125), sample_result(1, 2, -0.0)};
  m.eval_s = {0.5, 1e-3};
  const auto back = decode_results(encode(m));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->batch_id, m.batch_id);
  EXPECT_EQ(back->indices, m.indices);
  ASSERT_EQ(back->results.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    const auto& a = m.results[k];
    const auto& b = back->results[k];
    expect_same_bits(a.fitness, b.fitness);
    EXPECT_EQ(a.failed_trials, b.failed_trials);
    ASSERT_EQ(a.trials.size(), b.trials.size());
    for (size_t t = 0; t < a.trials.size(); ++t) {
      const auto& x = a.trials[t];
      const auto& y = b.trials[t];
      expect_same_bits(x.fitness, y.fitness);
      EXPECT_EQ(x.failure, y.failure);
      EXPECT_EQ(x.mapped, y.mapped);
      expect_same_bits(x.map.coverage, y.map.coverage);
      expect_same_bits(x.map.occupied_precision, y.map.occupied_precision);
      expect_same_bits(x.map.occupied_recall, y.map.occupied_recall);
      EXPECT_EQ(x.map.mapped_occupied, y.map.mapped_occupied);
      EXPECT_EQ(x.map.true_surface, y.map.true_surface);
      expect_same_bits(x.coverage_while_connected, y.coverage_while_connected);
      EXPECT_EQ(x.arena, y.arena);
      expect_same_bits(x.connected_fraction, y.connected_fraction);
      EXPECT_EQ(x.path_length_m, y.path_length_m);
      EXPECT_EQ(x.health.invalid_commands, y.health.invalid_commands);
      EXPECT_EQ(x.health.unresolved_contacts, y.health.unresolved_contacts);
      EXPECT_EQ(x.health.stalled_robots, y.health.stalled_robots);
      EXPECT_EQ(x.health.escaped_robots, y.health.escaped_robots);
      expect_same_bits(x.health.max_penetration_m, y.health.max_penetration_m);
      EXPECT_EQ(x.health.max_projection_passes, y.health.max_projection_passes);
      EXPECT_EQ(x.health.projection_passes, y.health.projection_passes);
    }
  }
  EXPECT_EQ(back->eval_s, m.eval_s);
}

TEST(MpiWire, BatchSpecAndHelloRoundTrip) {
  BatchMessage b;
  b.batch_id = 9;
  b.spec_id = 4;
  b.generation = 17;
  b.indices = {0, 59};
  b.genomes = {{1.0 / 3.0, -2.5, std::numeric_limits<double>::denorm_min()}, {}};
  const auto bb = decode_batch(encode(b));
  ASSERT_TRUE(bb);
  EXPECT_EQ(bb->batch_id, 9u);
  EXPECT_EQ(bb->spec_id, 4u);
  EXPECT_EQ(bb->generation, 17);
  EXPECT_EQ(bb->indices, b.indices);
  EXPECT_EQ(bb->genomes, b.genomes);
  const auto s = decode_spec(encode(SpecMessage{5, 2, R"({"seed": 1})"}));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->spec_id, 5u);
  EXPECT_EQ(s->forget_id, 2u);
  EXPECT_EQ(s->spec_json, R"({"seed": 1})");
  const auto h = decode_hello(encode(Hello{8, "node-17"}));
  ASSERT_TRUE(h);
  EXPECT_EQ(h->threads, 8);
  EXPECT_EQ(h->host, "node-17");
}

TEST(MpiWire, TruncatedExtendedOrOutOfBoundsMessagesAreRefused) {
  ResultsMessage m;
  m.batch_id = 1;
  m.indices = {2};
  m.results = {sample_result(2, 3, 0.5)};
  m.eval_s = {0.1};
  const std::string r = encode(m);
  for (size_t n = 0; n < r.size(); ++n) EXPECT_FALSE(decode_results(r.substr(0, n))) << n;
  EXPECT_FALSE(decode_results(r + "x"));
  BatchMessage b;
  b.indices = {1};
  b.genomes = {{1.0, 2.0}};
  const std::string bb = encode(b);
  for (size_t n = 0; n < bb.size(); ++n) EXPECT_FALSE(decode_batch(bb.substr(0, n))) << n;
  EXPECT_FALSE(decode_batch(bb + "x"));
  // a negative genome index, a wrong magic, a hello with no threads
  b.indices = {-1};
  EXPECT_FALSE(decode_batch(encode(b)));
  std::string wrong = bb;
  wrong[0] ^= 1;
  EXPECT_FALSE(decode_batch(wrong));
  EXPECT_FALSE(decode_hello(encode(Hello{0, "h"})));
  // results for more trials than a job may have
  m.results = {sample_result(swarm::kMaxTrials + 1, 1, 0.5)};
  EXPECT_FALSE(decode_results(encode(m)));
}

// ---- under mpirun ----

// "mpirun --oversubscribe -np N --mca btl tcp,self" on loopback only (with --allow-run-as-root
// as root), or "" when mpirun is absent. (Loopback: a run on every interface hung when Docker
// took down a bridge network during it, its ranks never answering a batch.)
std::string mpirun(int ranks) {
  const auto found = run_command("command -v mpirun");
  if (found.code != 0 || found.output.empty()) return "";
  std::string path = found.output.substr(0, found.output.find('\n'));
  return path + " --oversubscribe -np " + std::to_string(ranks) +
         " --mca btl tcp,self --mca btl_tcp_if_include lo --mca oob_tcp_if_include lo" +
         (getuid() == 0 ? " --allow-run-as-root" : "");
}

std::vector<std::string> words(const std::string& s) {
  std::vector<std::string> w;
  std::stringstream in(s);
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}

#define REQUIRE_MPIRUN()                                                                        \
  if (mpirun(3).empty())                                                                        \
  GTEST_SKIP() << "mpirun not found: the MPI evaluator is not tested here (scripts/setup-deps " \
                  "installs openmpi-bin)"

// a spec whose generations are quick (about 40 ms on 2 cores) and that keeps 2 trials per genome
std::string spec_with(int generations, const std::string& algorithm = "ga") {
  json s = json::parse(long_spec());
  s["evolution"]["generations"] = generations;
  if (algorithm != "ga")
    s["evolution"] = {{"algorithm", algorithm}, {"population", 12}, {"generations", generations}};
  return s.dump();
}

void expect_same_run(const CliRun& a, const CliRun& b) {
  EXPECT_EQ(a.rows, b.rows);
  EXPECT_EQ(a.best_genes, b.best_genes);
  EXPECT_EQ(a.best_generation, b.best_generation);
  EXPECT_EQ(a.last_front, b.last_front);
  EXPECT_EQ(a.validation_rows, b.validation_rows);
  EXPECT_EQ(a.champion_genes, b.champion_genes);
}

TEST(MpiEvolve, EqualsTheThreadPoolBitForBitForAnyWorkerCountAndBatchSize) {
  REQUIRE_MPIRUN();
  const std::string spec = spec_with(8);
  const CliRun threads = cli_evolve(spec, temp_path("mpi_threads"), "--threads 2");
  ASSERT_EQ(threads.rows.size(), 8u);
  struct Case {
    int ranks;
    std::string extra;
  };
  for (const Case& c : {Case{2, ""}, Case{3, ""}, Case{4, ""}, Case{3, "--mpi-batch 1"},
                        Case{3, "--mpi-batch 5"}}) {
    SCOPED_TRACE(std::to_string(c.ranks) + " ranks " + c.extra);
    const fs::path dir =
        temp_path("mpi_" + std::to_string(c.ranks) + "_" + std::to_string(c.extra.size()));
    const CliRun run = cli_evolve(spec, dir, "--evaluator mpi " + c.extra, mpirun(c.ranks));
    expect_same_run(run, threads);
    // the spec went once to each worker; every genome of every generation came back
    const json stats = json::parse(read_file(dir / "out" / "mpi_stats.json"));
    EXPECT_EQ(stats["workers"], c.ranks - 1);
    EXPECT_EQ(stats["specs_sent"], c.ranks - 1);
    EXPECT_EQ(stats["genomes"], 12 * 8);
    if (c.extra == "--mpi-batch 1") {
      EXPECT_EQ(stats["batches"], 12 * 8);
    }
    if (c.extra == "--mpi-batch 5") {
      EXPECT_GE(stats["batches"].get<int>(), 8 * 3);  // 12 genomes in batches of at most 5
    }
    EXPECT_GT(stats["bytes_received"].get<double>(), 0);
  }
}

TEST(MpiEvolve, PagmoAlgorithmsRunUnchangedOnTop) {
  REQUIRE_MPIRUN();
  for (const char* algorithm : {"cmaes", "nsga2"}) {
    SCOPED_TRACE(algorithm);
    const std::string spec = spec_with(6, algorithm);
    const CliRun threads =
        cli_evolve(spec, temp_path(std::string("mpi_t_") + algorithm), "--threads 2");
    const CliRun run = cli_evolve(spec, temp_path(std::string("mpi_m_") + algorithm),
                                  "--evaluator mpi", mpirun(3));
    ASSERT_EQ(run.rows.size(), 6u);
    expect_same_run(run, threads);
  }
}

TEST(MpiEvolve, ValidationScoresAndTheChampionAreTheThreadPoolsOnAnyRankCount) {
  REQUIRE_MPIRUN();
  json spec = json::parse(spec_with(6));
  spec["swarm"]["robots"] = 4;
  spec["evolution"]["validation"] = {
      {"suite", "validation_floors"}, {"every", 2}, {"top", 2}, {"seeds", 1}};
  const CliRun threads = cli_evolve(spec.dump(), temp_path("mpi_v_threads"), "--threads 2");
  ASSERT_EQ(threads.validation_rows.size(), 3u);  // generations 1, 3, 5
  for (int ranks : {2, 3}) {
    SCOPED_TRACE(std::to_string(ranks) + " ranks");
    const CliRun run = cli_evolve(spec.dump(), temp_path("mpi_v_" + std::to_string(ranks)),
                                  "--evaluator mpi", mpirun(ranks));
    expect_same_run(run, threads);
  }
}

TEST(MpiEvolve, AMapElitesArchiveIsTheThreadPoolsOnAnyRankCount) {
  // the descriptors travel with the trials (the dispersion among them): the same archive.json
  // on 1 and 2 threads and on 2 and 3 ranks
  REQUIRE_MPIRUN();
  json spec = json::parse(spec_with(6));
  spec["evolution"] = {
      {"algorithm", "map_elites"},
      {"population", 12},
      {"generations", 6},
      {"archive", {{"descriptors", {"dispersion_m", "path_length_m"}}, {"bins", {8, 8}}}}};
  const CliRun one = cli_evolve(spec.dump(), temp_path("mpi_me_1"), "--threads 1");
  const CliRun threads = cli_evolve(spec.dump(), temp_path("mpi_me_threads"), "--threads 2");
  ASSERT_FALSE(one.archive.is_null());
  EXPECT_GT(one.archive["filled"].get<int>(), 3);
  EXPECT_EQ(threads.archive, one.archive);
  for (int ranks : {2, 3}) {
    SCOPED_TRACE(std::to_string(ranks) + " ranks");
    const CliRun run = cli_evolve(spec.dump(), temp_path("mpi_me_" + std::to_string(ranks)),
                                  "--evaluator mpi", mpirun(ranks));
    expect_same_run(run, threads);
    EXPECT_EQ(run.archive, threads.archive);
  }
}

TEST(MpiEvolve, BadEvaluatorFlagsExitTwoNamingTheFlag) {
  const std::string evolve =
      swarm::testing::binary("swarmmap") + " evolve quick --out " + temp_path("mpi_bad").string();
  auto r = run_command(evolve + " --evaluator gpu");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--evaluator: must be threads or mpi"), std::string::npos) << r.output;
  r = run_command(evolve + " --mpi-batch 4");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--mpi-batch: needs --evaluator mpi"), std::string::npos) << r.output;
  // mpi without mpirun: no worker ranks (or, built without MPI, no MPI at all)
  r = run_command(evolve + " --evaluator mpi");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(swarm::app::mpi_built() ? "no worker ranks" : "this build has no MPI"),
            std::string::npos)
      << r.output;
  if (mpirun(2).empty() || !swarm::app::mpi_built()) return;
  r = run_command(evolve + " --evaluator mpi --mpi-batch 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--mpi-batch"), std::string::npos) << r.output;
  // under mpirun without --evaluator mpi every rank would run the whole job
  r = run_command(mpirun(2) + " " + evolve);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("add --evaluator mpi"), std::string::npos) << r.output;
}

TEST(MpiEvolve, BenchReportsTheWireAndTheWorkersAndCanSleepInsteadOfEvaluating) {
  REQUIRE_MPIRUN();
  const std::string bench = swarm::testing::binary("swarmmap") +
                            " bench --generation quick --generations 2 --runs 1 --json --evaluator "
                            "mpi --threads 1";
  for (const bool sleeping : {false, true}) {
    SCOPED_TRACE(sleeping ? "sleeping workers" : "evaluating workers");
    const auto r = run_command(mpirun(3) + " " + bench + (sleeping ? " --sleep-ms 5" : ""));
    ASSERT_EQ(r.code, 0) << r.output;
    // (one JSON object per generation, one per line: the first)
    const size_t at = r.output.find("{\"");
    ASSERT_NE(at, std::string::npos) << r.output;
    const json j = json::parse(r.output.substr(at, r.output.find('\n', at) - at), nullptr, false);
    ASSERT_TRUE(j.is_object()) << r.output;
    const json& m = j["mpi"];
    EXPECT_EQ(m["workers"], 2);
    EXPECT_EQ(j["threads"], 2);
    // quick: 24 genomes of 2 trials of 3 robots; each answer holds both trials
    EXPECT_GT(m["bytes_received_per_genome"].get<double>(), 2 * 3 * 8);
    EXPECT_GT(m["bytes_sent_per_genome"].get<double>(), 8.0 * 35);  // its genes at least
    const double per_genome = m["worker_eval_s_per_genome"];
    if (sleeping) {
      EXPECT_GE(per_genome, 0.005);  // what the workers reported: the sleep
      EXPECT_LT(per_genome, 0.5);
    } else {
      EXPECT_GT(per_genome, 0.0);
    }
  }
  const auto r =
      run_command(swarm::testing::binary("swarmmap") + " bench --generation quick --sleep-ms 5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--sleep-ms: needs --evaluator mpi"), std::string::npos) << r.output;
}

// swarmmapd under mpirun -np 3: rank 0 serves, 2 workers of 1 thread
class MpiDaemon : public Daemon {
 public:
  MpiDaemon(const fs::path& data, const fs::path& log, std::vector<std::string> extra = {})
      : Daemon(data, log, with_mpi(std::move(extra)), words(mpirun(3))) {}

 private:
  static std::vector<std::string> with_mpi(std::vector<std::string> extra) {
    extra.insert(extra.end(), {"--evaluator", "mpi", "--workers", "1"});
    return extra;
  }
};

// Waits until none of `pids` is alive any more (zombies count as gone); fails after 30 s.
void wait_for_exit(const std::vector<pid_t>& pids) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  for (pid_t p : pids) {
    for (;;) {
      std::ifstream stat("/proc/" + std::to_string(p) + "/stat");
      std::string line;
      std::getline(stat, line);
      const size_t close = line.rfind(')');
      if (!stat || close == std::string::npos || line[close + 2] == 'Z') break;
      if (std::chrono::steady_clock::now() > until) {
        ADD_FAILURE() << "process " << p << " still runs";
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
}

int worker_pid(const std::string& log, int rank) {
  std::smatch m;
  const std::regex line("MPI worker rank " + std::to_string(rank) + " of \\d+ on \\S+, pid (\\d+)");
  return std::regex_search(log, m, line) ? std::stoi(m[1]) : 0;
}

TEST(MpiDaemon, ServesTheApiAndFinishesAJobWithTheThreadPoolsHistory) {
  REQUIRE_MPIRUN();
  const std::string spec = spec_with(10);
  MpiDaemon d(temp_path("mpid_data"), temp_path("mpid_log"));
  const int port = d.wait_for_port(60);
  ASSERT_GT(port, 0) << d.log();
  EXPECT_NE(d.log().find("MPI: 2 worker ranks, 2 threads"), std::string::npos) << d.log();
  EXPECT_EQ(get(port, "/healthz")["status"], "ok");
  int status = 0;
  const std::string id = post(port, "/v1/jobs", spec, &status)["id"];
  ASSERT_EQ(status, 201);
  wait_until(port, id, [](const json& j) { return j["state"] == "SUCCEEDED"; });
  expect_same_history(port, id, cli_evolve(spec, temp_path("mpid_cli")));
  // /metrics counts what the workers did: 10 generations of 12 genomes, the spec once each
  httplib::Client c("127.0.0.1", port);
  auto m = c.Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_NE(m->body.find("swarmmap_mpi_workers 2\n"), std::string::npos) << m->body;
  EXPECT_NE(m->body.find("swarmmap_mpi_genomes_total 120\n"), std::string::npos) << m->body;
  EXPECT_NE(m->body.find("swarmmap_mpi_specs_sent_total 2\n"), std::string::npos) << m->body;
  // SIGTERM to rank 0 (the rank that is not a worker) stops the workers too, and every rank
  // ends cleanly: mpirun exits 0
  pid_t rank0 = 0;
  for (pid_t p : swarm::testing::descendants(d.pid()))
    if (p != worker_pid(d.log(), 1) && p != worker_pid(d.log(), 2) &&
        read_file("/proc/" + std::to_string(p) + "/cmdline").find("swarmmapd") != std::string::npos)
      rank0 = p;
  ASSERT_GT(rank0, 0) << d.log();
  ::kill(rank0, SIGTERM);
  EXPECT_EQ(d.exit_code(60), 0) << d.log();
  EXPECT_NE(d.log().find("swarmmapd: stopped"), std::string::npos) << d.log();
}

TEST(MpiDaemon, TwoRunningJobsShareTheWorkersEachWithItsOwnHistory) {
  REQUIRE_MPIRUN();
  const std::string a = long_spec();  // 60 generations: still running when b starts
  json b = json::parse(spec_with(8, "cmaes"));
  b["seed"] = 12;
  MpiDaemon d(temp_path("mpi2_data"), temp_path("mpi2_log"), {"--max-running-jobs", "2"});
  const int port = d.wait_for_port(60);
  ASSERT_GT(port, 0) << d.log();
  int status = 0;
  const std::string id_a = post(port, "/v1/jobs", a, &status)["id"];
  ASSERT_EQ(status, 201);
  const std::string id_b = post(port, "/v1/jobs", b.dump(), &status)["id"];
  ASSERT_EQ(status, 201);
  // both run at once: b does not wait in the queue for a to end
  wait_until(port, id_b, [](const json& j) { return j["state"] != "QUEUED"; });
  EXPECT_EQ(get(port, "/v1/jobs/" + id_a)["state"], "RUNNING");
  for (const std::string& id : {id_a, id_b})
    wait_until(port, id, [](const json& j) { return j["state"] == "SUCCEEDED"; });
  expect_same_history(port, id_a, cli_evolve(a, temp_path("mpi2_cli_a")));
  expect_same_history(port, id_b, cli_evolve(b.dump(), temp_path("mpi2_cli_b")));
}

TEST(MpiDaemon, ACancelMidGenerationFreesTheWorkersAtOnce) {
  REQUIRE_MPIRUN();
  // generations of several seconds: 8 genomes of one 40000-step trial on 2 worker threads
  json slow = json::parse(long_spec());
  slow["evolution"] = {{"population", 8}, {"elite", 2}, {"generations", 50}};
  slow["evaluation"] = {{"trials", 1}, {"steps", 40000}};
  const std::string next = spec_with(6);
  MpiDaemon d(temp_path("mpic_data"), temp_path("mpic_log"));
  const int port = d.wait_for_port(60);
  ASSERT_GT(port, 0) << d.log();
  int status = 0;
  const std::string id = post(port, "/v1/jobs", slow.dump(), &status)["id"];
  ASSERT_EQ(status, 201);
  const std::string id2 = post(port, "/v1/jobs", next, &status)["id"];
  ASSERT_EQ(status, 201);
  // generation 1 has just begun when generation 0 is committed
  wait_until(port, id, [](const json& j) { return j["generation"] >= 1; });
  post(port, "/v1/jobs/" + id + ":cancel", "{}", &status);
  ASSERT_EQ(status, 200);
  // the next job runs as soon as the runner is free, before the cancelled generation's batches
  // have come back (the runner waits for no batch): when it has started, rank 0 has the
  // results of generation 0's 8 genomes and not yet those of all 8 of generation 1
  wait_until(port, id2, [](const json& j) { return j["state"] != "QUEUED"; });
  httplib::Client c("127.0.0.1", port);
  const auto m = c.Get("/metrics");
  ASSERT_TRUE(m);
  const std::string key = "\nswarmmap_mpi_genomes_total ";
  const size_t at = m->body.find(key);
  ASSERT_NE(at, std::string::npos) << m->body;
  const long answered = std::stol(m->body.substr(at + key.size()));
  EXPECT_GE(answered, 8);
  EXPECT_LT(answered, 16);
  const json gens = get(port, "/v1/jobs/" + id + "/generations?page_size=10");
  ASSERT_GE(gens["generations"].size(), 1u);
  const json j = get(port, "/v1/jobs/" + id);
  EXPECT_EQ(j["state"], "CANCELLED");
  EXPECT_EQ(j["generation"], gens["generations"].size());  // the cancelled generation dropped
  // the dropped batches' late results do not leak into the next job
  wait_until(port, id2, [](const json& j) { return j["state"] == "SUCCEEDED"; });
  expect_same_history(port, id2, cli_evolve(next, temp_path("mpic_cli")));
  // SIGTERM to mpirun (as a user or Slurm sends it) reaches every rank: the workers wait, rank 0
  // stops them and every rank ends cleanly (mpirun itself exits non-zero when signalled)
  d.signal(SIGTERM);
  EXPECT_GE(d.exit_code(60), 0) << d.log();
  EXPECT_NE(d.log().find("swarmmapd: stopped"), std::string::npos) << d.log();
  EXPECT_EQ(d.log().find("did not answer the stop"), std::string::npos) << d.log();
}

TEST(MpiDaemon, SigkillOfTheWholeRunAndARestartGiveTheUninterruptedHistory) {
  REQUIRE_MPIRUN();
  const std::string spec = long_spec();
  const fs::path data = temp_path("mpik_data");
  std::string id;
  int killed_at = 0;
  {
    MpiDaemon d(data, temp_path("mpik_log1"));
    const int port = d.wait_for_port(60);
    ASSERT_GT(port, 0) << d.log();
    int status = 0;
    id = post(port, "/v1/jobs", spec, &status)["id"];
    ASSERT_EQ(status, 201);
    killed_at =
        wait_until(port, id, [](const json& j) { return j["generation"] >= 3; })["generation"];
    const std::vector<pid_t> ranks = swarm::testing::descendants(d.pid());
    ASSERT_GE(ranks.size(), 3u);
    d.signal_tree(SIGKILL);  // mpirun and every rank
    EXPECT_EQ(d.exit_code(10), 128 + SIGKILL);
    // (the ranks are not mpirun's to reap: wait until they are gone)
    wait_for_exit(ranks);
  }
  MpiDaemon d(data, temp_path("mpik_log2"));
  const int port = d.wait_for_port(60);
  ASSERT_GT(port, 0) << d.log();
  const json resumed = get(port, "/v1/jobs/" + id);
  ASSERT_LT(resumed["generation"].get<int>(), 60) << "the job ended before the kill";
  EXPECT_GE(resumed["generation"].get<int>(), killed_at);
  wait_until(port, id, [](const json& j) { return j["state"] == "SUCCEEDED"; });
  expect_same_history(port, id, cli_evolve(spec, temp_path("mpik_cli")));
}

TEST(MpiDaemon, AWorkerThatDiesEndsTheRunSayingSoAndARestartResumes) {
  REQUIRE_MPIRUN();
  const std::string spec = long_spec();
  const fs::path data = temp_path("mpiw_data");
  std::string id;
  {
    MpiDaemon d(data, temp_path("mpiw_log1"));
    const int port = d.wait_for_port(60);
    ASSERT_GT(port, 0) << d.log();
    const int pid = worker_pid(d.log(), 1);
    ASSERT_GT(pid, 0) << d.log();
    int status = 0;
    id = post(port, "/v1/jobs", spec, &status)["id"];
    ASSERT_EQ(status, 201);
    wait_until(port, id, [](const json& j) { return j["generation"] >= 3; });
    const std::vector<pid_t> ranks = swarm::testing::descendants(d.pid());
    ::kill(pid, SIGKILL);
    // Open MPI ends the run: rank 0 gets SIGTERM, checkpoints and says why it may have come
    const int code = d.exit_code(60);
    EXPECT_GT(code, 0) << d.log();
    EXPECT_NE(d.log().find("rank 1"), std::string::npos) << d.log();
    EXPECT_NE(d.log().find("exited on signal 9"), std::string::npos) << d.log();
    // (mpirun can end before rank 0 has: the restart would find the data directory locked)
    wait_for_exit(ranks);
  }
  MpiDaemon d(data, temp_path("mpiw_log2"));
  const int port = d.wait_for_port(60);
  ASSERT_GT(port, 0) << d.log();
  wait_until(port, id, [](const json& j) { return j["state"] == "SUCCEEDED"; });
  expect_same_history(port, id, cli_evolve(spec, temp_path("mpiw_cli")));
}

}  // namespace
