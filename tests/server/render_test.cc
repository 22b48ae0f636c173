// Tests for server/render: the pure raster pixel by pixel, PNG encoding, and the OSMesa renderer
// on known scenes (colours at known positions).
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <set>

#include "config/arena_json.h"
#include "render/benchmark_charts.h"
#include "render/gl_renderer.h"
#include "render/image.h"
#include "render/map_raster.h"
#include "render/map_scene.h"
#include "render/render_service.h"

namespace swarm::render {
namespace {

Image decode_png(const std::string& bytes) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  Image out;
  if (!png_image_begin_read_from_memory(&img, bytes.data(), bytes.size())) return out;
  img.format = PNG_FORMAT_RGBA;
  out.width = static_cast<int>(img.width);
  out.height = static_cast<int>(img.height);
  out.rgba.resize(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, out.rgba.data(), 0, nullptr)) out = Image{};
  return out;
}

std::array<int, 3> rgb(const Image& img, int x, int y) {
  const uint8_t* p = img.pixel(x, y);
  return {p[0], p[1], p[2]};
}

bool near(const std::array<int, 3>& a, const std::array<int, 3>& b, int tol) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(a[k] - b[k]) > tol) return false;
  return true;
}

TEST(MapRaster, GreysFollowOccupancy) {
  EXPECT_EQ(occupancy_grey(-1), kUnknownGrey);
  EXPECT_EQ(occupancy_grey(0), 255);
  EXPECT_EQ(occupancy_grey(100), 0);
  EXPECT_EQ(occupancy_grey(50), 127);
  EXPECT_GT(occupancy_grey(10), occupancy_grey(90));  // probabilities as shades
}

TEST(MapRaster, OneTexelPerCellWithTheHighestRowOnTop) {
  // 3 x 2 cells, row-major from (0, 0): row j = 0 is the lowest y
  const std::vector<int8_t> cells = {-1, 0, 100, 50, 0, -1};
  const Image img = grid_to_rgba(3, 2, cells);
  ASSERT_EQ(img.width, 3);
  ASSERT_EQ(img.height, 2);
  // image row 0 = grid row 1
  EXPECT_EQ(rgb(img, 0, 0), (std::array<int, 3>{127, 127, 127}));
  EXPECT_EQ(rgb(img, 1, 0), (std::array<int, 3>{255, 255, 255}));
  EXPECT_EQ(rgb(img, 2, 0), (std::array<int, 3>{kUnknownGrey, kUnknownGrey, kUnknownGrey}));
  EXPECT_EQ(rgb(img, 0, 1), (std::array<int, 3>{kUnknownGrey, kUnknownGrey, kUnknownGrey}));
  EXPECT_EQ(rgb(img, 1, 1), (std::array<int, 3>{255, 255, 255}));
  EXPECT_EQ(rgb(img, 2, 1), (std::array<int, 3>{0, 0, 0}));
  for (size_t k = 3; k < img.rgba.size(); k += 4) EXPECT_EQ(img.rgba[k], 255);  // opaque
}

TEST(MapRaster, ViewportKeepsTheAspectRatio) {
  const Viewport v = fit_viewport(-0.62, -0.02, 0.62, 2.02, 512);
  EXPECT_EQ(v.height_px, 512);
  EXPECT_EQ(v.width_px, static_cast<int>(std::lround(1.24 / 2.04 * 512)));
  const Vec2 top_left = v.to_px({-0.62, 2.02});
  EXPECT_NEAR(top_left.x, 0, 1e-9);
  EXPECT_NEAR(top_left.y, 0, 1e-9);
  const Vec2 bottom_right = v.to_px({0.62, -0.02});
  EXPECT_NEAR(bottom_right.x, v.width_px, 0.5);
  EXPECT_NEAR(bottom_right.y, 512, 1e-9);
  EXPECT_DOUBLE_EQ(scale_bar_length(0.3), 0.2);
  EXPECT_DOUBLE_EQ(scale_bar_length(0.07), 0.05);
  EXPECT_DOUBLE_EQ(scale_bar_length(1.0), 1.0);
  EXPECT_DOUBLE_EQ(scale_bar_length(3.1), 2.0);
  EXPECT_DOUBLE_EQ(scale_bar_length(0), 0.0);
}

