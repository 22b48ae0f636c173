// Little-endian CDR (XCDR1, as ROS 2's rmw implementations and rosbag2 write messages): a
// 4-byte encapsulation header, then each primitive aligned to its own size (from after the
// header), strings as a uint32 length that counts their terminating NUL, sequences as a uint32
// count before their elements.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>

namespace swarm::mcap {

class CdrWriter {
 public:
  CdrWriter() : b_("\x00\x01\x00\x00", 4) {}  // CDR_LE, no options
  template <class T>
  CdrWriter& put(T v) {
    static_assert(std::is_arithmetic_v<T>);
    align(sizeof(T));
    char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    b_.append(bytes, sizeof(T));
    return *this;
  }
  CdrWriter& str(std::string_view s) {
    put(static_cast<uint32_t>(s.size() + 1));
    b_.append(s);
    b_.push_back('\0');
    return *this;
  }
  CdrWriter& count(size_t n) { return put(static_cast<uint32_t>(n)); }
  // a sequence of bytes (uint8[] or int8[]): its count, then the bytes as they are
  CdrWriter& byte_sequence(const void* p, size_t n) {
    count(n);
    b_.append(static_cast<const char*>(p), n);
    return *this;
  }
  const std::string& bytes() const { return b_; }

 private:
  void align(size_t n) {
    const size_t pad = (n - (b_.size() - 4) % n) % n;
    if (pad) b_.append(pad, '\0');
  }
  std::string b_;
};

}  // namespace swarm::mcap
