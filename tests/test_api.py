"""The public API: the top-level spine resolves lazily, subpackages say what their layer owns,
and the wheel's package list matches the subpackages on disk."""

import ast
import importlib
import pkgutil
import subprocess
import sys
import tomllib
from pathlib import Path

import fault_tolerant_design as ftd
from fault_tolerant_design import errors, seeds

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "fault_tolerant_design"

#: The spine a user needs (issue 11), every name a step of the toolkit.
SPINE = {
    "Configuration",
    "DEFAULT_SEED",
    "DHTable",
    "Kinematics",
    "RobotModel",
    "analyze",
    "analyze_planar",
    "catalog_names",
    "dh_from_jacobian",
    "dh_to_urdf",
    "errors",
    "estimate_workspace",
    "load_robot",
    "measure",
    "named_jacobian",
    "planar_designs",
    "positioning_design",
    "reproduce",
    "show_arms",
    "write_arms_html",
}


def _isort_key(name: str) -> tuple[int, str]:
    """ruff's RUF022 order: SCREAMING_CASE, then CamelCase, then the rest."""
    return (0 if name.isupper() else 1 if name[0].isupper() else 2, name)


def test_all_is_the_sorted_spine_and_resolves():
    assert set(ftd.__all__) == SPINE
    assert list(ftd.__all__) == sorted(ftd.__all__, key=_isort_key)
    for name in ftd.__all__:
        value = getattr(ftd, name)
        assert value is not None, name
        assert name in dir(ftd)
    assert ftd.errors is errors and ftd.DEFAULT_SEED == seeds.DEFAULT_SEED
    assert ftd.load_robot("planar3r_1").dof == 3
    assert abs(ftd.measure(ftd.named_jacobian("eq32"), 1).K - 3**-0.5) < 1e-12  # eq (34)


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
        "heavy=[m for m in ('pinocchio','numba','meshcat','scipy','matplotlib','numpy') "
        "if m in sys.modules];"
        "mine=[m for m in sys.modules if m.startswith('fault_tolerant_design.')];"
        "print(','.join(heavy + mine))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


def test_subpackages_say_what_their_layer_owns_and_import_nothing():
    inits = sorted(PACKAGE.glob("*/__init__.py"))
    assert {p.parent.name for p in inits} >= {
        "analysis",
        "cli",
        "execution",
        "core",
        "design",
        "engine",
        "report",
        "viewer",
    }
    for init in inits:
        if init.parent.name in CONCEPT_PACKAGES:
            continue  # a concept package exports its names (test below)
        if init.parent.name == "cli":
            continue  # the CLI's __init__ is its entry point (build_parser, main)
        tree = ast.parse(init.read_text())
        doc = ast.get_docstring(tree)
        assert doc and doc.startswith(f"{init.parent.name}:") and "owns" in doc.lower(), init
        assert all(isinstance(n, ast.Expr) for n in tree.body), f"{init} does more than document"


#: Sub-packages of one concept each: their ``__init__`` exports the public names of their modules.
CONCEPT_PACKAGES = ("execution", "selfmotion", "planar", "workspace", "volumes")


def test_concept_packages_export_every_public_name_of_their_modules():
    inits = [p for p in PACKAGE.rglob("__init__.py") if p.parent.name in CONCEPT_PACKAGES]
    assert len(inits) == len(CONCEPT_PACKAGES), inits
    for init in inits:
        dotted = ".".join(init.parent.relative_to(PACKAGE.parent).parts)
        package = importlib.import_module(dotted)
        doc = package.__doc__ or ""
        assert doc.startswith(f"{init.parent.name}:"), init
        expected: set[str] = set()
        for module_file in init.parent.glob("[!_]*.py"):
            module = importlib.import_module(f"{dotted}.{module_file.stem}")
            expected |= set(module.__all__)
        assert expected, init
        assert set(package.__all__) == expected, (init, expected ^ set(package.__all__))
        for name in package.__all__:
            assert getattr(package, name) is not None


def test_wheel_package_list_matches_the_tree():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed = set(config["packages"])
    on_disk = {"fault_tolerant_design"} | {
        ".".join(p.parent.relative_to(PACKAGE.parent).parts) for p in PACKAGE.rglob("*/__init__.py")
    }
    data = {name for name, path in config["package-dir"].items() if path == "urdf"}
    assert data == {"fault_tolerant_design.catalog_files"}
    assert listed == on_disk | data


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
