"""The wheel carries the catalog: build it, install it (not editable) into a fresh venv, use it.

Nothing is downloaded: the wheel is built without build isolation (setuptools and wheel come from
the dev extras) and installed with ``--no-deps --no-index``; the fresh venv sees the current venv's
dependencies through a ``.pth`` line (its paths, plus the hooks of its dependencies' ``.pth`` files, but
never the editable install's finder). Every command runs in a directory
outside the source tree, with ``PYTHONPATH`` unset, and the test checks that the package imported
is the installed one.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.slow


def _run(cmd: list[str], cwd: Path, env: dict[str, str]) -> str:
    out = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=900)
    assert out.returncode == 0, f"{cmd} failed ({out.returncode}):\n{out.stdout}\n{out.stderr}"
    return out.stdout


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, str]]:
    """A fresh venv with the wheel installed; returns (its bin/, the environment to run in)."""
    base = tmp_path_factory.mktemp("wheel")
    src = base / "src"
    src.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(ROOT / name, src / name)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    shutil.copytree(ROOT / "fault_tolerant_design", src / "fault_tolerant_design", ignore=ignore)
    shutil.copytree(ROOT / "urdf", src / "urdf")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    dist = base / "dist"
    pip_wheel = [sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-index"]
    _run([*pip_wheel, "--no-build-isolation", "-w", str(dist), str(src)], base, env)
    (wheel,) = dist.glob("fault_tolerant_design-*.whl")
    target = base / "venv"
    venv.EnvBuilder(with_pip=True).create(target)
    bin_dir = target / "bin"
    purelib = _run(
        [
            str(bin_dir / "python"),
            "-c",
            "import sysconfig; print(sysconfig.get_paths()['purelib'])",
        ],
        base,
        env,
    ).strip()
    deps = sorted({sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]})
    # the dependencies' own .pth hooks (cmeel's for Pinocchio), never the editable install's
    hooks = [
        line
        for d in deps
        for pth in sorted(Path(d).glob("*.pth"))
        if not pth.name.startswith(("__editable__", "distutils-precedence"))
        for line in pth.read_text().splitlines()
    ]
    Path(purelib, "_ftd_test_deps.pth").write_text("\n".join([*deps, *hooks]) + "\n")
    pip = [str(bin_dir / "python"), "-m", "pip", "install", "-q", "--no-deps", "--no-index"]
    _run([*pip, str(wheel)], base, env)
    work = base / "elsewhere"
    work.mkdir()
    return bin_dir, {**env, "HOME": str(base), "MPLBACKEND": "Agg"} | {"FTD_TEST_CWD": str(work)}


def test_wheel_contains_the_catalog_and_loads_every_name(
    installed: tuple[Path, dict[str, str]],
) -> None:
    bin_dir, env = installed
    work = Path(env["FTD_TEST_CWD"])
    code = (
        "import json, fault_tolerant_design as f\n"
        "from fault_tolerant_design.design.catalog import CATALOG_DIR, catalog_names\n"
        "from fault_tolerant_design.engine.loading import load_robot\n"
        "names = catalog_names()\n"
        "dofs = {n: load_robot(n).dof for n in names}\n"
        "print(json.dumps({'file': f.__file__, 'dir': str(CATALOG_DIR), 'dofs': dofs}))\n"
    )
    out = json.loads(_run([str(bin_dir / "python"), "-c", code], work, env))
    venv_dir = str(bin_dir.parent)
    assert out["file"].startswith(venv_dir) and out["dir"].startswith(venv_dir), out
    assert out["dir"].endswith("catalog_files")
    shipped = sorted(p.stem for p in (ROOT / "urdf").glob("*.urdf"))
    # every catalog design of the source tree is in the wheel and loads (32 with the mixed arm)
    from fault_tolerant_design.design.catalog import catalog_names

    assert sorted(out["dofs"]) == shipped == sorted(catalog_names())
    assert out["dofs"]["planar3r_1"] == 3 and out["dofs"]["7r_eq98"] == 7


def test_installed_cli_analyze_and_view(installed: tuple[Path, dict[str, str]]) -> None:
    bin_dir, env = installed
    work = Path(env["FTD_TEST_CWD"])
    text = _run([str(bin_dir / "ftd"), "analyze", "planar3r_1", "--json"], work, env)
    result = json.loads(text)
    # K at the design pose of Table 2's first arm: sqrt(1/3) (eq 34), to rounding
    assert result["robot"] == "planar3r_1" and result["task"] == "planar"
    assert abs(result["K_design"] - 3**-0.5) < 1e-12
    page = work / "x.html"
    _run([str(bin_dir / "ftd"), "view", "7r_eq98", "--html", "x.html"], work, env)
    html = page.read_text()
    assert "7r_eq98" in html and "MeshCat" in html and page.stat().st_size > 100_000
