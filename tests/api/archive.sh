# MAP-Elites: a job's archive and each cell's genome file.
echo "== archive"
api POST /v1/jobs "$(quick_job api-map-elites 4 | jq '.evolution = {"algorithm": "map_elites",
  "population": 8, "generations": 4,
  "archive": {"descriptors": ["connected_fraction", "path_length_m"], "bins": [5, 5]}}')"
expect_status 201 "submit a map_elites job"
qjob=$(jqr .id)
wait_until "/v1/jobs/$qjob" '.state == "SUCCEEDED"' 300 "it SUCCEEDS"
api GET "/v1/jobs/$qjob/archive"
expect_status 200 "its archive"
expect_jq '.generation == 3 and .cell_count == 25 and (.cells | length) == .filled and .filled > 0 and
           (.filled_share == .filled / 25) and
           ((.qd_score - ([.cells[].quality] | add)) | fabs) < 1e-9 and
           all(.cells[]; (.bin | length) == 2 and .index == .bin[0] * 5 + .bin[1] and
               (.descriptors | keys) == ["connected_fraction", "path_length_m"])' \
  "the latest generation's cells: index from bin, qd-score the sum of qualities"
cell=$(jqr '.cells[0].index')
api GET "/v1/jobs/$qjob/generations"
expect_jq '(.generations | length) == 4 and all(.generations[]; has("qd_score") and has("filled_share"))' \
  "qd-score and filled share per generation"
api GET "/v1/jobs/$qjob/archive?generation=0"
expect_jq '.generation == 0 and .filled > 0' "generation 0's archive"
api GET "/v1/jobs/$qjob/metrics"
expect_jq '.archive.filled > 0 and (.archive | has("qd_score"))' "qd-score and filled share in the metrics"
api GET "/v1/jobs/$qjob/archive/cells/$cell/genome"
expect_status 200 "a cell's genome"
expect_jq "(.genes | length) == 43 and .provenance.cell.index == $cell and
           .job.evolution.algorithm == \"map_elites\"" "a genome file naming its cell"
empty=$(api GET "/v1/jobs/$qjob/archive" >/dev/null; jqr '[range(0; 25)] - [.cells[].index] | .[0] // empty')
if [ -n "$empty" ]; then
  api GET "/v1/jobs/$qjob/archive/cells/$empty/genome"
  expect_error 404 NOT_FOUND "an empty cell"
fi
api GET "/v1/jobs/$qjob/archive.png?width=400&height=300"
png="$TMP/body"  # (the image's bytes, as api leaves them)
if [ "$STATUS" = 503 ] && [ "${REQUIRE_IMAGES:-0}" != 1 ]; then
  echo "SKIP archive.png: this server renders no images (503: OSMesa unavailable)"
else
  expect_status 200 "the archive's heatmap"
  expect_header Content-Type 'image/png' "is a PNG"
  # the IHDR's width and height, big-endian at bytes 16 to 23
  if [ "$(od -An -tx1 -j16 -N8 "$png" | tr -d ' \n')" = 000001900000012c ]; then
    ok "400 x 300 as asked"
  else
    fail "archive.png is not 400 x 300"
  fi
fi
api GET "/v1/jobs/$DONE_JOB/archive"
expect_error 404 NOT_FOUND "the archive of a job that is not map_elites"
api POST /v1/jobs "$(quick_job api-bad-archive 4 | jq '.evolution = {"algorithm": "map_elites",
  "population": 8, "archive": {"descriptors": ["coverage", "speed"], "bins": [5, 5]}}')"
expect_error 400 INVALID_ARGUMENT "an unknown descriptor"
expect_jq '[.error.details[].field] | index("evolution.archive.descriptors[1]") != null' "naming the field"
api DELETE "/v1/jobs/$qjob"
expect_status 200 "DELETE the map_elites job (clean-up)"
