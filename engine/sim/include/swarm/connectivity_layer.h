// The connectivity layer: a filter between any controller and its wheels that keeps the swarm's
// communication graph connected (controller.connectivity). It knows only what a real e-puck
// knows: its own wheel commands and IR, and the R&B messages it hears (range, bearing, sender and
// the sender's 32-bit payload), never the true poses or the shared map.
//
// Each step the inner controller proposes a command; the layer
// 1. remembers every team-mate it heard within memory_s (its relative position carried along by
//    the robot's own commands, as odometry would: a message lost now and then is not a loss);
// 2. picks the links the swarm needs (the design question, two modes):
//    - tether: a spanning tree rooted at robot 0, kept by what the boards broadcast (the root's
//      step counter, the hop count to the root and the parent's id). Each robot keeps the link to
//      its parent (the team-mate with the freshest counter, then the fewest hops) and to every
//      child (those that name it their parent). A counter that stops advancing for stale_s cuts
//      a subtree off from the root, whatever the hop counts say (no counting to infinity).
//    - k_nearest: the k = ceil((n - 1) / 2) nearest team-mates it remembers (when every robot
//      keeps k within range the graph is connected: two components would each need more than k
//      members), as the cohesive baseline's rule.
// 3. filters the proposed command as little as it can, as a control-barrier function on the
//    link ranges does (Capelli and Sabattini 2020): the asked velocity, (v, 0) in the robot's
//    frame, is projected into one half-plane per needed link (the robot's own speed away from
//    that team-mate at most gain_per_s x (safe range - range) / 2: each end takes half), by
//    cyclic projections that also give a compromise when the swarm is overstretched; the robot
//    then drives the corrected velocity's forward part and turns toward it. It never pushes the
//    robot into an obstacle its front (rear) IR sees faster than the controller did;
// 4. when a needed team-mate falls silent (for up to search_s) or it has lost the swarm (no
//    team-mate heard within memory_s, or, tethered, cut off from the root), it backs along its
//    own recent path (its last retrace_s of commands, reversed: what hid a team-mate behind a
//    wall is undone the way it was done), overshoot_s more once heard again; with that path
//    spent, it heads where it last heard the swarm, avoiding obstacles as the Braitenberg
//    baseline.
// Otherwise the controller drives freely. interventions() counts the steps the command changed.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "swarm/controller.h"
#include "swarm/problem.h"

namespace swarm {

enum class ConnectivityMode { kNone, kTether, kKNearest };
const char* connectivity_mode_name(ConnectivityMode m);
bool parse_connectivity_mode(const std::string& name, ConnectivityMode& out);

struct ConnectivityParams {
  ConnectivityMode mode = ConnectivityMode::kNone;
  double safe_fraction = 0.85;  // of the R&B range: a needed link is kept within it
  double gain_per_s = 8.0;      // how fast a needed link may approach the safe range
  double memory_s = 0.2;        // a team-mate not heard for longer is no longer known
  double stale_s = 1.0;         // tether: a root counter not advancing this long means cut off
  double retrace_s = 10.0;      // the length of own path remembered, to back along when lost
  double search_s = 3.0;        // how long it backs along it for a needed team-mate gone silent
  double overshoot_s = 1.0;     // and how much longer once heard again
  double turn_gain = 3.0;       // rad/s of turn per rad of bearing, toward a link beyond safe
};

Problems validate(const ConnectivityParams& p);

// The layer's durations in control steps, as it counts them (the e-puck2 export writes the same).
struct ConnectivitySteps {
  int64_t memory = 0;     // memory_s
  int64_t stale = 1;      // stale_s, at least 1
  int64_t retrace = 0;    // retrace_s: the commands it remembers
  int64_t search = 0;     // search_s
  int64_t overshoot = 0;  // overshoot_s
};
ConnectivitySteps connectivity_steps(const ConnectivityParams& p, double control_period_s);

class ConnectivityLayer final : public Controller {
 public:
  ConnectivityLayer(std::unique_ptr<Controller> inner, const ConnectivityParams& params,
                    const EpuckParams& epuck, double rab_range_m, double control_period_s);
  WheelCommand act(const SensorFrame& frame) override;
  uint32_t broadcast() const override;

  int64_t steps() const { return steps_; }
  int64_t interventions() const { return interventions_; }  // steps whose command it changed
  // tether: the hops to the root as this robot knows them (kLostHops when cut off), its parent
  int hops() const { return hops_; }
  int parent() const { return parent_; }
  const Controller& inner() const { return *inner_; }

  static constexpr int kLostHops = 254;

 private:
  struct Mate {
    int64_t heard_step = -1;      // -1: never heard
    double x_m = 0.0, y_m = 0.0;  // where it was, in this robot's frame now
    uint32_t payload = 0;
  };
  struct Link {
    int mate;
    double range_m, bearing_rad;
  };
  void remember(const SensorFrame& f);
  bool known(int j, int64_t step) const;
  bool tether_links(const SensorFrame& f, int robots);
  bool nearest_links(const SensorFrame& f, int robots);
  WheelCommand filter(const WheelCommand& want, const SensorFrame& f) const;  // want if unchanged
  WheelCommand regroup(const SensorFrame& f);
  void moved(const WheelCommand& c);  // carries the remembered team-mates along
  void track_missing(int64_t step);

  std::unique_ptr<Controller> inner_;
  ConnectivityParams p_;
  EpuckParams epuck_;
  double range_m_;
  double dt_s_;
  ConnectivitySteps durations_;  // in control steps
  bool backing_ = false;         // backing along the path for a lost team-mate
  int overshoot_ = 0;            // steps it goes on backing once heard again
  BraitenbergController avoid_;

  std::vector<Mate> mates_;                       // by sender index
  std::vector<Link> links_;                       // this step's needed links
  std::vector<int> needed_;                       // their team-mates
  std::vector<std::pair<int, int64_t>> missing_;  // needed team-mates fallen silent, and when
  std::vector<WheelCommand> path_;  // the commands since the swarm was last lost (a ring)
  size_t path_head_ = 0, path_size_ = 0;
  Vec2 last_swarm_{0.0, 0.0};  // where the swarm was last heard, in this robot's frame
  bool heard_ever_ = false;

  // tether state, broadcast after every step
  uint8_t counter_ = 0;  // the root's step counter, as last heard
  int stale_ = 0;        // steps since it last advanced
  int hops_ = kLostHops;
  int parent_ = -1;

  int64_t steps_ = 0, interventions_ = 0;
};

// `inner`'s controllers under the layer (inner itself when the mode is none).
ControllerFactory with_connectivity(ControllerFactory inner, const ConnectivityParams& params,
                                    const EpuckParams& epuck, double rab_range_m,
                                    double control_period_s);

// The share of robot-steps in which the layers of a finished simulation's controllers changed
// the command (0 without a layer).
class Simulation;
double connectivity_intervention_share(const Simulation& sim);

}  // namespace swarm
