// What comes from a file kind's field table (field.h): the reader, the writer, the JSON Schema,
// the engine-to-file path pairs and the docs' rows.
#pragma once

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "config/field.h"

namespace swarm::config {

template <class T>
std::vector<const char*> keys_of(const Table<T>& table) {
  std::vector<const char*> keys;
  for (const Field<T>& f : table.fields) keys.push_back(f.key.c_str());
  return keys;
}

// Reads the object `r` stands for: its keys, then each field that is given, by read rank (a
// section through its own table; a field given where it does not apply is a problem).
template <class T>
bool read_table(Reader& r, const Table<T>& table, T& out) {
  const std::vector<const char*> keys = keys_of(table);
  if (!r.expect_object(keys)) return false;
  if (table.before_read) table.before_read(out);
  std::vector<const Field<T>*> order;
  for (const Field<T>& f : table.fields) order.push_back(&f);
  std::stable_sort(order.begin(), order.end(), [](const Field<T>* a, const Field<T>* b) {
    return a->read_rank < b->read_rank;
  });
  for (const Field<T>* field : order) {
    const Field<T>& f = *field;
    const size_t before = r.problems().size();
    if (f.required && !r.has(f.key.c_str())) {
      r.problem(f.key, f.missing);
    } else if (!r.has(f.key.c_str())) {
      continue;
    } else if (f.applies && !f.applies(out)) {
      r.problem(f.key, f.applies_doc);
    } else if (f.type == FieldType::kSection) {
      Reader sub(r.at(f.key.c_str()), r.path_of(f.key.c_str()), r.problems());
      read_table(sub, *f.section, out);
    } else {
      f.read(r, out);
    }
    if (f.others_need_it && r.problems().size() > before) return true;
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
Schema table_schema(const Table<T>& table, const T& defaults) {
  Schema props = Schema::object();
  std::vector<std::string> required;
  for (const Field<T>& f : table.fields) {
    Schema s;
    if (f.type == FieldType::kSection) {
      s = table_schema(*f.section, defaults);
    } else {
      // (a required field has no default to show)
      const nlohmann::json shown = f.required || f.informative
                                       ? nlohmann::json()
                                       : shown_default(f.write(defaults), f.single_precision);
      if (f.type == FieldType::kCustom) {
        s = f.schema;
      } else {
        s = value_schema(f.type, f.bounds, f.names, f.max_length);
        if (!f.excluded.empty()) s["not"] = {{"enum", schema_numbers(f.excluded)}};
      }
      s["description"] = described(f.doc, f.unit, shown);
    }
    props[f.key] = std::move(s);
    if (f.required) required.push_back(f.key);
  }
  Schema out = {{"type", "object"},
                {"properties", std::move(props)},
                {"additionalProperties", false},
                {"description", table.doc}};
  if (!required.empty()) out["required"] = required;
  return out;
}

// A file kind's whole schema document: its $id and title, then the table's object.
template <class T>
Schema document_schema(const char* id, const char* title, const Table<T>& table,
                       const T& defaults) {
  Schema out = {
      {"$schema", "https://json-schema.org/draft/2020-12/schema"}, {"$id", id}, {"title", title}};
  out.update(table_schema(table, defaults));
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

// The docs' rows: "| `key.path` | type | range | default | unit | doc |" for every field (the
// rows of fields_markdown, below).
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
    const nlohmann::json d = f.required || f.informative
                                 ? nlohmann::json()
                                 : shown_default(f.write(defaults), f.single_precision);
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

// The docs' field table of a file kind: the header and a row for every field.
template <class T>
std::string fields_markdown(const Table<T>& table, const T& defaults) {
  std::string out =
      "| key | type | range | default | unit | meaning |\n|---|---|---|---|---|---|\n";
  doc_rows(table, defaults, "", out);
  return out;
}

}  // namespace swarm::config
