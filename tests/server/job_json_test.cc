// Tests for server/config/job_json.cc and genome_json.cc.
#include "config/job_json.h"

#include <gtest/gtest.h>

#include "problems_matchers.h"

#include "config/genome_json.h"
#include "swarm/archive.h"
#include "swarm/benchmark.h"

namespace swarm::config {
namespace {

using nlohmann::json;
using swarm::testing::all_problems;
using swarm::testing::has_problem;

// Reads a resolved job document back, checks that it gives the same document again, and returns
// what it read.
Experiment expect_round_trip(const nlohmann::json& doc) {
  auto back = job_from_json(doc);
  EXPECT_TRUE(back.ok()) << all_problems(back.problems);
  EXPECT_EQ(job_to_json(back.value), doc);
  return back.value;
}

TEST(JobJson, PresetsAreValidAndMatchTheReport) {
  for (const char* name :
       {"report", "coverage", "quick", "explore", "explore_ga", "explore_nsga2", "swarm100"}) {
    auto j = load_job(name);
    ASSERT_TRUE(j.ok()) << name << ": " << all_problems(j.problems);
  }
  // the large swarm for distributed evaluation: the report's job with 100 robots in 2 x 2 m
  const Experiment big = load_job("swarm100").value;
  EXPECT_EQ(big.sim.robots, 100);
  EXPECT_EQ(big.sim.arena.name, "empty");
  EXPECT_EQ(big.ga.population, 100);
  EXPECT_EQ(big.trials, 5);
  EXPECT_EQ(big.steps, 1000);
  EXPECT_EQ(big.fitness.kind, FitnessKind::kReportFinal);
  const Experiment e = load_job("report").value;
  EXPECT_EQ(e.sim.arena.name, "environment_1");
  EXPECT_EQ(e.sim.robots, 4);
  EXPECT_DOUBLE_EQ(e.sim.rab.range_m, 0.6);
  EXPECT_TRUE(e.sim.rab.enabled);
  EXPECT_EQ(e.fitness.kind, FitnessKind::kReportFinal);
  EXPECT_EQ(e.ga.population, 100);
  EXPECT_EQ(e.ga.elite, 20);
  EXPECT_DOUBLE_EQ(e.ga.mutation_rate, 0.05);
  EXPECT_DOUBLE_EQ(e.ga.crossover_rate, 0.3);
  EXPECT_EQ(e.trials, 5);
  EXPECT_EQ(e.steps, 1000);
  EXPECT_EQ(e.generations, 100);
  EXPECT_EQ(weight_count(e.network), 43);
  EXPECT_EQ(load_job("coverage").value.fitness.kind, FitnessKind::kCoverage);
}

TEST(JobJson, ResolvedDocumentRoundTrips) {
  const Experiment e = load_job("report").value;
  EXPECT_EQ(spec_hash(expect_round_trip(job_to_json(e))), spec_hash(e));
}

TEST(JobJson, ExploreUsesTheNewControllerFitnessAndArenas) {
  const Experiment e = load_job("explore").value;
  EXPECT_EQ(e.network.type, NetworkType::kElman);
  EXPECT_TRUE(e.network.rab_inputs);
  EXPECT_EQ(e.network.inputs, 13);
  EXPECT_EQ(weight_count(e.network), (13 + 6 + 1) * 6 + 7 * 4);
  EXPECT_EQ(e.fitness.kind, FitnessKind::kExploration);
  EXPECT_EQ(e.optimizer.algorithm, Algorithm::kCmaes);
  EXPECT_EQ(e.trials, 10);
  // explore_ga and explore_nsga2 differ from it only in the optimiser (and the GA's 6 trials)
  for (const char* other : {"explore_ga", "explore_nsga2"}) {
    Experiment o = load_job(other).value;
    EXPECT_EQ(o.trials, 6) << other;
    o.name = e.name;
    o.optimizer = e.optimizer;
    o.ga = e.ga;
    o.trials = e.trials;
    EXPECT_EQ(job_to_json(o).dump(), job_to_json(e).dump()) << other;
  }
  ASSERT_EQ(e.training.fixed.size(), 1u);
  ASSERT_EQ(e.training.generated.size(), 1u);
  EXPECT_EQ(e.training.generated[0].seed, 1000u);
  EXPECT_EQ(e.sim.arena.name, "environment_1");  // the first, for pictures
  // the resolved document round-trips, generator entries and all
  const auto doc = job_to_json(e);
  EXPECT_TRUE(doc.contains("arenas"));
  EXPECT_FALSE(doc.contains("arena"));
  EXPECT_EQ(expect_round_trip(doc).training.size(), 41);
}

TEST(JobJson, CmaesAndXnesTakeOnlyTheirOwnFieldsAndRoundTrip) {
  for (const char* algorithm : {"cmaes", "xnes"}) {
    auto j = parse_job(std::string(R"({"schema_version": 1, "arena": "environment_1",
        "evolution": {"algorithm": ")") +
                       algorithm + R"(", "population": 12, "sigma0": 0.2}})");
    ASSERT_TRUE(j.ok()) << all_problems(j.problems);
    EXPECT_EQ(j.value.optimizer.sigma0, 0.2);
    const auto doc = job_to_json(j.value);
    EXPECT_FALSE(doc["evolution"].contains("elite"));
    expect_round_trip(doc);
  }
  auto bad = parse_job(R"({"schema_version": 1, "arena": "environment_1",
      "evolution": {"algorithm": "cmaes", "population": 4, "elite": 2, "sigma0": 2}})");
  ASSERT_FALSE(bad.ok());
  EXPECT_TRUE(has_problem(bad.problems, "evolution.elite", "only for"))
      << all_problems(bad.problems);
  EXPECT_TRUE(has_problem(bad.problems, "evolution.sigma0", "")) << all_problems(bad.problems);
  EXPECT_TRUE(has_problem(bad.problems, "evolution.population", "at least 5"))
      << all_problems(bad.problems);
  auto ga = parse_job(R"({"schema_version": 1, "arena": "environment_1",
      "evolution": {"algorithm": "simplex", "sigma0": 0.1}})");
  EXPECT_TRUE(has_problem(ga.problems, "evolution.algorithm", "cmaes"))
      << all_problems(ga.problems);
}

