// The eight IR rays of one robot tested at once against one axis-aligned box or one circle
// (SSE2, which every x86-64 CPU has; elsewhere the scalar tests of geometry.h). Each lane does
// the scalar test's operations in its order, so every result is the same bit for bit.
#pragma once

#include "swarm/epuck.h"
#include "swarm/geometry.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace swarm {

// out[s] = 1 / v[s] for the eight rays (IEEE division in both paths: the same values).
inline void reciprocals(const double* v, double* out) {
#if defined(__SSE2__)
  const __m128d one = _mm_set1_pd(1.0);
  for (int s = 0; s < kNumIr; s += 2) _mm_store_pd(out + s, _mm_div_pd(one, _mm_load_pd(v + s)));
#else
  for (int s = 0; s < kNumIr; ++s) out[s] = 1.0 / v[s];
#endif
}

// ray_box() for an axis-aligned box on all eight rays, with the rays' reciprocal directions
// given. Calls hit(s, t) for each ray s that enters the box
// within [0, max_t[s]]. The arrays hold kNumIr values each and are 16-byte aligned.
template <class Hit>
inline void aligned_box_hits(const Box2& b, const double* ox, const double* oy, const double* dx,
                             const double* dy, const double* inv_x, const double* inv_y,
                             const double* max_t, Hit&& hit) {
#if defined(__SSE2__)
  const __m128d zero = _mm_setzero_pd();
  const __m128d cx = _mm_set1_pd(b.center.x), cy = _mm_set1_pd(b.center.y);
  const __m128d hx = _mm_set1_pd(b.half_extents.x), hy = _mm_set1_pd(b.half_extents.y);
  const __m128d mhx = _mm_set1_pd(-b.half_extents.x), mhy = _mm_set1_pd(-b.half_extents.y);
  // clips [enter, exit] along one axis (clip_slab); returns the lanes where something is left
  auto clip = [&](__m128d o, __m128d d, __m128d inv, __m128d h, __m128d mh, __m128d& enter,
                  __m128d& exit) {
    const __m128d t0 = _mm_mul_pd(_mm_sub_pd(mh, o), inv);
    const __m128d t1 = _mm_mul_pd(_mm_sub_pd(h, o), inv);
    const __m128d lo = _mm_min_pd(t1, t0);  // t0 > t1 ? t1 : t0
    const __m128d hi = _mm_max_pd(t0, t1);  // t0 > t1 ? t0 : t1
    const __m128d flat = _mm_cmpeq_pd(d, zero);
    const __m128d inside = _mm_and_pd(_mm_cmpge_pd(o, mh), _mm_cmple_pd(o, h));
    const __m128d new_enter = _mm_max_pd(lo, enter);  // lo > enter ? lo : enter
    const __m128d new_exit = _mm_min_pd(hi, exit);    // hi < exit ? hi : exit
    enter = _mm_or_pd(_mm_and_pd(flat, enter), _mm_andnot_pd(flat, new_enter));
    exit = _mm_or_pd(_mm_and_pd(flat, exit), _mm_andnot_pd(flat, new_exit));
    return _mm_or_pd(_mm_and_pd(flat, inside), _mm_andnot_pd(flat, _mm_cmple_pd(enter, exit)));
  };
  for (int s = 0; s < kNumIr; s += 2) {
    const __m128d lx = _mm_sub_pd(_mm_load_pd(ox + s), cx);
    const __m128d ly = _mm_sub_pd(_mm_load_pd(oy + s), cy);
    __m128d enter = zero, exit = _mm_load_pd(max_t + s);
    const __m128d ok_x =
        clip(lx, _mm_load_pd(dx + s), _mm_load_pd(inv_x + s), hx, mhx, enter, exit);
    const __m128d ok_y =
        clip(ly, _mm_load_pd(dy + s), _mm_load_pd(inv_y + s), hy, mhy, enter, exit);
    const int lanes = _mm_movemask_pd(_mm_and_pd(ok_x, ok_y));
    if (lanes == 0) continue;
    alignas(16) double t[2];
    _mm_store_pd(t, enter);
    if (lanes & 1) hit(s, t[0]);
    if (lanes & 2) hit(s + 1, t[1]);
  }
#else
  (void)inv_x, (void)inv_y;
  for (int s = 0; s < kNumIr; ++s) {
    const double t = ray_box({ox[s], oy[s]}, {dx[s], dy[s]}, max_t[s], b);
    if (t >= 0.0) hit(s, t);
  }
#endif
}

// ray_circle() on all eight rays (unit directions): calls hit(s, t) for each ray s that meets
// the circle within [0, max_t[s]]. The same array layout as aligned_box_hits().
template <class Hit>
inline void circle_hits(Vec2 center, double radius, const double* ox, const double* oy,
                        const double* dx, const double* dy, const double* max_t, Hit&& hit) {
#if defined(__SSE2__)
  const __m128d zero = _mm_setzero_pd();
  const __m128d cx = _mm_set1_pd(center.x), cy = _mm_set1_pd(center.y);
  const __m128d r2 = _mm_set1_pd(radius * radius);
  for (int s = 0; s < kNumIr; s += 2) {
    const __m128d ocx = _mm_sub_pd(_mm_load_pd(ox + s), cx);
    const __m128d ocy = _mm_sub_pd(_mm_load_pd(oy + s), cy);
    const __m128d c = _mm_sub_pd(_mm_add_pd(_mm_mul_pd(ocx, ocx), _mm_mul_pd(ocy, ocy)), r2);
    const __m128d b =
        _mm_add_pd(_mm_mul_pd(_mm_load_pd(dx + s), ocx), _mm_mul_pd(_mm_load_pd(dy + s), ocy));
    const __m128d disc = _mm_sub_pd(_mm_mul_pd(b, b), c);
    const __m128d inside = _mm_cmple_pd(c, zero);  // starts inside or on the circle: t = 0
    // towards the circle and meeting it (lanes where disc < 0 take sqrt of a negative: masked)
    const __m128d meets = _mm_and_pd(_mm_cmplt_pd(b, zero), _mm_cmpge_pd(disc, zero));
    const int maybe = _mm_movemask_pd(_mm_or_pd(inside, meets));
    if (maybe == 0) continue;
    const __m128d t = _mm_div_pd(c, _mm_add_pd(_mm_sub_pd(zero, b), _mm_sqrt_pd(disc)));
    const __m128d within = _mm_and_pd(meets, _mm_cmple_pd(t, _mm_load_pd(max_t + s)));
    const int in = _mm_movemask_pd(inside), lanes = _mm_movemask_pd(within);
    alignas(16) double ts[2];
    _mm_store_pd(ts, t);
    for (int l = 0; l < 2; ++l) {
      if (in >> l & 1)
        hit(s + l, 0.0);
      else if (lanes >> l & 1)
        hit(s + l, ts[l]);
    }
  }
#else
  for (int s = 0; s < kNumIr; ++s) {
    const double t = ray_circle({ox[s], oy[s]}, {dx[s], dy[s]}, max_t[s], center, radius);
    if (t >= 0.0) hit(s, t);
  }
#endif
}

}  // namespace swarm
