# Replays: a controller on arenas x seeds, its generalisation matrix, maps, cancel and delete.
echo "== replays"
api POST /v1/replays '{"controller": "braitenberg", "arenas": ["env_c_central"],
                       "seeds": [1, 2], "steps": 100}'
expect_status 201 "submit a Braitenberg replay"
rep=$(jqr .id)
wait_until "/v1/replays/$rep?view=BASIC" '.state == "SUCCEEDED"' 300 "it SUCCEEDS"
expect_jq '(.result.runs | length) == 2 and (.result.matrix | length) == 1 and
           (.result.runs[0] | has("map") | not)' "BASIC: 2 runs, the matrix, no maps"
api GET "/v1/replays/$rep"
expect_jq '(.result.runs | length) == 2 and
           (.result.runs | all((.map.cells | length) == .map.width * .map.height)) and
           (.result.runs[0].trajectory.steps == 100) and .request.controller == "braitenberg"' \
  "FULL: every run's map and trajectories, and the request"
api GET "/v1/replays/$rep/map.png?run=1&size=128"
if [ "$STATUS" = 503 ] && [ "${REQUIRE_IMAGES:-0}" != 1 ]; then
  echo "SKIP replay map.png: no renderer"
else expect_status 200 "run 1's map picture"; fi
api GET "/v1/replays/$rep/map.png?run=2"
expect_error 404 NOT_FOUND "a run it does not have"
api GET "/v1/replays/$rep/runs/1/trajectory"
cp "$TMP/body" "$TMP/run1-trajectory.json"
api GET "/v1/replays/$rep/runs/1/recording.mcap"
expect_status 200 "run 1's recording"
expect_header Content-Disposition "attachment; filename=\"$rep-run1.mcap\"" "as a download"
# (its poses are the run's trajectory, pose for pose)
expect_mcap "run 1's recording" --map --rab --trajectory "$TMP/run1-trajectory.json"
api GET "/v1/replays/$rep/runs/2/recording.mcap"
expect_error 404 NOT_FOUND "the recording of a run it does not have"
stream=$(curl -s -N --max-time 20 ${TOKEN:+-H "Authorization: Bearer $TOKEN"} \
  "$BASE/v1/replays/$rep/events" || true)
if grep -q '^event: end' <<<"$stream"; then ok "its event stream ends"
else fail "replay stream: ${stream:0:200}"; fi
# the frontier planners are baselines like the others, and every run has the field's metrics
api POST /v1/replays '{"controller": "frontier_connected", "arenas": ["env_c_central"],
                       "seeds": [1, 2], "steps": 300, "trajectories": false}'
expect_status 201 "submit a frontier_connected replay"
fr=$(jqr .id)
wait_until "/v1/replays/$fr?view=BASIC" '.state == "SUCCEEDED"' 300 "it SUCCEEDS"
expect_jq '(.result.runs | length) == 2 and all(.result.runs[]; .coverage > 0.05 and
           .lcn_mean_m2 > 0 and has("t50_s") and .overlap_rate >= 0)' \
  "it explores, with LCN, T50 and the overlap per run"
# any controller under any localisation: the cohesive baseline mapping from its R&B-corrected
# odometry has a pose error, and its map's precision drops below ground truth's
api POST /v1/replays '{"controller": "cohesive", "arenas": ["env_c_central"], "seeds": [1],
                       "steps": 300, "trajectories": false, "localisation": "odometry_rab"}'
expect_status 201 "submit a replay under odometry_rab"
loc=$(jqr .id)
wait_until "/v1/replays/$loc?view=BASIC" '.state == "SUCCEEDED"' 300 "it SUCCEEDS"
api GET "/v1/replays/$loc"
expect_jq '.request.localisation == "odometry_rab" and .result.runs[0].pose_error_mean_m > 0 and
           .result.runs[0].pose_error_final_m > 0' "it reports the pose error (mean, final)"
api POST /v1/replays '{"controller": "cohesive", "arenas": ["env_c_central"], "localisation": "gps"}'
expect_error 400 INVALID_ARGUMENT "an unknown localisation"
expect_jq '.error.details[0].field == "localisation"' "the error names the field localisation"
api POST /v1/replays '{"controller": "cohesive", "arenas": ["env_c_central"],
                       "localisation": "odometry_rab",
                       "spec": {"schema_version": 1, "arena": "env_c_central",
                                "sensors": {"rab": {"enabled": false}}}}'
