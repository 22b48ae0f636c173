#include "swarm/map_inputs.h"

#include <cmath>
#include <string>

#include "swarm/mapper.h"

namespace swarm {

Problems validate(const MapInputsSpec& s) {
  Problems out;
  if (s.sectors != 0 && (s.sectors < 2 || s.sectors > kMaxMapSectors))
    out.push_back({"sectors", "must be 0 (off) or in [2, " + std::to_string(kMaxMapSectors) + "]"});
  if (!std::isfinite(s.radius_m) || s.radius_m < 0.05 || s.radius_m > SharedMapper::kBlockRing_m)
    out.push_back({"radius_m", "must be in [0.05, 2]"});
  return out;
}

MapInputs::MapInputs(const MapInputsSpec& spec) : spec_(spec) {
  const double width = 2.0 * kPi / std::max(1, spec.sectors);
  for (int s = 0; s < spec.sectors; ++s)
    for (double ring : {0.5, 1.0})
      for (double side : {-0.25, 0.25}) {
        const double a = (s + side) * width;
        offsets_.push_back(
            {ring * spec.radius_m * std::cos(a), ring * spec.radius_m * std::sin(a)});
      }
}

void MapInputs::compute(const SensorFrame& f, double* out) const {
  const SwarmView* v = f.swarm;
  if (!v || !v->map || f.robot >= v->robots()) {
    for (int s = 0; s < spec_.sectors; ++s) out[s] = 0.0;
    return;
  }
  const Vec2 p = (*v->poses)[f.robot].position();
  const Vec2 h = (*v->headings)[f.robot];
  // (the blocks' ring keeps every sample within the array: radius_m <= kBlockRing_m)
  const SharedMapper::BlockView b = v->map->blocks();
  const Vec2* o = offsets_.data();
  constexpr double kPerSample =
      1.0 / (kSamplesPerSector * SharedMapper::kBlockCells * SharedMapper::kBlockCells);
  for (int s = 0; s < spec_.sectors; ++s) {
    int known = 0;
    for (int k = 0; k < kSamplesPerSector; ++k, ++o)
      known += b.known[b.index(p + rotate(*o, h.x, h.y))];
    out[s] = 1.0 - known * kPerSample;
  }
}

}  // namespace swarm
