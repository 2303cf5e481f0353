"""The package's layering: no import cycle (function-local imports included), one home for
each shared rule and constant, no reference that points outside the repository."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "rotkit"


def module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in PACKAGE.rglob("*.py")}


def imports_of(name: str) -> set[str]:
    """Every rotkit module ``name`` imports, anywhere in its code (inside functions too)."""
    path = MODULES[name]
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")
                anchor = anchor[: len(anchor) - (node.level - 1)]
                base = ".".join(anchor + ([base] if base else []))
            # `from pkg import sub` imports the module pkg.sub when there is one
            targets = [
                f"{base}.{alias.name}" if f"{base}.{alias.name}" in MODULES else base
                for alias in node.names
            ]
        else:
            continue
        found.update(t for t in targets if t in MODULES and t != name)
    return found


GRAPH = {name: imports_of(name) for name in MODULES}


def find_cycle() -> list[str] | None:
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node):
        state[node] = 1
        stack.append(node)
        for nxt in sorted(GRAPH[node]):
            if state.get(nxt) == 1:
                return stack[stack.index(nxt) :] + [nxt]
            if nxt not in state:
                cycle = visit(nxt)
                if cycle:
                    return cycle
        stack.pop()
        state[node] = 2
        return None

    for node in sorted(GRAPH):
        if node not in state:
            cycle = visit(node)
            if cycle:
                return cycle
    return None


def test_the_walker_sees_function_local_and_relative_imports():
    assert "rotkit.grading.catalog" in GRAPH["rotkit.grading.verdict"]
    assert "rotkit.sym.hamilton" in GRAPH["rotkit.sym"]


def test_no_import_cycle_in_rotkit():
    cycle = find_cycle()
    assert cycle is None, "import cycle: " + " → ".join(cycle)


def test_the_cycle_finder_finds_a_cycle():
    GRAPH["rotkit.elementary"].add("rotkit.grading.verdict")
    try:
        assert find_cycle() is not None
    finally:
        GRAPH["rotkit.elementary"].discard("rotkit.grading.verdict")


# --- grading: the layers point one way ----------------------------------------------------------

LAYERS = [
    {"feedback", "plain_arrays", "i18n", "formatting"},
    {"exprtree"},
    {"student_objects"},
    {"diagnose", "checks", "symbolic", "function_answers", "tools"},
    {"kinds", "exercises", "scenario", "variants"},
    {
        "registry",
        "catalog",
        "catalog.rotations",
        "catalog.quaternions",
        "commitments",
        "release_record",
    },
    {"payload", "notebook", "identity"},
    {"verdict", "classmates"},
]


def _layer(module: str) -> int:
    short = module.removeprefix("rotkit.grading.")
    for k, names in enumerate(LAYERS):
        if short in names or (short.startswith("catalog.") and "catalog" in names):
            return k
    raise AssertionError(f"{module} is in no layer of rotkit.grading: add it to LAYERS")


@pytest.mark.parametrize("module", sorted(m for m in MODULES if m.startswith("rotkit.grading.")))
def test_grading_modules_import_only_their_own_layer_or_below(module):
    mine = _layer(module)
    for other in GRAPH[module]:
        if other.startswith("rotkit.grading."):
            assert _layer(other) <= mine, f"{module} (layer {mine}) imports {other}"
    assert "rotkit.classroom" not in {o.rpartition(".")[0] for o in GRAPH[module]}


# --- the catalog: each scenario's public part apart from its key ------------------------------


def _catalog_modules():
    return sorted(m for m in MODULES if m.startswith("rotkit.grading.catalog."))


def _reaches(module: str) -> set[str]:
    seen, todo = set(), [module]
    while todo:
        for other in GRAPH.get(todo.pop(), ()):
            if other.startswith("rotkit.") and other not in seen:
                seen.add(other)
                todo.append(other)
    return seen


@pytest.mark.parametrize("module", [m for m in _catalog_modules() if not m.endswith("_key")])
def test_a_public_part_imports_nothing_of_a_key(module):
    keys = sorted(m for m in _reaches(module) if m.endswith("_key"))
    assert keys == [], f"{module} (public) reaches the key modules {keys}"


def test_the_self_check_without_the_key_reaches_no_key():
    keys = sorted(m for m in _reaches("rotkit.grading.commitments") if m.endswith("_key"))
    assert "rotkit.grading.catalog" not in _reaches("rotkit.grading.commitments")
    assert keys == [], f"rotkit.grading.commitments reaches the key modules {keys}"


def test_the_key_walk_finds_a_planted_import():
    public = next(m for m in _catalog_modules() if not m.endswith("_key"))
    key = next(m for m in _catalog_modules() if m.endswith("_key"))
    GRAPH[public].add(key)
    try:
        assert _reaches(public) & {key}
    finally:
        GRAPH[public].discard(key)


def test_no_exercise_dispatches_on_its_kind():
    """What depends on the kind lives in its row of rotkit/grading/kinds.py."""
    text = (PACKAGE / "grading" / "exercises.py").read_text()
    assert not re.search(r"\bkind\s*(==|!=|\bin\b|\bnot in\b)", text)


def test_no_module_dispatches_on_an_answer_kind():
    """Nowhere outside rotkit/grading/kinds.py is an exercise's kind compared with a kind's
    name (``.kind == "matrix"``, ``kind in ("choice", …)``, ``{"matrix": …}.get(kind)``): a
    new kind is one new row of the table, not a hunt through the modules."""
    from rotkit.grading.kinds import TABLE

    names = "|".join(TABLE)
    compared = re.compile(
        rf"""(?<!\))\.kind\s*(==|!=|\bin\b|\bnot in\b)|\bkind\s*(==|!=)\s*["']({names})["']"""
        rf"""|["']({names})["']\s*(==|!=)\s*\w*kind\b|\}}\.get\(\w*kind\)"""
    )
    bad = [
        f"{path.relative_to(ROOT)}:{n}"
        for path in sorted(PACKAGE.rglob("*.py"))
        if path.name != "kinds.py"
        for n, line in enumerate(path.read_text().splitlines(), 1)
        if compared.search(line)
    ]
    assert bad == []


