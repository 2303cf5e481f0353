"""What a release with a roster records: the numbers it drew, and what a key-less self-check needs.

Two records, both JSON, neither secret:

- **The instructor's** ``releases/<assignment>.json`` in the course folder (:func:`frozen_record`):
  rotkit's version, the salt, and for every roster student (id in clear: this file stays with
  the instructor) and every exercise of the assignment the parameters drawn, with a
  fingerprint of the draws. The grader installs them (:func:`freeze`) before it judges, and
  passes one student's to the kernel it runs (``ROTKIT_FROZEN``, read by
  :func:`rotkit.grading.identity.me`), so a later change to a draw function cannot change a
  released student's numbers.
- **The student's** :data:`RECORD_NAME` beside the notebooks of each assignment folder of
  ``dist/student/notebooks/`` (:func:`student_record`): the salt, the language, rotkit's
  version, whether the release ships the key (a self-study release), and per roster student,
  keyed by :func:`id_hash` (never the id in clear), per exercise drawn for each student the
  released parameters and ``commitments.commit(...)`` of the answer; the same once, under
  ``"everyone"``, for the exercises whose numbers are everyone's (the function exercises:
  their commitment is the same for the whole roster); plus a pool of practice draws per
  exercise with their commitments (without the key no draw can be checked well posed, so
  ``practice()`` picks from the pool).

Parameters travel as JSON with tuples tagged (:func:`encode`, :func:`decode`), so a decoded
parameter is the very value the draw made (floats round-trip exactly through ``repr``).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import random
import secrets
from pathlib import Path

from rotkit.grading.catalog import assignment_ids, get
from rotkit.grading.i18n import N_

#: The student record's file name, in each assignment folder of the student release.
RECORD_NAME = "rotkit-course.json"
#: The environment variable the grader passes one student's recorded parameters in.
FROZEN_ENV = "ROTKIT_FROZEN"
#: PBKDF2 iterations of a roster id's hash: a student's kernel pays them once per ``me()``
#: (about 0.05 s), someone enumerating the 10⁶ six-digit ids pays them 10⁶ times per release.
HASH_ITERATIONS = 50_000
#: Practice draws per exercise in the student record.
POOL_SIZE = 12
#: The record's format.
FORMAT = 1


# --- plain JSON that gives back the very values -------------------------------------------------


def encode(value):
    """``value`` (parameters: floats, ints, strings, tuples, lists, dicts) as JSON data, tuples
    tagged ``{"tuple": [...]}`` so that :func:`decode` gives back the same types."""
    if isinstance(value, tuple):
        return {"tuple": [encode(v) for v in value]}
    if isinstance(value, list):
        return [encode(v) for v in value]
    if isinstance(value, dict):
        return {"dict": [[encode(k), encode(v)] for k, v in value.items()]}
    if value is None or isinstance(value, bool | int | float | str):
        return value
    import numpy as np

    if isinstance(value, np.generic):
        return encode(value.item())
    if isinstance(value, np.ndarray):
        return encode(tuple(value.tolist()))
    raise TypeError(f"cannot record a parameter of type {type(value).__name__}: {value!r}")


def decode(data):
    """The inverse of :func:`encode`."""
    if isinstance(data, list):
        return [decode(v) for v in data]
    if isinstance(data, dict):
        if "tuple" in data:
            return tuple(decode(v) for v in data["tuple"])
        return {decode(k): decode(v) for k, v in data["dict"]}
    return data


def fingerprint(data) -> str:
    """SHA-256 of the canonical JSON of ``data``."""
    text = json.dumps(data, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def id_hash(student: str, nonce: str) -> str:
    """A roster id as the student record keys it: PBKDF2-SHA256 of the id with the record's
    random ``nonce`` (:data:`HASH_ITERATIONS` rounds), hex."""
    digest = hashlib.pbkdf2_hmac("sha256", student.encode(), nonce.encode(), HASH_ITERATIONS)
    return digest.hex()


def _version() -> str:
    import rotkit

    return rotkit.__version__


# --- the instructor's side (the key is there) ---------------------------------------------------


def drawn(exercise_id: str, student: str, salt: str) -> dict:
    """``student``'s parameters of an exercise as this rotkit draws them, the record aside."""
    ex = get(exercise_id)
    if ex.draw is None:
        return dict(ex.params)
    from rotkit.grading import variants

    return ex.scenario.draw_params(variants.rng_for(salt, ex.scenario.id, student))


def frozen_record(assignment: str, students, salt: str) -> dict:
    """The instructor's ``releases/<assignment>.json``: every roster student's parameters of
    every exercise of the assignment (ids in clear), rotkit's version and the draws'
    fingerprint."""
    draws = {
        s: {i: encode(get(i).params_for(s, salt)) for i in assignment_ids(assignment)}
        for s in students
    }
    return {
        "format": FORMAT,
        "assignment": assignment,
        "rotkit": _version(),
        "salt": salt,
        "fingerprint": fingerprint(draws),
        "students": draws,
    }


