// Plain values as bytes (host order: states are read back by the build that wrote them), for
// the optimisers' state() and the archive's records.
#pragma once

#include <cstring>
#include <string>

namespace swarm {

template <class T>
void put_bytes(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

// False (and `at` unmoved) when fewer than sizeof(T) bytes are left.
template <class T>
bool get_bytes(const std::string& in, size_t& at, T& v) {
  if (at > in.size() || in.size() - at < sizeof(T)) return false;
  std::memcpy(&v, in.data() + at, sizeof(T));
  at += sizeof(T);
  return true;
}

}  // namespace swarm
