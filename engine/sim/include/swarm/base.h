// The engine's base: assertions that stay on in every build, the SIMD level, problems (what a
// validation reports, by field path), enum names for messages and FNV-1a hashing.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace swarm {

// ---------------------------------------------------------------------------------------------
// SWARM_ASSERT: a check at the engine's entry points and indices that stays on in every build
// type (RelWithDebInfo and Release too), as Box2D's B2_ASSERT does, so that a caller's mistake
// (a wrong index, sizes that do not match) stops with a message instead of giving a silently
// wrong result. It throws AssertionFailure: the engine does no I/O, and a server can fail the
// one job that hit it and go on.

struct AssertionFailure : std::logic_error {
  using std::logic_error::logic_error;
};

[[noreturn]] inline void assertion_failed(const char* condition, const char* message,
                                          const char* file, int line) {
  throw AssertionFailure(std::string(file) + ":" + std::to_string(line) + ": " + message + " (" +
                         condition + ")");
}

// (a macro, so that the message names the caller's file and line)
#define SWARM_ASSERT(condition, message) \
  ((condition) ? static_cast<void>(0)    \
               : ::swarm::assertion_failed(#condition, message, __FILE__, __LINE__))

// ---------------------------------------------------------------------------------------------
// The widest vector instructions the engine's kernels use (today the IR rays). By default the
// best this CPU and build have; a narrower level can be chosen for the simulations created
// after it (to compare them: every level gives the same results bit for bit).

enum class SimdLevel { kScalar, kSse2, kAvx2 };

SimdLevel best_simd_level();
SimdLevel simd_level();
// Sets the level for simulations created from now on, at most best_simd_level(); returns it.
SimdLevel set_simd_level(SimdLevel level);
const char* simd_level_name(SimdLevel level);

// ---------------------------------------------------------------------------------------------
// An owned T that copies by T's copy constructor: for a member whose type the header only
// declares (a pimpl, a private index) in a class that copies as a value. T must be complete
// where the owner is copied or destroyed (its .cc file).

template <class T>
class ValuePtr {
 public:
  ValuePtr() = default;
  explicit ValuePtr(std::unique_ptr<T> p) : p_(std::move(p)) {}
  ValuePtr(const ValuePtr& o) : p_(o.p_ ? std::make_unique<T>(*o.p_) : nullptr) {}
  ValuePtr& operator=(const ValuePtr& o) {
    if (this != &o) p_ = o.p_ ? std::make_unique<T>(*o.p_) : nullptr;
    return *this;
  }
  ValuePtr(ValuePtr&&) noexcept = default;
  ValuePtr& operator=(ValuePtr&&) noexcept = default;
  ~ValuePtr() = default;
  T& operator*() const { return *p_; }
  T* operator->() const { return p_.get(); }
  explicit operator bool() const { return p_ != nullptr; }

 private:
  std::unique_ptr<T> p_;
};

// ---------------------------------------------------------------------------------------------
// Validation results: every problem with the path of the field it concerns.

struct Problem {
  std::string path;     // JSON-pointer-like, e.g. "obstacles[2].size_m[0]"
  std::string message;  // e.g. "must be > 0"
};

using Problems = std::vector<Problem>;

inline std::string to_string(const Problem& p) {
  return p.path.empty() ? p.message : p.path + ": " + p.message;
}

// Prefixes every problem's path, e.g. "arena" + "obstacles[0]" -> "arena.obstacles[0]".
inline void prefix_paths(Problems& problems, const std::string& prefix) {
  for (auto& p : problems) {
    if (p.path.empty() || p.path[0] == '[')
      p.path = prefix + p.path;
    else
      p.path = prefix + "." + p.path;
  }
}

// The check most ranges need: a finite v with lo <= v <= hi.
inline bool finite_in(double v, double lo, double hi) {
  return std::isfinite(v) && v >= lo && v <= hi;
}

// A value or the problems that prevented it.
template <class T>
struct Result {
  T value{};
  Problems problems;
  bool ok() const { return problems.empty(); }
};

// ---------------------------------------------------------------------------------------------
// The names of an enum's values, written once as a table, and the lookups every enum needs:
// the name of a value, the value of a name (files, flags, URLs) and the list of names (error
// messages). A value missing from its table is named "?".

template <class E>
struct EnumName {
  E value;
  const char* name;
};

template <class E, size_t N>
constexpr const char* name_of(const EnumName<E> (&names)[N], E value) {
  for (const EnumName<E>& n : names)
    if (n.value == value) return n.name;
  return "?";
}

// False (and `out` untouched) for a name not in the table.
template <class E, size_t N>
bool value_of(const EnumName<E> (&names)[N], std::string_view name, E& out) {
  for (const EnumName<E>& n : names)
    if (name == n.name) {
      out = n.value;
      return true;
    }
  return false;
}

template <class E, size_t N>
std::vector<std::string> names_of(const EnumName<E> (&names)[N]) {
  std::vector<std::string> out;
  for (const EnumName<E>& n : names) out.emplace_back(n.name);
  return out;
}

// ---------------------------------------------------------------------------------------------
// FNV-1a, 64 bits: the one hash of trajectories (goldens), specs (spec_hash) and pictures
// (ETags). An identity, not a security property.

constexpr uint64_t kFnv1aBasis = 0xCBF29CE484222325ULL;

// `h` folded with the n bytes at `data` (start from kFnv1aBasis).
inline uint64_t fnv1a(uint64_t h, const void* data, size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t k = 0; k < n; ++k) h = (h ^ p[k]) * 0x100000001B3ULL;
  return h;
}

// The hash of `bytes` as 16 lower-case hex digits.
inline std::string fnv1a_hex(std::string_view bytes) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx",
                static_cast<unsigned long long>(fnv1a(kFnv1aBasis, bytes.data(), bytes.size())));
  return buf;
}

}  // namespace swarm
