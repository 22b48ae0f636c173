# The machine-readable contracts: the OpenAPI document and the JSON Schemas, as served.
echo "== contracts"
repo="$here/../.."

api GET /v1/openapi.json
expect_status 200 "GET /v1/openapi.json"
expect_jq '.openapi == "3.1.0" and (.paths | has("/v1/jobs")) and (.paths | has("/v1/openapi.json"))' \
  "an OpenAPI 3.1 document of this API"
if [ -f "$repo/docs/openapi.json" ]; then
  if [ "$(jq -cS . "$TMP/body")" = "$(jq -cS . "$repo/docs/openapi.json")" ]; then
    ok "the served document is docs/openapi.json"
  else
    fail "the served document differs from docs/openapi.json"
  fi
fi

api GET /v1/schemas
expect_status 200 "GET /v1/schemas"
expect_jq '[.schemas[].name] | sort == ["arena", "genome", "job", "replay-request", "robot-model", "server-config", "suite"]' \
  "the seven schemas, by name"
for name in job arena genome suite robot-model server-config replay-request; do
  api GET "/v1/schemas/$name.json"
  expect_status 200 "GET /v1/schemas/$name.json"
  expect_jq ".\"\$schema\" == \"https://json-schema.org/draft/2020-12/schema\" and .\"\$id\" == \"$name.json\"" \
    "$name.json is a 2020-12 schema with its id"
  if [ -f "$repo/docs/schemas/$name.json" ] &&
     [ "$(jq -cS . "$TMP/body")" != "$(jq -cS . "$repo/docs/schemas/$name.json")" ]; then
    fail "$name.json differs from docs/schemas/$name.json"
  fi
done
api GET /v1/schemas/nothing.json
expect_error 404 NOT_FOUND "a schema that does not exist"
api GET /v1/schemas/..%2Fserver.json
expect_status 404 "a path out of the schemas"

# the calls the other scripts make with curl alone (their answers are not recorded there), and
# one arena by name
api GET /v1/arenas/env_b_corridor
expect_status 200 "GET /v1/arenas/env_b_corridor"
expect_jq '.name == "env_b_corridor" and .schema_version == 1' "the arena document"
api GET /metrics
expect_status 200 "GET /metrics"
expect_header Content-Type 'text/plain' "Prometheus text"
api GET "/v1/replays?page_size=2&order_by=seq%20desc"
expect_status 200 "GET /v1/replays (a page)"
api POST /v1/replays '{"controller": "random", "arenas": ["empty"], "steps": 20, "seeds": [5]}'
expect_status 201 "a replay for its trajectory"
replay=$(jqr .id)
wait_until "/v1/replays/$replay?view=BASIC" '.state == "SUCCEEDED"' 60 "it SUCCEEDS"
api GET "/v1/replays/$replay/runs/0/trajectory"
expect_status 200 "GET its run 0's trajectory"
expect_jq '.run == 0 and .seed == 5 and .trajectory.steps == 20 and (.trajectory.poses | length) == 20' "20 steps of poses"
api DELETE "/v1/replays/$replay"
expect_status 200 "DELETE it (clean-up)"
