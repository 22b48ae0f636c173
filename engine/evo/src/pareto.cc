#include "swarm/optimizer.h"

#include "swarm/base.h"

namespace swarm {

bool dominates(const Objectives& a, const Objectives& b) {
  SWARM_ASSERT(a.size() == b.size(), "dominates: points of different dimensions");
  bool better = false;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) {
    if (a[i] < b[i]) return false;
    if (a[i] > b[i]) better = true;
  }
  return better;
}

std::vector<int> non_dominated(const std::vector<Objectives>& points) {
  // a generation is at most a few hundred genomes: the quadratic scan is microseconds
  std::vector<int> out;
  for (size_t i = 0; i < points.size(); ++i) {
    bool dominated = false;
    for (size_t j = 0; j < points.size() && !dominated; ++j)
      dominated = j != i && dominates(points[j], points[i]);
    if (!dominated) out.push_back(static_cast<int>(i));
  }
  return out;
}

}  // namespace swarm
