#include "export/epuck2_layer.h"

#include "export/c_literals.h"
#include "swarm/controller.h"

namespace swarm::exporter {

namespace {
std::string define(const std::string& name, const std::string& value, const char* why = nullptr) {
  std::string d = "#define " + name + " " + value;
  if (why) d += std::string(" /* ") + why + " */";
  return d + "\n";
}
}  // namespace

std::string layer_defines(const ConnectivityParams& p, const EpuckParams& epuck, double rab_range_m,
                          double control_period_s) {
  if (p.mode == ConnectivityMode::kNone)
    return define("SMC_LAYER", "0", "trained without the connectivity layer");
  const BraitenbergParams avoid{};
  const ConnectivitySteps steps = connectivity_steps(p, control_period_s);
  std::string d = define("SMC_LAYER", "1", "the connectivity layer filters the network's command");
  d += define("SMC_LAYER_TETHER", p.mode == ConnectivityMode::kTether ? "1" : "0",
              "1: tether (a spanning tree rooted at robot 0), 0: k_nearest");
  d += "#ifndef SMC_MAX_ROBOTS\n" +
       define("SMC_MAX_ROBOTS", "32", "senders 0..31 (-DSMC_MAX_ROBOTS=N for more)") + "#endif\n";
  d += define("SMC_SAFE_RANGE_M", c_float(p.safe_fraction * rab_range_m),
              "a needed link is kept within it");
  d += define("SMC_GAIN_PER_S", c_float(p.gain_per_s));
  d += define("SMC_TURN_GAIN", c_float(p.turn_gain), "rad/s per rad of bearing");
  d += define("SMC_MEMORY_STEPS", std::to_string(steps.memory),
              "a team-mate not heard for longer is no longer known");
  d += define("SMC_STALE_STEPS", std::to_string(steps.stale),
              "tether: a root counter not advancing this long means cut off");
  d += define("SMC_RETRACE_STEPS", std::to_string(steps.retrace),
              "the commands remembered, to back along");
  d += define("SMC_SEARCH_STEPS", std::to_string(steps.search));
  d += define("SMC_OVERSHOOT_STEPS", std::to_string(steps.overshoot));
  d += define("SMC_WHEEL_RADIUS_M", c_float(epuck.wheel_radius_m));
  d += define("SMC_AXLE_M", c_float(epuck.axle_length_m));
  d += define("SMC_CONTROL_PERIOD_S", c_float(control_period_s));
  d += define("SMC_MAX_WHEEL_RAD_S", c_float(epuck.max_wheel_speed_rad_s));
  d += define("SMC_STEPS_PER_RAD", c_float(1000.0 / (2.0 * kPi)));
  d += define("SMC_TURN_THRESHOLD_RAW", c_float(avoid.turn_threshold_raw),
              "a front reading (ps0, ps1, ps6, ps7) above it is an obstacle");
  d += define("SMC_AVOID_SPEED", c_float(avoid.base_speed_fraction),
              "obstacle avoidance when lost: of the top speed");
  d += define("SMC_AVOID_STEER", c_float(avoid.steer_gain));
  return d;
}

std::string layer_types() {
  return R"(#if SMC_LAYER
typedef struct {
  float left_rad_s, right_rad_s;
} smc_command;

/* A team-mate as the layer remembers it: where it was, in this robot's frame now. */
typedef struct {
  int32_t heard_step; /* -1: never heard */
  float x_m, y_m;
  uint32_t payload;
} smc_mate;

typedef struct {
  int mate;
  float range_m, bearing_rad;
} smc_link;
#endif

)";
}

std::string layer_state_fields() {
  return R"(#if SMC_LAYER
  /* the connectivity layer's memory */
  int robot_id;
  int32_t step;          /* control steps since smc_init */
  int32_t interventions; /* steps whose command the layer changed */
  smc_mate mates[SMC_MAX_ROBOTS];
  smc_link links[SMC_MAX_ROBOTS]; /* this step's needed links */
  int link_count;
  int needed[SMC_MAX_ROBOTS]; /* last step's needed team-mates */
  int needed_count;
  int missing[SMC_MAX_ROBOTS]; /* needed team-mates fallen silent, and since when */
  int32_t missing_since[SMC_MAX_ROBOTS];
  int missing_count;
  smc_command path[SMC_RETRACE_STEPS > 0 ? SMC_RETRACE_STEPS : 1]; /* a ring */
  int path_head, path_size;
  int backing, overshoot, avoid_turning, heard_ever;
  float last_swarm_x_m, last_swarm_y_m; /* where the swarm was last heard */
  uint8_t counter; /* tether: the root's step counter as last heard */
  int stale, hops, parent;
#endif
)";
}

