"""Exercises where the student writes a function (their own ``rodrigues``, ``axis_angle``,
``quat_multiply``): run it on many inputs, edge cases included, and compare with rotkit.

In the kernel, :func:`run_function` calls the student's function on the exercise's inputs
(fixed, deterministic: angles 0, 1e-12, π/2, π − 1e-12, π, negative and beyond π, axes along
and near the coordinate axes and random ones) and records inputs and outputs as plain data;
:func:`check_function_data` (also run by the trusted grader, on the payload) recomputes each
expected output with rotkit and checks it with the exercise's comparison.

Re-implementing, not re-using: while the student's function runs, the rotkit function it
re-implements (and ``FunctionSpec.forbidden``, the others that would do the same work) are
replaced by tripwires that record the call and then do the real work, so a ``try``/``except``
cannot hide the call. They are replaced in ``rotkit``, in the rotkit module that defines them,
and in the function's globals wherever a name is bound to them (``from rotkit import
rodrigues as r`` is caught); references held in default arguments or closures are caught
statically. A call through any of them makes the verdict ``forbidden``. Not caught: a copy of
the function's code, or another library (SciPy's ``Rotation``).

Written once, read on both sides: the fixed inputs are data, in a JSON file beside the key
(:class:`RecordedInputs`, written by ``make inputs`` from ``FunctionSpec.derive``). The kernel
runs the student's function on those numbers and records them; the grader compares the
recorded inputs with the same file's, as data. Neither side computes them: a unit vector
normalised by another machine's BLAS (``np.linalg.norm`` goes through OpenBLAS's ``ddot``,
whose kernel is picked at run time from the CPU) differs in its last bits, and an input
recomputed by the grader would then not be the input the kernel ran.

Computed, not tabulated: the fixed inputs are public (in their JSON file), so a table of
rotkit's answers to them, built outside the function, would pass them. Each run therefore adds
``FRESH_COUNT`` inputs drawn at random then (``FunctionSpec.fresh``, from the operating system's
generator): no table made beforehand holds them. The trusted verdict accepts any well-formed
fresh inputs (it recomputes their answers with rotkit) and refuses a payload without them.
"""

from __future__ import annotations

import functools
import json
import math
import random
import sys
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import rotkit as rk
from rotkit.grading.feedback import Feedback, fail, ok
from rotkit.grading.i18n import N_, _, join_and, translations
from rotkit.grading.plain_arrays import Invalid, is_invalid, raise_if_invalid
from rotkit.grading.student_objects import NO_ANSWER, to_plain

#: Most characters of an exception message kept in the record.
MAX_ERROR = 200
#: Inputs drawn at random at each run, beyond the fixed ones.
FRESH_COUNT = 4
#: How far the recorded fixed inputs may be from what their derivation computes today
#: (``FunctionSpec.derive``, checked by the tests and ``make inputs``): their last bits
#: depend on the machine that derived them, anything more is a changed derivation.
INPUTS_TOL = 1e-12
#: The label of the k-th fresh input, "an input drawn at random (k)": data, compared by the
#: trusted side, so never translated; shown translated (:func:`shown_label`).
FRESH_LABEL = "an input drawn at random"


@dataclass(frozen=True)
class FunctionSpec:
    """How a function exercise is run and judged.

    ``reference``: the name of the rotkit function re-implemented (``"rodrigues"``);
    ``cases()``: the inputs, a list of ``(label, args)`` with args as plain data (lists,
    floats), passed to the student's function as float64 NumPy arrays (floats for scalars);
    ``compare(output_data, args, diagnose=True)``: a Feedback for one output (with
    ``diagnose=False`` only ``passed`` matters and it may skip the costly diagnosis);
    ``forbidden``: other rotkit functions the student's function must not call either;
    ``fresh(rng)``: one more input ``args`` drawn with the ``random.Random`` given, shaped like
    the fixed ones (:data:`FRESH_COUNT` are drawn at each run);
    ``category(label, args)``: the kind of input a case is (a key of ``weights``), for
    partial credit: a category earns its share of the points when every case in it is
    right; ``weights``: category → ``(share, "near 180°")``, the shares summing to 1
    (no ``category``: all or nothing), the name marked with ``N_`` (shown translated);
    ``shown(label)``: a case's label as the student reads it, in the current language, or
    None for :func:`shown_label`'s (the labels themselves are data, compared by the trusted
    side, and stay English); ``derive()``: how the fixed inputs were made, where ``cases`` is
    a :class:`RecordedInputs` (``make inputs`` writes them; never run at grading).
    """

    reference: str
    cases: Callable[[], list]
    compare: Callable[..., Feedback]
    forbidden: tuple[str, ...] = ()
    signature: str = ""
    fresh: Callable[[random.Random], list] | None = None
    category: Callable[[str, list], str] | None = None
    weights: dict | None = None
    shown: Callable[[str], str | None] | None = None
    derive: Callable[[], list] | None = None

    def __post_init__(self):
        if (self.category is None) != (self.weights is None):
            raise ValueError("FunctionSpec: give both category= and weights=, or neither")
        if self.weights is not None and abs(sum(w for w, _ in self.weights.values()) - 1) > 1e-9:
            raise ValueError(f"FunctionSpec.weights: the shares must sum to 1, got {self.weights}")

    def run_cases(self) -> list:
        """The fixed inputs, then the fresh ones drawn now."""
        if self.fresh is None:
            return self.cases()
        rng = random.SystemRandom()
        drawn = [(f"{FRESH_LABEL} ({k + 1})", self.fresh(rng)) for k in range(FRESH_COUNT)]
        return self.cases() + drawn


