#include "mcap/ros2_messages.h"

#include <cmath>
#include <functional>
#include <set>
#include <stdexcept>

namespace swarm::mcap::ros2 {

namespace {

struct Type {
  const char* name;  // as the .msg files of other packages name it: "pkg/Type"
  const char* text;
  std::vector<const char*> uses;  // the types its fields name
};

const std::vector<Type>& types() {
  static const std::vector<Type> kTypes = {
      {"builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n", {}},
      {"builtin_interfaces/Duration", "int32 sec\nuint32 nanosec\n", {}},
      {"std_msgs/Header",
       "builtin_interfaces/Time stamp\nstring frame_id\n",
       {"builtin_interfaces/Time"}},
      {"std_msgs/ColorRGBA", "float32 r\nfloat32 g\nfloat32 b\nfloat32 a\n", {}},
      {"std_msgs/Float64", "float64 data\n", {}},
      {"geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n", {}},
      {"geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n", {}},
      {"geometry_msgs/Quaternion", "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n", {}},
      {"geometry_msgs/Pose",
       "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n",
       {"geometry_msgs/Point", "geometry_msgs/Quaternion"}},
      {"geometry_msgs/PoseArray",
       "std_msgs/Header header\ngeometry_msgs/Pose[] poses\n",
       {"std_msgs/Header", "geometry_msgs/Pose"}},
      {"geometry_msgs/Transform",
       "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n",
       {"geometry_msgs/Vector3", "geometry_msgs/Quaternion"}},
      {"geometry_msgs/TransformStamped",
       "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n",
       {"std_msgs/Header", "geometry_msgs/Transform"}},
      {"tf2_msgs/TFMessage",
       "geometry_msgs/TransformStamped[] transforms\n",
       {"geometry_msgs/TransformStamped"}},
      {"nav_msgs/MapMetaData",
       "builtin_interfaces/Time map_load_time\nfloat32 resolution\nuint32 width\nuint32 height\n"
       "geometry_msgs/Pose origin\n",
       {"builtin_interfaces/Time", "geometry_msgs/Pose"}},
      {"nav_msgs/OccupancyGrid",
       "std_msgs/Header header\nnav_msgs/MapMetaData info\nint8[] data\n",
       {"std_msgs/Header", "nav_msgs/MapMetaData"}},
      {"sensor_msgs/Range",
       "uint8 ULTRASOUND=0\nuint8 INFRARED=1\nstd_msgs/Header header\nuint8 radiation_type\n"
       "float32 field_of_view\nfloat32 min_range\nfloat32 max_range\nfloat32 range\n",
       {"std_msgs/Header"}},
      {"sensor_msgs/CompressedImage",
       "std_msgs/Header header\nstring format\nuint8[] data\n",
       {"std_msgs/Header"}},
      {"visualization_msgs/UVCoordinate", "float32 u\nfloat32 v\n", {}},
      {"visualization_msgs/MeshFile", "string filename\nuint8[] data\n", {}},
      {"visualization_msgs/Marker",
       "int32 ARROW=0\nint32 CUBE=1\nint32 SPHERE=2\nint32 CYLINDER=3\nint32 LINE_STRIP=4\n"
       "int32 LINE_LIST=5\nint32 CUBE_LIST=6\nint32 SPHERE_LIST=7\nint32 POINTS=8\n"
       "int32 TEXT_VIEW_FACING=9\nint32 MESH_RESOURCE=10\nint32 TRIANGLE_LIST=11\nint32 ADD=0\n"
       "int32 MODIFY=0\nint32 DELETE=2\nint32 DELETEALL=3\n"
       "std_msgs/Header header\nstring ns\nint32 id\nint32 type\nint32 action\n"
       "geometry_msgs/Pose pose\ngeometry_msgs/Vector3 scale\nstd_msgs/ColorRGBA color\n"
       "builtin_interfaces/Duration lifetime\nbool frame_locked\ngeometry_msgs/Point[] points\n"
       "std_msgs/ColorRGBA[] colors\nstring texture_resource\n"
       "sensor_msgs/CompressedImage texture\nvisualization_msgs/UVCoordinate[] uv_coordinates\n"
       "string text\nstring mesh_resource\nvisualization_msgs/MeshFile mesh_file\n"
       "bool mesh_use_embedded_materials\n",
       {"std_msgs/Header", "geometry_msgs/Pose", "geometry_msgs/Vector3", "std_msgs/ColorRGBA",
        "builtin_interfaces/Duration", "geometry_msgs/Point", "sensor_msgs/CompressedImage",
        "visualization_msgs/UVCoordinate", "visualization_msgs/MeshFile"}},
      {"visualization_msgs/MarkerArray",
       "visualization_msgs/Marker[] markers\n",
       {"visualization_msgs/Marker"}},
  };
  return kTypes;
}

const Type& type_named(const std::string& name) {
  for (const Type& t : types())
    if (name == t.name) return t;
  throw std::invalid_argument("no ROS 2 type " + name + " among the recording's");
}

void put_quaternion_yaw(CdrWriter& w, double yaw_rad) {
  w.put(0.0).put(0.0).put(std::sin(yaw_rad / 2)).put(std::cos(yaw_rad / 2));
}

}  // namespace

std::string definition(const std::string& full_name) {
  // "pkg/msg/Type" -> "pkg/Type"
  const size_t slash = full_name.find("/msg/");
  if (slash == std::string::npos) throw std::invalid_argument("not a message type: " + full_name);
  const std::string name = full_name.substr(0, slash) + "/" + full_name.substr(slash + 5);
  std::string out = type_named(name).text;
  // every type it uses, each once, depth first in the order the fields name them
  std::set<std::string> done{name};
  std::function<void(const Type&)> add = [&](const Type& t) {
    for (const char* u : t.uses) {
      if (!done.insert(u).second) continue;
      const Type& d = type_named(u);
      out += std::string(80, '=') + "\nMSG: " + d.name + "\n" + d.text;
      add(d);
    }
  };
  add(type_named(name));
  return out;
}

void put_time(CdrWriter& w, uint64_t ns) {
  w.put(static_cast<int32_t>(ns / 1000000000u)).put(static_cast<uint32_t>(ns % 1000000000u));
}

void put_header(CdrWriter& w, uint64_t ns, const std::string& frame_id) {
  put_time(w, ns);
  w.str(frame_id);
}

void put_pose(CdrWriter& w, double x_m, double y_m, double yaw_rad) {
  w.put(x_m).put(y_m).put(0.0);
  put_quaternion_yaw(w, yaw_rad);
}

void put_transform(CdrWriter& w, uint64_t ns, const std::string& parent, const std::string& child,
                   double x_m, double y_m, double yaw_rad) {
  put_header(w, ns, parent);
  w.str(child);
  w.put(x_m).put(y_m).put(0.0);
  put_quaternion_yaw(w, yaw_rad);
}

std::string pose_array(uint64_t ns, const std::string& frame, const std::vector<Pose2D>& poses) {
  CdrWriter w;
  put_header(w, ns, frame);
  w.count(poses.size());
  for (const Pose2D& p : poses) put_pose(w, p.x_m, p.y_m, p.yaw_rad);
  return w.bytes();
}

std::string tf_message(uint64_t ns, const std::vector<TfEdge>& edges) {
  CdrWriter w;
  w.count(edges.size());
  for (const TfEdge& e : edges)
    put_transform(w, ns, e.parent, e.child, e.pose.x_m, e.pose.y_m, e.pose.yaw_rad);
  return w.bytes();
}

std::string occupancy_grid(uint64_t ns, const std::string& frame, const Grid& g) {
  CdrWriter w;
  put_header(w, ns, frame);
  put_time(w, 0);  // map_load_time: the map is made in the run, never loaded
  w.put(static_cast<float>(g.resolution_m)).put(g.width).put(g.height);
  put_pose(w, g.origin_x_m, g.origin_y_m, 0.0);
  w.byte_sequence(g.cells->data(), g.cells->size());
  return w.bytes();
}

std::string ir_range(uint64_t ns, const std::string& frame, float field_of_view_rad, float min_m,
                     float max_m, float range_m) {
  CdrWriter w;
  put_header(w, ns, frame);
  w.put(uint8_t{1});  // INFRARED
  w.put(field_of_view_rad).put(min_m).put(max_m).put(range_m);
  return w.bytes();
}

std::string line_list(uint64_t ns, const std::string& frame, const std::string& marker_ns,
                      double width_m, const std::vector<Point3>& points,
                      const std::vector<Rgba>& colors) {
  CdrWriter w;
  w.count(1);
  put_header(w, ns, frame);
  w.str(marker_ns).put(int32_t{0}).put(int32_t{5}).put(int32_t{0});  // id 0, LINE_LIST, ADD
  put_pose(w, 0, 0, 0);
  w.put(width_m).put(0.0).put(0.0);           // scale.x: the line width
  w.put(1.0f).put(1.0f).put(1.0f).put(1.0f);  // color (the vertices' colours rule)
  w.put(int32_t{0}).put(uint32_t{0});         // lifetime 0: until the next
  w.put(uint8_t{0});                          // frame_locked
  w.count(points.size());
  for (const Point3& p : points) w.put(p.x).put(p.y).put(p.z);
  w.count(colors.size());
  for (const Rgba& c : colors) w.put(c.r).put(c.g).put(c.b).put(c.a);
  w.str("");             // texture_resource
  put_header(w, 0, "");  // texture: an empty CompressedImage
  w.str("").count(0);
  w.count(0);          // uv_coordinates
  w.str("").str("");   // text, mesh_resource
  w.str("").count(0);  // mesh_file
  w.put(uint8_t{0});   // mesh_use_embedded_materials
  return w.bytes();
}

std::string float64(double value) {
  CdrWriter w;
  w.put(value);
  return w.bytes();
}

}  // namespace swarm::mcap::ros2
