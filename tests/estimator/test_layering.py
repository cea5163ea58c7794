"""The domain package imports no web code, and its sub-packages import only the layers below."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import estimator

WEB = ("fastapi", "starlette", "jinja2", "uvicorn", "pydantic")

#: The estimator's layers, bottom first: each may import itself and the layers before it.
LAYERS = (
    ("errors", "joints", "spreadsheet"),
    ("body",),
    ("device",),
    ("mechanics",),
    ("motion",),
    ("estimate",),
    ("recorded",),
    ("export",),
    ("sizing",),
    ("simulate",),
    ("fit",),
)
LEVEL = {name: level for level, names in enumerate(LAYERS) for name in names}
ROOT = Path(estimator.__file__).parent


def test_estimator_imports_no_web_code() -> None:
    code = (
        "import sys, pkgutil, importlib, estimator\n"
        "for m in pkgutil.walk_packages(estimator.__path__, 'estimator.'):\n"
        "    importlib.import_module(m.name)\n"
        f"print(sorted(w for w in {WEB!r} if w in sys.modules))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[]"


def _part(path: Path) -> str:
    """Return the layer name of a module file: its sub-package, or its own name at the top."""
    relative = path.relative_to(ROOT)
    return relative.parts[0] if len(relative.parts) > 1 else relative.stem


def _imported_parts(path: Path) -> set[str]:
    """Return the estimator layer names that a module imports, at any depth of its code."""
    parts: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("estimator"):
            names = node.module.split(".")[1:2] or [alias.name for alias in node.names]
            parts.update(n for n in names if n in LEVEL)
        elif isinstance(node, ast.Import):
            parts.update(a.name.split(".")[1] for a in node.names if a.name.startswith("estimator."))
    return parts


def test_every_module_belongs_to_a_layer() -> None:
    modules = [p for p in ROOT.rglob("*.py") if p.relative_to(ROOT) != Path("__init__.py")]
    assert {_part(p) for p in modules} == set(LEVEL)


def test_layers_import_only_below_themselves() -> None:
    upward = {
        f"{path.relative_to(ROOT)} imports estimator.{part}"
        for path in ROOT.rglob("*.py")
        if path.relative_to(ROOT) != Path("__init__.py")
        for part in _imported_parts(path)
        if LEVEL[part] > LEVEL[_part(path)]
    }
    assert upward == set()


def test_a_layer_that_imports_upward_is_caught(tmp_path: Path) -> None:
    module = tmp_path / "balance.py"
    module.write_text("from estimator.estimate.compute import estimate\nfrom estimator import errors\n")
    assert _imported_parts(module) == {"estimate", "errors"}