TEST(Png, EncodesEveryPixel) {
  Image img;
  img.width = 5;
  img.height = 3;
  img.rgba.resize(5 * 3 * 4);
  for (size_t k = 0; k < img.rgba.size(); ++k)
    img.rgba[k] = (k % 4 == 3) ? 255 : static_cast<uint8_t>(k * 37 % 256);
  const Image back = decode_png(encode_png(img));
  ASSERT_EQ(back.width, 5);
  ASSERT_EQ(back.height, 3);
  EXPECT_EQ(back.rgba, img.rgba);
  EXPECT_NE(etag_of("a"), etag_of("b"));
  EXPECT_EQ(etag_of("same"), etag_of("same"));
}

TEST(MapScene, FromAMapDocumentChecksItsSize) {
  auto ok = map_scene_from_json({{"width", 2},
                                 {"height", 1},
                                 {"resolution_m", 0.5},
                                 {"origin_m", {1, 2}},
                                 {"cells", {-1, 100}}});
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(ok.value.cells, (std::vector<int8_t>{-1, 100}));
  EXPECT_EQ(ok.value.origin_m.y, 2);
  EXPECT_FALSE(map_scene_from_json({{"width", 2},
                                    {"height", 2},
                                    {"resolution_m", 0.5},
                                    {"origin_m", {1, 2}},
                                    {"cells", {0}}})
                   .ok());
  EXPECT_FALSE(map_scene_from_json({{"width", 1},
                                    {"height", 1},
                                    {"resolution_m", 0.5},
                                    {"origin_m", {1, 2}},
                                    {"cells", {101}}})
                   .ok());
}

class GlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    gl_ = GlRenderer::create(error);
    ASSERT_TRUE(gl_) << error;  // OSMesa is a dependency: its absence is a failure, not a skip
  }
  std::unique_ptr<GlRenderer> gl_;
};

// A 1 x 1 m map at 1 cm, free except an occupied block over [0.4, 0.6) x [0.4, 0.6) and an
// unknown strip over y >= 0.9.
MapScene known_map() {
  MapScene s;
  s.width = s.height = 100;
  s.resolution_m = 0.01;
  s.origin_m = {0, 0};
  s.cells.assign(100 * 100, 0);
  for (int j = 0; j < 100; ++j)
    for (int i = 0; i < 100; ++i) {
      if (i >= 40 && i < 60 && j >= 40 && j < 60) s.cells[j * 100 + i] = 100;
      if (j >= 90) s.cells[j * 100 + i] = -1;
    }
  return s;
}

TEST_F(GlTest, MapCellsLandWhereTheirWorldPositionSays) {
  MapImageOptions o;
  o.long_side_px = 200;  // 2 px per cell
  o.scale_bar = false;
  const Image img = gl_->map(known_map(), o);
  ASSERT_EQ(img.width, 200);
  ASSERT_EQ(img.height, 200);
  EXPECT_EQ(rgb(img, 100, 100), (std::array<int, 3>{0, 0, 0}));       // (0.5, 0.5): occupied
  EXPECT_EQ(rgb(img, 40, 160), (std::array<int, 3>{255, 255, 255}));  // (0.2, 0.2): free
  EXPECT_EQ(rgb(img, 100, 10),                                        // (0.5, 0.95): unknown
            (std::array<int, 3>{kUnknownGrey, kUnknownGrey, kUnknownGrey}));
  // the block's edges to one pixel: x in [80, 120), y (down) in [80, 120)
  EXPECT_EQ(rgb(img, 80, 100)[0], 0);
  EXPECT_EQ(rgb(img, 79, 100)[0], 255);
  EXPECT_EQ(rgb(img, 119, 100)[0], 0);
  EXPECT_EQ(rgb(img, 120, 100)[0], 255);
}

