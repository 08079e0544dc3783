#!/usr/bin/python3
"""Times locus, python-control and Octave's control package on the same loops in one run and
prints the time per margin query and per root locus with the peers' ratios (peer time / locus
time).

The loops come from `peers_bench --loops` (tests/bench/peers_bench.cpp: Hess row 6, order 3,
order 10 with three lightly damped pairs, order 30 with 14 pairs over three decades). locus keeps
the delay exact in its margins; the peers get the delay as a [4/4] Pade
approximant (they have no exact delay in margins); the root loci use the [4/4] Pade approximant
for all (BM_PeerLocus). The margin query compared is the peers' own, control.margin(G):
locus.margin's (BM_PeerMargins: every crossover, the certified search and the Nyquist stability
verdict, no closed-loop poles, as python-control's margin and Octave's compute none); the full
report of `locus margins` and locus.stability_margins, with the closed-loop-pole second opinion
(BM_PeerMarginsFull), is timed too and printed with its own ratios under the table. Every time is CPU time per query (Google Benchmark's cpu_time for locus;
time.process_time for python-control; cputime for Octave), the interpreter start excluded, each
query repeated for at least --min-time seconds after one warm-up call.

  python-control: control.margin(G) and control.root_locus_map(G) (its default gains, roots
                  and branch sorting, no plot), G = control.tf(num, den), imported from
                  ../shared/peers/python-control (beside the repository; --python-control DIR
                  to change); skipped, saying so, when absent or when it does not import.
  Octave:         margin(G) and [r, k] = rlocus(G) (control package, G = tf(num, den)) in one
                  octave-cli process; skipped, saying so, when octave-cli or the package is
                  missing (bash cmake/install-deps.sh --peers installs both, SciPy and Matplotlib
                  for python-control too).

The headline margins (GM as a ratio, PM in degrees) of each tool are printed under the table.

Usage: /usr/bin/python3 tests/bench/peers_bench.py [path/to/peers_bench] [--min-time S]
       (default: build/bench/bin/peers_bench, else build/dev/bin/peers_bench)
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

REPO = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def parse_roots(text):
    if not text:
        return []
    out = []
    for item in text.split(";"):
        re, im = item.split(",")
        out.append(complex(float(re), float(im)))
    return out


def poly(roots):
    """Real coefficients (highest power first) of prod(s - r)."""
    c = [1.0 + 0j]
    for r in roots:
        c = [a - r * b for a, b in zip(c + [0j], [0j] + c)]
    return [x.real for x in c]


def pade44(delay):
    """[4/4] Pade approximant of exp(-T s): (num, den), highest power first."""
    n = 4
    c = [math.factorial(2 * n - k) * math.factorial(n) /
         (math.factorial(2 * n) * math.factorial(k) * math.factorial(n - k)) for k in range(n + 1)]
    den = [c[k] * delay ** k for k in range(n, -1, -1)]
    num = [c[k] * (-delay) ** k for k in range(n, -1, -1)]
    return num, den


def conv(a, b):
    out = [0.0] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            out[i + j] += x * y
    return out


def loops(bench):
    out = []
    text = subprocess.run([bench, "--loops"], check=True, capture_output=True, text=True).stdout
    for line in text.splitlines():
        name, gain, delay, zeros, poles = line.split("|")
        num = [float(gain) * x for x in poly(parse_roots(zeros))]
        den = poly(parse_roots(poles))
        delay = float(delay)
        if delay > 0:  # the peers' loop: the delay as a [4/4] Pade approximant
            pn, pd = pade44(delay)
            num, den = conv(num, pn), conv(den, pd)
        out.append({"name": name, "num": num, "den": den, "delay": delay})
    return out


def repeat(f, min_time):
    f()
    reps, t0 = 0, time.process_time()
    while time.process_time() - t0 < min_time or reps < 3:
        f()
        reps += 1
    return (time.process_time() - t0) / reps


def run_locus(bench, min_time):
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "locus.json")
        subprocess.run([bench, "--benchmark_filter=BM_Peer", f"--benchmark_min_time={min_time}",
                        f"--benchmark_out={path}", "--benchmark_out_format=json"],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        runs = json.load(open(path))["benchmarks"]
    out = {}
    for r in runs:
        kind = ("full" if r["name"].startswith("BM_PeerMarginsFull") else
                "margin" if r["name"].startswith("BM_PeerMargins") else "locus")
        scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3}[r["time_unit"]]
        out[(kind, r["label"])] = {"us": r["cpu_time"] * scale, "gm": r.get("gm"),
                                   "pm": r.get("pm_deg"), "points": r.get("points")}
    return out


def run_python_control(loop_list, directory, min_time):
    if not os.path.isdir(os.path.join(directory, "control")):
        return None, f"python-control skipped: no snapshot at {directory}"
    sys.path.insert(0, directory)
    try:
        import warnings
        warnings.simplefilter("ignore")
        import control  # noqa: E402
    except Exception as e:  # a missing SciPy or Matplotlib
        return None, f"python-control skipped: import failed ({type(e).__name__}: {e})"
    out = {}
    for l in loop_list:
        g = control.tf(l["num"], l["den"])
        m = control.margin(g)
        out[("margin", l["name"])] = {"us": 1e6 * repeat(lambda: control.margin(g), min_time),
                                      "gm": m[0], "pm": m[1]}
        out[("locus", l["name"])] = {
            "us": 1e6 * repeat(lambda: control.root_locus_map(g), min_time)}
    return out, f"python-control from {directory}"


OCTAVE_SCRIPT = r"""
pkg load control;
function t = cpu_per_call(f, min_time)
  f();
  reps = 0; t0 = cputime();
  while cputime() - t0 < min_time || reps < 3
    f(); reps = reps + 1;
  end
  t = (cputime() - t0) / reps;
