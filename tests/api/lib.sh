# Helpers for the API test scripts (sourced by run.sh): calls with curl, checks with jq.
# Each check prints "ok" or "FAIL" with what it checked; run.sh counts the failures.

: "${BASE:?BASE, the URL of the server, must be set}"
TOKEN="${TOKEN:-}"
TMP="${TMP:-$(mktemp -d)}"
FAILURES="${FAILURES:-0}"
CHECKS="${CHECKS:-0}"

# api METHOD PATH [BODY] [extra curl arguments...]: sets STATUS, BODY (the text), HEADERS (file)
api() {
  local method="$1" path="$2" body="${3:-}"
  shift 3 2>/dev/null || shift $#
  local args=(-s -o "$TMP/body" -D "$TMP/headers" -w '%{http_code}' -X "$method"
              --max-time 60 "$@")
  [ -n "$TOKEN" ] && args+=(-H "Authorization: Bearer $TOKEN")
  if [ "$method" = POST ] || [ "$method" = PUT ] || [ "$method" = PATCH ]; then
    args+=(-H 'Content-Type: application/json' --data-binary "${body}")
  fi
  STATUS=$(curl "${args[@]}" "$BASE$path" || echo 000)
  BODY=$(tr -d '\0' < "$TMP/body")  # (text; an image's bytes are checked from the file)
  HEADERS="$TMP/headers"
  record "$method" "$path"
}

# With RECORD_DIR set, every answer is kept there (N.body, and a line of N.meta: method, path,
# status, content type) for tests/contracts/responses.mjs to check against the OpenAPI document.
record() {
  [ -n "${RECORD_DIR:-}" ] || return 0
  mkdir -p "$RECORD_DIR"
  local n
  n=$(find "$RECORD_DIR" -name '*.meta' | wc -l)
  n=$(printf '%05d-%s' "$n" "$$")
  cp "$TMP/body" "$RECORD_DIR/$n.body" 2>/dev/null || : > "$RECORD_DIR/$n.body"
  local type
  type=$(grep -i '^content-type:' "$HEADERS" 2>/dev/null | tail -1 | cut -d' ' -f2- | tr -d '\r')
  jq -cn --arg m "$1" --arg p "$2" --arg s "$STATUS" --arg t "$type" \
    '{method: $m, path: $p, status: ($s | tonumber), content_type: $t}' > "$RECORD_DIR/$n.meta"
}

ok() { CHECKS=$((CHECKS + 1)); echo "ok   $*"; }
fail() { CHECKS=$((CHECKS + 1)); FAILURES=$((FAILURES + 1)); echo "FAIL $*"; }

# expect_status CODE WHAT
expect_status() {
  if [ "$STATUS" = "$1" ]; then ok "$2 ($1)"; else fail "$2: expected $1, got $STATUS: ${BODY:0:300}"; fi
}

# expect_jq FILTER WHAT: the filter (jq -e) holds on BODY
expect_jq() {
  if printf '%s' "$BODY" | jq -e "$1" >/dev/null 2>&1; then ok "$2"
  else fail "$2: jq '$1' does not hold on ${BODY:0:300}"; fi
}

# expect_error CODE STATUS_NAME WHAT: an AIP-193 error body
expect_error() {
  expect_status "$1" "$3"
  expect_jq ".error.code == $1 and .error.status == \"$2\" and (.error.message | length > 0)" \
    "$3: an error body ($2)"
}

# expect_header NAME PATTERN WHAT
expect_header() {
  if grep -iE "^$1: $2" "$HEADERS" >/dev/null; then ok "$3"
  else fail "$3: no header '$1: $2' in $(tr '\r\n' '  ' < "$HEADERS")"; fi
}

jqr() { printf '%s' "$BODY" | jq -r "$1"; }

# expect_mcap WHAT [READER OPTIONS...]: the body is an MCAP file (its magic at both ends); with
# MCAP_READER set (ctest: node tests/mcap/read_recording.mjs) Foxglove's libraries read it whole
expect_mcap() {
  local what="$1"
  shift
  local magic
  magic=$(head -c 8 "$TMP/body" | od -An -tx1 | tr -d ' \n')
  if [ "$magic" = 894d434150300d0a ] && [ "$(tail -c 8 "$TMP/body" | od -An -tx1 | tr -d ' \n')" = "$magic" ]; then
    ok "$what: an MCAP file"
  else fail "$what: not an MCAP file (starts $magic)"; fi
  if [ -n "${MCAP_READER:-}" ]; then
    cp "$TMP/body" "$TMP/recording.mcap"
    local said
    if said=$($MCAP_READER "$TMP/recording.mcap" "$@" 2>&1); then ok "$what: ${said#*: }"
    else fail "$what: $said"; fi
  fi
}

# wait_until PATH FILTER SECONDS WHAT: GET PATH until the filter holds (fails the check at the
# deadline)
wait_until() {
  local deadline=$((SECONDS + $3))
  while [ $SECONDS -lt $deadline ]; do
    api GET "$1"
    if [ "$STATUS" = 200 ] && printf '%s' "$BODY" | jq -e "$2" >/dev/null 2>&1; then
      ok "$4"; return 0
    fi
    sleep 0.2
  done
  fail "$4: '$2' did not hold within $3 s; last: ${BODY:0:300}"
  return 1
}

# A job small enough to finish in seconds on any machine.
quick_job() {
  local name="${1:-api-test}" generations="${2:-3}"
  cat <<JSON
{"schema_version": 1, "name": "$name", "seed": 7, "arena": "environment_1",
 "swarm": {"robots": 3}, "sensors": {"rab": {"enabled": true, "range_m": 0.6}},
 "evolution": {"population": 8, "elite": 2, "generations": $generations},
 "evaluation": {"trials": 1, "steps": 150}, "fitness": {"name": "report_final"}}
JSON
}
