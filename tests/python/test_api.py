# SPDX-License-Identifier: BSD-3-Clause
"""The package's surface: a docstring on every public class, function,
method and property, the generated stubs present and parseable, py.typed,
and the version of the CMake project."""

import ast
import inspect
import pathlib
import re

import fingersmc
from fingersmc import _core


def public_members(obj):
    for name, value in inspect.getmembers(obj):
        if not name.startswith("_"):
            yield name, value


def test_every_public_name_has_a_docstring():
    missing = []
    for name in fingersmc.__all__:
        obj = getattr(fingersmc, name)
        if isinstance(obj, dict):  # the registries
            continue
        if not (obj.__doc__ or "").strip():
            missing.append(name)
        # An exception class's members are BaseException's (args has no docstring).
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            for member, value in public_members(obj):
                if not (getattr(value, "__doc__", None) or "").strip() and not isinstance(value, (str, bool)):
                    missing.append(f"{name}.{member}")
    assert not missing, "no docstring: " + ", ".join(missing)


def test_docstrings_give_units():
    # Every model method's docstring has a [unit].
    for name, method in public_members(fingersmc.Model):
        if callable(method):
            assert re.search(r"\[[^\]]+\]", method.__doc__), name
    for name, cls in fingersmc.CONTROLLERS.items():
        for key in cls().options:
            assert f"    {key}" in cls.__doc__, (name, key)


def test_stubs_ship_and_parse():
    package = pathlib.Path(fingersmc.__file__).parent
    stub = package / "_core.pyi"
    assert stub.is_file(), "the wheel has no _core.pyi"
    tree = ast.parse(stub.read_text(encoding="utf-8"))
    classes = {n.name for n in tree.body if isinstance(n, ast.ClassDef)}
    assert {"Params", "Model", "ModelF32", "PolynomialReference"} <= classes
    assert {cls.__name__ for cls in fingersmc.CONTROLLERS.values()} <= classes
    functions = {n.name: ast.get_docstring(n) for n in tree.body if isinstance(n, ast.FunctionDef)}
    for name in ("run_scenario_args", "write_trace", "sim_option_infos", "sweep_rows", "check_sweep",
                 "sweep_option_infos"):
        assert functions.get(name), f"{name}: not in the stubs or without a docstring"
    assert (package / "py.typed").is_file()


def test_version_is_the_cmake_projects(source_dir):
    text = (source_dir / "CMakeLists.txt").read_text(encoding="utf-8")
    version = re.search(r"project\(fingersmc\s+VERSION\s+([0-9.]+)", text).group(1)
    assert fingersmc.__version__ == version


def test_core_is_the_compiled_module():
    assert pathlib.Path(_core.__file__).suffix in (".so", ".pyd")