end
loops = {%s};
for i = 1:numel(loops)
  G = tf(loops{i}{2}, loops{i}{3});
  [gm, pm] = margin(G);
  tm = cpu_per_call(@() margin_quiet(G), %g);
  tl = cpu_per_call(@() rlocus_quiet(G), %g);
  printf('%%s %%.6g %%.6g %%.10g %%.10g\n', loops{i}{1}, 1e6 * tm, 1e6 * tl, gm, pm);
end
"""


def run_octave(loop_list, min_time):
    exe = shutil.which("octave-cli")
    if exe is None:
        return None, "Octave skipped: octave-cli not found (bash cmake/install-deps.sh --peers)"
    vec = lambda v: "[" + " ".join("%.17g" % x for x in v) + "]"
    cells = ", ".join("{'%s', %s, %s}" % (l["name"], vec(l["num"]), vec(l["den"]))
                      for l in loop_list)
    with tempfile.TemporaryDirectory() as tmp:
        # margin and rlocus with output arguments do not plot.
        open(os.path.join(tmp, "rlocus_quiet.m"), "w").write(
            "function rlocus_quiet(G)\n  [r, k] = rlocus(G);\nend\n")
        open(os.path.join(tmp, "margin_quiet.m"), "w").write(
            "function margin_quiet(G)\n  [gm, pm, wg, wp] = margin(G);\nend\n")
        script = os.path.join(tmp, "peers.m")
        open(script, "w").write(OCTAVE_SCRIPT % (cells, min_time, min_time))
        p = subprocess.run([exe, "-q", "--no-gui", script], cwd=tmp, capture_output=True,
                           text=True)
    if p.returncode != 0:
        return None, "Octave skipped: " + (p.stderr.strip().splitlines() or ["failed"])[-1]
    out = {}
    for line in p.stdout.splitlines():
        f = line.split()
        if len(f) != 5:
            continue
        out[("margin", f[0])] = {"us": float(f[1]), "gm": float(f[3]), "pm": float(f[4])}
        out[("locus", f[0])] = {"us": float(f[2])}
    version = subprocess.run([exe, "--version"], capture_output=True, text=True).stdout
    return out, "Octave: " + (version.splitlines() or ["?"])[0]


def fmt_time(us):
    return f"{us / 1000:.2f} ms" if us >= 1000 else f"{us:.1f} µs"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("bench", nargs="?")
    ap.add_argument("--min-time", type=float, default=0.5)
    ap.add_argument("--python-control",
                    default=os.path.normpath(os.path.join(REPO, "..", "shared", "peers",
                                                          "python-control")))
    a = ap.parse_args()
    bench = a.bench
    if bench is None:
        for b in ("build/bench/bin/peers_bench", "build/dev/bin/peers_bench"):
            if os.access(os.path.join(REPO, b), os.X_OK):
                bench = os.path.join(REPO, b)
                break
    if bench is None or not os.access(bench, os.X_OK):
        sys.exit("peers_bench not found; build it or pass its path")
    print("load before:", os.getloadavg())
    loop_list = loops(bench)
    locus = run_locus(bench, a.min_time)
    pc, pc_note = run_python_control(loop_list, a.python_control, a.min_time)
    octave, oct_note = run_octave(loop_list, a.min_time)
    print("load after: ", os.getloadavg())
    print(pc_note)
    print(oct_note)
    ratio = lambda peer, key: (f"{peer[key]['us'] / locus[key]['us']:.0f}×"
                               if peer and key in peer else "—")
    print()
    print("| loop | locus margin | Octave | python-control | locus locus | Octave | python-control |")
    print("|---|---|---|---|---|---|---|")
    for l in loop_list:
        m, r = ("margin", l["name"]), ("locus", l["name"])
        print(f"| {l['name']} | {fmt_time(locus[m]['us'])} | {ratio(octave, m)} | "
              f"{ratio(pc, m)} | {fmt_time(locus[r]['us'])} ({locus[r]['points']:.0f} points) | "
              f"{ratio(octave, r)} | {ratio(pc, r)} |")
    print()
    print("full margin report (with the closed-loop poles, `locus margins`): loop, locus, "
          "Octave margin / it, python-control margin / it")
    for l in loop_list:
        m, f = ("margin", l["name"]), ("full", l["name"])
        if f not in locus:
            continue
        rel = lambda peer: (f"{peer[m]['us'] / locus[f]['us']:.0f}×" if peer and m in peer
                            else "—")
        print(f"  {l['name']:8} {fmt_time(locus[f]['us']):>9} {rel(octave):>6} {rel(pc):>6}")
    print()
    print("peer times per query (µs): loop, Octave margin, python-control margin, "
          "Octave rlocus, python-control root_locus_map")
    for l in loop_list:
        m, r = ("margin", l["name"]), ("locus", l["name"])
        t = lambda peer, key: f"{peer[key]['us']:.0f}" if peer and key in peer else "-"
        print(f"  {l['name']:8} {t(octave, m):>8} {t(pc, m):>8} {t(octave, r):>8} {t(pc, r):>8}")
    print()
    print("headline margins (GM ratio, PM deg): locus (exact delay) / Octave / python-control "
          "(Pade-4)")
    for l in loop_list:
        key = ("margin", l["name"])
        cell = lambda peer: (f"{peer[key]['gm']:.6g}, {peer[key]['pm']:.6g}"
                             if peer and key in peer else "-")
        print(f"  {l['name']:8} {cell(locus):>22} / {cell(octave):>22} / {cell(pc):>22}")


if __name__ == "__main__":
    main()
