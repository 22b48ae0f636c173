// Tests for engine/sim/src/geometry.cc and the exact ray queries in geometry.h.
#include "swarm/geometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "swarm/rng.h"

namespace swarm {
namespace {

// Independent reference: the first crossing of the ray with the box's four edges, computed by
// segment-segment intersection (a different method from the slab test).
double reference_ray_box(Vec2 o, Vec2 d, double max_t, const Box2& b) {
  if (point_box_distance(o, b) <= 0.0) return 0.0;
  const Vec2 h = b.half_extents;
  const Vec2 corners[4] = {b.to_world({-h.x, -h.y}), b.to_world({h.x, -h.y}),
                           b.to_world({h.x, h.y}), b.to_world({-h.x, h.y})};
  double best = -1.0;
  for (int k = 0; k < 4; ++k) {
    const Vec2 p = corners[k];
    const Vec2 e = corners[(k + 1) % 4] - p;
    const double den = cross(d, e);
    if (den == 0.0) continue;
    const Vec2 w = p - o;
    const double t = cross(w, e) / den;
    const double u = cross(w, d) / den;
    if (t >= 0.0 && t <= max_t && u >= 0.0 && u <= 1.0 && (best < 0.0 || t < best)) best = t;
  }
  return best;
}

// Independent reference for circles: bisection on the signed distance along the ray.
double reference_ray_circle(Vec2 o, Vec2 d, double max_t, Vec2 c, double r) {
  auto f = [&](double t) { return length(o + d * t - c) - r; };
  if (f(0.0) <= 0.0) return 0.0;
  // the closest approach splits the ray into a decreasing and an increasing part
  const double t_min = std::clamp(dot(c - o, d), 0.0, max_t);
  if (f(t_min) > 0.0) return -1.0;
  double lo = 0.0, hi = t_min;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0.0 ? lo : hi) = mid;
  }
  return hi;
}

TEST(RayBox, AgreesWithEdgeIntersectionOnRandomRays) {
  Rng rng(2024);
  int hits = 0, misses = 0;
  double worst = 0.0;
  for (int i = 0; i < 50000; ++i) {
    const Box2 b =
        make_box({rng.uniform(-1, 1), rng.uniform(-1, 1)},
                 {rng.uniform(0.005, 0.4), rng.uniform(0.005, 0.4)}, rng.uniform(-kPi, kPi));
    const Vec2 o{rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5)};
    const double a = rng.uniform(-kPi, kPi);
    const Vec2 d{std::cos(a), std::sin(a)};
    const double max_t = rng.uniform(0.01, 1.5);
    const double got = ray_box(o, d, max_t, b);
    const double want = reference_ray_box(o, d, max_t, b);
    ASSERT_EQ(got >= 0.0, want >= 0.0) << "ray " << i << " hit/miss disagreement";
    if (want >= 0.0) {
      ++hits;
      worst = std::max(worst, std::abs(got - want));
    } else {
      ++misses;
    }
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(hits, 2000);  // the sample exercises both outcomes
  EXPECT_GT(misses, 5000);
}

TEST(RayCircle, AgreesWithBisectionOnRandomRays) {
  Rng rng(77);
  int hits = 0, misses = 0;
  double worst = 0.0;
  for (int i = 0; i < 50000; ++i) {
    const Vec2 c{rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)};
    const double r = rng.uniform(0.01, 0.1);
    const Vec2 o{rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4)};
    const double a = rng.uniform(-kPi, kPi);
    const Vec2 d{std::cos(a), std::sin(a)};
    const double max_t = rng.uniform(0.01, 0.6);
    const double got = ray_circle(o, d, max_t, c, r);
    const double want = reference_ray_circle(o, d, max_t, c, r);
    // a grazing ray can go either way within rounding; skip the few within 1e-12 of tangent
    const double miss_distance = std::abs(cross(d, c - o)) - r;
    if (std::abs(miss_distance) < 1e-12) continue;
    ASSERT_EQ(got >= 0.0, want >= 0.0) << "ray " << i;
    if (want >= 0.0) {
      ++hits;
      worst = std::max(worst, std::abs(got - want));
    } else {
      ++misses;
    }
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(hits, 2000);
  EXPECT_GT(misses, 5000);
}

