"""The tools an exercise allows, checked on the source the student wrote.

An exercise that asks for "the product of elementary rotations" is not passed by calling
``compose``, nor "your own Rodrigues formula" by SciPy's ``Rotation``. :class:`Tools` states
what is not allowed, as data in the catalog; :func:`forbidden_uses` reads a piece of source
code (the answer cell) with :mod:`ast`, never running it, and lists the forbidden names it
uses. What it sees, with the imports of the earlier cells (the ``context``) to resolve names:

- names bound by imports, in the cell or before it (``import scipy``,
  ``from scipy.spatial.transform import Rotation as R``), when they are used;
- attribute chains on imported names: ``rk.compose``, ``rotkit.quaternions.quat_to_matrix``;
- names bound by an import: ``compose(...)`` after ``from rotkit import compose``, and
  aliases made of them (``c = rk.compose`` is the chain ``rk.compose``);
- ``getattr(rk, "compose")`` with a literal name; ``__import__("scipy")``,
  ``importlib.import_module("scipy")`` with a literal module;
- code built from strings at run time (``exec``, ``eval``, ``compile``, ``getattr`` or
  ``__import__`` with a computed name), names reached through ``globals()``, ``locals()``,
  ``vars()`` or ``setattr``, a name bound only by ``from … import *``, and an answer that no
  statement the reader sees binds while such code ran before it: not readable, so refused
  (:func:`unreadable_in_answer`);
- digits typed in: a number of six or more significant digits (a decimal, or an integer
  without its trailing zeros), as a literal or in a string, in the statements that made the
  answer (:func:`typed_digits`).

What it cannot see: a forbidden function reached through an object the cell did not name
(a variable set in an earlier cell to ``rk.compose``, or a function defined elsewhere that
calls it). Earlier cells are the course's, or the student's own answers to other exercises;
function exercises, where this matters most, also trip the rotkit functions they
re-implement at run time (:mod:`rotkit.grading.function_answers`). Layer 3 of :mod:`rotkit.grading`.
"""

from __future__ import annotations

import ast
import re
from dataclasses import dataclass
from functools import lru_cache

from rotkit.grading.i18n import N_, _

#: Names that run code built from strings, or bind and read names the source does not show.
_DYNAMIC = {"exec", "eval", "compile", "globals", "locals", "vars", "setattr", "delattr"}

#: The libraries that do a rotation's work for you (NumPy-only exercises refuse them all).
ROTATION_LIBRARIES = (
    "rotkit",
    "scipy",
    "transforms3d",
    "pytransform3d",
    "sympy",
    "quaternion",
    "pyquaternion",
    "spatialmath",
)


#: What the notebook gives every answer cell: the student's numbers and the checks.
NOTEBOOK_API = tuple(
    f"rotkit.grading.{name}"
    for name in ("params", "data", "check", "grade", "statement", "practice", "me",
                 "preview", "how_it_works", "language")
)  # fmt: skip
#: Refused in every answer, whatever the exercise allows: the grader itself (its catalog
#: computes every expected answer) beyond the notebook's API.
GRADER = ("rotkit.grading",)
GRADER_WHY = N_(
    "The answer may not be taken from the grader (rotkit.grading, whose catalog computes the "
    "expected answers): compute it yourself."
)


@dataclass(frozen=True)
class Tools:
    """What an exercise does not allow. ``forbid``: dotted names; a use of the name or of
    anything below it is refused (``"rotkit.compose"``, ``"scipy"``); ``why``: the sentence
    the student reads, in plain words (e.g. "3.2 asks for the product of elementary rotations
    written by you: compose does the ordering for you"), translated when it is shown
    (:meth:`reason`): mark it with ``N_`` in the catalog; ``what``: the value of ``{what}`` in
    ``why`` when there is one (translated too)."""

    forbid: tuple[str, ...]
    why: str
    #: names below a forbidden one that stay allowed (by default the notebook's own
    #: ``params(...)``, ``check``…, which every answer cell may use)
    allow: tuple[str, ...] = NOTEBOOK_API
    what: str = ""

    def __post_init__(self):
        if not self.forbid or not all(isinstance(n, str) and n for n in self.forbid):
            raise ValueError(f"Tools.forbid: expected dotted names, got {self.forbid!r}")

    def reason(self) -> str:
        """``why``, in the current language."""
        text = _(self.why)
        return text.format(what=_(self.what)) if self.what else text


