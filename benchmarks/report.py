#!/usr/bin/env python3
"""Writes benchmarks/REPORT.md and PNG plots from the Google Benchmark JSON files that
scripts/bench.sh produced. Every number in the report comes from those files or from this
machine (/proc/cpuinfo, nproc); none is typed in (the goals in GOALS are definitions, not
measurements). Standard library only, plots by gnuplot.

Usage: report.py --results DIR --out REPORT.md --plots DIR [--elapsed SECONDS]

Rules (issue 12 item 4, "a report that cannot flatter"):
- Every goal line names its source: the program, the row (benchmark name) and the counter(s).
- A goal whose data is missing (the program's JSON absent, the row absent, the row skipped with
  an error, or the counter absent or not a number) is **missed** (not measured = missed).
- Step-latency goals are judged on the larger of the all-steps and the moved-only value
  (step_median_ms / moved_median_ms, step_p99_ms / moved_p99_ms, step_max_ms / moved_max_ms):
  steps in which the part did not move do not pull a median down, and a slow step that moved
  nothing still counts. Both are shown.
- Exact vs FCL is judged pose by pose on the realistic (seeded) pose set, by the median and the
  p95 of the per-pose ratio; the curated hand-made poses are illustrations only.
- Each time goal is also stated as a ratio to this run's machine references (bench_scaling
  reference/sort-1M ref_sort_ms and reference/memcpy-1M-tris ref_memcpy_ms).

Counters read beyond each program's own: step_counters (bench_common.h) on every drag row:
steps, step_median_ms / step_p95_ms / step_p99_ms / step_max_ms, moved_steps, moved_median_ms /
moved_p95_ms / moved_p99_ms / moved_max_ms (absent when no step moved), step_ms_NNN and
step_moved_NNN (each step's time and whether it moved: the histograms); begin_ms; bench_task's
fb_decided_steps (n/a where absent).

Inputs: DIR/bench_accuracy.json, bench_framebuffer.json, bench_scaling.json,
bench_latency.json, bench_task.json, bench_exact.json (Google Benchmark JSON), and optionally
DIR/viewer.json, the viewer's own timings (issue 12 item 3; written by whoever times the viewer,
e.g. under Xvfb), one JSON object:

    {
      "scene": "path or builtin name",   # optional, shown
      "triangles": 120000,               # required: the scene's triangle count
      "width": 1200, "height": 760,      # required: the framebuffer size timed
      "frame_ms_median": 9.0,            # required: median frame time (ms), the scene shown
      "grab_ms": 40.0,                   # required: press to the drag's first frame (ms)
      "drag_frame_ms_p95": 20.0,         # required: p95 frame time (ms) over a steady drag
      "display": "Xvfb :99, llvmpipe",   # optional, shown
      "date": "2026-01-01T00:00:00Z"     # optional, shown
    }

The viewer goals hold only for a measurement at the goal's size (at least
GOALS["viewer_min_triangles"] triangles and GOALS["viewer_width"] x GOALS["viewer_height"]
pixels); a smaller one, or one without those fields, is reported as missed.
"""
import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys

GOALS = {
    "exact_query_ms": 1.0,    # issue 3: time of impact near contact, median
    "exact_p95_ms": 1.0,      # issue 12: exact classify on the realistic pose set, p95
    "exact_vs_fcl": 1.0,      # issue 3 / 12: ours / FCL collide() per pose: median and p95 <= 1
    "build_1M_ms": 300.0,     # issue 3: structure build at grab, 1M triangles
    "latency_step_ms": 4.0,   # issue 4: ofs step on lounge
    "step_13k_ms": 4.0,       # issue 5: step at 13k static triangles
    "step_1M_ms": 16.0,       # issue 5: step at 1M
    "begin_1M_ms": 500.0,     # issue 5: drag start at 1M
    "float_step_ms": 4.0,     # issue 11: float-authored turned assembly / STEP import, 13k: median
    "float_p99_ms": 16.0,     # issue 11: the same, p99
    # issue 12 item 3: curved and large scenes
    "g13k_median_ms": 4.0, "g13k_p99_ms": 16.0, "g13k_max_ms": 33.0,
    "g100k_median_ms": 8.0, "g100k_p99_ms": 33.0, "g100k_begin_ms": 100.0,
    "g1m_median_ms": 16.0, "g1m_p99_ms": 50.0, "g1m_begin_ms": 500.0,
    # issue 12 item 3: the viewer (its own timings, viewer.json)
    "viewer_frame_ms": 16.0, "viewer_grab_ms": 100.0, "viewer_drag_frame_ms": 33.0,
    "view_frame_ms": 16.0,
    "viewer_min_triangles": 100000, "viewer_width": 1200, "viewer_height": 760,
}
LOUNGE_ROWS = ["latency/lounge/ottoman/exact", "latency/lounge/seat-cushion/exact"]
# Issue 11's rows: float-authored data.
FLOAT_ROWS = ["latency/turned-assembly/pin-2/exact", "latency/step-linkrods/part/exact"]
# Issue 12's rows, by size class.
# (terrain-13k/ball-clearance: the same drag with the live clearance readout on, issue 15.)
ROWS_13K = ["latency/terrain-13k/ball/exact", "latency/terrain-13k/torus/exact", "latency/channel/rounded/exact",
            "latency/mover-10k/terrain/exact", "latency/terrain-13k/ball-clearance/exact"]
# (toycar/glass: a real model made by others, the ToyCar's glass dragged out of its body.)
ROWS_100K = ["latency/terrain-100k/ball/exact", "latency/terrain-100k/torus/exact",
             "latency/mover-100k/terrain/exact", "latency/turned-assembly-100k/pins/exact",
             "latency/toycar/glass/exact"]
ROWS_1M = ["latency/terrain-1m/ball/exact"]
EXPECTED_LATENCY_ROWS = LOUNGE_ROWS + FLOAT_ROWS + ROWS_13K + ROWS_100K + ROWS_1M
REFERENCES = [("reference/sort-1M", "ref_sort_ms"), ("reference/memcpy-1M-tris", "ref_memcpy_ms")]
PROGRAMS = ["bench_accuracy", "bench_framebuffer", "bench_scaling", "bench_latency", "bench_task", "bench_exact",
            "bench_view"]


