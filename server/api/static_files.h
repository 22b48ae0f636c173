// The dashboard's files: regular files inside the web root, found by their normalised path,
// never through a symbolic link, never the npm tree, the package files or hidden files.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace swarm::api {

// The path relative to the root ("" = the root itself), with "." and ".." resolved and empty
// segments dropped; nullopt when it would leave the root or holds a backslash or NUL.
std::optional<std::string> normalise_web_path(const std::string& url_path);

// True for what the web root holds but does not serve: node_modules anywhere, hidden files and
// directories, and the package files at its top (checked on the normalised path).
bool denied_web_path(const std::string& relative);

struct StaticFile {
  std::string body;
  std::string content_type;
};

class StaticFiles {
 public:
  explicit StaticFiles(const std::filesystem::path& root);  // root "" = serve nothing
  // The file a request path names (a directory gives its index.html), or nullopt.
  std::optional<StaticFile> find(const std::string& url_path) const;

  static constexpr size_t kMaxFileBytes = 16 << 20;

 private:
  std::filesystem::path root_;
};

}  // namespace swarm::api