def numpy_only(what: str) -> Tools:
    """The rule of the write-your-own-function exercises: NumPy and math, nothing that
    already does ``what``."""
    return Tools(
        ROTATION_LIBRARIES,
        N_(
            "This exercise asks you to write {what} yourself, with NumPy and math only: no "
            "rotkit, SciPy's Rotation, transforms3d, pytransform3d or SymPy's Quaternion."
        ),
        what=what,
    )


def _alias_nodes(tree) -> tuple:
    """The nodes of ``tree`` that may bind an import alias, in :func:`ast.walk` order."""
    return tuple(
        node
        for node in ast.walk(tree)
        if isinstance(node, (ast.Import, ast.ImportFrom))
        or (isinstance(node, ast.Assign) and len(node.targets) == 1)
    )


def _aliases(trees) -> dict[str, str]:
    """name → the dotted thing an import bound it to, over the given module trees."""
    names: dict[str, str] = {}
    for tree in trees:
        _add_aliases(names, _alias_nodes(tree))
    return names


def _add_aliases(names: dict[str, str], nodes) -> None:
    for node in nodes:
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.asname:
                    names[alias.asname] = alias.name
                else:
                    top = alias.name.partition(".")[0]
                    names[top] = top
        elif isinstance(node, ast.ImportFrom):
            if node.module and not node.level:
                for alias in node.names:
                    names[alias.asname or alias.name] = f"{node.module}.{alias.name}"
        else:
            target = node.targets[0]
            module = _imported_module(node.value, names)
            if isinstance(target, ast.Name) and module:
                names[target.id] = module


def _imported_module(node, names) -> str | None:
    """The literal module of ``__import__("m")`` / ``importlib.import_module("m")``."""
    if isinstance(node, ast.Call) and node.args:
        func = node.func
        fname = func.id if isinstance(func, ast.Name) else _dotted(func, names)
        if fname in ("__import__", "importlib.import_module"):
            return _literal(node.args[0])
    return None


def _dotted(node, names) -> str | None:
    """The dotted name an expression stands for (``rk.compose`` → ``rotkit.compose``)."""
    parts = []
    while isinstance(node, ast.Attribute):
        parts.append(node.attr)
        node = node.value
    if isinstance(node, ast.Name) and node.id in names:
        return ".".join([names[node.id], *reversed(parts)])
    module = _imported_module(node, names) if parts else None
    if module:
        return ".".join([module, *reversed(parts)])
    return None


def _literal(node) -> str | None:
    return node.value if isinstance(node, ast.Constant) and isinstance(node.value, str) else None


def _uses(tree, names) -> set[str]:
    uses: set[str] = set()
    # in a chain a.b.c only the whole chain is a use, not a, nor a.b on their own
    inner = {id(n.value) for n in ast.walk(tree) if isinstance(n, ast.Attribute)}
    for node in ast.walk(tree):
        if id(node) in inner and not isinstance(node, ast.Call):
            continue
        # an import alone does nothing: what counts is a use of what it bound
        if isinstance(node, (ast.Attribute, ast.Name)):
            dotted = _dotted(node, names)
            if dotted:
                uses.add(dotted)
            if isinstance(node, ast.Name) and node.id in _DYNAMIC:
                uses.add(f"<{node.id}>")
        elif isinstance(node, ast.Call):
            func = node.func
            fname = func.id if isinstance(func, ast.Name) else _dotted(func, names)
            args = node.args
            if fname == "getattr" and len(args) >= 2:
                base, attr = _dotted(args[0], names), _literal(args[1])
                if base and attr:
                    uses.add(f"{base}.{attr}")
                elif base:
                    uses.add(f"<getattr on {base}>")
            elif fname in ("__import__", "importlib.import_module") and args:
                module = _literal(args[0])
                uses.add(module if module else f"<{fname}>")
    return uses


