// A shared map as a plain PNG (libpng): one pixel per cell, unknown grey, free white, occupied
// black, visited cells light blue. Row 0 is the lowest y, so y grows downwards as the report
// draws its arena. Richer off-screen rendering comes with the dashboard.
#pragma once

#include <string>

#include "swarm/occupancy_grid.h"

namespace swarm::render {

// Writes `path`; returns false (and a message in `error`) on failure.
bool write_map_png(const OccupancyGrid& grid, const std::string& path, std::string* error,
                   int scale = 2);

}  // namespace swarm::render
