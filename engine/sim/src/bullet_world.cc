#include "bullet_world.h"

#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btSphereBoxCollisionAlgorithm.h>
#include <btBulletCollisionCommon.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "box_index.h"
#include "uniform_grid.h"

namespace swarm {

namespace {
constexpr double kBoxHalfHeight_m = 0.1;  // boxes extend above and below the sensor plane
constexpr int kMaxSweeps = 64;            // projection sweeps per detection pass
}  // namespace

// Bullet's default pools hold 4096 manifolds and algorithms (several MB, cleared at creation):
// most of the cost of building a world. A world needs one algorithm and one manifold per box
// and one more for robot pairs; Bullet falls back to the heap if a pool runs out.
btDefaultCollisionConstructionInfo pool_sizes(int statics) {
  btDefaultCollisionConstructionInfo info;
  const int algorithms = std::min(4096, statics + 2);
  info.m_defaultMaxPersistentManifoldPoolSize = algorithms;
  info.m_defaultMaxCollisionAlgorithmPoolSize = algorithms;
  return info;
}

// Bullet inflates every bounding box by a global contact-breaking threshold (2 cm by default)
// and then processes all pairs that near, although only overlaps matter here. A small threshold
// skips that work; it is one process-wide constant, set once before the first world exists.
void set_contact_threshold_once() {
  static std::once_flag once;
  std::call_once(once, [] { gContactBreakingThreshold = 1e-4; });
}

namespace {

// Takes Bullet's contact points straight into our list instead of its persistent manifolds:
// the algorithms compute what they did, and where Bullet refreshes a new manifold point
// (sphere-box: btManifoldResult::addContactPoint, then refreshContactPoints: local points,
// back to world, distance along the normal, the two validity tests) the collector does the same
// arithmetic, so the contacts are bit for bit those of the manifolds (sphere-sphere clears its
// manifold instead and keeps the algorithm's depth); but no manifold point is stored.
class ContactCollector final : public btManifoldResult {
 public:
  // `a`, `b`: the manifold's bodies as Bullet orders them (sphere first for sphere-box)
  // `threshold`: the manifold's, for a refresh (Bullet scales the global one by each shape's
  // motion disc and takes the smaller: a function of the two shapes, computed once per shape)
  ContactCollector(const btCollisionObjectWrapper* w0, const btCollisionObjectWrapper* w1,
                   const btCollisionObject* a, const btCollisionObject* b, bool refresh,
                   btScalar threshold, std::vector<Contact>& out)
      : btManifoldResult(w0, w1),
        a_(a),
        b_(b),
        refresh_(refresh),
        threshold_(threshold),
        out_(out) {}
  void addContactPoint(const btVector3& normal_on_b, const btVector3& point_on_b,
                       btScalar depth) override {
    btScalar dist = depth;
    if (refresh_) {
      const btScalar threshold = threshold_;
      if (depth > threshold) return;
      const btTransform& ta = a_->getWorldTransform();
      const btTransform& tb = b_->getWorldTransform();
      const btVector3 point_a = point_on_b + normal_on_b * depth;
      const btVector3 on_a = ta(ta.invXform(point_a));
      const btVector3 on_b = tb(tb.invXform(point_on_b));
      dist = (on_a - on_b).dot(normal_on_b);
      if (dist > threshold) return;
      const btVector3 drift = on_b - (on_a - normal_on_b * dist);
      if (drift.dot(drift) > threshold * threshold) return;
    }
    if (!(dist < 0.0)) return;
    Vec2 n{normal_on_b.x(), normal_on_b.y()};  // from b to a
    int ia = a_->getUserIndex(), ib = b_->getUserIndex();
    if (ia > ib) {
      std::swap(ia, ib);
      n = n * -1.0;
    }
    // the plane is exact: renormalise the in-plane normal
    const double len = length(n);
    if (len > 0.0) n = n * (1.0 / len);
    out_.push_back({ia, ib, n, -dist});
  }

