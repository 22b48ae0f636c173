// Off-screen OpenGL rendering with OSMesa (llvmpipe on the CPU: no display, no GPU): map images,
// 3D arena views and fitness plots. One context, made current on the thread that created it: use
// a GlRenderer from one thread only (RenderService runs one on its own thread).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "render/image.h"
#include "render/scenes.h"

namespace swarm::render {

class GlRenderer {
 public:
  // nullptr with `error` set when OSMesa cannot create a context.
  static std::unique_ptr<GlRenderer> create(std::string& error);
  ~GlRenderer();
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  Image map(const MapScene& scene, const MapImageOptions& options);
  Image arena(const ArenaScene& scene, const ArenaImageOptions& options);
  Image fitness_plot(const std::vector<PlotSeries>& series, const PlotOptions& options);
  Image chart(const Chart& chart, const PlotOptions& options);
  Image heatmap(const Heatmap& heatmap, const PlotOptions& options);

 private:
  GlRenderer() = default;
  void begin(int width, int height);  // makes the context current on a buffer of this size
  Image finish();                     // glFinish, read back top row first
  struct Context;
  std::unique_ptr<Context> c_;
};

}  // namespace swarm::render