TEST(JobJson, Nsga2TakesAPopulationInFoursAndNoStepSize) {
  auto j = parse_job(R"({"schema_version": 1, "arena": "environment_1",
      "evolution": {"algorithm": "nsga2", "population": 16}})");
  ASSERT_TRUE(j.ok()) << all_problems(j.problems);
  EXPECT_EQ(j.value.optimizer.algorithm, Algorithm::kNsga2);
  const auto doc = job_to_json(j.value);
  EXPECT_EQ(doc["evolution"]["algorithm"], "nsga2");
  EXPECT_FALSE(doc["evolution"].contains("sigma0"));
  EXPECT_FALSE(doc["evolution"].contains("elite"));
  expect_round_trip(doc);
  auto bad = parse_job(R"({"schema_version": 1, "arena": "environment_1",
      "evolution": {"algorithm": "nsga2", "population": 18, "sigma0": 0.2, "elite": 2}})");
  ASSERT_FALSE(bad.ok());
  EXPECT_TRUE(has_problem(bad.problems, "evolution.population", "multiple of 4"))
      << all_problems(bad.problems);
  EXPECT_TRUE(has_problem(bad.problems, "evolution.sigma0", "only for"))
      << all_problems(bad.problems);
  EXPECT_TRUE(has_problem(bad.problems, "evolution.elite", "only for"))
      << all_problems(bad.problems);
}

TEST(JobJson, OldSpecsKeepTheirText) {
  // fields added later are written only when used, so older genomes keep their spec_hash
  const auto doc = job_to_json(load_job("report").value);
  EXPECT_FALSE(doc["controller"].contains("rab_inputs"));
  EXPECT_EQ(doc["controller"]["type"], "feedforward");
  EXPECT_TRUE(doc.contains("arena"));
  EXPECT_FALSE(doc.contains("arenas"));
}

TEST(JobJson, NewFieldsAreCheckedByPath) {
  auto r = parse_job(R"({
    "schema_version": 1, "arena": "environment_1", "arenas": ["environment_1"],
    "sensors": {"rab": {"enabled": false}},
    "controller": {"type": "lstm", "rab_inputs": true},
    "fitness": {"name": "exploration"}
  })");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(has_problem(r.problems, "arena", "not both")) << all_problems(r.problems);
  EXPECT_TRUE(has_problem(r.problems, "controller.type", "elman")) << all_problems(r.problems);
  auto g = parse_job(R"({
    "schema_version": 1,
    "arenas": ["environment_1", "/etc/passwd", {"generator": "mazes", "seed": 1},
               {"generator": "rooms", "seed": 3, "count": 0, "door_m": [0.01, 0.2]}]
  })",
                     false);
  ASSERT_FALSE(g.ok());
  EXPECT_TRUE(has_problem(g.problems, "arenas[1]", "built-in")) << all_problems(g.problems);
  EXPECT_TRUE(has_problem(g.problems, "arenas[2].generator", "rooms")) << all_problems(g.problems);
  EXPECT_TRUE(has_problem(g.problems, "arenas[3].count", "")) << all_problems(g.problems);
  EXPECT_TRUE(has_problem(g.problems, "arenas[3].door_m", "")) << all_problems(g.problems);
  auto e = parse_job(R"({"schema_version": 1, "arena": "environment_1",
                         "sensors": {"rab": {"enabled": false}},
                         "controller": {"type": "elman", "hidden": 0, "rab_inputs": true},
                         "fitness": {"name": "exploration"}})");
  ASSERT_FALSE(e.ok());
  EXPECT_TRUE(has_problem(e.problems, "controller.hidden", "elman")) << all_problems(e.problems);
  EXPECT_TRUE(has_problem(e.problems, "controller.rab_inputs", "R&B")) << all_problems(e.problems);
  EXPECT_TRUE(has_problem(e.problems, "fitness.name", "R&B")) << all_problems(e.problems);
}

