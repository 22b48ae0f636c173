#include "render/gl_renderer.h"

// legacy (compatibility profile) GL: fixed-function lines, lighting and immediate mode are all
// these pictures need, and OSMesa's llvmpipe gives a 4.5 compatibility context
#include <GL/gl.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "render/map_raster.h"
#include "render/stroke_font.h"

namespace swarm::render {

std::array<uint8_t, 3> robot_colour(int i) {
  static const std::array<std::array<uint8_t, 3>, 10> palette = {{{31, 119, 180},
                                                                  {255, 127, 14},
                                                                  {44, 160, 44},
                                                                  {214, 39, 40},
                                                                  {148, 103, 189},
                                                                  {140, 86, 75},
                                                                  {227, 119, 194},
                                                                  {23, 190, 207},
                                                                  {188, 189, 34},
                                                                  {127, 127, 127}}};
  return palette[static_cast<size_t>(i) % palette.size()];
}

struct GlRenderer::Context {
  OSMesaContext ctx = nullptr;
  std::vector<uint8_t> buffer;
  int width = 0, height = 0;
  ~Context() {
    if (!ctx) return;
    // release it first: Mesa frees the framebuffer it made for our buffer only then
    OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    OSMesaDestroyContext(ctx);
  }
};

namespace {

void colour(const std::array<uint8_t, 3>& c, double alpha = 1.0) {
  glColor4d(c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, alpha);
}

// A 2D picture on white, in pixel coordinates with y down.
void start_2d(int w, int h) {
  glViewport(0, 0, w, h);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(0, w, h, 0, -1, 1);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_LIGHTING);
  glClearColor(1, 1, 1, 1);
  glClear(GL_COLOR_BUFFER_BIT);
}

void smooth_lines(double width_px) {
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glEnable(GL_LINE_SMOOTH);
  glHint(GL_LINE_SMOOTH_HINT, GL_NICEST);
  glLineWidth(static_cast<float>(width_px));
}

void segments(const std::vector<Vec2>& pts) {
  glBegin(GL_LINES);
  for (const Vec2& p : pts) glVertex2d(p.x, p.y);
  glEnd();
}

void disc(Vec2 c, double r, int n = 32) {
  glBegin(GL_TRIANGLE_FAN);
  glVertex2d(c.x, c.y);
  for (int k = 0; k <= n; ++k) {
    const double a = 2 * kPi * k / n;
    glVertex2d(c.x + r * std::cos(a), c.y + r * std::sin(a));
  }
  glEnd();
}

void circle(Vec2 c, double r, int n = 32) {
  glBegin(GL_LINE_LOOP);
  for (int k = 0; k < n; ++k) {
    const double a = 2 * kPi * k / n;
    glVertex2d(c.x + r * std::cos(a), c.y + r * std::sin(a));
  }
  glEnd();
}

void text(const std::string& s, Vec2 origin, double cap_px) {
  std::vector<Vec2> segs;
  text_segments(s, origin, cap_px, segs);
  segments(segs);
}

std::string format_tick(double v) {
  char buf[32];
  if (v == 0) return "0";
  if (std::abs(v) >= 1e4 || std::abs(v) < 1e-3)
    std::snprintf(buf, sizeof buf, "%.1e", v);
  else
    std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// A box (as in the arena) from z0 to z1 with outward normals, for lit 3D views.
void box_3d(const Box2& b, double z0, double z1) {
  Vec2 c[4];
  const double hx = b.half_extents.x, hy = b.half_extents.y;
  const Vec2 local[4] = {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
  for (int k = 0; k < 4; ++k) c[k] = b.to_world(local[k]);
  glBegin(GL_QUADS);
  glNormal3d(0, 0, 1);
  for (int k = 0; k < 4; ++k) glVertex3d(c[k].x, c[k].y, z1);
  for (int k = 0; k < 4; ++k) {
    const Vec2 a = c[k], d = c[(k + 1) % 4];
    const Vec2 n = {d.y - a.y, a.x - d.x};  // outward for counter-clockwise corners
    const double len = std::hypot(n.x, n.y);
    glNormal3d(n.x / len, n.y / len, 0);
    glVertex3d(a.x, a.y, z0);
    glVertex3d(d.x, d.y, z0);
    glVertex3d(d.x, d.y, z1);
    glVertex3d(a.x, a.y, z1);
  }
  glEnd();
}

void cylinder_3d(Vec2 c, double r, double z0, double z1, int n = 40) {
  glBegin(GL_QUAD_STRIP);
  for (int k = 0; k <= n; ++k) {
    const double a = 2 * kPi * k / n;
    glNormal3d(std::cos(a), std::sin(a), 0);
    glVertex3d(c.x + r * std::cos(a), c.y + r * std::sin(a), z0);
    glVertex3d(c.x + r * std::cos(a), c.y + r * std::sin(a), z1);
  }
  glEnd();
  glBegin(GL_TRIANGLE_FAN);
  glNormal3d(0, 0, 1);
  glVertex3d(c.x, c.y, z1);
  for (int k = 0; k <= n; ++k) {
    const double a = 2 * kPi * k / n;
    glVertex3d(c.x + r * std::cos(a), c.y + r * std::sin(a), z1);
  }
  glEnd();
}

// gluPerspective and gluLookAt, without GLU
void perspective(double fovy_deg, double aspect, double z_near, double z_far) {
  const double f = 1.0 / std::tan(fovy_deg * kPi / 360.0);
  const double m[16] = {f / aspect,
                        0,
                        0,
                        0,
                        0,
                        f,
                        0,
                        0,
                        0,
                        0,
                        (z_far + z_near) / (z_near - z_far),
                        -1,
                        0,
                        0,
                        2 * z_far * z_near / (z_near - z_far),
                        0};
  glMultMatrixd(m);
}

void look_at(const double eye[3], const double at[3], const double up[3]) {
  double f[3] = {at[0] - eye[0], at[1] - eye[1], at[2] - eye[2]};
  const double fl = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  for (double& v : f) v /= fl;
  double s[3] = {f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2],
                 f[0] * up[1] - f[1] * up[0]};
  const double sl = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  for (double& v : s) v /= sl;
  const double u[3] = {s[1] * f[2] - s[2] * f[1], s[2] * f[0] - s[0] * f[2],
                       s[0] * f[1] - s[1] * f[0]};
  const double m[16] = {s[0], u[0], -f[0], 0, s[1], u[1], -f[1], 0,
                        s[2], u[2], -f[2], 0, 0,    0,    0,     1};
  glMultMatrixd(m);
  glTranslated(-eye[0], -eye[1], -eye[2]);
}

// Averages factor x factor blocks (the supersampled picture down to its size).
Image downsample(const Image& big, int factor) {
  if (factor <= 1) return big;
  Image out;
  out.width = big.width / factor;
  out.height = big.height / factor;
  out.rgba.resize(static_cast<size_t>(out.width) * out.height * 4);
  const int n = factor * factor;
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      int sum[4] = {0, 0, 0, 0};
      for (int dy = 0; dy < factor; ++dy)
        for (int dx = 0; dx < factor; ++dx) {
          const uint8_t* p = big.pixel(x * factor + dx, y * factor + dy);
          for (int c = 0; c < 4; ++c) sum[c] += p[c];
        }
      uint8_t* q = out.pixel(x, y);
      for (int c = 0; c < 4; ++c) q[c] = static_cast<uint8_t>((sum[c] + n / 2) / n);
    }
  return out;
}

}  // namespace

