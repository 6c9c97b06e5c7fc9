"""The package's layers: each subpackage imports only from the ones below it, so the
dependency order reads from the folder tree (the runner on top, composing everything)."""

from __future__ import annotations

import ast
from pathlib import Path

import hiprl

PACKAGE = Path(hiprl.__file__).parent
# Bottom to top. The shared modules at the package's root (errors, resources, ontology,
# config, ray_support) and the artifacts package sit under every layer.
LAYERS = ("sim", "tasks", "knowledge", "perception", "planning", "controllers", "learning", "runner")
SHARED = {"errors", "resources", "ontology", "config", "artifacts", "ray_support"}


def imported_subpackages(path: Path) -> set[str]:
    """The hiprl subpackages or root modules `path` imports, at any depth of the file."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        names = [node.module] if isinstance(node, ast.ImportFrom) and node.module else []
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        found.update(name.split(".")[1] for name in names if name.startswith("hiprl."))
    return found


def test_each_layer_imports_only_from_below():
    upward = []
    for index, layer in enumerate(LAYERS):
        allowed = SHARED | set(LAYERS[: index + 1])
        for path in sorted((PACKAGE / layer).rglob("*.py")):
            for imported in sorted(imported_subpackages(path) - allowed):
                upward.append(f"{path.relative_to(PACKAGE)} imports hiprl.{imported}")
    assert not upward, "imports from a higher layer:\n" + "\n".join(upward)


def test_shared_modules_import_no_layer():
    for name in sorted(SHARED):
        paths = [PACKAGE / f"{name}.py"] if (PACKAGE / f"{name}.py").is_file() else sorted((PACKAGE / name).rglob("*.py"))
        for path in paths:
            assert not imported_subpackages(path) & set(LAYERS), f"{path.relative_to(PACKAGE)} imports a layer"


def test_every_subpackage_has_a_layer():
    subpackages = {path.parent.name for path in PACKAGE.glob("*/__init__.py")}
    assert subpackages <= set(LAYERS) | SHARED
