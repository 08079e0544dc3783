"""The Python examples (examples/python/) and the README's Python session run as shown.

The README's ```pycon blocks are doctests: each `>>> ` line runs and its output must match the
lines under it (ELLIPSIS: `...` stands for any text; NORMALIZE_WHITESPACE)."""

import doctest
import os
import pathlib
import re
import subprocess
import sys

import pytest

import locus

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples" / "python"


def run_example(name, *args, cwd):
    env = dict(os.environ)
    # the package under test (absolute: the example runs in another folder), then the rest
    paths = [str(pathlib.Path(locus.__file__).resolve().parents[1]), env.get("PYTHONPATH", "")]
    control_dir = os.environ.get("LOCUS_PYTHON_CONTROL", "")
    if control_dir and os.path.isdir(control_dir):
        paths.append(control_dir)
    env["PYTHONPATH"] = os.pathsep.join(p for p in paths if p)
    p = subprocess.run([sys.executable, str(EXAMPLES / name), *args], capture_output=True,
                       text=True, timeout=600, cwd=cwd, env=env)
    assert p.returncode == 0, p.stderr
    return p.stdout, p.stderr


def test_row6_design_study_prints_the_table_and_the_crossing(tmp_path):
    out, _ = run_example("row6_design_study.py", "--points", "5", cwd=tmp_path)
    rows = [line.split() for line in out.splitlines() if re.match(r"^\s*[01]\.\d\d\s", line)]
    assert [float(r[0]) for r in rows] == [0.5, 0.75, 1.0, 1.25, 1.5]
    # the phase margin falls as K_e grows
    pm = [float(r[1]) for r in rows]
    assert all(a > b for a, b in zip(pm, pm[1:]))
    m = re.search(r"K_e = ([0-9.]+) at ([0-9.]+) rad/s", out)
    c = locus.jw_crossings(locus.pilot.scenario("hess-row6").gain_function)[0]
    assert float(m.group(1)) == pytest.approx(c.gain, rel=1e-6)
    assert float(m.group(2)) == pytest.approx(c.omega_rad_s, rel=1e-6)
    m = re.search(r"45 deg phase margin: ([0-9.]+)", out)
    k45 = float(m.group(1))
    # printed to 6 decimals; dPM/dK_e is about -33 deg per unit there: 45 deg to 1e-4
    assert locus.sweep("hess-row6", {"K_e": [k45]}, measures=["phase_margin_deg"])[
        "phase_margin_deg"][0] == pytest.approx(45.0, abs=1e-4)


def test_row6_design_study_plot(tmp_path):
    pytest.importorskip("matplotlib")
    out, _ = run_example("row6_design_study.py", "--points", "3", "--plot", "pm.png",
                         cwd=tmp_path)
    assert (tmp_path / "pm.png").stat().st_size > 1000 and "wrote pm.png" in out


def test_control_interop_example(tmp_path, control):
    out, _ = run_example("control_interop.py", cwd=tmp_path)
    assert "locus, exact delay:" in out and "python-control, Pade 8:" in out
    m = re.search(r"largest difference to python-control ([0-9.e+-]+)", out)
    assert float(m.group(1)) < 1e-8


def readme_sessions():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"^```pycon\n(.*?)^```", text, flags=re.S | re.M)
    return blocks


def test_readme_python_sessions_are_doctests():
    blocks = readme_sessions()
    assert blocks, "README.md has no ```pycon block"
    parser = doctest.DocTestParser()
    flags = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE
    runner = doctest.DocTestRunner(optionflags=flags)
    globs = {}
    for i, block in enumerate(blocks):
        test = parser.get_doctest(block, globs, f"README.md pycon block {i + 1}", "README.md", 0)
        runner.run(test, clear_globs=False)
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{result.failed} of {result.attempted} README examples differ"
