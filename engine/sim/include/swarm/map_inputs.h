// Map-aware inputs: what a robot reads of the swarm's shared map near its own pose.
//
// Per bearing sector (S sectors, sector 0 centred straight ahead, counter-clockwise, as the R&B
// sectors), the share of still-unknown floor within radius_m: the mean over four sample points
// (at half the radius and at the radius, a quarter of a sector either side of its centre) of
// the unknown share of the map block each lies in (SharedMapper::unknown_share_at, blocks of
// 16 x 16 cells). The map is read as it stood at the start of the control step, from the pose
// the mapper uses. Without a map (a trial that builds none) every input is 0.
#pragma once

#include <vector>

#include "swarm/geometry.h"
#include "swarm/problem.h"
#include "swarm/sensor_frame.h"

namespace swarm {

struct MapInputsSpec {
  int sectors = 0;        // 0: no map inputs
  double radius_m = 0.3;  // how far around the robot
};

constexpr int kMaxMapSectors = 16;

Problems validate(const MapInputsSpec& spec);

class MapInputs {
 public:
  explicit MapInputs(const MapInputsSpec& spec);
  int count() const { return spec_.sectors; }
  // spec.sectors values into out
  void compute(const SensorFrame& frame, double* out) const;

 private:
  static constexpr int kSamplesPerSector = 4;
  MapInputsSpec spec_;
  std::vector<Vec2> offsets_;  // in the robot's frame, sector by sector
};

}  // namespace swarm
