// C source literals for the generated e-puck2 module.
#pragma once

#include <cstdio>
#include <string>

namespace swarm::exporter {

// A float32 literal that reads back as the float nearest to `v` (9 significant digits suffice).
inline std::string c_float(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(static_cast<float>(v)));
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s + "f";
}

}  // namespace swarm::exporter