TEST(JobJson, SwarmSizeListsAndMapInputsRoundTripAndAreChecked) {
  auto r = parse_job(R"({
    "schema_version": 1, "arenas": ["environment_1"],
    "swarm": {"robots": [4, 8, 16]},
    "sensors": {"rab": {"enabled": true}},
    "controller": {"type": "elman", "hidden": 4, "rab_inputs": true,
                   "map_inputs": {"sectors": 8, "radius_m": 0.4}},
    "fitness": {"name": "exploration"}
  })");
  ASSERT_TRUE(r.ok()) << all_problems(r.problems);
  const Experiment& e = r.value;
  EXPECT_EQ(e.robot_counts, (std::vector<int>{4, 8, 16}));
  EXPECT_EQ(e.sim.robots, 16);  // the largest: what placement and validation check
  EXPECT_EQ(e.network.inputs, 8 + 5 + 8);
  EXPECT_DOUBLE_EQ(e.network.map.radius_m, 0.4);
  EXPECT_TRUE(reads_map(e));  // map inputs need the map
  const Experiment back = expect_round_trip(job_to_json(e));
  EXPECT_EQ(back.robot_counts, e.robot_counts);
  // every size is drawn, each trial's from (seed, generation, trial) alone
  std::vector<int> seen(17, 0);
  for (int g = 0; g < 20; ++g)
    for (int t = 0; t < 10; ++t) {
      const int n = trial_robots(e, g, t);
      ASSERT_TRUE(n == 4 || n == 8 || n == 16) << n;
      ++seen[n];
      EXPECT_EQ(trial_robots(e, g, t), n);
    }
  EXPECT_GT(seen[4], 30);
  EXPECT_GT(seen[8], 30);
  EXPECT_GT(seen[16], 30);
  // an old spec has no list: its trials all use its one size
  EXPECT_EQ(trial_robots(load_job("explore").value, 3, 2), 4);
  for (const char* bad : {R"([])", R"([4, 0])", R"([4, "8"])", R"([4, 2000])"}) {
    auto b = parse_job(std::string(R"({"schema_version": 1, "arena": "environment_1",
                                        "swarm": {"robots": )") +
                       bad + "}}");
    ASSERT_FALSE(b.ok()) << bad;
    EXPECT_TRUE(has_problem(b.problems, "swarm.robots", "list")) << all_problems(b.problems);
  }
  // the largest size must fit the arena like a single size
  auto big = parse_job(R"({"schema_version": 1, "arena": "environment_1",
                           "swarm": {"robots": [4, 500]}})");
  ASSERT_FALSE(big.ok());
  EXPECT_TRUE(has_problem(big.problems, "swarm.robots", "fit")) << all_problems(big.problems);
  auto m = parse_job(R"({"schema_version": 1, "arena": "environment_1",
                         "controller": {"map_inputs": {"sectors": 1, "radius": 2}}})");
  ASSERT_FALSE(m.ok());
  EXPECT_TRUE(has_problem(m.problems, "controller.map_inputs.sectors", "[2, 16]"))
      << all_problems(m.problems);
  EXPECT_TRUE(has_problem(m.problems, "controller.map_inputs.radius", "unknown key"))
      << all_problems(m.problems);
}

TEST(JobJson, RejectsEveryProblemByPath) {
  auto r = parse_job(R"({
    "schema_version": 1, "arena": "environment_1", "colour": 3,
    "swarm": {"robots": 0, "legs": 6},
    "sensors": {"rab": {"enabled": "yes", "range_m": -1}},
    "controller": {"hidden": -2, "weight_bounds": [5, -5]},
    "evolution": {"population": 1, "elite": 3, "mutation_rate": 1.5, "selection": "tournament"},
    "evaluation": {"trials": 0, "steps": 1e12},
    "fitness": {"name": "speed"},
    "mapping": {"resolution_m": 0}
  })");
  ASSERT_FALSE(r.ok());
  const Problems& p = r.problems;
  EXPECT_TRUE(has_problem(p, "colour", "unknown key")) << all_problems(p);
  EXPECT_TRUE(has_problem(p, "swarm.legs", "unknown key"));
  EXPECT_TRUE(has_problem(p, "sensors.rab.enabled", "true or false"));
  EXPECT_TRUE(has_problem(p, "evolution.selection", "roulette"));
  EXPECT_TRUE(has_problem(p, "evaluation.steps", "integer"));
  EXPECT_TRUE(has_problem(p, "fitness.name", "must be one of"));
}

TEST(JobJson, RangeProblemsCarryJobPaths) {
  auto r = parse_job(R"({
    "schema_version": 1, "arena": "environment_1",
    "swarm": {"robots": 0},
    "sensors": {"rab": {"enabled": true, "range_m": -1}},
    "controller": {"hidden": -2},
    "evolution": {"population": 1, "elite": 3, "mutation_rate": 1.5, "generations": 0},
    "evaluation": {"trials": 0, "steps": 5},
    "mapping": {"resolution_m": 0}
  })");
  ASSERT_FALSE(r.ok());
  const Problems& p = r.problems;
  EXPECT_TRUE(has_problem(p, "swarm.robots")) << all_problems(p);
  EXPECT_TRUE(has_problem(p, "sensors.rab.range_m"));
  EXPECT_TRUE(has_problem(p, "controller.hidden"));
  EXPECT_TRUE(has_problem(p, "evolution.population", "must be in [2"));
  EXPECT_TRUE(has_problem(p, "evolution.mutation_rate"));
  EXPECT_TRUE(has_problem(p, "evolution.generations"));
  EXPECT_TRUE(has_problem(p, "evaluation.trials"));
  EXPECT_TRUE(has_problem(p, "mapping.resolution_m"));
}

