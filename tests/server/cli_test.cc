// Tests for server/cli: the `swarmmap` binary end to end (exit codes, messages, output files).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_helpers.h"
#include "swarm/benchmark.h"
#include "swarm/trajectory.h"

namespace swarm::testing::cli {
namespace {

TEST(Cli, BadArgumentsExitTwoAndNameTheArgument) {
  const std::string out = " --out " + temp_dir("bad");
  struct Case {
    std::string args;
    std::string mention;
  };
  const Case cases[] = {
      {"simulate --arena environment_1 --robots 0 --controller constant" + out, "--robots"},
      {"simulate --arena environment_1 --robots x --controller constant" + out, "--robots"},
      {"simulate --arena nowhere --robots 4 --controller constant" + out, "nowhere"},
      {"simulate --arena environment_1 --robots 4 --controller dance" + out, "--controller"},
      {"simulate --arena environment_1 --robots 4 --controller constant --wheels 1" + out,
       "--wheels"},
      {"simulate --arena environment_1 --robots 4 --controller constant --wheels 1,99" + out,
       "--wheels"},
      {"simulate --arena environment_1 --robots 4 --controller constant --steps -5" + out,
       "--steps"},
      {"simulate --arena environment_1 --robots 4 --controller constant --seed -1" + out, "--seed"},
      {"simulate --arena environment_1 --robots 4 --controller constant --bogus 1" + out,
       "--bogus"},
      {"simulate --robots 4 --controller constant" + out, "--arena"},
      {"simulate --arena environment_1 --robots 4 --controller constant", "--out"},
      {"simulate --arena environment_1 --robots 500 --controller constant" + out,
       "--robots: 500 robots do not fit the spawn region of arena 'environment_1': at most 68"},
      {"simulate --arena environment_1 --robots 4 --controller constant --rab-range 0" + out,
       "--rab-range"},
      {"bench --robots 4,abc", "--robots"},
      {"bench --rab maybe", "--rab"},
      {"bench --simd avx512", "--simd: scalar, sse2 or avx2"},
      {"frobnicate", "frobnicate"},
  };
  for (const Case& c : cases) {
    const CliRun r = swarmmap(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.mention), std::string::npos) << c.args << "\n" << r.output;
  }
  EXPECT_FALSE(std::filesystem::exists(temp_dir("bad")));
}

TEST(Cli, BadArenaFileListsEveryProblem) {
  const std::string dir = temp_dir("arena");
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/broken.json";
  std::ofstream(file) << R"({"schema_version": 1, "name": "b", "extra": 1,
    "bounds_m": {"x": [0, 1], "y": [0, 1]},
    "obstacles": [{"center_m": [0.5, 0.5], "size_m": [0, 0.1]}],
    "spawn": {"x_m": [0.1, 0.9], "y_m": [0.1, 0.4]}})";
  const CliRun r = swarmmap("arenas " + file);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("extra: unknown key"), std::string::npos) << r.output;
  const CliRun s =
      swarmmap("simulate --arena " + file + " --robots 1 --controller braitenberg --out " + dir);
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.output.find("extra"), std::string::npos) << s.output;
}

