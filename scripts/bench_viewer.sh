#!/usr/bin/env bash
# Times ofs-viewer with its own timings (--timings, src/viewer/timings.h) under Xvfb (issue 12
# item 3): the shared ToyCar model (about 109k triangles) at 1200x760. The viewer draws idle
# frames for a few seconds, then a press on a part (the first pixel, from the window's centre
# outwards, whose press selects one), a drag in small xdotool moves for about 3 s, the release,
# and Ctrl+Q (then D: quit without saving). The viewer writes its JSON when it exits; this
# script checks it and copies it to OUT (format: benchmarks/report.py, viewer.json).
# Usage: scripts/bench_viewer.sh [--quick] [--out FILE] [BUILD_DIR]
#   (or OFS_BENCH_QUICK=1: 1 s idle, 1 s drag; BUILD_DIR defaults to $BUILD or build;
#    OUT defaults to benchmarks/results/viewer.json)
# Settings: OFS_BENCH_VIEWER_SCENE (default ../shared/data/gltf/ToyCar/glTF/ToyCar.gltf),
# OFS_BENCH_VIEWER_SIZE (default 1200x760). Needs xvfb-run and xdotool.
# Exit 0 with OUT written; otherwise 1, with OUT removed and the viewer's output shown.
set -euo pipefail
cd "$(dirname "$0")/.."
QUICK="${OFS_BENCH_QUICK:-0}"
BUILD="${BUILD:-build}"
OUTFILE="benchmarks/results/viewer.json"
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) QUICK=1 ;;
    --out) OUTFILE="$2"; shift ;;
    -h|--help) sed -n 2,13p "$0"; exit 0 ;;
    *) BUILD="$1" ;;
  esac
  shift
done
SCENE="${OFS_BENCH_VIEWER_SCENE:-../shared/data/gltf/ToyCar/glTF/ToyCar.gltf}"
SIZE="${OFS_BENCH_VIEWER_SIZE:-1200x760}"
W="${SIZE%x*}" H="${SIZE#*x}"
if [ "$QUICK" = 1 ]; then IDLE=1 DRAG=1 SETTLE=0.5; else IDLE=4 DRAG=3 SETTLE=1; fi

rm -f "$OUTFILE"
for t in xvfb-run xdotool python3; do
  command -v "$t" >/dev/null || { echo "bench_viewer: $t not installed" >&2; exit 1; }
done
case "$SCENE" in builtin:*) ;; *) [ -f "$SCENE" ] || { echo "bench_viewer: no scene $SCENE" >&2; exit 1; } ;; esac
[ -f "$BUILD/CMakeCache.txt" ] || cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" -j"${JOBS:-2}" --target ofs-viewer >/dev/null
VIEWER="$(cd "$BUILD" && pwd)/ofs-viewer"
case "$SCENE" in builtin:*) ;; *) SCENE="$(cd "$(dirname "$SCENE")" && pwd)/$(basename "$SCENE")" ;; esac

WORK="$(mktemp -d "${TMPDIR:-/tmp}/ofs-bench-viewer.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
# The drag's path: small steps (at most 4 px) on a loop 80 px wide from the press point.
awk 'BEGIN { for (k = 1; k <= 5000; ++k) { a = 6.283185307 * k / 60;
  printf "%d %d\n", 40 * sin(a), 20 * (1 - cos(a)) } }' > "$WORK/path.txt"

cat > "$WORK/session.sh" <<EOF
cd '$WORK'
'$VIEWER' '$SCENE' --size $SIZE --timings '$WORK/viewer.json' > out.txt 2> err.txt &
P=\$!
# wait_for PATTERN SECONDS: the pattern in the viewer's output (false if it exited first)
wait_for() {
  for i in \$(seq \$(( \$2 * 20 ))); do
    grep -q -- "\$1" out.txt err.txt && return 0
    kill -0 \$P 2>/dev/null || return 1
    sleep 0.05
  done
  return 1
}
wait_for 'ofs-viewer: ready' 300 || { echo "bench_viewer: the viewer did not get ready" >> err.txt; kill \$P; wait \$P; exit 1; }
sleep $IDLE
grabbed=""
for off in "0 0" "0 40" "0 -40" "60 0" "-60 0" "0 90" "0 -90" "120 0" "-120 0" "120 60" "-120 60" "120 -60" "-120 -60"; do
  set -- \$off
  x=\$(( $W / 2 + \$1 )) y=\$(( $H / 2 + \$2 ))
  xdotool mousemove \$x \$y; sleep 0.3; xdotool mousedown 1
  if wait_for "ofs-viewer: selected '" 2; then grabbed="\$x \$y"; break; fi
  xdotool mouseup 1; sleep 0.2
