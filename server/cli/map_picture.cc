#include "cli/map_picture.h"

#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include "render/gl_renderer.h"
#include "render/image.h"
#include "render/map_png.h"

namespace swarm::cli {

void write_map_picture(const std::filesystem::path& file, const render::MapScene& scene) {
  // one context for the process (the CLI draws from one thread)
  static std::unique_ptr<render::GlRenderer> gl;
  static std::string gl_error;
  if (!gl && gl_error.empty()) {
    gl = render::GlRenderer::create(gl_error);
    if (!gl)
      std::fprintf(stderr, "warning: map pictures without walls and paths (OSMesa: %s)\n",
                   gl_error.c_str());
  }
  const std::string tmp = file.string() + ".tmp";
  if (!gl) {
    std::string err;
    if (!render::write_ros_map_png(scene.width, scene.height, scene.cells, tmp, &err))
      throw std::runtime_error(err);
  } else {
    const std::string bytes = render::encode_png(gl->map(scene, render::MapImageOptions{}));
    std::ofstream out(tmp, std::ios::binary);
    out << bytes;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, file);
}

}  // namespace swarm::cli