@dataclass(frozen=True)
class RecordedInputs:
    """A function exercise's fixed inputs as written once (``cases=`` of its spec): the JSON
    file at ``path``, ``{"reference", "derived_by", "cases": [[label, args], ...]}``, args as
    plain data (lists, floats). Calling it returns ``[(label, args), ...]``, a fresh copy."""

    path: Path

    def __call__(self) -> list:
        return [(label, args) for label, args in json.loads(_inputs_text(str(self.path)))["cases"]]

    def write(self, reference: str, derived_by: str, cases: list) -> None:
        """Write ``cases`` (``[(label, args)]``, plain data) as this file's inputs."""
        head = json.dumps({"reference": reference, "derived_by": derived_by}, ensure_ascii=False)
        rows = ",\n".join(json.dumps([label, args], ensure_ascii=False) for label, args in cases)
        self.path.write_text(f'{head[:-1]}, "cases": [\n{rows}\n]}}\n', encoding="utf-8")
        _inputs_text.cache_clear()


@functools.cache
def _inputs_text(path: str) -> str:
    return Path(path).read_text(encoding="utf-8")


def inputs_differ(recorded: list, derived: list, tol: float = INPUTS_TOL) -> str | None:
    """Where ``recorded`` and ``derived`` inputs (``[(label, args)]``) differ by more than the
    last bits: the labels exactly, the numbers within ``tol``; None when they agree."""
    if len(recorded) != len(derived):
        return f"{len(recorded)} inputs recorded, {len(derived)} derived"
    for (label, args), (label2, args2) in zip(recorded, derived, strict=True):
        if label != label2:
            return f"the label {label!r} recorded, {label2!r} derived"
        flat = [np.ravel(np.asarray(x, dtype=np.float64)) for x in args]
        flat2 = [np.ravel(np.asarray(x, dtype=np.float64)) for x in args2]
        if [f.shape for f in flat] != [f.shape for f in flat2]:
            return f"{label}: other shapes"
        if any(np.abs(f - g).max(initial=0.0) > tol for f, g in zip(flat, flat2, strict=True)):
            return f"{label}: the numbers differ by more than {tol:g}"
    return None


def _argument(value):
    if isinstance(value, list):
        return np.array(value, dtype=np.float64)
    return float(value)


def _forbidden_objects(spec: FunctionSpec) -> dict[str, object]:
    return {name: getattr(rk, name) for name in (spec.reference, *spec.forbidden)}


def _static_references(fn, objects: dict) -> set[str]:
    """Forbidden functions held in the function's defaults or closure."""
    found = set()
    held = list(getattr(fn, "__defaults__", None) or ())
    held += list((getattr(fn, "__kwdefaults__", None) or {}).values())
    for cell in getattr(fn, "__closure__", None) or ():
        try:
            held.append(cell.cell_contents)
        except ValueError:
            continue
    for value in held:
        for name, obj in objects.items():
            if value is obj:
                found.add(name)
    return found


class _Tripwires:
    """Replace the forbidden functions by recording wrappers for the duration of a block."""

    def __init__(self, fn, objects: dict[str, object]):
        self.fn = fn
        self.objects = objects
        self.calls: set[str] = set()
        self._undo: list[tuple[dict, str, object]] = []

    def _wire(self, name, original):
        @functools.wraps(original)
        def tripwire(*args, **kwargs):
            self.calls.add(name)
            return original(*args, **kwargs)

        return tripwire

    def __enter__(self):
        fn_globals = getattr(self.fn, "__globals__", None)
        for name, original in self.objects.items():
            wire = self._wire(name, original)
            spaces = [vars(rk)]
            home = sys.modules.get(getattr(original, "__module__", ""), None)
            if home is not None and vars(home).get(name) is original:
                spaces.append(vars(home))
            if isinstance(fn_globals, dict):
                spaces.append(fn_globals)
            for space in spaces:
                for key, value in list(space.items()):
                    if value is original:
                        self._undo.append((space, key, value))
                        space[key] = wire
        return self

    def __exit__(self, *exc):
        for space, key, value in reversed(self._undo):
            space[key] = value
        self._undo.clear()
        return False


