#!/usr/bin/env bash
# Runs every curl command of a page's shell examples (README.md, docs/rest-api.md, ...) against a
# fresh swarmmapd, in order, as a reader would: each must answer 2xx, or the status its comment
# names ("409 here"). MIN_EXAMPLES (default 4): fewer found is a failure (a broken extraction).
#   tests/api/readme.sh PAGE.md http://127.0.0.1:PORT [TOKEN]
# The examples assume scripts/run's report job is job-000001: a stand-in is submitted first.
set -uo pipefail
readme="$1"
base="${2%/}"
token="${3:-}"
here="$(cd "$(dirname "$0")/../.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
auth=()
[ -n "$token" ] && auth=(-H "Authorization: Bearer $token")
# the stand-in for job-000001 (cancelled at once: only its id matters)
curl -s -o /dev/null "${auth[@]}" -X POST "$base/v1/jobs" -H 'Content-Type: application/json' \
  -d '{"schema_version": 1, "name": "stand-in", "arena": "environment_1",
       "evolution": {"population": 4, "elite": 1, "generations": 1},
       "evaluation": {"trials": 1, "steps": 10}, "fitness": {"name": "report_final"}}'
# every curl line inside ```sh blocks, with its continuation lines
awk '/^ *```sh/{f=1; next} /^ *```/{f=0} f' "$readme" |
  awk '{ sub(/^ +/, ""); if (cont) { line = line " " $0 } else { line = $0 }
         if (line ~ /\\$/) { sub(/\\$/, "", line); cont = 1 } else { cont = 0; print line } }' |
  grep -E '^curl ' > "$work/examples"
n=$(wc -l < "$work/examples")
[ "$n" -ge "${MIN_EXAMPLES:-4}" ] || { echo "FAIL only $n curl examples found in $readme"; exit 1; }
failures=0
while IFS= read -r example; do
  want='2[0-9][0-9]'
  if [[ "$example" =~ \(([0-9]{3})\ here ]]; then want="${BASH_REMATCH[1]}"; fi
  cmd="${example%%#*}"
  cmd="${cmd//http:\/\/127.0.0.1:8080/$base}"
  cmd="${cmd//localhost:8080/$base}"
  if [[ "$cmd" == *'$(cat token)'* ]]; then
    if [ -z "$token" ]; then echo "SKIP (needs a token) $example"; continue; fi
    printf '%s\n' "$token" > "$work/token"
    cmd="${cmd//\$(cat token)/\$(cat $work/token)}"
  fi
  status=$(cd "$here" && eval "$cmd -o '$work/body' -w '%{http_code}' --max-time 120" 2>/dev/null)
  if [[ "$status" =~ ^$want$ ]]; then
    echo "ok   $status $example"
  else
    echo "FAIL $status (expected $want) $example: $(head -c 300 "$work/body")"
    failures=$((failures + 1))
  fi
done < "$work/examples"
echo "$n examples of $(basename "$readme"), $failures failed"
[ "$failures" = 0 ]
