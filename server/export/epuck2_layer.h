// The connectivity layer in the e-puck2 module: ConnectivityLayer (engine/sim/src/
// connectivity_layer.cc) written again in C99 float32, so that a genome trained under the layer
// drives the robot as it was trained. The same steps in the same order: remember the team-mates
// heard, pick the needed links (tether or k_nearest), filter the network's command, back along
// the recorded path when a needed team-mate falls silent. A test runs it beside ours.
#pragma once

#include <string>

#include "swarm/controller.h"
#include "swarm/epuck.h"

namespace swarm::exporter {

// The layer's #defines (SMC_LAYER 0, and nothing else, when the mode is none).
std::string layer_defines(const ConnectivityParams& p, const EpuckParams& epuck, double rab_range_m,
                          double control_period_s);

// The fields smc_state gains under #if SMC_LAYER, and the types they use (before smc_state).
std::string layer_types();
std::string layer_state_fields();

// Under #if SMC_LAYER: smc_layer_init(state, robot_id), smc_layer_act(state, want, ir, rab,
// rab_count, swarm_size) (the command in wheel rad/s, ir raw 0..4095) and smc_layer_payload().
std::string layer_source();

}  // namespace swarm::exporter
