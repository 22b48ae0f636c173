#include "map_lanes.h"

#include "lanes.h"
#include "map_lanes_body.h"
#include "ray_lanes.h"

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
#if defined(SWARM_AVX2_KERNELS)
  const MapLaneKernels* avx2 = &kMapLanesAvx2;
#else
  const MapLaneKernels* avx2 = nullptr;
#endif
  static const MapLaneKernels scalar = kernels_of<Scalar>();
#if defined(__SSE2__)
  static const MapLaneKernels sse2 = kernels_of<Sse2>();
  return *kernel_for<const MapLaneKernels*>(level, &scalar, &sse2, avx2);
#else
  return *kernel_for<const MapLaneKernels*>(level, &scalar, nullptr, avx2);
#endif
}

}  // namespace swarm
