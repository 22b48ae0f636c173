// floor() and ceil() to int for values well within int range, without a libm call: baseline
// x86-64 has no rounding instruction, and these run per footprint row, per IR ray and per R&B
// message. Exact: the same integers as static_cast<int>(std::floor(x)) and std::ceil.
#pragma once

namespace swarm {

inline int floor_int(double x) {
  const int i = static_cast<int>(x);
  return i - (x < i);
}

inline int ceil_int(double x) {
  const int i = static_cast<int>(x);
  return i + (x > i);
}

}  // namespace swarm