std::unique_ptr<GlRenderer> GlRenderer::create(std::string& error) {
  std::unique_ptr<GlRenderer> r(new GlRenderer());
  r->c_ = std::make_unique<Context>();
  r->c_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!r->c_->ctx) {
    error = "OSMesa: cannot create a GL context";
    return nullptr;
  }
  r->begin(16, 16);  // current from now on, on this thread
  return r;
}

GlRenderer::~GlRenderer() = default;

void GlRenderer::begin(int width, int height) {
  Context& c = *c_;
  c.width = width;
  c.height = height;
  c.buffer.assign(static_cast<size_t>(width) * height * 4, 0);
  OSMesaMakeCurrent(c.ctx, c.buffer.data(), GL_UNSIGNED_BYTE, width, height);
  // the buffer is bottom-up by default; reading back flips it
}

Image GlRenderer::finish() {
  glFinish();
  const Context& c = *c_;
  Image img;
  img.width = c.width;
  img.height = c.height;
  img.rgba.resize(c.buffer.size());
  const size_t row = static_cast<size_t>(c.width) * 4;
  for (int y = 0; y < c.height; ++y)
    std::memcpy(&img.rgba[y * row], &c.buffer[(c.height - 1 - y) * row], row);
  return img;
}

Image GlRenderer::map(const MapScene& s, const MapImageOptions& o) {
  const Viewport v =
      fit_viewport(s.origin_m.x, s.origin_m.y, s.origin_m.x + s.width * s.resolution_m,
                   s.origin_m.y + s.height * s.resolution_m, o.long_side_px);
  const int W = v.width_px, H = v.height_px;
  // the scale bar has a band of its own below the map: over the map it hid what was there (a
  // robot's final pose, a corner of the floor)
  const double cap = std::max(7.0, o.long_side_px / 50.0);
  const int band = o.scale_bar ? static_cast<int>(std::ceil(cap * 3.2)) : 0;
  begin(W, H + band);
  start_2d(W, H + band);

  // the grid: one texel per cell, nearest filtering (cells stay crisp squares)
  const Image tex = grid_to_rgba(s.width, s.height, s.cells);
  GLuint id = 0;
  glGenTextures(1, &id);
  glBindTexture(GL_TEXTURE_2D, id);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, tex.width, tex.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               tex.rgba.data());
  glEnable(GL_TEXTURE_2D);
  glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
  glBegin(GL_QUADS);
  glTexCoord2d(0, 0), glVertex2d(0, 0);
  glTexCoord2d(1, 0), glVertex2d(W, 0);
  glTexCoord2d(1, 1), glVertex2d(W, H);
  glTexCoord2d(0, 1), glVertex2d(0, H);
  glEnd();
  glDisable(GL_TEXTURE_2D);
  glDeleteTextures(1, &id);

  // lines through pixel centres: a thin line on a cell boundary covers one pixel row fully
  // instead of two by halves
  glTranslated(0.5, 0.5, 0);
  const double line_px = std::max(1.0, o.long_side_px / 400.0);
  smooth_lines(line_px);
  if (o.overlay && s.has_arena) {
    // the true geometry as thin outlines, over the map: where the map and the world disagree
    glColor4d(0.85, 0.15, 0.1, 0.9);
    for (const Box2& b : static_boxes(s.arena)) {
      const double hx = b.half_extents.x, hy = b.half_extents.y;
      glBegin(GL_LINE_LOOP);
      for (Vec2 l : {Vec2{-hx, -hy}, Vec2{hx, -hy}, Vec2{hx, hy}, Vec2{-hx, hy}}) {
        const Vec2 p = v.to_px(b.to_world(l));
        glVertex2d(p.x, p.y);
      }
      glEnd();
    }
  }
  if (o.trajectories) {
    smooth_lines(line_px * 1.2);
    for (size_t r = 0; r < s.trajectories.size(); ++r) {
      colour(robot_colour(static_cast<int>(r)), 0.85);
      glBegin(GL_LINE_STRIP);
      for (const Vec2& w : s.trajectories[r]) {
        const Vec2 p = v.to_px(w);
        glVertex2d(p.x, p.y);
      }
      glEnd();
    }
  }
  // final poses: the body as a disc in the robot's colour, its heading as a line to the rim
  const double r_px = std::max(3.0, s.robot_radius_m * v.px_per_m);
  for (size_t r = 0; r < s.final_poses.size(); ++r) {
    const Pose2& q = s.final_poses[r];
    const Vec2 c = v.to_px(q.position());
    colour(robot_colour(static_cast<int>(r)));
    disc(c, r_px);
    smooth_lines(line_px);
    glColor4d(0.1, 0.1, 0.1, 1);
    circle(c, r_px);
    smooth_lines(std::max(1.5, line_px * 1.5));
    glBegin(GL_LINES);
    glVertex2d(c.x, c.y);
    glVertex2d(c.x + r_px * std::cos(q.yaw_rad), c.y - r_px * std::sin(q.yaw_rad));
    glEnd();
  }
  if (o.scale_bar) {
    // in the band below the map, left: a bar of a round length, at most a quarter of the width
    const double len_m = scale_bar_length(0.25 * (v.x1 - v.x0));
    const double len_px = len_m * v.px_per_m;
    char label[32];
    std::snprintf(label, sizeof label, "%g m", len_m);
    const double pad = cap * 0.6, x0 = pad * 1.5, y0 = H + band - pad * 1.2;
    glDisable(GL_LINE_SMOOTH);
    glColor4d(0, 0, 0, 1);
    const double bar_h = std::max(2.0, cap / 3);
    glBegin(GL_QUADS);
    glVertex2d(x0, y0);
    glVertex2d(x0 + len_px, y0);
    glVertex2d(x0 + len_px, y0 - bar_h);
    glVertex2d(x0, y0 - bar_h);
    glEnd();
    smooth_lines(std::max(1.0, cap / 8));
    text(label, {x0, y0 - bar_h - cap * 0.5}, cap);
  }
  return finish();
}

