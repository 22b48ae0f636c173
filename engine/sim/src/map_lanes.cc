#include "map_lanes.h"

#include <algorithm>

#include "lanes.h"
#include "map_lanes_body.h"

namespace swarm {

namespace {

template <class V>
MapLaneKernels kernels_of() {
  return {[](MapRays& r, const MapRayFrame& f, double x, double y, double c, double s) {
            lanes::MapBody<V>::ends(r, f, x, y, c, s);
          },
          [](MapRays& r, const MapRayFrame& f) { lanes::MapBody<V>::cells(r, f); }};
}

}  // namespace

MapLaneKernels map_lane_kernels(SimdLevel level) {
  const int l = std::min(static_cast<int>(level), static_cast<int>(best_simd_level()));
#if defined(SWARM_AVX2_KERNELS)
  if (l >= static_cast<int>(SimdLevel::kAvx2)) return kMapLanesAvx2;
#endif
#if defined(__SSE2__)
  if (l >= static_cast<int>(SimdLevel::kSse2)) return kernels_of<Sse2>();
#endif
  (void)l;
  return kernels_of<Scalar>();
}

}  // namespace swarm