TEST(Cli, SimulateWritesTrajectoriesAndSummary) {
  const std::string dir = temp_dir("sim");
  const CliRun r = swarmmap(
      "simulate --arena environment_1 --robots 3 --controller braitenberg "
      "--steps 50 --seed 4 --out " +
      dir);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("trajectories.csv"), std::string::npos);
  std::ifstream csv(dir + "/trajectories.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "step,robot,x,y,yaw,ir0,ir1,ir2,ir3,ir4,ir5,ir6,ir7");
  int rows = 0;
  std::string line, last;
  while (std::getline(csv, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 150);
  std::ifstream js(dir + "/summary.json");
  const auto summary = nlohmann::json::parse(js);
  ASSERT_EQ(summary["robots"].size(), 3u);
  for (const auto& rb : summary["robots"]) {
    for (const char* key : {"id", "distance_m", "collisions", "final_pose"})
      EXPECT_TRUE(rb.contains(key)) << key;
    EXPECT_GT(rb["distance_m"].get<double>(), 0.2);
  }
  // the last CSV row is robot 2's final pose, printed losslessly
  std::stringstream ss(last);
  std::string step, robot, x;
  std::getline(ss, step, ',');
  std::getline(ss, robot, ',');
  std::getline(ss, x, ',');
  EXPECT_EQ(step, "50");
  EXPECT_EQ(robot, "2");
  EXPECT_EQ(std::stod(x), summary["robots"][2]["final_pose"]["x_m"].get<double>());
}

TEST(Cli, CsvReproducesTheTrajectoryBitForBit) {
  // hashing the parsed CSV rows gives the hash of the in-memory trajectory in summary.json
  const std::string dir = temp_dir("bits");
  const CliRun r = swarmmap(
      "simulate --arena bench --robots 6 --controller random --steps 120 --seed 77 --out " + dir);
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream csv(dir + "/trajectories.csv");
  std::string line;
  std::getline(csv, line);
  swarm::TrajectoryHash hash;
  int rows = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    ASSERT_EQ(f.size(), 13u);
    swarm::TrajectoryRow row;
    row.step = std::stoll(f[0]);
    row.robot = std::stoi(f[1]);
    row.pose = {std::strtod(f[2].c_str(), nullptr), std::strtod(f[3].c_str(), nullptr),
                std::strtod(f[4].c_str(), nullptr)};
    for (int k = 0; k < 8; ++k) row.ir_raw[k] = std::strtod(f[5 + k].c_str(), nullptr);
    hash.add(row);
    ++rows;
  }
  EXPECT_EQ(rows, 720);
  std::ifstream js(dir + "/summary.json");
  const auto summary = nlohmann::json::parse(js);
  EXPECT_EQ(summary["trajectory_hash"].get<uint64_t>(), hash.value());
}

TEST(Cli, OutMustBeADirectory) {
  const std::string dir = temp_dir("notadir");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/file") << "x";
  const CliRun r =
      swarmmap("simulate --arena empty --robots 1 --controller braitenberg --out " + dir + "/file");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
}

TEST(Cli, SimulateIsReproducible) {
  const std::string a = temp_dir("rep_a"), b = temp_dir("rep_b");
  const std::string args =
      "simulate --arena env_a_angled --robots 5 --controller random --steps 200 --seed 9 --rab on "
      "--out ";
  ASSERT_EQ(swarmmap(args + a).code, 0);
  ASSERT_EQ(swarmmap(args + b).code, 0);
  auto slurp = [](const std::string& f) {
    std::ifstream in(f);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(slurp(a + "/trajectories.csv"), slurp(b + "/trajectories.csv"));
  EXPECT_EQ(slurp(a + "/summary.json"), slurp(b + "/summary.json"));
}

TEST(Cli, DivergeFindsWhereTwoRunsPart) {
  const std::string a = temp_dir("div_a"), b = temp_dir("div_b"), c = temp_dir("div_c");
  const std::string args =
      "simulate --arena env_a_angled --robots 3 --controller braitenberg --steps 300 --seed 4 ";
  ASSERT_EQ(swarmmap(args + "--out " + a).code, 0);
  ASSERT_EQ(swarmmap(args + "--out " + b).code, 0);
  // IR noise scaled by a hair: the readings differ, and the poses once the robots steer by them
  ASSERT_EQ(swarmmap(args + "--ir-noise 1.001 --out " + c).code, 0);
  const CliRun same = swarmmap("diverge " + a + " " + b + "/trajectories.csv");
  EXPECT_EQ(same.code, 0) << same.output;
  EXPECT_NE(same.output.find("300 steps x 3 robots compared"), std::string::npos) << same.output;
  EXPECT_NE(same.output.find("identical"), std::string::npos) << same.output;
  const CliRun other = swarmmap("diverge " + a + " " + c + " --json");
  EXPECT_EQ(other.code, 1) << other.output;
  const auto j = nlohmann::json::parse(other.output);
  EXPECT_FALSE(j["identical"].get<bool>());
  EXPECT_GE(j["first_ir_step"].get<int>(), 1);
  EXPECT_GE(j["first_pose_step"].get<int>(), 1);
  const double largest = j["max_position_m"]["value"];
  EXPECT_GT(largest, 0.0);
  // within a tolerance of the largest difference: exit 0
  const CliRun tolerated =
      swarmmap("diverge " + a + " " + c + " --tolerance-m 1 --tolerance-rad 4");
  EXPECT_EQ(tolerated.code, 0) << tolerated.output;
  EXPECT_NE(tolerated.output.find("within 1 m and 4 rad: yes"), std::string::npos)
      << tolerated.output;
  EXPECT_NE(tolerated.output.find("first pose difference: step "), std::string::npos);
  // bad input: exit 2, naming the file or the option
  EXPECT_EQ(swarmmap("diverge " + a).code, 2);
  const CliRun missing = swarmmap("diverge " + a + " " + a + "/none.csv");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.output.find("B: cannot read"), std::string::npos) << missing.output;
  const CliRun not_csv = swarmmap("diverge " + a + " " + a + "/summary.json");
  EXPECT_EQ(not_csv.code, 2);
  EXPECT_NE(not_csv.output.find("B ("), std::string::npos) << not_csv.output;
  const CliRun bad_tol = swarmmap("diverge " + a + " " + b + " --tolerance-m -1");
  EXPECT_EQ(bad_tol.code, 2);
  EXPECT_NE(bad_tol.output.find("--tolerance-m"), std::string::npos) << bad_tol.output;
}

