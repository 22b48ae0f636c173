// Little-endian byte strings of plain fields, for our binary formats (the store's trial
// records, the MPI evaluator's messages): a writer that appends and a reader that never reads
// past the end (it turns not-ok instead). Both ends run on x86-64 or another little-endian host.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>

namespace swarm::codec {

class ByteWriter {
 public:
  template <class T>
  void put(T v) {
    static_assert(std::is_arithmetic_v<T>);
    const size_t n = out_.size();
    out_.resize(n + sizeof(T));
    std::memcpy(&out_[n], &v, sizeof(T));
  }
  template <class T>
  void put_array(const T* p, size_t count) {
    static_assert(std::is_arithmetic_v<T>);
    const size_t n = out_.size();
    out_.resize(n + count * sizeof(T));
    if (count) std::memcpy(&out_[n], p, count * sizeof(T));
  }
  void put_bytes(const std::string& s) { out_ += s; }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class ByteReader {
 public:
  explicit ByteReader(const std::string& s) : s_(s) {}
  template <class T>
  T get() {
    static_assert(std::is_arithmetic_v<T>);
    T v{};
    if (sizeof(T) > s_.size() - pos_) {
      ok_ = false;
      return v;
    }
    std::memcpy(&v, &s_[pos_], sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  bool get_array(T* p, size_t count) {
    static_assert(std::is_arithmetic_v<T>);
    if (count > (s_.size() - pos_) / sizeof(T)) return ok_ = false;
    if (count) std::memcpy(p, &s_[pos_], count * sizeof(T));
    pos_ += count * sizeof(T);
    return true;
  }
  // What is left, as a string (the reader is then at its end).
  std::string rest() {
    std::string r = s_.substr(pos_);
    pos_ = s_.size();
    return r;
  }
  size_t remaining() const { return s_.size() - pos_; }
  bool ok() const { return ok_; }
  bool at_end() const { return pos_ == s_.size(); }

 private:
  const std::string& s_;
  size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace swarm::codec
