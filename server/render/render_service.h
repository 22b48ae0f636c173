// The server's renderer: GL work on one thread of its own (the OSMesa context lives there), PNG
// encoding there too, and a cache of encoded images by key (job, generation, options, ...), each
// with an ETag, so a repeated request costs a lookup; the cache is bounded in bytes.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "render/gl_renderer.h"

namespace swarm::render {

struct Png {
  std::string bytes;
  std::string etag;  // quoted, as in the header
};

class RenderService {
 public:
  // `cache_bytes`: the encoded images kept, in bytes (least recently used go first)
  explicit RenderService(size_t cache_bytes = 64u << 20);
  ~RenderService();
  RenderService(const RenderService&) = delete;
  RenderService& operator=(const RenderService&) = delete;

  // False (with error()) when OSMesa could not start.
  bool available();
  std::string error();
  // The cached image for `key`, else `draw` run on the render thread and encoded. Throws what
  // `draw` throws, or std::runtime_error when rendering is unavailable.
  std::shared_ptr<const Png> render(const std::string& key, std::function<Image(GlRenderer&)> draw);
  std::shared_ptr<const Png> cached(const std::string& key);

 private:
  void run();

  std::mutex mu_;
  std::condition_variable wake_, ready_;
  std::deque<std::packaged_task<std::shared_ptr<const Png>(GlRenderer&)>> tasks_;
  bool stop_ = false, started_ = false, ok_ = false;
  std::string error_;
  size_t capacity_bytes_;
  size_t cached_bytes_ = 0;
  std::list<std::string> lru_;  // most recent first
  std::map<std::string, std::pair<std::shared_ptr<const Png>, std::list<std::string>::iterator>>
      cache_;
  std::thread thread_;
};

// "\"<16 hex digits>\"": FNV-1a of the bytes.
std::string etag_of(const std::string& bytes);

}  // namespace swarm::render
