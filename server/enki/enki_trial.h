// A trial's physics in Enki (`replay --engine enki`, `benchmark --compare enki`): Enki moves the
// robots and senses their IR with its own model; our Simulation does everything else from the
// poses Enki gives (R&B, motor noise and limits, the controllers, the mapper, the metrics), so
// that only the physics and the IR model differ from a trial of ours.
#pragma once

#include <string>

#include "swarm/evaluation.h"

namespace swarm::cli {

// How Enki's IR response (0..3731, its own curve) becomes the raw 0..4095 reading controllers
// and the mapper expect:
//  - distance: the distance Enki's response stands for (its inverse), read through our
//    calibration table: inputs mean the same distances as in training (the default);
//  - value: Enki's response scaled by 4095 / 3731, its curve as it is (as bench --compare enki).
enum class EnkiIr { kDistance, kValue };
bool parse_enki_ir(const std::string& name, EnkiIr& mode);
const char* enki_ir_name(EnkiIr mode);

// Throws std::runtime_error when built without Enki (enki_available() says so).
PhysicsFactory enki_physics(EnkiIr mode = EnkiIr::kDistance);

}  // namespace swarm::cli
