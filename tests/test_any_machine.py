"""A grade that holds on any machine: nothing that crosses between two processes (a kernel and
the grader, a student's laptop and the instructor's commitments) is compared to its last bit.

- A function exercise's records made by a kernel on another floating-point path (another
  OpenBLAS kernel) are this exercise's inputs to the grader, and get full marks.
- A right answer perturbed by a few units in the last place, or by 1e-10 relative, is judged
  as the exact one, by the key-less self-check and by the grader; each classic mistake
  perturbed the same way is still named, with the same code.
- The kernel gets its numbers from the grader as data (never drawn again on its side).
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from rotkit.grading import catalog
from tests import fp_paths
from tests.notebooks import solution_function_source


def _functions():
    course = [i for a in catalog.MODULES for i in catalog.assignment_ids(a)]
    return [i for i in course if catalog.get(i).kind == "function"]


_RUN = """
import json, sys
import numpy as np
import rotkit as rk
from rotkit.grading import catalog
from rotkit.grading.function_answers import run_function
exercise_id, name, code = sys.argv[1:]
space = {"np": np, "rk": rk}
exec(code, space)
print(json.dumps(run_function(catalog.get(exercise_id).key.function, space[name])))
"""


def _records_on(coretype: str, exercise_id: str) -> dict:
    """The records of the solution's function, run by a process on that OpenBLAS path."""
    env = fp_paths.environment(OPENBLAS_CORETYPE=coretype)
    argv = [sys.executable, "-c", _RUN, exercise_id, *solution_function_source(exercise_id)]
    out = subprocess.run(argv, env=env, capture_output=True, text=True, timeout=300, check=True)
    return json.loads(out.stdout)


@pytest.mark.parametrize("exercise_id", _functions())
def test_a_kernel_on_another_blas_path_runs_this_exercises_inputs(exercise_id):
    """The solution's function, run by a kernel whose OpenBLAS takes other kernels than the
    grader's (both ways round), is right on all of the exercise's inputs."""
    from rotkit.grading.function_answers import check_function_data

    spec = catalog.get(exercise_id).key.function
    for coretype in fp_paths.differing_pair():
        verdict = check_function_data(spec, _records_on(coretype, exercise_id))
        assert verdict.passed, (coretype, verdict.message)


def test_the_recorded_inputs_are_what_their_derivation_makes():
    """Every function exercise reads its fixed inputs from its file, and the file holds what
    its derivation makes (the labels exactly, the numbers but for their last bits): a
    changed derivation fails here until ``make inputs`` writes it again."""
    from rotkit.grading.catalog import inputs
    from rotkit.grading.function_answers import RecordedInputs

    specs = dict(inputs.recorded_specs())
    assert sorted(specs) == sorted(_functions())
    assert all(isinstance(s.cases, RecordedInputs) for s in specs.values())
    assert inputs.stale() == {}


def test_a_stale_inputs_file_is_found_and_written_again(tmp_path, monkeypatch):
    import dataclasses

    from rotkit.grading.catalog import inputs
    from rotkit.grading.function_answers import RecordedInputs

    exercise_id, spec = inputs.recorded_specs()[0]
    copy = RecordedInputs(tmp_path / spec.cases.path.name)
    cases = spec.cases()
    label, args = cases[0]
    moved = json.loads(json.dumps(args))
    first = moved
    while isinstance(first[0], list):
        first = first[0]
    first[0] += 0.5  # the first number of the first input, moved
    copy.write(spec.reference, "a test", [(label, moved), *cases[1:]])
    ex = catalog.get(exercise_id)
    key = dataclasses.replace(ex.key, function=dataclasses.replace(spec, cases=copy))
    monkeypatch.setitem(vars(ex), "_key", key)  # a frozen dataclass: its attribute replaced
    assert set(inputs.stale()) == {exercise_id}
    assert inputs.write() == [str(copy.path)]
    assert inputs.stale() == {} and copy() == cases


def _recorded_elsewhere(assignment: str, student: str, salt: str, how: str) -> dict:
    """A student's numbers as a release made on another machine recorded them."""
    from rotkit.grading import release_record as rr

    rng = np.random.default_rng(29)
    return {
        i: rr.decode(fp_paths.nudged(rr.encode(catalog.get(i).params_for(student, salt)), how, rng))
        for i in catalog.assignment_ids(assignment)
    }


@pytest.mark.parametrize("how", fp_paths.NUDGES)
def test_numbers_recorded_on_another_machine_are_not_drawn_otherwise(how):
    """The kernel's "your rotkit draws otherwise than the release" (a course problem in the
    summary) is said of a changed draw, not of the last bits of one made on another machine."""
    from rotkit.grading import release_record as rr

    for assignment in catalog.MODULES:
        recorded = _recorded_elsewhere(assignment, "100001", "any-machine", how)
        assert rr.differs(recorded, "100001", "any-machine") == []
        first = next(i for i in recorded if catalog.get(i).draw is not None
                     and _moved(rr.encode(recorded[i])) != rr.encode(recorded[i]))  # fmt: skip
        changed = dict(recorded)
        changed[first] = rr.decode(_moved(rr.encode(recorded[first])))
        assert rr.differs(changed, "100001", "any-machine") == [first]


def _moved(data):
    """Every float of ``data`` moved by 1e-3: another draw, not another machine."""
    if type(data) is float:
        return data + 1e-3
    if type(data) is list:
        return [_moved(v) for v in data]
    if type(data) is dict:
        return {k: _moved(v) for k, v in data.items()}
    return data


def test_the_kernel_takes_its_numbers_from_the_grader_bit_for_bit(monkeypatch):
    """The grading kernel gets the student's numbers from the grader (``ROTKIT_FROZEN``, the
    grader's draw where the release recorded none) and uses exactly those, even where its own
    draw, on its own floating-point path, would differ in the last bits."""
    from rotkit.grading import identity, params
    from rotkit.grading import release_record as rr

    sent = {i: rr.encode(p) for i, p in _recorded_elsewhere("quaternions", "100002", "km",
                                                             "ulps").items()}  # fmt: skip
    monkeypatch.setenv("ROTKIT_STUDENT", "100002")
    monkeypatch.setenv("ROTKIT_SALT", "km")
    monkeypatch.setenv(rr.FROZEN_ENV, json.dumps(sent))
    identity.forget()
    try:
        who = identity.me("")
        assert who.drew_otherwise == ()
        for i, p in sent.items():
            assert rr.encode(params(i)) == p
    finally:
        identity.forget()