TEST(Cli, ConstantControllerDrivesStraight) {
  const std::string dir = temp_dir("const");
  const CliRun r = swarmmap(
      "simulate --arena empty --robots 1 --controller constant --wheels 3,3 --steps 10 --ir-noise "
      "0 --out " +
      dir);
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream js(dir + "/summary.json");
  const auto s = nlohmann::json::parse(js);
  EXPECT_NEAR(s["robots"][0]["distance_m"].get<double>(), 3 * 0.0205 * 1.0, 1e-9);
}

// A swarm its spawn region cannot hold is bad input (exit 2 naming the field and the most that
// fit), not a run whose every trial fails.
TEST(Cli, ASwarmTooLargeForItsSpawnRegionIsRefusedUpFront) {
  const std::string dir = temp_dir("too_many");
  std::filesystem::create_directories(dir);
  const std::string fit = "do not fit the spawn region of arena 'env_c_central': at most 54 fit";
  CliRun r = swarmmap(
      "simulate --arena env_c_central --robots 60 --controller random --steps 5 "
      "--out " +
      dir + "/sim");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--robots: 60 robots " + fit), std::string::npos) << r.output;
  r = swarmmap("replay --controller random --arena env_c_central --robots 60 --steps 5 --out " +
               dir + "/replay");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(fit), std::string::npos) << r.output;
  r = swarmmap("replay --controller random --arena env_c_central --robots 54 --steps 5 --out " +
               dir + "/replay");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("mean over 1 seed:"), std::string::npos) << r.output;
  // its map.png is the server's picture (512 px map and the scale bar's band), not 2 px a cell
  const auto size = png_size(dir + "/replay/seed_1/map.png");
  EXPECT_EQ(std::max(size.first, size.second - 33), 512) << size.first << "x" << size.second;
  std::ofstream(dir + "/job.json")
      << R"({"schema_version": 1, "name": "big", "arena": "env_c_central", "swarm": {"robots": 60},
             "evolution": {"population": 4, "elite": 1, "generations": 1},
             "evaluation": {"trials": 1, "steps": 5}, "fitness": {"name": "report_final"}})";
  r = swarmmap("evolve " + dir + "/job.json --out " + dir + "/evolve");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("swarm.robots: 60 robots " + fit), std::string::npos) << r.output;
  std::ofstream(dir + "/suite.json")
      << R"({"schema_version": 1, "name": "big", "arenas": ["env_c_central"], "seeds": [1],
             "robots": 1000, "steps": 5})";
  r = swarmmap("benchmark --controller random --suite " + dir + "/suite.json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("robots: 1000 robots do not fit"), std::string::npos) << r.output;
}

TEST(Cli, ArenasListsTheBuiltins) {
  const CliRun r = swarmmap("arenas");
  ASSERT_EQ(r.code, 0);
  for (const char* a : {"environment_1", "test_corridor", "env_a_angled", "env_b_corridor",
                        "env_c_central", "empty", "bench"})
    EXPECT_NE(r.output.find(a), std::string::npos) << a;
}

