"""The public API: every name in __all__ resolves, __all__ is sorted, importing does no work."""

import importlib
import pkgutil
import subprocess
import sys

import fault_tolerant_design as ftd


def test_all_sorted_and_resolves():
    assert list(ftd.__all__) == sorted(ftd.__all__)
    for name in ftd.__all__:
        assert getattr(ftd, name) is not None, name


def test_unknown_attribute_raises():
    try:
        ftd.no_such_name  # noqa: B018
    except AttributeError as exc:
        assert "no_such_name" in str(exc)
    else:
        raise AssertionError("expected AttributeError")


def test_import_is_lazy():
    code = (
        "import sys, fault_tolerant_design;"
        "heavy=[m for m in ('pinocchio','numba','meshcat','scipy','matplotlib') if m in sys.modules];"
        "print(','.join(heavy))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


def test_submodule_all_resolves():
    names = [
        m.name
        for m in pkgutil.walk_packages(ftd.__path__, "fault_tolerant_design.")
        if not m.name.endswith("__main__")
    ]
    assert len(names) > 10
    for name in names:
        mod = importlib.import_module(name)
        if not hasattr(mod, "__all__"):
            continue
        # Sorting of submodule __all__ is enforced by ruff (RUF022, isort-style order).
        for attr in mod.__all__:
            assert hasattr(mod, attr), f"{name}.{attr}"
