"""``ftd view --html`` embeds only mesh files (and Collada textures) from the URDF's folder and its
package folders: a URDF cannot copy other files of the user into a page, unless the user passes
``--allow-external-meshes``."""

from __future__ import annotations

import base64
import os
import re
from pathlib import Path

import pytest
from fuzz_inputs import GOOD

from fault_tolerant_design.cli import main
from fault_tolerant_design.engine.urdf_input import check_mesh_files
from fault_tolerant_design.errors import URDFError

MARKER = b"MARKER_OUTSIDE_4242"


def _stl(name: bytes) -> bytes:
    return (
        b"solid " + name + b"\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0.1 0 0\n"
        b"vertex 0 0.1 0\nendloop\nendfacet\nendsolid " + name + b"\n"
    )


def _arm(tmp_path: Path, mesh: str) -> Path:
    d = tmp_path / "arm"
    d.mkdir(exist_ok=True)
    (d / "inside.stl").write_bytes(_stl(b"INSIDE_MESH"))
    visual = (
        f'<link name="link1"><visual><geometry><mesh filename="{mesh}"/></geometry></visual></link>'
    )
    urdf = d / "arm.urdf"
    urdf.write_text(GOOD.replace('<link name="link1"/>', visual))
    return urdf


@pytest.fixture
def outside(tmp_path: Path) -> Path:
    o = tmp_path / "private"
    o.mkdir()
    (o / "secret.stl").write_bytes(_stl(MARKER))
    return o / "secret.stl"


def _embedded(html: str) -> bytes:
    blobs = re.findall(r"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)", html)
    return b"".join(base64.b64decode(b) for b in blobs)


@pytest.mark.parametrize("how", ["absolute", "relative", "symlink"])
def test_a_mesh_outside_the_urdf_folder_is_refused(tmp_path, outside, capsys, how):
    if how == "symlink":
        (tmp_path / "arm").mkdir()
        os.symlink(outside, tmp_path / "arm" / "link.stl")
    mesh = {"absolute": str(outside), "relative": "../private/secret.stl", "symlink": "link.stl"}
    urdf = _arm(tmp_path, mesh[how])
    page = tmp_path / "page.html"
    assert main(["view", str(urdf), "--html", str(page)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1, err
    assert "is outside the URDF's folder and package folders" in err
    assert "secret.stl" in err or "link.stl" in err
    assert "--allow-external-meshes" in err
    assert not page.exists()


def test_an_inside_mesh_is_embedded_and_the_option_allows_an_outside_one(tmp_path, outside, capsys):
    page = tmp_path / "inside.html"
    assert main(["view", str(_arm(tmp_path, "inside.stl")), "--html", str(page)]) == 0
    assert b"INSIDE_MESH" in _embedded(page.read_text())
    page = tmp_path / "outside.html"
    urdf = _arm(tmp_path, str(outside))
    assert main(["view", str(urdf), "--html", str(page), "--allow-external-meshes"]) == 0
    assert MARKER in _embedded(page.read_text())
    capsys.readouterr()


def test_a_collada_texture_outside_is_refused(tmp_path, outside):
    d = tmp_path / "arm"
    d.mkdir()
    dae = d / "m.dae"
    dae.write_text(
        '<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema"><library_images>'
        f'<image id="i"><init_from>{outside}</init_from></image>'
        '<image id="j"><init_from>tex.png</init_from></image></library_images></COLLADA>'
    )
    with pytest.raises(URDFError, match=r"texture '.*secret\.stl' of mesh") as info:
        check_mesh_files([("link1_0", str(dae))], [str(d)], "arm.urdf")
    assert info.value.value == str(outside)
    dae.write_text(dae.read_text().replace(str(outside), "sub/ok.png"))
    check_mesh_files([("link1_0", str(dae)), ("b", ""), ("c", "BOX")], [str(d)], "arm.urdf")
    dae.write_text('<!DOCTYPE c [<!ENTITY x SYSTEM "file:///etc/passwd">]><c>&x;</c>')
    with pytest.raises(URDFError, match=r"m\.dae' declares a DTD \(<!DOCTYPE>\); a Collada mesh"):
        check_mesh_files([("link1_0", str(dae))], [str(d)], "arm.urdf")
