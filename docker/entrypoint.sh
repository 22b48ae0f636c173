#!/bin/sh
# The image's entry point: swarmmapd on all of the container's interfaces, which it refuses
# without a token. Give one with SWARMMAP_TOKEN_FILE (e.g. a mounted secret); otherwise the first
# start makes one in the data volume (/data/token, mode 600) and prints it once.
set -eu
token_file="${SWARMMAP_TOKEN_FILE:-/data/token}"
if [ ! -s "$token_file" ]; then
  if [ -n "${SWARMMAP_TOKEN_FILE:-}" ]; then
    echo "swarmmap: SWARMMAP_TOKEN_FILE=$token_file is missing or empty" >&2
    exit 2
  fi
  umask 077
  # 32 random bytes as URL-safe base64 (43 characters)
  head -c 32 /dev/urandom | base64 | tr '+/' '-_' | tr -d '=\n' > "$token_file"
  echo "swarmmap: made an API token in $token_file: $(cat "$token_file")"
  echo "swarmmap: send it as 'Authorization: Bearer TOKEN'; the dashboard asks for it once"
fi
exec /usr/local/bin/swarmmapd --bind 0.0.0.0 --port 8080 --data-dir /data \
  --web-root /usr/share/swarmmap/web --token-file "$token_file" "$@"