expect_error 400 INVALID_ARGUMENT "odometry_rab without R&B"
# a long one, cancelled (at once if queued, between runs if running), then deleted
api POST /v1/replays '{"controller": "random", "arenas": ["env_c_central"],
                       "seeds": [1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20],
                       "steps": 3000, "trajectories": false}'
expect_status 201 "submit a long replay"
long=$(jqr .id)
api POST "/v1/replays/$long:cancel" ""
expect_status 200 "cancel it"
wait_until "/v1/replays/$long?view=BASIC" '.state == "CANCELLED"' 120 "it is CANCELLED"
api POST "/v1/replays/$long:cancel" ""
expect_error 409 FAILED_PRECONDITION "cancelling it again"
api DELETE "/v1/replays/$long"
expect_status 200 "DELETE it"
api GET "/v1/replays/$long"
expect_error 404 NOT_FOUND "it is gone"
api POST /v1/replays '{"controller": "braitenberg", "arenas": ["atlantis"], "seeds": [1]}'
expect_error 400 INVALID_ARGUMENT "an unknown arena"
expect_jq '.error.details[0].field == "arenas[0]"' "naming the field"
api POST /v1/replays '{"controller": "braitenberg", "preset": "/etc/passwd",
                       "arenas": ["empty"], "seeds": [1]}'
expect_error 400 INVALID_ARGUMENT "a preset given as a path"
# the held-out benchmark as a replay: a shipped genome against the baselines on a suite
api POST /v1/replays '{"genome": "explore", "suite": "heldout"}'
expect_status 201 "submit the explore genome on the heldout suite"
bench=$(jqr .id)
wait_until "/v1/replays/$bench?view=BASIC" '.state == "SUCCEEDED"' 300 "the benchmark SUCCEEDS"
expect_jq '.result.benchmark.contenders == ["genome", "braitenberg", "random", "cohesive"] and
           (.result.benchmark.per_arena | length) == 7 and
           (.result.benchmark.runs | length) == 280' \
  "every contender on 7 arenas x 10 seeds"
expect_jq '(.result.benchmark.comparisons | length) == 33 and
           all(.result.benchmark.comparisons[]; .wilcoxon.p_two_sided >= 0 and
               .wilcoxon.p_two_sided <= 1 and .sign_test_p <= 1)' \
  "paired tests against each baseline, for each metric"
expect_jq '.result.benchmark.time_to_coverage.genome.t50_s.runs == 70 and
           (.result.benchmark.runs[0] | has("lcn_mean_m2") and has("t50_s") and has("overlap_rate"))' \
  "the field's metrics: LCN, overlap and T50/T90 per run and per contender"
# every contender under the connectivity layer: its share of steps is reported, and the
# tethered frontier planner is a baseline like the others
api POST /v1/replays '{"controller": "braitenberg", "suite": "validation_floors",
                       "connectivity": "tether", "baselines": ["frontier_tethered"]}'
expect_status 201 "submit braitenberg and frontier_tethered under the tether layer"
teth=$(jqr .id)
wait_until "/v1/replays/$teth?view=BASIC" '.state == "SUCCEEDED"' 300 "the tethered benchmark SUCCEEDS"
api GET "/v1/replays/$teth"
expect_jq '.request.connectivity == "tether" and .result.benchmark.layered == true and
           .result.benchmark.contenders == ["braitenberg", "frontier_tethered"] and
           .result.benchmark.overall.braitenberg.layer_intervention.mean > 0 and
           .result.benchmark.overall.braitenberg.connected_fraction.mean > 0.8' \
  "both ran under the layer, which changed some commands and kept the swarm connected"
api POST /v1/replays '{"controller": "cohesive", "arenas": ["env_c_central"], "connectivity": "rope"}'
expect_error 400 INVALID_ARGUMENT "an unknown connectivity mode"
expect_jq '.error.details[0].field == "connectivity"' "the error names the field connectivity"
api POST /v1/replays '{"controller": "cohesive", "suite": "heldout", "arenas": ["env_c_central"]}'
expect_error 400 INVALID_ARGUMENT "a suite with arenas of its own"
expect_jq '[.error.details[].field] | index("arenas") != null' "naming arenas"
api POST /v1/replays '{"controller": "cohesive", "suite": "../configs/suites/heldout.json"}'
expect_error 400 INVALID_ARGUMENT "a suite given as a path"
# what this suite made goes again: the server it checked is left as it was
for r in "$rep" "$bench" "$teth"; do
  api DELETE "/v1/replays/$r"
  expect_status 200 "DELETE replay $r (clean-up)"
done
