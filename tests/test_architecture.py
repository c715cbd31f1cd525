"""The house: packages in layers, no import circle, no reach into another module's private names.

The layer order is import-linter's contract in pyproject.toml (run here with ``lint-imports``);
the module-level checks below read the sources' imports themselves (with :mod:`ast`), so they
also see the imports inside functions. Imports under ``if TYPE_CHECKING:`` never run and are
not counted. Each checker is also shown to fail on a small tree built to break its rule.
"""

from __future__ import annotations

import ast
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import urdfscrew

PACKAGE = Path(urdfscrew.__file__).resolve().parent
ROOT = Path(__file__).resolve().parents[1]

#: The one import against the layer order, declared in pyproject.toml's contract:
#: Mechanism.assemble imports closing loops on first use (a convenience).
DECLARED_UPWARD = {("urdfscrew.mechanism.mechanism", "urdfscrew.closure.assembly")}


def _module_name(path: Path, root: Path) -> str:
    parts = list(path.relative_to(root.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _type_checking_nodes(tree: ast.AST) -> set[int]:
    """Ids of the nodes inside ``if TYPE_CHECKING:`` blocks."""
    out: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If):
            test = node.test
            name = test.id if isinstance(test, ast.Name) else getattr(test, "attr", None)
            if name == "TYPE_CHECKING":
                for child in node.body:
                    out.update(id(n) for n in ast.walk(child))
    return out


def imports(root: Path) -> tuple[dict[str, set[str]], list[tuple[str, str, str]]]:
    """Module -> the package modules it imports at run time; and the private names imported.

    Returns:
        ``(graph, private)``: ``graph[m]`` the modules ``m`` imports (a name imported from a
        package resolves to its submodule when there is one); ``private`` the triples
        ``(importer, module, name)`` of ``from module import _name`` across modules.
    """
    files = {_module_name(p, root): p for p in root.rglob("*.py")}
    graph: dict[str, set[str]] = {m: set() for m in files}
    private: list[tuple[str, str, str]] = []
    for mod, path in files.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        skip = _type_checking_nodes(tree)
        package = mod if path.name == "__init__.py" else mod.rpartition(".")[0]
        for node in ast.walk(tree):
            if id(node) in skip:
                continue
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")[: len(package.split(".")) - node.level + 1]
                    target = ".".join(base + ([node.module] if node.module else []))
                else:
                    target = node.module or ""
                if target.split(".")[0] != root.name:
                    continue
                for alias in node.names:
                    sub = f"{target}.{alias.name}"
                    graph[mod].add(sub if sub in files else target)
                    if alias.name.startswith("_") and target != mod:
                        private.append((mod, target, alias.name))
            elif isinstance(node, ast.Import):
                for alias in node.names:
                    if alias.name.split(".")[0] == root.name:
                        graph[mod].add(alias.name)
    for mod in graph:
        graph[mod].discard(mod)
    return graph, private


def cycles(graph: dict[str, set[str]], ignored: set[tuple[str, str]] = frozenset()
           ) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    edges = {m: {t for t in ts if t in graph and (m, t) not in ignored} for m, ts in graph.items()}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in edges:
        if v not in index:
            visit(v)
    return out


def _package_graph(graph: dict[str, set[str]]) -> dict[str, set[str]]:
    """Package -> packages its modules import (``urdfscrew.x.y`` belongs to ``urdfscrew.x``)."""
    def pkg(m: str) -> str:
        return ".".join(m.split(".")[:2])

    out: dict[str, set[str]] = {}
    for m, ts in graph.items():
        if m == "urdfscrew":  # the top-level re-exports import every package
            continue
        out.setdefault(pkg(m), set()).update(pkg(t) for t in ts if pkg(t) != "urdfscrew")
    for p in out:
        out[p].discard(p)
    return out


# --------------------------------------------------------------------------------------------
# The package itself
# --------------------------------------------------------------------------------------------
def test_no_import_circle_between_modules():
    graph, _ = imports(PACKAGE)
    graph.pop("urdfscrew", None)  # the top-level re-exports
    assert cycles(graph, DECLARED_UPWARD) == []


def test_no_import_circle_between_packages():
    graph, _ = imports(PACKAGE)
    for source, target in DECLARED_UPWARD:
        graph[source].discard(target)
    assert cycles(_package_graph(graph)) == []


def test_no_module_imports_another_modules_private_names():
    _, private = imports(PACKAGE)
    assert private == []


def test_top_level_holds_only_the_package_folders():
    files = {p.name for p in PACKAGE.iterdir() if p.is_file() and p.suffix == ".py"}
    assert files == {"__init__.py", "__main__.py", "errors.py"}
    folders = {p.name for p in PACKAGE.iterdir() if p.is_dir() and p.name != "__pycache__"}
    assert {"analysis", "batch", "cli", "closure", "figures", "formats", "linalg", "maps",
            "mechanism", "screws", "sweeps"} <= folders
    for folder in folders - {"bundled_models"}:
        assert (PACKAGE / folder / "__init__.py").is_file(), folder


def test_modules_stay_under_600_lines():
    long = {str(p.relative_to(PACKAGE)): n for p in PACKAGE.rglob("*.py")
            if (n := len(p.read_text(encoding="utf-8").splitlines())) > 600}
    assert long == {}


def test_lint_imports_keeps_every_contract():
    exe = shutil.which("lint-imports", path=os.pathsep.join(
        [str(Path(sys.executable).parent), os.environ.get("PATH", "")]))
    assert exe is not None, "lint-imports is missing: pip install '.[test]' (import-linter)"
    run = subprocess.run([exe, "--config", str(ROOT / "pyproject.toml"), "--no-cache"], cwd=ROOT,
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-2000:]
    assert "0 broken" in run.stdout


# --------------------------------------------------------------------------------------------
# The checkers fail on trees that break their rules
# --------------------------------------------------------------------------------------------
def _tree(tmp_path: Path, files: dict[str, str]) -> Path:
    root = tmp_path / "urdfscrew"
    for rel, text in files.items():
        p = root / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)
    return root


