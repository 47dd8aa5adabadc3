#!/bin/bash
# Wall time, iterations or steps, and peak memory to the static state for each relaxation method
# on the paper's piles, from the CLI (one process per run, so that the peak resident memory is
# the run's own). Usage: [METHODS="newton fire"] [LAWS="linear hertz"] [THREADS=1]
#   [TIMEOUT=600] [SETS="relax.coarse_start=false ..."] bench/static_sizes.sh [L ...]
#   (default: 100 400 1000; SETS: more scenario overrides for every run)
# Newton runs to a residual of 1e-10 of a weight, MD and FIRE to 1e-6. Prints one line per run:
#   method law L particles converged steps_or_iterations factorisations relax_s process_s peak_MiB
# (relax_s: the relaxation as summary.json times it; process_s: the whole command, set-up and
# output files included)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
granpile=${GRANPILE:-$root/build/release/app/granpile}  # GRANPILE: another build
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
extra=()
for set in ${SETS:-}; do extra+=(--set "$set"); done
sizes=("$@")
if [ ${#sizes[@]} -eq 0 ]; then sizes=(100 400 1000); fi
for L in "${sizes[@]}"; do
  for law in ${LAWS:-linear hertz}; do
    for method in ${METHODS:-newton fire md}; do
      residual=1e-6
      if [ "$method" = newton ]; then residual=1e-10; fi
      out=$work/$method-$law-$L
      status=0
      /usr/bin/time -f "%e %M" -o "$work/time" timeout "${TIMEOUT:-600}" "$granpile" run \
        "$root/scenarios/paper/$law.toml" --threads "${THREADS:-1}" --out "$out" \
        --set pile.L="$L" --set relax.residual=$residual --set relax.method="\"$method\"" \
        "${extra[@]}" \
        >/dev/null 2>&1 || status=$?
      if [ ! -f "$out/summary.json" ]; then
        echo "$method $law $L - stopped(exit $status) - - - $(tail -1 "$work/time" 2>/dev/null || echo "- -")"
        continue
      fi
      read -r wall peak < <(tail -1 "$work/time")
      /usr/bin/python3 - "$out/summary.json" "$method" "$law" "$L" "$wall" "$peak" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
method, law, L, wall, peak = sys.argv[2:]
newton = s.get("newton") or {}
print(method, law, L, s["n_particles"], s["converged"], s["steps"],
      newton.get("factorisations", "-"), round(s["wall_seconds"], 3), wall, round(int(peak) / 1024))
PY
    done
  done
done