 private:
  const btCollisionObject* a_;
  const btCollisionObject* b_;
  bool refresh_;
  btScalar threshold_;
  std::vector<Contact>& out_;
};

}  // namespace

struct ContactScene::Shapes {
  std::vector<std::unique_ptr<btBoxShape>> boxes;
  std::vector<btScalar> thresholds;  // each box's contact-breaking threshold
};

ContactScene::ContactScene(const std::vector<Box2>& statics, double robot_radius_m, Aabb2 bounds)
    : statics_(statics), radius_m_(robot_radius_m), bounds_(bounds), shapes_(new Shapes) {
  set_contact_threshold_once();
  near_reach2_ = max_square_within(radius_m_ + kNearSlack_m);
  const double pad = 2.0 * radius_m_ + kNearCell_m;
  near_statics_ =
      BoxIndex(statics_,
               {{bounds.min.x - pad, bounds.min.y - pad}, {bounds.max.x + pad, bounds.max.y + pad}},
               kNearCell_m, radius_m_ + kNearSlack_m);
  for (const Box2& b : statics_) {
    auto shape = std::make_unique<btBoxShape>(
        btVector3(b.half_extents.x, b.half_extents.y, kBoxHalfHeight_m));
    shape->setMargin(0.0);  // keeps the outer extents; corners become sharp
    shapes_->thresholds.push_back(shape->getContactBreakingThreshold(gContactBreakingThreshold));
    shapes_->boxes.push_back(std::move(shape));
  }
}

ContactScene::~ContactScene() = default;

struct BulletWorld::Impl {
  std::shared_ptr<const ContactScene> scene;
  int robots = 0;
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btSphereBoxCollisionAlgorithm::CreateFunc sphere_box;
  btDispatcherInfo info;  // (neither algorithm reads it)
  btSphereShape sphere;
  btScalar sphere_threshold = 0.0;
  std::vector<std::unique_ptr<btCollisionObject>> objects;  // robots first, then statics
  // Bullet's algorithms keep no state between calls but their (empty) manifold, whose threshold
  // depends on the two shapes only: one per box serves every robot, one every robot pair
  std::vector<btCollisionAlgorithm*> box_algorithms;
  btCollisionAlgorithm* pair_algorithm = nullptr;
  std::vector<Vec2> moved;        // per robot, scratch
  std::vector<Contact> contacts;  // scratch
  std::vector<Contact> held;      // scratch: contacts of earlier passes
  std::vector<Contact> merged;    // scratch

  // The broadphase is ours: the pairs whose bodies come within a slack of touching (exact
  // geometry, far beyond Bullet's rounding), each given to Bullet's own algorithm, which
  // decides the contact. Bullet's broadphase found the same contacts by bounding boxes, but
  // updated and re-sorted the box of every robot pressing on a wall every pass.
  // (the scene's, shared)
  const std::vector<Box2>& statics;
  const double radius;
  const BoxIndex& near_statics;
  const double near_reach2;
  UniformGrid robot_grid;  // for the pair test of a big swarm
  bool confirm_by_geometry = true;

  static constexpr double kNearSlack_m = ContactScene::kNearSlack_m;
  static constexpr int kPairGridMinRobots = 24;  // below, every pair is tested

  ~Impl() {
    for (btCollisionAlgorithm*& a : box_algorithms) release(a);
    release(pair_algorithm);
  }
  void release(btCollisionAlgorithm*& a) {
    if (!a) return;
    a->~btCollisionAlgorithm();
    dispatcher.freeCollisionAlgorithm(a);
    a = nullptr;
  }

