#include "config/job_table.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "config/arena_json.h"
#include "config/arena_set_json.h"
#include "config/job_entries.h"
#include "config/job_json.h"

namespace swarm::config {

using nlohmann::json;
using E = Experiment;

namespace {

template <class... F>
std::shared_ptr<Table<E>> part(const char* doc, F&&... fields) {
  auto t = std::make_shared<Table<E>>();
  t->doc = doc;
  (t->fields.push_back(std::forward<F>(fields)), ...);
  return t;
}

bool ga(const E& e) {
  return e.optimizer.algorithm == Algorithm::kGa;
}
bool sampler(const E& e) {
  return e.optimizer.algorithm == Algorithm::kCmaes || e.optimizer.algorithm == Algorithm::kXnes;
}

Table<E> make_job_table(JobReading reading) {
  auto epuck = part("The robot's geometry.",
                    field<E>("body_radius_m", SWARM_AT(sim.epuck.body_radius_m), "Body radius.")
                        .in(EpuckParams::kBodyRadiusRange)
                        .unit_is("m"),
                    field<E>("wheel_radius_m", SWARM_AT(sim.epuck.wheel_radius_m), "Wheel radius.")
                        .in(EpuckParams::kWheelRadiusRange)
                        .unit_is("m"),
                    field<E>("axle_length_m", SWARM_AT(sim.epuck.axle_length_m), "Wheel spacing.")
                        .in(EpuckParams::kAxleLengthRange)
                        .unit_is("m"),
                    field<E>("max_wheel_speed_rad_s", SWARM_AT(sim.epuck.max_wheel_speed_rad_s),
                             "Top wheel speed.")
                        .in(EpuckParams::kMaxWheelSpeedRange)
                        .unit_is("rad/s"));
  auto swarm =
      part("The swarm.", robots_entry(),
           field<E>("wheel_noise_fraction", SWARM_AT(sim.motors.wheel_noise_fraction),
                    "Each wheel command multiplied by U[1-F, 1+F).")
               .in(MotorParams::kWheelNoiseRange),
           field<E>("wheel_gain", SWARM_AT(sim.motors.wheel_gain), "Systematic gain of the wheels.")
               .in(MotorParams::kWheelGainRange)
               .omitted_when_default(),
           section<E>("epuck", epuck, {"sim.epuck"}));
  auto ir = part(
      "The 8 IR proximity sensors.",
      field<E>("range_m", SWARM_AT(sim.ir.range_m), "IR ray length.")
          .in(IrParams::kRangeRange)
          .unit_is("m"),
      field<E>("noise_scale", SWARM_AT(sim.ir.noise_scale), "Scale of the calibrated IR noise.")
          .in(IrParams::kNoiseScaleRange),
      field<E>("gain", SWARM_AT(sim.ir.gain), "IR gain: multiplies every reading.")
          .in(IrParams::kGainRange)
          .omitted_when_default(),
      std::move(ir_table_entry()).omitted_when_default());
  auto rab =
      part("The Range & Bearing board.",
           field<E>("enabled", SWARM_AT(sim.rab.enabled), "Range & Bearing on."),
           field<E>("range_m", SWARM_AT(sim.rab.range_m), "R&B range, centre to centre.")
               .in(RabParams::kRangeRange)
               .unit_is("m"),
           field<E>("range_noise_sd_m", SWARM_AT(sim.rab.range_noise_sd_m), "Range noise sd.")
               .in(RabParams::kRangeNoiseRange)
               .unit_is("m"),
           field<E>("bearing_noise_rad", SWARM_AT(sim.rab.bearing_noise_rad),
                    "Bearing noise, uniform +-.")
               .in(RabParams::kBearingNoiseRange)
               .unit_is("rad"),
           field<E>("loss_probability", SWARM_AT(sim.rab.loss_probability),
                    "Probability a message is lost.")
               .in(RabParams::kLossProbabilityRange),
           field<E>("occlusion", SWARM_AT(sim.rab.occlusion), "Walls and obstacles block R&B."),
           field<E>("range_scale", SWARM_AT(sim.rab.range_scale),
                    "The board's reported range = range_offset_m + range_scale x the true range (a "
                    "robot model's calibration).")
               .in(RabParams::kRangeScaleRange)
               .omitted_when_default(),
           field<E>("range_offset_m", SWARM_AT(sim.rab.range_offset_m),
                    "The reported range's offset (a robot model's calibration).")
               .in(RabParams::kRangeOffsetRange)
               .unit_is("m")
               .omitted_when_default());
  auto sensors =
      part("The sensors.", section<E>("ir", ir, {"sim.ir"}), section<E>("rab", rab, {"sim.rab"}));

  auto map_inputs =
      part("Map-aware inputs: the shared map's explored share in bearing sectors around the robot.",
           field<E>("sectors", SWARM_AT(network.map.sectors), "Bearing sectors (0: none).")
               .in(closed(0, kMaxMapSectors))
               .except({1}),
           field<E>("radius_m", SWARM_AT(network.map.radius_m), "How far around the robot.")
               .in(MapInputsSpec::kRadiusRange)
               .unit_is("m"));
  auto controller = part(
      "The neural controller every robot runs.",
      choice<E>("type", SWARM_AT(network.type), network_type_name, "Network type."),
      field<E>("hidden", SWARM_AT(network.hidden), "Hidden units (an elman network needs one).")
          .in(kHiddenRange),
      field<E>("rab_inputs", SWARM_AT(network.rab_inputs), "R&B inputs besides the IR.")
          .omitted_when_default(),
      std::move(section<E>("map_inputs", map_inputs, {"network.map_inputs"}))
          .written_when([](const E& e) { return e.network.map.sectors > 0; }),
      pair_of<E>("weight_bounds", SWARM_AT(network.weight_min), SWARM_AT(network.weight_max),
                 "network.weight_bounds",
                 "[min, max] of the weights the genes in [0, 1] map to (min < max).")
          .in(kWeightBoundRange),
      connectivity_entry());
  controller->after_read = [](E& e) {  // (the inputs follow from the section)
    e.network.inputs = input_count(e.network);
  };

  auto evolution = part(
      "The optimiser.",
      std::move(choice<E>("algorithm", SWARM_AT(optimizer.algorithm), algorithm_name,
                          "Optimiser. map_elites fills evolution.archive (docs/evolution.md)."))
          .omitted_when_default(),
      field<E>("population", SWARM_AT(ga.population), "Genomes per generation.")
          .in(kPopulationRange),
      std::move(field<E>("elite", SWARM_AT(ga.elite), "GA: genomes kept unchanged (< population).")
                    .in(closed(0, kMaxPopulation - 1)))
          .only_when(ga, "only for algorithm \"ga\""),
      std::move(field<E>("mutation_rate", SWARM_AT(ga.mutation_rate),
                         "GA: per-gene mutation probability.")
                    .in(GaParams::kMutationRateRange))
          .only_when(ga, "only for algorithm \"ga\""),
      std::move(
          field<E>("crossover_rate", SWARM_AT(ga.crossover_rate), "GA: crossover probability.")
              .in(GaParams::kCrossoverRateRange))
          .only_when(ga, "only for algorithm \"ga\""),
      std::move(selection_entry()).only_when(ga, "only for algorithm \"ga\""),
      std::move(field<E>("sigma0", SWARM_AT(optimizer.sigma0),
                         "CMA-ES and xNES: initial step size, in gene units.")
                    .in(OptimizerParams::kSigma0Range))
          .only_when(sampler, "only for algorithms cmaes and xnes"),
      field<E>("generations", SWARM_AT(generations), "Generations to run.").in(kGenerationsRange),
      initial_genome_entry(), validation_entry(reading), archive_entry());
  auto evaluation =
      part("How each genome is evaluated.",
           field<E>("trials", SWARM_AT(trials), "Trials per genome.").in(kTrialsRange),
           field<E>("steps", SWARM_AT(steps), "Control steps per trial.").in(kStepsRange),
           field<E>("control_period_s", SWARM_AT(sim.physics.control_period_s), "Control period.")
               .in(PhysicsOptions::kControlPeriodRange)
               .unit_is("s"));
  auto fitness =
      part("The fitness function.",
           std::move(choice<E>("name", SWARM_AT(fitness.kind), fitness_name, "Fitness function."))
               .is_required(),
           field<E>("soft_range_m", SWARM_AT(fitness.soft_range_m),
                    "graded_comms: full reward up to this range (> 0).")
               .unit_is("m"),
           field<E>("max_range_m", SWARM_AT(fitness.max_range_m),
                    "graded_comms: no reward beyond (0: the R&B range; above soft_range_m).")
               .unit_is("m"),
           field<E>("progress", SWARM_AT(fitness.progress), "graded_comms: reward progress."),
           field<E>("connected_power", SWARM_AT(fitness.connected_power),
                    "exploration: multiply by the connected share to this power.")
               .in(kConnectedPowerRange)
               .omitted_when_default());
  auto mapping =
      part("The shared occupancy-grid map.",
           field<E>("resolution_m", SWARM_AT(mapping.resolution_m),
                    "Map cell size (at most 4,000,000 cells per arena).")
               .in(MappingParams::kResolutionRange)
               .unit_is("m"),
           field<E>("hit_log_odds", SWARM_AT(mapping.hit_log_odds), "Log-odds added on a hit.")
               .in(MappingParams::kHitLogOddsRange),
           field<E>("free_log_odds", SWARM_AT(mapping.free_log_odds), "Log-odds added on a pass.")
               .in(MappingParams::kFreeLogOddsRange),
           field<E>("min_log_odds", SWARM_AT(mapping.min_log_odds), "Lower clamp.")
               .in(MappingParams::kMinLogOddsRange),
           field<E>("max_log_odds", SWARM_AT(mapping.max_log_odds), "Upper clamp.")
               .in(MappingParams::kMaxLogOddsRange),
           field<E>("teammate_margin_m", SWARM_AT(mapping.teammate_margin_m),
                    "Returns within this of a team-mate's body are not walls.")
               .in(MappingParams::kTeammateMarginRange)
               .unit_is("m"));
#define SWARM_RANGE(key, member, range, doc)                                            \
  pair_of<E>(key, SWARM_AT(randomisation.member[0]), SWARM_AT(randomisation.member[1]), \
             "randomisation." key, doc)                                                 \
      .in(Randomisation::range)
  auto randomisation = part(
      "Domain randomisation, drawn per trial (naming the section turns it on).",
      field<E>("enabled", SWARM_AT(randomisation.enabled), "On."),
      SWARM_RANGE("ir_gain", ir_gain, kIrGainRange, "[min, max] per-trial IR gain."),
      SWARM_RANGE("ir_noise_scale", ir_noise_scale, kIrNoiseScaleRange,
                  "[min, max] IR noise scale."),
      SWARM_RANGE("wheel_gain", wheel_gain, kWheelGainRange, "[min, max] wheel gain."),
      SWARM_RANGE("wheel_noise", wheel_noise, kWheelNoiseRange, "[min, max] wheel noise fraction."),
      SWARM_RANGE("rab_range_noise_m", rab_range_noise_m, kRabRangeNoiseRange,
                  "[min, max] R&B range noise, m."),
      SWARM_RANGE("rab_loss", rab_loss, kRabLossRange, "[min, max] R&B loss probability."));
#undef SWARM_RANGE
  randomisation->before_read = [](E& e) { e.randomisation.enabled = true; };
  auto output = part("Nothing configurable yet.");

  Table<E> job;
  job.doc = "A swarmmap evolution job (configs/jobs/*.json, POST /v1/jobs).";
  // (the keys in the order unknown-key messages list them)
  job.fields.push_back(schema_version_entry().is_required());
  job.fields.push_back(text<E>("name", SWARM_AT(name), 64, "The job's name."));
  job.fields.push_back(std::move(custom<E>(
      "description", "string", {}, {{"type", "string"}, {"maxLength", 4096}},
      [](Reader& r, E&) {
        std::string text;
        r.string("description", text, false, 4096);
      },
      [](const E&) { return json(); }, "Free text (not kept).")));
  job.fields.push_back(seed_entry());
  job.fields.push_back(arena_entry(reading));
  job.fields.push_back(arenas_entry(reading));
  job.fields.push_back(section<E>("swarm", swarm));
  job.fields.push_back(section<E>("sensors", sensors));
  job.fields.push_back(section<E>("controller", controller, {"network"}));
  job.fields.push_back(section<E>("evolution", evolution, {"ga", "optimizer"}));
  job.fields.push_back(section<E>("evaluation", evaluation, {"sim.physics"}));
  job.fields.push_back(section<E>("fitness", fitness, {"fitness"}));
  job.fields.push_back(section<E>("mapping", mapping, {"mapping"}));
  job.fields.push_back(std::move(section<E>("randomisation", randomisation, {"randomisation"}))
                           .written_when([](const E& e) { return e.randomisation.enabled; }));
  job.fields.push_back(localisation_entry());
  job.fields.push_back(robot_model_entry(reading));
  job.fields.push_back(section<E>("output", output));
  job.fields.push_back(std::move(text<E>("from_preset", SWARM_AT(preset), 64,
                                         "The preset a job was made from (a resolved spec's "
                                         "label, written for a request that gave preset; not a "
                                         "merge)."))
                           .written_when([](const E& e) { return !e.preset.empty(); }));
  job.fields.push_back(preset_entry());
  // (one of the two: arena's and arenas' own readers say what is wrong with both)
  job.check = [](Reader& r, const E&) {
    if (!r.has("arena") && !r.has("arenas"))
      r.problem("arena", "is required (a built-in name or an arena object), or give \"arenas\"");
  };
  return job;
}

}  // namespace

const Experiment& job_defaults() {
  static const Experiment e = [] {
    Experiment d;
    d.sim.rab.enabled = true;  // (the swarm communicates: R&B is on unless a job turns it off)
    return d;
  }();
  return e;
}

const Table<Experiment>& job_table(JobReading reading) {
  static const Table<E> tables[4] = {make_job_table({false, false}), make_job_table({false, true}),
                                     make_job_table({true, false}), make_job_table({true, true})};
  return tables[(reading.allow_files ? 2 : 0) + (reading.check_ranges ? 1 : 0)];
}

Schema job_schema() {
  Schema doc = document_schema("job.json", "swarmmap job", job_table(), job_defaults());
  // (schema_version is required of a whole document only: a preset's gives it; below)
  doc.erase("required");
  // over a preset, null removes a key of it (a merge patch)
  Schema out = nullable_keys(doc);
  out["properties"]["preset"] = doc["properties"]["preset"];  // (the base, not a patch's key)
  out["$defs"] = {{"arena_name", arena_name_schema()}, {"no_nulls", no_nulls("#/$defs/no_nulls")}};
  // the cross-field rules a schema can state: a preset's document may leave out what the preset
  // gives, and never says from_preset; a whole document gives its version and one of arena and
  // arenas, and no nulls
  Schema rules = Schema::parse(R"json({
    "if": {"required": ["preset"]},
    "then": {"not": {"required": ["from_preset"]}},
    "else": {"required": ["schema_version"],
             "oneOf": [{"required": ["arena"]}, {"required": ["arenas"]}]}})json");
  rules["else"]["$ref"] = "#/$defs/no_nulls";
  out.update(rules);
  // what POST /v1/jobs takes: the same keys and rules, and a request_id (a retry with the same
  // id and spec gives the same job)
  Schema keys = {{"request_id",
                  {{"type", "string"},
                   {"minLength", 1},
                   {"maxLength", kMaxRequestIdBytes},
                   {"pattern", kRequestIdPattern},
                   {"description",
                    "A retry with the same request_id and spec gives the same job (the "
                    "request's, not the spec's: it is not stored in the spec)."}}}};
  for (const auto& [key, value] : doc["properties"].items())
    keys[key] = {{"$ref", "#/properties/" + key}};
  Schema submission = {{"type", "object"},
                       {"description",
                        "A job spec as POST /v1/jobs takes it: a job document, and an optional "
                        "request_id. \"preset\" names a shipped preset to merge the other keys "
                        "over ({\"preset\": \"quick\"} is the quick preset); the stored spec "
                        "says it in from_preset."},
                       {"properties", keys},
                       {"additionalProperties", false}};
  submission.update(rules);
  out["$defs"]["submission"] = submission;
  return out;
}

