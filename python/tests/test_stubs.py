"""The hand-written stubs `mrtrain/_native.pyi` agree with the extension at runtime: the same
public names, and for every function, constructor and method the same parameters (names, kinds
and defaults, read from the runtime's `__text_signature__` via `inspect.signature`); and mypy's
`stubtest` finds nothing to report."""

from __future__ import annotations

import ast
import inspect
import os
import pathlib
import subprocess
import sys
from typing import Any, Dict, List, Optional, Tuple

import pytest

import mrtrain
from mrtrain import _native

STUB = pathlib.Path(mrtrain.__file__).with_name("_native.pyi")
STUB_TREE = ast.parse(STUB.read_text(encoding="utf-8"))

Parameter = Tuple[str, Any, Any]  # (name, kind, default or inspect.Parameter.empty)


def stub_parameters(function: ast.FunctionDef, drop_first: bool) -> List[Parameter]:
    """The parameters of a stub `def` as (name, kind, default)."""
    args = function.args
    empty = inspect.Parameter.empty
    positional = args.posonlyargs + args.args
    defaults: List[Any] = [empty] * (len(positional) - len(args.defaults))
    defaults += [ast.literal_eval(d) for d in args.defaults]
    result: List[Parameter] = []
    for index, (arg, default) in enumerate(zip(positional, defaults)):
        kind = (
            inspect.Parameter.POSITIONAL_ONLY
            if index < len(args.posonlyargs)
            else inspect.Parameter.POSITIONAL_OR_KEYWORD
        )
        result.append((arg.arg, kind, default))
    if args.vararg:
        result.append((args.vararg.arg, inspect.Parameter.VAR_POSITIONAL, empty))
    for arg, default in zip(args.kwonlyargs, args.kw_defaults):
        value = empty if default is None else ast.literal_eval(default)
        result.append((arg.arg, inspect.Parameter.KEYWORD_ONLY, value))
    if args.kwarg:
        result.append((args.kwarg.arg, inspect.Parameter.VAR_KEYWORD, empty))
    return result[1:] if drop_first else result


def runtime_parameters(obj: Any, drop_first: bool) -> List[Parameter]:
    """The parameters of a runtime callable, with `self` and the `/` marker of methods dropped."""
    parameters = list(inspect.signature(obj).parameters.values())
    if drop_first:
        parameters = parameters[1:]
    # pyo3 marks `self` positional-only; the stub's plain `self` is equivalent.
    kinds = {inspect.Parameter.POSITIONAL_ONLY: inspect.Parameter.POSITIONAL_OR_KEYWORD}
    return [(p.name, kinds.get(p.kind, p.kind), p.default) for p in parameters]


def normalise(parameters: List[Parameter]) -> List[Parameter]:
    kinds = {inspect.Parameter.POSITIONAL_ONLY: inspect.Parameter.POSITIONAL_OR_KEYWORD}
    return [(n, kinds.get(k, k), d) for n, k, d in parameters]


def is_property(function: ast.FunctionDef) -> bool:
    return any(isinstance(d, ast.Name) and d.id == "property" for d in function.decorator_list)


def is_static(function: ast.FunctionDef) -> bool:
    return any(isinstance(d, ast.Name) and d.id == "staticmethod" for d in function.decorator_list)


def stub_names() -> Dict[str, ast.AST]:
    names: Dict[str, ast.AST] = {}
    for node in STUB_TREE.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names[node.name] = node
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names[node.target.id] = node
    return {n: v for n, v in names.items() if not n.startswith("_") or n == "__version__"}


def runtime_names() -> set:
    return {n for n in dir(_native) if not n.startswith("_") or n == "__version__"}


def test_stub_declares_exactly_the_runtime_names() -> None:
    assert set(stub_names()) == runtime_names()
    declared = next(
        node.value
        for node in STUB_TREE.body
        if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", "") == "__all__"
    )
    assert sorted(ast.literal_eval(declared)) == sorted(_native.__all__)


