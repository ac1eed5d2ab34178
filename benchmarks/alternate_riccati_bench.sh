#!/bin/bash
# A/B timing of two riccati_bench builds against SLICOT SB02MD in each run's own process:
#   F='newton_kleinman_warm_loop$' N=8 benchmarks/alternate_riccati_bench.sh OLD/riccati_bench NEW/riccati_bench
# runs the builds alternately N times (default 8) on the benchmark filter F (default the Schur
# cold solve) and prints, per build, the median and the list of the per-run ratios
# backend / SB02MD. Alternating is what makes two builds comparable on a noisy machine.
f=${F:-schur_cold$}
for i in $(seq 1 "${N:-8}"); do
  for b in "$@"; do
    [ -x "$b" ] || { echo "not an executable: $b" >&2; exit 2; }
    "$b" --benchmark_filter="BM_Sb02md|$f" --benchmark_min_time=0.3 2>/dev/null |
      awk -v b="$b" '/BM_Sb02md/{s=$4} /BM_Backend/{c=$4} END{print b, c/s}'
  done
done | /usr/bin/python3 -c "
import sys, statistics, collections
d = collections.defaultdict(list)
for line in sys.stdin:
    b, r = line.split()
    d[b].append(float(r))
for b, v in d.items():
    print(b, 'median %.3f' % statistics.median(v), ' '.join('%.3f' % x for x in v))"
