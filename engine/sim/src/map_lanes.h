// A robot's eight IR rays as the mapper traces them, set up in lanes: where each starts and
// ends, in world and in working-grid cells, and the start of its fast cell walk
// (fast_walk_start() of mapping.h for the eight at once). Scalar, SSE2 and AVX2 kernels (as for
// the IR casting, ray_lanes.h) give the same values bit for bit as the scalar code.
#pragma once

#include <cstdint>

#include "swarm/base.h"
#include "swarm/epuck.h"

namespace swarm {

struct MapRays {
  // ends(): origins, unit directions and the ends at full range (world frame)
  alignas(32) double ox[kNumIr], oy[kNumIr], dx[kNumIr], dy[kNumIr], ex[kNumIr], ey[kNumIr];
  // cells(), from the ends as the caller left them: in cells of the working grid
  alignas(32) double fx[kNumIr], fy[kNumIr], tx[kNumIr], ty[kNumIr];
  // the walk's crossing parameters times FastWalkStart::kOne (still doubles)
  alignas(32) double t_x[kNumIr], t_y[kNumIr], d_x[kNumIr], d_y[kNumIr];
  alignas(32) int i[kNumIr], j[kNumIr], ie[kNumIr], je[kNumIr];
  int inside = 0;  // bit k: ray k starts and ends within the fast walk's margin
};

// What ends() and cells() need besides the rays and the mounts: the working grid's frame.
struct MapRayFrame {
  double range_m;
  double origin_x_m, origin_y_m, inv_res, pad;  // cell = (world - origin) * inv_res + pad
  // both ends in [1, max) walk fast: the fast walk needs a cell of margin around both ends (at
  // a near-tie its rounding may step to a diagonal neighbour of the exact path, and it must
  // never leave the grid's memory)
  double fast_max_x, fast_max_y;
};

struct MapLaneKernels {
  // the rays of a robot at (x, y) with heading (c, s)
  void (*ends)(MapRays& rays, const MapRayFrame& frame, double x, double y, double c, double s);
  void (*cells)(MapRays& rays, const MapRayFrame& frame);
};

// The kernels of a level (the best below it that this build and CPU have).
MapLaneKernels map_lane_kernels(SimdLevel level);

#if defined(SWARM_AVX2_KERNELS)
extern const MapLaneKernels kMapLanesAvx2;  // lanes_avx2.cc
#endif

}  // namespace swarm
