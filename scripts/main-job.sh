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
echo "$same"
echo "main job: recordings (*.mcap), samples, summaries, figures and verdict.md are in $out/"
[ "$verdict" -eq 0 ] && [[ "$same" == yes* ]]
