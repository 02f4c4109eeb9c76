#!/usr/bin/env bash
# Builds the benchmark programs, runs each with --benchmark_format=json, and writes
# benchmarks/REPORT.md and its PNG plots (benchmarks/report.py, gnuplot).
# Usage: scripts/bench.sh [--quick] [BUILD_DIR]   (or OFS_BENCH_QUICK=1; BUILD defaults to build)
# Quick mode runs tiny sizes (seconds; what CI and tests/test_bench_quick use).
# OFS_BENCH_RESULTS (default benchmarks/results) and OFS_BENCH_REPORT (default
# benchmarks/REPORT.md; its plots go beside it) send a trial run elsewhere. The results folder
# also gets viewer.json, the viewer's own timings (scripts/bench_viewer.sh, where xvfb-run and
# xdotool exist; format: benchmarks/report.py).
set -euo pipefail
cd "$(dirname "$0")/.."
QUICK="${OFS_BENCH_QUICK:-0}"
BUILD="${BUILD:-build}"
for a in "$@"; do
  case "$a" in
    --quick) QUICK=1 ;;
    -h|--help) sed -n 2,9p "$0"; exit 0 ;;
    *) BUILD="$a" ;;
  esac
done
export OFS_BENCH_QUICK="$QUICK"
JOBS="${JOBS:-2}"
PROGRAMS=(bench_accuracy bench_framebuffer bench_scaling bench_latency bench_task bench_view)
[ -f benchmarks/bench_exact.cpp ] && PROGRAMS+=(bench_exact)

start=$(date +%s)
echo "== bench: configure and build ($BUILD)"
[ -f "$BUILD/CMakeCache.txt" ] || cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" -j"$JOBS" --target "${PROGRAMS[@]}"

OUT="${OFS_BENCH_RESULTS:-benchmarks/results}"
REPORT="${OFS_BENCH_REPORT:-benchmarks/REPORT.md}"
mkdir -p "$OUT" "$(dirname "$REPORT")"
for p in "${PROGRAMS[@]}"; do
  t0=$(date +%s)
  echo "== bench: $p (quick=$QUICK)"
  # Progress goes to stderr (shown); the JSON goes to a file. The microbenchmarks of the exact
  # core run 5 times and report medians (the others time whole drags, once each).
  extra=()
  [ "$p" = bench_exact ] && [ "$QUICK" = 0 ] && extra=(--benchmark_repetitions=5 --benchmark_report_aggregates_only=true)
  if ! "$BUILD/$p" "${extra[@]}" --benchmark_format=json --benchmark_out_format=json --benchmark_out="$OUT/$p.json" >/dev/null; then
    echo "bench: $p failed" >&2
    exit 1
  fi
  echo "   $p: $(( $(date +%s) - t0 )) s"
done

# The viewer's own timings under Xvfb (scripts/bench_viewer.sh), where xvfb-run and xdotool
# exist. A failure here only leaves viewer.json out, so the report says "not measured".
rm -f "$OUT/viewer.json"
if command -v xvfb-run >/dev/null && command -v xdotool >/dev/null; then
  t0=$(date +%s)
  echo "== bench: viewer (quick=$QUICK)"
  if scripts/bench_viewer.sh --out "$OUT/viewer.json" "$BUILD"; then
    echo "   viewer: $(( $(date +%s) - t0 )) s"
  else
    echo "bench: the viewer timing failed; viewer.json not written (not measured)" >&2
  fi
else
  echo "== bench: viewer skipped (xvfb-run or xdotool not installed; not measured)"
fi

echo "== bench: report"
python3 benchmarks/report.py --results "$OUT" --out "$REPORT" --plots "$(dirname "$REPORT")" \
  --elapsed "$(( $(date +%s) - start ))"
echo "== bench: done in $(( $(date +%s) - start )) s: $REPORT"