def test_checker_sees_a_circle_through_a_function_level_import(tmp_path):
    root = _tree(tmp_path, {
        "__init__.py": "",
        "a/__init__.py": "",
        "a/one.py": "from ..b.two import g\n",
        "b/__init__.py": "",
        "b/two.py": "def g():\n    from ..a import one\n    return one\n",
    })
    graph, _ = imports(root)
    assert cycles(graph) == [["urdfscrew.a.one", "urdfscrew.b.two"]]
    assert cycles(graph, {("urdfscrew.b.two", "urdfscrew.a.one")}) == []


def test_checker_ignores_type_checking_imports(tmp_path):
    root = _tree(tmp_path, {
        "__init__.py": "",
        "one.py": "from .two import g\n",
        "two.py": ("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
                   "    from .one import X\ndef g(): ...\n"),
    })
    graph, _ = imports(root)
    assert cycles(graph) == []


def test_checker_sees_a_private_import(tmp_path):
    root = _tree(tmp_path, {
        "__init__.py": "",
        "one.py": "def _helper(): ...\n",
        "pkg/__init__.py": "",
        "pkg/two.py": "def f():\n    from ..one import _helper\n    return _helper\n",
    })
    _, private = imports(root)
    assert private == [("urdfscrew.pkg.two", "urdfscrew.one", "_helper")]


@pytest.mark.parametrize("upward", ["from ..cli import main\n",
                                    "def f():\n    from ..figures import pictures\n"])
def test_lint_imports_breaks_on_an_upward_import(tmp_path, upward):
    """A copy of the package with one import against the layers fails the contract."""
    exe = shutil.which("lint-imports", path=str(Path(sys.executable).parent))
    if exe is None:
        pytest.fail("lint-imports is missing: pip install '.[test]' (import-linter)")
    copy = tmp_path / "src" / "urdfscrew"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__", "bundled_models"))
    target = copy / "screws" / "pairs.py"
    target.write_text(target.read_text(encoding="utf-8") + "\n" + upward)
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    env = dict(os.environ, PYTHONPATH=str(tmp_path / "src"))
    run = subprocess.run([exe, "--config", str(tmp_path / "pyproject.toml"), "--no-cache"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=300, env=env)
    assert run.returncode != 0
    assert "urdfscrew.screws.pairs" in run.stdout


def test_no_test_module_imports_another():
    """Shared test helpers live in tests/*.py beside the package folders, not in test modules.

    A test module importing another works only when pytest happens to have put the other's
    folder on the path (a whole run), so a folder run alone fails.
    """
    tests = Path(__file__).resolve().parent
    found = []
    for path in tests.rglob("test_*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = ([node.module or ""] if isinstance(node, ast.ImportFrom) and not node.level
                     else [a.name for a in node.names] if isinstance(node, ast.Import) else [])
            found += [(path.name, n) for n in names if n.split(".")[0].startswith("test_")]
    assert found == []


def test_test_module_names_are_unique():
    """Test folders are not packages, so pytest imports each test module by its base name: two
    of one name (tests/screws/test_pairs.py beside tests/mechanism/test_pairs.py) stop the
    whole run at collection. A module's test is then named after what it tests there."""
    tests = Path(__file__).resolve().parent
    names: dict[str, list[str]] = {}
    for path in tests.rglob("test_*.py"):
        names.setdefault(path.name, []).append(str(path.relative_to(tests)))
    assert {n: p for n, p in names.items() if len(p) > 1} == {}