  // Bullet's narrow phase on one pair (o0 a robot, o1 a robot or a box): its contact, if any,
  // into `out`, as its near callback would have given it.
  void collide(btCollisionObject* o0, btCollisionObject* o1, btCollisionAlgorithm*& algorithm,
               btScalar threshold, bool box, std::vector<Contact>& out) {
    btCollisionObjectWrapper w0(nullptr, o0->getCollisionShape(), o0, o0->getWorldTransform(), -1,
                                -1);
    btCollisionObjectWrapper w1(nullptr, o1->getCollisionShape(), o1, o1->getWorldTransform(), -1,
                                -1);
    if (!algorithm)
      algorithm = dispatcher.findAlgorithm(&w0, &w1, nullptr, BT_CONTACT_POINT_ALGORITHMS);
    if (!algorithm) return;
    ContactCollector result(&w0, &w1, o0, o1, box, threshold, out);
    algorithm->processCollision(&w0, &w1, info, &result);
  }

  void box_pair(int i, int k, std::vector<Contact>& out) {
    collide(objects[i].get(), objects[robots + k].get(), box_algorithms[k],
            std::min(sphere_threshold, scene->shapes_->thresholds[k]), true, out);
  }

  // Every pair within slack of touching, to Bullet's algorithms.
  void collide_near(const std::vector<Vec2>& p, std::vector<Contact>& out) {
    const double reach = radius + kNearSlack_m;
    const double reach2 = near_reach2;
    const int boxes = static_cast<int>(statics.size());
    for (int i = 0; i < robots; ++i) {
      const Vec2 c = p[i];
      if (!near_statics.contains(c)) {
        for (int k = 0; k < boxes; ++k) box_pair(i, k, out);  // far outside: Bullet decides
        continue;
      }
      near_statics.for_each_near(c, [&](int k) {
        if (point_box_within(c, statics[k], reach, reach2)) box_pair(i, k, out);
      });
    }
    const double pair2 = (2.0 * radius + kNearSlack_m) * (2.0 * radius + kNearSlack_m);
    auto test = [&](int i, int j) {
      const Vec2 d = p[i] - p[j];
      if (dot(d, d) <= pair2)
        collide(objects[i].get(), objects[j].get(), pair_algorithm, sphere_threshold, false, out);
    };
    if (robots < kPairGridMinRobots) {
      for (int i = 0; i < robots; ++i)
        for (int j = i + 1; j < robots; ++j) test(i, j);
    } else {
      robot_grid.build(p);
      for (int i = 0; i < robots; ++i)
        robot_grid.query(p[i], 2.0 * radius + kNearSlack_m, [&](int j) {
          if (j > i) test(i, j);
        });
    }
  }

  // After a pass's moves: whether the next detection pass could only end the projection. It
  // could when no robot that moved has come near a body it had no contact with (the near test's
  // reach) and every known contact is, by its exact depth now and by its linearised one, below
  // the tolerance by far more than our geometry and Bullet's differ in rounding: Bullet would
  // then report those pairs only, the pass would find the deepest within the tolerance, and it
  // would move nothing. `deepest` gets what that pass would report (within rounding).
  bool confirms_without_bullet(const std::vector<Vec2>& p, const std::vector<Contact>& known,
                               double tolerance_m, double& deepest) {
    const double limit = tolerance_m - kConfirmMargin_m;
    deepest = 0.0;
    for (const Contact& c : known) {
      const double exact = c.b < robots
                               ? 2.0 * radius - length(p[c.a] - p[c.b])
                               : radius - point_box_distance(p[c.a], statics[c.b - robots]);
      if (exact > limit || c.depth_m > limit) return false;
      // (a pair still overlapping is detected again with its own depth; the others keep the
      // linearised one)
      deepest = std::max(deepest, exact > 0.0 ? exact : c.depth_m);
    }
    auto known_pair = [&](int a, int b) {
      const Contact key{a, b, {}, 0.0};
      return std::binary_search(known.begin(), known.end(), key, by_pair);
    };
    const double reach = radius + kNearSlack_m;
    const double reach2 = near_reach2;
    const double pair_reach = 2.0 * radius + kNearSlack_m;
    const bool grid = robots >= kPairGridMinRobots;
    if (grid) robot_grid.build(p);
    for (int i = 0; i < robots; ++i) {
      if (moved[i].x == 0.0 && moved[i].y == 0.0) continue;  // its pairs are as they were
      const Vec2 c = p[i];
      if (!near_statics.contains(c)) return false;
      bool fresh = false;
      near_statics.for_each_near(c, [&](int k) {
        if (!fresh && point_box_within(c, statics[k], reach, reach2))
          fresh = !known_pair(i, robots + k);
      });
      auto test = [&](int j) {
        if (fresh || j == i) return;
        const Vec2 d = p[i] - p[j];
        if (dot(d, d) <= pair_reach * pair_reach)
          fresh = !known_pair(std::min(i, j), std::max(i, j));
      };
      if (grid) {
        robot_grid.query(c, pair_reach, test);
      } else {
        for (int j = 0; j < robots; ++j) test(j);
      }
      if (fresh) return false;
    }
    return true;
  }
  // the order contacts are kept in: by robot, then by the other body
  static bool by_pair(const Contact& x, const Contact& y) {
    return x.a != y.a ? x.a < y.a : x.b < y.b;
  }
  // far above the rounding of a depth in a metre-sized arena (~1e-15 m), far below the tolerance
  static constexpr double kConfirmMargin_m = 1e-9;

