#!/usr/bin/env python3
"""A fuzzer of whole `locus` command lines.

Random subcommands, options and values, drawn from a grammar of the CLI that is read from the
built binary itself (`locus --help` lists the subcommands, `locus SUB --help` their options and
positionals), so new commands and options are fuzzed without editing this file. Values come
from pools chosen by the option's name (ranges, outputs, counts, seeds, times, parameters) and
a shared pool of hostile values (huge, tiny, subnormal, negative, nan, inf, empty, garbage,
special files: a FIFO, a directory, /dev/zero, /dev/null, a missing file, deep nesting).

Every command line must
  * end with exit code 0, 1 or 2 (no signal, no other code),
  * answer within --timeout seconds (no hang),
  * print no "internal error" (an uncaught library exception),
  * on a non-zero exit, leave nothing in its output folder (the working folder of the run,
    where every output path points): no file, no hidden temporary,
  * on exit 2, print nothing on stdout.
A command line that breaks a rule is a finding: it is printed, written (JSON, one a line) to
--findings, and the run ends with exit code 1. The run is reproducible from --seed.

  cli_fuzz.py --locus build/dev/bin/locus [--seconds 20] [--cases N] [--seed 1]
              [--timeout 20] [--findings FILE] [--skip paper,...] [--data tests/data]
"""

import argparse
import json
import os
import random
import re
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def help_text(locus, args):
    r = subprocess.run([locus] + args + ["--help"], capture_output=True, text=True, timeout=60)
    return r.stdout


def parse_subcommands(text):
    out = []
    on = False
    for line in text.splitlines():
        if line.startswith("Subcommands:") or line.startswith("SUBCOMMANDS:"):
            on = True
            continue
        if on:
            m = re.match(r"^\s+([a-z][a-z0-9-]*)[,\s]", line + " ")
            if m:
                out.append(m.group(1))
            elif line.strip() and not line.startswith(" "):
                on = False
    return out


def parse_options(text):
    """(options, positionals): options as (name, takes_value), positionals as names."""
    options, positionals = [], []
    section = None
    for line in text.splitlines():
        s = line.strip()
        if re.match(r"^(OPTIONS|Options):", s):
            section = "options"
            continue
        if re.match(r"^(POSITIONALS|Positionals):", s):
            section = "positionals"
            continue
        if not line.startswith(" ") and s:
            section = None if not s.endswith(":") else section
        if section == "positionals":
            m = re.match(r"^\s{1,4}([A-Z][A-Z_]*)\s", line + " ")
            if m:
                positionals.append(m.group(1))
        elif section == "options":
            m = re.match(r"^\s{1,4}((?:-[A-Za-z],\s*)?--[a-z][a-z0-9-]*)(.*)$", line)
            if not m:
                continue
            names = [n.strip() for n in m.group(1).split(",")]
            long_name = [n for n in names if n.startswith("--")][0]
            if long_name in ("--help", "--version"):
                continue
            rest = m.group(2)
            takes = bool(re.match(r"^\s*(\[[^\]]*\]\s*)?[A-Z][A-Z_:]*", rest))
            options.append((long_name, takes, "REQUIRED" in rest))
    return options, positionals


