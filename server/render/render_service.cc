#include "render/render_service.h"

#include <stdexcept>

#include "swarm/base.h"

namespace swarm::render {

std::string etag_of(const std::string& bytes) {
  return "\"" + fnv1a_hex(bytes) + "\"";
}

RenderService::RenderService(size_t cache_bytes) : capacity_bytes_(cache_bytes) {
  thread_ = std::thread([this] { run(); });
  std::unique_lock<std::mutex> lock(mu_);
  ready_.wait(lock, [&] { return started_; });
}

RenderService::~RenderService() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

bool RenderService::available() {
  std::lock_guard<std::mutex> lock(mu_);
  return ok_;
}

std::string RenderService::error() {
  std::lock_guard<std::mutex> lock(mu_);
  return error_;
}

void RenderService::run() {
  std::string error;
  std::unique_ptr<GlRenderer> gl = GlRenderer::create(error);
  {
    std::lock_guard<std::mutex> lock(mu_);
    ok_ = gl != nullptr;
    error_ = error;
    started_ = true;
  }
  ready_.notify_all();
  for (;;) {
    std::packaged_task<std::shared_ptr<const Png>(GlRenderer&)> task;
    {
      std::unique_lock<std::mutex> lock(mu_);
      wake_.wait(lock, [&] { return stop_ || !tasks_.empty(); });
      if (stop_ && tasks_.empty()) return;
      task = std::move(tasks_.front());
      tasks_.pop_front();
    }
    task(*gl);  // exceptions go to the waiting caller through the future
  }
}

std::shared_ptr<const Png> RenderService::cached(const std::string& key) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = cache_.find(key);
  if (it == cache_.end()) return nullptr;
  lru_.splice(lru_.begin(), lru_, it->second.second);
  return it->second.first;
}

std::shared_ptr<const Png> RenderService::render(const std::string& key,
                                                 std::function<Image(GlRenderer&)> draw) {
  if (auto hit = cached(key)) return hit;
  std::future<std::shared_ptr<const Png>> result;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!ok_) throw std::runtime_error("rendering unavailable: " + error_);
    std::packaged_task<std::shared_ptr<const Png>(GlRenderer&)> task(
        [draw = std::move(draw)](GlRenderer& gl) {
          auto png = std::make_shared<Png>();
          png->bytes = encode_png(draw(gl));
          png->etag = etag_of(png->bytes);
          return std::shared_ptr<const Png>(png);
        });
    result = task.get_future();
    tasks_.push_back(std::move(task));
  }
  wake_.notify_one();
  std::shared_ptr<const Png> png = result.get();
  std::lock_guard<std::mutex> lock(mu_);
  if (!cache_.count(key) && png->bytes.size() <= capacity_bytes_) {
    lru_.push_front(key);
    cache_[key] = {png, lru_.begin()};
    cached_bytes_ += png->bytes.size();
    while (cached_bytes_ > capacity_bytes_) {
      auto last = cache_.find(lru_.back());
      cached_bytes_ -= last->second.first->bytes.size();
      cache_.erase(last);
      lru_.pop_back();
    }
  }
  return png;
}

}  // namespace swarm::render