TEST(JobJson, HardCapsHoldAgainstHugeNumbers) {
  auto r = parse_job(R"({"schema_version": 1, "arena": "empty",
    "swarm": {"robots": 99999999999},
    "evolution": {"population": 10000, "generations": 100000},
    "evaluation": {"trials": 100, "steps": 100000},
    "mapping": {"resolution_m": 0.002}})");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(has_problem(r.problems, "swarm.robots")) << all_problems(r.problems);
  auto w = parse_job(R"({"schema_version": 1, "arena": "empty",
    "evolution": {"population": 10000, "elite": 10},
    "evaluation": {"trials": 100, "steps": 100000}})");
  ASSERT_FALSE(w.ok());
  EXPECT_TRUE(has_problem(w.problems, "evaluation", "2e9")) << all_problems(w.problems);
  auto m =
      parse_job(R"({"schema_version": 1, "arena": "empty", "mapping": {"resolution_m": 0.0005}})");
  EXPECT_TRUE(has_problem(m.problems, "mapping.resolution_m")) << all_problems(m.problems);
}

TEST(JobJson, CommFitnessNeedsRangeAndBearing) {
  auto r =
      parse_job(R"({"schema_version": 1, "arena": "empty", "sensors": {"rab": {"enabled": false}},
                         "fitness": {"name": "coverage"}})");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(has_problem(r.problems, "fitness.name", "R&B")) << all_problems(r.problems);
}

TEST(JobJson, InlineArenaProblemsArePrefixed) {
  auto r = parse_job(R"({"schema_version": 1,
    "arena": {"schema_version": 1, "name": "x", "bounds_m": {"x": [0, 1], "y": [0, 1]},
              "spawn": {"x_m": [0.1, 0.9], "y_m": [0.1, 0.9]}, "wall": 1}})");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(has_problem(r.problems, "arena.wall", "unknown key")) << all_problems(r.problems);
}

// "preset": a shipped preset with the document's other keys merged over it (as the CLI takes a
// preset's name, and POST /v1/jobs {"preset": "quick"} took nothing); the resolved spec says
// which preset it came from (from_preset) and reads back as it is, never merged again.
TEST(JobJson, APresetWithOverridesMergesOverTheShippedPreset) {
  auto quick = load_builtin_job("quick");
  ASSERT_TRUE(quick.ok());
  nlohmann::json doc = {
      {"preset", "quick"}, {"evolution", {{"generations", 3}}}, {"swarm", {{"robots", 5}}}};
  auto job = job_from_json(doc);
  ASSERT_TRUE(job.ok()) << all_problems(job.problems);
  const Experiment& e = job.value;
  EXPECT_EQ(e.preset, "quick");
  EXPECT_EQ(e.generations, 3);
  EXPECT_EQ(e.sim.robots, 5);
  // the rest is the preset's
  EXPECT_EQ(e.ga.population, quick.value.ga.population);
  EXPECT_EQ(e.steps, quick.value.steps);
  EXPECT_EQ(e.seed, quick.value.seed);
  EXPECT_EQ(e.name, quick.value.name);
  const nlohmann::json resolved = job_to_json(e);
  EXPECT_EQ(resolved["from_preset"], "quick");
  EXPECT_FALSE(resolved.contains("preset"));
  const Experiment back = expect_round_trip(resolved);
  EXPECT_EQ(back.preset, "quick");
  EXPECT_EQ(spec_hash(back), spec_hash(e));
  // the preset alone is the preset, labelled
  auto plain = job_from_json({{"preset", "quick"}});
  ASSERT_TRUE(plain.ok()) << all_problems(plain.problems);
  Experiment unlabelled = plain.value;
  unlabelled.preset.clear();
  EXPECT_EQ(spec_hash(unlabelled), spec_hash(quick.value));
  EXPECT_TRUE(has_problem(job_from_json({{"preset", "nope"}}).problems, "preset", "shipped"));
  EXPECT_TRUE(has_problem(job_from_json({{"preset", 3}}).problems, "preset", "shipped"));
  EXPECT_TRUE(has_problem(job_from_json({{"preset", "quick"}, {"from_preset", "x"}}).problems,
                          "from_preset"));
  // overrides are checked as any field is
  EXPECT_TRUE(has_problem(
      job_from_json({{"preset", "quick"}, {"evolution", {{"population", -1}}}}).problems,
      "evolution.population"));
}