def run_function(spec: FunctionSpec, fn) -> dict:
    """Run the student's ``fn`` on every input of ``spec``: plain data, never raises.

    Returns ``{"cases": [{"label", "args", "output" | "raised"}], "forbidden_calls": [...]}``
    or an ``{"invalid": ...}`` record when ``fn`` is not a function.
    """
    if not callable(fn) or isinstance(fn, type):
        return Invalid(
            "wrong_shape",
            _("expected a function, {signature}, got a {name}").format(
                signature=spec.signature or "def f(...)", name=type(fn).__name__
            ),
        ).as_data()
    objects = _forbidden_objects(spec)
    records = []
    # the inputs are made before the tripwires are set: making them may use rotkit's own
    # functions (a matrix rounded through a quaternion), which are not the student's calls
    cases = spec.run_cases()
    wires = _Tripwires(fn, objects)
    with wires, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for label, args in cases:
            record = {"label": label, "args": args}
            try:
                output = fn(*[_argument(a) for a in args])
            except Exception as error:  # noqa: BLE001 - the student's code may raise anything
                record["raised"] = f"{type(error).__name__}: {error}"[:MAX_ERROR]
            else:
                record["output"] = to_plain(output)
            records.append(record)
    calls = sorted(wires.calls | _static_references(fn, objects))
    return {"cases": records, "forbidden_calls": calls}


def check_function_data(spec: FunctionSpec, data) -> Feedback:
    """The verdict on the records of :func:`run_function` (trusted: recomputes with rotkit)."""
    try:
        raise_if_invalid(data)
    except Invalid as invalid:
        return fail(invalid.code, invalid.message[0].upper() + invalid.message[1:] + ".")
    if type(data) is not dict or type(data.get("cases")) is not list:
        return fail("error", _("The payload of this function exercise is malformed."))
    records = data["cases"]
    expected_cases = _expected_cases(spec, records)
    if expected_cases is None:
        return fail("error", _("The recorded inputs are not this exercise's inputs."))
    calls = data.get("forbidden_calls")
    if type(calls) is not list or any(type(c) is not str for c in calls):
        return fail("error", _("The payload of this function exercise is malformed."))
    if calls:
        names = ", ".join(f"rotkit.{c}" for c in calls[:3])
        return fail(
            "forbidden",
            _(
                "Your function calls {names}, which does the work it should do itself: "
                "write the computation with NumPy."
            ).format(names=names),
        )
    if records and all(_returned_none(r) for r in records):
        return fail(
            "not_numeric",
            _("No answer yet: your function returns None for every input (write its body)."),
        )
    failures: list[tuple[str, Feedback]] = []
    for record, (label, args) in zip(records, expected_cases, strict=True):
        if "raised" in record:
            failures.append(
                (
                    label,
                    fail(
                        "wrong",
                        _("it raised {error}").format(error=str(record["raised"])[:MAX_ERROR]),
                    ),
                )
            )
            continue
        # only the first failure's diagnosis is shown: the others are just counted
        try:
            verdict = spec.compare(record.get("output"), args, diagnose=not failures)
        except (TypeError, ValueError):  # a forged fresh input rotkit refuses
            return fail("error", _("The recorded inputs are not this exercise's inputs."))
        if not verdict.passed:
            failures.append((label, verdict))
    total = len(expected_cases)
    if not failures:
        return ok(_("Correct on all {total} inputs, edge cases included.").format(total=total))
    label, first = failures[0]
    where = "; ".join(_shown(spec, lbl) for lbl, _f in failures[:4])
    where += "; ..." if len(failures) > 4 else ""
    message = first.message[0].lower() + first.message[1:]
    text = _("Wrong on {count} of {total} inputs ({where}). For {label}: {message}").format(
        count=len(failures), total=total, where=where, label=_shown(spec, label), message=message
    )
    fraction, summary = _partial(spec, expected_cases, {lbl for lbl, _f in failures})
    if summary:
        text = f"{text} {summary}"
    return Feedback(False, first.code, text, fraction=fraction)


def _partial(spec: FunctionSpec, cases, failed_labels) -> tuple[float | None, str]:
    """The share of the points earned by the categories whose every case is right, and a
    sentence naming the categories that fail; (None, "") without categories."""
    if spec.category is None:
        return None, ""
    failing = {spec.category(label, args) for label, args in cases if label in failed_labels}
    unknown = failing - set(spec.weights)
    if unknown:
        raise ValueError(f"FunctionSpec.category gave {sorted(unknown)}, not in weights")
    earned = sum(share for name, (share, _) in spec.weights.items() if name not in failing)
    names = [spec.weights[name][1] for name in spec.weights if name in failing]
    if earned <= 0:
        return None, ""
    return earned, _("Correct everywhere except {names} ({share} of the points).").format(
        names=join_and(_(name) for name in names), share=f"{earned:.0%}"
    )


