// The CLI's map pictures (evolve's best_map.png, replay's map.png), drawn by the server's
// renderer: north up, the arena's true walls and obstacles, the robots' paths and final poses,
// the scale bar. Where OSMesa cannot start, the plain cells (render/map_png.h), north up too,
// saying so once per process.
#pragma once

#include <filesystem>

#include "render/scenes.h"

namespace swarm::cli {

// Written through a temporary file and a rename (render/map_scene.h builds the scene).
void write_map_picture(const std::filesystem::path& file, const render::MapScene& scene);

}  // namespace swarm::cli
