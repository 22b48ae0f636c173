// The mapper's ray set-up, written once over a lane type V of lanes.h (map_lanes.cc
// instantiates it scalar and SSE2, lanes_avx2.cc AVX2). Each lane does the scalar code's
// operations in its order: SharedMapper::update()'s ray geometry and trace()'s conversion to
// cells, then fast_walk_start().
#pragma once

#include "map_lanes.h"
#include "ray_lanes_body.h"
#include "swarm/mapping.h"

namespace swarm {
namespace lanes {

template <class V>
struct MapBody {
  using D = typename V::D;
  using M = typename V::M;
  static constexpr int W = V::kWidth;

  static void ends(MapRays& r, const MapRayFrame& f, double x, double y, double c, double s) {
    aim_rays<V>(x, y, c, s, r.ox, r.oy, r.dx, r.dy);
    const D range = V::set1(f.range_m);
    for (int k = 0; k < kNumIr; k += W) {  // end = o + d * range
      V::store(r.ex + k, V::add(V::load(r.ox + k), V::mul(V::load(r.dx + k), range)));
      V::store(r.ey + k, V::add(V::load(r.oy + k), V::mul(V::load(r.dy + k), range)));
    }
  }

  static void cells(MapRays& r, const MapRayFrame& f) {
    const D x0 = V::set1(f.origin_x_m), y0 = V::set1(f.origin_y_m);
    const D inv = V::set1(f.inv_res), pad = V::set1(f.pad);
    const D zero = V::set1(0.0), one = V::set1(1.0), hx = V::set1(f.fast_max_x);
    const D hy = V::set1(f.fast_max_y);
    const D cap = V::set1(FastWalkStart::kCap), scale = V::set1(FastWalkStart::kOne);
    int inside = 0;
    for (int k = 0; k < kNumIr; k += W) {
      const D fx = V::add(V::mul(V::sub(V::load(r.ox + k), x0), inv), pad);
      const D fy = V::add(V::mul(V::sub(V::load(r.oy + k), y0), inv), pad);
      const D tx = V::add(V::mul(V::sub(V::load(r.ex + k), x0), inv), pad);
      const D ty = V::add(V::mul(V::sub(V::load(r.ey + k), y0), inv), pad);
      const M ok = V::band(
          V::band(V::band(V::ge(fx, one), V::ge(fy, one)), V::band(V::ge(tx, one), V::ge(ty, one))),
          V::band(V::band(V::lt(fx, hx), V::lt(tx, hx)), V::band(V::lt(fy, hy), V::lt(ty, hy))));
      inside |= V::bits(ok) << k;
      V::store(r.fx + k, fx), V::store(r.fy + k, fy), V::store(r.tx + k, tx);
      V::store(r.ty + k, ty);
      V::store_int(r.i + k, fx), V::store_int(r.j + k, fy);
      V::store_int(r.ie + k, tx), V::store_int(r.je + k, ty);
      // fast_walk_start(): the first boundary ahead on each axis and the step between them
      auto axis = [&](D from, D to, double* t_out, double* d_out) {
        const D d = V::sub(to, from);
        const D a = V::abs(d);
        const D rel = V::sub(from, V::trunc(from));  // within the first cell, [0, 1)
        const D b = V::select(V::gt(d, zero), V::sub(one, rel), rel);
        const M moves = V::gt(a, zero);
        V::store(t_out + k, V::mul(V::min(V::select(moves, V::div(b, a), cap), cap), scale));
        V::store(d_out + k, V::mul(V::min(V::select(moves, V::div(one, a), cap), cap), scale));
      };
      axis(fx, tx, r.t_x, r.d_x);
      axis(fy, ty, r.t_y, r.d_y);
    }
    r.inside = inside;
  }
};

}  // namespace lanes
}  // namespace swarm