  std::vector<int> level;                   // per robot, scratch
  std::vector<int> queue;                   // scratch
  std::vector<int> adj_start, adj, cursor;  // scratch: the contact graph

  explicit Impl(std::shared_ptr<const ContactScene> s, int n)
      : scene(std::move(s)),
        robots(n),
        config(pool_sizes(static_cast<int>(scene->statics_.size()))),
        sphere(scene->radius_m_),
        sphere_threshold(sphere.getContactBreakingThreshold(gContactBreakingThreshold)),
        statics(scene->statics_),
        radius(scene->radius_m_),
        near_statics(scene->near_statics_),
        near_reach2(scene->near_reach2_) {}

  static constexpr int kFree = 1 << 30;  // not connected to any wall or obstacle

  // Breadth-first levels over the contact graph, from the robots touching statics. The robot
  // pairs become a compressed adjacency list first, so this is linear in the contacts.
  void compute_levels(const std::vector<Contact>& cs) {
    adj_start.assign(robots + 1, 0);
    for (const Contact& c : cs)
      if (c.b < robots) {
        ++adj_start[c.a + 1];
        ++adj_start[c.b + 1];
      }
    for (int i = 0; i < robots; ++i) adj_start[i + 1] += adj_start[i];
    adj.resize(adj_start[robots]);
    cursor.assign(adj_start.begin(), adj_start.end() - 1);
    for (const Contact& c : cs)
      if (c.b < robots) {
        adj[cursor[c.a]++] = c.b;
        adj[cursor[c.b]++] = c.a;
      }
    level.assign(robots, kFree);
    queue.clear();
    for (const Contact& c : cs)
      if (c.b >= robots && level[c.a] != 0) {
        level[c.a] = 0;
        queue.push_back(c.a);
      }
    for (size_t head = 0; head < queue.size(); ++head) {
      const int r = queue[head];
      for (int k = adj_start[r]; k < adj_start[r + 1]; ++k)
        if (level[adj[k]] == kFree) {
          level[adj[k]] = level[r] + 1;
          queue.push_back(adj[k]);
        }
    }
  }

  int contact_level(const Contact& c) const {
    return c.b >= robots ? -1 : std::min(level[c.a], level[c.b]);
  }

  void set_positions(const std::vector<Vec2>& p) {
    for (int i = 0; i < robots; ++i) {
      btTransform& t = objects[i]->getWorldTransform();
      t.setOrigin(btVector3(p[i].x, p[i].y, 0.0));
    }
  }

