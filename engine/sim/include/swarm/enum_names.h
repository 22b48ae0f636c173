// The names of an enum's values, written once as a table, and the lookups every enum needs:
// the name of a value, the value of a name (files, flags, URLs) and the list of names (error
// messages). A value missing from its table is named "?".
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace swarm {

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

}  // namespace swarm
