// A file kind's fields, each described once: its key, JSON type, unit, range or names, doc line,
// the engine field it fills and when it applies. The reader, the writer, the JSON Schema, the
// mapping from the engine's problem paths to the file's keys and the docs' field table all come
// from one table (as Cyclone DDS's configuration elements do, ddsi__cfgelems.h).
//
// A field reads only its type: ranges are the engine's validate() to check, with its messages;
// the table states the same ranges for the schema and the docs, and the schema-agreement test
// (tests/contracts/agreement.mjs) holds the two together.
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

// The interval the engine's check accepts.
struct Bounds {
  double min = -HUGE_VAL, max = HUGE_VAL;
  bool min_open = false, max_open = false;  // (min, ...: min itself is refused
};
constexpr Bounds closed(double lo, double hi) {
  return {lo, hi, false, false};
}
constexpr Bounds left_open(double lo, double hi) {  // (lo, hi]
  return {lo, hi, true, false};
}
constexpr Bounds right_open(double lo, double hi) {  // [lo, hi)
  return {lo, hi, false, true};
}
constexpr Bounds at_least(double lo) {
  return {lo, HUGE_VAL, false, false};
}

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
  bool ordered_pair = false;        // a pair is [min, max] with min <= max
  std::vector<std::string> names;   // an enum's
  size_t max_length = 256;          // a string's
  std::vector<std::string> engine;  // validate()'s paths for it (and what lies under them)
  bool required = false;
  bool omit_default = false;            // written only when not the default (added after schema 1)
  bool (*applies)(const T&) = nullptr;  // read and written only when this holds
  std::string applies_doc;              // the problem when given where it does not apply
  bool (*written_if)(const T&) = nullptr;
  std::shared_ptr<const Table<T>> section;  // a section's fields
  nlohmann::json schema;                    // a custom field's JSON Schema (no description)
  std::string type_label;                   // a custom field's type, as the docs name it
  bool single_precision = false;            // a float: its default shown as the float's
  std::function<void(Reader&, T&)> read;    // reads `key` of the reader's object, when present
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
  Field&& is_required() && {
    required = true;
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
  Field&& engine_paths(std::vector<std::string> paths) && {
    engine = std::move(paths);
    return std::move(*this);
  }
  Field&& labelled(const char* label) && {
    type_label = label;
    return std::move(*this);
  }
  Field&& longest(size_t n) && {
    max_length = n;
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

// ---- the parts that do not depend on the value type (field_table.cc)

// The JSON Schema of one field's value (type, range, names, length), without the description.
nlohmann::json value_schema(FieldType type, const Bounds& b, const std::vector<std::string>& names,
                            size_t max_length, bool ordered_pair);
// A string that names a file, as names_a_file() tells one from a built-in name: it holds a '/'
// or ends in ".json". (Whether the file exists is for the reader to say.)
nlohmann::json file_path_schema();
// Numbers as a schema writes them (integral ones as integers).
nlohmann::json schema_numbers(const std::vector<double>& values);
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

// [a, b]: two numbers (ordered: min <= max, which the engine checks).
template <class T, class GetA, class GetB>
Field<T> pair_of(const char* key, GetA get_a, const char*, GetB get_b, const char*,
                 const char* engine, bool ordered, const char* doc) {
  Field<T> f;
  f.key = key;
  f.doc = doc;
  f.engine = {engine};
  f.type = FieldType::kPair;
  f.ordered_pair = ordered;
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

// Anything else: its own reader, writer and schema.
template <class T>
Field<T> custom(const char* key, const char* type_label, std::vector<std::string> engine,
                nlohmann::json schema, std::function<void(Reader&, T&)> read,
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

// ---- what comes from a table

template <class T>
std::vector<const char*> keys_of(const Table<T>& table) {
  std::vector<const char*> keys;
  for (const Field<T>& f : table.fields) keys.push_back(f.key.c_str());
  return keys;
}

// Reads the object `r` stands for: its keys, then each field that is given (a section through
// its own table; a field given where it does not apply is a problem).
template <class T>
bool read_table(Reader& r, const Table<T>& table, T& out) {
  const std::vector<const char*> keys = keys_of(table);
  if (!r.expect_object(keys)) return false;
  if (table.before_read) table.before_read(out);
  for (const Field<T>& f : table.fields) {
    if (f.required && !r.has(f.key.c_str())) {
      r.problem(f.key, "is required");
      continue;
    }
    if (!r.has(f.key.c_str())) continue;
    if (f.applies && !f.applies(out)) {
      r.problem(f.key, f.applies_doc);
      continue;
    }
    if (f.type == FieldType::kSection) {
      Reader sub(r.at(f.key.c_str()), r.path_of(f.key.c_str()), r.problems());
      read_table(sub, *f.section, out);
    } else {
      f.read(r, out);
    }
  }
  if (table.after_read) table.after_read(out);
  if (table.check) table.check(r, out);
  return true;
}

// The object of every field that applies and is written; `defaults` is the value a document
// that says nothing reads as, for the fields written only when they differ from it.
template <class T>
nlohmann::json write_table(const Table<T>& table, const T& value, const T& defaults) {
  nlohmann::json out = nlohmann::json::object();
  for (const Field<T>& f : table.fields) {
    if (f.applies && !f.applies(value)) continue;
    if (f.written_if && !f.written_if(value)) continue;
    nlohmann::json v =
        f.type == FieldType::kSection ? write_table(*f.section, value, defaults) : f.write(value);
    if (v.is_null()) continue;
    if (f.omit_default &&
        v == (f.type == FieldType::kSection ? write_table(*f.section, defaults, defaults)
                                            : f.write(defaults)))
      continue;
    out[f.key] = std::move(v);
  }
  return out;
}

// The JSON Schema of the table's object (draft 2020-12), descriptions with units and defaults.
template <class T>
nlohmann::json table_schema(const Table<T>& table, const T& defaults) {
  nlohmann::json props = nlohmann::json::object();
  std::vector<std::string> required;
  for (const Field<T>& f : table.fields) {
    nlohmann::json s;
    if (f.type == FieldType::kSection) {
      s = table_schema(*f.section, defaults);
    } else if (f.type == FieldType::kCustom) {
      s = f.schema;
      s["description"] = described(f.doc, f.unit, shown_default(f.write(defaults)));
    } else {
      s = value_schema(f.type, f.bounds, f.names, f.max_length, f.ordered_pair);
      if (!f.excluded.empty()) s["not"] = {{"enum", schema_numbers(f.excluded)}};
      s["description"] =
          described(f.doc, f.unit, shown_default(f.write(defaults), f.single_precision));
    }
    props[f.key] = std::move(s);
    if (f.required) required.push_back(f.key);
  }
  nlohmann::json out = {{"type", "object"},
                        {"properties", std::move(props)},
                        {"additionalProperties", false},
                        {"description", table.doc}};
  if (!required.empty()) out["required"] = required;
  return out;
}

// (engine path, file path) for every field and section: a problem of validate() at an engine
// path, or under it, belongs at the file path (the longest engine path that applies wins).
template <class T>
void path_pairs(const Table<T>& table, const std::string& file_prefix,
                std::vector<std::pair<std::string, std::string>>& out) {
  for (const Field<T>& f : table.fields) {
    const std::string file = join(file_prefix, f.key);
    for (const std::string& e : f.engine)
      if (!e.empty()) out.emplace_back(e, file);
    if (f.type == FieldType::kSection) path_pairs(*f.section, file, out);
  }
}

// The docs' rows: "| `key.path` | type | range | default | unit | doc |" for every field.
template <class T>
void doc_rows(const Table<T>& table, const T& defaults, const std::string& prefix,
              std::string& out) {
  for (const Field<T>& f : table.fields) {
    const std::string path = join(prefix, f.key);
    if (f.type == FieldType::kSection) {
      out += "| `" + path + "` | object | | | | " + f.doc + " |\n";
      doc_rows(*f.section, defaults, path, out);
      continue;
    }
    static const char* const kTypes[] = {"number", "integer", "boolean", "string",
                                         "enum",   "[a, b]",  "object",  "see schema"};
    std::string type = f.type_label.empty() ? kTypes[static_cast<int>(f.type)] : f.type_label;
    if (f.type == FieldType::kEnum) {
      type.clear();
      for (const std::string& n : f.names) type += (type.empty() ? "" : ", ") + ("`" + n + "`");
    }
    std::string def;  // (a default of more than a short value is the schema's to show)
    const nlohmann::json d = shown_default(f.write(defaults), f.single_precision);
    if (!d.is_null())
      def = "`" +
            (d.is_string() && !d.get<std::string>().empty() ? d.get<std::string>()
                                                            : default_text(d)) +
            "`";
    std::string doc = f.doc;
    if (f.applies) doc += " (" + f.applies_doc + ")";
    for (char& c : doc)
      if (c == '|') c = '/';
    out += "| `" + path + "` | " + type + (f.required ? " (required)" : "") + " | " +
           bounds_text(f.type, f.bounds) + " | " + def + " | " + f.unit + " | " + doc + " |\n";
  }
}

}  // namespace swarm::config
