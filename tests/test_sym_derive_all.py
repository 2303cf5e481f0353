"""derive_all runs every derivation of the lecture with cheap steps only, and rotkit stays
light to import. (How long it takes, cold and warm: benchmarks/bench_latency.py.)"""

import subprocess
import sys
from pathlib import Path

import sympy as sp

from rotkit.sym import derive_all

ROOT = Path(__file__).resolve().parents[1]


def run_python(code):
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT
    ).stdout


def _check_complete(results):
    assert results["rot_z"][0, 1] == -sp.sin(sp.Symbol("phi", real=True))
    assert results["exercise_3_2"]["a"] == sp.Matrix([[0, 0, 1], [1, 0, 0], [0, 1, 0]])
    assert results["cost_table"]["matrices"].total == 45
    assert results["cost_table"]["quaternions"].total == 28
    assert len(results["eq11e_unit_products"]) == 6


def test_derive_all_is_complete():
    _check_complete(derive_all())


#: The general simplifiers, slow and unbounded on the lecture's matrices.
GENERAL = ("simplify", "trigsimp", "nsimplify", "radsimp", "fu")
#: The largest expression derive_all may hand one of them (count_ops): an entry, not a matrix.
CHEAP_OPS = 12


def test_derive_all_uses_only_cheap_simplifications(monkeypatch):
    """What keeps derive_all fast, checked by what it does rather than by a clock: the
    general simplifiers are only ever handed single small entries (the log's θ/(2 sin θ)
    factor, entry by entry); the rest is expand and targeted substitution."""
    handed = []

    def recording(name):
        original = getattr(sp, name)

        def simplifier(expr, *args, **kwargs):
            handed.append((name, sp.count_ops(expr), isinstance(expr, sp.MatrixBase)))
            return original(expr, *args, **kwargs)

        monkeypatch.setattr(sp, name, simplifier)

    for name in GENERAL:
        recording(name)
    _check_complete(derive_all())
    assert handed, "the log's entries are simplified one by one"
    too_big = [h for h in handed if h[1] > CHEAP_OPS or h[2]]
    assert not too_big, too_big


def test_derive_all_cold_in_fresh_interpreter():
    """The first call (no caches) in a new process, as a notebook's kernel makes it: every
    derivation is there."""
    code = (
        "import rotkit.sym as s; r = s.derive_all();"
        " print(len(r), r['cost_table']['quaternions'].total)"
    )
    assert run_python(code).split() == [str(len(derive_all())), "28"]


def test_import_rotkit_does_not_import_sympy_derivations():
    code = "import sys, rotkit; print('rotkit.sym' in sys.modules)"
    assert run_python(code).strip() == "False"
