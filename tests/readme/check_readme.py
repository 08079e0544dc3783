#!/usr/bin/env python3
"""Run the `$ locus ...` examples of a README and compare their output with the README's.

Usage:
    python3 tests/readme/check_readme.py README.md PATH/TO/locus
    python3 tests/readme/check_readme.py --self-test

Exit code: 0 when every example matches, 1 when one does not (each mismatch is listed with its
README line and a unified diff; also when the README has no example at all), 2 on bad usage.

Which blocks are examples
    A fenced code block (``` with or without a language tag) whose first non-empty line starts
    with `$ locus `. Each line starting with `$ ` is a command (a line ending in `\\` continues
    on the next one); the lines after it, up to the next `$ ` line or the end of the block, are
    its expected output. A block with only a command shows no output: the command must still
    succeed. Blocks whose first line does not start with `$ locus ` (synopses, `sh` recipes,
    TOML) are not run.

Exit codes
    Every command must exit 0, unless its (last) line carries a comment `# exit N` (as in
    `$ locus poles 'x*' 2>&1   # exit 2`): then it must exit N. bash ignores the comment, so
    the line can be pasted into a shell as shown.

Skipping
    A block is skipped only when the last non-blank line before its opening fence is
    `<!-- readme-test: skip (REASON) -->`; each of its commands is listed as skipped with REASON.

How a command runs
    Through `bash -c COMMAND`, with a directory holding a `locus` symlink to the given binary put
    first on PATH (so `locus` anywhere in the command, e.g. after a pipe, is the binary under
    test and its messages still say `locus`). The working directory is a fresh temporary
    directory per block (the commands of one block share it, in order) holding copies of the
    repository's `examples/` and `tests/data/` (copies, so files a command writes there do not
    touch the work tree); the repository is the folder of the README. Environment: LC_ALL=C,
    COLUMNS, DISPLAY and WAYLAND_DISPLAY unset, stdin /dev/null, stdout a pipe (no terminal),
    120 s time-out per command.

stdout and stderr
    Only stdout is compared. A command that shows its messages writes `2>&1` itself, as a shell
    user would, and then they are part of stdout in the order the program emits them (stderr
    is unbuffered, stdout is a pipe). The stderr of a failing command is printed for diagnosis.

Normalisation (applied to both the README's lines and the program's output)
    - trailing whitespace is stripped, and trailing blank lines are dropped;
    - the temporary directory's absolute path (as given and resolved) is replaced by `.`;
    - timings become `<time>`: a number with the unit ms, µs, us or ns (`12 ms`, `3.4 µs`);
      a number of seconds or minutes (`s`, `sec`, `min`) only after the words `in`, `took`
      or `elapsed` (`computed in 0.0267 s`, `in 1.2s`), so physical results in seconds
      (`delay 0.5 s`, `T_lag = 0.266483 s`, `at t = 56.257 s`) are compared digit for digit;
    - ISO dates (`2024-05-01`, optionally with `T12:30:00Z` or ` 12:30:00`) become `<date>`,
      and clock times HH:MM:SS[.fff] become `<time>`.
    Every other character, and every digit, must match.

Elision
    A README line that is exactly `...` (optionally indented) matches any number of output lines,
    none included. A README line that ends in ` ...` after other text matches one output line
    that starts with that text (after normalisation, indentation included), e.g.
    `  - assumes: ...`.

Output
    One line per example: `ok README.md:LINE COMMAND`, `FAIL README.md:LINE COMMAND` (followed
    by the reason and a unified diff of the README's lines, elisions filled in from the output
    where they match, against the output), or `skip README.md:LINE COMMAND (REASON)`; then a
    closing line `N passed, M failed` (`, K skipped` when K > 0).

Python 3.11 standard library only.
"""

from __future__ import annotations

import difflib
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

TIMEOUT_S = 120
COPIED_DIRS = ("examples", "tests/data")
SKIP_RE = re.compile(r"^\s*<!--\s*readme-test:\s*skip\s*\((.*)\)\s*-->\s*$")
FENCE_RE = re.compile(r"^\s{0,3}(`{3,})(.*)$")
EXIT_RE = re.compile(r"(?:^|\s)#(?:.*\s)?exit\s+(\d+)(?!\S)")

