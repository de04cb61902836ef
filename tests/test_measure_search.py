"""Pluggable local measures through the manifold stack, the workspace estimate and the report
(issue 17): ``measure="k"`` is bit-identical to the K objective, relative manipulability agrees
with dense sampling of the traced manifolds, its closed-form null-space derivative agrees with
finite differences, and the CLI rejects a bad measure name in one line."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

from fault_tolerant_design.analysis.selfmotion.ik import project
from fault_tolerant_design.analysis.selfmotion.maximize import maximize_on_manifold, null_basis
from fault_tolerant_design.analysis.selfmotion.objective import (
    FailureObjective,
    MeasureObjective,
    design_value,
    failure_objective,
    measure_name,
    resolve_objective,
)
from fault_tolerant_design.analysis.selfmotion.search import max_k_on_manifolds, search_manifolds
from fault_tolerant_design.analysis.selfmotion.search_options import SearchOptions
from fault_tolerant_design.analysis.selfmotion.search_seeds import seed_cloud, seed_configurations
from fault_tolerant_design.analysis.selfmotion.task import as_task
from fault_tolerant_design.analysis.selfmotion.trace_options import TraceOptions
from fault_tolerant_design.analysis.selfmotion.tracer import null_vector, trace
from fault_tolerant_design.analysis.workspace import chunks as WCh
from fault_tolerant_design.analysis.workspace import estimate as W
from fault_tolerant_design.core.local_measures import relative_manipulability
from fault_tolerant_design.design.catalog import CATALOG_DIR
from fault_tolerant_design.engine.loading import load_robot
from fault_tolerant_design.errors import InvalidArgumentError

ARM = "positioning_table8"
RM = "relative-manipulability"


@pytest.fixture(scope="module")
def case():
    """The Table 8 arm, 5 task points of random configurations and a small seed cloud."""
    task = as_task(ARM, "position")
    X = task.point(task.random_angles(5, 11))
    return task, X, seed_cloud(task, 3000, seed=5)


def _same(a, b) -> None:
    for name in ("reachable", "K_max", "q_max", "manifolds", "confirmations", "traces", "capped"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


def test_measure_k_is_the_k_objective_bit_for_bit(case):
    """The default, ``measure="k"`` and an explicit :class:`FailureObjective` give identical
    results in the search, the polish and the workspace estimate."""
    task, X, cloud = case
    explicit = FailureObjective(1, np.arange(task.dof), task.kinematics)
    base = max_k_on_manifolds(task, X, cloud=cloud, objective=explicit)
    _same(max_k_on_manifolds(task, X, cloud=cloud), base)
    _same(max_k_on_manifolds(task, X, cloud=cloud, measure="k"), base)
    assert base.measure == "k"
    Sq, V, _ = seed_configurations(task, cloud, X, SearchOptions())
    _same(search_manifolds(task, X, Sq, V, measure="k"), search_manifolds(task, X, Sq, V))
    q0 = base.q_max[base.reachable]
    a = maximize_on_manifold(task, q0, objective=explicit, max_iterations=20)
    b = maximize_on_manifold(task, q0, measure="k", max_iterations=20)
    np.testing.assert_array_equal(a.K, b.K)
    np.testing.assert_array_equal(a.configurations, b.configurations)
    kw = {"n_points": 40, "n_cloud": 2000, "seed": 3}
    r0 = W.estimate_workspace(ARM, **kw)
    r1 = W.estimate_workspace(ARM, measure="k", k_max=0.5, **kw)
    np.testing.assert_array_equal(r0.max_K, r1.max_K)
    assert {**r0.to_dict(), "timings": 0} == {**r1.to_dict(), "timings": 0}
    assert r0.measure == "k" and r0.k_max == 0.5
    assert (
        "measure" not in W.workspace_job(WCh.workspace_setup(ARM, **kw)).params
    )  # old checkpoints


def test_relative_manipulability_matches_dense_sampling_of_the_manifolds(case):
    """max over manifolds of relative manipulability (traced samples + closed-form polish) equals
    the largest value over every manifold traced densely (step 0.004 rad, K objective) from all
    seeds, to the sampling resolution."""
    task, X, cloud = case
    res = max_k_on_manifolds(task, X, cloud=cloud, measure=RM)
    assert res.measure == RM and res.reachable.all()
    # the reported value is the measure at the reported configuration, on the task point
    np.testing.assert_allclose(
        relative_manipulability(task.jacobian(res.q_max)), res.K_max, atol=1e-12
    )
    np.testing.assert_allclose(task.point(res.q_max), X, atol=1e-7)
    Sq, V, _ = seed_configurations(task, cloud, X, SearchOptions())
    fine = TraceOptions(step=0.004, max_steps=20000)
    s = np.linspace(-0.008, 0.008, 2001)  # local grid about the best dense sample [rad]
    for p in range(len(X)):
        b = trace(task, Sq[p][V[p]], X[p], options=fine, record=True)  # K objective: independent
        Q = np.concatenate([qs for qs, _ in b.samples])
        r = relative_manipulability(task.jacobian(Q))
        qb = Q[int(np.argmax(r))]
        # resolve the kinked maximum: the manifold near qb, sampled every 8e-6 rad (null vector
        # steps driven back onto the point by the IK projection)
        t = null_vector(task.jacobian(qb[None]))[0]
        pr = project(task, qb + s[:, None] * t, np.repeat(X[p][None], len(s), 0), tolerance=1e-12)
        assert pr.converged.all()
        best = max(r.max(), relative_manipulability(pr.jacobian).max())
        # the search is never below the brute force and above it by at most the local grid's
        # resolution (slope ~0.6 per rad x half the 8e-6 rad spacing, rounded up)
        assert best - 1e-9 <= res.K_max[p] <= best + 3e-6
    # relative manipulability with one failure and a 1-D null space is at most 1/sqrt(n)
    assert np.all(res.K_max <= 0.5 + 1e-12)


def test_callable_measure_without_gradient_still_searches(case):
    """A user callable (finite differences, one value per configuration) finds the same maxima
    as the named measure with its closed-form gradient."""
    task, X, cloud = case

    def own(J):
        return relative_manipulability(J)

    a = max_k_on_manifolds(task, X, cloud=cloud, measure=RM)
    b = max_k_on_manifolds(task, X, cloud=cloud, measure=own)
    assert b.measure.startswith("callable:") and "own" in b.measure
    np.testing.assert_allclose(b.K_max, a.K_max, atol=1e-5)


def test_relative_manipulability_null_derivative_matches_finite_differences():
    task = as_task(ARM, "position")
    obj = failure_objective(task, measure=RM)
    assert isinstance(obj, MeasureObjective)
    Q = task.random_angles(40, 2)
    J = task.jacobian(Q)
    N = null_basis(J)
    D = obj.null_derivative(Q, J, N)
    h = 1e-6
    Qp, Qm = Q + h * N[:, 0], Q - h * N[:, 0]
    FD = (obj.sigma(Qp, task.jacobian(Qp)) - obj.sigma(Qm, task.jacobian(Qm))) / (2 * h)
    v = obj.sigma(Q, J)
    clear = v > 1e-3  # away from r_f = 0 (no derivative there)
    assert clear.mean() > 0.9
    assert np.abs(FD - D[..., 0])[clear].max() <= 1e-7 * max(1.0, np.abs(FD).max())
    # a 2-D null space: the planar 4R arm (2 rows, 4 joints)
    t4 = as_task("planar4r_14", "planar")
    o4 = failure_objective(t4, measure=RM)
    Q4 = t4.random_angles(30, 3)
    J4 = t4.jacobian(Q4)
    N4 = null_basis(J4)
    D4 = o4.null_derivative(Q4, J4, N4)
    assert D4.shape == (30, 4, 2)
    for j in range(2):
        Qp, Qm = Q4 + h * N4[:, j], Q4 - h * N4[:, j]
        FD4 = (o4.sigma(Qp, t4.jacobian(Qp)) - o4.sigma(Qm, t4.jacobian(Qm))) / (2 * h)
        ok = o4.sigma(Q4, J4) > 1e-3
        assert np.abs(FD4 - D4[..., j])[ok].max() <= 1e-7
    # no closed form: k = 2, or a callable
    assert failure_objective(t4, 2, measure=RM).null_derivative(Q4, J4, N4) is None


def test_measure_arguments_are_checked():
    task = as_task(ARM, "position")
    with pytest.raises(InvalidArgumentError, match="k, relative-manipulability"):
        failure_objective(task, measure="manipulability")  # type: ignore[arg-type]
    with pytest.raises(InvalidArgumentError, match="not both"):
        resolve_objective(task, failure_objective(task), RM)
    with pytest.raises(InvalidArgumentError, match="callable"):
        failure_objective(task, only=[[1]], measure=lambda J: J[:, 0, 0])
    with pytest.raises(InvalidArgumentError, match="k, relative-manipulability"):
        max_k_on_manifolds(task, np.zeros((1, 3)), measure="bogus")  # type: ignore[arg-type]
    assert measure_name("k") == "k" and measure_name(RM) == RM
    assert design_value(task, RM) == pytest.approx(0.5, abs=1e-12)  # optimal: 1/sqrt(4)


def test_workspace_with_relative_manipulability(tmp_path):
    """The threshold is gamma times the measure at the design point; counts follow the rule; V_r
    and the points do not depend on the measure (same seed)."""
    kw = {"n_points": 60, "n_cloud": 2000, "seed": 4}
    k = W.estimate_workspace(ARM, **kw)
    r = W.estimate_workspace(ARM, measure=RM, **kw)
    task = as_task(ARM, "position")
    dq = task.kinematics.robot.design_q[None]
    assert r.k_max == pytest.approx(float(relative_manipulability(task.jacobian(dq))[0]), abs=1e-15)
    assert r.measure == RM and r.to_dict()["measure"] == RM
    assert (r.V_r, r.n_reachable) == (k.V_r, k.n_reachable)
    np.testing.assert_array_equal(r.reachable, k.reachable)
    ok = r.reachable & (np.nan_to_num(r.max_K, nan=-1) >= 0.9 * r.k_max * (1 - 1e-12))
    assert r.n_fault_tolerant == int(ok.sum())
    assert np.all(r.max_K[r.reachable] <= 0.5 + 1e-12)
    assert W.workspace_job(WCh.workspace_setup(ARM, measure=RM, **kw)).params["measure"] == RM
    # no design configuration: the reference value must be given
    urdf = tmp_path / "arm.urdf"
    shutil.copyfile(CATALOG_DIR / f"{ARM}.urdf", urdf)  # without its JSON sidecar
    robot = load_robot(str(urdf))
    assert robot.design_q is None
    with pytest.raises(InvalidArgumentError, match="k_max"):
        WCh.workspace_setup(robot, measure=RM, n_points=5, n_cloud=100)
    s = WCh.workspace_setup(robot, measure=RM, k_max=0.4, n_points=5, n_cloud=100)
    assert s.threshold == pytest.approx(0.36)


def test_cli_workspace_measure(capsys):
    from fault_tolerant_design.cli import main

    args = ["workspace", ARM, "--points", "30", "--cloud", "1500", "--seed", "2", "--json"]
    assert main([*args, "--measure", RM]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["measure"] == RM and d["k_max"] == pytest.approx(0.5, abs=1e-12)
    assert main(args) == 0
    base = json.loads(capsys.readouterr().out)
    assert base["measure"] == "k" and base["k_max"] == 0.5 and base["V_r"] == d["V_r"]
    assert main(["workspace", ARM, "--measure", "manipulability"]) == 2
    err = capsys.readouterr().err
    assert "k, relative-manipulability" in err and len(err.strip().splitlines()) == 1
    assert main(["measure", "eq32", "--measure", "nope"]) == 2
    err = capsys.readouterr().err
    assert "k, relative-manipulability" in err and len(err.strip().splitlines()) == 1


def test_report_section_measures(tmp_path, monkeypatch):
    """The k row is the Table 8 section's computation (same seed and settings); the relative
    manipulability row comes from the measure."""
    from fault_tolerant_design.report import sections_measures as SM
    from fault_tolerant_design.report import sections_workspace as SS
    from fault_tolerant_design.report.base import ReportContext
    from fault_tolerant_design.report.sections import SECTIONS

    assert SECTIONS["measures"] is SM.section_measures
    for quick in (True, False):
        ctx = ReportContext(out_dir=tmp_path, quick=quick, seed=1)
        st = SS._ws_settings(ctx, main=True)
        assert {k: SM.SETTINGS[quick][k] for k in st} == st  # the Table 8 section's sizes
    small = {"n_points": 50, "n_cloud": 2000}
    monkeypatch.setitem(SM.SETTINGS, True, {**small, "efforts": (1,)})
    ctx = ReportContext(out_dir=tmp_path, quick=True, seed=7)
    sec = SM.section_measures(ctx)
    fresh = ReportContext(out_dir=tmp_path, quick=True, seed=7)  # nothing shared: computed anew
    t8 = SS._workspace(fresh, ARM, ctx.derive_seed("table8"), small)
    k = sec.data["k"]["runs"][0]
    assert (k["W_pct"], k["W_stderr_pct"], k["V_r"], k["V_r_stderr"]) == (
        100 * t8.W_K,
        100 * t8.W_K_stderr,
        t8.V_r,
        t8.V_r_stderr,
    )
    assert sec.data["k"]["design_value"] == pytest.approx(0.5, abs=1e-12)
    rm = sec.data[RM]
    task = as_task(ARM, "position")
    J = task.jacobian(task.kinematics.robot.design_q[None])
    assert rm["design_value"] == float(relative_manipulability(J)[0])
    run = rm["runs"][0]
    assert run["measure"] == RM and run["k_max"] == pytest.approx(rm["design_value"], abs=1e-15)
    assert run["V_r"] == k["V_r"]
    ref = W.estimate_workspace(ARM, seed=ctx.derive_seed("table8"), measure=RM, **small)
    assert run["W_pct"] == ref.W_K_pct and run["n_fault_tolerant"] == ref.n_fault_tolerant
    assert "| relative-manipulability | 0.500000 |" in sec.text
