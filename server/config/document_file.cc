// The files a document names, read beside it (json_reader.h declares these).
#include <filesystem>
#include <fstream>
#include <string>

#include "config/json_reader.h"

namespace swarm::config {

bool names_a_file(const std::string& arg) {
  return arg.find('/') != std::string::npos ||
         (arg.size() > 5 && arg.compare(arg.size() - 5, 5, ".json") == 0);
}

namespace {
thread_local std::string t_document_folder;
}  // namespace

DocumentFolder::DocumentFolder(const std::string& file_path) : previous_(t_document_folder) {
  t_document_folder = std::filesystem::path(file_path).parent_path().string();
}

DocumentFolder::~DocumentFolder() {
  t_document_folder = previous_;
}

std::string beside_document(const std::string& path) {
  const std::filesystem::path p(path);
  if (!names_a_file(path) || p.is_absolute() || t_document_folder.empty()) return path;
  return (std::filesystem::path(t_document_folder) / p).lexically_normal().string();
}

bool read_text_file(const std::string& path, const char* what, std::string& out, Problems& problems,
                    size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::error_code ec;
    const std::filesystem::path looked = std::filesystem::absolute(path, ec);
    problems.push_back(
        {"", std::string("cannot read ") + what + " file '" + path + "'" +
                 (ec || path == looked.string()
                      ? std::string()
                      : " (looked for " + looked.lexically_normal().string() + ")")});
    return false;
  }
  out.clear();
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    out.append(buf, static_cast<size_t>(in.gcount()));
    if (out.size() > max_bytes) break;
  }
  return true;
}

}  // namespace swarm::config