def run_mypy(arguments: List[str], cache: pathlib.Path) -> "subprocess.CompletedProcess[str]":
    """Runs `python -m <arguments>` in the scratch directory `cache` (mypy's cache goes there;
    the package under test is the installed one)."""
    return subprocess.run(
        [sys.executable, "-m", *arguments],
        capture_output=True,
        text=True,
        cwd=cache,
        env={**os.environ, "MYPY_CACHE_DIR": str(cache / ".mypy_cache")},
    )


def test_mypy_stubtest_is_clean(tmp_path: pathlib.Path) -> None:
    # mypy is in the `test` extra; stubtest imports the installed extension and checks every
    # stub (signatures, finality, module attributes) against it.
    pytest.importorskip("mypy", reason="mypy is in the `test` extra: pip install '.[test]'")
    result = run_mypy(["mypy.stubtest", "mrtrain._native"], tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr


def test_package_type_checks_strictly(tmp_path: pathlib.Path) -> None:
    # The stubs are valid for a type checker and `mrtrain/__init__.py` uses them consistently.
    pytest.importorskip("mypy", reason="mypy is in the `test` extra: pip install '.[test]'")
    result = run_mypy(["mypy", "--strict", "-p", "mrtrain"], tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr


def test_package_reexports_every_native_name() -> None:
    exported = set(mrtrain.__all__)
    native = {n for n in runtime_names() if not n.isupper() and n != "__version__"}
    assert native <= exported
    assert all(hasattr(mrtrain, n) for n in exported)


FUNCTIONS = [n for n, v in stub_names().items() if isinstance(v, ast.FunctionDef)]
CLASSES = [n for n, v in stub_names().items() if isinstance(v, ast.ClassDef)]


@pytest.mark.parametrize("name", FUNCTIONS)
def test_function_signature_matches(name: str) -> None:
    node = stub_names()[name]
    assert isinstance(node, ast.FunctionDef)
    assert stub_parameters(node, drop_first=False) == runtime_parameters(getattr(_native, name), False)
    assert getattr(_native, name).__doc__, f"{name} has no docstring"


def class_members(node: ast.ClassDef) -> Dict[str, ast.FunctionDef]:
    return {f.name: f for f in node.body if isinstance(f, ast.FunctionDef)}


@pytest.mark.parametrize("name", CLASSES)
def test_class_members_match(name: str) -> None:
    node = stub_names()[name]
    assert isinstance(node, ast.ClassDef)
    cls = getattr(_native, name)
    members = class_members(node)
    runtime = {m for m in vars(cls) if not m.startswith("_")}
    assert {m for m in members if not m.startswith("_")} == runtime
    for member, function in members.items():
        if member == "__new__":
            assert cls.__text_signature__ is not None, f"{name} has no runtime constructor"
            stub = stub_parameters(function, drop_first=True)
            assert normalise(stub) == runtime_parameters(cls, drop_first=False)
        elif member.startswith("__"):
            assert hasattr(cls, member)
        elif is_property(function):
            assert inspect.isdatadescriptor(vars(cls)[member]), f"{name}.{member} is no property"
        else:
            static = isinstance(inspect.getattr_static(cls, member), staticmethod)
            assert static == is_static(function), f"{name}.{member}: staticmethod mismatch"
            stub = stub_parameters(function, drop_first=not static)
            assert stub == runtime_parameters(getattr(cls, member), drop_first=not static)
    assert "__init__" not in members, f"{name}: pyo3 classes are built by __new__"
    if "__new__" not in members:
        assert getattr(cls, "__text_signature__", None) is None, f"stub of {name} lacks __new__"


def test_every_runtime_member_has_a_docstring() -> None:
    missing: List[str] = []
    for name in CLASSES:
        cls = getattr(_native, name)
        if not cls.__doc__:
            missing.append(name)
        for member, value in vars(cls).items():
            if not member.startswith("_") and not getattr(value, "__doc__", None):
                missing.append(f"{name}.{member}")
    assert not missing


