#!/usr/bin/env bash
# The main job: the paper's scenarios, with their samples, figures and a verdict on the paper's
# claims, in out/main/. Run scripts/install-deps.sh first on a fresh machine.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh

out=${WMR_OUT:-out/main}
rm -rf "$out"
mkdir -p "$out"
for scenario in paper-controllable-sat paper-controllable-sgn paper-fixed-sat fixed-e2-sat \
                paper-controllable-sat-potentiometer; do
  ./build/sim/wmr-sim "scenarios/$scenario.yaml" --out "$out/$scenario"
  gnuplot -e "dir='$out/$scenario'; title='$scenario'" tools/plot/plot_samples.gp
done
./build/sim/wmr-verdict "$out"
echo "main job: figures, samples, summaries and verdict.md are in $out/"
