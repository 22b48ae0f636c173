#include "swarm/controller.h"

#include <cmath>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "swarm/base.h"
#include "swarm/mapping.h"

namespace swarm {

Problems validate(const MapInputsSpec& s) {
  Problems out;
  if (s.sectors != 0 && (s.sectors < 2 || s.sectors > kMaxMapSectors))
    out.push_back({"sectors", "must be 0 (off) or in [2, " + std::to_string(kMaxMapSectors) + "]"});
  // (the mapper keeps the unknown shares of the blocks within its ring: no farther)
  static_assert(MapInputsSpec::kRadiusRange.max <= SharedMapper::kBlockRing_m);
  check_in(out, "radius_m", s.radius_m, MapInputsSpec::kRadiusRange);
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
  SWARM_ASSERT(out != nullptr, "map inputs need somewhere to go");
  const SwarmView* v = f.swarm;
  if (!v || !v->map) {
    for (int s = 0; s < spec_.sectors; ++s) out[s] = 0.0;
    return;
  }
  const Vec2 p = f.pose.position();
  const Vec2 h = f.heading;
  // (the blocks' ring keeps every sample within the array: radius_m <= kBlockRing_m)
  const SharedMapper::BlockView b = v->map->blocks();
  constexpr double kPerSample =
      1.0 / (kSamplesPerSector * SharedMapper::kBlockCells * SharedMapper::kBlockCells);
  static_assert(kSamplesPerSector % 2 == 0, "samples go two at a time");
  const Vec2* o = offsets_.data();
#if defined(__SSE2__)
  // two samples at a time: each lane does BlockView::index()'s operations in its order (the
  // same blocks, so the same inputs bit for bit)
  const __m128d c = _mm_set1_pd(h.x), sn = _mm_set1_pd(h.y);
  const __m128d px = _mm_set1_pd(p.x), py = _mm_set1_pd(p.y);
  const __m128d x0 = _mm_set1_pd(b.origin_x_m), y0 = _mm_set1_pd(b.origin_y_m);
  const __m128d inv = _mm_set1_pd(b.inv_block_m), zero = _mm_setzero_pd();
  const __m128d x_max = _mm_set1_pd(b.width - 1.0), y_max = _mm_set1_pd(b.height - 1.0);
  for (int s = 0; s < spec_.sectors; ++s) {
    int known = 0;
    for (int k = 0; k < kSamplesPerSector; k += 2, o += 2) {
      const __m128d a = _mm_loadu_pd(&o[0].x), d = _mm_loadu_pd(&o[1].x);
      const __m128d ox = _mm_unpacklo_pd(a, d), oy = _mm_unpackhi_pd(a, d);
      // p + rotate(o, h): (c x - s y, s x + c y)
      const __m128d wx = _mm_add_pd(px, _mm_sub_pd(_mm_mul_pd(c, ox), _mm_mul_pd(sn, oy)));
      const __m128d wy = _mm_add_pd(py, _mm_add_pd(_mm_mul_pd(sn, ox), _mm_mul_pd(c, oy)));
      // std::min(std::max(v, 0.0), max): max_pd(0, v) is v < 0 ? 0 : v, min_pd(max, m) is
      // max < m ? max : m
      const __m128d fx = _mm_min_pd(x_max, _mm_max_pd(zero, _mm_mul_pd(_mm_sub_pd(wx, x0), inv)));
      const __m128d fy = _mm_min_pd(y_max, _mm_max_pd(zero, _mm_mul_pd(_mm_sub_pd(wy, y0), inv)));
      alignas(16) int32_t ix[4], iy[4];
      _mm_store_si128(reinterpret_cast<__m128i*>(ix), _mm_cvttpd_epi32(fx));
      _mm_store_si128(reinterpret_cast<__m128i*>(iy), _mm_cvttpd_epi32(fy));
      known += b.known[iy[0] * b.width + ix[0]] + b.known[iy[1] * b.width + ix[1]];
    }
    out[s] = 1.0 - known * kPerSample;
  }
#else
  for (int s = 0; s < spec_.sectors; ++s) {
    int known = 0;
    for (int k = 0; k < kSamplesPerSector; ++k, ++o)
      known += b.known[b.index(p + rotate(*o, h.x, h.y))];
    out[s] = 1.0 - known * kPerSample;
  }
#endif
}

}  // namespace swarm
