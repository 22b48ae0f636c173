// Pareto dominance among objective vectors, all maximised (NSGA-II's fronts).
#pragma once

#include <vector>

#include "swarm/optimizer.h"

namespace swarm {

// a is at least as good as b in every objective and better in one.
bool dominates(const Objectives& a, const Objectives& b);

// The points no other point dominates (equal points are all kept), as ascending indices.
std::vector<int> non_dominated(const std::vector<Objectives>& points);

}  // namespace swarm