Image GlRenderer::arena(const ArenaScene& s, const ArenaImageOptions& o) {
  const int ss = std::max(1, o.supersample);
  const int W = o.width_px * ss, H = o.height_px * ss;
  begin(W, H);
  glViewport(0, 0, W, H);
  glClearColor(0.93f, 0.95f, 0.98f, 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glDisable(GL_LINE_SMOOTH);

  const ArenaSpec& a = s.arena;
  const double cx = (a.x_min_m + a.x_max_m) / 2, cy = (a.y_min_m + a.y_max_m) / 2;
  const double span =
      std::max(a.x_max_m - a.x_min_m, a.y_max_m - a.y_min_m) + 2 * a.wall_thickness_m;
  // from the front (low y), 50 degrees above the floor, far enough to see the whole arena
  const double fov = 40.0, elevation = 50.0 * kPi / 180.0;
  const double dist = 0.58 * span / std::tan(fov * kPi / 360.0);
  const double eye[3] = {cx, cy - dist * std::cos(elevation), dist * std::sin(elevation)};
  const double at[3] = {cx, cy, 0}, up[3] = {0, 0, 1};
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  perspective(fov, static_cast<double>(W) / H, 0.05 * dist, 4 * dist);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  look_at(eye, at, up);

  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glEnable(GL_NORMALIZE);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  const float ambient[4] = {0.35f, 0.35f, 0.38f, 1}, diffuse[4] = {0.75f, 0.75f, 0.72f, 1};
  const float light_dir[4] = {-0.4f, -0.7f, 1.0f, 0};  // directional, from the front left
  glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glLightfv(GL_LIGHT0, GL_POSITION, light_dir);
  glShadeModel(GL_SMOOTH);

  // floor
  glColor3d(0.85, 0.84, 0.80);
  glBegin(GL_QUADS);
  glNormal3d(0, 0, 1);
  const double m = a.wall_thickness_m;
  glVertex3d(a.x_min_m - m, a.y_min_m - m, 0);
  glVertex3d(a.x_max_m + m, a.y_min_m - m, 0);
  glVertex3d(a.x_max_m + m, a.y_max_m + m, 0);
  glVertex3d(a.x_min_m - m, a.y_max_m + m, 0);
  glEnd();
  const std::vector<Box2> boxes = static_boxes(a);
  for (size_t k = 0; k < boxes.size(); ++k) {
    if (k < static_cast<size_t>(kNumWalls))
      glColor3d(0.55, 0.58, 0.62);  // walls
    else
      glColor3d(0.80, 0.45, 0.25);  // obstacles
    box_3d(boxes[k], 0, k < static_cast<size_t>(kNumWalls) ? 0.08 : 0.07);
  }
  // e-pucks: a body cylinder in the robot's colour and a white mark pointing forward
  for (size_t r = 0; r < s.robots.size(); ++r) {
    const Pose2& q = s.robots[r];
    colour(robot_colour(static_cast<int>(r)));
    cylinder_3d(q.position(), s.robot_radius_m, 0.002, s.robot_height_m);
    glColor3d(0.97, 0.97, 0.97);
    const double c = std::cos(q.yaw_rad), sn = std::sin(q.yaw_rad);
    const Vec2 tip = q.position() + Vec2{c, sn} * (0.95 * s.robot_radius_m);
    const Vec2 side = Vec2{-sn, c} * (0.35 * s.robot_radius_m);
    const Vec2 back = q.position() + Vec2{c, sn} * (0.1 * s.robot_radius_m);
    const double z = s.robot_height_m + 0.001;
    glBegin(GL_TRIANGLES);
    glNormal3d(0, 0, 1);
    glVertex3d(tip.x, tip.y, z);
    glVertex3d(back.x + side.x, back.y + side.y, z);
    glVertex3d(back.x - side.x, back.y - side.y, z);
    glEnd();
  }
  glDisable(GL_LIGHTING);
  glDisable(GL_DEPTH_TEST);
  return downsample(finish(), ss);
}

Image GlRenderer::fitness_plot(const std::vector<PlotSeries>& series, const PlotOptions& o) {
  Chart c;
  c.x_label = "generation";
  c.y_label = "fitness";
  c.integer_x = true;
  for (const PlotSeries& s : series) {
    ChartSeries line;
    line.name = s.name;
    line.colour = s.colour;
    line.y = s.y;
    line.x = s.x;
    if (line.x.empty())
      for (size_t g = 0; g < s.y.size(); ++g) line.x.push_back(static_cast<double>(g));
    c.series.push_back(std::move(line));
  }
  return chart(c, o);
}

namespace {
// The span of a chart's axis over the finite values `each` gives (fixed when lo < hi).
template <class Each>
void span(double fixed_lo, double fixed_hi, Each each, double& lo, double& hi) {
  if (fixed_lo < fixed_hi) {
    lo = fixed_lo;
    hi = fixed_hi;
    return;
  }
  bool any = false;
  each([&](double v) {
    if (!std::isfinite(v)) return;
    lo = any ? std::min(lo, v) : v;
    hi = any ? std::max(hi, v) : v;
    any = true;
  });
  if (!any) lo = 0, hi = 1;
  if (hi - lo < 1e-12) hi = lo + (lo == 0 ? 1 : std::abs(lo) * 0.1);
}
}  // namespace

Image GlRenderer::chart(const Chart& c, const PlotOptions& o) {
  const int W = o.width_px, H = o.height_px;
  begin(W, H);
  start_2d(W, H);
  const double cap = std::max(7.0, H / 45.0);
  const double left = cap * 9, right = cap * 2, top = cap * 3, bottom = cap * 5;
  const double pw = W - left - right, ph = H - top - bottom;
  double xlo = 0, xhi = 1, lo = 0, hi = 1;
  span(
      c.x_lo, c.x_hi,
      [&](auto f) {
        for (const auto& s : c.series)
          for (double v : s.x) f(v);
      },
      xlo, xhi);
  span(
      c.y_lo, c.y_hi,
      [&](auto f) {
        for (const auto& s : c.series) {
          for (double v : s.y) f(v);
          for (double v : s.lo) f(v);
          for (double v : s.hi) f(v);
        }
      },
      lo, hi);
  const double step = scale_bar_length((hi - lo) / 3.0);
  if (!(c.y_lo < c.y_hi)) {
    lo = std::floor(lo / step) * step;
    hi = std::ceil(hi / step) * step;
  }
  auto px = [&](double x, double y) {
    return Vec2{left + (x - xlo) / (xhi - xlo) * pw, top + (hi - y) / (hi - lo) * ph};
  };
  // grid and axes
  glLineWidth(1);
  glColor3d(0.9, 0.9, 0.9);
  glBegin(GL_LINES);
  for (double y = lo; y <= hi + step / 2; y += step) {
    glVertex2d(left, px(xlo, y).y);
    glVertex2d(left + pw, px(xlo, y).y);
  }
  glEnd();
  smooth_lines(std::max(1.0, cap / 7));
  glColor3d(0.2, 0.2, 0.2);
  glBegin(GL_LINE_STRIP);
  glVertex2d(left, top);
  glVertex2d(left, top + ph);
  glVertex2d(left + pw, top + ph);
  glEnd();
  for (double y = lo; y <= hi + step / 2; y += step) {
    const std::string t = format_tick(std::abs(y) < step * 1e-9 ? 0 : y);
    text(t, {left - cap - text_width(t, cap), px(xlo, y).y + cap / 2}, cap);
  }
  double xstep = scale_bar_length((xhi - xlo) / 4.0);
  if (c.integer_x) xstep = std::max(1.0, xstep);
  for (double x = std::ceil(xlo / xstep - 1e-9) * xstep; x <= xhi + xstep * 1e-9; x += xstep) {
    const std::string t = format_tick(std::abs(x) < xstep * 1e-9 ? 0 : x);
    text(t, {px(x, lo).x - text_width(t, cap) / 2, top + ph + cap * 2}, cap);
  }
  text(c.x_label, {left + pw / 2 - text_width(c.x_label, cap) / 2, H - cap}, cap);
  text(c.y_label, {cap, top - cap}, cap);
  // bands first (translucent), then lines, dots and markers; the legend at the top right
  for (const ChartSeries& s : c.series) {
    if (s.style != ChartSeries::Style::kLine || s.lo.size() != s.x.size() ||
        s.hi.size() != s.x.size())
      continue;
    colour(s.colour, 0.18);
    glBegin(GL_TRIANGLE_STRIP);
    for (size_t k = 0; k < s.x.size(); ++k) {
      if (!std::isfinite(s.lo[k]) || !std::isfinite(s.hi[k])) continue;
      const Vec2 a = px(s.x[k], s.lo[k]), b = px(s.x[k], s.hi[k]);
      glVertex2d(a.x, a.y);
      glVertex2d(b.x, b.y);
    }
    glEnd();
  }
  double lx = left + pw;
  for (size_t k = c.series.size(); k-- > 0;) {
    const ChartSeries& s = c.series[k];
    colour(s.colour);
    if (s.style == ChartSeries::Style::kLine) {
      smooth_lines(std::max(1.5, H / 200.0));
      glBegin(GL_LINE_STRIP);
      for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
          const Vec2 p = px(s.x[i], s.y[i]);
          glVertex2d(p.x, p.y);
        }
      glEnd();
    } else {
      const double r = s.style == ChartSeries::Style::kDots ? cap * 0.3 : cap * 0.8;
      for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        const Vec2 p = px(s.x[i], s.y[i]);
        if (s.style == ChartSeries::Style::kDots) {
          colour(s.colour, 0.7);
          disc(p, r, 12);
        } else {
          // a filled square, outlined
          for (const GLenum mode : {GL_QUADS, GL_LINE_LOOP}) {
            if (mode == GL_QUADS) {
              colour(s.colour);
            } else {
              smooth_lines(std::max(1.0, cap / 7));
              glColor3d(0.1, 0.1, 0.1);
            }
            glBegin(mode);
            glVertex2d(p.x - r, p.y - r);
            glVertex2d(p.x + r, p.y - r);
            glVertex2d(p.x + r, p.y + r);
            glVertex2d(p.x - r, p.y + r);
            glEnd();
          }
        }
      }
    }
    if (s.name.empty()) continue;
    lx -= text_width(s.name, cap) + cap * 4;
    colour(s.colour);
    if (s.style == ChartSeries::Style::kLine) {
      smooth_lines(std::max(1.5, H / 200.0));
      glBegin(GL_LINES);
      glVertex2d(lx, top - cap * 1.5);
      glVertex2d(lx + cap * 2, top - cap * 1.5);
      glEnd();
    } else {
      disc({lx + cap, top - cap * 1.5}, cap * 0.5, 12);
    }
    smooth_lines(std::max(1.0, cap / 7));
    glColor3d(0.2, 0.2, 0.2);
    text(s.name, {lx + cap * 2.5, top - cap}, cap);
  }
  return finish();
}