// evolution.initial_genome: a shipped genome grown into the job's network (here explore's
// 13-input Elman network into explore_map's 17 inputs), written back as genes, refused by name
// when it is unknown or does not fit.
TEST(JobJson, InitialGenomeIsAShippedGenomeGrownIntoTheNetwork) {
  auto preset = load_job("explore_map");  // (which starts from explore itself)
  ASSERT_TRUE(preset.ok()) << all_problems(preset.problems);
  nlohmann::json doc = job_to_json(preset.value);
  doc["evolution"].erase("initial_genome");
  auto plain = job_from_json(doc);
  ASSERT_TRUE(plain.ok()) << all_problems(plain.problems);
  EXPECT_TRUE(plain.value.initial_genes.empty());
  doc["evolution"]["initial_genome"] = "explore";
  auto job = job_from_json(doc);
  ASSERT_TRUE(job.ok()) << all_problems(job.problems);
  const Experiment& e = job.value;
  EXPECT_EQ(e.initial_genome, "explore");
  ASSERT_EQ(static_cast<int>(e.initial_genes.size()), weight_count(e.network));
  auto explore = load_builtin_genome("explore");
  ASSERT_TRUE(explore.ok());
  // hidden unit 0: explore's 13 input weights, then 4 map-input weights of 0 (gene 0.5)
  for (int k = 0; k < 13; ++k) EXPECT_EQ(e.initial_genes[k], explore.value.genes[k]);
  for (int k = 13; k < 17; ++k) EXPECT_EQ(e.initial_genes[k], 0.5);
  EXPECT_EQ(e.initial_genes.back(), explore.value.genes.back());
  // a resolved spec carries the genes themselves: it reads back the same
  const nlohmann::json resolved = job_to_json(e);
  EXPECT_EQ(resolved["evolution"]["initial_genome"]["name"], "explore");
  const Experiment back = expect_round_trip(resolved);
  EXPECT_EQ(back.initial_genes, e.initial_genes);
  EXPECT_EQ(spec_hash(back), spec_hash(preset.value));
  EXPECT_NE(spec_hash(back), spec_hash(plain.value));

  doc["evolution"]["initial_genome"] = "no_such_genome";
  EXPECT_TRUE(has_problem(job_from_json(doc).problems, "evolution.initial_genome", "unknown"));
  // (a name only: the message offers no path, which would be refused)
  EXPECT_FALSE(has_problem(job_from_json(doc).problems, "evolution.initial_genome", "path"))
      << all_problems(job_from_json(doc).problems);
  doc["evolution"]["initial_genome"] = "../../etc/passwd";  // names only, never a file
  EXPECT_TRUE(has_problem(job_from_json(doc).problems, "evolution.initial_genome", "unknown"));
  doc["evolution"]["initial_genome"] = "explore";
  doc["controller"]["hidden"] = 5;
  EXPECT_TRUE(has_problem(job_from_json(doc).problems, "evolution.initial_genome", "hidden"));
  doc["controller"]["hidden"] = 6;
  doc["evolution"]["initial_genome"] = {{"name", "x"}, {"genes", {0.5, 0.5}}};
  EXPECT_TRUE(
      has_problem(job_from_json(doc).problems, "evolution.initial_genome.genes", "must have"));
  doc["evolution"]["initial_genome"] = 3;
  EXPECT_TRUE(has_problem(job_from_json(doc).problems, "evolution.initial_genome", "name"));
}

TEST(JobJson, ConnectedPowerIsWrittenOnlyWhenUsed) {
  auto preset = load_job("explore");
  ASSERT_TRUE(preset.ok());
  nlohmann::json doc = job_to_json(preset.value);
  EXPECT_FALSE(doc["fitness"].contains("connected_power"));  // (older specs keep their hash)
  doc["fitness"]["connected_power"] = 2.0;
  EXPECT_EQ(expect_round_trip(doc).fitness.connected_power, 2.0);
  doc["fitness"]["connected_power"] = -1.0;
  EXPECT_TRUE(has_problem(job_from_json(doc).problems, "fitness.connected_power", "must be in"));
  doc["fitness"] = {{"name", "coverage"}, {"connected_power", 1.0}};
  EXPECT_TRUE(has_problem(job_from_json(doc).problems, "fitness.connected_power", "exploration"));
}

TEST(JobJson, ValidationTakesOneSuiteOrAListAndWritesOneAsBefore) {
  auto preset = load_job("explore");
  ASSERT_TRUE(preset.ok());
  nlohmann::json doc = job_to_json(preset.value);
  doc["evolution"]["validation"] = {{"suite", "validation_floors"}, {"seeds", 2}};
  Experiment one = job_from_json(doc).value;
  ASSERT_TRUE(one.validation);
  ASSERT_EQ(one.validation->suites.size(), 1u);
  // one suite is written as "suite", as before lists were taken (older specs keep their hash)
  EXPECT_TRUE(job_to_json(one)["evolution"]["validation"].contains("suite"));
  EXPECT_FALSE(job_to_json(one)["evolution"]["validation"].contains("suites"));
  expect_round_trip(job_to_json(one));
  doc["evolution"]["validation"] = {
      {"suites", {"validation_floors", "validation8", "validation16"}}, {"seeds", 2}};
  const Experiment three = job_from_json(doc).value;
  ASSERT_TRUE(three.validation);
  ASSERT_EQ(three.validation->suites.size(), 3u);
  EXPECT_EQ(three.validation->suites[2].robots, 16);
  EXPECT_EQ(three.validation->name(), "validation_floors+validation8+validation16");
  EXPECT_EQ(job_to_json(three)["evolution"]["validation"]["suites"].size(), 3u);
  expect_round_trip(job_to_json(three));
  EXPECT_NE(spec_hash(one), spec_hash(three));
  // bad input, by path
  auto problems = [&](const nlohmann::json& v) {
    doc["evolution"]["validation"] = v;
    return job_from_json(doc).problems;
  };
  auto p = problems({{"suite", "validation_floors"}, {"suites", {"validation8"}}});
  EXPECT_TRUE(has_problem(p, "evolution.validation.suites", "not both")) << all_problems(p);
  p = problems({{"every", 2}});
  EXPECT_TRUE(has_problem(p, "evolution.validation.suite", "required")) << all_problems(p);
  p = problems({{"suites", nlohmann::json::array()}});
  EXPECT_TRUE(has_problem(p, "evolution.validation.suites", "1 to 4")) << all_problems(p);
  p = problems({{"suites", {"heldout", "heldout", "heldout", "heldout", "heldout"}}});
  EXPECT_TRUE(has_problem(p, "evolution.validation.suites", "1 to 4")) << all_problems(p);
  p = problems({{"suites", {"validation_floors", "no_such_suite"}}});
  EXPECT_TRUE(has_problem(p, "evolution.validation.suites[1]", "")) << all_problems(p);
  p = problems({{"suites", {"validation_floors", {{"name", "x"}, {"seeds", {1}}}}}, {"seeds", 2}});
  EXPECT_FALSE(p.empty());
}

