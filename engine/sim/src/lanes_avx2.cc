// The engine's kernels with four lanes of AVX2 (lanes.h): the IR rays' cast and the mapper's
// ray set-up. This file alone is compiled with -mavx2 (and without FMA: the lanes round as the
// scalar code does), and only its unnamed namespace holds AVX2 code, so no function another
// file calls can come from here: a CPU without AVX2 never runs it.
#include "lanes.h"
#include "map_lanes_body.h"
#include "ray_lanes_body.h"

namespace swarm {

namespace {

void cast_avx2(RayLanes& rays, const RayTargets& targets) {
  lanes::CastBody<Avx2>::cast(rays, targets);
}

void aim_avx2(RayLanes& rays, const RayAim& aim) {
  lanes::CastBody<Avx2>::aim(rays, aim);
}

void map_ends_avx2(MapRays& rays, const MapRayFrame& frame, double x, double y, double c,
                   double s) {
  lanes::MapBody<Avx2>::ends(rays, frame, x, y, c, s);
}

void map_cells_avx2(MapRays& rays, const MapRayFrame& frame) {
  lanes::MapBody<Avx2>::cells(rays, frame);
}

}  // namespace

// (data, not functions: taking them runs no code of this file)
extern const CastKernel kCastAvx2 = cast_avx2;
extern const AimKernel kAimAvx2 = aim_avx2;
extern const MapLaneKernels kMapLanesAvx2 = {map_ends_avx2, map_cells_avx2};

}  // namespace swarm
