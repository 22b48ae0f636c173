// The cast kernel, written once over a lane type V of lanes.h (ray_lanes.cc instantiates it
// scalar and SSE2, lanes_avx2.cc AVX2).
#pragma once

#include "ray_lanes.h"
#include "swarm/controller.h"

namespace swarm {
namespace lanes {

// Origins p + rotate(mount, c, s) and directions rotate(direction, c, s) of a robot's rays at
// p = (x, y), as Vec2's operators compute them (the caster's and the mapper's rays alike).
template <class V>
void aim_rays(double x, double y, double c, double s, double* ox, double* oy, double* dx,
              double* dy) {
  const IrMountLanes& m = ir_mount_lanes();
  const typename V::D px = V::set1(x), py = V::set1(y), cv = V::set1(c), sv = V::set1(s);
  for (int k = 0; k < kNumIr; k += V::kWidth) {
    const typename V::D mx = V::load(m.x + k), my = V::load(m.y + k);
    const typename V::D ux = V::load(m.dir_x + k), uy = V::load(m.dir_y + k);
    V::store(ox + k, V::add(px, V::sub(V::mul(cv, mx), V::mul(sv, my))));
    V::store(oy + k, V::add(py, V::add(V::mul(sv, mx), V::mul(cv, my))));
    V::store(dx + k, V::sub(V::mul(cv, ux), V::mul(sv, uy)));
    V::store(dy + k, V::add(V::mul(sv, ux), V::mul(cv, uy)));
  }
}

template <class V>
struct CastBody {
  using D = typename V::D;
  using M = typename V::M;
  static constexpr int W = V::kWidth;

  // the nearest-hit rule: a hit at t >= 0 is taken where the ray has none yet or t is nearer
  static void offer(RayLanes& r, int s, M lanes, D t, double kind, double id) {
    const D zero = V::set1(0.0);
    const D found = V::load(r.found + s), dist = V::load(r.dist + s);
    const M none = V::eq(found, zero);
    const M take = V::band(lanes, V::band(V::ge(t, zero), V::bor(none, V::lt(t, dist))));
    if (V::bits(take) == 0) return;
    V::store(r.dist + s, V::select(take, t, dist));
    V::store(r.found + s, V::select(take, V::set1(1.0), found));
    V::store(r.kind + s, V::select(take, V::set1(kind), V::load(r.kind + s)));
    V::store(r.id + s, V::select(take, V::set1(id), V::load(r.id + s)));
  }

  // clip_slab() along one axis for W rays: narrows [enter, exit]; the lanes where some is left
  static M clip(D o, D d, D inv, D h, D mh, D& enter, D& exit) {
    const D t0 = V::mul(V::sub(mh, o), inv);
    const D t1 = V::mul(V::sub(h, o), inv);
    const D lo = V::min(t1, t0);  // t0 > t1 ? t1 : t0
    const D hi = V::max(t0, t1);  // t0 > t1 ? t0 : t1
    const M flat = V::eq(d, V::set1(0.0));
    const M inside = V::band(V::ge(o, mh), V::le(o, h));
    enter = V::select(flat, enter, V::max(lo, enter));  // lo > enter ? lo : enter
    exit = V::select(flat, exit, V::min(hi, exit));     // hi < exit ? hi : exit
    return V::bor(V::band(flat, inside), V::bandnot(flat, V::le(enter, exit)));
  }

  // ray_box() of an axis-aligned box, whose frame only shifts the rays
  static void aligned_box(RayLanes& r, const Box2& b, double id) {
    const D cx = V::set1(b.center.x), cy = V::set1(b.center.y);
    const D hx = V::set1(b.half_extents.x), hy = V::set1(b.half_extents.y);
    const D mhx = V::set1(-b.half_extents.x), mhy = V::set1(-b.half_extents.y);
    for (int s = 0; s < kNumIr; s += W) {
      const D lx = V::sub(V::load(r.ox + s), cx), ly = V::sub(V::load(r.oy + s), cy);
      D enter = V::set1(0.0), exit = V::load(r.dist + s);
      const M ok_x = clip(lx, V::load(r.dx + s), V::load(r.inv_x + s), hx, mhx, enter, exit);
      const M ok_y = clip(ly, V::load(r.dy + s), V::load(r.inv_y + s), hy, mhy, enter, exit);
      offer(r, s, V::band(ok_x, ok_y), enter, IrHit::kStatic, id);
    }
  }

  // ray_circle() of a team-mate's body
  static void circle(RayLanes& r, Vec2 centre, double radius, double id) {
    const D zero = V::set1(0.0);
    const D cx = V::set1(centre.x), cy = V::set1(centre.y), r2 = V::set1(radius * radius);
    for (int s = 0; s < kNumIr; s += W) {
      const D ocx = V::sub(V::load(r.ox + s), cx), ocy = V::sub(V::load(r.oy + s), cy);
      const D c = V::sub(V::add(V::mul(ocx, ocx), V::mul(ocy, ocy)), r2);
      const D b = V::add(V::mul(V::load(r.dx + s), ocx), V::mul(V::load(r.dy + s), ocy));
      const D disc = V::sub(V::mul(b, b), c);
      const M inside = V::le(c, zero);  // starts inside or on the circle: t = 0
      // towards the circle and meeting it (lanes where disc < 0 take sqrt of a negative: masked)
      const M meets = V::band(V::lt(b, zero), V::ge(disc, zero));
      if (V::bits(V::bor(inside, meets)) == 0) continue;
      const D t = V::div(c, V::add(V::sub(zero, b), V::sqrt(disc)));
      const M within = V::band(meets, V::le(t, V::load(r.dist + s)));
      offer(r, s, V::bor(inside, within), V::select(inside, zero, t), IrHit::kRobot, id);
    }
  }

  static void aim(RayLanes& r, const RayAim& a) {
    aim_rays<V>(a.x, a.y, a.c, a.s, r.ox, r.oy, r.dx, r.dy);
    const D range = V::set1(a.range_m);
    for (int k = 0; k < kNumIr; k += W) V::store(r.dist + k, range);
  }

  static void cast(RayLanes& r, const RayTargets& g) {
    for (int s = 0; s < kNumIr; ++s) r.found[s] = 0.0, r.kind[s] = IrHit::kNone, r.id[s] = -1.0;
    bool have_inverse = false;
    for (int n = 0; n < g.num_boxes; ++n) {
      const int k = g.boxes[n];
      const Box2& b = g.statics[k];
      if (b.cos_yaw == 1.0 && b.sin_yaw == 0.0) {
        if (!have_inverse) {  // one reciprocal per ray serves every axis-aligned box
          const D one = V::set1(1.0);
          for (int s = 0; s < kNumIr; s += W) {
            V::store(r.inv_x + s, V::div(one, V::load(r.dx + s)));
            V::store(r.inv_y + s, V::div(one, V::load(r.dy + s)));
          }
          have_inverse = true;
        }
        aligned_box(r, b, k);
        continue;
      }
      for (int s = 0; s < kNumIr; ++s) {
        const double t = ray_box_one({r.ox[s], r.oy[s]}, {r.dx[s], r.dy[s]}, r.dist[s], b);
        if (t >= 0.0 && (r.found[s] == 0.0 || t < r.dist[s]))
          r.dist[s] = t, r.found[s] = 1.0, r.kind[s] = IrHit::kStatic, r.id[s] = k;
      }
    }
    for (int n = 0; n < g.num_mates; ++n) {
      const int j = g.mates[n];
      circle(r, g.robots[j], g.radius_m, j);
    }
  }
};

}  // namespace lanes
}  // namespace swarm
