# Errors and limits: every refusal is a JSON error naming what is wrong.
echo "== errors and limits"
api GET /v1/nothing-here
expect_error 404 NOT_FOUND "an unknown resource"
api POST /v1/jobs "$(quick_job | jq '.evolution.population = -3')"
expect_error 400 INVALID_ARGUMENT "a bad spec"
expect_jq '[.error.details[].field] | index("evolution.population") != null' \
  "naming evolution.population"
# a swarm the spawn region cannot hold is refused up front (it used to run, fail every trial and
# store results that did not read back)
api POST /v1/jobs "$(quick_job | jq '.arena = "env_c_central" | .swarm.robots = 60')"
expect_error 400 INVALID_ARGUMENT "a swarm too large for its spawn region"
expect_jq '.error.details[] | select(.field == "swarm.robots") | .description |
  test("at most [0-9]+ fit")' "naming swarm.robots and the most that fit"
api POST /v1/replays '{"controller":"random","arenas":["env_c_central"],"robots":60,"steps":10}'
expect_error 400 INVALID_ARGUMENT "a replay with a swarm too large for its arena"
expect_jq '.error.details[] | select(.field == "robots") | .description | test("at most [0-9]+ fit")' \
  "naming robots and the most that fit"
# what a typo gets: the nearest name, one problem per mistake, the method a path takes
api PUT /v1/jobs/job-000001 '{}'
expect_error 405 UNIMPLEMENTED "PUT on a job"
expect_header Allow 'GET, DELETE' "with Allow naming what it takes"
api GET /v1/jbos
expect_error 404 NOT_FOUND "a typo in the path"
expect_jq '.error.message | test("did you mean /v1/jobs\\?")' "suggests /v1/jobs"
api POST /v1/jobs:validate "$(quick_job | jq '.swarm.robts = 3')"
expect_jq '.problems[] | select(.field == "swarm.robts") | .description |
  test("did you mean .robots.")' "an unknown key suggests the nearest one"
api POST /v1/jobs:validate "$(quick_job | jq '.swarm.robots = 1e30')"
expect_jq '.problems[0].description | test("must be an integer \\(digits only.*got 1e\\+30")' \
  "1e30 for an integer says why it is not one"
api POST /v1/jobs:validate "$(quick_job | jq '.evolution.population = -3')"
expect_jq '[.problems[].field] == ["evolution.population"]' \
  "a negative population is one problem (not the elite's too)"
api POST /v1/jobs '{"schema_version": 1, '
expect_error 400 INVALID_ARGUMENT "JSON cut short"
api POST /v1/jobs "$(quick_job)" -H 'Content-Type: text/plain'
expect_error 415 INVALID_ARGUMENT "a body that is not JSON (as a cross-site form sends)"
api POST /v1/jobs "$(quick_job)" -H 'Origin: http://evil.example'
expect_error 403 PERMISSION_DENIED "a POST from another origin"
# no body and no Content-Length, as curl sends an action without -d: no body (409: it has ended)
STATUS=$(curl -s -o "$TMP/body" -w '%{http_code}' -X POST --max-time 20 \
  ${TOKEN:+-H "Authorization: Bearer $TOKEN"} -H 'Content-Type: application/json' \
  "$BASE/v1/jobs/$DONE_JOB:pause")
BODY=$(cat "$TMP/body")
expect_error 409 FAILED_PRECONDITION "a POST without Content-Length is an action without a body"
head -c 2000000 /dev/zero | tr '\0' ' ' > "$TMP/big"
STATUS=$(curl -s -o "$TMP/body" -w '%{http_code}' --max-time 30 \
  ${TOKEN:+-H "Authorization: Bearer $TOKEN"} -H 'Content-Type: application/json' \
  --data-binary @"$TMP/big" "$BASE/v1/jobs")
BODY=$(cat "$TMP/body")
expect_error 413 INVALID_ARGUMENT "a 2 MB body"
expect_jq '.error.message | test("limit of [0-9]+")' "naming the limit"
headers=()
for i in $(seq 1 100); do headers+=(-H "X-Filler-$i: x"); done
api GET /healthz "" "${headers[@]}"
expect_error 431 INVALID_ARGUMENT "100 header lines"
api GET "/v1/jobs?page_size=abc"
expect_error 400 INVALID_ARGUMENT "a page_size that is not a number"
expect_jq '.error.details[0].field == "page_size"' "naming page_size"
api GET /css/../package.json --path-as-is
expect_status 404 "a path out of the served files"
host=$(printf '%s' "$BASE" | sed -E 's#^https?://([^/:]+).*#\1#')
case "$host" in
  127.*|localhost|\[::1\])
    api GET /v1/jobs "" -H 'Host: rebound.example'
    expect_error 421 INVALID_ARGUMENT "a Host that is not this server's loopback name"
    ;;
  *) echo "SKIP the Host check: $BASE is not a loopback address" ;;
esac
api GET /healthz
expect_jq '.status == "ok"' "and /healthz is ok throughout"
