"""pytest set-up for the Python package tests (run by CTest: python.pytest).

Environment (set by tests/CMakeLists.txt):
  PYTHONPATH            the build tree's python/ folder (the package locus and its extension)
  LOCUS_CLI             the built `locus` command, for the tests that compare with its JSON
  LOCUS_PYTHON_CONTROL  a python-control snapshot to import in the comparisons (optional)
"""

import json
import os
import subprocess
import sys

import pytest

_control_dir = os.environ.get("LOCUS_PYTHON_CONTROL", "")
if _control_dir and os.path.isdir(_control_dir) and _control_dir not in sys.path:
    sys.path.append(_control_dir)


def _cli():
    path = os.environ.get("LOCUS_CLI", "")
    return path if path and os.access(path, os.X_OK) else None


@pytest.fixture
def locus_cli():
    """Runs the locus command with arguments and returns (rc, stdout, stderr)."""
    path = _cli()
    if path is None:
        pytest.skip("LOCUS_CLI is not set: no locus command to compare with")

    def run(*args):
        p = subprocess.run([path, *args], capture_output=True, text=True, timeout=600)
        return p.returncode, p.stdout, p.stderr

    return run


@pytest.fixture
def locus_json(locus_cli):
    """Runs the locus command and parses its JSON stdout."""

    def run(*args):
        rc, out, err = locus_cli(*args)
        assert rc == 0, err
        return json.loads(out)

    return run


@pytest.fixture
def control():
    """python-control, or the test is skipped."""
    try:
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            import control as ct
    except ImportError as e:
        pytest.skip(f"python-control is not importable ({e})")
    return ct
