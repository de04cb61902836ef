"""Global analysis of planar arms: max K versus distance (Sections 4.4-4.5) and Table 4 (5.4).

Arms come from the closed-form planar adapter (tests only) with the link lengths of Tables 2-3;
their design configurations are computed from the Jacobians (32) and (41) and their signed
column permutations.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from fault_tolerant_design.analysis.planar.curve import max_k_curve, reach_limits
from fault_tolerant_design.analysis.planar.global_analysis import analyze_planar
from fault_tolerant_design.analysis.selfmotion.task import EngineTask
from fault_tolerant_design.cli import main
from fault_tolerant_design.core.jacobians import named_jacobian
from fault_tolerant_design.core.measures import fault_tolerance_index
from fault_tolerant_design.core.signed_permutations import (
    apply_signed_permutation,
    signed_permutations,
)
from fault_tolerant_design.design.catalog import catalog_path
from fault_tolerant_design.engine.kinematics import Kinematics
from fault_tolerant_design.engine.loading import load_robot
from fault_tolerant_design.errors import InvalidArgumentError
from tests._planar_closed_form import PlanarArm, design_configuration

PLANAR_ARMS = [f"planar3r_{i}" for i in range(1, 5)] + [f"planar4r_{i}" for i in range(1, 15)]


def engine(name: str) -> tuple[EngineTask, np.ndarray]:
    """The production path: catalog URDF -> Pinocchio model -> batched engine kinematics."""
    robot = load_robot(name)
    return EngineTask(Kinematics(robot, task="planar")), np.asarray(robot.design_q)


LS, LL = np.sqrt(2 / 3), np.sqrt(2)
LA, LB, LC, LD = np.sqrt(1 - 1 / np.sqrt(2)), 1 / np.sqrt(2), 1.0, np.sqrt(1 + 1 / np.sqrt(2))
TABLE3 = {
    1: "aaab", 2: "acab", 3: "daab", 4: "aadb", 5: "adab", 6: "cacb", 7: "acdb",
    8: "dcab", 9: "addb", 10: "ddab", 11: "dadb", 12: "cdcb", 13: "dcdb", 14: "dddb",
}  # fmt: skip
LEN = {"a": LA, "b": LB, "c": LC, "d": LD}
# Table 4 "Reach [m]" column, printed to 2 decimals
TABLE4_REACH = {
    1: 2.33, 2: 2.79, 3: 3.10, 4: 3.10, 5: 3.10, 6: 3.25, 7: 3.56,
    8: 3.56, 9: 3.86, 10: 3.86, 11: 3.86, 12: 4.01, 13: 4.32, 14: 4.63,
}  # fmt: skip


def _design(jac: str, lengths) -> tuple[PlanarArm, np.ndarray]:
    J = named_jacobian(jac)
    for p in signed_permutations(J.shape[1]):
        q, a = design_configuration(apply_signed_permutation(J, p))
        if np.allclose(a, lengths, atol=1e-9):
            return PlanarArm(a), q
    raise AssertionError(f"no signed permutation of {jac} has link lengths {lengths}")


def robot4(i: int) -> tuple[PlanarArm, np.ndarray]:
    return _design("eq41", [LEN[c] for c in TABLE3[i]])


def test_reach_matches_table_4():
    for i, printed in TABLE4_REACH.items():
        arm, _ = robot4(i)
        r0, r1 = reach_limits(arm)
        assert r0 == 0.0
        assert r1 == pytest.approx(sum(LEN[c] for c in TABLE3[i]), abs=1e-12)
        # printed to 2 decimals; robots 7 and 8 (L_a + L_c + L_d + L_b = 3.5549) print 3.56,
        # not 3.55 (docs/errata.md), hence 0.006 rather than 0.005
        assert r1 == pytest.approx(printed, abs=0.006), i


def test_engine_matches_closed_form_adapter():
    rng = np.random.default_rng(11)
    for name in PLANAR_ARMS:
        task, q_d = engine(name)
        a = json.loads(catalog_path(name).with_suffix(".json").read_text())["dh"]["a"]
        if name.startswith("planar4r_"):  # the catalog follows Table 3's numbering
            want_a = [LEN[c] for c in TABLE3[int(name.split("_")[1])]]
            np.testing.assert_allclose(a, want_a, atol=1e-12)
        arm = PlanarArm(a)
        Q = rng.uniform(-np.pi, np.pi, (50, task.dof))
        np.testing.assert_allclose(task.point(Q), arm.position(Q), atol=1e-12)
        np.testing.assert_allclose(task.jacobian(Q), arm.jacobian(Q), atol=1e-12)
        # the design configuration is optimally fault tolerant (eq 34; Section 5.2)
        k = task.dof - 2
        want = 1 / np.sqrt(3) if k == 1 else np.sqrt(2 - np.sqrt(2)) / 2
        assert fault_tolerance_index(task.jacobian(q_d[None]), k)[0] == pytest.approx(want)
        assert reach_limits(task)[1] == pytest.approx(sum(a), abs=1e-12)


def test_section_4_5_flat_sigma_for_joint_3_locked():
    # planar3r_3 (L_s, L_l, L_s), only joint 3 locked: max 3sigma_2 = a1/sqrt(2) = 0.5774 on
    # |a2 - a3| = 0.5977 <= d <= a2 + a3 = 2.2307 and strictly less outside (eqs 37-40).
    # Production path: catalog arm through the engine, every manifold traced at each distance.
    task, _ = engine("planar3r_3")
    inside = np.linspace(0.5977 + 1e-4, 2.2307 - 1e-4, 12)
    outside = np.array([0.2, 0.45, 0.585, 2.245, 2.6])
    c = max_k_curve(task, np.concatenate([inside, outside]), failures=1, only=[[3]], seed=1)
    k_in, k_out = c.K_max[: inside.size], c.K_max[inside.size :]
    np.testing.assert_allclose(k_in, 0.5774, atol=1e-4)  # printed to 4 decimals
    np.testing.assert_allclose(k_in, 1 / np.sqrt(3), atol=1e-9)  # and exactly a1/sqrt(2)
    assert np.all(k_out < 1 / np.sqrt(3) - 1e-6)
    # for d < a1/sqrt(2) the maximum is d itself (z* = a1^2 - d^2 in Section 4.5)
    assert k_out[0] == pytest.approx(0.2, abs=1e-9)
    assert k_out[1] == pytest.approx(0.45, abs=1e-9)


def test_fig_8_peak_at_design_point():
    # (L_s, L_s, L_s): K peaks at its optimum 1/sqrt(3) at the design distance and decreases
    # monotonically away from it (Section 4.4, Fig 8).
    arm, q = _design("eq32", [LS, LS, LS])
    d0 = float(np.linalg.norm(arm.position(q[None])))
    d = np.concatenate([np.linspace(0.15, d0, 8)[:-1], [d0], np.linspace(d0, 2.3, 8)[1:]])
    c = max_k_curve(arm, d, failures=1, extra_starts=q[None], seed=2)
    assert c.K_max[7] == pytest.approx(1 / np.sqrt(3), abs=1e-9)
    assert np.all(np.diff(c.K_max[:8]) > 0) and np.all(np.diff(c.K_max[7:]) < 0)
    # sigma after each failure at the maximiser: K is their minimum
    np.testing.assert_allclose(c.sigma_after_failure.min(axis=1), c.K_max, atol=1e-12)


@pytest.mark.parametrize(
    ("robot", "pct", "motion"),
    [(1, 0.00, None), (6, 47.76, None), (14, 80.23, 70.7)],  # Table 4
)
def test_table_4_fault_tolerant_workspace(robot, pct, motion):
    arm, q = robot4(robot)
    a = analyze_planar(arm, q, distances=60, seed=7)
    assert a.K_design == pytest.approx(np.sqrt(2 - np.sqrt(2)) / 2, abs=1e-12)  # see errata
    assert a.ft_workspace_pct == pytest.approx(pct, abs=1.0)  # the issue's +-1 point
    if motion is not None:
        assert a.joint_motion_deg_per_m == pytest.approx(motion, rel=0.05)  # the 5 %
    assert a.algorithmic_singularities == ()
    if robot == 6:
        # Weighting by distance instead of area misses the printed value by > 5 points.
        assert abs(a.ft_workspace_pct_by_distance - pct) > 5
        # the max-K plateau equals K_design over a whole distance interval
        (lo, hi) = a.ft_intervals[0]
        assert hi - lo > 1.5
        mid = (a.curve.distance > lo + 0.05) & (a.curve.distance < hi - 0.05)
        np.testing.assert_allclose(a.curve.K_max[mid], a.K_design, atol=1e-9)
    d = a.to_dict()
    for key in (
        "distance", "K_max", "sigma_after_failure", "K_design", "ft_workspace_pct",
        "ft_smaller_piece_pct", "joint_motion_deg_per_m", "algorithmic_singularities",
    ):  # fmt: skip
        assert key in d
    assert len(d["sigma_after_failure"]) == 6 and len(d["sigma_after_failure"][0]) == len(
        d["distance"]
    )
    json.dumps(d)


def test_plot_writes_png(tmp_path):
    from fault_tolerant_design.report.plot_planar import (
        plot_planar_analysis,
        plot_planar_comparison,
    )

    arm, q = robot4(2)
    a = analyze_planar(arm, q, distances=8, starts=4, cloud_size=2000, seed=3, bisection_rounds=0)
    out = plot_planar_analysis(a, tmp_path / "k.png", title="planar4r_2", show_local=True)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    out2 = plot_planar_comparison([a], ["planar4r_2"], tmp_path / "c.png")
    assert out2.stat().st_size > 1000
    assert [p.name for p in tmp_path.iterdir()] == sorted(["k.png", "c.png"]) or len(
        list(tmp_path.iterdir())
    ) == 2  # no temporary files left behind


def test_bad_arguments():
    arm, q = robot4(1)
    with pytest.raises(InvalidArgumentError):
        max_k_curve(arm, [-1.0, 0.5], failures=2)
    with pytest.raises(InvalidArgumentError):
        analyze_planar(arm, q[:3])
    with pytest.raises(InvalidArgumentError):
        max_k_curve(PlanarArm([1.0] * 5), [0.5])


def test_cli_bad_input_is_one_line_exit_2(capsys):
    assert main(["planar-analysis", "no_such_arm_xyz"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "planar-analysis" in err
    with pytest.raises(SystemExit) as exc:
        main(["planar-analysis", "planar3r_3", "--distances", "1:2"])
    assert exc.value.code == 2


def test_cli_json_and_plot_on_catalog_arm(tmp_path, capsys):
    png = tmp_path / "r1.png"
    code = main(
        ["planar-analysis", "planar4r_1", "--distances", "0.6:0.8:3", "--json", "--plot", str(png)]
    )
    assert code == 0
    out = json.loads(capsys.readouterr().out)
    assert out["distance"] == pytest.approx([0.6, 0.7, 0.7071067811865476, 0.8])  # + design
    assert out["K_design"] == pytest.approx(np.sqrt(2 - np.sqrt(2)) / 2)
    assert len(out["sigma_after_failure"]) == 6
    # robot 1 peaks at its design point: K_max there is K_design, lower elsewhere
    assert out["K_max"][2] == pytest.approx(out["K_design"], abs=1e-9)
    assert max(out["K_max"][:2] + out["K_max"][3:]) < out["K_design"]
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_planar_analysis_rejects_full_task():
    full = EngineTask(Kinematics(load_robot("planar4r_1"), task="full"))
    with pytest.raises(InvalidArgumentError):
        max_k_curve(full, [0.5])
    with pytest.raises(InvalidArgumentError):
        reach_limits(full)
