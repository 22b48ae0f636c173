// `swarmmap render`: the server's images from result files, for batch use (maps with overlays and
// trajectories, 3D arena views, fitness plots), rendered off-screen with OSMesa.
#include <cstdio>
#include <fstream>
#include <sstream>

#include "app/args.h"
#include "cli/commands.h"
#include "config/arena_json.h"
#include "config/json_reader.h"
#include "render/gl_renderer.h"
#include "render/map_scene.h"
#include "swarm/simulation.h"

namespace swarm::cli {

namespace {

std::string read_file(const std::string& path, const char* what) {
  Problems problems;
  std::string text;
  if (!config::read_text_file(path, what, text, problems)) throw UsageError(to_string(problems[0]));
  return text;
}

// The columns of a CSV file by header name; every row must have them all.
std::vector<std::vector<std::string>> read_csv(const std::string& path,
                                               const std::vector<std::string>& want,
                                               const char* what) {
  std::ifstream in(path);
  if (!in) throw UsageError(std::string(what) + ": cannot read '" + path + "'");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');) header.push_back(cell);
  std::vector<size_t> index;
  for (const std::string& w : want) {
    size_t k = 0;
    while (k < header.size() && header[k] != w) ++k;
    if (k == header.size()) throw UsageError(std::string(what) + ": no column '" + w + "'");
    index.push_back(k);
  }
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) cells.push_back(cell);
    std::vector<std::string> row;
    for (size_t k : index) {
      if (k >= cells.size())
        throw UsageError(std::string(what) + ": short row " + std::to_string(rows.size() + 2));
      row.push_back(cells[k]);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

double number(const std::string& text, const char* what) {
  return parse_number(text, what, -1e300, 1e300);
}

std::unique_ptr<render::GlRenderer> renderer() {
  std::string error;
  auto gl = render::GlRenderer::create(error);
  if (!gl) throw std::runtime_error(error);
  return gl;
}

int write_png(const render::Image& img, const std::string& out) {
  const std::string bytes = render::encode_png(img);
  std::ofstream f(out, std::ios::binary);
  f << bytes;
  if (!f) throw std::runtime_error("cannot write " + out);
  std::printf("%s: %dx%d, %zu bytes\n", out.c_str(), img.width, img.height, bytes.size());
  return kExitOk;
}

int render_map(const std::vector<std::string>& argv) {
  if (argv.empty() || argv[0].rfind("--", 0) == 0)
    throw UsageError(
        "usage: swarmmap render map MAP.json [--arena NAME|FILE] "
        "[--trajectories trajectories.csv] [--size PX] [--overlay on|off] --out PNG");
  const Args args(std::vector<std::string>(argv.begin() + 1, argv.end()),
                  {"arena", "trajectories", "size", "overlay", "out"}, {});
  nlohmann::json doc;
  Problems problems;
  if (!config::parse_document(read_file(argv[0], "map"), doc, problems))
    throw UsageError(argv[0] + ": " + to_string(problems[0]));
  auto scene = render::map_scene_from_json(doc);
  if (!scene.ok()) throw UsageError(argv[0] + ": " + to_string(scene.problems[0]));
  render::MapImageOptions o;
  o.long_side_px = static_cast<int>(
      args.integer("size", o.long_side_px, render::kMinImagePx, render::kMaxImagePx));
  o.overlay = args.on_off("overlay", true);
  if (args.has("arena")) {
    auto a = config::load_arena(args.required("arena"));
    if (!a.ok()) throw UsageError("--arena: " + to_string(a.problems[0]));
    scene.value.arena = a.value;
    scene.value.has_arena = true;
  }
  if (args.has("trajectories")) {
    std::vector<std::vector<Pose2>> paths;
    for (const auto& row :
         read_csv(args.required("trajectories"), {"robot", "x", "y", "yaw"}, "--trajectories")) {
      const auto robot =
          static_cast<size_t>(parse_integer(row[0], "--trajectories robot", 0, kMaxRobots));
      if (paths.size() <= robot) paths.resize(robot + 1);
      paths[robot].push_back({number(row[1], "--trajectories x"),
                              number(row[2], "--trajectories y"),
                              number(row[3], "--trajectories yaw")});
    }
    render::set_paths(scene.value, paths);
  }
  return write_png(renderer()->map(scene.value, o), args.required("out"));
}

int render_fitness(const std::vector<std::string>& argv) {
  if (argv.empty() || argv[0].rfind("--", 0) == 0)
    throw UsageError(
        "usage: swarmmap render fitness generations.csv [--width W] [--height H] "
        "--out PNG");
  const Args args(std::vector<std::string>(argv.begin() + 1, argv.end()),
                  {"width", "height", "out"}, {});
  render::PlotOptions o;
  o.width_px = static_cast<int>(args.integer("width", 800, 64, render::kMaxImagePx));
  o.height_px = static_cast<int>(args.integer("height", 450, 64, render::kMaxImagePx));
  std::vector<render::PlotSeries> series = {{"best", {31, 119, 180}, {}, {}},
                                            {"mean", {44, 160, 44}, {}, {}},
                                            {"worst", {214, 39, 40}, {}, {}}};
  for (const auto& row : read_csv(argv[0], {"best", "mean", "worst"}, "generations.csv"))
    for (int k = 0; k < 3; ++k) series[k].y.push_back(number(row[k], "generations.csv"));
  return write_png(renderer()->fitness_plot(series, o), args.required("out"));
}

int render_arena(const std::vector<std::string>& argv) {
  if (argv.empty() || argv[0].rfind("--", 0) == 0)
    throw UsageError(
        "usage: swarmmap render arena NAME|FILE [--robots N] [--seed S] "
        "[--width W] [--height H] --out PNG");
  const Args args(std::vector<std::string>(argv.begin() + 1, argv.end()),
                  {"robots", "seed", "width", "height", "out"}, {});
  auto a = config::load_arena(argv[0]);
  if (!a.ok()) throw UsageError(argv[0] + ": " + to_string(a.problems[0]));
  render::ArenaScene scene;
  scene.arena = a.value;
  SimulationSpec spec;
  spec.arena = a.value;
  spec.robots = static_cast<int>(args.integer("robots", 4, 0, kMaxRobots));
  spec.seed = args.u64("seed", 1);
  if (spec.robots > 0) {
    // the start poses a trial with this seed would have
    auto sim = Simulation::create(spec, braitenberg_controllers(spec.epuck));
    if (!sim.ok()) throw UsageError("--robots: " + to_string(sim.problems[0]));
    scene.robots = sim.value->poses();
  }
  render::ArenaImageOptions o;
  o.width_px = static_cast<int>(args.integer("width", 800, 16, 2048));
  o.height_px = static_cast<int>(args.integer("height", 600, 16, 2048));
  return write_png(renderer()->arena(scene, o), args.required("out"));
}

}  // namespace

int render_main(const std::vector<std::string>& argv) {
  if (argv.empty()) throw UsageError("usage: swarmmap render map|fitness|arena ...");
  const std::vector<std::string> rest(argv.begin() + 1, argv.end());
  if (argv[0] == "map") return render_map(rest);
  if (argv[0] == "fitness") return render_fitness(rest);
  if (argv[0] == "arena") return render_arena(rest);
  throw UsageError("render: expected map, fitness or arena, got '" + argv[0] + "'");
}

}  // namespace swarm::cli