def _function_inputs(ex) -> dict | None:
    """A function exercise's public inputs (what the student's function is run on), so that a
    key-less kernel can run it: the reference's name, the functions it must not call, the
    signature and the fixed cases."""
    if not ex.rule.runs_spec:
        return None
    spec = ex.key.function
    return {
        "reference": spec.reference,
        "forbidden": list(spec.forbidden),
        "signature": spec.signature,
        "cases": encode(spec.cases()),
    }


#: The lecture's numbers as the other variant a wrong answer may be right for (the label
#: :mod:`rotkit.grading.notebook` gives it).
LECTURE = N_("the lecture's numbers")


def _others(ex) -> list:
    return [(LECTURE, dict(ex.params))] if ex.draw is not None else []


def _entry(ex, params, salt) -> dict:
    from rotkit.grading import commitments

    return {
        "params": encode(params),
        "commitment": commitments.commit(ex, params, salt=salt, others=_others(ex)),
    }


def _roster_entry(job) -> tuple[str, dict]:
    assignment, student, salt, nonce = job
    entries = {
        i: _entry(get(i), get(i).params_for(student, salt), salt)
        for i in assignment_ids(assignment)
        if get(i).draw is not None  # everyone's numbers: in the record's "everyone", once
    }
    return id_hash(student, nonce), entries


def student_record(
    assignment: str,
    students,
    salt: str,
    *,
    language: str = "en",
    self_study: bool = False,
    pool_size: int = POOL_SIZE,
    seed: int | None = None,
    workers: int = 1,
) -> dict:
    """The student record of one assignment (see the module docstring). ``seed``: the pool's
    draws (None: fresh from the operating system); ``workers``: processes that commit the
    roster's answers (a commitment costs about a second of CPU per exercise and student)."""
    ids = assignment_ids(assignment)
    nonce = secrets.token_hex(16)
    jobs = [(assignment, s, salt, nonce) for s in students]
    if workers > 1 and len(jobs) > 1:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        context = multiprocessing.get_context("fork")  # the catalog, loaded, goes along
        with ProcessPoolExecutor(min(workers, len(jobs)), mp_context=context) as pool:
            roster = dict(pool.map(_roster_entry, jobs, chunksize=4))
    else:
        roster = dict(map(_roster_entry, jobs))
    everyone = {i: _entry(get(i), get(i).params_for(None, salt), salt)
                for i in ids if get(i).draw is None}  # fmt: skip
    rng = random.Random(seed if seed is not None else secrets.randbits(64))
    pool = {}
    for i in ids:
        ex = get(i)
        if ex.draw is None:
            continue
        pool[i] = [_entry(ex, ex.draw_params(rng), salt) for _ in range(pool_size)]
    functions = {i: f for i in ids if (f := _function_inputs(get(i))) is not None}
    return {
        "format": FORMAT,
        "assignment": assignment,
        "rotkit": _version(),
        "salt": salt,
        "language": language,
        "self_study": bool(self_study),
        "nonce": nonce,
        "roster": roster,
        "everyone": everyone,
        "pool": pool,
        "functions": functions,
    }


# --- both sides: recorded numbers win over the draw ---------------------------------------------


def freeze(params_by_exercise: dict, student: str, salt: str) -> None:
    """Install recorded parameters (``{exercise_id: params}``, decoded) as ``student``'s under
    ``salt``: ``params_for`` returns them from now on, whatever the draw functions say."""
    for exercise_id, params in params_by_exercise.items():
        try:
            ex = get(exercise_id)
        except KeyError:
            continue  # an exercise the release had and this rotkit has not
        if ex.draw is not None:
            ex.scenario.frozen[(salt, student)] = dict(params)


def load_frozen(root, assignment: str) -> dict | None:
    """The instructor's ``releases/<assignment>.json`` under the course folder ``root``, or
    None when the assignment was released without a roster."""
    path = Path(root, "releases", f"{assignment}.json")
    if not path.is_file():
        return None
    return json.loads(path.read_text())


def freeze_release(root, assignment: str) -> dict | None:
    """Install every student's recorded parameters of ``assignment`` (the grader, once per
    process and assignment); returns the record (None: no record)."""
    key = (str(Path(root).resolve()), assignment)
    if key in _frozen_releases:
        return _frozen_releases[key]
    record = load_frozen(root, assignment)
    if record is not None:
        for student, params in record["students"].items():
            freeze({i: decode(p) for i, p in params.items()}, student, record["salt"])
    _frozen_releases[key] = record
    return record