TEST(Cli, ValidateAcceptsPresetsAndListsEveryProblem) {
  EXPECT_EQ(swarmmap("validate quick").code, 0);
  EXPECT_EQ(
      swarmmap("validate " + std::string(SWARM_SOURCE_DIR) + "/configs/jobs/report.json").code, 0);
  const std::string dir = temp_dir("validate");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/bad.json") << R"({"schema_version": 1, "arena": "environment_1",
    "evolution": {"population": 1, "mutation_rate": 2}, "fitness": {"name": "nope"}, "x": 1})";
  const CliRun r = swarmmap("validate " + dir + "/bad.json");
  EXPECT_EQ(r.code, 2);
  for (const char* path : {"evolution.population", "evolution.mutation_rate", "fitness.name", "x:"})
    EXPECT_NE(r.output.find(path), std::string::npos) << path << "\n" << r.output;
  EXPECT_EQ(swarmmap("validate /no/such/job.json").code, 2);
}

TEST(Cli, ValidateReadsEveryKindOfFile) {
  const std::string src = SWARM_SOURCE_DIR;
  struct Case {
    std::string args;
    int code;
    std::string mention;
  };
  const std::string dir = temp_dir("validate_kinds");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/arena.json") << R"({"schema_version": 1, "name": "a", "bounds": 3})";
  std::ofstream(dir + "/server.json") << R"({"schema_version": 1, "port": 70000})";
  std::ofstream(dir + "/replay.json")
      << R"({"controller": "braitenberg", "arenas": ["empty", "bench"], "seeds": [1, 2, 3]})";
  std::ofstream(dir + "/bad_replay.json") << R"({"controller": "genome", "arenas": ["empty"]})";
  for (const Case& c : std::vector<Case>{
           {src + "/configs/arenas/env_b_corridor.json --as arena", 0, "valid (arena"},
           {src + "/configs/genomes/report.json --as genome", 0, "valid (genome, 43 genes"},
           {src + "/configs/suites/heldout.json --as suite", 0, "valid (suite"},
           {src + "/configs/server.json --as server-config", 0, "valid (server config"},
           {src + "/configs/jobs/quick.json --as job", 0, "valid (job, "},
           {dir + "/arena.json --as arena", 2, "bounds"},
           {dir + "/server.json --as server-config", 2, "port"},
           {dir + "/replay.json --as replay-request", 0,
            "valid (replay request, braitenberg, 2 x 3 runs"},
           {dir + "/bad_replay.json --as replay-request", 2, "genome: give exactly one of"},
           // a job is not an arena
           {src + "/configs/jobs/quick.json --as arena", 2, "problem"},
           {src + "/configs/jobs/quick.json --as floor", 2, "--as"},
       }) {
    const CliRun r = swarmmap("validate " + c.args);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.mention), std::string::npos) << c.args << "\n" << r.output;
  }
}

