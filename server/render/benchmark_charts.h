// The plots people in exploration read of a benchmark (Explore-Bench and the exploration papers
// draw both): coverage over time per contender, the mean over its runs with a band of one
// standard deviation; and coverage against connected fraction, a dot per run and a marker per
// contender's mean. Charts for GlRenderer::chart (the CLI's --plots) from BenchmarkResults.
#pragma once

#include "render/scenes.h"
#include "swarm/benchmark.h"

namespace swarm::render {

// Contender c's colour in both charts (and the dashboard's, which uses the same palette).
std::array<uint8_t, 3> contender_colour(size_t c);

Chart coverage_over_time_chart(const BenchmarkResults& r);
Chart coverage_against_connected_chart(const BenchmarkResults& r);

}  // namespace swarm::render