done
[ -n "\$grabbed" ] || { echo "bench_viewer: no press selected a part" >> err.txt; }
if [ -n "\$grabbed" ]; then
  set -- \$grabbed
  x0=\$1 y0=\$2
  sleep $SETTLE  # the grab (its time is the viewer's grab_ms)
  end=\$(( \${EPOCHREALTIME/./} + $DRAG * 1000000 ))
  while read -r dx dy; do
    [ \${EPOCHREALTIME/./} -lt \$end ] || break
    xdotool mousemove \$(( x0 + dx )) \$(( y0 + dy )); sleep 0.02
  done < path.txt
  sleep 0.3; xdotool mouseup 1
  wait_for 'ofs-viewer: moved part' 120 || true  # the viewer may still be stepping queued moves
fi
sleep 0.5
for i in 1 2 3; do
  kill -0 \$P 2>/dev/null || break
  xdotool key ctrl+q; sleep 0.7
  kill -0 \$P 2>/dev/null || break
  xdotool key d  # the unsaved-changes question: quit without saving
  for k in \$(seq 100); do kill -0 \$P 2>/dev/null || break; sleep 0.1; done
done
kill \$P 2>/dev/null && echo "bench_viewer: the viewer did not quit" >> err.txt
wait \$P; echo \$? > status.txt
EOF

LOAD_BEFORE="$(cut -d' ' -f1 /proc/loadavg)"
status=0
timeout 600 xvfb-run -a -s "-screen 0 $((W + 80))x$((H + 40))x24" bash "$WORK/session.sh" > "$WORK/xvfb.txt" 2>&1 || status=$?
show() { for f in out.txt err.txt xvfb.txt; do [ -s "$WORK/$f" ] && sed "s/^/  $f: /" "$WORK/$f" >&2; done; return 0; }
vstatus="$(cat "$WORK/status.txt" 2>/dev/null || echo none)"
if [ "$status" != 0 ] || [ "$vstatus" != 0 ] || [ ! -s "$WORK/viewer.json" ]; then
  echo "bench_viewer: failed (session $status, viewer exit $vstatus)" >&2
  show
  exit 1
fi
if ! python3 - "$WORK/viewer.json" "$LOAD_BEFORE" <<'EOF'
import json, math, os, sys
path = sys.argv[1]
j = json.load(open(path))
bad = [k for k in ["triangles", "width", "height", "frame_ms_median", "grab_ms", "drag_frame_ms_p95"]
       if not isinstance(j.get(k), (int, float)) or not math.isfinite(j[k]) or j[k] <= 0]
if bad:
    sys.exit("bench_viewer: viewer.json lacks " + ", ".join(bad))
# The machine's load around the run (other work shares its cores), added for the record.
j["cores"] = os.cpu_count()
j["loadavg_before"] = float(sys.argv[2])
j["loadavg_after"] = float(open("/proc/loadavg").read().split()[0])
json.dump(j, open(path, "w"), indent=2)
print(f"bench_viewer: {j['scene']}: {j['triangles']} triangles at {j['width']}x{j['height']}, "
      f"dragging '{j['dragged']}': frame median {j['frame_ms_median']} ms ({j['frames']} frames; scene render "
      f"{j['scene_ms_median']} ms), grab {j['grab_ms']} ms (session {j['grab_session_ms']} ms), "
      f"drag frame p95 {j['drag_frame_ms_p95']} ms ({j['drag_frames']} frames, {j['drag_moves']} steps, "
      f"step median {j['drag_step_ms_median']} ms); load {j['loadavg_before']} -> {j['loadavg_after']} on {j['cores']} cores")
EOF
then
  show
  exit 1
fi
mkdir -p "$(dirname "$OUTFILE")"
cp "$WORK/viewer.json" "$OUTFILE"
echo "bench_viewer: wrote $OUTFILE"
