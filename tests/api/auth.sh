# Authentication: what the server needs (GET /v1/auth) and that it holds to it.
echo "== auth"
TOKEN= api GET /v1/auth
expect_status 200 "GET /v1/auth needs no token"
writes=$(jqr .token_required.writes)
reads=$(jqr .token_required.reads)
if [ -z "$TOKEN" ]; then
  if [ "$writes" = true ]; then
    fail "the server wants a token: give it (run.sh URL TOKEN)"
    exit 1  # (the rest would only fail the same way)
  else
    ok "no token configured: writes need same-origin JSON only"
    echo "SKIP the token checks (this server has no token)"
  fi
  return 0 2>/dev/null || true
fi
if [ "$writes" != true ]; then fail "a token was given but the server asks for none"; fi
api GET /v1/auth
expect_jq '.authenticated == true' "the token given is the server's"
TOKEN= api POST /v1/jobs "$(quick_job)"
expect_error 401 UNAUTHENTICATED "a submission without the token"
expect_header WWW-Authenticate 'Bearer realm="swarmmapd"' "with WWW-Authenticate"
TOKEN="$TOKEN-wrong" api POST /v1/jobs "$(quick_job)"
expect_error 401 UNAUTHENTICATED "with a wrong token"
expect_header WWW-Authenticate '.*error="invalid_token"' "said to be invalid"
# the scheme is case-insensitive (RFC 7235)
TOKEN= api GET /v1/auth "" -H "Authorization: bearer $TOKEN"
expect_jq '.authenticated == true' "'bearer' in lower case is the same scheme"
TOKEN= api GET /v1/auth "" -H "Authorization: BEARER   $TOKEN"
expect_jq '.authenticated == true' "and in upper case, with more than one space"
TOKEN= api GET /v1/auth "" -H "Authorization: Basic $TOKEN"
expect_jq '.authenticated == false' "another scheme is not it"
TOKEN= api POST "/v1/jobs?access_token=$TOKEN" "$(quick_job)"
expect_error 401 UNAUTHENTICATED "the token in the query, for a write"
if [ "$reads" = true ]; then
  TOKEN= api GET /v1/jobs
  expect_error 401 UNAUTHENTICATED "reading without the token"
  TOKEN= api GET "/v1/jobs?access_token=$TOKEN"
  expect_status 200 "reading with access_token (event streams, images)"
else
  TOKEN= api GET /v1/jobs
  expect_status 200 "reads are open (auth.reads is off)"
fi
TOKEN= api GET /healthz
expect_status 200 "/healthz never needs it"