class Pools:
    def __init__(self, rnd, base, data, smoke=False):
        self.r = rnd
        # The smoke run leaves out models of degree >= 200: their frequency analyses are
        # bounded (tol::kSearch*) but take seconds, minutes under the sanitizers.
        self.smoke = smoke
        self.base = base
        self.data = data
        self.fifo = os.path.join(base, "a-fifo")
        if not os.path.exists(self.fifo):
            os.mkfifo(self.fifo)
        self.folder = os.path.join(base, "a-folder.toml")
        os.makedirs(self.folder, exist_ok=True)
        # A copy of the test data: a random output option may name one of these files, and
        # the tree's own data must never be overwritten.
        copy = os.path.join(base, "data")
        shutil.copytree(data, copy, symlinks=True)
        data = copy
        self.data = copy
        self.files = []
        for d, _, names in os.walk(data):
            for n in names:
                if n.endswith((".toml", ".mtx", ".csv", ".json")):
                    self.files.append(os.path.join(d, n))
        self.files.sort()

    def number(self):
        r = self.r
        return r.choice([
            "0", "1", "-1", "2", "0.5", "10", "100", "1e3", "1e6", "1e-3", "1e-9",
            "1e300", "1e308", "1.7976931348623157e308", "-1e308", "1e-300", "1e-310",
            "4.9e-324", "3e-308", "1e-320", "1e309", "-0", "nan", "NaN", "inf", "-inf",
            "", " ", "abc", "1e", "0x10", "1,5", "2147483648", "-2147483649",
            "9223372036854775808", "18446744073709551616", "1e19", "3.14159", "-7",
            str(r.randint(-5, 100)), f"{r.uniform(1, 10):.6g}e{r.randint(-330, 310)}",
            repr(r.uniform(-10, 10)),
        ])

    def integer(self):
        r = self.r
        return r.choice([
            "0", "1", "2", "3", "-1", "10", "100", "1000", "100000", "1000000", "1e9",
            "2147483647", "2147483648", "4294967296", "-2147483648", "9223372036854775807",
            "99999999999999999999", "1.5", "", "x", str(r.randint(-3, 5000)),
        ])

    def range_(self):
        a, b = self.number(), self.number()
        return self.r.choice([
            f"{a}:{b}", f"{a}:{b}", "1:2", "0.1:10", "1e-3:1e3", "2:1", "1:1", "1e-310:1e-305",
            "1e308:-1e308", "-1e308:1e308", "1e-300:1e300", ":", "1:", ":2", "1:2:3", "a:b",
            "1e-320:1", "0:1", a,
        ])

    def output(self, exts):
        r = self.r
        name = r.choice(["out", "o", "a b", "x.y", ".hidden", "dup"])
        ext = r.choice(exts + [".txt", "", ".PNG", ".csv.json"])
        return r.choice([
            name + ext, name + ext, os.path.join("sub", name + ext),
            os.path.join("no-such-folder", name + ext), "a-dir" + ext + "/", ".",
            "dup" + (exts[0] if exts else ".csv"), "/dev/null", "/dev/full",
            os.path.join("..", os.path.basename(os.getcwd()), "dup" + (exts[0] if exts else "")),
        ])

    def expression(self):
        r = self.r
        depth = r.choice([5, 150, 199, 200, 201, 300, 5000])
        return r.choice([
            "1/(s*(s+1))", "0.77*exp(-0.5*s)/s", "K*exp(-tau*s)/(s*(s+1))", "1/(s^2+1)",
            "10/((s+1)*(s+2)*(s+3))", "(s+1)/(s^3+2*s^2+3*s+4)", "exp(-1e-320*s)/(s+1)",
            "exp(-3e-308*s)/(s+1)", "exp(-1e6*s)/(s+1)", "1e300/(s+1e-300)",
            "1/(s+1)^60", "1/((s+1e-8)*(s+1e8))", "s", "0", "1", "-1/(s-1)", "1/s^2",
            "(" * depth + "s" + ")" * depth, "-" * depth + "s",
            "exp(-" * min(depth, 400) + "s" + ")" * min(depth, 400), "1/(s+1", "s+", "",
            "1/(s*(s+1))*exp(-0.1*s)", "K/(s+a)", "hess-row6", "hess-row1", "no-such-scenario",
            "s^-1", "(s+1)^1001", "1e-200*1e-200/(s+1)",
        ] + ([] if self.smoke else ["1/(s^1000+1)", "1/(s^200+1)", "1/(s+1)^300"]))

    def model(self):
        r = self.r
        k = r.random()
        if k < 0.55:
            return self.expression()
        if k < 0.85 and self.files:
            return r.choice(self.files)
        return r.choice([self.fifo, self.folder, "/dev/zero", "/dev/null", "missing.toml",
                         "/", "a-fifo", os.path.join(self.data, "scenario")])

    def param(self):
        return self.r.choice(["K=1", "tau=0.1", "K=2", "a=3", "=1", "K=", "K", "K=nan",
                              "K=1e309", "s=1", "exp=2", "K=1,tau=2", "K=1e-320", "K=-1",
                              "K=1:2:5", "K=1,K=2"])

    def sane(self, o):
        """A value that the option accepts in ordinary use, so that the command runs on to its
        computation and its outputs (most command lines should get that far)."""
        r = self.r
        if any(w in o for w in ("range", "band", "window")):
            return r.choice(["0.1:10", "0.5:20", "1:2", "0.01:100"])
        if "lim" in o:  # --xlim, --ylim
            return r.choice(["0.1:10", "-2:2", "-60:20", "0:30", "-400:0"])
        if "gains" in o:
            return r.choice(["0:10", "0.1:100", "1:2"])
        if "csv" in o:
            return r.choice(["out.csv", "sub/o.csv", "dup.csv"])
        if "json" in o:
            return r.choice(["out.json", "dup.json"])
        if "plot" in o or "svg" in o or "png" in o:
            return r.choice(["p.png", "sub/p.svg", "dup.png"])
        if o == "--out":
            return r.choice(["out.csv", "out.json", "outdir"])
        if "param" in o or o in ("--set", "--vary"):
            return r.choice(["K=1:2:3", "K=2", "T1=5:0.2:3", "K=1"])
        if "measure" in o:
            return r.choice(["margins", "gm_db,pm_deg", "stable"])
        if "delay" in o:
            return r.choice(["exact", "pade:3", "0.1"])
        if any(w in o for w in ("seed", "points", "count", "components", "order", "samples",
                                "steps", "max", "degree", "turns", "jobs", "n-")):
            return r.choice(["1", "3", "10", "50"])
        if any(w in o for w in ("time", "warmup", "step", "dwell")):
            return r.choice(["20", "5", "0.01", "1"])
        return r.choice(["1", "0.5", "2", "10", "0.1"])

    def value(self, option):
        o = option.lower()
        r = self.r
        if r.random() < 0.5:
            return self.sane(o)
        if r.random() < 0.1:
            return r.choice([self.number(), self.model(), self.param(), ""])
        if any(w in o for w in ("range", "band", "gains", "window", "lim")):
            return self.range_()
        if "csv" in o:
            return self.output([".csv"])
        if "json" in o:
            return self.output([".json"])
        if "plot" in o or o == "--out" or "svg" in o or "png" in o:
            return self.output([".png", ".svg", ".csv", ".json", ""])
        if "forcing" in o or "file" in o or "mtx" in o:
            return self.model()
        if "param" in o or o in ("--set", "--vary"):
            return self.param()
        if "shard" in o:
            return r.choice(["1/2", "2/2", "0/2", "3/2", "1/0", "a/b", "1", "-1/2", "1/1e9"])
        if any(w in o for w in ("seed", "points", "count", "components", "order", "samples",
                                "steps", "max", "degree", "turns", "jobs", "n-")):
            return self.integer()
        return self.number()


