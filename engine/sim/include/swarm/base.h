// The engine's base: assertions that stay on in every build, the SIMD level, problems (what a
// validation reports, by field path) and the ranges it checks, enum names for messages and FNV-1a
// hashing.
#pragma once

#include <charconv>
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

// ---------------------------------------------------------------------------------------------
// Ranges: the interval a parameter must lie in, stated once beside the parameter it bounds.
// validate() checks it and names it in its message, and the file tables (server/config) give the
// same interval to the JSON Schema and the docs, so that the three cannot drift.

struct Range {
  double min = -HUGE_VAL, max = HUGE_VAL;
  bool min_open = false, max_open = false;  // (min, ...: min itself is refused
  const char* text = nullptr;  // how a message writes it where its numbers would not ("[0, pi]")

  // finite and inside (NaN and the infinities never are)
  bool contains(double v) const {
    return std::isfinite(v) && (min_open ? v > min : v >= min) && (max_open ? v < max : v <= max);
  }
};

constexpr Range closed(double lo, double hi, const char* text = nullptr) {
  return {lo, hi, false, false, text};
}
constexpr Range left_open(double lo, double hi) {  // (lo, hi]
  return {lo, hi, true, false, nullptr};
}
constexpr Range right_open(double lo, double hi) {  // [lo, hi)
  return {lo, hi, false, true, nullptr};
}
constexpr Range at_least(double lo) {
  return {lo, HUGE_VAL, false, false, nullptr};
}

// A bound as a message writes it: integral values as integers, others in their shortest form
// with a short exponent (0.005, 1e-6).
inline std::string range_number(double v) {
  if (std::nearbyint(v) == v && std::fabs(v) < 1e15) return std::to_string(static_cast<int64_t>(v));
  char buf[32];
  std::string s(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
  const size_t e = s.find('e');
  if (e != std::string::npos) {
    size_t digits = e + 1 + (s[e + 1] == '-' || s[e + 1] == '+');
    if (s[e + 1] == '+') s.erase(e + 1, 1), --digits;
    while (digits + 1 < s.size() && s[digits] == '0') s.erase(digits, 1);
  }
  return s;
}

// "[0.005, 0.5]", "(0, 1]", ">= 1": the interval as validate()'s messages write it.
inline std::string range_text(const Range& r) {
  if (r.text) return r.text;
  const bool lo = std::isfinite(r.min), hi = std::isfinite(r.max);
  if (lo && !hi) return (r.min_open ? "> " : ">= ") + range_number(r.min);
  if (!lo && hi) return (r.max_open ? "< " : "<= ") + range_number(r.max);
  return std::string(r.min_open ? "(" : "[") + range_number(r.min) + ", " + range_number(r.max) +
         (r.max_open ? ")" : "]");
}

// "must be in [0, 1]" ("must be >= 1" for a range open on one side).
inline std::string range_problem(const Range& r) {
  return (std::isfinite(r.min) && std::isfinite(r.max) ? "must be in " : "must be ") +
         range_text(r);
}

// Adds range_problem(r) (and " " + note) at `path` when v lies outside; returns whether it lies
// inside.
inline bool check_in(Problems& out, const std::string& path, double v, const Range& r,
                     const std::string& note = "") {
  if (r.contains(v)) return true;
  out.push_back({path, range_problem(r) + (note.empty() ? "" : " " + note)});
  return false;
}

// The same for a [min, max] pair: both inside r, in order.
inline bool check_pair_in(Problems& out, const std::string& path, double lo, double hi,
                          const Range& r) {
  if (r.contains(lo) && r.contains(hi) && lo <= hi) return true;
  out.push_back({path, "must be [min, max] with " + range_number(r.min) +
                           " <= min <= max <= " + range_number(r.max)});
  return false;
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