def _expected_cases(spec: FunctionSpec, records: list) -> list | None:
    """The inputs the records must hold: the fixed ones, then (if the spec draws any) exactly
    :data:`FRESH_COUNT` fresh ones, each shaped like a fixed input; None if they do not. The
    fixed ones are compared exactly, as data: the kernel recorded what it read from the same
    :class:`RecordedInputs` (or the release record made from it), nothing computed."""
    fixed = spec.cases()
    extra = FRESH_COUNT if spec.fresh is not None else 0
    if len(records) != len(fixed) + extra or any(type(r) is not dict for r in records):
        return None
    pairs = zip(records[: len(fixed)], fixed, strict=True)
    if any(r.get("label") != label or r.get("args") != args for r, (label, args) in pairs):
        return None
    template = fixed[0][1]
    drawn = []
    for k, record in enumerate(records[len(fixed) :]):
        args = record.get("args")
        if record.get("label") != f"{FRESH_LABEL} ({k + 1})" or not _shaped_like(args, template):
            return None
        drawn.append((record["label"], args))
    return fixed + drawn


def _shaped_like(value, template) -> bool:
    """Same nesting of lists as ``template``, with finite floats at the leaves."""
    if type(template) is list:
        return (
            type(value) is list
            and len(value) == len(template)
            and all(_shaped_like(v, t) for v, t in zip(value, template, strict=True))
        )
    return type(value) in (float, int) and math.isfinite(value)


def shown_label(label: str) -> str:
    """A case's label as the student reads it: the fresh inputs' in the current language
    (the catalog's own labels are its data, shown as they are unless its catalog has them)."""
    if isinstance(label, str) and label.startswith(FRESH_LABEL + " (") and label.endswith(")"):
        number = label[len(FRESH_LABEL) + 2 : -1]
        if number.isdigit():
            return _("an input drawn at random ({k})").format(k=number)
    return _(label) if isinstance(label, str) else str(label)


def _shown(spec: FunctionSpec, label) -> str:
    """A case's label as the student reads it: the exercise's own rendering, else
    :func:`shown_label`'s."""
    text = spec.shown(label) if spec.shown is not None and isinstance(label, str) else None
    return shown_label(label) if text is None else text


def shown_part(label: str) -> str:
    """An angle's or an axis's label of :data:`EDGE_ANGLES` and :func:`edge_axes` in the
    current language (their labels are data: the cases' labels are made of them)."""
    if label.startswith("random axis ") and label[len("random axis ") :].isdigit():
        return _("random axis {k}").format(k=label[len("random axis ") :])
    return _(label)


def _returned_none(record) -> bool:
    """The function returned None (the record's message is the placeholder's, in whatever
    language the kernel spoke)."""
    output = record.get("output")
    return (
        is_invalid(output)
        and type(output.get("message")) is str
        and output["message"] in translations(NO_ANSWER)
    )


# --- building blocks of the inputs (each exercise's own inputs stand beside it in the catalog)


def unit(v) -> list[float]:
    v = np.asarray(v, dtype=np.float64)
    return (v / np.linalg.norm(v)).tolist()


#: Angles every function exercise meets: 0, tiny, π/2, 2π/3, near π, π, negative, beyond π.
EDGE_ANGLES = [
    ("0", 0.0),
    ("1e-12", 1e-12),
    ("π/2", math.pi / 2),
    ("2π/3", 2 * math.pi / 3),
    ("π − 1e-12", math.pi - 1e-12),
    ("π", math.pi),
    ("−π/4", -math.pi / 4),
    (N_("4 (beyond π)"), 4.0),
]


def edge_axes() -> list[tuple[str, list[float]]]:
    """Axes along and 1e-9 from the coordinate axes, (1, 1, 1)/√3 and two fixed random ones."""
    rng = np.random.default_rng(3)
    axes = [
        ("x", [1.0, 0.0, 0.0]),
        ("y", [0.0, 1.0, 0.0]),
        ("z", [0.0, 0.0, 1.0]),
        ("(1, 1, 1)/√3", unit([1, 1, 1])),
        (N_("an axis 1e-9 from z"), unit([1e-9, -1e-9, 1.0])),
    ]
    # "random axis 1", "random axis 2": shown translated by shown_part
    axes += [(f"random axis {k + 1}", unit(rng.normal(size=3))) for k in range(2)]
    return axes


def random_axis(rng: random.Random) -> list[float]:
    """A random unit axis (rejecting the near-zero vectors)."""
    while True:
        v = [rng.gauss(0.0, 1.0) for _ in range(3)]
        if math.hypot(*v) > 0.01:
            return unit(v)
