// One field of a file kind, described once: its key, JSON type, unit, range or names, doc line,
// the engine field it fills and when it applies; a Table is a section's fields. field_table.h
// makes the reader, the writer, the JSON Schema, the path mapping and the docs from them (as
// Cyclone DDS's configuration elements do, ddsi__cfgelems.h).
//
// A field reads only its type: ranges are the engine's validate() to check, with its messages;
// the table gives the schema and the docs the same Range constants validate() reads (each
// declared beside the engine field it bounds), and the schema-agreement test
// (tests/contracts/agreement.mjs) holds the rest together.
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "config/json_reader.h"

namespace swarm::config {

// The field a table entry reads and writes, as a member path of the table's value type: an
// accessor for the const and the mutable value, and the path, which is validate()'s own name
// for the field (SWARM_AT(sim.ir.range_m) -> "sim.ir.range_m").
#define SWARM_AT(member)  \
  [](auto& v_) -> auto& { \
    return v_.member;     \
  }                       \
  , #member

// The interval the engine's check accepts (swarm/base.h: stated beside the engine's value type,
// read by its validate() and by the table).
using Bounds = Range;

enum class FieldType { kNumber, kInteger, kBoolean, kString, kEnum, kPair, kSection, kCustom };

template <class T>
struct Table;

template <class T>
struct Field {
  std::string key;
  FieldType type = FieldType::kCustom;
  std::string doc;
  std::string unit;                 // "m", "s", "rad/s"; "" for none
  Bounds bounds;                    // numbers, integers and each of a pair's
  std::vector<double> excluded;     // values inside the bounds the engine refuses
  std::vector<std::string> names;   // an enum's
  size_t max_length = 256;          // a string's
  std::vector<std::string> engine;  // validate()'s paths for it (and what lies under them)
  bool required = false;
  std::string missing = "is required";  // the problem when a required field is not given
  bool omit_default = false;            // written only when not the default (added after schema 1)
  bool (*applies)(const T&) = nullptr;  // read and written only when this holds
  std::string applies_doc;              // the problem when given where it does not apply
  bool (*written_if)(const T&) = nullptr;
  std::shared_ptr<const Table<T>> section;  // a section's fields
  Schema schema;                            // a custom field's JSON Schema (no description)
  std::string type_label;                   // a custom field's type, as the docs name it
  bool single_precision = false;            // a float: its default shown as the float's
  bool informative = false;                 // written for humans, read as anything (no default)
  int read_rank = 0;            // fields are read by rank, then in table order: what others need
  bool others_need_it = false;  // a problem with it ends the reading of its table
  std::function<void(Reader&, T&)> read;  // reads `key` of the reader's object, when present
  std::function<nlohmann::json(const T&)> write;

