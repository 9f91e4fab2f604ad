"""The package's surface: __all__, the type stubs and the docstrings cover every public name."""

import ast
import inspect
import pathlib
import re

import kinerr
from kinerr import _core

STUB = pathlib.Path(kinerr.__file__).with_name("_core.pyi")
# Attributes every pybind11 class or enum has; not part of kinerr's own API.
INHERITED = set(dir(object)) | {"__annotations__", "__entries", "__members__", "__getstate__",
                                "__setstate__", "__index__", "__int__", "name", "value"}


def public_names(namespace):
    return {name for name in dir(namespace) if not name.startswith("_")}


def stub_tree():
    return ast.parse(STUB.read_text())


def stub_top_level_names(tree):
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
    return {n for n in names if not n.startswith("_")}


def stub_members(class_node):
    names = set()
    for node in class_node.body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
        elif isinstance(node, ast.Assign):  # enum values
            names.update(t.id for t in node.targets if isinstance(t, ast.Name))
    return names


def test_all_matches_the_compiled_module():
    assert sorted(kinerr.__all__) == sorted(public_names(_core))
    for name in kinerr.__all__:
        assert getattr(kinerr, name) is getattr(_core, name), name


def test_stub_names_match_the_compiled_module():
    assert stub_top_level_names(stub_tree()) == public_names(_core)


def test_stub_classes_list_every_member():
    classes = {node.name: node for node in stub_tree().body if isinstance(node, ast.ClassDef)}
    for name, node in classes.items():
        cls = getattr(_core, name)
        if issubclass(cls, BaseException):
            continue
        own = {m for m in vars(cls) if not m.startswith("_") or m in ("__call__", "__mul__", "__len__")}
        own -= INHERITED
        missing = own - stub_members(node)
        assert not missing, f"{name}: {sorted(missing)} not in the stub"
        extra = {m for m in stub_members(node) if not m.startswith("_")} - set(dir(cls))
        assert not extra, f"{name}: stub lists {sorted(extra)}, which the class lacks"
        nested = [n for n in node.body if isinstance(n, ast.ClassDef)]
        for inner in nested:
            assert stub_members(inner) == set(getattr(cls, inner.name).__members__), inner.name


def described(doc, name):
    """True if `doc` has text beyond the signature lines pybind11 writes ("name(...) -> ...",
    "Overloaded function.", "1. name(...)")."""
    signature = re.compile(rf"^(\d+\. )?{re.escape(name)}\(.*$|^Overloaded function\.$")
    return any(line.strip() and not signature.match(line.strip()) for line in (doc or "").splitlines())


def test_every_public_object_has_a_docstring():
    undocumented = []
    for name in public_names(_core):
        obj = getattr(_core, name)
        if isinstance(obj, (int, float, str)):
            continue
        if not described(obj.__doc__, name):
            undocumented.append(name)
        if inspect.isclass(obj):
            for member, value in vars(obj).items():
                if member.startswith("_") and member not in ("__init__", "__call__", "__mul__"):
                    continue
                if member in INHERITED or isinstance(value, (int, float, str)) or value is None:
                    continue
                if isinstance(value, obj) or (inspect.isclass(value) and value is not obj):
                    continue  # enum values; nested classes are checked as their own objects
                if not described(getattr(value, "__doc__", None), member):
                    undocumented.append(f"{name}.{member}")
    assert not undocumented, undocumented


def test_exception_hierarchy():
    assert issubclass(kinerr.InvalidInput, ValueError)
    assert issubclass(kinerr.ConfigError, ValueError)
    assert issubclass(kinerr.ResourceLimit, ValueError) and issubclass(kinerr.ResourceLimit, MemoryError)
    assert issubclass(kinerr.OutputError, OSError)
    for error in (kinerr.InvalidInput, kinerr.ConfigError, kinerr.ResourceLimit, kinerr.OutputError):
        assert issubclass(error, kinerr.Error)
        assert error.__module__ == "kinerr"


def test_version_is_the_projects():
    cmake = (pathlib.Path(__file__).resolve().parents[2] / "CMakeLists.txt").read_text()
    assert f"project(kinerr VERSION {kinerr.__version__} " in cmake