def test_no_notebook_imports_the_grader_beyond_its_api():
    bad = [
        str(nb.relative_to(ROOT))
        for nb in [*ROOT.glob("solutions/**/*.ipynb"), *ROOT.glob("notebooks/**/*.ipynb")]
        if re.search(r"rotkit\.grading\.(catalog|checks|exercises|registry)", nb.read_text())
    ]
    assert bad == []


# --- one home for each rule and constant ---------------------------------------------------------


def _sources():
    for path in PACKAGE.rglob("*.py"):
        yield path, path.read_text()


@pytest.mark.parametrize(
    "pattern, home",
    [
        (r'"application/vnd\.rotkit\.answer\+json"', "rotkit/grading/payload.py"),
        (r"MAX_PAYLOAD\s*=|max_payload\w*\s*=\s*\w+\(\s*\d", "rotkit/grading/payload.py"),
        (r'"version":\s*1\b', None),
        (r"(?<![\w.])1e-6(?![\d])", "rotkit/_validate.py"),
        (r'\{"x": 0, "y": 1, "z": 2\}', None),
        (r"(?<![\w.])(1e-3|0\.001)(?![\d])", "rotkit/grading/scenario.py"),
        (r"SEPARATION\s*=", "rotkit/grading/scenario.py"),
        (r"def _?deg\(", "rotkit/grading/formatting.py"),
        (r"def _?num\(", "rotkit/grading/formatting.py"),
        (r"def _?vec\(", "rotkit/grading/formatting.py"),
        (r"def _?bmatrix\(", "rotkit/grading/formatting.py"),
    ],
)
def test_each_shared_constant_is_written_once(pattern, home):
    places = [
        str(path.relative_to(ROOT))
        for path, text in _sources()
        for line in text.splitlines()
        if re.search(pattern, line) and not line.lstrip().startswith(("#", '"', "``", "-", ":"))
    ]
    expected = [] if home is None else [home]
    assert places == expected, places


def test_the_rule_of_successive_rotations_has_one_home():
    """Only rotkit/elementary.py multiplies turns in the fixed/body order (rotkit.sym derives
    the same rule symbolically, and tests/test_sym_vs_numeric.py holds the two together)."""
    rule = r"\w+\s*@\s*\w+\[-1\]|\[-1\]\s*@|matrices\.reverse\(\)|reduce\(np\.matmul"
    offenders = [
        str(path.relative_to(ROOT))
        for path, text in _sources()
        if path.relative_to(PACKAGE).parts[0] not in ("elementary.py", "sym")
        and re.search(rule, text)
    ]
    assert offenders == []


# --- the project carries its own design ---------------------------------------------------------


def test_no_reference_points_outside_the_repository():
    """DESIGN.md is the repository's own docs/DESIGN.md, and every mention says so."""
    design = ROOT / "docs/DESIGN.md"
    assert design.exists()
    text = design.read_text().split("## Slide errata", 1)[1].split("\n## ", 1)[0]
    for number in range(1, 9):
        assert re.search(rf"^{number}\. ", text, re.M), f"erratum {number} missing"
    bad = []
    for path in [
        *ROOT.glob("rotkit/**/*.py"),
        *ROOT.glob("**/README.md"),
        *ROOT.glob("tests/*.py"),
    ]:
        if ".venv" in path.parts:
            continue
        for k, line in enumerate(path.read_text().splitlines(), 1):
            if "DESIGN.md" in line and "docs/DESIGN.md" not in line:
                bad.append(f"{path.relative_to(ROOT)}:{k}")
    for nb in [*ROOT.glob("solutions/**/*.ipynb"), *ROOT.glob("notebooks/**/*.ipynb")]:
        if "DESIGN.md" in nb.read_text() and "docs/DESIGN.md" not in nb.read_text():
            bad.append(str(nb.relative_to(ROOT)))
    assert bad == [], "say docs/DESIGN.md: " + ", ".join(bad)
