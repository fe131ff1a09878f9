"""The package's shape: imports flow one way between layers, and no unit grows past its size.

Imports are read from the source with ``ast`` (module level, functions and ``TYPE_CHECKING``
blocks alike), so a cycle hidden behind a lazy import fails here too.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGE = SRC / "qwalk"

LAYERS = ("gait", "kinematics", "robots", "control", "envs", "evaluation", "optimize", "cli")
"""The subpackages bottom-up: each may import those before it, never one after it."""
FOUNDATION = ("errors", "yamlio", "geometry", "terrain", "field")
"""Top-level modules every layer may use; they import no layer."""

MAX_MODULE_LINES = 500
MAX_CLASS_LINES = 300
MAX_FUNCTION_LINES = 60
LONG_FUNCTION_NOTE = "Long because"
"""A longer function must say why in its docstring, in a sentence starting with these words."""


def _module_name(path: Path) -> str:
    parts = path.relative_to(SRC).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def _imports(name: str) -> set[str]:
    """The qwalk modules that module ``name`` imports, anywhere in its body."""
    tree = ast.parse(MODULES[name].read_text(encoding="utf-8"))
    package = name if MODULES[name].name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(package.split(".")[: len(package.split(".")) - node.level + 1])
                base = f"{base}.{node.module}" if node.module else base
            targets = [base] + [f"{base}.{alias.name}" for alias in node.names]
        else:
            continue
        found.update(t for t in targets if t in MODULES and t != name)
    return found


def _layer(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def test_no_import_cycle() -> None:
    graph = {name: _imports(name) for name in MODULES}
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node: str) -> None:
        state[node] = 1
        stack.append(node)
        for child in sorted(graph[node]):
            if state.get(child) == 1:
                cycle = [*stack[stack.index(child) :], child]
                pytest.fail("import cycle: " + " -> ".join(cycle))
            if child not in state:
                visit(child)
        stack.pop()
        state[node] = 2

    for name in sorted(graph):
        if name not in state:
            visit(name)


def test_layers_import_downwards_only() -> None:
    wrong = []
    for name in MODULES:
        own = _layer(name)
        for target in _imports(name):
            other = _layer(target)
            if own in FOUNDATION and other in LAYERS:
                wrong.append(f"{name} -> {target}")
            if own in LAYERS and other in LAYERS and LAYERS.index(other) > LAYERS.index(own):
                wrong.append(f"{name} -> {target}")
    assert not wrong, "imports against the layer order: " + ", ".join(sorted(wrong))


def test_every_module_has_a_layer() -> None:
    assert {_layer(n) for n in MODULES} <= {"", *LAYERS, *FOUNDATION}


def test_gait_needs_numpy_only() -> None:
    for name, path in MODULES.items():
        if _layer(name) != "gait":
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Import | ast.ImportFrom):
                roots = [a.name for a in node.names] if isinstance(node, ast.Import) else []
                roots.append(getattr(node, "module", None) or "")
                for root in roots:
                    assert root.split(".")[0] not in {"mujoco", "optuna", "mink"}, name


def _oversized() -> list[str]:
    found = []
    for name, path in MODULES.items():
        text = path.read_text(encoding="utf-8")
        if text.count("\n") > MAX_MODULE_LINES:
            found.append(f"module {name}: {text.count(chr(10))} lines")
        for node in ast.walk(ast.parse(text)):
            if not isinstance(node, ast.ClassDef | ast.FunctionDef):
                continue
            length = (node.end_lineno or node.lineno) - node.lineno + 1
            if isinstance(node, ast.ClassDef) and length > MAX_CLASS_LINES:
                found.append(f"class {name}.{node.name}: {length} lines")
            long = isinstance(node, ast.FunctionDef) and length > MAX_FUNCTION_LINES
            if long and LONG_FUNCTION_NOTE not in (ast.get_docstring(node) or ""):
                found.append(f"function {name}.{node.name}: {length} lines")
    return found


def test_no_unit_over_its_size() -> None:
    found = _oversized()
    assert not found, "\n".join(found)
