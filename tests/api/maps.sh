# Maps and images: the recorded map (ROS convention JSON), map.png with ETag, other images.
echo "== maps and images"
api GET "/v1/jobs/$DONE_JOB/map?generation=1"
expect_status 200 "a generation's map"
expect_jq '.convention == "ros" and .generation == 1 and (.cells | length) == .width * .height and
           (.cells | all(. >= -1 and . <= 100))' "cells in the ROS convention, width x height"
api GET "/v1/jobs/$DONE_JOB/map?generation=99"
expect_error 404 NOT_FOUND "a generation not done"
api GET "/v1/jobs/$DONE_JOB/map.png?size=256"
png="$TMP/body"  # (the image's bytes, as api leaves them)
if [ "$STATUS" = 503 ] && [ "${REQUIRE_IMAGES:-0}" != 1 ]; then
  echo "SKIP map.png: this server renders no images (503: OSMesa unavailable)"
else
  expect_status 200 "map.png"
  expect_header Content-Type 'image/png' "is a PNG"
  if [ "$(head -c 8 "$png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ]; then
    ok "with the PNG signature"
  else
    fail "map.png does not start with the PNG signature"
  fi
  etag=$(grep -i '^ETag:' "$TMP/headers" | cut -d' ' -f2- | tr -d '\r')
  code=$(curl -s -o /dev/null -w '%{http_code}' -H "If-None-Match: $etag" \
    ${TOKEN:+-H "Authorization: Bearer $TOKEN"} "$BASE/v1/jobs/$DONE_JOB/map.png?size=256")
  if [ "$code" = 304 ]; then ok "304 for its ETag"; else fail "If-None-Match gave $code"; fi
  api GET "/v1/jobs/$DONE_JOB/map.png?size=5"
  expect_error 400 INVALID_ARGUMENT "a size below the minimum"
  api GET "/v1/jobs/$DONE_JOB/fitness.png"
  expect_status 200 "the fitness plot"
  api GET "/v1/arenas/environment_1.png"
  expect_status 200 "an arena picture"
fi
api GET "/v1/arenas"
expect_jq '[.arenas[].name] | index("environment_1") != null' "the built-in arenas"
api GET "/v1/presets"
expect_jq '[.presets[].name] | index("quick") != null and index("report") != null' "the presets"