namespace {
// viridis at nine stops (matplotlib's), linearly between them
std::array<uint8_t, 3> viridis(double t) {
  static const uint8_t stops[9][3] = {{68, 1, 84},    {71, 44, 122},  {59, 81, 139},
                                      {44, 113, 142}, {33, 144, 141}, {39, 173, 129},
                                      {92, 200, 99},  {170, 220, 50}, {253, 231, 37}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 8.0;
  const int k = std::min(7, static_cast<int>(t));
  const double f = t - k;
  std::array<uint8_t, 3> c{};
  for (int i = 0; i < 3; ++i)
    c[i] = static_cast<uint8_t>(std::lround(stops[k][i] + f * (stops[k + 1][i] - stops[k][i])));
  return c;
}
}  // namespace

Image GlRenderer::heatmap(const Heatmap& h, const PlotOptions& o) {
  const int W = o.width_px, H = o.height_px;
  begin(W, H);
  start_2d(W, H);
  const double cap = std::max(7.0, H / 45.0);
  const double left = cap * 9, right = cap * 14, top = cap * 3, bottom = cap * 5;
  const double pw = W - left - right, ph = H - top - bottom;
  double vlo = h.v_lo, vhi = h.v_hi;
  if (!(vlo < vhi)) {
    vlo = std::numeric_limits<double>::infinity();
    vhi = -vlo;
    for (double v : h.values)
      if (std::isfinite(v)) {
        vlo = std::min(vlo, v);
        vhi = std::max(vhi, v);
      }
    if (!(vlo < vhi)) {  // none, or all equal
      vlo = std::isfinite(vlo) ? vlo - 0.5 : 0.0;
      vhi = vlo + 1.0;
    }
  }
  const int cols = std::max(1, h.columns), rows = std::max(1, h.rows);
  auto cell_box = [&](int x, int y) {  // top-left and bottom-right, y up
    return std::array<double, 4>{left + pw * x / cols, top + ph * (rows - y - 1) / rows,
                                 left + pw * (x + 1) / cols, top + ph * (rows - y) / rows};
  };
  glBegin(GL_QUADS);
  for (int x = 0; x < cols; ++x)
    for (int y = 0; y < rows; ++y) {
      const size_t k = static_cast<size_t>(x) * rows + y;
      if (k >= h.values.size() || !std::isfinite(h.values[k])) continue;
      colour(viridis((h.values[k] - vlo) / (vhi - vlo)));
      const auto b = cell_box(x, y);
      glVertex2d(b[0], b[1]);
      glVertex2d(b[2], b[1]);
      glVertex2d(b[2], b[3]);
      glVertex2d(b[0], b[3]);
    }
  glEnd();
  // the marked cells outlined, then the frame, ticks and labels
  smooth_lines(std::max(1.5, cap / 4));
  glColor3d(0.85, 0.1, 0.1);
  for (int k : h.marked) {
    if (k < 0 || k >= cols * rows) continue;
    const auto b = cell_box(k / rows, k % rows);
    glBegin(GL_LINE_LOOP);
    glVertex2d(b[0] + 1, b[1] + 1);
    glVertex2d(b[2] - 1, b[1] + 1);
    glVertex2d(b[2] - 1, b[3] - 1);
    glVertex2d(b[0] + 1, b[3] - 1);
    glEnd();
  }
  smooth_lines(std::max(1.0, cap / 7));
  glColor3d(0.2, 0.2, 0.2);
  glBegin(GL_LINE_LOOP);
  glVertex2d(left, top);
  glVertex2d(left + pw, top);
  glVertex2d(left + pw, top + ph);
  glVertex2d(left, top + ph);
  glEnd();
  auto ticks = [&](double lo, double hi, auto at) {
    const double step = scale_bar_length((hi - lo) / 4.0);
    for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step)
      at(v, format_tick(std::abs(v) < step * 1e-9 ? 0 : v));
  };
  ticks(h.x_lo, h.x_hi, [&](double v, const std::string& t) {
    const double x = left + (v - h.x_lo) / (h.x_hi - h.x_lo) * pw;
    text(t, {x - text_width(t, cap) / 2, top + ph + cap * 2}, cap);
  });
  ticks(h.y_lo, h.y_hi, [&](double v, const std::string& t) {
    const double y = top + (h.y_hi - v) / (h.y_hi - h.y_lo) * ph;
    text(t, {left - cap - text_width(t, cap), y + cap / 2}, cap);
  });
  text(h.x_label, {left + pw / 2 - text_width(h.x_label, cap) / 2, H - cap}, cap);
  text(h.y_label, {cap, top - cap}, cap);
  // the colour scale: a bar at the right with its ticks and the value's name
  const double bx = left + pw + cap * 2, bw = cap * 1.5;
  glBegin(GL_QUADS);
  for (int k = 0; k < 64; ++k) {
    const double y0 = top + ph * (1.0 - k / 64.0), y1 = top + ph * (1.0 - (k + 1) / 64.0);
    colour(viridis((k + 0.5) / 64.0));
    glVertex2d(bx, y0);
    glVertex2d(bx + bw, y0);
    glVertex2d(bx + bw, y1);
    glVertex2d(bx, y1);
  }
  glEnd();
  glColor3d(0.2, 0.2, 0.2);
  ticks(vlo, vhi, [&](double v, const std::string& t) {
    const double y = top + (vhi - v) / (vhi - vlo) * ph;
    text(t, {bx + bw + cap * 0.6, y + cap / 2}, cap);
  });
  text(h.value_label, {bx, top - cap}, cap);
  return finish();
}

}  // namespace swarm::render
