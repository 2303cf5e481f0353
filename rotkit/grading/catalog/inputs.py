"""The function exercises' fixed inputs, written once as data.

A function exercise's key reads its fixed inputs from a JSON file beside it
(:class:`~rotkit.grading.function_answers.RecordedInputs`); its ``FunctionSpec.derive`` says how
they were made. ``make inputs`` (``python -m rotkit.grading.catalog.inputs``) derives them again
and writes the files; ``--check`` only says which files are stale (their labels or shapes
changed, or a number moved by more than
:data:`~rotkit.grading.function_answers.INPUTS_TOL`), as the tests do. The last bits of a
derived number depend on the machine that derived it (its BLAS): the file is what every machine
runs and compares, so it is written again only when the derivation really changed.
"""

from __future__ import annotations

import argparse
import sys

from rotkit.grading.catalog import get, ids
from rotkit.grading.function_answers import FunctionSpec, RecordedInputs, inputs_differ


def recorded_specs() -> list[tuple[str, FunctionSpec]]:
    """``(exercise id, spec)`` of every function exercise whose inputs are recorded."""
    found = []
    for exercise_id in ids():
        ex = get(exercise_id)
        spec = ex.key.function if ex.has_key else None
        if spec is not None and isinstance(spec.cases, RecordedInputs):
            if spec.derive is None:
                raise RuntimeError(f"{exercise_id}: recorded inputs need derive= in its spec")
            found.append((exercise_id, spec))
    return found


def stale() -> dict[str, str]:
    """Exercise id → why its recorded inputs are not what its derivation makes (a missing
    file included); empty when every file is up to date."""
    out = {}
    for exercise_id, spec in recorded_specs():
        try:
            recorded = spec.cases()
        except FileNotFoundError:
            out[exercise_id] = f"{spec.cases.path.name} is missing"
            continue
        why = inputs_differ(recorded, spec.derive())
        if why is not None:
            out[exercise_id] = why
    return out


def write(only_stale: bool = True) -> list[str]:
    """Write the recorded inputs (by default only the stale ones); returns the files written."""
    todo = stale() if only_stale else {i: "" for i, _ in recorded_specs()}
    written = []
    for exercise_id, spec in recorded_specs():
        if exercise_id in todo:
            derive = spec.derive
            spec.cases.write(spec.reference, f"{derive.__module__}.{derive.__qualname__}",
                             spec.derive())  # fmt: skip
            written.append(str(spec.cases.path))
    return written


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="make inputs", description=__doc__.split("\n")[0])
    parser.add_argument("--check", action="store_true", help="only say which files are stale")
    parser.add_argument("--all", action="store_true", help="write every file, stale or not")
    args = parser.parse_args(argv)
    if args.check:
        found = stale()
        for exercise_id, why in sorted(found.items()):
            print(f"{exercise_id}: {why} (run make inputs)")
        return 1 if found else 0
    for path in write(only_stale=not args.all):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