TEST(Cli, EvolveWritesEveryOutput) {
  const std::string dir = temp_dir("evolve");
  const CliRun r = swarmmap("evolve quick --generations 3 --threads 2 --out " + dir);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("evals/s"), std::string::npos);
  EXPECT_NE(r.output.find("ETA"), std::string::npos);
  for (const char* f :
       {"job.json", "generations.csv", "best_genome.json", "best_map.png", "best_metrics.json"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  std::ifstream csv(dir + "/generations.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "generation,best,mean,worst,std,wall_s");
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 3);
  std::ifstream g(dir + "/best_genome.json");
  const auto genome = nlohmann::json::parse(g);
  EXPECT_EQ(genome["genes"].size(), 43u);
  EXPECT_EQ(genome["network"]["activation"], "sigmoid");
  // the map in the ROS convention: width x height cells, each -1 or 0..100
  std::ifstream mj(dir + "/best_map.json");
  const auto map = nlohmann::json::parse(mj);
  ASSERT_EQ(map["cells"].size(), map["width"].get<size_t>() * map["height"].get<size_t>());
  int known = 0;
  for (const auto& c : map["cells"]) {
    ASSERT_GE(c.get<int>(), -1);
    ASSERT_LE(c.get<int>(), 100);
    known += c.get<int>() >= 0;
  }
  EXPECT_GT(known, 100);
  EXPECT_DOUBLE_EQ(map["resolution_m"].get<double>(), 0.01);
  // the resolved job reads back as a valid job
  EXPECT_EQ(swarmmap("validate " + dir + "/job.json").code, 0);
  // the PNG starts with its signature
  std::ifstream png(dir + "/best_map.png", std::ios::binary);
  char sig[8];
  png.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
}

TEST(Cli, Nsga2WritesEveryGenerationsFrontAndTheLatestFrontsGenomes) {
  const std::string dir = temp_dir("nsga2");
  std::filesystem::create_directories(dir);
  {
    std::ofstream job(dir + "/job_in.json");
    job << R"({"schema_version": 1, "name": "quick-nsga2", "arena": "environment_1",
               "swarm": {"robots": 3}, "sensors": {"rab": {"enabled": true, "range_m": 0.6}},
               "controller": {"hidden": 3},
               "evolution": {"algorithm": "nsga2", "population": 12, "generations": 3},
               "evaluation": {"trials": 2, "steps": 200}, "fitness": {"name": "report_final"}})";
  }
  const CliRun r = swarmmap("evolve " + dir + "/job_in.json --threads 2 --quiet --out " + dir);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("pareto.csv"), std::string::npos) << r.output;
  std::ifstream csv(dir + "/pareto.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "generation,index,coverage,connected_fraction,fitness");
  std::vector<std::array<double, 2>> last;
  int generations_seen = -1, last_generation = -1;
  while (std::getline(csv, line)) {
    std::stringstream row(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(row, cell, ',')) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 5u) << line;
    if (static_cast<int>(v[0]) != last_generation) {
      ++generations_seen;
      last_generation = static_cast<int>(v[0]);
      last.clear();
    }
    EXPECT_GT(v[2], 0.0) << "coverage is mapped for NSGA-II even with a fitness that does not map";
    last.push_back({v[2], v[3]});
  }
  EXPECT_EQ(generations_seen, 2);  // generations 0..2
  // the front of a generation: no point dominates another
  for (const auto& a : last)
    for (const auto& b : last)
      EXPECT_FALSE(a[0] >= b[0] && a[1] >= b[1] && (a[0] > b[0] || a[1] > b[1]));
  std::ifstream fj(dir + "/pareto_front.json");
  const auto front = nlohmann::json::parse(fj);
  EXPECT_EQ(front["generation"], 2);
  ASSERT_EQ(front["front"].size(), last.size());
  // each front genome replays as a genome file of its own
  {
    std::ofstream g(dir + "/front0.json");
    g << front["front"][0]["genome"].dump();
  }
  const CliRun replay =
      swarmmap("replay " + dir + "/front0.json --arena environment_1 --steps 50 --seeds 1 --out " +
               dir + "/replay0");
  EXPECT_EQ(replay.code, 0) << replay.output;
  // the GA writes no front
  const std::string ga = temp_dir("ga_nofront");
  ASSERT_EQ(swarmmap("evolve quick --generations 1 --quiet --out " + ga).code, 0);
  EXPECT_FALSE(std::filesystem::exists(ga + "/pareto.csv"));
}

TEST(Cli, EvolveIsReproducibleWhateverTheThreads) {
  const std::string a = temp_dir("evo_a"), b = temp_dir("evo_b");
  ASSERT_EQ(swarmmap("evolve quick --generations 2 --threads 1 --quiet --out " + a).code, 0);
  ASSERT_EQ(swarmmap("evolve quick --generations 2 --threads 2 --quiet --out " + b).code, 0);
  auto stats = [](const std::string& d) {
    std::ifstream in(d + "/generations.csv");
    std::string all, line;
    while (std::getline(in, line)) all += line.substr(0, line.rfind(',')) + "\n";  // drop wall_s
    return all;
  };
  EXPECT_EQ(stats(a), stats(b));
  std::ifstream ga(a + "/best_genome.json"), gb(b + "/best_genome.json");
  EXPECT_EQ(nlohmann::json::parse(ga)["genes"], nlohmann::json::parse(gb)["genes"]);
}