  Field&& in(Bounds b) && {
    bounds = b;
    return std::move(*this);
  }
  Field&& except(std::vector<double> values) && {
    excluded = std::move(values);
    return std::move(*this);
  }
  Field&& unit_is(const char* u) && {
    unit = u;
    return std::move(*this);
  }
  Field&& is_required(const char* problem = "is required") && {
    required = true;
    missing = problem;
    return std::move(*this);
  }
  Field&& omitted_when_default() && {
    omit_default = true;
    return std::move(*this);
  }
  Field&& only_when(bool (*pred)(const T&), const char* problem) && {
    applies = pred;
    applies_doc = problem;
    return std::move(*this);
  }
  Field&& written_when(bool (*pred)(const T&)) && {
    written_if = pred;
    return std::move(*this);
  }
  // read in turn `rank` (after the fields of lower ranks); with `needed`, the fields after it
  // are not read when it has a problem (they would only repeat it)
  Field&& read_in_turn(int rank, bool needed = false) && {
    read_rank = rank;
    others_need_it = needed;
    return std::move(*this);
  }
};

template <class T>
struct Table {
  std::string doc;
  std::vector<Field<T>> fields;
  void (*before_read)(T&) = nullptr;  // when the section is given (e.g. naming it turns it on)
  void (*after_read)(T&) = nullptr;   // fields that follow from the section's (e.g. counts)
  // the section's cross-field rules that need the document (e.g. one of two keys is required)
  void (*check)(Reader&, const T&) = nullptr;
};

// ---- the parts that do not depend on the value type (field.cc)

// The JSON Schema of one field's value (type, range, names, length), without the description.
Schema value_schema(FieldType type, const Bounds& b, const std::vector<std::string>& names,
                    size_t max_length);
// A string that names a file, as names_a_file() tells one from a built-in name: it holds a '/'
// or ends in ".json". (Whether the file exists is for the reader to say.)
Schema file_path_schema();
// An object schema's keys as a JSON merge patch (RFC 7386) may give them too: each key of it and
// of the objects under it (not inside arrays or references) may be null, which removes the
// value it patches. And the rule for a document that patches nothing: no null as the value of
// any key at any depth (a schema that refers to itself as `self`, e.g. "#/$defs/no_nulls").
Schema nullable_keys(const Schema& object);
Schema no_nulls(const std::string& self);
// Numbers as a schema writes them (integral ones as integers).
Schema schema_numbers(const std::vector<double>& values);
// The description the schema and the docs give: the doc line, the unit and the default.
std::string described(const std::string& doc, const std::string& unit,
                      const nlohmann::json& default_value);
// "must be one of a, b, c; got \"x\"" (or "must be \"a\"" for one name)
std::string enum_problem(const std::vector<std::string>& names, const std::string& got);
// A default short enough to show (a value, or a short list); null otherwise.
nlohmann::json shown_default(const nlohmann::json& v, bool single_precision = false);
// A default as the docs show it: numbers in their shortest form, "" for an empty string.
std::string default_text(const nlohmann::json& v);
// Markdown of a range: "[0, 1]", "(0, 0.5]", ">= 1", "" for none.
std::string bounds_text(FieldType type, const Bounds& b);

// The names an engine enum's name function gives for 0, 1, ... up to the first "?" (each engine
// enum runs from 0 without gaps, and its name_of gives "?" past the end).
template <class E, class NameFn>
std::vector<std::string> enum_names(NameFn name) {
  std::vector<std::string> out;
  for (int k = 0; k < 64; ++k) {
    const std::string n = name(static_cast<E>(k));
    if (n == "?") break;
    out.push_back(n);
  }
  return out;
}

// ---- field makers

namespace detail {
template <class T, class Get>
using value_of_t = std::decay_t<decltype(std::declval<Get>()(std::declval<T&>()))>;
}

// A number, an integer (int or int64_t), a boolean or a string, by the accessor's type.
template <class T, class Get>
Field<T> field(const char* key, Get get, const char* engine, const char* doc) {
  using V = detail::value_of_t<T, Get>;
  Field<T> f;
  f.key = key;
  f.doc = doc;
  f.engine = {engine};
  if constexpr (std::is_same_v<V, double> || std::is_same_v<V, float>) {
    f.type = FieldType::kNumber;
    f.single_precision = std::is_same_v<V, float>;
    f.read = [key, get](Reader& r, T& t) {
      double v = get(t);
      r.number(key, v);
      get(t) = static_cast<V>(v);
    };
  } else if constexpr (std::is_same_v<V, bool>) {
    f.type = FieldType::kBoolean;
    f.read = [key, get](Reader& r, T& t) { r.boolean(key, get(t)); };
  } else if constexpr (std::is_same_v<V, std::string>) {
    f.type = FieldType::kString;
    f.read = [key, get](Reader& r, T& t) { r.string(key, get(t), false, 256); };
  } else {
    static_assert(std::is_integral_v<V>, "a field is a number, an integer, a boolean or a string");
    f.type = FieldType::kInteger;
    f.read = [key, get](Reader& r, T& t) {
      int64_t v = get(t);  // (the type's whole span: ranges are the engine's to check)
      r.integer_in(key, v, std::numeric_limits<V>::min(), std::numeric_limits<V>::max());
      get(t) = static_cast<V>(v);
    };
  }
  f.write = [get](const T& t) { return nlohmann::json(get(t)); };
  return f;
}

// A number or an integer whose range the reader checks, with the reader's messages ("must be in
// [lo, hi], got x"): for a file kind no engine check stands behind (the server config). Closed
// bounds only.
template <class T, class Get>
Field<T> ranged(const char* key, Get get, const char* member, Bounds b, const char* doc) {
  using V = detail::value_of_t<T, Get>;
  Field<T> f = field<T>(key, get, member, doc);
  f.bounds = b;
  if constexpr (std::is_floating_point_v<V>) {
    f.read = [key, get, b](Reader& r, T& t) {
      double v = get(t);
      r.number_in(key, v, b.min, b.max);
      get(t) = static_cast<V>(v);
    };
  } else {
    static_assert(std::is_integral_v<V> && !std::is_same_v<V, bool>, "a number or an integer");
    f.read = [key, get, b](Reader& r, T& t) {
      int64_t v = static_cast<int64_t>(get(t));
      r.integer_in(key, v, static_cast<int64_t>(b.min), static_cast<int64_t>(b.max));
      get(t) = static_cast<V>(v);
    };
  }
  return f;
}

// A string of at most `max_length` characters.
template <class T, class Get>
Field<T> text(const char* key, Get get, const char* engine, size_t max_length, const char* doc) {
  Field<T> f = field<T>(key, get, engine, doc);
  f.max_length = max_length;
  f.read = [key, get, max_length](Reader& r, T& t) { r.string(key, get(t), false, max_length); };
  return f;
}

// One of an engine enum's names (name_fn: the engine's, e.g. fitness_name).
template <class T, class Get, class NameFn>
Field<T> choice(const char* key, Get get, const char* engine, NameFn name_fn, const char* doc) {
  using E = detail::value_of_t<T, Get>;
  Field<T> f;
  f.key = key;
  f.doc = doc;
  f.engine = {engine};
  f.type = FieldType::kEnum;
  f.names = enum_names<E>(name_fn);
  const std::vector<std::string> names = f.names;
  f.read = [key, get, names](Reader& r, T& t) {
    if (!r.has(key)) return;
    std::string given;
    const size_t before = r.problems().size();
    r.string(key, given, false, 256);
    if (r.problems().size() != before) return;
    for (size_t k = 0; k < names.size(); ++k)
      if (names[k] == given) {
        get(t) = static_cast<E>(k);
        return;
      }
    r.problem(key, enum_problem(names, given.substr(0, 32)));
  };
  f.write = [get, name_fn](const T& t) { return nlohmann::json(name_fn(get(t))); };
  return f;
}

// [a, b]: two numbers (a [min, max]'s order is the engine's to check: a schema cannot).
template <class T, class GetA, class GetB>
Field<T> pair_of(const char* key, GetA get_a, const char*, GetB get_b, const char*,
                 const char* engine, const char* doc) {
  Field<T> f;
  f.key = key;
  f.doc = doc;
  f.engine = {engine};
  f.type = FieldType::kPair;
  f.read = [key, get_a, get_b](Reader& r, T& t) { r.pair(key, get_a(t), get_b(t)); };
  f.write = [get_a, get_b](const T& t) { return nlohmann::json::array({get_a(t), get_b(t)}); };
  return f;
}

// A section: an object of its own fields, reached through the same value.
template <class T>
Field<T> section(const char* key, std::shared_ptr<const Table<T>> table,
                 std::vector<std::string> engine = {}) {
  Field<T> f;
  f.key = key;
  f.doc = table->doc;
  f.type = FieldType::kSection;
  f.section = std::move(table);
  f.engine = std::move(engine);
  return f;
}

// A key written for humans beside what is read (a genome's engine_version, spec_hash, ...):
// any value is accepted and none read.
template <class T>
Field<T> informative(const char* key, std::function<nlohmann::json(const T&)> write,
                     const char* doc) {
  Field<T> f;
  f.key = key;
  f.doc = doc;
  f.type = FieldType::kCustom;
  f.type_label = "any";
  f.schema = Schema::object();
  f.informative = true;
  f.read = [](Reader&, T&) {};
  f.write = std::move(write);
  return f;
}

// Anything else: its own reader, writer and schema.
template <class T>
Field<T> custom(const char* key, const char* type_label, std::vector<std::string> engine,
                Schema schema, std::function<void(Reader&, T&)> read,
                std::function<nlohmann::json(const T&)> write, const char* doc) {
  Field<T> f;
  f.key = key;
  f.doc = doc;
  f.type = FieldType::kCustom;
  f.type_label = type_label;
  f.engine = std::move(engine);
  f.schema = std::move(schema);
  f.read = std::move(read);
  f.write = std::move(write);
  return f;
}

}  // namespace swarm::config