@lru_cache(maxsize=1024)
def _resolve(dotted: str):
    """The object a dotted name of rotkit's stands for, to compare functions reached by
    another path (``rotkit.elementary.compose`` is ``rotkit.compose``); None otherwise."""
    if dotted.partition(".")[0] != "rotkit":
        return None
    import importlib

    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ImportError:
            continue
        try:
            for attr in parts[cut:]:
                obj = getattr(obj, attr)
        except AttributeError:
            return None
        return obj
    return None


def _matches(use: str, forbidden: str) -> bool:
    if use == forbidden or use.startswith(forbidden + "."):
        return True
    target = _resolve(forbidden)
    if target is None or isinstance(target, type(ast)):  # a module is matched by prefix only
        return False
    return callable(target) and _resolve(use) is target


def _forbidden(tree, forbid, names, allow) -> set[str]:
    found = set()
    for use in _uses(tree, names):
        if use.startswith("<"):
            found.add(use)
        elif any(_matches(use, f) for f in forbid) and not any(_matches(use, a) for a in allow):
            found.add(use)
    return found


def forbidden_uses(source: str, forbid, context: str = "", allow=NOTEBOOK_API) -> list[str]:
    """The forbidden names ``source`` uses (sorted), resolving names with the imports of
    ``source`` and ``context``. Code built at run time counts as forbidden ("<exec>").
    Source that does not parse gives ``[]`` (running it will say what is wrong)."""
    try:
        tree = ast.parse(source)
    except SyntaxError:
        return []
    try:
        context_tree = ast.parse(context)
    except SyntaxError:
        context_tree = ast.Module(body=[], type_ignores=[])
    return sorted(_forbidden(tree, forbid, _aliases([context_tree, tree]), allow))


def _bound(tree) -> set[str]:
    """Names a statement binds or changes other than by import (assignments, defs, loop
    targets, ``x[i] = …`` and ``x.a = …`` change ``x``)."""
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            out.add(node.name)
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            out.add(node.id)
        elif isinstance(node, (ast.Subscript, ast.Attribute)) and isinstance(node.ctx, ast.Store):
            base = node.value
            while isinstance(base, (ast.Subscript, ast.Attribute)):
                base = base.value
            if isinstance(base, ast.Name):
                out.add(base.id)
    return out


def _stored(nodes) -> set[str]:
    return {
        n.id
        for node in nodes
        for n in ast.walk(node)
        if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store)
    }


def _read(node) -> set[str]:
    """The names ``node`` reads from outside itself: a function's (or lambda's, or
    comprehension's) own arguments and locals are not reads of the cell's names."""
    if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
        args = node.args
        params = {a.arg for a in [*args.posonlyargs, *args.args, *args.kwonlyargs]}
        params |= {a.arg for a in (args.vararg, args.kwarg) if a is not None}
        body = node.body if isinstance(node.body, list) else [node.body]
        declared = {
            name
            for stmt in body
            for n in ast.walk(stmt)
            if isinstance(n, (ast.Global, ast.Nonlocal))
            for name in n.names
        }
        inner = set().union(*(_read(stmt) for stmt in body)) if body else set()
        local = (params | _stored(body)) - declared
        outer = [*args.defaults, *[d for d in args.kw_defaults if d is not None]]
        outer += getattr(node, "decorator_list", [])
        return (inner - local) | set().union(set(), *(_read(n) for n in outer))
    if isinstance(node, (ast.ListComp, ast.SetComp, ast.DictComp, ast.GeneratorExp)):
        targets = _stored([g.target for g in node.generators])
        parts = [
            getattr(node, "elt", None),
            getattr(node, "key", None),
            getattr(node, "value", None),
        ]
        parts += [x for g in node.generators for x in (g.iter, *g.ifs)]
        return set().union(*(_read(x) for x in parts if x is not None)) - targets
    if isinstance(node, ast.Name):
        return {node.id} if isinstance(node.ctx, ast.Load) else set()
    return set().union(set(), *(_read(child) for child in ast.iter_child_nodes(node)))


