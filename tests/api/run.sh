#!/usr/bin/env bash
# The API test suite against a running swarmmapd: curl and jq, one script per resource.
#   tests/api/run.sh http://127.0.0.1:8080 [TOKEN]
# It submits and deletes a few small jobs and replays. Exit 0 when every check passed; each check
# prints "ok" or "FAIL"; "SKIP" lines say what this server cannot be asked (and why): without a
# token the token checks, without a renderer the images (REQUIRE_IMAGES=1 makes that a failure).
set -uo pipefail
if [ $# -lt 1 ] || [ $# -gt 2 ]; then
  echo "usage: tests/api/run.sh URL [TOKEN]" >&2
  exit 2
fi
for tool in curl jq; do
  command -v "$tool" >/dev/null || { echo "run.sh: $tool is needed" >&2; exit 2; }
done
BASE="${1%/}"
TOKEN="${2:-}"
here="$(cd "$(dirname "$0")" && pwd)"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
FAILURES=0
CHECKS=0
source "$here/lib.sh"
api GET /healthz
if [ "$STATUS" != 200 ]; then
  echo "run.sh: $BASE/healthz answers $STATUS: is swarmmapd running there?" >&2
  exit 1
fi
out="$TMP/log"
for part in auth jobs generations genomes archive maps events replays errors contracts; do
  source "$here/$part.sh"
done 2>&1 | tee "$out"
# clean-up: the job the scripts shared (the others delete what they made)
done_job=$(sed -nE 's/^DONE_JOB=(job-[0-9]+)$/\1/p' "$out")
if [ -n "$done_job" ]; then
  api DELETE "/v1/jobs/$done_job"
  if [ "$STATUS" = 200 ]; then echo "ok   DELETE $done_job (clean-up)" | tee -a "$out"
  else echo "FAIL DELETE $done_job (clean-up): $STATUS $BODY" | tee -a "$out"; fi
fi
# (the loop ran in a subshell because of the pipe: count from its output)
checks=$(grep -cE '^(ok|FAIL) ' "$out")
failures=$(grep -c '^FAIL ' "$out")
skips=$(grep -c '^SKIP ' "$out")
echo "$checks checks, $failures failed, $skips skipped"
[ "$failures" = 0 ]