_frozen_releases: dict = {}


def frozen_env(root, assignment: str, student: str, salt: str) -> dict:
    """``{FROZEN_ENV: json}`` of one student's parameters, for the kernel the grader runs: the
    release's record of them, else the grader's own draw (``salt``). Either way the kernel
    gets the numbers as data and draws nothing: a draw on another machine's floating-point
    path could differ in its last bits, or (a candidate at the edge of the well-posedness
    check) be another draw."""
    record = freeze_release(root, assignment)
    if record is not None and student in record["students"]:
        return {FROZEN_ENV: json.dumps(record["students"][student])}
    params = {i: encode(get(i).params_for(student, salt)) for i in assignment_ids(assignment)}
    return {FROZEN_ENV: json.dumps(params)}


def differs(params_by_exercise: dict, student: str, salt: str) -> list[str]:
    """The exercises whose parameters this rotkit draws otherwise than recorded (needs the
    key: a key-less kernel takes the record's and draws nothing)."""
    found = []
    for exercise_id, params in params_by_exercise.items():
        try:
            ex = get(exercise_id)
        except KeyError:
            found.append(exercise_id)
            continue
        if ex.draw is None or not ex.has_key:
            continue
        if not same_numbers(encode(drawn(exercise_id, student, salt)), encode(params)):
            found.append(exercise_id)
    return found


#: How far two draws of the same numbers may be apart (relative; absolute near 0) and still
#: be the same draw: one made on another machine differs in its last bits (its BLAS
#: normalises an axis otherwise); a changed draw differs by far more.
DRAW_TOL = 1e-9


def same_numbers(a, b, tol: float = DRAW_TOL) -> bool:
    """Whether two encoded parameters (:func:`encode`) are the same but for the last bits of
    their floats: the same structure, strings and integers, floats within ``tol``."""
    if isinstance(a, float) or isinstance(b, float):
        return (
            isinstance(a, int | float)
            and isinstance(b, int | float)
            and not isinstance(a, bool)
            and not isinstance(b, bool)
            and math.isclose(a, b, rel_tol=tol, abs_tol=tol)
        )
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(same_numbers(x, y, tol) for x, y in zip(a, b, strict=True))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same_numbers(a[k], b[k], tol) for k in a)
    return type(a) is type(b) and a == b


# --- the student's side ------------------------------------------------------------------------


def find_record(start=None) -> Path | None:
    """The student record of the assignment folder the kernel runs in (``start``: default the
    working directory): :data:`RECORD_NAME` there, or ``$ROTKIT_RECORD``."""
    given = os.environ.get("ROTKIT_RECORD")
    if given:
        return Path(given) if Path(given).is_file() else None
    path = Path(start or os.getcwd(), RECORD_NAME)
    return path if path.is_file() else None


_records: dict = {}


def load_record(path) -> dict:
    """The student record at ``path`` (read once per process and file version)."""
    path = Path(path)
    key = (str(path.resolve()), path.stat().st_mtime_ns)
    if key not in _records:
        _records[key] = json.loads(path.read_text())
    return _records[key]


def roster_entry(record: dict, student: str) -> dict | None:
    """``student``'s entry of the record (``{exercise_id: {"params", "commitment"}}``: the
    exercises drawn per student from the roster, those whose numbers are everyone's from
    ``"everyone"``), or None when the id is not on the roster."""
    own = record["roster"].get(id_hash(student, record["nonce"]))
    if own is None:
        return None
    return {**record.get("everyone", {}), **own}


#: The record and the roster entry of the student the kernel was told (``me``), or None.
_in_use: dict = {"record": None, "entry": None}


def use_record(record: dict | None, entry: dict | None) -> None:
    """Remember the student record and the student's entry the self-checks judge by."""
    _in_use["record"], _in_use["entry"] = record, entry


def record_in_use() -> dict | None:
    return _in_use["record"]


def commitment(exercise_id: str) -> dict | None:
    """The commitment of the current student's answer to an exercise, or None."""
    entry = _in_use["entry"]
    if entry is None or exercise_id not in entry:
        return None
    return entry[exercise_id]["commitment"]


def function_spec(exercise_id: str):
    """A function exercise's public inputs from the record in use, as a
    :class:`~rotkit.grading.function_answers.FunctionSpec` that runs the student's function (it
    compares nothing: the commitments do), or None."""
    record = _in_use["record"]
    found = None if record is None else record.get("functions", {}).get(exercise_id)
    if found is None:
        return None
    from rotkit.grading.function_answers import FunctionSpec

    cases = decode(found["cases"])
    return FunctionSpec(
        reference=found["reference"],
        cases=lambda: list(cases),
        compare=None,
        forbidden=tuple(found["forbidden"]),
        signature=found["signature"],
    )
