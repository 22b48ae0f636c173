# Event streams (Server-Sent Events): a job's generations and states, resumed with
# Last-Event-ID; the job list.
echo "== events"
sse() {  # sse PATH SECONDS [extra curl arguments]: the stream's text until it ends or the time
  local path="$1" secs="$2"
  shift 2
  curl -s -N --max-time "$secs" ${TOKEN:+-H "Authorization: Bearer $TOKEN"} "$@" "$BASE$path" \
    || true
}
stream=$(sse "/v1/jobs/$DONE_JOB/events" 30)
n=$(grep -c '^event: generation' <<<"$stream")
if [ "$n" = 3 ]; then ok "a finished job's stream: its 3 generations"; else fail "got $n generation events"; fi
if grep -q '^id: 2$' <<<"$stream"; then ok "each with its id"; else fail "no 'id: 2'"; fi
if grep -q '^event: end' <<<"$stream"; then ok "then end (and the stream closes)"
else fail "no end event in: ${stream:0:300}"; fi
states=$(grep '^event: state' -A1 <<<"$stream")
if grep -q '"state":"SUCCEEDED"' <<<"$states"; then
  ok "a state event with the job"
else
  fail "no SUCCEEDED state event"
fi
resumed=$(sse "/v1/jobs/$DONE_JOB/events" 30 -H 'Last-Event-ID: 1')
n=$(grep -c '^event: generation' <<<"$resumed")
if [ "$n" = 1 ] && grep -q '^id: 2$' <<<"$resumed"; then
  ok "Last-Event-ID: 1 resumes at generation 2"
else
  fail "after Last-Event-ID 1: $n generation events"
fi
list=$(sse "/v1/events?page_size=5" 3)
if grep -q '^event: jobs' <<<"$list"; then ok "the job list stream"
else fail "no jobs event in /v1/events: ${list:0:200}"; fi
api GET /v1/jobs/job-999999/events
expect_error 404 NOT_FOUND "the stream of no job"
