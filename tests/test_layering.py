"""The house's shape: one-way layering, no import circle, small modules, an Ant-sized step."""

from __future__ import annotations

import ast
import importlib
import inspect
import pkgutil
import subprocess
import sys
from pathlib import Path

import pytest

import quadgait_env

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("quadgait_env", "agents")
HEAVY = ("mujoco", "gymnasium", "torch", "stable_baselines3", "matplotlib")

#: What each layer may import of the project (besides itself); anything else is a violation.
ALLOWED = {
    "quadgait_env.robots": {"quadgait_env.constants", "quadgait_env.errors"},
    "quadgait_env.gait": {
        "quadgait_env.constants",
        "quadgait_env.errors",
        "quadgait_env.frames",
        "quadgait_env.schema",
        "quadgait_env.robots",
    },
    "quadgait_env.envs": {
        "quadgait_env.constants",
        "quadgait_env.errors",
        "quadgait_env.frames",
        "quadgait_env.schema",
        "quadgait_env.robots",
        "quadgait_env.gait",
        "quadgait_env.presets",
        "quadgait_env.gl",
        "quadgait_env.io",
    },
}


def _module_files() -> dict[str, Path]:
    files = {}
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            parts = list(path.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            files[".".join(parts)] = path
    return files


def _imports(path: Path, known: set[str]) -> set[str]:
    """Every project module ``path`` imports, at module level or inside a function."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        names: list[str] = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
        for name in names:
            if name in known:
                found.add(name)
    return found


def _graph() -> dict[str, set[str]]:
    files = _module_files()
    known = set(files)
    return {name: _imports(path, known) - {name} for name, path in files.items()}


def test_no_import_circle_anywhere() -> None:
    graph = _graph()
    # A package's __init__ re-exporting its own modules is not a circle: drop parent edges.
    for name, deps in graph.items():
        graph[name] = {d for d in deps if not name.startswith(d + ".")}
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node: str) -> None:
        state[node] = 1
        stack.append(node)
        for dep in sorted(graph[node]):
            if state.get(dep) == 1:
                cycle = [*stack[stack.index(dep) :], dep]
                pytest.fail("import circle: " + " -> ".join(cycle))
            if dep not in state:
                visit(dep)
        stack.pop()
        state[node] = 2

    for node in sorted(graph):
        if node not in state:
            visit(node)


@pytest.mark.parametrize("layer", sorted(ALLOWED))
def test_each_layer_imports_only_the_layers_below(layer: str) -> None:
    allowed = ALLOWED[layer]
    for name, deps in _graph().items():
        if name != layer and not name.startswith(layer + "."):
            continue
        for dep in deps:
            inside = dep == layer or dep.startswith(layer + ".")
            below = any(dep == a or dep.startswith(a + ".") for a in allowed)
            assert inside or below, f"{name} imports {dep}, above its layer {layer}"


def test_nothing_in_the_package_imports_agents_scripts_or_the_plots() -> None:
    for name, deps in _graph().items():
        if name.startswith("quadgait_env") and not name.startswith("quadgait_env.viz"):
            bad = {d for d in deps if d.startswith(("agents", "quadgait_env.viz"))}
            assert not bad, f"{name} imports {sorted(bad)}"


@pytest.mark.parametrize(
    ("module", "absent"),
    [
        ("quadgait_env", HEAVY),
        ("quadgait_env.robots", (*HEAVY, "numba", "quadgait_env.gait")),
        ("quadgait_env.gait", HEAVY),
        ("quadgait_env.gait.motion", HEAVY),
        ("quadgait_env.presets", HEAVY),
        ("quadgait_env.envs", ("torch", "stable_baselines3", "optuna", "matplotlib", "agents")),
        ("agents", ("matplotlib",)),
    ],
)
def test_each_package_imports_in_a_fresh_interpreter_without_what_lies_above(
    module: str, absent: tuple[str, ...]
) -> None:
    code = f"import sys, {module};print(','.join(m for m in {absent!r} if m in sys.modules))"
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT
    )
    assert out.stdout.strip() == "", f"importing {module} loaded {out.stdout.strip()}"


def test_no_module_is_over_400_lines() -> None:
    for name, path in _module_files().items():
        lines = len(path.read_text(encoding="utf-8").splitlines())
        assert lines <= 400, f"{name} has {lines} lines"


def test_the_env_step_reads_like_ants() -> None:
    from quadgait_env.envs.env import QuadGaitEnv

    lines, _ = inspect.getsourcelines(QuadGaitEnv.step)
    assert len(lines) <= 40, f"QuadGaitEnv.step has {len(lines)} lines"


def test_every_name_in_every_all_resolves() -> None:
    modules = [quadgait_env]
    for info in pkgutil.walk_packages(quadgait_env.__path__, prefix="quadgait_env."):
        modules.append(importlib.import_module(info.name))
    for module in modules:
        for name in getattr(module, "__all__", ()):
            assert hasattr(module, name), f"{module.__name__}.__all__ names missing {name!r}"
