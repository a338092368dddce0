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

set +e
./build/sim/wmr-verdict "$out"
verdict=$?
set -e
printf '\n## Multi-process session against the in-process runner\n\n%s\n' "$same" >> "$out/verdict.md"

# Each recording must hold every cyclic sample the session published: one per plant cycle and
# topic, no seq gap, nothing lost (the recorder's and the plant's counters).
complete=yes
{
  printf '\n## Recordings\n\n| run | plant cycles | recorded sensor / command / ground truth / controller state | seq gaps | lost |\n|---|---|---|---|---|\n'
  for stats in "$out"/*/recorder.stats.json; do
    python3 - "$stats" <<'PY' || complete=no
import json, sys
import pathlib
path = pathlib.Path(sys.argv[1])
s = json.loads(path.read_text())
cycles = json.loads((path.parent / "plant.stats.json").read_text())["cycles"]
cyclic = ("wmr/sensor", "wmr/command", "wmr/ground_truth", "wmr/controller_state")
got = {t: int(s.get(f"{t}.received", 0)) for t in cyclic}
gaps = sum(int(s.get(f"{t}.seq_gaps", 0)) for t in cyclic)
lost = sum(int(s.get(f"{t}.dds_samples_lost", 0)) for t in cyclic)
print(f"| {path.parent.name} | {cycles} | {' / '.join(str(n) for n in got.values())} | {gaps} | {lost} |")
sys.exit(1 if gaps or lost or any(n != cycles for n in got.values()) else 0)
PY
  done
} >> "$out/verdict.md"
echo "recordings complete: $complete"
echo "$same"
echo "main job: recordings (*.mcap), samples, summaries, figures and verdict.md are in $out/"
[ "$verdict" -eq 0 ] && [[ "$same" == yes* ]] && [ "$complete" = yes ]
