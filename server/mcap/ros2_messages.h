// The ROS 2 message types a recording holds: each type's schema as rosbag2 stores it (encoding
// `ros2msg`: the type's .msg text, then each type it uses after a line of '=' and "MSG: name"),
// and the writers of their CDR bytes. The texts are those of ROS 2 Humble's common_interfaces,
// without comments.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mcap/cdr.h"

namespace swarm::mcap::ros2 {

// The schema record of a type by its full name ("nav_msgs/msg/OccupancyGrid"), with every type
// it uses; throws std::invalid_argument for a type not among ours.
std::string definition(const std::string& full_name);

// Pieces of messages, written in place (in the order the .msg files declare their fields)
void put_time(CdrWriter& w, uint64_t ns);                                 // builtin_interfaces/Time
void put_header(CdrWriter& w, uint64_t ns, const std::string& frame_id);  // std_msgs/Header
// geometry_msgs/Pose of a planar pose: (x, y, 0), yaw about z
void put_pose(CdrWriter& w, double x_m, double y_m, double yaw_rad);
// geometry_msgs/TransformStamped: `child` at (x, y, 0) with yaw, in `parent`
void put_transform(CdrWriter& w, uint64_t ns, const std::string& parent, const std::string& child,
                   double x_m, double y_m, double yaw_rad);

struct Pose2D {
  double x_m, y_m, yaw_rad;
};
struct TfEdge {
  std::string parent, child;
  Pose2D pose;
};
struct Grid {  // nav_msgs/OccupancyGrid's content (row-major, x fastest; -1 unknown, 0..100)
  double resolution_m, origin_x_m, origin_y_m;
  uint32_t width, height;
  const std::vector<int8_t>* cells;
};
struct Point3 {
  double x, y, z;
};
struct Rgba {
  float r, g, b, a;
};

std::string pose_array(uint64_t ns, const std::string& frame, const std::vector<Pose2D>& poses);
std::string tf_message(uint64_t ns, const std::vector<TfEdge>& edges);
std::string occupancy_grid(uint64_t ns, const std::string& frame, const Grid& grid);
// sensor_msgs/Range of an infrared sensor
std::string ir_range(uint64_t ns, const std::string& frame, float field_of_view_rad, float min_m,
                     float max_m, float range_m);
// visualization_msgs/MarkerArray of one LINE_LIST marker (points in pairs, a colour each)
std::string line_list(uint64_t ns, const std::string& frame, const std::string& marker_ns,
                      double width_m, const std::vector<Point3>& points,
                      const std::vector<Rgba>& colors);
std::string float64(double value);  // std_msgs/Float64

}  // namespace swarm::mcap::ros2