TEST(RayBox, KnownCases) {
  const Box2 b = make_box({1.0, 0.0}, {0.1, 0.2}, 0.0);
  EXPECT_DOUBLE_EQ(ray_box({0, 0}, {1, 0}, 2.0, b), 0.9);
  EXPECT_LT(ray_box({0, 0}, {-1, 0}, 2.0, b), 0.0);            // pointing away
  EXPECT_LT(ray_box({0, 0}, {1, 0}, 0.5, b), 0.0);             // too short
  EXPECT_DOUBLE_EQ(ray_box({1.0, 0.0}, {1, 0}, 2.0, b), 0.0);  // starts inside
  // a box rotated 45 degrees presents its corner to the ray
  const Box2 r = make_box({1.0, 0.0}, {0.1, 0.1}, kPi / 4);
  EXPECT_NEAR(ray_box({0, 0}, {1, 0}, 2.0, r), 1.0 - 0.1 * std::sqrt(2.0), 1e-15);
}

TEST(PointBoxDistance, SignedAndExactAtCorners) {
  const Box2 b = make_box({0, 0}, {1.0, 0.5}, 0.0);
  EXPECT_DOUBLE_EQ(point_box_distance({2.0, 0.0}, b), 1.0);
  EXPECT_DOUBLE_EQ(point_box_distance({0.0, 0.0}, b), -0.5);
  EXPECT_DOUBLE_EQ(point_box_distance({4.0, 4.5}, b), 5.0);  // 3-4-5 from the corner
}

TEST(PointBoxWithin, DecidesTheDistanceTestExactlyWithoutTheRoot) {
  // the bound: the last q whose root is within r, and the next one's is not
  for (double r : {0.0, 1e-300, 0.0285 + 1e-7, 0.07 + 0.0364, 0.1, 1.0 / 3.0, 7.25}) {
    const double q = max_square_within(r);
    EXPECT_LE(std::sqrt(q), r) << r;
    EXPECT_GT(std::sqrt(std::nextafter(q, 1e300)), r) << r;
  }
  // against point_box_distance() <= r on points spread round boxes of every yaw, and on points
  // placed at distance r itself (where a root-free test that rounds differently would differ)
  Rng rng(36);
  int disagreements = 0, near_ties = 0;
  for (int n = 0; n < 200000; ++n) {
    const double yaw = n % 3 == 0 ? 0.0 : rng.uniform(-kPi, kPi);
    const Box2 b = make_box({rng.uniform(-1, 1), rng.uniform(-1, 1)},
                            {rng.uniform(0.001, 0.3), rng.uniform(0.001, 0.3)}, yaw);
    const double r = rng.uniform(0.0, 0.2);
    Vec2 p{rng.uniform(-1.6, 1.6), rng.uniform(-1.6, 1.6)};
    if (n % 2 == 0) {
      // on the rounded corner or a side at distance r, give or take an ulp of the offset
      const double a = rng.uniform(-kPi, kPi);
      const Vec2 corner{b.half_extents.x * (n % 4 == 0 ? 1 : -1), b.half_extents.y};
      p = b.to_world(corner + Vec2{std::cos(a), std::sin(a)} * r);
      near_ties += std::abs(point_box_distance(p, b) - r) < 1e-15;
    }
    disagreements +=
        point_box_within(p, b, r, max_square_within(r)) != (point_box_distance(p, b) <= r);
  }
  EXPECT_EQ(disagreements, 0);
  EXPECT_GT(near_ties, 10000);  // the ties were really tested
}

TEST(SegmentHitsBox, DetectsCrossingsAndMisses) {
  const Box2 b = make_box({0, 0}, {0.1, 0.1}, 0.3);
  EXPECT_TRUE(segment_hits_box({-1, 0}, {1, 0}, b));
  EXPECT_FALSE(segment_hits_box({-1, 0.5}, {1, 0.5}, b));
  EXPECT_FALSE(segment_hits_box({-1, 0}, {-0.5, 0}, b));  // stops short
}

TEST(WrapAngle, MapsIntoHalfOpenRange) {
  EXPECT_DOUBLE_EQ(wrap_angle(0.0), 0.0);
  EXPECT_NEAR(wrap_angle(3 * kPi), -kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi / 2 - 4 * kPi), -kPi / 2, 1e-12);
  for (double a = -20; a < 20; a += 0.37) {
    const double w = wrap_angle(a);
    EXPECT_GE(w, -kPi);
    EXPECT_LT(w, kPi);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-12);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-12);
  }
}

}  // namespace
}  // namespace swarm
