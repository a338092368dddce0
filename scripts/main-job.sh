#!/usr/bin/env bash
# The main job: the paper's scenarios as multi-process SIL sessions over DDS (wmr-plant and
# wmr-controller as separate processes, loopback only, lockstep), each recorded to MCAP, with
# the paper's figures drawn from the recordings and a verdict on the paper's claims, in
# out/main/. Run scripts/install-deps.sh first on a fresh machine.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh

out=${WMR_OUT:-out/main}
domain=${WMR_DOMAIN:-42}
rm -rf "$out"
mkdir -p "$out"
for run in paper-controllable-sat paper-controllable-sgn paper-fixed-sat fixed-e2-sat \
           paper-controllable-sat-potentiometer; do
  echo "== $run: wmr-plant + wmr-controller + wmr-record over DDS (lockstep, domain $domain)"
  ./build/launcher/wmr-hil run "sessions/$run-lockstep.yaml" --out "$out/$run" --domain "$domain" --quiet
  # The figures come from the recording, not from the launcher's table.
  ./build/recorder/wmr-plot "$out/$run/$run-lockstep.mcap" --out "$out/$run/figures"
done

# The DDS session must reproduce the in-process runner bit for bit.
./build/sim/wmr-sim scenarios/paper-controllable-sat.yaml --out "$out/in-process/paper-controllable-sat" -q
if cmp -s "$out/in-process/paper-controllable-sat/samples.csv" "$out/paper-controllable-sat/samples.csv"; then
  same="yes: samples.csv of the lockstep DDS session and of wmr-sim are byte-identical"
else
  same="NO: the lockstep DDS session differs from wmr-sim"
fi

# Claim (ii), the sensitivity to the gains: the paired random gain sweeps of both torches (and
# the paper's fixed law as printed), in-process on every core, and the heat-map grids
# (sim/README.md, "Sensitivity"). wmr-verdict reads $out/sweeps/*/sweep.json.
for sweep in controllable-random fixed-e2-random paper-fixed-random controllable-k3-k22 \
             fixed-e2-k3-k4; do
  echo "== sweep $sweep (in-process, every core)"
  ./build/sim/wmr-sweep "sweeps/$sweep.yaml" --out "$out/sweeps/$sweep"
done

set +e
./build/sim/wmr-verdict "$out"
verdict=$?
set -e
printf '\n## Multi-process session against the in-process runner\n\n%s\n' "$same" >> "$out/verdict.md"

# Each recording must hold every cyclic sample the session published: one per plant cycle and
# topic, seq 0..N-1 once each, counted IN THE FILE by the independent MCAP reader
# (tests/mcap-js/verify.mjs --seq, @mcap/core: no code shared with the recorder), and the
# recorder must report no queue overflow and no DDS loss.
bash tests/mcap-js/setup.sh >/dev/null
complete=yes
{
  printf '\n## Recordings (counted in the files by @mcap/core)\n\n| run | plant cycles | sensor / command / ground truth / controller state in the file | duplicates | recorder: queue overflows, DDS lost |\n|---|---|---|---|---|\n'
  for stats in "$out"/*/recorder.stats.json; do
    run_dir=$(dirname "$stats")
    mcap=$(ls "$run_dir"/*.mcap | head -1)
    node tests/mcap-js/verify.mjs --seq "$mcap" >"$run_dir/verify.json" || { complete=no; continue; }
    python3 - "$stats" "$run_dir/verify.json" <<'PY' || complete=no
import json, sys
import pathlib
path = pathlib.Path(sys.argv[1])
s = json.loads(path.read_text())
v = json.loads(pathlib.Path(sys.argv[2]).read_text())
cycles = json.loads((path.parent / "plant.stats.json").read_text())["cycles"]
cyclic = ("wmr/sensor", "wmr/command", "wmr/ground_truth", "wmr/controller_state")
seqs = {t: v["seq_per_topic"].get(t, {"messages": 0, "distinct": 0, "min": -1, "max": -1,
                                        "duplicates": 0}) for t in cyclic}
ok = v["complete"] and all(q["messages"] == cycles and q["distinct"] == cycles and q["min"] == 0
                           and q["max"] == cycles - 1 for q in seqs.values())
dups = sum(q["duplicates"] for q in seqs.values())
overflows = int(s.get("total.queue_overflows", 0))
lost = sum(int(s.get(f"{t}.dds_samples_lost", 0)) for t in cyclic)
print(f"| {path.parent.name} | {cycles} | {' / '.join(str(q['distinct']) for q in seqs.values())}"
      f" | {dups} | {overflows}, {lost} |")
sys.exit(0 if ok and not dups and not overflows and not lost else 1)
PY
  done
} >> "$out/verdict.md"
echo "recordings complete: $complete"
echo "$same"
echo "main job: recordings (*.mcap), samples, summaries, figures and verdict.md are in $out/"
[ "$verdict" -eq 0 ] && [[ "$same" == yes* ]] && [ "$complete" = yes ]