def answer_names(call_source: str, functions=("check", "grade")) -> dict[str, set[str]]:
    """exercise id → the variable names of its answer, from the cell that calls
    ``check("id", answer)`` or ``grade("id", answer)``."""
    return {k: set(v) for k, v in _answer_names(call_source, tuple(functions)).items()}


@lru_cache(maxsize=1024)
def _answer_names(call_source: str, functions: tuple[str, ...]) -> dict[str, frozenset[str]]:
    try:
        tree = ast.parse(call_source)
    except SyntaxError:
        return {}
    found: dict[str, set[str]] = {}
    for node in ast.walk(tree):
        if not (isinstance(node, ast.Call) and len(node.args) >= 2):
            continue
        name = node.func.id if isinstance(node.func, ast.Name) else getattr(node.func, "attr", "")
        exercise_id = _literal(node.args[0])
        if name in functions and exercise_id:
            found.setdefault(exercise_id, set()).update(
                n.id for n in ast.walk(node.args[1]) if isinstance(n, ast.Name)
            )
    return {k: frozenset(v) for k, v in found.items()}


@dataclass(frozen=True)
class _Cell:
    """One cell's source, read once: its top-level statements, what each binds, the nodes
    that may bind an import alias. Cells repeat (the kernel's history at every self-check,
    the course's cells in every submission), so :func:`_read_cell` keeps them by text."""

    statements: tuple[ast.stmt, ...]
    bound: tuple[frozenset[str], ...]
    aliases: tuple[ast.AST, ...]
    dynamic: bool = False  # runs code or binds names the reader cannot follow (_runs_unreadable)


#: Cells longer than this (pasted data, say) are read again at each use rather than kept.
_CACHED_CELL_CHARS = 20_000


def _read_cell(source: str) -> _Cell:
    """A cell's :class:`_Cell`; one that does not parse has no statements. The trees are
    shared by every caller and never changed."""
    if len(source) > _CACHED_CELL_CHARS:
        return _parse_cell(source)
    return _cached_cell(source)


def _parse_cell(source: str) -> _Cell:
    try:
        tree = ast.parse(source)
    except SyntaxError:
        return _Cell((), (), ())
    return _Cell(
        tuple(tree.body),
        tuple(frozenset(_bound(stmt)) for stmt in tree.body),
        _alias_nodes(tree),
        _runs_unreadable(tree.body),
    )


_cached_cell = lru_cache(maxsize=2048)(_parse_cell)


def answer_statements(cells: list[str], current: int, exercise_id: str):
    """The statements that made the answer ``cells[current]`` checks: the latest statement
    before it that binds each name of the answer, then, for every name such a statement
    reads, the latest statement before it that binds that name, and so on (so ``R_a = R_a +
    0`` after ``R_a = rk.compose(…)`` brings both in, while a statement of the same cell that
    binds nothing the answer reads does not). Names bound only by imports end the chain.
    A list of ``(cell index, statement)``."""
    read = [_read_cell(source) for source in cells[:current]]
    stmts = [(k, stmt) for k, cell in enumerate(read) for stmt in cell.statements]
    bound = [b for cell in read for b in cell.bound]
    wanted = [(n, len(stmts)) for n in answer_names(cells[current]).get(exercise_id, set())]
    found: set[int] = set()
    seen: set[tuple[str, int]] = set()
    while wanted:
        name, before = wanted.pop()
        if (name, before) in seen:
            continue
        seen.add((name, before))
        for position in range(before - 1, -1, -1):
            if name in bound[position]:
                if position not in found:
                    found.add(position)
                    wanted.extend((n, position) for n in _read(stmts[position][1]))
                break
    return [stmts[position] for position in sorted(found)]


def answer_cells(cells: list[str], current: int, exercise_id: str) -> list[int]:
    """The indices of the cells holding :func:`answer_statements`."""
    return sorted({k for k, _ in answer_statements(cells, current, exercise_id)})