  void detect(std::vector<Contact>& out, const std::vector<Vec2>& p) {
    out.clear();
    collide_near(p, out);
    std::sort(out.begin(), out.end(), by_pair);
  }
};

BulletWorld::BulletWorld(const std::vector<Box2>& statics, int robots, double robot_radius_m,
                         Aabb2 bounds)
    : BulletWorld(std::make_shared<const ContactScene>(statics, robot_radius_m, bounds), robots) {}

BulletWorld::BulletWorld(std::shared_ptr<const ContactScene> scene, int robots)
    : impl_((set_contact_threshold_once(), std::make_unique<Impl>(std::move(scene), robots))) {
  Impl& w = *impl_;
  const ContactScene& sc = *w.scene;
  // exact sphere-box depths: Bullet leaves this algorithm unregistered by default (a robot is
  // always the pair's first body, so the swapped one is never asked for)
  w.dispatcher.registerCollisionCreateFunc(SPHERE_SHAPE_PROXYTYPE, BOX_SHAPE_PROXYTYPE,
                                           &w.sphere_box);
  for (int i = 0; i < robots; ++i) {
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(&w.sphere);
    obj->setUserIndex(i);
    btTransform t;
    t.setIdentity();
    obj->setWorldTransform(t);
    w.objects.push_back(std::move(obj));
  }
  for (size_t k = 0; k < sc.statics_.size(); ++k) {
    const Box2& b = sc.statics_[k];
    auto obj = std::make_unique<btCollisionObject>();
    // (the scene's shape: a collision query only reads it)
    obj->setCollisionShape(sc.shapes_->boxes[k].get());
    obj->setUserIndex(robots + static_cast<int>(k));
    obj->setCollisionFlags(btCollisionObject::CF_STATIC_OBJECT);
    btTransform t;
    t.setIdentity();
    t.setOrigin(btVector3(b.center.x, b.center.y, 0.0));
    t.setRotation(btQuaternion(btVector3(0, 0, 1), b.yaw_rad));
    obj->setWorldTransform(t);
    w.objects.push_back(std::move(obj));
  }
  w.box_algorithms.assign(sc.statics_.size(), nullptr);
  w.moved.resize(robots);
  w.robot_grid = UniformGrid(sc.bounds_, 2.0 * sc.radius_m_ + Impl::kNearSlack_m);
}

BulletWorld::~BulletWorld() = default;

void BulletWorld::set_confirm_by_geometry(bool on) {
  impl_->confirm_by_geometry = on;
}

int BulletWorld::num_robots() const {
  return impl_->robots;
}

void BulletWorld::detect(const std::vector<Vec2>& positions, std::vector<Contact>& out) {
  impl_->set_positions(positions);
  impl_->detect(out, positions);
}

ProjectionResult BulletWorld::resolve(std::vector<Vec2>& p, double tolerance_m, int max_passes,
                                      std::vector<Contact>* first) {
  Impl& w = *impl_;
  ProjectionResult r;
  std::vector<Contact>& cs = w.contacts;
  w.held.clear();
  for (int pass = 0;; ++pass) {
    w.set_positions(p);
    w.detect(cs, p);
    r.iterations = pass + 1;
    if (pass == 0 && first) *first = cs;
    // Contacts of earlier passes that Bullet no longer reports (they were resolved) stay as
    // one-sided constraints with their linearised depth (<= 0 once separated): a robot pushed
    // out of a wall into a team-mate is then still held by the wall while the pair resolves,
    // instead of the two contacts taking turns and halving the overlap each pass (evolved
    // robots pressed into corners took 7 passes a step that way).
    if (!w.held.empty()) {
      w.merged.clear();
      size_t i = 0, j = 0;
      const auto less = Impl::by_pair;
      while (i < cs.size() || j < w.held.size()) {
        if (j == w.held.size() || (i < cs.size() && less(cs[i], w.held[j]))) {
          w.merged.push_back(cs[i++]);
        } else if (i == cs.size() || less(w.held[j], cs[i])) {
          w.merged.push_back(w.held[j++]);
        } else {
          w.merged.push_back(cs[i++]);  // detected again: Bullet's depth and normal
          ++j;
        }
      }
      cs.swap(w.merged);
    }
    double deepest = 0.0;
    for (const Contact& c : cs) deepest = std::max(deepest, c.depth_m);
    r.max_depth_m = deepest;
    if (deepest <= tolerance_m) {
      r.converged = true;
      return r;
    }
    if (pass + 1 >= max_passes) {
      r.converged = false;
      return r;
    }
    // shock propagation: a robot's level is its distance (in contacts) from a wall or obstacle;
    // a robot yields fully to one nearer the walls, equals share. Contacts are solved from the
    // walls outwards (Gauss-Seidel), so a jammed chain resolves in one pass instead of
    // quadratically many.
    // levels from the overlaps only: a held contact constrains but does not make its robot
    // one that the others must yield to
    w.merged.clear();
    for (const Contact& c : cs)
      if (c.depth_m > 0.0) w.merged.push_back(c);
    w.compute_levels(w.merged);
    std::sort(cs.begin(), cs.end(), [&](const Contact& x, const Contact& y) {
      const int lx = w.contact_level(x), ly = w.contact_level(y);
      if (lx != ly) return lx < ly;
      return Impl::by_pair(x, y);
    });
    // Gauss-Seidel sweeps over this pass's contacts, linearised (a contact's depth shrinks by
    // the relative move along its normal), while they keep converging: two robots wedged
    // between walls settle in one detection pass instead of one pass per sweep. A jam that
    // stops converging is left to further passes (and the stall fallback), and no robot moves
    // farther in a pass than a quarter of its radius, so a correction cannot carry it through
    // a wall. Bullet re-detects after every pass: whatever the moves created is still found.
    std::fill(w.moved.begin(), w.moved.end(), Vec2{});
    const double settled = 0.25 * tolerance_m;
    const double max_move2 = 0.0625 * w.sphere.getRadius() * w.sphere.getRadius();
    double last_residual = std::numeric_limits<double>::infinity();
    for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
      double residual = 0.0;
      for (const Contact& c : cs) {
        const bool robot_pair = c.b < w.robots;
        const Vec2 rel = robot_pair ? w.moved[c.a] - w.moved[c.b] : w.moved[c.a];
        const double depth = c.depth_m - dot(rel, c.normal);
        if (depth <= 0.0) continue;
        residual = std::max(residual, depth);
        if (!robot_pair) {
          w.moved[c.a] += c.normal * depth;
        } else if (w.level[c.a] < w.level[c.b]) {
          w.moved[c.b] -= c.normal * depth;
        } else if (w.level[c.b] < w.level[c.a]) {
          w.moved[c.a] += c.normal * depth;
        } else {
          w.moved[c.a] += c.normal * (0.5 * depth);
          w.moved[c.b] -= c.normal * (0.5 * depth);
        }
      }
      for (Vec2& m : w.moved) {
        const double m2 = dot(m, m);
        if (m2 > max_move2) m = m * std::sqrt(max_move2 / m2);
      }
      if (residual <= settled || !(residual < 0.95 * last_residual)) break;
      last_residual = residual;
    }
    for (int i = 0; i < w.robots; ++i) p[i] += w.moved[i];
    // what each contact has left after the moves, for the next pass
    w.held.clear();
    for (Contact c : cs) {
      const Vec2 rel = c.b < w.robots ? w.moved[c.a] - w.moved[c.b] : w.moved[c.a];
      c.depth_m -= dot(rel, c.normal);
      w.held.push_back(c);
    }
    std::sort(w.held.begin(), w.held.end(), Impl::by_pair);
    // the pass that would only confirm the moves is left out (20 robots driving into walls:
    // 8,381 passes in 3,000 steps with it, 5,410 without); whatever else the moves did, Bullet
    // detects
    double left = 0.0;
    if (w.confirm_by_geometry && w.confirms_without_bullet(p, w.held, tolerance_m, left)) {
      r.max_depth_m = left;
      r.converged = true;
      return r;
    }
  }
}

}  // namespace swarm