TEST_F(GlTest, OverlayTrajectoriesAndPosesAreDrawnInTheirColours) {
  MapScene s = known_map();
  s.has_arena = true;
  s.arena.x_min_m = 0.02, s.arena.x_max_m = 0.98;
  s.arena.y_min_m = 0.02, s.arena.y_max_m = 0.98;
  s.arena.wall_thickness_m = 0.02;
  s.arena.obstacles.push_back({"o", {0.5, 0.25}, {0.2, 0.1}, 0.0});  // x 0.4..0.6, y 0.2..0.3
  s.robot_radius_m = 0.04;
  set_paths(s, {{{0.1, 0.7, 0}, {0.3, 0.7, 0}, {0.8, 0.7, 0}}});
  MapImageOptions o;
  o.long_side_px = 400;  // 4 px per cm
  o.scale_bar = false;
  const Image img = gl_->map(s, o);
  // the obstacle's top edge (y = 0.3: between rows 279 and 280) in the overlay's red
  auto found = [&](const Image& im, int x, int y0, int y1, std::array<int, 3> want, int tol) {
    for (int y = y0; y <= y1; ++y)
      if (near(rgb(im, x, y), want, tol)) return true;
    return false;
  };
  EXPECT_TRUE(found(img, 200, 276, 284, {217, 38, 26}, 70));
  // inside the obstacle the map shows (free floor: the map does not know it): white
  EXPECT_EQ(rgb(img, 200, 300), (std::array<int, 3>{255, 255, 255}));
  // the path at y = 0.7 (rows 119/120), x = 0.2 (column 80): robot 0's colour
  EXPECT_TRUE(found(img, 80, 116, 124, {31, 119, 180}, 60));
  // the final pose at (0.8, 0.7): a disc of radius 16 px, filled with robot 0's colour
  EXPECT_TRUE(near(rgb(img, 320, 120 + 8), {31, 119, 180}, 10));
  // without the overlay the edge is floor again
  o.overlay = false;
  EXPECT_FALSE(found(gl_->map(s, o), 200, 276, 284, {217, 38, 26}, 70));
}

TEST_F(GlTest, ScaleBarIsDrawnInABandBelowTheMap) {
  MapImageOptions o;
  o.long_side_px = 400;
  MapScene s = known_map();
  const Image with = gl_->map(s, o);
  // the map keeps its 400 x 400 px; the bar has a band of its own below it
  ASSERT_EQ(with.width, 400);
  ASSERT_GT(with.height, 400 + 20);
  // 0.2 m bar (1 m map: at most a quarter) = 80 px, from x = 12, in the band
  int dark = 0;
  for (int x = 0; x < 120; ++x)
    for (int y = 400; y < with.height; ++y) dark += rgb(with, x, y)[0] < 60;
  EXPECT_GT(dark, 80 * 2);
  // and the map's bottom-left corner (free floor) is the map's, not a box over it
  for (int x = 0; x < 120; ++x)
    for (int y = 360; y < 400; ++y)
      ASSERT_EQ(rgb(with, x, y), (std::array<int, 3>{255, 255, 255})) << x << " " << y;
  o.scale_bar = false;
  EXPECT_EQ(gl_->map(s, o).height, 400);
}

TEST_F(GlTest, ArenaViewIsLitAndShowsTheCentralObstacle) {
  ArenaScene scene;
  scene.arena = config::load_arena("env_c_central").value;
  ArenaImageOptions o;
  o.width_px = 320;
  o.height_px = 240;
  const Image img = gl_->arena(scene, o);
  ASSERT_EQ(img.width, 320);
  ASSERT_EQ(img.height, 240);
  // the camera looks at the arena's centre, where the obstacle stands: orange
  const auto c = rgb(img, 160, 120);
  EXPECT_GT(c[0], 150);
  EXPECT_GT(c[0], c[1] + 40);
  EXPECT_GT(c[1], c[2]);
  // the corners are background
  EXPECT_TRUE(near(rgb(img, 0, 0), {237, 242, 250}, 3));
  // anti-aliased: supersampling gives the edges intermediate shades the plain render lacks
  auto shades = [&](const Image& im) {
    std::set<int> out;
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) out.insert(rgb(im, x, y)[0] * 65536 + rgb(im, x, y)[1]);
    return out.size();
  };
  ArenaImageOptions plain = o;
  plain.supersample = 1;
  EXPECT_GT(shades(img), shades(gl_->arena(scene, plain)) + 20);
}

