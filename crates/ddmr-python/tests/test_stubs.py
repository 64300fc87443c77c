"""The type stubs (ddmr/_ddmr.pyi) and the module agree: every stubbed name
imports, every public name is stubbed, and everything public is documented."""

import ast
import inspect
import pathlib

import pytest

import ddmr
import ddmr._ddmr as ext

STUB = pathlib.Path(ddmr.__file__).with_name("_ddmr.pyi")


def stubbed():
    tree = ast.parse(STUB.read_text())
    names, members = [], {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.append(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.append(node.target.id)
        elif isinstance(node, ast.Assign):
            names.extend(t.id for t in node.targets if isinstance(t, ast.Name))
        if isinstance(node, ast.ClassDef):
            members[node.name] = [n.name for n in node.body if isinstance(n, ast.FunctionDef)]
    # Private names are the stub's own type aliases.
    public = [n for n in names if not n.startswith("_") or n == "__version__"]
    return public, members


def test_the_stub_file_ships_with_the_package():
    assert STUB.is_file() and STUB.with_name("py.typed").is_file()


def test_every_stubbed_name_imports():
    names, members = stubbed()
    assert len(names) > 35
    for name in names:
        assert hasattr(ext, name), f"{name} is stubbed but not in ddmr._ddmr"
        assert hasattr(ddmr, name), f"{name} is stubbed but not re-exported by ddmr"
        exec(f"from ddmr import {name}", {})
    for cls, methods in members.items():
        for method in methods:
            assert hasattr(getattr(ext, cls), method), f"{cls}.{method} is stubbed but missing"


def test_every_public_name_is_stubbed():
    names, members = stubbed()
    public = {n for n in dir(ext) if not n.startswith("_")} | {"__version__"}
    assert public == set(names)
    for cls, methods in members.items():
        actual = {n for n in vars(getattr(ext, cls)) if not n.startswith("_")}
        assert actual <= set(methods), f"{cls}: not stubbed: {actual - set(methods)}"


def test_the_package_exports_and_documents_everything():
    assert set(ddmr.__all__) >= set(stubbed()[0])
    for name in ddmr.__all__:
        obj = getattr(ddmr, name)
        if name == "__version__":
            continue
        assert inspect.getdoc(obj), f"{name} has no docstring"
        if inspect.isclass(obj):
            for attr, value in vars(obj).items():
                if not attr.startswith("_"):
                    assert inspect.getdoc(value), f"{name}.{attr} has no docstring"


@pytest.mark.parametrize("name", ["rrt", "birrt", "rrt_star", "hybrid_astar", "plan"])
def test_the_python_wrappers_take_the_documented_keywords(name):
    params = inspect.signature(getattr(ddmr, name)).parameters
    assert list(params)[:3] == ["world", "start", "goal"]


def test_no_typing_name_is_a_public_attribute_of_the_package():
    import typing

    public = {n for n in dir(ddmr) if not n.startswith("_")}
    typing_names = {n for n in dir(typing) if not n.startswith("_")}
    assert public.isdisjoint(typing_names), sorted(public & typing_names)
    # What remains public is what the package exports, and its pose alias.
    assert public <= set(ddmr.__all__) | {"PoseLike"}, sorted(public - set(ddmr.__all__))
