#!/usr/bin/env bash
# swarmmap's MCAP recordings read by Foxglove's libraries (read_recording.mjs): simulate and
# replay with --mcap, each compression, a thinned recording, a localised run (/truth/poses) and a
# branch; each file's poses against the trajectories.csv of the same run, its last connected
# fraction against the run's metrics.json, and a run recorded or not gives the same trajectory.
# usage: recordings.sh SWARMMAP NODE
set -euo pipefail
swarmmap=$1
node=$2
here="$(cd "$(dirname "$0")" && pwd)"
layout="$here/../../docs/foxglove-layout.json"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
read_rec() { "$node" "$here/read_recording.mjs" "$@"; }

# simulate: R&B on, each compression; the recording must not change the run
"$swarmmap" simulate --arena environment_1 --robots 4 --controller braitenberg --steps 300 --rab on \
  --out "$out/plain" >/dev/null
for c in zstd lz4 none; do
  "$swarmmap" simulate --arena environment_1 --robots 4 --controller braitenberg --steps 300 --rab on \
    --mcap --mcap-compression "$c" --out "$out/sim_$c" >/dev/null
  read_rec "$out/sim_$c/recording.mcap" --csv "$out/sim_$c/trajectories.csv" --robots 4 --map \
    --rab --layout "$layout"
  cmp "$out/plain/trajectories.csv" "$out/sim_$c/trajectories.csv" ||
    { echo "simulate --mcap ($c) changed the trajectory" >&2; exit 1; }
done
# the chunks really are compressed as asked (the reader says which)
read_rec "$out/sim_lz4/recording.mcap" --map --rab | grep -q "(lz4)" ||
  { echo "the lz4 recording's chunks are not lz4" >&2; exit 1; }
[ "$(stat -c %s "$out/sim_zstd/recording.mcap")" -lt "$(stat -c %s "$out/sim_none/recording.mcap")" ] ||
  { echo "zstd did not make the recording smaller" >&2; exit 1; }

# the reader can fail: one flipped bit in the middle of a recording is caught
"$node" -e 'const fs = require("fs"); const b = fs.readFileSync(process.argv[1]);
  b[b.length >> 1] ^= 0x40; fs.writeFileSync(process.argv[2], b);' \
  "$out/sim_none/recording.mcap" "$out/flipped.mcap"
if read_rec "$out/flipped.mcap" --map --rab 2>/dev/null; then
  echo "a recording with a flipped bit was read as good" >&2
  exit 1
fi

# replay of a shipped genome, two seeds: the map, R&B, metrics
"$swarmmap" replay explore_map --arena heldout_office --seeds 1,2 --steps 400 --mcap \
  --out "$out/replay" >/dev/null
for s in 1 2; do
  read_rec "$out/replay/seed_$s/recording.mcap" --csv "$out/replay/seed_$s/trajectories.csv" \
    --metrics "$out/replay/seed_$s/metrics.json" --map --rab --layout "$layout"
done
# localised: the believed /poses beside /truth/poses (the CSV holds the truth); thinned x 7
"$swarmmap" replay explore_map --arena heldout_office --seeds 3 --steps 300 \
  --localisation odometry_rab --mcap --mcap-every 7 --out "$out/loc" >/dev/null
read_rec "$out/loc/seed_3/recording.mcap" --csv "$out/loc/seed_3/trajectories.csv" \
  --metrics "$out/loc/seed_3/metrics.json" --map --rab --truth --every 7 --layout "$layout"
# a branch's recording (from its step on)
"$swarmmap" replay explore_map --arena heldout_office --seeds 1 --steps 200 --from-step 120 \
  --then frontier --mcap --out "$out/branch" >/dev/null
read_rec "$out/branch/seed_1/branch_1/recording.mcap" --map --rab
# what a recording is not: bad options are refused, naming the flag (exit 2)
set +e
"$swarmmap" simulate --arena environment_1 --controller random --mcap --mcap-compression gzip \
  --out "$out/bad" 2>"$out/err"; rc=$?
set -e
[ $rc -eq 2 ] && grep -q -- "--mcap-compression" "$out/err" ||
  { echo "a bad --mcap-compression was not refused with exit 2" >&2; exit 1; }
set +e
"$swarmmap" simulate --arena environment_1 --controller random --mcap-every 3 --out "$out/bad" \
  2>"$out/err"; rc=$?
set -e
[ $rc -eq 2 ] && grep -q -- "needs --mcap" "$out/err" ||
  { echo "--mcap-every without --mcap was not refused" >&2; exit 1; }
echo "recordings: ok"
