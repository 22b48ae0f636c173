// Strict reading of JSON documents into engine value types: unknown keys, wrong types and bad
// values are all reported, each with its path, instead of stopping at the first.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "swarm/base.h"
#include "swarm/geometry.h"

namespace swarm::config {

using nlohmann::json;
// A JSON Schema document: its keys in the order written (a table's order, which editors show).
using Schema = nlohmann::ordered_json;

constexpr size_t kMaxDocumentBytes = 1 << 20;  // 1 MiB
constexpr int kMaxNestingDepth = 32;
constexpr size_t kMaxDocumentValues = 200000;  // values and keys in one document

// The name in `names` nearest to `given` when it looks like a typo of it ("" if none).
std::string closest_name(const std::string& given, const std::vector<std::string>& names);

// Parses text into `out`; on failure returns false and adds a problem at `path` ("" = document).
bool parse_document(std::string_view text, json& out, Problems& problems,
                    size_t max_bytes = kMaxDocumentBytes, size_t max_values = kMaxDocumentValues);

// Parses a document and reads it with from_json(const json&) -> Result<T>.
template <class T, class F>
Result<T> parse_with(std::string_view text, F&& from_json) {
  Result<T> res;
  json j;
  if (!parse_document(text, j, res.problems)) return res;
  return from_json(j);
}

// True when a command-line argument names a file rather than a built-in config: it contains a
// '/' or ends in ".json".
bool names_a_file(const std::string& arg);

// The folder of a document being read from a file: the files it names (a job's arena and
// robot_model files, a suite's arena files, a genome file's job's) are taken beside it, not in
// the working directory. Set for the reading of one file (this thread, this scope); a file named
// inside it takes its own folder while it is read.
class DocumentFolder {
 public:
  explicit DocumentFolder(const std::string& file_path);
  ~DocumentFolder();
  DocumentFolder(const DocumentFolder&) = delete;
  DocumentFolder& operator=(const DocumentFolder&) = delete;

 private:
  std::string previous_;
};
// A file as the document being read names it: beside that document (absolute paths, paths read
// outside any file, and built-in names, !names_a_file, as they are).
std::string beside_document(const std::string& path);

// Reads a whole text file of at most kMaxDocumentBytes (+1, so that parsing reports the size);
// on failure returns false and adds a problem naming `what`, the path and where it looked.
bool read_text_file(const std::string& path, const char* what, std::string& out, Problems& problems,
                    size_t max_bytes = kMaxDocumentBytes);

// Joins a parent path and a key: join("spawn", "x_m") == "spawn.x_m".
std::string join(const std::string& parent, const std::string& key);
std::string index(const std::string& parent, size_t i);

class Reader {
 public:
  Reader(const json& object, std::string path, Problems& problems)
      : j_(object), path_(std::move(path)), problems_(problems) {}

  // Reports a problem unless the value is an object with only the allowed keys.
  bool expect_object(std::initializer_list<const char*> allowed) {
    return expect_object(std::vector<const char*>(allowed));
  }
  bool expect_object(const std::vector<const char*>& allowed);
  bool has(const char* key) const { return j_.is_object() && j_.contains(key); }
  const json& at(const char* key) const { return j_.at(key); }
  std::string path_of(const char* key) const { return join(path_, key); }

  // Each reads `key` if present (keeping `out` as the default otherwise) and reports problems.
  // With `required`, a missing key is a problem too.
  void number(const char* key, double& out, bool required = false);
  void number_in(const char* key, double& out, double lo, double hi, bool required = false);
  void integer_in(const char* key, int64_t& out, int64_t lo, int64_t hi, bool required = false);
  void boolean(const char* key, bool& out, bool required = false);
  void string(const char* key, std::string& out, bool required = false, size_t max_len = 256);
  // a two-element array of numbers
  void pair(const char* key, double& a, double& b, bool required = false);
  void vec2(const char* key, Vec2& out, bool required = false) {
    pair(key, out.x, out.y, required);
  }

  void problem(const std::string& sub_path, const std::string& message);
  Problems& problems() { return problems_; }

 private:
  // the value at `key`, or null (reporting a problem when `required`)
  const json* find(const char* key, bool required);

  const json& j_;
  std::string path_;
  Problems& problems_;
};

const char* type_name(const json& v);

}  // namespace swarm::config
