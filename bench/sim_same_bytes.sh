#!/usr/bin/env bash
# Checks that two wmr-sim / wmr-sweep builds write the same bytes: every shipped scenario (plain,
# with a --set and with a --change) and every shipped sweep on 1 and 2 threads. Run it after a
# change meant to make them faster and not different (issue 15's speed work).
#
#   bench/sim_same_bytes.sh OLD_BUILD NEW_BUILD     e.g. /tmp/main-build build
#
# Exit 0 when every file matches, 1 with the differing files listed.
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ $# -ne 2 ]]; then
  echo "usage: $0 OLD_BUILD NEW_BUILD (each a build tree with sim/wmr-sim and sim/wmr-sweep)" >&2
  exit 2
fi
old=$1
new=$2
for b in "$old" "$new"; do
  for exe in sim/wmr-sim sim/wmr-sweep; do
    [[ -x $b/$exe ]] || { echo "$0: $b/$exe is missing" >&2; exit 2; }
  done
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# summary.json names its wall time and speed; everything else in it must match.
strip_times() { python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
for k in ("wall_time_s", "speed_vs_real_time"): j.get("runner", {}).pop(k, None)
print(json.dumps(j, sort_keys=True))' "$1"; }

failed=0
compare() {  # compare LABEL FILE_OLD FILE_NEW
  local same
  if [[ $2 == *summary.json ]]; then
    [[ "$(strip_times "$2")" == "$(strip_times "$3")" ]] && same=1 || same=0
  elif [[ $2 == *sweep.json ]]; then
    # sweep.json carries wall times too (per run and total): compare without them.
    same=$(python3 -c '
import json, sys
def strip(o):
    if isinstance(o, dict): return {k: strip(v) for k, v in o.items() if "wall" not in k and "per_s" not in k}
    if isinstance(o, list): return [strip(v) for v in o]
    return o
a, b = (strip(json.load(open(p))) for p in sys.argv[1:3])
print(1 if a == b else 0)' "$2" "$3")
  else
    cmp -s "$2" "$3" && same=1 || same=0
  fi
  if [[ $same == 1 ]]; then
    echo "same  $1"
  else
    echo "DIFF  $1" >&2
    failed=1
  fi
}

run_sim() {  # run_sim LABEL ARGS...
  local label=$1
  shift
  for side in old new; do
    local b=$old
    [[ $side == new ]] && b=$new
    "$b/sim/wmr-sim" -q --out "$work/$side/$label" "$@"
  done
  for f in samples.csv summary.json; do
    compare "$label/$f" "$work/old/$label/$f" "$work/new/$label/$f"
  done
}

for s in scenarios/*.yaml; do
  name=$(basename "$s" .yaml)
  run_sim "$name" "$s"
  run_sim "$name+set" "$s" --set controller.gains.k1=0.9 --set disturbance.seed=7
  run_sim "$name+change" "$s" --change 3000:controller.boundary_layer=0.05 --change 9000:controller.gains.k3=2.5
done

for w in sweeps/*.yaml; do
  name=$(basename "$w" .yaml)
  for threads in 1 2; do
    for side in old new; do
      b=$old
      [[ $side == new ]] && b=$new
      "$b/sim/wmr-sweep" -q --no-plot --threads "$threads" --out "$work/$side/$name-$threads" "$w"
    done
    for f in "$work/old/$name-$threads"/*; do
      compare "$name-$threads/$(basename "$f")" "$f" "$work/new/$name-$threads/$(basename "$f")"
    done
  done
done

if [[ $failed != 0 ]]; then
  echo "$0: the two builds write different bytes" >&2
  exit 1
fi
echo "$0: every output of $new matches $old"