def load(results, name):
    path = os.path.join(results, name + ".json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        data = json.load(f)
    entries = {}
    for b in data.get("benchmarks", []):
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") != "median":
                continue  # repeated runs: the median stands for the benchmark
            name = b["run_name"]
        else:
            name = b["name"]
        key = name
        while True:  # Google Benchmark's suffixes, in any order
            k2 = re.sub(r"/(iterations:\d+|repeats:\d+|min_time:[\d.]+s?|threads:\d+|real_time|manual_time)$", "", key)
            if k2 == key:
                break
            key = k2
        entries[key] = b
    return {"context": data.get("context", {}), "b": entries}


def finite(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def budget_note(e):
    """The work budget's part in a latency row (DragStep::cut): steps it cut, and the catch-up
    after the last one (its steps are not in the row's figures; their slowest is named)."""
    cut = e.get("cut_steps")
    if not finite(cut) or cut == 0:
        return ""
    note = f"; {num(cut)} steps cut by the work budget"
    up = e.get("catch_up_steps")
    if finite(up) and up > 0:
        note += f", {num(up)} catch-up steps after the last (slowest {num(e.get('catch_up_max_ms'))} ms)"
    return note

def num(v, digits=3):
    if v is None:
        return "n/a"
    if isinstance(v, str):
        return v
    if not finite(v):
        return str(v)
    if v == 0:
        return "0"
    if abs(v) >= 1000:
        return f"{v:,.0f}"
    if abs(v) >= 100:
        return f"{v:.0f}"
    return f"{v:.{digits}g}"


def pct(v):
    return "n/a" if v is None else f"{100.0 * v:.1f}%"


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in rows:
        out.append("| " + " | ".join(str(c) for c in r) + " |")
    return "\n".join(out) + "\n"


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown"


def gnuplot(script, outdir):
    if not shutil.which("gnuplot"):
        return False
    r = subprocess.run(["gnuplot"], input=script, text=True, cwd=outdir, capture_output=True)
    if r.returncode != 0:
        sys.stderr.write("report: gnuplot failed: " + r.stderr)
        return False
    return True


_TERMINAL = None


def terminal(size="800,500"):
    global _TERMINAL
    if _TERMINAL is None:
        r = subprocess.run(["gnuplot", "-e", "set terminal"], text=True, capture_output=True)
        _TERMINAL = "pngcairo" if "pngcairo" in r.stdout + r.stderr else "png"
    return f"{_TERMINAL} size {size}"


class Data:
    """The loaded JSON files, and the one way to read a counter: (value, None) or (None, why)."""

    def __init__(self, results):
        self.results = results
        self.p = {name: load(results, name) for name in PROGRAMS}

    def row(self, prog, row):
        d = self.p.get(prog)
        if d is None:
            return None, f"{prog}.json absent"
        e = d["b"].get(row)
        if e is None:
            return None, f"row absent from {prog}.json"
        if e.get("error_occurred"):
            return None, f"skipped with error: {e.get('error_message', '')}".rstrip(": ")
        return e, None

    def get(self, prog, row, counter):
        e, why = self.row(prog, row)
        if e is None:
            return None, why
        if counter == "real_time_ms":  # the benchmark's own time, in ms
            if not finite(e.get("real_time")):
                return None, "no time"
            scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}.get(e.get("time_unit", "ns"))
            return e["real_time"] * scale, None
        if counter not in e:
            return None, f"counter {counter} absent"
        v = e[counter]
        if not finite(v):
            return None, f"counter {counter} is {v}"
        return v, None

    def ref(self, name, counter):
        return self.get("bench_scaling", name, counter)[0]


class Goals:
    """Collects goal lines; every line names its source, and a goal without data is missed."""

    def __init__(self, data):
        self.data = data
        self.lines = []  # (status, line)
        self.extra_missed = []  # other findings that count as missed (not goal lines)

    def _ref_text(self, value, goal):
        refs, missing = [], []
        for name, counter in REFERENCES:
            r = self.data.ref(name, counter)
            if r is None or r <= 0:
                missing.append(name)
            else:
                refs.append((name, r))
        text = ""
        if refs:
            names = ", ".join(f"÷ {n}" for n, _ in refs)
            vals = ", ".join(f"{num(value / r)}×" for _, r in refs) if value is not None else "n/a"
            goals = ", ".join(f"{num(goal / r)}×" for _, r in refs)
            text = f" Machine-relative ({names}): {vals}; goal ≤ {goals}."
        if missing:
            text += f" ({', '.join(missing)} not measured: no machine-relative figure.)"
        return text

    @staticmethod
    def _u(unit):
        return unit if unit == "×" else " " + unit

    def _verdict(self, value, goal, unit):
        u = self._u(unit)
        if value <= goal:
            return "met", f"goal ≤ {num(goal)}{u} **met**"
        return "missed", (f"goal ≤ {num(goal)}{u} **missed** by {num(value - goal)}{u} ({value / goal:.1f}× the goal)"
                          if goal > 0 else f"goal ≤ {num(goal)}{u} **missed**")

    def judge(self, what, prog, row, counters, goal, unit="ms"):
        """counters: one counter name, or several judged by the largest (none may be missing)."""
        if isinstance(counters, str):
            counters = [counters]
        vals, why = [], None
        for c in counters:
            v, w = self.data.get(prog, row, c)
            if v is None:
                why = why or w
            vals.append(v)
        u = self._u(unit)
        if why is not None:
            src = f"Source: `{prog}` › `{row}` › " + ", ".join(counters)
            line = f"- {what}: **missed** — not measured ({why}); goal ≤ {num(goal)}{u}. {src}."
            self.lines.append(("missed", line))
            return line
        value = max(vals)
        if len(counters) > 1:
            src = (f"Source: `{prog}` › `{row}` › the larger of " +
                   ", ".join(f"{c} {num(v)}" for c, v in zip(counters, vals)))
        else:
            src = f"Source: `{prog}` › `{row}` › {counters[0]}"
        status, verdict = self._verdict(value, goal, unit)
        line = f"- {what}: {num(value)}{u} — {verdict}. {src}."
        if unit == "ms":
            line += self._ref_text(value, goal)
        self.lines.append((status, line))
        return line

    def missed_free(self, what, why, goal_text, src):
        line = f"- {what}: **missed** — {why}; {goal_text}. Source: {src}."
        self.lines.append(("missed", line))
        return line

    def judge_value(self, what, value, goal, unit, src):
        if value is None:
            return self.missed_free(what, "not measured", f"goal ≤ {num(goal)}{self._u(unit)}", src)
        status, verdict = self._verdict(value, goal, unit)
        line = f"- {what}: {num(value)}{self._u(unit)} — {verdict}. Source: {src}."
        if unit == "ms":
            line += self._ref_text(value, goal)
        self.lines.append((status, line))
        return line


def step_series(e):
    """[(index, ms, moved or None)] from a row's step_ms_NNN / step_moved_NNN counters."""
    out = []
    for k, v in e.items():
        m = re.match(r"^step_ms_(\d+)$", k)
        if m and finite(v):
            mv = e.get(f"step_moved_{m.group(1)}")
            out.append((int(m.group(1)), v, None if mv is None else bool(mv)))
    out.sort()
    return out


def slug(key):
    return re.sub(r"[^A-Za-z0-9]+", "-", key).strip("-")


def histogram(plots, key, e, goal_marks):
    """A step-time histogram of one latency row (log-spaced bins, moved steps stacked on the
    others), with the median, p99 and max of all steps (solid) and of the moved steps (dashed)
    and the row's goals (dotted) marked. Returns the PNG's path relative to `plots`, or None."""
    series = step_series(e)
    if not series:
        return None
    times = [max(v, 1e-4) for _, v, _ in series]
    per_decade = 8
    lo = math.floor(math.log10(min(times)) * per_decade) / per_decade
    hi = math.ceil(math.log10(max(times)) * per_decade) / per_decade
    if hi <= lo:
        hi = lo + 1.0 / per_decade
    nb = max(1, int(round((hi - lo) * per_decade)))
    moved_c, still_c = [0] * nb, [0] * nb
    for (_, v, mv), t in zip(series, times):
        i = min(nb - 1, max(0, int((math.log10(t) - lo) * per_decade)))
        (still_c if mv is False else moved_c)[i] += 1
    rows = []
    for i in range(nb):
        a, b = 10 ** (lo + i / per_decade), 10 ** (lo + (i + 1) / per_decade)
        rows.append(f"{a:.6g} {b:.6g} {math.sqrt(a * b):.6g} {moved_c[i]} {still_c[i]}")
    marks = []
    for label, counter, color, dash in [("median", "step_median_ms", "#2a9d2a", 1), ("p99", "step_p99_ms", "#e07b00", 1),
                                        ("max", "step_max_ms", "#cc2222", 1),
                                        ("moved median", "moved_median_ms", "#2a9d2a", 2),
                                        ("moved p99", "moved_p99_ms", "#e07b00", 2),
                                        ("moved max", "moved_max_ms", "#cc2222", 2)]:
        v = e.get(counter)
        if finite(v) and v > 0:
            marks.append((f"{label} {num(v)} ms", v, color, dash))
    for label, v in goal_marks:
        marks.append((label, v, "#555555", 3))
    xmin, xmax = 10 ** lo, 10 ** hi
    for _, v, _, _ in marks:
        xmin, xmax = min(xmin, v / 1.2), max(xmax, v * 1.2)
    # x tics at 1, 2, 5 x 10^k inside the range (a log axis alone labels only the decades)
    tics = []
    for k in range(math.floor(math.log10(xmin)), math.ceil(math.log10(xmax)) + 1):
        for m in (1, 2, 5):
            t = m * 10.0 ** k
            if xmin <= t <= xmax:
                tics.append(f'"{t:g}" {t:g}')
    ymax = max(m + s for m, s in zip(moved_c, still_c))
    ystep = max(1, math.ceil(ymax / 8))
    arrows = "\n".join(f"set arrow from {v:.6g}, graph 0 to {v:.6g}, graph 1 nohead lw 2 lc rgb '{c}' dt {d} front"
                       for _, v, c, d in marks)
    keys = "".join(f", NaN w l lw 2 lc rgb '{c}' dt {d} t '{t}'" for t, _, c, d in marks)
    moved = int(e.get("moved_steps", 0)) if finite(e.get("moved_steps")) else None
    title = f"{key}: {len(series)} steps" + (f", {moved} moved" if moved is not None else "")
    os.makedirs(os.path.join(plots, "hist"), exist_ok=True)
    rel = os.path.join("hist", slug(key) + ".png")
    ok = gnuplot(f"""set terminal {terminal('900,480')}
set output '{rel}'
set title "{title}" noenhanced
set xlabel 'step time (ms, log scale)'
set ylabel 'steps'
set logscale x
set xrange [{xmin:.6g}:{xmax:.6g}]
set xtics ({', '.join(tics)})
set yrange [0:{ymax + ystep}]
set ytics {ystep}
set grid
set key below maxrows 4 noenhanced
{arrows}
$H << EOD
{chr(10).join(rows)}
EOD
plot $H u 3:(0):1:2:(0):4 w boxxyerror fs solid 0.7 lc rgb '#4477aa' t 'steps that moved the part', \\
     $H u 3:4:1:2:4:($4+$5) w boxxyerror fs solid 0.7 lc rgb '#bbbbbb' t 'steps that did not'{keys}
""", plots)
    return rel if ok else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--results", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--plots", required=True)
    ap.add_argument("--elapsed", type=float, default=None)
    a = ap.parse_args()
    os.makedirs(a.plots, exist_ok=True)
    out_dir = os.path.dirname(os.path.abspath(a.out))

    def img(rel):  # a plot's path as the report links it
        return os.path.relpath(os.path.join(os.path.abspath(a.plots), rel), out_dir)

    D = Data(a.results)
    G = Goals(D)
    acc, spd, sca, lat, tsk, exa, _view = (D.p[n] for n in PROGRAMS)
    ctx = next((x["context"] for x in (acc, spd, sca, lat, tsk, exa) if x), {})
    quick = any(x and x["context"].get("quick") == "1" for x in (acc, spd, sca, lat, tsk, exa))
    md = []
    md.append("# OFS benchmark report\n")
    md.append("Generated by `make bench` (scripts/bench.sh → benchmarks/report.py) from the Google Benchmark JSON "
              f"in `{a.results.rstrip('/')}/`. Every number below is read from those files; none is typed in. Each goal "
              "line names its source (program › row › counter); a goal whose data is missing is **missed** "
              "(not measured = missed).\n")
    if quick:
        md.append("> **Quick mode** (tiny sizes, for CI): the numbers below are smoke-test values, not results; "
                  "rows that quick mode skips read as missed.\n")
    md.append("## Machine\n")
    refs = []
    for name, counter in REFERENCES:
        v, why = D.get("bench_scaling", name, counter)
        refs.append([f"machine reference `{name}` ({counter}, bench_scaling)", f"{num(v)} ms" if v is not None
                     else f"not measured ({why})"])
    md.append(table(["what", "value"], [
        ["CPU", cpu_model()],
        ["cores (nproc)", os.cpu_count()],
        ["GL renderer", ctx.get("gl_renderer", "n/a")],
        ["FCL", ctx.get("fcl", "n/a")],
        ["date", ctx.get("date", "n/a")],
        ["load average at start", ", ".join(f"{x:.2f}" for x in ctx.get("load_avg", [])) or "n/a"],
        ["Google Benchmark library build (Debian package)", ctx.get("library_build_type", "n/a")],
        ["total run time", f"{a.elapsed:.0f} s" if a.elapsed is not None else "n/a"],
    ] + refs + [[f"`{n}.json`", "present" if D.p[n] else "**absent**"] for n in PROGRAMS]))
    nf, _ = D.get("bench_scaling", "reference/sort-1M", "floats")
    nb, _ = D.get("bench_scaling", "reference/memcpy-1M-tris", "bytes")
    if nf is not None and nb is not None:
        md.append(f"\nThe machine references (bench_scaling, same run: `reference/sort-1M` sorts {num(nf)} seeded floats "
                  f"with std::sort, `reference/memcpy-1M-tris` copies {num(nb)} bytes of triangle vertex data once; the "
                  f"median of {num(D.get('bench_scaling', 'reference/sort-1M', 'reps')[0])} runs each) let another "
                  f"machine compare: every time goal below is also stated as a multiple of them.\n")

    # ---- accuracy ----
    md.append("## Accuracy against the exact classification\n")
    if not acc:
        md.append("bench_accuracy.json absent: not measured.\n")
    else:
        b = acc["b"]
        methods = [m for m in ["fb256", "fb512", "fb1024", "fb2048", "fcl"] if f"accuracy/{m}/all" in b]
        ec = b.get("exact_counts/all", {})
        md.append(f"Seeded poses near contact (benchmarks/bench_common.h `make_poses`): "
                  f"{num(ec.get('separate', 0) + ec.get('contact', 0) + ec.get('penetrating', 0))} poses, of which the exact "
                  f"check calls {num(ec.get('separate'))} Separate, {num(ec.get('contact'))} Contact and "
                  f"{num(ec.get('penetrating'))} Penetrating. A *positive* is an exact Penetrating pose; a false positive "
                  f"(FP) is a Separate or Contact pose reported as a collision, a false negative (FN) a penetration not "
                  f"reported. Framebuffer = render/framebuffer_collision.h at N² pixels along a random camera-like view "
                  f"(the bolt: along or tilted off its axis); FCL = `fcl::collide` on OBBRSS BVHs, behind the exact "
                  f"check's whole-scene box pre-check.\n")
        rows = []
        for m in methods:
            e = b[f"accuracy/{m}/all"]
            rows.append([m, num(e["poses"]), num(e["fp"]), pct(e["fp_rate"]), num(e["fn"]), pct(e["fn_rate"]),
                         f"{num(e['contact_fp'])} / {num(e['contact_poses'])}",
                         num(e.get("mean_ms_per_pose"))])
        md.append(table(["method", "poses", "FP", "FP rate", "FN", "FN rate", "exact contacts called collisions",
                         "mean ms / pose"], rows))
        fa = b.get("accuracy/fcl/all", {})
        if "precheck_exits" in fa:
            md.append(f"\nFCL's box pre-check answered {num(fa['precheck_exits'])} poses; on "
                      f"**{num(fa.get('precheck_changed'))}** of them FCL alone (asked again, untimed) answers "
                      f"otherwise.\n")
            if fa.get("precheck_changed", 0):
                G.extra_missed.append(f"the box pre-check changed FCL's answer on {num(fa['precheck_changed'])} poses "
                                      f"(bench_accuracy › accuracy/fcl/all › precheck_changed)")
        cats = ["resting", "approach", "bolt-tight", "bolt-loose", "gltf"]
        md.append("\nBy category (FP rate / FN rate; poses in brackets):\n\n")
        rows = []
        for c in cats:
            e0 = b.get(f"accuracy/{methods[0]}/{c}") if methods else None
            if not e0:
                continue
            row = [f"{c} ({num(e0['poses'])})"]
            for m in methods:
                e = b[f"accuracy/{m}/{c}"]
                row.append(f"{pct(e['fp_rate'])} / {pct(e['fn_rate'])}")
            rows.append(row)
        md.append(table(["category"] + methods, rows))
        md.append("\nBy the pose's offset from contact (|offset| / part size; FP rate / FN rate):\n\n")
        rows = []
        for c in ["offset=0", "offset<1e-5", "offset 1e-5..1e-4", "offset 1e-4..1e-3", "offset>=1e-3"]:
            e0 = b.get(f"accuracy/{methods[0]}/{c}") if methods else None
            if not e0:
                continue
            row = [f"{c} ({num(e0['poses'])})"]
            for m in methods:
                e = b[f"accuracy/{m}/{c}"]
                row.append(f"{pct(e['fp_rate'])} / {pct(e['fn_rate'])}")
            rows.append(row)
        md.append(table(["offset"] + methods, rows))
        md.append("\nFramebuffer false positives among exactly *separated* poses, by the exact gap measured in that "
                  "resolution's pixels (the one-pixel overlap: below a pixel the image cannot see the gap):\n\n")
        rows = []
        for m in [x for x in methods if x.startswith("fb")]:
            row = [m]
            for g in ["gap<1px", "gap 1..2px", "gap>=2px"]:
                e = b.get(f"separated_by_gap/{m}/{g}", {})
                row.append(f"{num(e.get('fp', 0))} / {num(e.get('separated', 0))} ({pct(e.get('fp_rate'))})")
            rows.append(row)
        md.append(table(["method", "gap < 1 px", "1–2 px", "≥ 2 px"], rows))
        r = b.get("reference/exact_vs_epeck")
        if r is None or r.get("error_occurred"):
            G.extra_missed.append("the exact check vs the Epeck reference was not measured "
                                  "(bench_accuracy › reference/exact_vs_epeck absent)")
            md.append("\n**Exact check vs brute-force reference**: not measured.\n")
        else:
            md.append(f"\n**Exact check vs brute-force reference** (tests/reference/reference.h: CGAL Epeck on every "
                      f"box-overlapping triangle pair plus exact ray-parity containment, no code shared with the core): "
                      f"{num(r.get('checked'))} poses checked (evenly spread over the set), {num(r.get('agree'))} agree, "
                      f"**{num(r.get('disagree'))} disagree**; {num(r.get('ms_per_pose'))} ms per pose for the "
                      f"reference.\n")
            if r.get("disagree", 0):
                G.extra_missed.append(f"the exact classification disagrees with the Epeck reference on "
                                      f"{num(r['disagree'])} poses (listed on bench_accuracy's stderr)")
        md.append("\n**Documented failure cases of the framebuffer test, as measured above** (not hidden): "
                  "a tight fit reads as a collision (category *bolt-tight*: the zero-clearance bolt seated in its hole "
                  "is Contact, the image calls it a collision; *offset=0* rows: resting contacts), and a penetration or "
                  "gap smaller than a pixel is invisible to it (the *offset* rows and the gap table). FCL also reports "
                  "touching contact as collision.\n")
        # plot: accuracy vs resolution
        fbm = [m for m in methods if m.startswith("fb")]
        with open(os.path.join(a.plots, "accuracy.dat"), "w") as f:
            f.write("# resolution fp_rate fn_rate\n")
            for m in fbm:
                e = b[f"accuracy/{m}/all"]
                f.write(f"{m[2:]} {100 * e['fp_rate']} {100 * e['fn_rate']}\n")
        fcl = b.get("accuracy/fcl/all")
        extra = ""
        if fcl:
            extra = (f", {100 * fcl['fp_rate']} w l dt 2 lc rgb '#cc4444' t 'FCL FP rate', "
                     f"{100 * fcl['fn_rate']} w l dt 2 lc rgb '#4444cc' t 'FCL FN rate'")
        ok = gnuplot(f"""set terminal {terminal()}
set output 'accuracy.png'
set title 'Framebuffer collision vs exact: error rates by resolution'
set xlabel 'image side (pixels)'
set ylabel 'rate (%)'
set logscale x 2
set xrange [200:2600]
set yrange [0:*]
set key top right
set grid
plot 'accuracy.dat' u 1:2 w lp pt 7 lc rgb '#cc4444' t 'framebuffer FP rate', \\
     'accuracy.dat' u 1:3 w lp pt 5 lc rgb '#4444cc' t 'framebuffer FN rate'{extra}
""", a.plots)
        if ok:
            md.append(f"\n![accuracy vs resolution]({img('accuracy.png')})\n")

    # ---- speed ----
    md.append("## Speed on the same poses\n")
    if not spd:
        md.append("bench_framebuffer.json absent: not measured (its goals below are missed).\n")
    else:
        b = spd["b"]
        methods = [m for m in ["exact", "fb256", "fb512", "fb1024", "fb2048", "fcl"] if f"speed/{m}/all" in b]
        n = b.get(f"speed/{methods[0]}/all", {}).get("poses") if methods else None
        md.append(f"The first {num(n)} poses of the same seeded set, each timed once with every method: the "
                  f"framebuffer test at each resolution, then the exact classification and FCL back to back in "
                  f"alternating order (bench_framebuffer). The exact check is timed without its memo of recent "
                  f"answers; FCL behind the exact check's whole-scene box pre-check. Times in ms per query.\n\n")
        rows = []
        for m in methods:
            e = b[f"speed/{m}/all"]
            rows.append([m, num(e["median_ms"]), num(e["p95_ms"]), num(e.get("p99_ms")), num(e.get("max_ms"))])
        md.append(table(["method", "median ms", "p95 ms", "p99 ms", "max ms"], rows))
        md.append("\nMedians by category (ms):\n\n")
        rows = []
        for c in ["resting", "approach", "bolt-tight", "bolt-loose", "gltf"]:
            if not methods or f"speed/{methods[0]}/{c}" not in b:
                continue
            rows.append([f"{c} ({num(b[f'speed/{methods[0]}/{c}']['poses'])})"] +
                        [num(b[f"speed/{m}/{c}"]["median_ms"]) for m in methods])
        md.append(table(["category"] + methods, rows))
        md.append("\nRatios computed pose by pose in the same run (median and p95 of the per-pose ratio):\n\n")
        rows = []
        for key, e in sorted(b.items()):
            if key.startswith("ratio/"):
                rows.append([key[6:].replace("/", " ÷ "), num(e.get("median_ratio")), num(e.get("p95_ratio"))])
        md.append(table(["ratio", "median", "p95"], rows))

    # ---- latency ----
    md.append("## Drag step latency (issues 4, 11 and 12)\n")
    hist_md = []
    if not lat:
        md.append("bench_latency.json absent: not measured (every latency goal below is missed).\n\n")
    b = lat["b"] if lat else {}
    md.append("`ofs` technique at the benchmark's viewport (bench_latency.cpp), the scene's default camera (else the "
              "automatic one); times per mouse event (DragStep::timings.total_ms). *moved*: steps whose translation "
              "differs from the previous step's (the part moved); cells read *all steps / moved steps*. Breakdown = "
              "medians over all steps (back-face render incl. readback, surface choice, exact move/snap, check).\n\n")

    def both(e, a_key, m_key):
        return f"{num(e.get(a_key))} / {num(e.get(m_key))}"

    rows = []
    keys = sorted(set(b) | set(EXPECTED_LATENCY_ROWS))
    for key in keys:
        e = b.get(key)
        name = key[8:] if key.startswith("latency/") else key
        if e is None:
            rows.append([name] + ["—"] * 11 + ["**not measured** (row absent)"])
            continue
        if e.get("error_occurred"):
            rows.append([name] + ["—"] * 11 + [f"refused: {e.get('error_message', '')}"])
            continue
        rows.append([name, f"{num(e.get('steps'))} ({num(e.get('moved_steps'))})",
                     both(e, "step_median_ms", "moved_median_ms"), both(e, "step_p95_ms", "moved_p95_ms"),
                     both(e, "step_p99_ms", "moved_p99_ms"), both(e, "step_max_ms", "moved_max_ms"),
                     num(e.get("begin_ms")), num(e.get("back_render_ms")), num(e.get("surface_ms")),
                     num(e.get("move_ms")), num(e.get("check_ms")), num(e.get("triangles")),
                     f"{num(e.get('penetrating_steps'))} penetrating steps" + budget_note(e)])
    md.append(table(["drag / check", "steps (moved)", "median ms", "p95 ms", "p99 ms", "max ms", "begin ms",
                     "back render", "surface", "move", "check", "triangles", "notes"], rows))
    md.append("\nGoals on the step are judged on the larger of the all-steps and the moved-only figure (a step "
              "that moved nothing does not pull a median down; a slow one still counts).\n\n")
    row_goals = {}  # row -> [(label, value)] for the histograms

    def step_goal(what, row, kind, goal):
        counters = {"median": ["step_median_ms", "moved_median_ms"], "p99": ["step_p99_ms", "moved_p99_ms"],
                    "max": ["step_max_ms", "moved_max_ms"], "begin": ["begin_ms"]}[kind]
        row_goals.setdefault(row, []).append((f"goal {kind} ≤ {num(goal)} ms", goal))
        return G.judge(f"{what}, {row}", "bench_latency", row, counters, goal)

    md.append("Issue 4 (builtin:lounge):\n\n")
    for row in LOUNGE_ROWS:
        md.append(step_goal("median step", row, "median", GOALS["latency_step_ms"]) + "\n")
    md.append("\nFloat-authored data (issue 11): builtin:turned-assembly (turned off the axes and rounded to float32, "
              "one pin stored in a press fit) and linkrods.step (occt-misc) imported through OpenCASCADE. "
              "linkrods.step holds a single part, so its row times a drag with nothing to meet (rendering, surface "
              "choice, snaps against nothing): an easy case, not evidence for assemblies; the turned assembly is "
              "the representative row.\n\n")
    for row in FLOAT_ROWS:
        md.append(step_goal("median step", row, "median", GOALS["float_step_ms"]) + "\n")
        md.append(step_goal("p99 step", row, "p99", GOALS["float_p99_ms"]) + "\n")
    # Issue 12's size classes: (heading, rows, the goals judged on each row).
    size_classes = [
        ("\nCurved and large scenes (issue 12): the 13k rows (terrain-13k, channel, mover-10k):\n\n", ROWS_13K,
         [("median step", "median", "g13k_median_ms"), ("p99 step", "p99", "g13k_p99_ms"),
          ("max step", "max", "g13k_max_ms")]),
        ("\nThe 100k rows (terrain-100k, mover-100k, turned-assembly-100k, the real ToyCar's glass):\n\n", ROWS_100K,
         [("median step", "median", "g100k_median_ms"), ("p99 step", "p99", "g100k_p99_ms"),
          ("drag start", "begin", "g100k_begin_ms")]),
        ("\nThe 1M row (terrain-1m):\n\n", ROWS_1M,
         [("median step", "median", "g1m_median_ms"), ("p99 step", "p99", "g1m_p99_ms"),
          ("drag start", "begin", "g1m_begin_ms")]),
    ]
    for heading, rows, goals in size_classes:
        md.append(heading)
        for row in rows:
            for what, stat, goal in goals:
                md.append(step_goal(what, row, stat, GOALS[goal]) + "\n")
    # histograms: one per latency row with its steps' times
    for key in sorted(b):
        e = b[key]
        if e.get("error_occurred"):
            continue
        rel = histogram(a.plots, key, e, row_goals.get(key, []))
        if rel:
            hist_md.append(f"\n![step times, {key}]({img(rel)})\n")
        elif not step_series(e):
            hist_md.append(f"\n{key}: no per-step times in the data (step_ms_NNN counters absent).\n")
    if hist_md:
        md.append("\n### Step-time histograms\n")
        md.append("One per latency row: every step's time (log-spaced bins; blue: steps that moved the part, grey: "
                  "steps that did not), with the median, p99 and max of all steps (solid) and of the moved steps "
                  "(dashed) and the row's goals (dotted).\n")
        md.extend(hist_md)

    # ---- scaling ----
    md.append("\n## Scaling\n")
    bs = sca["b"] if sca else {}
    if not sca:
        md.append("bench_scaling.json absent: not measured (its goals below are missed).\n\n")
    vw = next((e.get("viewport_width") for e in bs.values() if "viewport_width" in e), None)
    vh = next((e.get("viewport_height") for e in bs.values() if "viewport_height" in e), None)
    md.append(f"`ofs` + exact check at {num(vw)}×{num(vh)} pixels; a cube dragged across the floor into the static "
              "scene (generated tori, builtin:lounge, the ToyCar model on a generated floor); then movers of growing "
              "size (tori) on lounge. *ref sort / memcpy*: this machine's time to sort as many floats as the scene "
              "has triangle vertices, and to copy its triangles' vertex data once, measured beside the drag.\n\n")
    rows, pts = [], []
    for key, e in bs.items():
        if not key.startswith("scaling/static/"):
            continue
        if e.get("error_occurred"):
            rows.append([key[15:]] + ["—"] * 8 + [f"error: {e.get('error_message', '')}"])
            continue
        rows.append([key[15:], num(e.get("static_triangles")), num(e.get("static_parts")), num(e.get("mover_triangles")),
                     both(e, "step_median_ms", "moved_median_ms"), both(e, "step_p95_ms", "moved_p95_ms"),
                     num(e.get("begin_ms")), num(e.get("ref_sort_ms")), num(e.get("ref_memcpy_ms")),
                     f"{num(e.get('steps'))} steps ({num(e.get('moved_steps'))} moved), move {num(e.get('move_ms'))} ms, "
                     f"back render {num(e.get('back_render_ms'))} ms, {num(e.get('penetrating_steps'))} penetrating steps"])
        if all(finite(e.get(k)) for k in ("static_triangles", "step_median_ms", "step_p95_ms", "begin_ms")):
            pts.append((e["static_triangles"], e["step_median_ms"], e["step_p95_ms"], e["begin_ms"]))
    md.append(table(["scene", "static triangles", "static parts", "mover triangles", "step median ms (all / moved)",
                     "step p95 ms (all / moved)", "drag start ms", "ref sort ms", "ref memcpy ms", "notes"], rows))
    rows = []
    for key, e in bs.items():
        if key.startswith("scaling/mover/") and not e.get("error_occurred"):
            rows.append([num(e.get("mover_triangles")), both(e, "step_median_ms", "moved_median_ms"),
                         both(e, "step_p95_ms", "moved_p95_ms"), num(e.get("begin_ms")), num(e.get("move_ms"))])
    if rows:
        md.append("\nMoving-part size (static: lounge):\n\n")
        md.append(table(["mover triangles", "step median ms (all / moved)", "step p95 ms (all / moved)",
                         "drag start ms", "move ms"], rows))
    md.append("\nGoals (issue 5):\n\n")
    md.append(G.judge("step at 13k (median)", "bench_scaling", "scaling/static/13k",
                      ["step_median_ms", "moved_median_ms"], GOALS["step_13k_ms"]) + "\n")
    md.append(G.judge("step at 1M (median)", "bench_scaling", "scaling/static/1M",
                      ["step_median_ms", "moved_median_ms"], GOALS["step_1M_ms"]) + "\n")
    md.append(G.judge("drag start at 1M", "bench_scaling", "scaling/static/1M", "begin_ms", GOALS["begin_1M_ms"]) + "\n")
    if pts:
        pts.sort()
        with open(os.path.join(a.plots, "latency.dat"), "w") as f:
            f.write("# static_triangles step_median_ms step_p95_ms begin_ms\n")
            for p in pts:
                f.write(" ".join(str(x) for x in p) + "\n")
        ok = gnuplot(f"""set terminal {terminal()}
set output 'latency.png'
set title 'OFS drag (exact): step latency and drag start vs static scene size'
set xlabel 'static triangles'
set ylabel 'ms'
set logscale xy
set grid
set key top left
plot 'latency.dat' u 1:2 w lp pt 7 t 'step median', 'latency.dat' u 1:3 w lp pt 5 t 'step p95', \\
     'latency.dat' u 1:4 w lp pt 9 t 'drag start', {GOALS['step_13k_ms']} w l dt 2 t 'goal {num(GOALS['step_13k_ms'])} ms (13k)', \\
     {GOALS['step_1M_ms']} w l dt 3 t 'goal {num(GOALS['step_1M_ms'])} ms (1M)'
""", a.plots)
        if ok:
            md.append(f"\n![latency vs triangles]({img('latency.png')})\n")

    # ---- task ----
    md.append("\n## Task level: scenarios × technique × collision check\n")
    if not tsk:
        md.append("bench_task.json absent: not measured.\n")
        G.extra_missed.append("the task level was not measured (bench_task.json absent)")
    else:
        b = tsk["b"]
        md.append("Each scripted drag (bench_task) through DragSession at the benchmark's viewport. *done*: the part "
                  "reached the scenario's target pose (see bench_task.cpp for each target); *pen.*: steps whose exact "
                  "classification was Penetrating; *fb decided*: steps in which the framebuffer image actually "
                  "decided (fb_decided_steps; n/a where the row has no such counter); time per step = median of "
                  "DragStep::timings.total_ms (all steps / moved steps). Only `ofs` consults the collision check.\n\n")
        rows = []
        for key, e in b.items():
            parts = key.split("/")
            if len(parts) != 4:
                continue
            _, sc, tq, ck = parts
            if e.get("error_occurred"):
                rows.append([sc, tq, ck, "refused", "—", "—", "—", "—", e.get("error_message", "")])
                continue
            rows.append([sc, tq, ck, "yes" if e.get("completed") else "no", num(e.get("penetrating_steps")),
                         f"{num(e.get('steps'))} ({num(e.get('moved_steps'))})", num(e.get("fb_decided_steps")),
                         both(e, "step_median_ms", "moved_median_ms"), ""])
        md.append(table(["scenario", "technique", "check", "done", "pen.", "steps (moved)", "fb decided",
                         "ms / step", "note"], rows))
        refused = sum(1 for e in b.values() if e.get("error_occurred"))
        if refused:
            G.extra_missed.append(f"{refused} task runs were refused by the session (see the task table)")

    # ---- exact core vs FCL ----
    md.append("\n## Exact core vs FCL (bench_exact)\n")
    eb = exa["b"] if exa else {}
    if not exa:
        md.append("bench_exact.json absent: not measured (its goals below are missed).\n\n")
    md.append("**Realistic poses** (judged): the seeded pose set near contact (bench_common.h `make_poses`, the "
              "poses of bench_accuracy and bench_framebuffer), each pose timed several times with each method in "
              "alternating order (the per-pose median; *reps*). The exact classification is timed without its memo "
              "of recent answers; FCL's `collide()` (OBBRSS, one collision object per part, made once) behind the "
              "exact check's own whole-scene box pre-check, so that *ours ÷ FCL* compares like with like. Time of "
              "impact: the drag's slide query (FirstPenetration) from each non-penetrating pose along a seeded "
              "horizontal direction.\n\n")
    rows = []
    for row, what in [("realistic/exact/classify", "exact classify"), ("realistic/fcl/collide", "FCL collide"),
                      ("realistic/exact/toi", "exact time of impact")]:
        e, why = D.row("bench_exact", row)
        if e is None:
            rows.append([what, f"`{row}`", "—", "—", "—", "—", "—", f"not measured ({why})"])
            continue
        note = f"{num(e.get('reps'))} reps"
        if "precheck_exits" in e:
            note += f", {num(e['precheck_exits'])} poses answered by the box pre-check"
        if "precheck_changed" in e:
            note += f" ({num(e['precheck_changed'])} answered otherwise by FCL alone)"
        if "hits" in e:
            note += f", {num(e['hits'])} hits"
        rows.append([what, f"`{row}`", num(e.get("poses")), num(e.get("median_ms")), num(e.get("p95_ms")),
                     num(e.get("p99_ms")), num(e.get("max_ms")), note])
    md.append(table(["query", "row", "poses", "median ms", "p95 ms", "p99 ms", "max ms", "notes"], rows))
    fr = eb.get("realistic/fcl/collide", {})
    if fr.get("precheck_changed", 0):
        G.extra_missed.append(f"the box pre-check changed FCL's answer on {num(fr['precheck_changed'])} poses "
                              f"(bench_exact › realistic/fcl/collide › precheck_changed)")
    rows = []
    for prog, row in [("bench_exact", "realistic/ratio/exact/fcl"), ("bench_framebuffer", "ratio/exact/fcl")]:
        e, why = D.row(prog, row)
        rows.append([f"`{prog}` › `{row}`", num(e.get("poses")) if e else "—", num(e.get("median_ratio")) if e else "—",
                     num(e.get("p95_ratio")) if e else f"not measured ({why})"])
    md.append("\nOurs ÷ FCL, pose by pose (below 1: ours is faster on that pose):\n\n")
    md.append(table(["source", "poses", "median ratio", "p95 ratio"], rows))
    md.append("\nGoals (issues 3 and 12):\n\n")
    for prog, row in [("bench_exact", "realistic/ratio/exact/fcl"), ("bench_framebuffer", "ratio/exact/fcl")]:
        md.append(G.judge("ours ≤ FCL, median of the per-pose ratio ours ÷ FCL", prog, row, "median_ratio",
                          GOALS["exact_vs_fcl"], unit="×") + "\n")
        md.append(G.judge("ours ≤ FCL, p95 of the per-pose ratio ours ÷ FCL", prog, row, "p95_ratio",
                          GOALS["exact_vs_fcl"], unit="×") + "\n")
    md.append(G.judge("exact classify p95 on the realistic poses", "bench_exact", "realistic/exact/classify", "p95_ms",
                      GOALS["exact_p95_ms"]) + "\n")
    md.append(G.judge("exact classify p95 on the realistic poses", "bench_framebuffer", "speed/exact/all", "p95_ms",
                      GOALS["exact_p95_ms"]) + "\n")
    md.append(G.judge("exact time of impact (median) on the realistic poses", "bench_exact", "realistic/exact/toi",
                      "median_ms", GOALS["exact_query_ms"]) + "\n")
    md.append(G.judge("structure build at 1M triangles", "bench_exact", "BM_BuildStatic/289", "real_time_ms",
                      GOALS["build_1M_ms"]) + "\n")
    md.append(G.judge("structure build at 1M triangles, curved float32 terrain", "bench_exact",
                      "BM_BuildStaticTerrain/705", "real_time_ms", GOALS["build_1M_ms"]) + "\n")

    md.append("\n**Curated poses** (hand-made, illustrations only: no goal is judged on them).\n\n")
    rows = []
    for key, e in eb.items():
        if key.startswith("realistic/"):
            continue
        counters = {k: v for k, v in e.items() if k not in (
            "name", "family_index", "per_family_instance_index", "run_name", "run_type", "repetitions",
            "repetition_index", "threads", "iterations", "real_time", "cpu_time", "time_unit",
            "aggregate_name", "aggregate_unit", "error_occurred", "error_message")}
        rows.append([key, f"{num(e.get('real_time'))} {e.get('time_unit', '')}",
                     ", ".join(f"{k}={num(v) if not isinstance(v, str) else v}" for k, v in counters.items())])
    if rows:
        md.append(table(["benchmark", "time", "counters"], rows))
    reps = sorted({int(e["repetitions"]) for e in eb.values()
                   if e.get("run_type") == "aggregate" and finite(e.get("repetitions"))})
    md.append(("\nTimes are medians of " + "/".join(str(r) for r in reps) + " repetitions. " if reps else
               "\nTimes are single runs. ") +
              "Ratios are taken within this one run; FCL's *misclassified* counts a collision reported for "
              "an exact Contact or Separate pose (or none for a Penetrating one); *precheck_exit* = 1 where the box "
              "pre-check answered (for the exact check it answers the same poses).\n\n")

    def us(key):
        v, _ = D.get("bench_exact", key, "real_time_ms")
        return None if v is None else v * 1e3

    rows = []
    for ours, fcl, what in [("BM_Classify/0", "BM_FclCollide/0", "10k on 100k, gap 1e-3"),
                            ("BM_Classify/1", "BM_FclCollide/1", "10k on 100k, resting (gap 0)"),
                            ("BM_Classify/2", "BM_FclCollide/2", "10k on 100k, penetration 1e-3"),
                            ("BM_LoungeClassify/0", "BM_FclLoungeCollide/0", "lounge cushion, gap 1e-3"),
                            ("BM_LoungeClassify/1", "BM_FclLoungeCollide/1", "lounge cushion, resting"),
                            ("BM_LoungeClassify/2", "BM_FclLoungeCollide/2", "lounge cushion, penetration 1e-3")]:
        o, f = us(ours), us(fcl)
        r = o / f if o is not None and f else None
        mis = eb.get(fcl, {}).get("misclassified")
        rows.append([what, num(o), num(f), num(r), num(mis) if mis is not None else "n/a"])
    md.append(table(["pose (illustration)", "classify us", "FCL collide us", "ours ÷ FCL", "FCL misclassified"], rows))

    # ---- viewer ----
    md.append("\n## Viewer (issue 12 item 3)\n")
    vsrc = "`viewer.json` (results folder)"
    vpath = os.path.join(a.results, "viewer.json")
    vj, vwhy = None, None
    if os.path.exists(vpath):
        try:
            with open(vpath) as f:
                vj = json.load(f)
            if not isinstance(vj, dict):
                vj, vwhy = None, "viewer.json is not a JSON object"
        except (OSError, ValueError) as ex:
            vwhy = f"viewer.json unreadable: {ex}"
    else:
        vwhy = "viewer.json absent"
    goal_size = (f"on a scene of ≥ {num(GOALS['viewer_min_triangles'])} triangles at "
                 f"{GOALS['viewer_width']}×{GOALS['viewer_height']}")
    md.append(f"The viewer's own timings (under Xvfb), {goal_size}; read from `viewer.json` in the results folder "
              f"(format: benchmarks/report.py's docstring).\n\n")
    cond_why = None
    if vj is not None:
        tri, w, h = vj.get("triangles"), vj.get("width"), vj.get("height")
        md.append(table(["what", "value"], [[k, num(vj.get(k)) if not isinstance(vj.get(k), str) else vj.get(k)]
                                            for k in ["scene", "triangles", "width", "height", "frame_ms_median",
                                                      "grab_ms", "drag_frame_ms_p95", "display", "date"]]) + "\n")
        if not (finite(tri) and finite(w) and finite(h)):
            cond_why = "scene size or resolution not recorded (triangles, width, height)"
        elif tri < GOALS["viewer_min_triangles"] or w < GOALS["viewer_width"] or h < GOALS["viewer_height"]:
            cond_why = f"measured on {num(tri)} triangles at {num(w)}×{num(h)}, not {goal_size}"
    for what, key, goal in [("viewer frame (median)", "frame_ms_median", GOALS["viewer_frame_ms"]),
                            ("viewer grab", "grab_ms", GOALS["viewer_grab_ms"]),
                            ("viewer steady drag frame (p95)", "drag_frame_ms_p95", GOALS["viewer_drag_frame_ms"])]:
        src = f"{vsrc} › {key}"
        if vj is None:
            md.append(G.missed_free(what, f"not measured ({vwhy})", f"goal ≤ {num(goal)} ms", src) + "\n")
        elif not finite(vj.get(key)):
            md.append(G.missed_free(what, f"not measured (key {key} absent)", f"goal ≤ {num(goal)} ms", src) + "\n")
        elif cond_why:
            md.append(G.missed_free(what, f"{num(vj[key])} ms but {cond_why}", f"goal ≤ {num(goal)} ms", src) + "\n")
        else:
            md.append(G.judge_value(what, vj[key], goal, "ms", src) + "\n")

    # ---- the view renderer headless (issue 17 item 7) ----
    md.append("\n## View drawing (issue 17 item 7)\n")
    md.append("`bench_view`: one view of the shared ToyCar (108,936 triangles) at 1200×760 drawn by "
              "`render/view_renderer.h` and finished (glFinish), headless, per iteration; the model a third of the "
              "image, or filling it with the file's own camera (the view the viewer opens with). Goal: with edges "
              "and the section plane on, ≤ 16 ms a frame (judged on the file's camera, where the model fills the "
              "view; the plain and X-ray rows are shown for comparison). `drag-glass` is a drag frame: the glass "
              "(2,494 triangles) moving over the cached image of the rest (`ViewStyle::moving`).\n\n")
    vrows = []
    for r in ["view/toycar/plain", "view/toycar/edges", "view/toycar/edges-section", "view/toycar/xray",
              "view/toycar/file-camera/edges", "view/toycar/file-camera/edges-section",
              "view/toycar/file-camera/drag-glass"]:
        cs = [D.get("bench_view", r, c)[0] for c in ["frame_median_ms", "frame_p95_ms", "frame_max_ms", "samples"]]
        vrows.append([r] + [num(c) if c is not None else "not measured" for c in cs])
    md.append(table(["row", "median ms", "p95 ms", "max ms", "samples"], vrows) + "\n")
    for what, row in [("view frame with edges and the section, file camera (median)", "view/toycar/file-camera/edges-section"),
                      ("view frame with edges, file camera (median)", "view/toycar/file-camera/edges")]:
        md.append(G.judge(what, "bench_view", row, "frame_median_ms", GOALS["view_frame_ms"]) + "\n")

    # ---- summary ----
    missed = [line for status, line in G.lines if status == "missed"]
    not_measured = [line for line in missed if "not measured" in line]
    md.append("\n## Goals missed\n")
    md.append(f"{len(G.lines)} goals judged: {len(G.lines) - len(missed)} met, **{len(missed)} missed** "
              f"({len(not_measured)} of them not measured)" +
              (f"; and {len(G.extra_missed)} other finding{'s' if len(G.extra_missed) > 1 else ''} that count as missed."
               if G.extra_missed else ".") + "\n\n")
    for line in missed:
        md.append(line + "\n")
    for m in G.extra_missed:
        md.append(f"- {m}\n")
    if not missed and not G.extra_missed:
        md.append("None of the goals is missed.\n")
    with open(a.out, "w") as f:
        f.write("\n".join(x.rstrip("\n") + "\n" for x in md))
    print(f"report: wrote {a.out}")


if __name__ == "__main__":
    main()