def build_case(rnd, pools, grammar, skip):
    subs = [s for s in grammar if s not in skip]
    sub = rnd.choice(subs)
    options, positionals = grammar[sub]
    argv = [sub]
    chosen = [o for o in options if o[2] and rnd.random() < 0.95]
    for _ in range(rnd.choice([0, 1, 1, 2, 2, 3, 4, 6])):
        if options:
            o = rnd.choice(options)
            if o not in chosen or rnd.random() < 0.05:
                chosen.append(o)
    rnd.shuffle(chosen)
    for name, takes, _ in chosen:
        argv.append(name)
        if takes:
            argv.append(pools.value(name))
    if rnd.random() < 0.05:
        argv.append(rnd.choice(["--no-such-option", "-x", "extra", "--", "--json"]))
    if positionals or rnd.random() < 0.1:
        n = len(positionals) if positionals else 1
        if "SHARDS" in positionals:
            n = rnd.choice([1, 2, 3])
        if rnd.random() < 0.3:
            argv.append("--")
        for p in (positionals or ["X"]) * (n if "SHARDS" in positionals else 1):
            if p == "SHARDS":
                argv.append(rnd.choice(pools.files + [pools.fifo, pools.folder, "missing.csv"]))
            elif p in ("P", "Q", "N", "ORDER") or p.endswith("ORDER"):
                argv.append(pools.integer())
            elif p == "DELAY" or p.startswith("T"):
                argv.append(pools.number())
            else:
                argv.append(pools.model())
    if rnd.random() < 0.03:
        argv = argv[:1] + rnd.sample(argv[1:], len(argv) - 1)
    return argv


