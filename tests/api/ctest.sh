#!/usr/bin/env bash
# ctest's run of the API suite: a swarmmapd without a token, then one with a token for reads
# and writes, each on a fresh data directory and any free port; run.sh against each.
#   tests/api/ctest.sh SWARMMAPD WEB_ROOT [NODE]
# Every answer the two runs get is then checked against docs/openapi.json (with NODE:
# tests/contracts/responses.mjs, every JSON operation exercised). Then the curl examples of the
# README and of the docs' REST, operations and localisation pages (readme.sh), each on a fresh
# server, in the order a reader runs them.
set -euo pipefail
swarmmapd="$1"
web="$2"
node="${3:-}"
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

# start NAME ARGS...: sets PORT (fails if the server does not say where it listens in 30 s)
start() {
  local name="$1"
  shift
  # the log exists before the server starts: the background child opens it on its own time, and
  # a read of a file not yet made would end this script under set -e (issue 20, item 0)
  : > "$work/$name.log"
  "$swarmmapd" --port 0 --data-dir "$work/$name" --web-root "$web" --dds off --workers 2 "$@" \
    > "$work/$name.log" 2>&1 &
  pids+=($!)
  for _ in $(seq 1 300); do
    PORT=$(sed -nE 's#.*listening on http://127\.0\.0\.1:([0-9]+)/.*#\1#p' "$work/$name.log" || true)
    [ -n "$PORT" ] && return 0
    sleep 0.1
  done
  echo "ctest.sh: swarmmapd ($name) did not start:" >&2
  cat "$work/$name.log" >&2
  return 1
}

start open
export RECORD_DIR="$work/records"
# (the recordings read by Foxglove's libraries, tests/mcap)
[ -n "$node" ] && export MCAP_READER="$node $here/../mcap/read_recording.mjs"
REQUIRE_IMAGES=1 "$here/run.sh" "http://127.0.0.1:$PORT"
token="ctest-token-$RANDOM-$RANDOM-0123456789"
printf '%s\n' "$token" > "$work/token"
chmod 600 "$work/token"
start guarded --token-file "$work/token" --auth-reads
REQUIRE_IMAGES=1 "$here/run.sh" "http://127.0.0.1:$PORT" "$token"
unset RECORD_DIR
if [ -n "$node" ]; then
  REQUIRE_ALL=1 "$node" "$here/../contracts/responses.mjs" "$work/records"
fi
start readme
MIN_EXAMPLES=3 "$here/readme.sh" "$here/../../README.md" "http://127.0.0.1:$PORT"
start rest_docs
"$here/readme.sh" "$here/../../docs/rest-api.md" "http://127.0.0.1:$PORT"
start operations_docs
MIN_EXAMPLES=1 "$here/readme.sh" "$here/../../docs/operations.md" "http://127.0.0.1:$PORT"
start localisation_docs
MIN_EXAMPLES=1 "$here/readme.sh" "$here/../../docs/localisation.md" "http://127.0.0.1:$PORT"
