#include "api/static_files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <vector>

namespace swarm::api {

namespace {

std::vector<std::string> split(const std::string& rel) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= rel.size()) {
    const size_t end = rel.find('/', start);
    const size_t stop = end == std::string::npos ? rel.size() : end;
    if (stop > start) out.push_back(rel.substr(start, stop - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

const char* content_type(const std::string& name) {
  const size_t dot = name.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : name.substr(dot + 1);
  if (ext == "html") return "text/html; charset=utf-8";
  if (ext == "js" || ext == "mjs") return "text/javascript; charset=utf-8";
  if (ext == "css") return "text/css; charset=utf-8";
  if (ext == "json" || ext == "map") return "application/json";
  if (ext == "svg") return "image/svg+xml";
  if (ext == "png") return "image/png";
  if (ext == "ico") return "image/x-icon";
  if (ext == "txt") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

// lstat() of every component below the root: false when one is missing or a symbolic link.
bool no_links(const std::filesystem::path& root, const std::vector<std::string>& parts,
              struct stat& last) {
  std::string p = root.string();
  for (const std::string& part : parts) {
    p += "/" + part;
    if (::lstat(p.c_str(), &last) != 0 || S_ISLNK(last.st_mode)) return false;
  }
  return true;
}

}  // namespace

std::optional<std::string> normalise_web_path(const std::string& url_path) {
  if (url_path.find('\\') != std::string::npos || url_path.find('\0') != std::string::npos)
    return std::nullopt;
  std::vector<std::string> kept;
  for (const std::string& part : split(url_path)) {
    if (part == ".") continue;
    if (part == "..") {
      if (kept.empty()) return std::nullopt;
      kept.pop_back();
      continue;
    }
    kept.push_back(part);
  }
  std::string out;
  for (const std::string& part : kept) out += (out.empty() ? "" : "/") + part;
  return out;
}

bool denied_web_path(const std::string& relative) {
  const std::vector<std::string> parts = split(relative);
  for (const std::string& part : parts)
    if (part == "node_modules" || part[0] == '.') return true;
  return !parts.empty() && parts.size() == 1 && parts[0].rfind("package", 0) == 0;
}

StaticFiles::StaticFiles(const std::filesystem::path& root) {
  std::error_code ec;
  if (!root.empty()) root_ = std::filesystem::canonical(root, ec);
  if (ec) root_.clear();
}

std::optional<StaticFile> StaticFiles::find(const std::string& url_path) const {
  if (root_.empty()) return std::nullopt;
  const auto rel = normalise_web_path(url_path);
  if (!rel || denied_web_path(*rel)) return std::nullopt;
  std::vector<std::string> parts = split(*rel);
  struct stat st {};
  if (!no_links(root_, parts, st)) return std::nullopt;
  if (parts.empty() || S_ISDIR(st.st_mode)) {
    parts.push_back("index.html");
    if (!no_links(root_, parts, st)) return std::nullopt;
  }
  if (!S_ISREG(st.st_mode)) return std::nullopt;  // no devices, FIFOs or sockets
  std::string path = root_.string();
  for (const std::string& part : parts) path += "/" + part;
  // O_NOFOLLOW: a component swapped for a link after the checks still fails here (the last)
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return std::nullopt;
  StaticFile file;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) ||
      static_cast<size_t>(st.st_size) > kMaxFileBytes) {
    ::close(fd);
    return std::nullopt;
  }
  file.body.resize(static_cast<size_t>(st.st_size));
  size_t got = 0;
  while (got < file.body.size()) {
    const ssize_t n = ::read(fd, &file.body[got], file.body.size() - got);
    if (n <= 0) break;
    got += static_cast<size_t>(n);
  }
  ::close(fd);
  file.body.resize(got);
  file.content_type = content_type(parts.back());
  return file;
}

}  // namespace swarm::api
