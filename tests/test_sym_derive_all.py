"""derive_all runs every derivation of the lecture, fast, and rotkit stays light to import."""

import subprocess
import sys
import time
from pathlib import Path

import sympy as sp

from rotkit.sym import derive_all

ROOT = Path(__file__).resolve().parents[1]


def run_python(code):
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT
    ).stdout


def test_derive_all_is_fast_and_complete():
    start = time.perf_counter()
    results = derive_all()
    elapsed = time.perf_counter() - start
    assert elapsed < 5.0
    assert results["rot_z"][0, 1] == -sp.sin(sp.Symbol("phi", real=True))
    assert results["exercise_3_2"]["a"] == sp.Matrix([[0, 0, 1], [1, 0, 0], [0, 1, 0]])
    assert results["cost_table"]["matrices"].total == 45
    assert results["cost_table"]["quaternions"].total == 28
    assert len(results["eq11e_unit_products"]) == 6


def test_derive_all_cold_in_fresh_interpreter():
    """The first call (no caches) in a new process, as a benchmark would run it."""
    code = (
        "import time; import rotkit.sym as s; t = time.perf_counter(); s.derive_all();"
        " print(time.perf_counter() - t)"
    )
    assert float(run_python(code)) < 5.0


def test_import_rotkit_does_not_import_sympy_derivations():
    code = "import sys, rotkit; print('rotkit.sym' in sys.modules)"
    assert run_python(code).strip() == "False"
