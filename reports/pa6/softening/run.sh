#!/usr/bin/env bash
# The quick presets' softened modulus (E = 3.4e8 Pa, 10x below PA6's 3.4e9 Pa) against the full
# modulus, at two design points of the PA6 campaign (reports/pa6/calibration/cache holds the
# softened runs, same seeds 1 and 2): P1 near where the uniaxial readouts match (the heap builds a
# column there), P2 near where the angle of repose matches (the uniaxial bed has no plateau there).
# Each series is `tabor run --seeds 2` with the material's modulus at 3.4e9 Pa; only the
# summaries are kept. Render the comparison with summarise.py. Usage: reports/pa6/softening/run.sh [TABOR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
tabor=${1:-$root/build/cli/tabor}
p1=(--set interactions.0.edem_interfacial_energy_j_m2=0.0042169650342858246 --set interactions.0.rolling_friction=0.23713737056616568)
p2=(--set interactions.0.edem_interfacial_energy_j_m2=0.0064938163157621165 --set interactions.0.rolling_friction=2.0535250264571469e-05)
stiff=(--set materials.0.youngs_modulus_pa=3.4e9 --set run.seed=1 --seeds 2 --quiet --threads 1)
series() {  # NAME PRESET ARGS...
  local name=$1 preset=$2; shift 2
  [ -f "$here/$name/summary.json" ] && return 0
  "$tabor" run "$root/examples/$preset/quick.toml" "$@" "${stiff[@]}" --out "$here/$name.work"
  mkdir -p "$here/$name"
  cp "$here/$name.work/summary.json" "$here/$name/"
  for s in "$here/$name.work"/seed_*; do mkdir -p "$here/$name/$(basename "$s")"; cp "$s/summary.json" "$here/$name/$(basename "$s")/"; done
  rm -rf "$here/$name.work"
}
series p1_uniaxial_988pa uniaxial "${p1[@]}"
series p1_uniaxial_1500pa uniaxial "${p1[@]}" --set stages.0.stop.0.above_pa=1500.0 --set stages.3.stop.1.above_pa=1500.0
series p2_heap heap "${p2[@]}"