TEST(Cli, CtrlCStopsAfterTheCurrentGenerationWithOutputsIntact) {
  const std::string dir = temp_dir("sigint");
  std::filesystem::create_directories(dir);
  const std::string cmd = std::string(SWARM_BINARY_DIR) +
                          "/swarmmap evolve quick --generations 100000 " +
                          "--threads 1 --quiet --out " + dir;
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", ("exec " + cmd + " >/dev/null 2>&1").c_str(), nullptr);
    _exit(127);
  }
  // wait until two generations are on disk, then interrupt
  for (int k = 0; k < 600; ++k) {
    std::ifstream csv(dir + "/generations.csv");
    std::string line;
    int rows = -1;
    while (std::getline(csv, line)) ++rows;
    if (rows >= 2) break;
    usleep(50 * 1000);
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed instead of stopping";
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::ifstream csv(dir + "/generations.csv");
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) {
    ++rows;
    if (rows > 0) {
      EXPECT_EQ(std::count(line.begin(), line.end(), ','), 5) << line;
    }
  }
  EXPECT_GE(rows, 2);
  EXPECT_LT(rows, 100000);
  std::ifstream g(dir + "/best_genome.json");
  EXPECT_NO_THROW(nlohmann::json::parse(g));
  EXPECT_FALSE(std::filesystem::exists(dir + "/best_genome.json.tmp"));
}

TEST(Cli, ReplayRunsGenomesAndBaselinesOnSeveralSeeds) {
  const std::string evo = temp_dir("replay_evo"), out = temp_dir("replay_out"),
                    base = temp_dir("replay_base");
  ASSERT_EQ(swarmmap("evolve quick --generations 1 --quiet --out " + evo).code, 0);
  const CliRun r =
      swarmmap("replay " + evo + "/best_genome.json --arena env_c_central --steps 100 " +
               "--seeds 1,2 --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f :
       {"summary.json", "seed_1/trajectories.csv", "seed_1/map.png", "seed_2/metrics.json"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  std::ifstream s(out + "/summary.json");
  const auto summary = nlohmann::json::parse(s);
  EXPECT_EQ(summary["seeds"].size(), 2u);
  EXPECT_EQ(summary["arena"], "env_c_central");
  const double cov = summary["mean"]["coverage"].get<double>();
  EXPECT_GT(cov, 0.0);
  EXPECT_LE(cov, 1.0);
  const CliRun b = swarmmap(
      "replay --controller random --arena env_c_central --steps 100 "
      "--seeds 1,2 --out " +
      base);
  EXPECT_EQ(b.code, 0) << b.output;
  EXPECT_EQ(swarmmap("replay --controller dance --arena empty --out " + base).code, 2);
  EXPECT_EQ(swarmmap("replay /no/genome.json --arena empty --out " + base).code, 2);
}

// The rows of trajectories.csv at `step` (without the header).
std::vector<std::string> csv_rows_at(const std::string& file, int step) {
  std::ifstream in(file);
  std::vector<std::string> out;
  std::string line;
  const std::string prefix = std::to_string(step) + ",";
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) == 0) out.push_back(line);
  return out;
}

// the IR columns of a row (what the robot sensed before the step)
std::string ir_columns(const std::string& row) {
  size_t at = 0;
  for (int comma = 0; comma < 5; ++comma) at = row.find(',', at) + 1;
  return row.substr(at);
}