def forbidden_in_answer(
    cells: list[str], current: int, exercise_id: str, forbid, allow=NOTEBOOK_API
) -> list[str]:
    """The forbidden names used by the statements that made the answer checked in
    ``cells[current]`` (:func:`answer_statements`), names resolved with the imports of
    every cell before it."""
    names: dict[str, str] = {}
    for source in cells[:current]:
        _add_aliases(names, _read_cell(source).aliases)
    found = set()
    for _cell, stmt in answer_statements(cells, current, exercise_id):
        module = ast.Module(body=[stmt], type_ignores=[])
        found.update(_forbidden(module, forbid, names, allow))
    return sorted(found)


#: A number written in digits (a decimal, or an integer: 4045733439 / 10**10 is typed too).
_DECIMAL = re.compile(r"(?<![\w.])(\d*\.\d+|\d+\.\d*|\d+)(?:[eE][-+]?\d+)?")
#: Typed digits: this many significant digits or more.
TYPED_DIGITS = 6


def _significant(literal: str) -> int:
    mantissa = re.split(r"[eE]", literal)[0]
    digits = mantissa.replace(".", "").lstrip("0")
    return len(digits if "." in mantissa else digits.rstrip("0"))


def _long_decimals(text: str) -> list[str]:
    return [m.group(0) for m in _DECIMAL.finditer(text) if _significant(m.group(1)) >= TYPED_DIGITS]


def typed_digits(cells: list[str], current: int, exercise_id: str) -> list[str]:
    """The decimal literals of :data:`TYPED_DIGITS` or more significant digits (numbers, or
    inside strings) in the statements that made the answer checked in ``cells[current]``:
    an answer typed in from digits seen elsewhere rather than computed."""
    found = []
    for k, stmt in answer_statements(cells, current, exercise_id):
        for node in ast.walk(stmt):
            if isinstance(node, ast.Constant) and isinstance(node.value, int | float):
                found += _long_decimals(ast.get_source_segment(cells[k], node) or "")
            elif isinstance(node, ast.Constant) and isinstance(node.value, str):
                found += _long_decimals(node.value)
    return found


def _star_imports(trees) -> list[str]:
    return [
        node.module or "."
        for tree in trees
        for node in tree
        if isinstance(node, ast.ImportFrom) and any(a.name == "*" for a in node.names)
    ]


def _runs_unreadable(statements) -> bool:
    """Whether these statements run code, or bind names, that the reader cannot follow."""
    for stmt in statements:
        for node in ast.walk(stmt):
            if isinstance(node, ast.Name) and node.id in _DYNAMIC:
                return True
            if isinstance(node, ast.ImportFrom) and any(a.name == "*" for a in node.names):
                return True
    return False


def unreadable_in_answer(cells: list[str], current: int, exercise_id: str) -> list[str]:
    """What the reader cannot follow in how the answer checked in ``cells[current]`` was
    made: a name of the answer that no statement before binds while code built or names
    bound at run time ran before it (``exec``, ``globals()[…] = …``), or a name the answer's
    statements read that only ``from … import *`` binds. Markers like ``<R_a made at run
    time>``, ``<import * from rotkit>``; empty when everything is readable."""
    import builtins

    read = [_read_cell(source) for source in cells[:current]]
    bound = set().union(set(), *(b for cell in read for b in cell.bound))
    aliases: dict[str, str] = {}
    for cell in read:
        _add_aliases(aliases, cell.aliases)
    known = bound | set(aliases) | set(dir(builtins)) | {"In", "Out", "get_ipython", "display"}
    found = []
    dynamic = any(cell.dynamic for cell in read)
    for name in sorted(answer_names(cells[current]).get(exercise_id, set())):
        if name not in bound and dynamic:
            found.append(f"<{name} made at run time>")
    stars = _star_imports([cell.statements for cell in read])
    if stars:
        for _cell, stmt in answer_statements(cells, current, exercise_id):
            if _read(stmt) - known:
                found.append(f"<import * from {stars[0]}>")
                break
    return found