std::string job_fields_markdown() {
  return fields_markdown(job_table(), job_defaults());
}

namespace {
// `path` is `field` or lies under it (field.x, field[k])
bool under(const std::string& path, const std::string& field) {
  return path.compare(0, field.size(), field) == 0 &&
         (path.size() == field.size() || path[field.size()] == '.' || path[field.size()] == '[');
}
}  // namespace

std::string job_path(const std::string& engine_path) {
  // the arena: its own keys (arena_path), under "arena"
  if (under(engine_path, "sim.arena")) {
    const std::string rest = engine_path.substr(std::string("sim.arena").size());
    return rest.empty() ? "arena" : "arena." + arena_path(rest.substr(1));
  }
  // (the file's list mixes names, inline arenas and generators in its own order: a problem of the
  // training set names the list)
  if (under(engine_path, "training")) return "arenas";
  static const std::vector<std::pair<std::string, std::string>> pairs = [] {
    std::vector<std::pair<std::string, std::string>> p;
    path_pairs(job_table(), "", p);
    // what the engine checks and the file has no key for: under the section that sets it
    p.emplace_back("sim.start_poses", "swarm.start_poses");
    return p;
  }();
  size_t best = std::string::npos, best_len = 0;
  for (size_t k = 0; k < pairs.size(); ++k)
    if (under(engine_path, pairs[k].first) && pairs[k].first.size() > best_len)
      best = k, best_len = pairs[k].first.size();
  if (best == std::string::npos) return engine_path;
  return pairs[best].second + engine_path.substr(best_len);
}

std::string job_problem_path(const json& doc, const std::string& engine_path) {
  const std::string path = job_path(engine_path);
  if (path.compare(0, 6, "arena.") != 0) return path;
  if (doc.contains("arena") && doc.at("arena").is_string()) return "arena";
  if (doc.contains("arenas")) return "arenas";  // (the problem names the arena)
  return path;
}

Problems job_limits(const Experiment& e) {
  const double work = static_cast<double>(e.ga.population) * e.trials * e.steps * e.sim.robots;
  // (with a list of swarm sizes, bounded by the largest)
  if (work > kMaxRobotStepsPerGeneration)
    return {{"evaluation", "population x trials x steps x robots must be at most 2e9"}};
  return {};
}

bool arenas_read(const Problems& problems) {
  return std::none_of(problems.begin(), problems.end(), [](const Problem& p) {
    return under(p.path, "arena") || under(p.path, "arenas");
  });
}

}  // namespace swarm::config