TEST(Cli, ReplayBranchesFromTheRunsStateAtStepK) {
  const std::string plain = temp_dir("branch_plain"), out = temp_dir("branch_out");
  const std::string run = "replay explore_map --arena heldout_hall --steps 300 --seeds 3 ";
  ASSERT_EQ(swarmmap(run + "--out " + plain).code, 0);
  const CliRun then = swarmmap(run + "--from-step 120 --then frontier --out " + out);
  ASSERT_EQ(then.code, 0) << then.output;
  EXPECT_NE(then.output.find("seed 3 branch 1: fitness"), std::string::npos) << then.output;
  // the run itself is as without branches
  const auto rows = [](const std::string& dir, int step) {
    return csv_rows_at(dir + "/seed_3/trajectories.csv", step);
  };
  EXPECT_EQ(rows(plain, 300), rows(out, 300));
  EXPECT_EQ(rows(plain, 120), rows(out, 120));
  // the branch starts from the run's state at step 120: at step 121 its robots sensed what the
  // run's did, then the frontier planner drove them elsewhere
  const std::string branch = out + "/seed_3/branch_1";
  const auto first = csv_rows_at(branch + "/trajectories.csv", 121);
  const auto trunk = rows(out, 121);
  ASSERT_EQ(first.size(), trunk.size());
  ASSERT_FALSE(first.empty());
  for (size_t i = 0; i < first.size(); ++i) EXPECT_EQ(ir_columns(first[i]), ir_columns(trunk[i]));
  EXPECT_TRUE(csv_rows_at(branch + "/trajectories.csv", 120).empty());
  EXPECT_EQ(csv_rows_at(branch + "/trajectories.csv", 300).size(), trunk.size());
  EXPECT_NE(csv_rows_at(branch + "/trajectories.csv", 300), rows(out, 300));
  for (const char* f : {"map.png", "map.json", "metrics.json"})
    EXPECT_TRUE(std::filesystem::exists(branch + "/" + f)) << f;
  std::ifstream s(out + "/summary.json");
  const auto summary = nlohmann::json::parse(s);
  EXPECT_EQ(summary["branch"]["at_step"], 120);
  EXPECT_EQ(summary["branch"]["then"], "frontier");
  EXPECT_EQ(summary["branch"]["noise"], "the run's");
  ASSERT_EQ(summary["seeds"][0]["branches"].size(), 1u);
  std::ifstream bm(branch + "/metrics.json");
  EXPECT_EQ(nlohmann::json::parse(bm)["coverage"], summary["seeds"][0]["branches"][0]["coverage"]);

  // --branches 2: the genome's own controllers, each branch with its noise drawn anew
  const std::string luck = temp_dir("branch_luck");
  const CliRun two = swarmmap(run + "--from-step 120 --branches 2 --out " + luck);
  ASSERT_EQ(two.code, 0) << two.output;
  const auto b1 = csv_rows_at(luck + "/seed_3/branch_1/trajectories.csv", 300);
  const auto b2 = csv_rows_at(luck + "/seed_3/branch_2/trajectories.csv", 300);
  ASSERT_FALSE(b1.empty());
  EXPECT_NE(b1, b2);
  EXPECT_NE(b1, rows(out, 300));
  // and again: the same branches, bit for bit
  const std::string again = temp_dir("branch_again");
  ASSERT_EQ(swarmmap(run + "--from-step 120 --branches 2 --out " + again).code, 0);
  EXPECT_EQ(csv_rows_at(again + "/seed_3/branch_2/trajectories.csv", 300), b2);

  // refused, naming the option
  for (const char* bad :
       {"--then frontier", "--branches 2", "--from-step 0 --branches 2",
        "--from-step 300 --branches 2", "--from-step 120", "--from-step 120 --then nosuch",
        "--from-step 120 --branches 101", "--engine enki --from-step 120 --branches 2"}) {
    const CliRun r = swarmmap(run + bad + " --out " + luck);
    EXPECT_EQ(r.code, 2) << bad << "\n" << r.output;
    EXPECT_NE(r.output.find("--"), std::string::npos) << bad << "\n" << r.output;
  }
}

TEST(Cli, ReplayAndBenchmarkRunAnyControllerUnderEachLocalisation) {
  const std::string out = temp_dir("replay_localisation");
  const CliRun odo = swarmmap(
      "replay --controller cohesive --arena env_c_central --steps 200 --seeds 1 "
      "--localisation odometry_rab --out " +
      out);
  ASSERT_EQ(odo.code, 0) << odo.output;
  EXPECT_NE(odo.output.find("pose error mean"), std::string::npos) << odo.output;
  std::ifstream in(out + "/summary.json");
  const auto summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["localisation"], "odometry_rab");
  EXPECT_GT(summary["mean"]["pose_error_mean_m"].get<double>(), 0.0);
  const CliRun bad =
      swarmmap("replay --controller cohesive --arena empty --localisation gps --out " + out);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("--localisation"), std::string::npos) << bad.output;
  // the benchmark: every contender under the mode, its pose error in the tables
  const CliRun bench = swarmmap(
      "benchmark --controller cohesive --baselines random --suite heldout --localisation odometry "
      "--json " +
      out + "/bench.json --quiet");
  ASSERT_EQ(bench.code, 0) << bench.output;
  std::ifstream bj(out + "/bench.json");
  const auto doc = nlohmann::json::parse(bj);
  EXPECT_EQ(doc["localisation"], "odometry");
  EXPECT_GT(doc["overall"]["cohesive"]["pose_error_mean_m"]["mean"].get<double>(), 0.0);
}

