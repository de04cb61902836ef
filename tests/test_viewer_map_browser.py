"""``ftd view panda --map FILE --html out.html`` in headless Chromium: the voxels render.

A small full-task Panda map (0.4 m voxels, 2 orientations, small clouds: the file, not the
numbers) is drawn around the arm; the page must hold the map's point cloud with one point per
reachable voxel, and hiding the map must change the picture by a clear margin (rendering is
deterministic under SwiftShader, so 0 pixels change for an unchanged scene; 1000 is 0.2 % of
800 x 600). Offline: nothing but ``file://`` and ``data:`` is requested.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fault_tolerant_design.analysis.maps import FaultToleranceMap, fault_tolerance_map
from fault_tolerant_design.cli import main
from fault_tolerant_design.viewer.map_layer import NOT_FT, map_colors
from tests.viewer_helpers import browser_context, open_page, pixels_changed, screenshot

pytestmark = pytest.mark.browser

_POINTS_JS = """() => {
    const out = [];
    viewer.scene.traverse(o => {
        if (!o.isPoints) return;
        const names = [];
        for (let p = o; p && p !== viewer.scene; p = p.parent) names.unshift(p.name);
        out.push({path: names.join("/"), count: o.geometry.attributes.position.count});
    });
    return out;
}"""
_HIDE_MAP_JS = """() => new Promise(r => {
    viewer.scene.traverse(o => { if (o.isPoints) o.visible = false; });
    viewer.set_dirty();
    requestAnimationFrame(() => requestAnimationFrame(r));
})"""
_FRAMES_JS = "() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))"


@pytest.fixture(scope="module")
def panda_map(tmp_path_factory) -> tuple[FaultToleranceMap, Path]:
    m = fault_tolerance_map(
        "panda", task="full", resolution=0.4, n_orientations=2, n_cloud=5000,
        fiber_cloud=5000, fiber_starts=4, k_threshold=0.01, seed=1,
    )  # fmt: skip
    path = tmp_path_factory.mktemp("map") / "panda.h5"
    m.to_hdf5(str(path))
    return m, path


def test_map_colors_by_fault_tolerance_and_worst_joint(panda_map) -> None:
    m, _ = panda_map
    c, rgb = map_colors(m, "k")
    assert c.shape == (int(m.reachable.sum()), 3) and rgb.shape == c.shape
    assert np.all((rgb >= 0) & (rgb <= 1))
    not_ft = ~m.fault_tolerant[m.reachable]
    red = np.array([(NOT_FT >> 16) & 255, (NOT_FT >> 8) & 255, NOT_FT & 255]) / 255
    np.testing.assert_allclose(rgb[not_ft], np.broadcast_to(red, rgb[not_ft].shape))
    _, by_joint = map_colors(m, "worst")
    assert len({tuple(x) for x in by_joint}) >= 2  # several worst joints in the Panda's map


@pytest.mark.parametrize("color", ["k", "worst"])
def test_cli_html_renders_the_voxels(panda_map, tmp_path, color) -> None:
    m, path = panda_map
    out = tmp_path / "out.html"
    assert (
        main(["view", "panda", "--map", str(path), "--map-color", color, "--html", str(out)]) == 0
    )
    with browser_context() as ctx:
        page, blocked = open_page(ctx, out.as_uri(), ("file://",))
        page.wait_for_function(
            "() => { let n = 0; viewer.scene.traverse(o => { if (o.isPoints) n++; }); return n > 0; }"
        )
        page.evaluate(_FRAMES_JS)
        points = page.evaluate(_POINTS_JS)
        img = screenshot(page)
        page.evaluate(_HIDE_MAP_JS)
        hidden = screenshot(page)
        page.close()
    assert blocked == []
    assert len(points) == 1 and "/map/" in points[0]["path"]
    assert points[0]["count"] == int(m.reachable.sum())
    assert pixels_changed(img, hidden) > 1000


def test_map_of_another_arm_is_refused(panda_map, tmp_path, capsys) -> None:
    _, path = panda_map
    assert main(["view", "ur5", "--map", str(path), "--html", str(tmp_path / "x.html")]) == 2
    err = capsys.readouterr().err
    assert "the map is of 'panda', not of 'ur5'" in err and err.strip().count("\n") == 0
