#!/bin/bash
# Two builds of granpile_bench side by side: ROUNDS rounds, each running both binaries on the
# benchmarks that FILTER selects, in alternating order, so that the host's drift falls on both
# alike. Prints per benchmark the median time of each and their ratio (new / old).
# Usage: bench/compare.sh OLD_BENCH NEW_BENCH [ROUNDS=5] [FILTER=.]
set -euo pipefail
old=$1
new=$2
rounds=${3:-5}
filter=${4:-.}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for r in $(seq "$rounds"); do
  order=(old new)
  if [ $((r % 2)) -eq 0 ]; then order=(new old); fi
  for which in "${order[@]}"; do
    binary=$old
    if [ "$which" = new ]; then binary=$new; fi
    echo "round $r/$rounds: $which" >&2
    "$binary" --benchmark_filter="$filter" --benchmark_format=json >"$work/$which-$r.json" 2>/dev/null
  done
done
/usr/bin/python3 - "$work" "$rounds" <<'PY'
import json, statistics, sys
work, rounds = sys.argv[1], int(sys.argv[2])
times = {}
for which in ("old", "new"):
    for r in range(1, rounds + 1):
        for b in json.load(open(f"{work}/{which}-{r}.json"))["benchmarks"]:
            t = b.get("seconds_per_step", b["real_time"])
            times.setdefault(b["name"], {}).setdefault(which, []).append(t)
unit = {b["name"]: b["time_unit"] for b in json.load(open(f"{work}/old-1.json"))["benchmarks"]}
print(f"{'benchmark':<40} {'old':>12} {'new':>12} {'new/old':>8}")
for name, t in times.items():
    o, n = statistics.median(t["old"]), statistics.median(t["new"])
    u = "s/step" if name.startswith("gearStep") else unit[name]
    print(f"{name:<40} {o:>12.6g} {n:>12.6g} {n / o:>8.3f}  ({u}, median of {len(t['old'])})")
PY