_NUM = r"[0-9]+(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?"
NORMALISERS = [
    # ISO date, optionally with a time and a zone.
    (re.compile(r"\b\d{4}-\d{2}-\d{2}(?:[T ]\d{2}:\d{2}(?::\d{2}(?:\.\d+)?)?(?:Z|[+-]\d{2}:?\d{2})?)?(?!\d)"),
     "<date>"),
    # Clock time.
    (re.compile(r"(?<![\d:.])\d{2}:\d{2}:\d{2}(?:\.\d+)?(?![\d:])"), "<time>"),
    # Seconds or minutes after a timing word: "computed in 0.0267 s", "took 3 s", "in 1.2s".
    (re.compile(r"\b(in|took|elapsed)(:?\s+)" + _NUM + r"\s?(?:s|sec|min)(?![\w])"), r"\1\2<time>"),
    # Sub-second units are only ever timings in locus's output.
    (re.compile(r"(?<![\w.])" + _NUM + r"\s?(?:ms|µs|us|ns)(?![\w])"), "<time>"),
]


@dataclass
class Example:
    line: int  # 1-based README line of the command
    command: str  # as given to bash (continuation lines kept)
    expected: list[str] = field(default_factory=list)
    exit_code: int = 0
    skip: str | None = None

    @property
    def display(self) -> str:
        return " ".join(part.strip() for part in self.command.replace("\\\n", " ").split())


@dataclass
class Block:
    line: int  # 1-based line of the opening fence
    examples: list[Example]
    skip: str | None


def parse_readme(text: str) -> list[Block]:
    lines = text.splitlines()
    blocks: list[Block] = []
    i = 0
    while i < len(lines):
        m = FENCE_RE.match(lines[i])
        if not m:
            i += 1
            continue
        fence = m.group(1)
        start = i
        j = i + 1
        while j < len(lines) and not re.match(r"^\s{0,3}" + fence + r"`*\s*$", lines[j]):
            j += 1
        body = lines[start + 1:j]
        i = j + 1
        first = next((k for k, l in enumerate(body) if l.strip()), None)
        if first is None or not body[first].startswith("$ locus "):
            continue
        skip = None
        k = start - 1
        while k >= 0 and not lines[k].strip():
            k -= 1
        if k >= 0:
            sm = SKIP_RE.match(lines[k])
            if sm:
                skip = sm.group(1).strip() or "no reason given"
        examples: list[Example] = []
        n = first
        while n < len(body):
            line = body[n]
            if line.startswith("$ "):
                cmd_lines = [line[2:]]
                cmd_at = start + 2 + n
                while cmd_lines[-1].endswith("\\") and n + 1 < len(body):
                    n += 1
                    cmd_lines.append(body[n])
                ex = Example(cmd_at, "\n".join(cmd_lines), skip=skip)
                em = EXIT_RE.search(cmd_lines[-1])
                if em:
                    ex.exit_code = int(em.group(1))
                examples.append(ex)
            elif examples:
                examples[-1].expected.append(line)
            n += 1
        blocks.append(Block(start + 1, examples, skip))
    return blocks


def normalise(lines: list[str], tmp_paths: list[str]) -> list[str]:
    out = []
    for line in lines:
        for p in tmp_paths:
            line = line.replace(p, ".")
        for rx, repl in NORMALISERS:
            line = rx.sub(repl, line)
        out.append(line.rstrip())
    while out and not out[-1]:
        out.pop()
    return out


def _kind(pattern: str) -> tuple[str, str]:
    if pattern.strip() == "...":
        return ("any", "")
    if pattern.endswith(" ...") and pattern[:-4].strip():
        return ("prefix", pattern[:-4])
    return ("exact", pattern)