TEST_F(GlTest, ArenaRobotsAppearInTheirColours) {
  ArenaScene scene;
  scene.arena = config::load_arena("empty").value;
  const double cx = (scene.arena.x_min_m + scene.arena.x_max_m) / 2;
  const double cy = (scene.arena.y_min_m + scene.arena.y_max_m) / 2;
  scene.robots = {{cx, cy, 0}};
  scene.robot_radius_m = 0.1;  // large, so that the view's centre falls on it
  ArenaImageOptions o;
  o.width_px = 200;
  o.height_px = 150;
  const auto c = rgb(gl_->arena(scene, o), 100, 72);
  // robot 0's blue, lit (brighter or darker, same hue): blue dominates
  EXPECT_GT(c[2], c[0] + 40) << c[0] << "," << c[1] << "," << c[2];
}

TEST_F(GlTest, FitnessPlotDrawsEverySeries) {
  std::vector<PlotSeries> series = {{"best", {31, 119, 180}, {0.1, 0.2, 0.3, 0.4}, {}},
                                    {"mean", {44, 160, 44}, {0.05, 0.1, 0.15, 0.2}, {}},
                                    {"worst", {214, 39, 40}, {0, 0.01, 0.02, 0.03}, {}}};
  const Image img = gl_->fitness_plot(series, {640, 360});
  ASSERT_EQ(img.width, 640);
  int counts[3] = {0, 0, 0};
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int k = 0; k < 3; ++k)
        counts[k] += near(rgb(img, x, y),
                          {series[k].colour[0], series[k].colour[1], series[k].colour[2]}, 30);
  for (int k = 0; k < 3; ++k) EXPECT_GT(counts[k], 200) << series[k].name;
  // a sparse series (the validated generations): drawn at its generations, in the right half
  // only when they all lie there
  series.push_back({"validation", {148, 103, 189}, {0.25, 0.35}, {2, 3}});
  const Image with = gl_->fitness_plot(series, {640, 360});
  int left = 0, right = 0;
  for (int y = 0; y < with.height; ++y)
    for (int x = 0; x < with.width; ++x)
      if (near(rgb(with, x, y), {148, 103, 189}, 30)) ++(x < with.width / 2 ? left : right);
  EXPECT_GT(right, 100);
  EXPECT_LT(left, right / 4) << "left " << left << ", right " << right;
}

TEST(RenderService, CachesByKeyAndReportsErrors) {
  int draws = 0;
  auto draw = [&](GlRenderer& gl) {
    ++draws;
    return gl.fitness_plot({{"best", {0, 0, 255}, {1, 2}, {}}}, {100, 80});
  };
  size_t one = 0;  // the bytes of one such image
  {
    RenderService probe;
    ASSERT_TRUE(probe.available()) << probe.error();
    one = probe.render("k", draw)->bytes.size();
    draws = 0;
  }
  RenderService service(2 * one + one / 2);  // room for two
  ASSERT_TRUE(service.available()) << service.error();
  auto a = service.render("k1", draw);
  auto b = service.render("k1", draw);
  EXPECT_EQ(draws, 1);
  EXPECT_EQ(a, b);
  EXPECT_EQ(decode_png(a->bytes).width, 100);
  service.render("k2", draw);
  service.render("k3", draw);  // evicts k1 (the least recently used: two fit)
  EXPECT_FALSE(service.cached("k1"));
  EXPECT_TRUE(service.cached("k2"));
  EXPECT_TRUE(service.cached("k3"));
  EXPECT_THROW(service.render("bad", [](GlRenderer&) -> Image { throw std::runtime_error("x"); }),
               std::runtime_error);
  EXPECT_TRUE(service.render("k4", draw));  // still working after a failed draw
}

