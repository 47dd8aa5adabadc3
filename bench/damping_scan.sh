#!/bin/bash
# Steps to the static state (every net force below 1e-6 of a weight) against the global damping
# gamma, as multiples of the derived default, for the paper's piles: is the automatic damping
# the best? Usage: [FACTORS="0.75 1.0 1.5"] [LAWS=linear] bench/damping_scan.sh [L ...]
# (default: L = 100 400, factors 0.25 to 3, both laws); prints one line per run:
#   law L factor gamma steps converged wall_seconds
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
granpile=${GRANPILE:-$root/build/release/app/granpile}  # GRANPILE: another build
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
value() { /usr/bin/python3 -c "import json, sys; s = json.load(open(sys.argv[1])); print($2)" "$1"; }
sizes=("$@")
if [ ${#sizes[@]} -eq 0 ]; then sizes=(100 400); fi
for L in "${sizes[@]}"; do
  for law in ${LAWS:-linear hertz}; do
    # gamma_0 alone: a run that stops at once
    "$granpile" run "$root/scenarios/paper/$law.toml" --threads 1 --out "$work/default" \
      --set pile.L="$L" --set relax.max_steps=1 >/dev/null 2>&1 || true
    g0=$(value "$work/default/summary.json" "s['derived']['global_damping']")
    for f in ${FACTORS:-0.25 0.5 0.75 1.0 1.5 2.0 3.0}; do
      g=$(/usr/bin/python3 -c "print($g0 * $f)")
      "$granpile" run "$root/scenarios/paper/$law.toml" --threads 1 --out "$work/$f" \
        --set pile.L="$L" --set relax.residual=1e-6 --set relax.global_damping="$g" >/dev/null 2>&1 || true
      echo "$law $L $f $g $(value "$work/$f/summary.json" \
        "s['steps'], s['converged'], round(s['wall_seconds'], 3)" | tr -d '(),')"
    done
  done
done
