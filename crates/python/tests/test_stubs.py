"""The type stubs name exactly what the extension module exports, and every
export has a docstring."""

import ast
import pathlib

import fuzzynav
import fuzzynav._native as native

STUB = pathlib.Path(__file__).resolve().parents[1] / "python/fuzzynav/_native.pyi"


def stub_names():
    tree = ast.parse(STUB.read_text())
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
    return {n for n in names if not n.startswith("_") or n == "__version__"}


def test_the_stubs_name_every_export_and_nothing_else():
    exported = {n for n in dir(native) if not n.startswith("_") or n == "__version__"}
    assert stub_names() == exported
    assert set(fuzzynav.__all__) == exported


def test_every_export_and_method_has_a_docstring():
    for name in fuzzynav.__all__:
        obj = getattr(native, name)
        if name == "__version__":
            continue
        assert (obj.__doc__ or "").strip(), name
    for cls in (fuzzynav.Engine, fuzzynav.Scenario):
        for m in dir(cls):
            if not m.startswith("_"):
                assert (getattr(cls, m).__doc__ or "").strip(), f"{cls.__name__}.{m}"
