#include "cli/trajectory_diff.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "swarm/controller.h"

namespace swarm::cli {
namespace {

constexpr int kColumns = 5 + kNumIr;  // step, robot, x, y, yaw, ir0..ir7

struct Row {
  int64_t step = 0;
  int robot = 0;
  std::array<double, kColumns - 2> values{};  // x, y, yaw, ir...
};

// Reads one file's rows in order, checking its header and every field.
class RowReader {
 public:
  RowReader(std::istream& in, std::string name) : in_(in), name_(std::move(name)) {
    std::string want = "step,robot,x,y,yaw";
    for (int s = 0; s < kNumIr; ++s) want += ",ir" + std::to_string(s);
    line_no_ = 1;
    if (!std::getline(in_, line_) || strip(line_) != want) fail("its header is not " + want);
  }
  // The next row; false at the end of the file.
  bool next(Row& r) {
    if (!std::getline(in_, line_)) return false;
    ++line_no_;
    const std::string_view text = strip(line_);
    const char* p = text.data();
    const char* end = p + text.size();
    for (int c = 0; c < kColumns; ++c) {
      if (c > 0) {
        if (p == end || *p != ',') fail("expected " + std::to_string(kColumns) + " fields");
        ++p;
      }
      std::from_chars_result res{};
      if (c == 0) {
        res = std::from_chars(p, end, r.step);
      } else if (c == 1) {
        res = std::from_chars(p, end, r.robot);
      } else {
        res = std::from_chars(p, end, r.values[c - 2]);
      }
      if (res.ec != std::errc()) fail("field " + std::to_string(c + 1) + " is not a number");
      p = res.ptr;
    }
    if (p != end) fail("more than " + std::to_string(kColumns) + " fields");
    return true;
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw std::invalid_argument(name_ + ", line " + std::to_string(line_no_) + ": " + why);
  }

 private:
  static std::string_view strip(const std::string& s) {
    std::string_view v(s);
    if (!v.empty() && v.back() == '\r') v.remove_suffix(1);
    return v;
  }
  std::istream& in_;
  const std::string name_;
  std::string line_;
  int64_t line_no_ = 0;
};

bool same_bits(double x, double y) {
  return std::memcmp(&x, &y, sizeof x) == 0;
}

void keep_larger(DiffAt& d, double value, const Row& r) {
  if (value > d.value) d = {value, r.step, r.robot};
}

}  // namespace

TrajectoryDiff diff_trajectories(std::istream& a, std::istream& b, const std::string& name_a,
                                 const std::string& name_b) {
  RowReader ra(a, name_a), rb(b, name_b);
  TrajectoryDiff d;
  Row x, y;
  bool more_a = ra.next(x), more_b = rb.next(y);
  int robots_in_step = 0;
  int64_t step = 0;
  while (more_a && more_b) {
    // rows come step by step in robot order: the same swarm pairs them row by row
    if (x.step != y.step || x.robot != y.robot)
      throw std::invalid_argument("the files do not hold the same robots: a has step " +
                                  std::to_string(x.step) + " robot " + std::to_string(x.robot) +
                                  " where b has step " + std::to_string(y.step) + " robot " +
                                  std::to_string(y.robot));
    if (x.step != step) {
      if (step > 0 && d.robots == 0) d.robots = robots_in_step;
      step = x.step;
      robots_in_step = 0;
    }
    ++robots_in_step;
    ++d.rows_compared;
    bool pose_same = true, ir_same = true;
    for (int c = 0; c < 3; ++c) pose_same = pose_same && same_bits(x.values[c], y.values[c]);
    for (int c = 3; c < kColumns - 2; ++c) {
      ir_same = ir_same && same_bits(x.values[c], y.values[c]);
      keep_larger(d.ir_raw, std::abs(x.values[c] - y.values[c]), x);
    }
    if (!pose_same && d.first_pose_step == 0) {
      d.first_pose_step = x.step;
      d.first_pose_robot = x.robot;
    }
    if (!ir_same && d.first_ir_step == 0) d.first_ir_step = x.step;
    keep_larger(d.position_m, std::hypot(x.values[0] - y.values[0], x.values[1] - y.values[1]), x);
    const double turn = std::remainder(x.values[2] - y.values[2], 2.0 * M_PI);
    keep_larger(d.yaw_rad, std::abs(turn), x);
    d.steps_a = d.steps_b = x.step;
    more_a = ra.next(x);
    more_b = rb.next(y);
  }
  if (d.robots == 0) d.robots = robots_in_step;
  // the longer file's further steps
  for (; more_a; more_a = ra.next(x)) d.steps_a = x.step;
  for (; more_b; more_b = rb.next(y)) d.steps_b = y.step;
  return d;
}

}  // namespace swarm::cli
