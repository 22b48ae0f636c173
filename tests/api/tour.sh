#!/usr/bin/env bash
# The README's five-minute tour as a reader runs it: every command line of the ```sh blocks of
# its "A five-minute tour" section (curl and build/swarmmap alike), in order, against a fresh
# swarmmapd with DDS on (the built-in loopback configuration), from a folder of the reader's own
# (runs/ is written there; configs/ and build/ are links). Each must exit 0, a curl line answer
# 2xx. The tour's server is scripts/run's: a stand-in for its report job is job-000001.
#   tests/api/tour.sh SWARMMAPD_BUILD_DIR README.md
set -uo pipefail
build="$(cd "$1" && pwd)"
readme="$2"
repo="$(cd "$(dirname "$0")/../.." && pwd)"
work="$(mktemp -d)"
pid=""
cleanup() {
  [ -n "$pid" ] && kill "$pid" 2>/dev/null
  wait 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
mkdir -p "$work/reader"
ln -s "$repo/configs" "$work/reader/configs"
ln -s "$build" "$work/reader/build"
: > "$work/server.log"
"$build/swarmmapd" --port 0 --data-dir "$work/data" --web-root "$repo/web" --workers 2 \
  > "$work/server.log" 2>&1 &
pid=$!
port=""
for _ in $(seq 1 300); do
  port=$(sed -nE 's#.*listening on http://127\.0\.0\.1:([0-9]+)/.*#\1#p' "$work/server.log")
  [ -n "$port" ] && break
  sleep 0.1
done
[ -n "$port" ] || { echo "FAIL swarmmapd did not start:"; cat "$work/server.log"; exit 1; }
base="http://127.0.0.1:$port"
curl -s -o /dev/null -X POST "$base/v1/jobs" -H 'Content-Type: application/json' \
  -d '{"schema_version": 1, "name": "stand-in", "arena": "environment_1",
       "evolution": {"population": 4, "elite": 1, "generations": 1},
       "evaluation": {"trials": 1, "steps": 10}, "fitness": {"name": "report_final"}}'
# the tour's command lines, continuation lines joined, comments dropped
awk '/^## A five-minute tour/{t=1; next} /^## /{t=0} t' "$readme" |
  awk '/^ *```sh/{f=1; next} /^ *```/{f=0} f' |
  awk '{ sub(/^ +/, ""); if (cont) { line = line " " $0 } else { line = $0 }
         if (line ~ /\\$/) { sub(/\\$/, "", line); cont = 1 } else { cont = 0; print line } }' |
  grep -vE '^(#|$)' > "$work/lines"
n=$(wc -l < "$work/lines")
[ "$n" -ge 8 ] || { echo "FAIL only $n command lines found in the tour of $readme"; exit 1; }
failures=0
while IFS= read -r line; do
  cmd="${line%%  #*}"
  cmd="${cmd//http:\/\/127.0.0.1:8080/$base}"
  cmd="${cmd//localhost:8080/$base}"
  start=$(date +%s%N)
  if [[ "$cmd" == curl* ]]; then
    status=$(cd "$work/reader" && eval "$cmd -w '%{http_code}' --max-time 300" 2>"$work/err" |
             tail -c 3)
    ok=0; [[ "$status" =~ ^2[0-9][0-9]$ ]] && ok=1
  else
    (cd "$work/reader" && timeout 600 bash -c "$cmd" > "$work/out" 2>"$work/err")
    status=$?
    ok=0; [ "$status" = 0 ] && ok=1
  fi
  took_ms=$((($(date +%s%N) - start) / 1000000))
  if [ "$ok" = 1 ]; then
    printf 'ok   %-4s %7d ms %s\n' "$status" "$took_ms" "$line"
  else
    printf 'FAIL %-4s %7d ms %s: %s\n' "$status" "$took_ms" "$line" "$(tail -c 400 "$work/err")"
    failures=$((failures + 1))
  fi
done < "$work/lines"
# what the tour says it leaves behind
for f in runs/best.json runs/replay; do
  [ -e "$work/reader/$f" ] || { echo "FAIL the tour left no $f"; failures=$((failures + 1)); }
done
echo "$n tour lines of $(basename "$readme"), $failures failed"
[ "$failures" = 0 ]
