// Tests for server/store/replay_run_codec.cc: a replay run's map and trajectory survive
// encoding exactly, malformed bytes are refused; and config/map_json's streamed writer gives
// the document map_to_json gives.
#include "store/replay_run_codec.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "config/map_json.h"

namespace swarm::store {
namespace {

OccupancyGrid small_grid() {
  OccupancyGrid g;
  g.width = 7;
  g.height = 5;
  g.resolution_m = 0.02;
  g.origin_x_m = -0.07;
  g.origin_y_m = 0.05;
  g.log_odds.assign(35, 0);
  g.visited.assign(35, 0);
  for (int i = 1; i < 35; ++i) g.log_odds[i] = static_cast<int16_t>((i - 17) * 400);
  return g;
}

TEST(ReplayRunCodec, AMapRoundTripsExactly) {
  const RosMap m = ros_map_of(small_grid());
  ASSERT_EQ(m.cells.size(), 35u);
  EXPECT_EQ(m.cells[0], -1);  // unknown
  EXPECT_EQ(m.cells[34], 100);
  const auto back = decode_ros_map(encode_ros_map(m));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->width, 7);
  EXPECT_EQ(back->height, 5);
  EXPECT_EQ(back->resolution_m, 0.02);
  EXPECT_EQ(back->origin_x_m, -0.07);
  EXPECT_EQ(back->origin_y_m, 0.05);
  EXPECT_EQ(back->cells, m.cells);
}

TEST(ReplayRunCodec, MalformedBytesAreRefused) {
  RosMap m = ros_map_of(small_grid());
  std::string bytes = encode_ros_map(m);
  EXPECT_FALSE(decode_ros_map(""));
  EXPECT_FALSE(decode_ros_map(bytes.substr(0, bytes.size() - 3)));  // cut short
  std::string other = bytes;
  other[0] = 'X';
  EXPECT_FALSE(decode_ros_map(other));
  EXPECT_FALSE(decode_ros_map(deflate_text("RMAP")));  // the other kind
  m.cells[3] = 101;                                    // not a ROS value
  EXPECT_FALSE(decode_ros_map(encode_ros_map(m)));
  m.cells.pop_back();  // sizes disagree
  EXPECT_FALSE(decode_ros_map(encode_ros_map(m)));
  EXPECT_EQ(*inflate_text(deflate_text("{\"poses\": []}")), "{\"poses\": []}");
  EXPECT_FALSE(inflate_text(bytes));
}

TEST(ReplayRunCodec, TextInflatesInPieces) {
  std::string text;
  for (int i = 0; i < 100000; ++i) text += "[" + std::to_string(i * 0.001) + "],";
  const std::string bytes = deflate_text(text);
  std::string back;
  size_t largest = 0;
  ASSERT_TRUE(inflate_text_to(bytes, [&](std::string_view p) {
    back += p;
    largest = std::max(largest, p.size());
    return true;
  }));
  EXPECT_EQ(back, text);
  EXPECT_LE(largest, 64u * 1024);
  EXPECT_GT(text.size(), 64u * 1024);
  EXPECT_FALSE(inflate_text_to(bytes.substr(0, bytes.size() / 2),
                               [](std::string_view) { return true; }));  // cut short
  EXPECT_FALSE(inflate_text_to(bytes, [](std::string_view) { return false; }));
}

TEST(MapJson, TheStreamedDocumentIsTheDocument) {
  const OccupancyGrid g = small_grid();
  const std::vector<int8_t> cells = ros_map(g);
  std::vector<std::string> pieces;
  ASSERT_TRUE(config::write_map_json(g.width, g.height, g.resolution_m, g.origin_x_m, g.origin_y_m,
                                     cells.data(), {{"job", "job-000001"}},
                                     [&](std::string_view p) {
                                       pieces.emplace_back(p);
                                       return true;
                                     }));
  std::string text;
  for (const auto& p : pieces) text += p;
  nlohmann::json expected = config::map_to_json(g);
  expected["job"] = "job-000001";
  EXPECT_EQ(nlohmann::json::parse(text), expected);
  // a writer that stops is obeyed
  int calls = 0;
  EXPECT_FALSE(config::write_map_json(g.width, g.height, g.resolution_m, g.origin_x_m, g.origin_y_m,
                                      cells.data(), {}, [&](std::string_view) {
                                        ++calls;
                                        return false;
                                      }));
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace swarm::store