TEST(JobJson, AMapElitesArchiveIsReadCheckedByPathAndWrittenWithItsRanges) {
  auto preset = load_job("explore");
  ASSERT_TRUE(preset.ok());
  nlohmann::json doc = job_to_json(preset.value);
  doc["evolution"] = {{"algorithm", "map_elites"},
                      {"population", 16},
                      {"generations", 5},
                      {"archive",
                       {{"descriptors", {"connected_fraction", "dispersion_m"}},
                        {"bins", {20, 10}},
                        {"emitter", "gaussian"}}}};
  const auto read = job_from_json(doc);
  ASSERT_TRUE(read.ok()) << all_problems(read.problems);
  const Experiment& e = read.value;
  ASSERT_TRUE(e.archive);
  EXPECT_EQ(e.optimizer.algorithm, Algorithm::kMapElites);
  EXPECT_EQ(e.archive->descriptors[1], Descriptor::kDispersion);
  EXPECT_EQ(e.archive->emitter, Emitter::kGaussian);
  const nlohmann::json written = job_to_json(e)["evolution"];
  EXPECT_FALSE(written.contains("sigma0"));
  EXPECT_EQ(written["archive"]["ranges"][1], nlohmann::json({0.0, 1.0}));  // the natural range
  expect_round_trip(job_to_json(e));
  auto problems = [&](const nlohmann::json& archive) {
    doc["evolution"]["archive"] = archive;
    return job_from_json(doc).problems;
  };
  auto p = problems({{"descriptors", {"connected_fraction", "speed"}}, {"bins", {20, 10}}});
  EXPECT_TRUE(has_problem(p, "evolution.archive.descriptors[1]", "dispersion_m"))
      << all_problems(p);
  p = problems({{"descriptors", {"coverage"}}, {"bins", {0}}});
  EXPECT_TRUE(has_problem(p, "evolution.archive.bins[0]", "[1, 100]")) << all_problems(p);
  p = problems({{"descriptors", {"coverage", "connected_fraction"}}, {"bins", {100, 101}}});
  EXPECT_TRUE(has_problem(p, "evolution.archive.bins[1]", "")) << all_problems(p);
  p = problems({{"descriptors", {"coverage", "connected_fraction", "overlap_rate"}},
                {"bins", {30, 30, 30}}});
  EXPECT_TRUE(has_problem(p, "evolution.archive.bins", "at most 10000")) << all_problems(p);
  p = problems({{"descriptors", {"coverage"}}, {"bins", {5}}, {"ranges", {{1, 0}}}});
  EXPECT_TRUE(has_problem(p, "evolution.archive.ranges[0]", "min < max")) << all_problems(p);
  p = problems({{"descriptors", {"coverage"}}, {"bins", {5}}, {"emitter", "cma"}});
  EXPECT_TRUE(has_problem(p, "evolution.archive.emitter", "iso_line")) << all_problems(p);
  // resample: written only when given (older specs keep their hash), at most half the batch
  EXPECT_FALSE(written["archive"].contains("resample"));
  p = problems({{"descriptors", {"coverage"}}, {"bins", {5}}, {"resample", 9}});
  EXPECT_TRUE(has_problem(p, "evolution.archive.resample", "half the population"))
      << all_problems(p);
  p = problems({{"descriptors", {"coverage"}}, {"bins", {5}}, {"resample", 1.5}});
  EXPECT_TRUE(has_problem(p, "evolution.archive.resample", "")) << all_problems(p);
  doc["evolution"]["archive"] = {{"descriptors", {"coverage"}}, {"bins", {5}}, {"resample", 8}};
  const auto resampled = job_from_json(doc);
  ASSERT_TRUE(resampled.ok()) << all_problems(resampled.problems);
  EXPECT_EQ(resampled.value.archive->resample, 8);
  EXPECT_EQ(job_to_json(resampled.value)["evolution"]["archive"]["resample"], 8);
  doc["evolution"].erase("archive");
  p = job_from_json(doc).problems;
  EXPECT_TRUE(has_problem(p, "evolution.archive", "required")) << all_problems(p);
  doc["evolution"]["algorithm"] = "cmaes";
  doc["evolution"]["archive"] = {{"descriptors", {"coverage"}}, {"bins", {5}}};
  p = job_from_json(doc).problems;
  EXPECT_TRUE(has_problem(p, "evolution.archive", "map_elites only")) << all_problems(p);
}

