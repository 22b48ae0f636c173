#include "config/robot_model_json.h"

#include <memory>

#include "config/field_table.h"

namespace swarm::config {

namespace {

using M = RobotModel;

const Table<IrTableRow>& ir_row_table() {
  static const Table<IrTableRow> table = [] {
    Table<IrTableRow> t;
    t.doc = "A row: the mean reading at a distance.";
    t.fields.push_back(field<IrTableRow>("distance_m", SWARM_AT(distance_m),
                                         "From the sensor to a flat obstacle: 0 in the first row, "
                                         "rising row by row.")
                           .in(IrTableRow::kDistanceRange)
                           .unit_is("m")
                           .is_required());
    t.fields.push_back(field<IrTableRow>("value", SWARM_AT(value),
                                         "The mean reading there (get_calibrated_prox units, plus "
                                         "the no-return level), falling row by row.")
                           .in(IrTableRow::kValueRange)
                           .is_required());
    t.fields.push_back(field<IrTableRow>("relative_noise_sd", SWARM_AT(relative_noise_sd),
                                         "The readings' standard deviation over their mean.")
                           .in(IrTableRow::kRelativeNoiseRange)
                           .is_required());
    return t;
  }();
  return table;
}

// the table as the file has it, and as a robot model defaults to for the docs (no rows: the
// job's table stays)
json written_ir_table(const M& m) {
  return m.ir_table && !m.ir_table->empty() ? ir_table_to_json(*m.ir_table) : json();
}

const Table<M>& robot_model_table() {
  static const Table<M> table = [] {
    auto ir = std::make_shared<Table<M>>();
    ir->doc = "The IR sensors' calibration.";
    ir->before_read = [](M& m) { m.ir_table.emplace(); };
    ir->fields.push_back(
        custom<M>(
            "table", "list of rows", {}, ir_table_schema(),
            [](Reader& r, M& m) {
              read_ir_table(r.at("table"), r.path_of("table"), *m.ir_table, r.problems());
            },
            written_ir_table, "Replaces the IR lookup table (Webots' e-puck table by default).")
            .is_required());
    // the rows' order is the engine's to check (a rule across rows)
    ir->check = [](Reader& r, const M& m) {
      for (const auto& [sub, message] : ir_table_problems(*m.ir_table))
        r.problems().push_back({r.path_of("table") + sub, message});
    };
    auto rab = std::make_shared<Table<M>>();
    rab->doc = "The R&B board's range line.";
    rab->before_read = [](M& m) { m.rab.emplace(); };
    rab->fields.push_back(ranged<M>("range_scale", SWARM_AT(rab->range_scale),
                                    RabParams::kRangeScaleRange,
                                    "Reported range = range_offset_m + range_scale x true range."));
    rab->fields.push_back(ranged<M>("range_offset_m", SWARM_AT(rab->range_offset_m),
                                    RabParams::kRangeOffsetRange, "The line's offset.")
                              .unit_is("m"));
    rab->fields.push_back(ranged<M>("range_noise_sd_m", SWARM_AT(rab->range_noise_sd_m),
                                    RabParams::kRangeNoiseRange,
                                    "The residuals' standard deviation about the line.")
                              .unit_is("m"));
    Table<M> t;
    t.doc =
        "One robot's own calibration, as swarmmap calibrate writes it: an IR table and an R&B "
        "range line measured on the robot (docs/reality-gap.md). A job names it in robot_model "
        "(a file beside the job file, or inline); it is applied over sensors.ir.table and "
        "sensors.rab. Either section may be missing (that sensor keeps the job's model).";
    t.fields.push_back(
        custom<M>(
            "format", kRobotModelFormat, {}, {{"const", kRobotModelFormat}},
            [](Reader& r, M&) {
              std::string format;
              const size_t before = r.problems().size();
              r.string("format", format, false, 64);
              if (r.problems().size() == before && format != kRobotModelFormat)
                r.problem("format", std::string("must be \"") + kRobotModelFormat + "\"");
            },
            [](const M&) { return json(kRobotModelFormat); }, "Always swarmmap.robot_model.")
            .is_required());
    t.fields.push_back(custom<M>(
                           "schema_version", "1", {}, {{"const", 1}},
                           [](Reader& r, M&) {
                             int64_t version = 0;
                             r.integer_in("schema_version", version, 1, 1);
                           },
                           [](const M&) { return json(1); }, "Always 1.")
                           .is_required());
    t.fields.push_back(text<M>("name", SWARM_AT(name), 64, "The robot's name."));
    t.fields.push_back(text<M>("source", SWARM_AT(source), 4096,
                               "Where the numbers came from (calibrate writes the measurements "
                               "file and their counts).")
                           .written_when([](const M& m) { return !m.source.empty(); }));
    t.fields.push_back(
        section<M>("ir", ir).written_when([](const M& m) { return m.ir_table.has_value(); }));
    t.fields.push_back(
        section<M>("rab", rab).written_when([](const M& m) { return m.rab.has_value(); }));
    return t;
  }();
  return table;
}

// the value the docs and the schema show defaults of (both sections present)
M shown_defaults() {
  M m;
  m.ir_table.emplace();
  m.rab.emplace();
  return m;
}

}  // namespace

json ir_table_to_json(const IrTable& t) {
  json rows = json::array();
  for (const IrTableRow& r : t) rows.push_back(write_table(ir_row_table(), r, IrTableRow{}));
  return rows;
}

Schema ir_table_schema() {
  // (that the first row is at 0 m and the rows rise and fall is the engine's rule across rows)
  return {{"type", "array"},
          {"minItems", 2},
          {"maxItems", 100},
          {"items", table_schema(ir_row_table(), IrTableRow{})}};
}

void read_ir_table(const json& v, const std::string& path, IrTable& out, Problems& problems) {
  if (!v.is_array() || v.size() < 2 || v.size() > 100) {
    problems.push_back({path, "must be an array of 2 to 100 rows"});
    return;
  }
  IrTable t;
  for (size_t k = 0; k < v.size(); ++k) {
    Reader r(v[k], index(path, k), problems);
    IrTableRow row{0.0, 0.0, 0.0};
    if (!read_table(r, ir_row_table(), row)) return;
    t.push_back(row);
  }
  out = t;  // (the rows' order and ranges are the engine's to check: ir.table[k]...)
}

Result<RobotModel> robot_model_from_json(const json& j, const std::string& path) {
  Result<RobotModel> res;
  Reader r(j, path, res.problems);
  read_table(r, robot_model_table(), res.value);
  return res;
}

json robot_model_to_json(const RobotModel& m) {
  return write_table(robot_model_table(), m, M{});
}

Schema robot_model_schema() {
  return document_schema("robot-model.json", "swarmmap robot model", robot_model_table(),
                         shown_defaults());
}

std::string robot_model_fields_markdown() {
  return fields_markdown(robot_model_table(), shown_defaults());
}

Result<RobotModel> load_robot_model(const std::string& path) {
  Result<RobotModel> res;
  std::string text;
  if (!read_text_file(path, "robot model", text, res.problems)) return res;
  return parse_with<RobotModel>(text, [](const json& j) { return robot_model_from_json(j); });
}

void apply_robot_model(const RobotModel& m, SimulationSpec& sim) {
  if (m.ir_table) sim.ir.table = *m.ir_table;
  if (m.rab) {
    sim.rab.range_scale = m.rab->range_scale;
    sim.rab.range_offset_m = m.rab->range_offset_m;
    sim.rab.range_noise_sd_m = m.rab->range_noise_sd_m;
  }
}

}  // namespace swarm::config