def run_case(locus, argv, base, timeout):
    """(rc or None, stdout, stderr, elapsed, out_left)."""
    work = tempfile.mkdtemp(prefix="case-", dir=base)
    os.makedirs(os.path.join(work, "sub"))
    os.makedirs(os.path.join(work, "a-dir.csv"))
    before = set(os.listdir(work))
    start = time.monotonic()
    p = subprocess.Popen([locus] + argv, cwd=work, stdin=subprocess.DEVNULL,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         start_new_session=True)
    try:
        out, err = p.communicate(timeout=timeout)
        rc = p.returncode
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        out, err = p.communicate()
        rc = None
    elapsed = time.monotonic() - start
    left = []
    for d, dirs, names in os.walk(work):
        rel = os.path.relpath(d, work)
        for n in names + [x for x in dirs if rel != "." or x not in before]:
            path = os.path.normpath(os.path.join(rel, n))
            if path not in before:
                left.append(path)
    shutil.rmtree(work, ignore_errors=True)
    return rc, out.decode(errors="replace"), err.decode(errors="replace"), elapsed, left


def check(rc, out, err, left, timeout):  # noqa: C901
    if rc is None:
        return f"no answer within {timeout} s"
    if rc < 0:
        return f"killed by signal {-rc} ({signal.Signals(-rc).name})"
    if rc not in (0, 1, 2):
        return f"exit code {rc}"
    if "internal error" in err:
        return "internal error: " + err.strip().splitlines()[-1][:300]
    if rc != 0 and left:
        return f"exit {rc} but left {left[:5]}"
    if rc == 2 and out.strip():
        return "exit 2 but printed on stdout: " + out[:200]
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--locus", required=True)
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--cases", type=int, default=0, help="stop after N cases (0: by time)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=20.0)
    ap.add_argument("--findings", default="")
    ap.add_argument("--skip", default="", help="subcommands not to fuzz, comma-separated")
    ap.add_argument("--data", default=os.path.join(ROOT, "tests", "data"),
                    help="test data to draw input files from (copied: never written)")
    ap.add_argument("--max-findings", type=int, default=50)
    ap.add_argument("--smoke", action="store_true",
                    help="the CTest run: no models of degree >= 200 (slow by design)")
    a = ap.parse_args()
    locus = os.path.abspath(a.locus)
    rnd = random.Random(a.seed)
    grammar = {}
    for sub in parse_subcommands(help_text(locus, [])):
        grammar[sub] = parse_options(help_text(locus, [sub]))
    if not grammar:
        print("cli_fuzz: no subcommands found in locus --help", file=sys.stderr)
        return 2
    skip = set(s for s in a.skip.split(",") if s)
    base = tempfile.mkdtemp(prefix="locus-cli-fuzz-")
    pools = Pools(rnd, base, os.path.abspath(a.data), a.smoke)
    findings = []
    count = 0
    start = time.monotonic()
    codes = {}
    try:
        while True:
            if a.cases and count >= a.cases:
                break
            if not a.cases and time.monotonic() - start >= a.seconds:
                break
            argv = build_case(rnd, pools, grammar, skip)
            rc, out, err, elapsed, left = run_case(locus, argv, base, a.timeout)
            count += 1
            codes[rc] = codes.get(rc, 0) + 1
            why = check(rc, out, err, left, a.timeout)
            if why:
                f = {"argv": argv, "why": why, "rc": rc, "seconds": round(elapsed, 2),
                     "stderr": err[-500:]}
                findings.append(f)
                line = " ".join(shlex.quote(x) for x in argv)
                if len(line) > 300:
                    line = line[:300] + "... (" + str(len(line)) + " characters)"
                print("FINDING: locus " + line + "\n  " + why, flush=True)
                if a.findings:
                    with open(a.findings, "a") as fh:
                        fh.write(json.dumps(f) + "\n")
                if len(findings) >= a.max_findings:
                    break
    finally:
        shutil.rmtree(base, ignore_errors=True)
    hours = (time.monotonic() - start) / 3600
    print(f"cli_fuzz: {count} command lines in {hours:.3f} h over {len(grammar)} subcommands, "
          f"exit codes {dict(sorted(codes.items(), key=lambda kv: str(kv[0])))}, "
          f"{len(findings)} finding(s), seed {a.seed}")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