// --plots DIR: the benchmark's coverage over time and coverage against connected fraction as
// PNGs; the JSON carries each run's coverage curve (a sample a second) for the dashboard's.
TEST(Cli, BenchmarkPlotsAreWrittenAndItsRunsCarryCoverageCurves) {
  const std::string out = temp_dir("bench_plots");
  std::filesystem::create_directories(out);
  const CliRun bench =
      swarmmap("benchmark --controller cohesive --baselines random --suite heldout --plots " + out +
               "/plots --json " + out + "/bench.json --quiet");
  ASSERT_EQ(bench.code, 0) << bench.output;
  for (const char* f : {"coverage_over_time.png", "coverage_vs_connected.png"}) {
    const auto size = png_size(out + "/plots/" + f);
    EXPECT_EQ(size.first, 1000) << f;
    EXPECT_EQ(size.second, 600) << f;
  }
  std::ifstream bj(out + "/bench.json");
  const auto doc = nlohmann::json::parse(bj);
  EXPECT_EQ(doc["curve_interval_s"], 1.0);
  ASSERT_FALSE(doc["runs"].empty());
  for (const auto& run : doc["runs"]) {
    const auto& curve = run["coverage_curve"];
    ASSERT_EQ(curve.size(), 100u);  // 1000 steps of 0.1 s: a sample a second
    // (coverage may dip by a cell or two as evidence changes a cell back to unknown)
    for (size_t k = 1; k < curve.size(); ++k)
      EXPECT_GE(curve[k].get<double>(), curve[k - 1].get<double>() - 0.01);
    EXPECT_NEAR(curve.back().get<double>(), run["coverage"].get<double>(), 0.02);
  }
  EXPECT_EQ(doc["localised"], false);
}

TEST(Cli, RenderMakesTheServersPicturesFromResultFiles) {
  const std::string run = temp_dir("render_run"), evo = temp_dir("render_evo"),
                    out = temp_dir("render_out");
  std::filesystem::create_directories(out);
  ASSERT_EQ(
      swarmmap("replay --controller braitenberg --arena env_c_central --steps 80 --out " + run)
          .code,
      0);
  ASSERT_EQ(swarmmap("evolve quick --generations 2 --quiet --out " + evo).code, 0);
  const CliRun map =
      swarmmap("render map " + run + "/seed_1/map.json --arena env_c_central " + "--trajectories " +
               run + "/seed_1/trajectories.csv --size 300 " + "--out " + out + "/map.png");
  ASSERT_EQ(map.code, 0) << map.output;
  // the arena's aspect ratio kept: 1.24 x 2.04 m incl. walls, 300 px on the long side, and the
  // scale bar's band below it (3.2 x its 7 px text: 23 px)
  EXPECT_EQ(png_size(out + "/map.png"), std::make_pair(182, 300 + 23));
  const CliRun fit =
      swarmmap("render fitness " + evo + "/generations.csv --width 400 --height 200 " + "--out " +
               out + "/fitness.png");
  ASSERT_EQ(fit.code, 0) << fit.output;
  EXPECT_EQ(png_size(out + "/fitness.png"), std::make_pair(400, 200));
  const CliRun arena = swarmmap("render arena empty --robots 3 --width 320 --height 240 --out " +
                                out + "/arena.png");
  ASSERT_EQ(arena.code, 0) << arena.output;
  EXPECT_EQ(png_size(out + "/arena.png"), std::make_pair(320, 240));
  // bad input: exit 2, naming what is wrong
  const CliRun size =
      swarmmap("render map " + run + "/seed_1/map.json --size 5 --out " + out + "/x.png");
  EXPECT_EQ(size.code, 2);
  EXPECT_NE(size.output.find("--size"), std::string::npos) << size.output;
  const CliRun not_map = swarmmap("render map " + run + "/summary.json --out " + out + "/x.png");
  EXPECT_EQ(not_map.code, 2);
  EXPECT_NE(not_map.output.find("width"), std::string::npos) << not_map.output;
  EXPECT_EQ(swarmmap("render fitness " + run + "/summary.json --out " + out + "/x.png").code, 2);
  EXPECT_EQ(swarmmap("render arena atlantis --out " + out + "/x.png").code, 2);
  EXPECT_EQ(swarmmap("render paint --out " + out + "/x.png").code, 2);
}

}  // namespace
}  // namespace swarm::testing::cli