def align(expected: list[str], actual: list[str]) -> tuple[bool, list[str]]:
    """Match with elisions. Returns (matches, the expected lines with elisions filled in).

    An edit distance in which `...` absorbs output lines for free and an unmatched README or
    output line costs 1 (a README line paired with a different output line also costs 1, so
    that the diff shows a changed digit as a -/+ pair); the lines match when the cost is 0.
    """
    kinds = [_kind(p) for p in expected]
    ne, na = len(expected), len(actual)
    inf = ne + na + 1

    def same(i: int, j: int) -> bool:
        kind, text = kinds[i]
        return actual[j] == text if kind == "exact" else actual[j].startswith(text)

    # cost[i][j]: the least cost of aligning expected[i:] with actual[j:].
    cost = [[inf] * (na + 1) for _ in range(ne + 1)]
    for i in range(ne, -1, -1):
        for j in range(na, -1, -1):
            if i == ne and j == na:
                cost[i][j] = 0
                continue
            best = inf
            if i < ne:
                if kinds[i][0] == "any":
                    best = min(best, cost[i + 1][j])
                    if j < na:
                        best = min(best, cost[i][j + 1])
                else:
                    if j < na:
                        best = min(best, cost[i + 1][j + 1] + (0 if same(i, j) else 1))
                    best = min(best, 1 + cost[i + 1][j])
            if j < na:
                best = min(best, 1 + cost[i][j + 1])
            cost[i][j] = best
    rendered: list[str] = []
    i = j = 0
    while i < ne or j < na:
        here = cost[i][j]
        if i < ne and kinds[i][0] == "any":
            if cost[i + 1][j] == here:  # the elision ends here
                i += 1
                continue
            if j < na and cost[i][j + 1] == here:  # it covers this output line
                rendered.append(actual[j])
                j += 1
                continue
        elif i < ne:
            if j < na and same(i, j) and cost[i + 1][j + 1] == here:
                rendered.append(actual[j])
                i, j = i + 1, j + 1
                continue
            if j < na and cost[i + 1][j + 1] + 1 == here:  # changed line
                rendered.append(expected[i])
                i, j = i + 1, j + 1
                continue
            if cost[i + 1][j] + 1 == here:  # README line missing from the output
                rendered.append(expected[i])
                i += 1
                continue
        j += 1  # an output line the README does not show
    return cost[0][0] == 0, rendered


