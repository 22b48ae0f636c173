// A benchmark's results as JSON (what the CLI writes and a suite replay stores) and as the text
// table the CLI prints.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "swarm/benchmark.h"

namespace swarm::jobs {

// {"contenders", "arenas", "seeds", "overall": {name: {metric: {mean, std, n}}},
//  "per_arena": [{arena, name: {metric: ...}}], "comparisons": [...], "runs": [...]}
nlohmann::json benchmark_json(const BenchmarkResults& r, const BenchmarkSummary& s);

// Per arena and overall mean +- std of every metric, then the paired tests.
std::string benchmark_text(const BenchmarkResults& r, const BenchmarkSummary& s);

}  // namespace swarm::jobs