std::string layer_source() {
  return R"(#if SMC_LAYER
/* The connectivity layer: swarmmap's ConnectivityLayer (engine/sim/src/connectivity_layer.cc)
 * step by step, in float32. docs/connectivity.md describes it. */
#define SMC_LOST_HOPS 254
#define SMC_PI 3.14159265f

static float smc_maxf(float a, float b) { return a > b ? a : b; }
static float smc_minf(float a, float b) { return a < b ? a : b; }
static float smc_absf(float a) { return a < 0.0f ? -a : a; }
static float smc_front_raw(const float ir[SMC_NUM_PROX]) {
  return smc_maxf(smc_maxf(ir[0], ir[1]), smc_maxf(ir[6], ir[7]));
}

static void smc_layer_init(smc_state* s, int robot_id) {
  int j;
  s->robot_id = robot_id;
  s->step = 0;
  s->interventions = 0;
  for (j = 0; j < SMC_MAX_ROBOTS; ++j) {
    s->mates[j].heard_step = -1;
    s->mates[j].x_m = 0.0f;
    s->mates[j].y_m = 0.0f;
    s->mates[j].payload = 0u;
  }
  s->link_count = 0;
  s->needed_count = 0;
  s->missing_count = 0;
  s->path_head = 0;
  s->path_size = 0;
  s->backing = 0;
  s->overshoot = 0;
  s->avoid_turning = 0;
  s->heard_ever = 0;
  s->last_swarm_x_m = 0.0f;
  s->last_swarm_y_m = 0.0f;
  s->counter = 0u;
  s->stale = 0;
  s->hops = SMC_LOST_HOPS;
  s->parent = -1;
}

static int smc_known(const smc_state* s, int j) {
  return j >= 0 && j < SMC_MAX_ROBOTS && s->mates[j].heard_step >= 0 &&
         s->step - s->mates[j].heard_step <= SMC_MEMORY_STEPS;
}

static void smc_remember(smc_state* s, const smc_rab_message* rab, int rab_count) {
  int i;
  for (i = 0; i < rab_count; ++i) {
    smc_mate* m;
    if (rab[i].sender < 0 || rab[i].sender >= SMC_MAX_ROBOTS) continue;
    m = &s->mates[rab[i].sender];
    m->heard_step = s->step;
    m->x_m = rab[i].range_m * cosf(rab[i].bearing_rad);
    m->y_m = rab[i].range_m * sinf(rab[i].bearing_rad);
    m->payload = rab[i].payload;
  }
}

static void smc_add_link(smc_state* s, int j) {
  const smc_mate* m = &s->mates[j];
  smc_link* l = &s->links[s->link_count++];
  l->mate = j;
  l->range_m = sqrtf(m->x_m * m->x_m + m->y_m * m->y_m);
  l->bearing_rad = atan2f(m->y_m, m->x_m);
}

#if SMC_LAYER_TETHER
/* The payload: bits 0-7 the root's counter, 8-15 the hops to the root + 1 (0: no tree data),
 * 16-31 the parent + 1 (0: none). */
static uint32_t smc_pack(uint8_t counter, int hops, int parent) {
  return (uint32_t)counter | ((uint32_t)((hops + 1) & 0xFF) << 8) |
         ((uint32_t)((parent + 1) & 0xFFFF) << 16);
}
static uint8_t smc_counter_of(uint32_t p) { return (uint8_t)(p & 0xFFu); }
static int smc_hops_of(uint32_t p) { return (int)((p >> 8) & 0xFFu) - 1; }
static int smc_parent_of(uint32_t p) { return (int)(p >> 16) - 1; }
/* how much newer counter a is than b (mod 256), in [-128, 127] */
static int smc_newer(uint8_t a, uint8_t b) {
  const int d = (int)(uint8_t)(a - b);
  return d >= 128 ? d - 256 : d;
}

/* the better parent: the freshest counter, then the fewest hops, then the present parent, then
 * the nearest */
static int smc_better(const smc_state* s, const smc_rab_message* a, const smc_rab_message* b) {
  const int da = smc_newer(smc_counter_of(a->payload), smc_counter_of(b->payload));
  if (da != 0) return da > 0;
  if (smc_hops_of(a->payload) != smc_hops_of(b->payload))
    return smc_hops_of(a->payload) < smc_hops_of(b->payload);
  if ((a->sender == s->parent) != (b->sender == s->parent)) return a->sender == s->parent;
  return a->range_m < b->range_m;
}

/* the links to the parent and the children; 1 when joined to the root */
static int smc_needed_links(smc_state* s, const smc_rab_message* rab, int rab_count, int robots) {
  const int me = s->robot_id;
  int i, j, has_parent;
  if (me == 0) { /* the root: its counter advances every step */
    s->counter = (uint8_t)(s->counter + 1u);
    s->hops = 0;
    s->parent = -1;
  } else {
    const int lost = s->hops == SMC_LOST_HOPS;
    const smc_rab_message* best = 0;
    for (i = 0; i < rab_count; ++i) {
      const smc_rab_message* m = &rab[i];
      const int hops = smc_hops_of(m->payload);
      if (m->sender < 0 || m->sender >= SMC_MAX_ROBOTS) continue;
      if (hops < 0 || hops >= SMC_LOST_HOPS - 1 || smc_parent_of(m->payload) == me) continue;
      if (!lost && smc_newer(smc_counter_of(m->payload), s->counter) < 0) continue;
      if (!best || smc_better(s, m, best)) best = m;
    }
    if (best && (lost || smc_newer(smc_counter_of(best->payload), s->counter) > 0)) {
      s->counter = smc_counter_of(best->payload);
      s->stale = 0;
      s->parent = best->sender;
      s->hops = smc_hops_of(best->payload) + 1;
    } else {
      if (best && (!smc_known(s, s->parent) || s->parent == best->sender)) {
        s->parent = best->sender;
        s->hops = smc_hops_of(best->payload) + 1;
      }
      if (++s->stale > SMC_STALE_STEPS) {
        s->hops = SMC_LOST_HOPS;
        s->parent = -1;
      }
    }
  }
  s->link_count = 0;
  has_parent = smc_known(s, s->parent);
  if (has_parent) smc_add_link(s, s->parent);
  for (j = 0; j < robots && j < SMC_MAX_ROBOTS; ++j) {
    const uint32_t p = s->mates[j].payload;
    if (j != s->parent && smc_known(s, j) && smc_parent_of(p) == me && smc_hops_of(p) >= 0 &&
        smc_hops_of(p) < SMC_LOST_HOPS)
      smc_add_link(s, j);
  }
  return me == 0 ? s->link_count > 0 : has_parent && s->hops != SMC_LOST_HOPS;
}
#else
/* the k = ceil((n - 1) / 2) nearest team-mates known, nearest first (ties by index) */
static int smc_needed_links(smc_state* s, const smc_rab_message* rab, int rab_count, int robots) {
  const int k = robots / 2;
  int a, b, j;
  (void)rab;
  (void)rab_count;
  s->link_count = 0;
  for (j = 0; j < robots && j < SMC_MAX_ROBOTS; ++j)
    if (j != s->robot_id && smc_known(s, j)) smc_add_link(s, j);
  for (a = 1; a < s->link_count; ++a) {
    const smc_link l = s->links[a];
    for (b = a; b > 0 && s->links[b - 1].range_m > l.range_m; --b) s->links[b] = s->links[b - 1];
    s->links[b] = l;
  }
  if (s->link_count > k) s->link_count = k;
  return s->link_count > 0;
}
#endif

static uint32_t smc_layer_payload(const smc_state* s) {
#if SMC_LAYER_TETHER
  return smc_pack(s->counter, s->hops, s->parent);
#else
  (void)s;
  return 0u;
#endif
}

/* The asked velocity moved as little as it can into the links' half-planes (each end's radial
 * speed away from its team-mate at most half the barrier's budget), by cyclic projections. */
static smc_command smc_filter(const smc_state* s, smc_command want, const float ir[SMC_NUM_PROX]) {
  const float rw = SMC_WHEEL_RADIUS_M, axle = SMC_AXLE_M, top = SMC_MAX_WHEEL_RAD_S;
  const float v_max = rw * top;
  const float v = 0.5f * rw * (want.left_rad_s + want.right_rad_s);
  const float w = rw * (want.right_rad_s - want.left_rad_s) / axle;
  float ux = v, uy = 0.0f, speed, correction, v_out, heading, aim, w_max, share, w_out, front,
        back, l, r, peak;
  int pass, i;
  smc_command out;
  for (pass = 0; pass < 8; ++pass) {
    int moved = 0;
    for (i = 0; i < s->link_count; ++i) {
      const float ex = cosf(s->links[i].bearing_rad), ey = sinf(s->links[i].bearing_rad);
      const float budget = SMC_GAIN_PER_S * (SMC_SAFE_RANGE_M - s->links[i].range_m) / 2.0f;
      const float slack = ux * ex + uy * ey + budget;
      if (slack < 0.0f) {
        ux -= ex * slack;
        uy -= ey * slack;
        moved = 1;
      }
    }
    if (!moved) break;
  }
  speed = sqrtf(ux * ux + uy * uy);
  if (speed > v_max) {
    ux *= v_max / speed;
    uy *= v_max / speed;
  }
  correction = sqrtf((ux - v) * (ux - v) + uy * uy);
  if (correction <= 1e-9f) return want;
  /* a unicycle follows u: its forward part now, and turns toward it (its back when backing) */
  v_out = ux;
  heading = atan2f(uy, ux);
  aim = heading;
  if (ux < 0.0f) aim = heading - SMC_PI < -SMC_PI ? heading + SMC_PI : heading - SMC_PI;
  w_max = 2.0f * v_max / axle;
  share = smc_clamp(correction / (0.25f * v_max), 0.0f, 1.0f);
  w_out = (1.0f - share) * w + share * smc_clamp(SMC_TURN_GAIN * aim, -w_max, w_max);
  /* never into an obstacle faster than the network chose to */
  front = smc_front_raw(ir);
  back = smc_maxf(ir[3], ir[4]);
  if (v_out > smc_maxf(v, 0.0f) && front > SMC_TURN_THRESHOLD_RAW) v_out = smc_maxf(v, 0.0f);
  if (v_out < smc_minf(v, 0.0f) && back > SMC_TURN_THRESHOLD_RAW) v_out = smc_minf(v, 0.0f);
  l = (v_out - w_out * axle / 2.0f) / rw;
  r = (v_out + w_out * axle / 2.0f) / rw;
  peak = smc_maxf(smc_absf(l), smc_absf(r));
  if (peak > top) {
    l *= top / peak;
    r *= top / peak;
  }
  out.left_rad_s = l;
  out.right_rad_s = r;
  return out;
}

/* obstacle avoidance (swarmmap's braitenberg baseline) */
static smc_command smc_avoid(smc_state* s, const float ir[SMC_NUM_PROX]) {
  const float top = SMC_MAX_WHEEL_RAD_S;
  const float right = ir[0] + ir[1] + 0.5f * ir[2];
  const float left = ir[7] + ir[6] + 0.5f * ir[5];
  smc_command c;
  if (smc_front_raw(ir) > SMC_TURN_THRESHOLD_RAW) {
    if (s->avoid_turning == 0) s->avoid_turning = left > right ? -1 : 1;
    c.left_rad_s = -top * (float)s->avoid_turning;
    c.right_rad_s = top * (float)s->avoid_turning;
    return c;
  }
  s->avoid_turning = 0;
  {
    const float base = SMC_AVOID_SPEED * top;
    const float steer = SMC_AVOID_STEER * top * (left - right) / (2.5f * 4095.0f);
    c.left_rad_s = smc_clamp(base + steer, -top, top);
    c.right_rad_s = smc_clamp(base - steer, -top, top);
  }
  return c;
}

/* back along the recorded path, the last command first; once spent, toward where the swarm was
 * last heard, avoiding obstacles */
static smc_command smc_regroup(smc_state* s, const float ir[SMC_NUM_PROX]) {
  smc_command out;
  float bearing, turn, forward;
#if SMC_RETRACE_STEPS > 0
  if (s->path_size > 0) {
    s->path_head = (s->path_head + SMC_RETRACE_STEPS - 1) % SMC_RETRACE_STEPS;
    --s->path_size;
    out.left_rad_s = -s->path[s->path_head].left_rad_s;
    out.right_rad_s = -s->path[s->path_head].right_rad_s;
    return out;
  }
#endif
  out = smc_avoid(s, ir);
  if (!s->heard_ever || smc_front_raw(ir) > SMC_TURN_THRESHOLD_RAW) return out;
  bearing = atan2f(s->last_swarm_y_m, s->last_swarm_x_m);
  turn = smc_clamp(bearing / (SMC_PI / 2.0f), -1.0f, 1.0f) * 0.8f * SMC_MAX_WHEEL_RAD_S;
  forward = 0.5f * SMC_MAX_WHEEL_RAD_S * smc_maxf(0.0f, cosf(bearing));
  out.left_rad_s = forward - turn / 2.0f;
  out.right_rad_s = forward + turn / 2.0f;
  return out;
}

/* carries what it remembers along with the robot's own motion, as odometry would */
static void smc_moved(smc_state* s, smc_command c) {
  const float ds =
      0.5f * SMC_WHEEL_RADIUS_M * (c.left_rad_s + c.right_rad_s) * SMC_CONTROL_PERIOD_S;
  const float dth =
      SMC_WHEEL_RADIUS_M * (c.right_rad_s - c.left_rad_s) / SMC_AXLE_M * SMC_CONTROL_PERIOD_S;
  const float cs = cosf(dth), sn = sinf(dth);
  float px, py;
  int j;
  for (j = 0; j < SMC_MAX_ROBOTS; ++j)
    if (s->mates[j].heard_step >= 0) {
      px = s->mates[j].x_m - ds;
      py = s->mates[j].y_m;
      s->mates[j].x_m = cs * px + sn * py;
      s->mates[j].y_m = -sn * px + cs * py;
    }
  px = s->last_swarm_x_m - ds;
  py = s->last_swarm_y_m;
  s->last_swarm_x_m = cs * px + sn * py;
  s->last_swarm_y_m = -sn * px + cs * py;
}

/* a needed team-mate fallen silent stays missed for SMC_SEARCH_STEPS, or until heard */
static void smc_track_missing(smc_state* s) {
  int i, k, n = 0;
  for (i = 0; i < s->missing_count; ++i)
    if (!smc_known(s, s->missing[i]) && s->step - s->missing_since[i] <= SMC_SEARCH_STEPS) {
      s->missing[n] = s->missing[i];
      s->missing_since[n] = s->missing_since[i];
      ++n;
    }
  s->missing_count = n;
  for (i = 0; i < s->needed_count; ++i) {
    const int j = s->needed[i];
    int listed = 0;
    if (smc_known(s, j)) continue;
    for (k = 0; k < s->missing_count; ++k)
      if (s->missing[k] == j) listed = 1;
    if (!listed && s->missing_count < SMC_MAX_ROBOTS) {
      s->missing[s->missing_count] = j;
      s->missing_since[s->missing_count] = s->step;
      ++s->missing_count;
    }
  }
  s->needed_count = 0;
  for (i = 0; i < s->link_count; ++i) s->needed[s->needed_count++] = s->links[i].mate;
}

/* One step of the layer on the network's command (wheel rad/s); ir raw, 0..4095. */
static smc_command smc_layer_act(smc_state* s, smc_command want, const float ir[SMC_NUM_PROX],
                                 const smc_rab_message* rab, int rab_count, int robots) {
  smc_command out = want;
  int joined, clear;
  if (robots < 2) return want;
  smc_remember(s, rab, rab_count);
  joined = smc_needed_links(s, rab, rab_count, robots);
  smc_track_missing(s);
  clear = joined && s->missing_count == 0;
  /* back on in: go on backing a little, well inside the line of sight */
  if (clear && s->backing) {
    s->backing = 0;
    s->overshoot = SMC_OVERSHOOT_STEPS;
  }
  if (clear && s->overshoot > 0 && s->path_size > 0) {
    --s->overshoot;
    out = smc_regroup(s, ir);
  } else if (clear) {
    s->overshoot = 0;
    out = smc_filter(s, want, ir);
#if SMC_RETRACE_STEPS > 0
    s->path[s->path_head] = out; /* the way back */
    s->path_head = (s->path_head + 1) % SMC_RETRACE_STEPS;
    if (s->path_size < SMC_RETRACE_STEPS) ++s->path_size;
#endif
    s->last_swarm_x_m = s->links[0].range_m * cosf(s->links[0].bearing_rad);
    s->last_swarm_y_m = s->links[0].range_m * sinf(s->links[0].bearing_rad);
    s->heard_ever = 1;
  } else if (s->heard_ever) { /* lost the swarm, or a team-mate it was keeping */
    out = smc_regroup(s, ir);
    s->backing = 1;
  } /* (never joined yet: the network drives until the tree has formed) */
  if (out.left_rad_s != want.left_rad_s || out.right_rad_s != want.right_rad_s)
    ++s->interventions;
  smc_moved(s, out);
  return out;
}
#endif

)";
}

}  // namespace swarm::exporter
