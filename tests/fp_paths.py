"""Floating-point paths: environments under which this machine's NumPy computes other last
bits than the test process does, for the tests that one side (a grading kernel, a student's
laptop) may compute on another path than the other (the grader, the instructor).

OpenBLAS picks its kernels (``ddot``, behind ``np.linalg.norm``) at load time from what it
detects of the CPU, or from ``OPENBLAS_CORETYPE``; two cores types that round a sum of four
products otherwise are two machines, as far as the last bit goes. Which types differ depends
on the CPU: :func:`differing_pair` finds, among types every x86-64 CPU runs, two that give
other bits here (a probe of norms computed in a subprocess under each)."""

from __future__ import annotations

import functools
import json
import os
import platform
import subprocess
import sys

import numpy as np

#: OpenBLAS core types every x86-64 CPU can run (no AVX-512: SkylakeX dies of SIGILL where
#: the CPU has none), the usual ones first.
CORETYPES = ("Haswell", "Prescott", "Sandybridge", "Nehalem", "Core2", "Zen")

#: NumPy's own dispatch turned down to its baseline (a CPU without AVX2).
NUMPY_BASELINE = {"NPY_DISABLE_CPU_FEATURES": "X86_V3"}

#: Prints the probe: a hash of norms, which OpenBLAS's ``ddot`` computes (also run as a cell
#: of a graded notebook, to see which path its kernel took).
PROBE = """
import hashlib, json, numpy as np
rng = np.random.default_rng(1)
norms = [float(np.linalg.norm(v)) for v in rng.normal(size=(64, 4))]
print("fp-probe", json.dumps(hashlib.sha256(np.array(norms).tobytes()).hexdigest()))
"""


def probe_of(text: str) -> str | None:
    """The probe printed in ``text`` (None: none)."""
    for line in text.splitlines():
        if line.startswith("fp-probe "):
            return json.loads(line.split(" ", 1)[1])
    return None


def environment(**extra) -> dict:
    """This process's environment with ``extra`` set (and no inherited OpenBLAS type)."""
    env = {k: v for k, v in os.environ.items() if k not in ("OPENBLAS_CORETYPE",)}
    env.update(extra)
    return env


@functools.cache
def probe(coretype: str | None) -> str:
    env = environment(**({"OPENBLAS_CORETYPE": coretype} if coretype else {}))
    out = subprocess.run([sys.executable, "-c", PROBE], env=env, capture_output=True,
                         text=True, timeout=120, check=True)  # fmt: skip
    return probe_of(out.stdout)


@functools.cache
def differing_pair() -> tuple[str, str]:
    """Two OpenBLAS core types whose norms differ in their last bits on this machine (an
    AssertionError if none do: then this machine cannot show the bug these tests are for)."""
    assert platform.machine() in ("x86_64", "AMD64"), "the core types are x86-64's"
    seen: dict[str, str] = {}
    for coretype in CORETYPES:
        bits = probe(coretype)
        for other, other_bits in seen.items():
            if other_bits != bits:
                return other, coretype
        seen[coretype] = bits
    raise AssertionError(f"no two of {CORETYPES} round otherwise on this machine")


#: How another machine computes the same numbers: a few units in the last place apart
#: (another BLAS's order of summation), or up to 1e-10 of themselves apart (another algorithm,
#: another library).
NUDGES = ("ulps", "relative")


def nudged(data, how: str, rng):
    """``data`` (plain: lists, floats, dicts) with every float moved as another machine may
    compute it (an exact zero moves by a few ulps of 1: a zero computed otherwise is ±1e-17)."""
    if type(data) is float:
        if how == "ulps":
            scale = np.spacing(max(abs(data), 1.0)) if data == 0.0 else np.spacing(abs(data))
            return float(data + int(rng.integers(-4, 5)) * scale)
        return float(data * (1.0 + rng.uniform(-1e-10, 1e-10)))
    if type(data) is list:
        return [nudged(v, how, rng) for v in data]
    if type(data) is dict:
        return {k: nudged(v, how, rng) for k, v in data.items()}
    return data
