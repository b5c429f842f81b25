"""Shared helpers: run the built CLI on a shipped dataset and compare numbers.

MIXTOOL_CLI (set by ctest) is the built mixtool; the tests run from the source root."""
import csv
import json
import math
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
CLI = os.environ.get("MIXTOOL_CLI", str(ROOT / "build" / "release" / "tools" / "mixtool"))


def run_cli(*args, ok=True):
    """mixtool ARGS (--format json added), from the source root: (json or None, stderr, code)."""
    args = [str(a) for a in args]
    if ok:
        args += ["--format", "json"]
    r = subprocess.run([CLI, *args], cwd=ROOT, capture_output=True, text=True, timeout=300)
    if ok:
        assert r.returncode == 0, r.stderr
        return json.loads(r.stdout)
    assert r.returncode != 0
    return r.stderr, r.returncode


def read_csv(name):
    with open(ROOT / "datasets" / name, newline="") as f:
        return list(csv.DictReader(f))


def number(text):
    return float(text) if text not in ("", None) else math.nan


def same(a, b, rel=1e-12, path="value"):
    """a (from Python) equals b (the CLI's JSON) to full double precision (rel 1e-12):
    numbers, None for a missing / non-finite value, lists and dicts recursively."""
    if isinstance(b, dict):
        assert isinstance(a, dict), f"{path}: {a!r} is not a dict"
        for k in b:
            same(a[k], b[k], rel, f"{path}.{k}")
        return
    if isinstance(b, list):
        assert len(a) == len(b), f"{path}: length {len(a)} != {len(b)}"
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, rel, f"{path}[{i}]")
        return
    if b is None:
        assert a is None or (isinstance(a, float) and not math.isfinite(a)), f"{path}: {a!r} != None"
        return
    if isinstance(b, bool) or isinstance(b, str):
        assert a == b, f"{path}: {a!r} != {b!r}"
        return
    assert a is not None, f"{path}: None != {b!r}"
    assert math.isclose(float(a), float(b), rel_tol=rel, abs_tol=0.0) or float(a) == float(b), \
        f"{path}: {a!r} != {b!r}"


@pytest.fixture
def cli():
    return run_cli