// The benchmark's two plots from its results: coverage over time is each contender's mean over
// its runs with a band of one standard deviation (a run cut short holds its last value), on
// seconds; coverage against connected fraction is a dot per run and a square per mean.
TEST(BenchmarkCharts, CoverageOverTimeIsTheRunsMeanAndBand) {
  BenchmarkResults r;
  r.contenders = {"genome", "random"};
  r.curve_interval_s = 1.0;
  r.coverage_curves = {{{0.1f, 0.3f, 0.5f}, {0.3f, 0.5f, 0.7f}}, {{0.2f, 0.2f}, {0.2f, 0.4f}}};
  r.runs.resize(2);
  for (int c = 0; c < 2; ++c)
    for (int k = 0; k < 2; ++k) {
      TrialResult t;
      t.mapped = true;
      t.map.coverage = 0.5 + 0.1 * c + 0.2 * k;
      t.connected_fraction = 0.25 * (k + 1);
      r.runs[c].push_back(t);
    }
  const Chart time = coverage_over_time_chart(r);
  ASSERT_EQ(time.series.size(), 2u);
  const ChartSeries& g = time.series[0];
  EXPECT_EQ(g.name, "genome");
  EXPECT_EQ(g.x, (std::vector<double>{1, 2, 3}));
  ASSERT_EQ(g.y.size(), 3u);
  EXPECT_NEAR(g.y[1], 0.4, 1e-6);
  const double sd = std::sqrt(0.02);  // (0.3 and 0.5: deviations of 0.1, n - 1 = 1)
  EXPECT_NEAR(g.hi[1] - g.y[1], sd, 1e-6);
  EXPECT_NEAR(g.y[1] - g.lo[1], sd, 1e-6);
  // random's first run stopped after 2 samples: its third is its last
  ASSERT_EQ(time.series[1].y.size(), 2u);
  const Chart scatter = coverage_against_connected_chart(r);
  ASSERT_EQ(scatter.series.size(), 4u);  // dots of each, then the means on top
  EXPECT_EQ(scatter.series[0].style, ChartSeries::Style::kDots);
  EXPECT_EQ(scatter.series[0].x, (std::vector<double>{0.25, 0.5}));
  EXPECT_EQ(scatter.series[2].style, ChartSeries::Style::kMarker);
  EXPECT_NEAR(scatter.series[3].y[0], 0.7, 1e-12);
  EXPECT_NEAR(scatter.series[3].x[0], 0.375, 1e-12);
}

// A chart draws each series in its colour: a band, a line, dots and markers land where their
// values say (x 0..1 and y 0..1 fixed).
TEST_F(GlTest, AChartDrawsEachSeriesWhereItsValuesSay) {
  Chart c;
  c.x_label = "x";
  c.y_label = "y";
  c.x_lo = c.y_lo = 0;
  c.x_hi = c.y_hi = 1;
  ChartSeries line{"line",     {200, 0, 0}, ChartSeries::Style::kLine, {0, 1}, {0.5, 0.5},
                   {0.3, 0.3}, {0.7, 0.7}};
  ChartSeries marker{"mean", {0, 0, 200}, ChartSeries::Style::kMarker, {0.25}, {0.9}, {}, {}};
  c.series = {line, marker};
  PlotOptions o;
  o.width_px = 400;
  o.height_px = 300;
  const Image img = gl_->chart(c, o);
  ASSERT_EQ(img.width, 400);
  // the plot area: cap = max(7, 300 / 45) = 7; left 63, right 14, top 21, bottom 35
  const double left = 63, pw = 400 - 63 - 14, top = 21, ph = 300 - 21 - 35;
  auto at = [&](double x, double y) {
    return rgb(img, static_cast<int>(left + x * pw), static_cast<int>(top + (1 - y) * ph));
  };
  EXPECT_TRUE(near(at(0.6, 0.5), {200, 0, 0}, 60));  // the line
  const auto band = at(0.6, 0.62);                   // the band: a light red
  EXPECT_GT(band[0], 200);
  EXPECT_LT(band[1], 245);
  EXPECT_EQ(at(0.6, 0.85), (std::array<int, 3>{255, 255, 255}));  // above it, nothing
  EXPECT_TRUE(near(at(0.25, 0.9), {0, 0, 200}, 10));              // the marker's middle
}

}  // namespace
}  // namespace swarm::render