TEST(JobJson, AConnectivityLayerIsReadByNameOrObjectCheckedByPathAndWrittenOnlyWhenOn) {
  auto preset = load_job("explore");
  ASSERT_TRUE(preset.ok());
  nlohmann::json doc = job_to_json(preset.value);
  EXPECT_FALSE(doc["controller"].contains("connectivity"));  // (older specs keep their hash)
  doc["controller"]["connectivity"] = "tether";
  Experiment e = job_from_json(doc).value;
  EXPECT_EQ(e.connectivity.mode, ConnectivityMode::kTether);
  expect_round_trip(job_to_json(e));
  EXPECT_EQ(job_to_json(e)["controller"]["connectivity"]["mode"], "tether");
  doc["controller"]["connectivity"] = {{"mode", "k_nearest"}, {"safe_fraction", 0.6}};
  e = job_from_json(doc).value;
  expect_round_trip(job_to_json(e));
  EXPECT_EQ(e.connectivity.mode, ConnectivityMode::kKNearest);
  EXPECT_EQ(e.connectivity.safe_fraction, 0.6);
  // the genome's controllers then run under it
  auto robot = genome_controllers(e, Genome(weight_count(e.network), 0.7))(0, 1);
  EXPECT_NE(dynamic_cast<const ConnectivityLayer*>(robot.get()), nullptr);
  doc["controller"]["connectivity"] = {{"mode", "tether"}, {"safe_fraction", 2}, {"gain", 1}};
  auto bad = job_from_json(doc);
  EXPECT_TRUE(has_problem(bad.problems, "controller.connectivity.safe_fraction", "[0.1, 0.95]"))
      << all_problems(bad.problems);
  EXPECT_TRUE(has_problem(bad.problems, "controller.connectivity.gain", "unknown key"))
      << all_problems(bad.problems);
  doc["controller"]["connectivity"] = "tethered";
  EXPECT_TRUE(has_problem(job_from_json(doc).problems, "controller.connectivity", "k_nearest"));
  doc["controller"]["connectivity"] = "tether";
  doc["sensors"]["rab"]["enabled"] = false;
  doc["controller"].erase("rab_inputs");
  EXPECT_TRUE(has_problem(job_from_json(doc).problems, "controller.connectivity.mode", "R&B"))
      << all_problems(job_from_json(doc).problems);
}

TEST(GenomeJson, RoundTripsAndChecksTheGenes) {
  GenomeFile g;
  g.job = load_job("quick").value;
  g.genes.assign(43, 0.25);
  g.fitness = 0.5;
  g.generation = 3;
  const auto doc = genome_to_json(g);
  EXPECT_EQ(doc["network"]["hidden"], 3);
  EXPECT_EQ(doc["weights"][0].get<double>(), -2.5);
  EXPECT_EQ(doc["spec_hash"].get<std::string>().size(), 16u);
  auto back = genome_from_json(doc);
  ASSERT_TRUE(back.ok()) << all_problems(back.problems);
  EXPECT_EQ(back.value.genes, g.genes);
  auto bad = doc;
  bad["genes"] = std::vector<double>(42, 0.5);
  EXPECT_TRUE(has_problem(genome_from_json(bad).problems, "genes", "43"));
  bad["genes"] = std::vector<double>(43, 1.5);
  EXPECT_FALSE(genome_from_json(bad).ok());
}

// The genes run; weights written beside them that say otherwise are refused, not ignored.
TEST(GenomeJson, WeightsThatDisagreeWithTheGenesAreRefused) {
  GenomeFile g;
  g.job = load_job("quick").value;
  g.genes.assign(43, 0.25);
  auto doc = genome_to_json(g);
  doc["weights"][7] = 4.0;  // -2.5 from its gene
  auto r = genome_from_json(doc);
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(has_problem(r.problems, "weights[7]", "disagrees with genes[7], which gives -2.5"))
      << all_problems(r.problems);
  doc["weights"] = std::vector<double>(3, 0.0);
  EXPECT_TRUE(has_problem(genome_from_json(doc).problems, "weights", "the 43 weights"));
  doc.erase("weights");  // the genes alone are a genome
  EXPECT_TRUE(genome_from_json(doc).ok());
}

// The format is "swarmmap.genome" exactly (an empty one was let through; the schema says so too).
TEST(GenomeJson, TheFormatIsSwarmmapGenome) {
  GenomeFile g;
  g.job = load_job("quick").value;
  g.genes.assign(43, 0.25);
  auto doc = genome_to_json(g);
  EXPECT_EQ(doc["format"], "swarmmap.genome");
  for (const char* other : {"", "onnx"}) {
    doc["format"] = other;
    EXPECT_TRUE(has_problem(genome_from_json(doc).problems, "format", "swarmmap.genome")) << other;
  }
  doc.erase("format");
  EXPECT_TRUE(has_problem(genome_from_json(doc).problems, "format", "required"));
}

TEST(JobJson, AnUnknownKeySuggestsTheNearestAndABadPopulationIsOneProblem) {
  auto r = parse_job(R"({"schema_version": 1, "swarm": {"robts": 3}})");
  EXPECT_TRUE(has_problem(r.problems, "swarm.robts", "did you mean 'robots'?"))
      << all_problems(r.problems);
  r = parse_job(R"({"schema_version": 1, "swarm": {"zzzzzzzz": 3}})");
  EXPECT_FALSE(has_problem(r.problems, "swarm.zzzzzzzz", "did you mean"))
      << all_problems(r.problems);
  r = parse_job(R"({"schema_version": 1, "swarm": {"robots": 1e30}})");
  EXPECT_TRUE(has_problem(r.problems, "swarm.robots", "digits only, no fraction or exponent"))
      << all_problems(r.problems);
  r = parse_job(
      R"({"schema_version": 1, "arena": "environment_1", "evolution": {"population": -3}})");
  ASSERT_EQ(r.problems.size(), 1u) << all_problems(r.problems);
  EXPECT_TRUE(has_problem(r.problems, "evolution.population", "got -3"))
      << all_problems(r.problems);
}