def run_command(ex: Example, cwd: str, env: dict[str, str]) -> tuple[int | None, str, str]:
    proc = subprocess.Popen(["bash", "-c", ex.command], cwd=cwd, env=env, stdin=subprocess.DEVNULL,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    try:
        out, err = proc.communicate(timeout=TIMEOUT_S)
        rc: int | None = proc.returncode
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, err = proc.communicate()
        rc = None
    return rc, out.decode("utf-8", "replace"), err.decode("utf-8", "replace")


def check(readme: Path, binary: Path) -> int:
    text = readme.read_text(encoding="utf-8")
    repo = readme.resolve().parent
    blocks = parse_readme(text)
    where = str(readme)
    passed = failed = skipped = 0
    shim = tempfile.mkdtemp(prefix="readme-bin-")
    try:
        os.symlink(binary.resolve(), os.path.join(shim, "locus"))
        env = dict(os.environ)
        for name in ("COLUMNS", "DISPLAY", "WAYLAND_DISPLAY", "LINES"):
            env.pop(name, None)
        env["LC_ALL"] = "C"
        env["PATH"] = shim + os.pathsep + env.get("PATH", "")
        for block in blocks:
            if block.skip is not None:
                for ex in block.examples:
                    print(f"skip {where}:{ex.line} {ex.display} ({block.skip})")
                    skipped += 1
                continue
            work = tempfile.mkdtemp(prefix="readme-run-")
            try:
                for sub in COPIED_DIRS:
                    if (repo / sub).is_dir():
                        shutil.copytree(repo / sub, os.path.join(work, sub), symlinks=True)
                tmp_paths = sorted({work, os.path.realpath(work)}, key=len, reverse=True)
                for ex in block.examples:
                    rc, out, err = run_command(ex, work, env)
                    problems = []
                    if rc is None:
                        problems.append(f"timed out after {TIMEOUT_S} s")
                    elif rc != ex.exit_code:
                        problems.append(f"exit code {rc}, expected {ex.exit_code}")
                    expected = normalise(ex.expected, tmp_paths)
                    actual = normalise(out.splitlines(), tmp_paths)
                    diff: list[str] = []
                    if expected or rc is not None:
                        # A command shown without output is not compared, only its exit code.
                        if ex.expected and any(l.strip() for l in ex.expected):
                            ok, rendered = align(expected, actual)
                            if not ok:
                                problems.append("output differs from the README")
                                diff = list(difflib.unified_diff(
                                    rendered, actual, f"{where}:{ex.line} (README)",
                                    "output", lineterm="", n=2))
                    if problems:
                        failed += 1
                        print(f"FAIL {where}:{ex.line} {ex.display}")
                        for p in problems:
                            print(f"    {p}")
                        for d in diff:
                            print(f"    {d}")
                        if err.strip() and (rc != ex.exit_code or rc is None):
                            tail = err.strip().splitlines()[-10:]
                            print("    stderr:")
                            for t in tail:
                                print(f"      {t}")
                    else:
                        passed += 1
                        print(f"ok {where}:{ex.line} {ex.display}")
            finally:
                shutil.rmtree(work, ignore_errors=True)
    finally:
        shutil.rmtree(shim, ignore_errors=True)
    closing = f"{passed} passed, {failed} failed"
    if skipped:
        closing += f", {skipped} skipped"
    print(closing)
    if passed + failed + skipped == 0:
        print(f"no `$ locus ` example found in {where}", file=sys.stderr)
        return 1
    return 0 if failed == 0 else 1


# ---------------------------------------------------------------------------------------------
# Self-test: a fake README and a fake locus.

FAKE_LOCUS = r"""#!/usr/bin/env bash
case "$1" in
  pade)  printf 'Pade approximant [3/3] of exp(-0.5*s)\nden  [0.0010416666666666667, 0.025]   \n'
         printf 'computed in %s s, written in %ss; %s ms per pole, 3.4 us, at %s\n' \
           "$RANDOM.$RANDOM" "$RANDOM" "$RANDOM" "$(date -u +%Y-%m-%dT%H:%M:%SZ)"
         printf 'delay 0.5 s, T_lag = 0.266483 s\n\n' ;;
  lines) for i in 1 2 3 4 5; do echo "line $i"; done ;;
  where) echo "wrote $PWD/paper-out/report.md"; cat examples/x.txt tests/data/y.txt ;;
  bad)   echo "locus: error: MODEL, position 3" >&2; exit 2 ;;
  quiet) exit 0 ;;
  *)     echo "unknown" >&2; exit 2 ;;
esac
"""

# (line marker, expected status) pairs: each command line of FAKE_README below carries a tag.
FAKE_README = """# fake

Matches, with timings and dates that differ from the program's:

```
$ locus pade 0.5 3   # tag:ok-match
Pade approximant [3/3] of exp(-0.5*s)
den  [0.0010416666666666667, 0.025]
computed in 0.0267 s, written in 1.3s; 12 ms per pole, 3.4 µs, at 2020-01-02T03:04:05Z
delay 0.5 s, T_lag = 0.266483 s
```

A changed digit fails:

```text
$ locus pade 0.5 3   # tag:fail-digit
Pade approximant [3/3] of exp(-0.5*s)
den  [0.0010416666666666668, 0.025]
...
```

A physical result in seconds is not a timing:

```
$ locus pade 0.5 3   # tag:fail-seconds
...
delay 0.6 s, T_lag = 0.266483 s
```

Elisions, several commands in one block, a continuation line, paths and copied folders:

```
$ locus lines   # tag:ok-elide
line 1
  ...
line 5
$ locus lines | \\
    head -n 2   # tag:ok-continued
line 1
...
line 2
$ locus lines   # tag:ok-prefix
line ...
...
$ locus where   # tag:ok-where
wrote ./paper-out/report.md
from examples
from tests/data
$ locus lines   # tag:fail-missing
line 1
line 6
...
```

stderr only with `2>&1`, exit codes by annotation:

```
$ locus bad 2>&1   # exit 2   tag:ok-stderr
locus: error: MODEL, position 3
$ locus bad   # exit 2   tag:ok-nostderr
$ locus bad   # tag:fail-exit
$ locus quiet   # tag:ok-quiet
```

<!-- readme-test: skip (opens a window) -->
```
$ locus plot --show   # tag:skip
```

```sh
locus not-an-example
```
"""


def self_test() -> int:
    problems = []
    with tempfile.TemporaryDirectory(prefix="readme-selftest-") as tmp:
        root = Path(tmp)
        (root / "examples").mkdir()
        (root / "tests" / "data").mkdir(parents=True)
        (root / "examples" / "x.txt").write_text("from examples\n")
        (root / "tests" / "data" / "y.txt").write_text("from tests/data\n")
        fake = root / "fake-locus"
        fake.write_text(FAKE_LOCUS)
        fake.chmod(0o755)
        readme = root / "README.md"
        readme.write_text(FAKE_README, encoding="utf-8")

        def run(*args: str) -> subprocess.CompletedProcess:
            return subprocess.run([sys.executable, os.path.abspath(__file__), *args], cwd=root,
                                  capture_output=True, text=True, timeout=300)

        res = run("README.md", str(fake))
        lines = res.stdout.splitlines()
        tags = {}
        for n, l in enumerate(FAKE_README.splitlines(), 1):
            m = re.search(r"tag:(\S+)", l)
            if m:
                # A tag on a continuation line belongs to the command line above it.
                while not FAKE_README.splitlines()[n - 1].startswith("$ "):
                    n -= 1
                tags[n] = m.group(1)
        for n, tag in tags.items():
            want = {"ok": "ok", "fail": "FAIL", "skip": "skip"}[tag.split("-")[0]]
            got = [l.split()[0] for l in lines if re.match(rf"^\S+ README\.md:{n} ", l)]
            if got != [want]:
                problems.append(f"{tag} (line {n}): expected '{want}', got {got}")
        want_closing = f"{sum(t.startswith('ok') for t in tags.values())} passed, " \
                       f"{sum(t.startswith('fail') for t in tags.values())} failed, 1 skipped"
        if want_closing not in lines or lines[-1] != want_closing:
            problems.append(f"closing line: expected '{want_closing}', got '{lines[-1:] }'")
        if res.returncode != 1:
            problems.append(f"exit code with failures: expected 1, got {res.returncode}")
        if "+den  [0.0010416666666666667, 0.025]" not in res.stdout \
                or "-den  [0.0010416666666666668, 0.025]" not in res.stdout:
            problems.append("the changed digit is not shown as a unified diff")
        if "-line 6" not in res.stdout:
            problems.append("the missing line is not shown in the diff")

        # All passing: exit 0 and no skipped count.
        good = "\n".join(FAKE_README.split("A changed digit fails:")[0].splitlines()) + "\n"
        readme.write_text(good, encoding="utf-8")
        res = run("README.md", str(fake))
        if res.returncode != 0 or res.stdout.splitlines()[-1:] != ["1 passed, 0 failed"]:
            problems.append(f"all-pass README: exit {res.returncode}, output {res.stdout!r}")

        for args in ((), ("README.md",), ("README.md", str(root / "missing")),
                     ("missing.md", str(fake))):
            res = run(*args)
            if res.returncode != 2:
                problems.append(f"bad usage {args}: expected exit 2, got {res.returncode}")

    # Normalisation details.
    cases = {
        "computed in 0.0267 s, written in 1.3 s": "computed in <time>, written in <time>",
        "took 12 ms; 3.4 µs; 250ns": "took <time>; <time>; <time>",
        "delay 0.5 s, range 0.005 .. 172.787595947 rad/s": None,
        "DIVERGED       at t = 56.257 s": None,
        "tau0 0.14 s = 140 steps (0.14 s), 0.2 ms": "tau0 0.14 s = 140 steps (0.14 s), <time>",
        "run 2024-05-01 12:30:00.25 done": "run <date> done",
        "--param T1=5:0.2:49 10:20:30": "--param T1=5:0.2:49 <time>",
        "omega = 12.5 rad/s in 3 steps": None,
    }
    for text, want in cases.items():
        got = normalise([text], [])[0]
        if got != (text if want is None else want):
            problems.append(f"normalise({text!r}) = {got!r}, expected {want or text!r}")

    for p in problems:
        print(f"self-test: FAIL: {p}")
    print("self-test: " + ("passed" if not problems else f"{len(problems)} problem(s)"))
    return 0 if not problems else 1


def main(argv: list[str]) -> int:
    if argv == ["--self-test"]:
        return self_test()
    if len(argv) != 2 or argv[0].startswith("-"):
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    readme, binary = Path(argv[0]), Path(argv[1])
    if not readme.is_file():
        print(f"check_readme: no such README: {readme}", file=sys.stderr)
        return 2
    if not (binary.is_file() and os.access(binary, os.X_OK)):
        print(f"check_readme: not an executable file: {binary}", file=sys.stderr)
        return 2
    return check(readme, binary)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
