#include "config/field.h"

#include <charconv>
#include <cstdlib>
#include <string>

namespace swarm::config {

namespace {

using nlohmann::json;

// A schema's number: an integral double as an integer, so that the document reads 1, not 1.0.
Schema schema_number(double v) {
  if (std::nearbyint(v) == v && std::fabs(v) < 9.007199254740992e15)
    return Schema(static_cast<int64_t>(v));
  return Schema(v);
}

void add_bounds(Schema& s, const Bounds& b) {
  if (std::isfinite(b.min)) s[b.min_open ? "exclusiveMinimum" : "minimum"] = schema_number(b.min);
  if (std::isfinite(b.max)) s[b.max_open ? "exclusiveMaximum" : "maximum"] = schema_number(b.max);
}

}  // namespace

Schema file_path_schema() {
  return {{"type", "string"}, {"pattern", "/|\\.json$"}};
}

Schema nullable_keys(const Schema& object) {
  Schema out = object;
  if (!object.contains("properties")) return out;
  for (auto& [key, value] : out["properties"].items()) {
    value = nullable_keys(value);
    // null beside what the key takes, in the key's own schema (so that its properties, range
    // and description stay where editors look for them)
    if (value.contains("type") && value["type"].is_string()) {
      value["type"] = {value["type"], "null"};
      if (value.contains("enum")) value["enum"].push_back(nullptr);
    } else if (value.contains("enum")) {
      value["enum"].push_back(nullptr);
    } else if (value.contains("const")) {
      value["enum"] = {value["const"], nullptr};
      value.erase("const");
    } else if (value.contains("anyOf") || value.contains("oneOf")) {
      value[value.contains("anyOf") ? "anyOf" : "oneOf"].push_back({{"type", "null"}});
    } else {
      Schema inner = value;
      inner.erase("description");
      Schema wrapped;
      if (value.contains("description")) wrapped["description"] = value["description"];
      wrapped["anyOf"] = {inner, {{"type", "null"}}};
      value = wrapped;
    }
  }
  return out;
}

Schema no_nulls(const std::string& self) {
  return {{"anyOf",
           {{{"type", {"string", "number", "boolean", "array"}}},
            {{"type", "object"}, {"additionalProperties", {{"$ref", self}}}}}}};
}

Schema schema_numbers(const std::vector<double>& values) {
  Schema out = Schema::array();
  for (double v : values) out.push_back(schema_number(v));
  return out;
}

Schema value_schema(FieldType type, const Bounds& b, const std::vector<std::string>& names,
                    size_t max_length) {
  Schema s;
  switch (type) {
    case FieldType::kNumber:
      s["type"] = "number";
      add_bounds(s, b);
      break;
    case FieldType::kInteger:
      s["type"] = "integer";
      add_bounds(s, b);
      break;
    case FieldType::kBoolean:
      s["type"] = "boolean";
      break;
    case FieldType::kString:
      s = {{"type", "string"}, {"maxLength", max_length}};
      break;
    case FieldType::kEnum:
      if (names.size() == 1)
        s["const"] = names[0];
      else
        s["enum"] = names;
      break;
    case FieldType::kPair: {
      Schema item = {{"type", "number"}};
      add_bounds(item, b);
      s = {{"type", "array"}, {"items", item}, {"minItems", 2}, {"maxItems", 2}};
      // (min <= max is the engine's: a schema cannot compare two items)
      break;
    }
    case FieldType::kSection:
    case FieldType::kCustom:
      break;
  }
  return s;
}

std::string described(const std::string& doc, const std::string& unit, const json& def) {
  std::string out = doc;
  if (!unit.empty()) out += " Unit: " + unit + ".";
  if (!def.is_null()) out += " Default: " + default_text(def) + ".";
  return out;
}

std::string enum_problem(const std::vector<std::string>& names, const std::string& got) {
  if (names.size() == 1) return "must be \"" + names[0] + "\"; got \"" + got + "\"";
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return "must be one of " + list + "; got \"" + got + "\"";
}

json shown_default(const json& v, bool single_precision) {
  if (single_precision && v.is_number_float()) {
    // the float's shortest digits (0.85f, not 0.8500000238418579)
    char buf[32];
    const auto end = std::to_chars(buf, buf + sizeof buf, static_cast<float>(v.get<double>())).ptr;
    return json(std::strtod(std::string(buf, end).c_str(), nullptr));
  }
  if (v.is_primitive() || (v.is_array() && v.size() <= 2 && v.dump().size() <= 24)) return v;
  return nullptr;
}

std::string default_text(const json& v) {
  if (v.is_number_float()) return range_number(v.get<double>());  // (as messages write numbers)
  if (v.is_array()) {
    std::string out = "[";
    for (const json& x : v) out += (out.size() > 1 ? ", " : "") + default_text(x);
    return out + "]";
  }
  return v.dump();
}

std::string bounds_text(FieldType type, const Bounds& b) {
  if (type != FieldType::kNumber && type != FieldType::kInteger && type != FieldType::kPair)
    return "";
  if (!std::isfinite(b.min) && !std::isfinite(b.max)) return "";
  return range_text(b);  // (as validate()'s messages write it)
}

}  // namespace swarm::config