// A stored spec is read through its version's upgrades, never through the validator of new
// submissions: one that a tightened validator would refuse still reads; damage does not.
TEST(StoredJob, RangesTheValidatorRefusesStillReadButDamageAndNewerVersionsDoNot) {
  json spec = job_to_json(load_job("quick").value);
  ASSERT_TRUE(read_stored_job(spec.dump()).ok());
  spec["evolution"]["population"] = 1;  // (the validator wants at least 2)
  EXPECT_TRUE(has_problem(parse_job(spec.dump(), false).problems, "evolution.population", "["));
  const auto stored = read_stored_job(spec.dump());
  ASSERT_TRUE(stored.ok()) << all_problems(stored.problems);
  EXPECT_EQ(stored.value.ga.population, 1);
  json newer = spec;
  newer["schema_version"] = kJobSchemaVersion + 1;
  EXPECT_TRUE(has_problem(read_stored_job(newer.dump()).problems, "schema_version",
                          "this swarmmap reads versions 1 to"));
  json damaged = spec;
  damaged["evolution"]["populaton"] = 3;
  EXPECT_TRUE(
      has_problem(read_stored_job(damaged.dump()).problems, "evolution.populaton", "unknown key"));
  EXPECT_FALSE(read_stored_job("{\"schema_version\": 1, \"arena\": ").ok());
  const uint64_t before = stored_job_reads();
  read_stored_job(spec.dump());
  EXPECT_EQ(stored_job_reads(), before + 1);
}

// ... and so do its arenas, inline ones and generators: an arena rule tightened later (here, a
// spawn region outside the walls; a generator's room too small) leaves stored jobs readable.
TEST(StoredJob, ArenasTheValidatorRefusesStillRead) {
  json spec = job_to_json(load_job("quick").value);
  ASSERT_TRUE(spec.contains("arena")) << spec.dump();
  spec["arena"]["spawn"]["x_m"] = {5.0, 6.0};
  EXPECT_TRUE(has_problem(parse_job(spec.dump(), false).problems, "arena.spawn", "inside"))
      << all_problems(parse_job(spec.dump(), false).problems);
  const auto stored = read_stored_job(spec.dump());
  ASSERT_TRUE(stored.ok()) << all_problems(stored.problems);
  EXPECT_EQ(stored.value.sim.arena.spawn.x_min_m, 5.0);

  json listed = job_to_json(load_job("quick").value);
  listed["arenas"] =
      json::array({listed["arena"], {{"generator", "rooms"}, {"seed", 1}, {"size_m", {0.1, 0.2}}}});
  listed.erase("arena");
  EXPECT_FALSE(parse_job(listed.dump(), false).ok());
  const auto stored_list = read_stored_job(listed.dump());
  ASSERT_TRUE(stored_list.ok()) << all_problems(stored_list.problems);
  ASSERT_EQ(stored_list.value.training.generated.size(), 1u);
  EXPECT_EQ(stored_list.value.training.generated[0].size_min_m, 0.1);
  // (structure still counts: a damaged arena does not read)
  json damaged = spec;
  damaged["arena"]["bounds_m"] = "wide";
  EXPECT_FALSE(read_stored_job(damaged.dump()).ok());
}

// The engine names its own fields; the config layer maps them to the file's keys in one place.
TEST(JobPath, EngineFieldsMapToTheJobFilesKeys) {
  for (const auto& [engine, file] : std::vector<std::pair<std::string, std::string>>{
           {"sim.robots", "swarm.robots"},
           {"sim.epuck.axle_length_m", "swarm.epuck.axle_length_m"},
           {"sim.rab.range_m", "sensors.rab.range_m"},
           {"sim.physics.control_period_s", "evaluation.control_period_s"},
           {"sim.arena.x_min_m", "arena.bounds_m.x"},
           {"sim.arena.spawn.yaw_min_rad", "arena.spawn.yaw_deg"},
           {"sim.arena.obstacles[2].rotation_rad", "arena.obstacles[2].rotation_deg"},
           {"network.hidden", "controller.hidden"},
           {"ga.population", "evolution.population"},
           {"optimizer.sigma0", "evolution.sigma0"},
           {"initial_genes", "evolution.initial_genome"},
           {"generations", "evolution.generations"},
           {"steps", "evaluation.steps"},
           {"robot_counts", "swarm.robots"},
           {"training.generated[1].count", "arenas"},
           {"training.size", "arenas"},
           {"fitness.name", "fitness.name"},
           {"stepsize", "stepsize"},  // (a prefix alone is not a field)
       })
    EXPECT_EQ(job_path(engine), file) << engine;
  // and what a user sees: the file's keys
  json spec = json::parse(R"({"schema_version": 1, "arena": {"schema_version": 1, "name": "a",
    "bounds_m": {"x": [0, 1], "y": [0, 1]}, "spawn": {"x_m": [0.2, 0.8], "y_m": [0.2, 0.8],
    "yaw_deg": [90, -90]}}})");
  const auto r = parse_job(spec.dump());
  EXPECT_TRUE(has_problem(r.problems, "arena.spawn.yaw_deg", "min <= max"))
      << all_problems(r.problems);
  const auto q = parse_job(R"({"schema_version": 1, "arena": "empty", "controller": {"hidden": -1},
    "evaluation": {"steps": 0}})");
  EXPECT_TRUE(has_problem(q.problems, "controller.hidden", "")) << all_problems(q.problems);
  EXPECT_TRUE(has_problem(q.problems, "evaluation.steps", "")) << all_problems(q.problems);
}

}  // namespace
}  // namespace swarm::config
