"""Issue 12: hostile Python API calls raise only FaultTolerantDesignError subclasses.

A table of the issue's cases (each with the error class and a word of its message), a sweep of
every exported function of ``fault_tolerant_design.__all__`` with bad arguments, keyword sweeps of
the main entry points, and hypothesis properties (scale invariance of K, Jacobian files).
"""

from __future__ import annotations

import inspect
import math
import signal
import typing
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest
from fuzz_inputs import GOOD, write_inputs
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import fault_tolerant_design as ftd
from fault_tolerant_design.core import (
    jacobians,
    measure_report,
    measures,
    nullspace,
    signed_permutations,
)
from fault_tolerant_design.core.jacobians import named_jacobian
from fault_tolerant_design.design import (
    catalog,
    dh,
    planar,
    planar_designs,
    reference_designs,
)
from fault_tolerant_design.design.catalog import CATALOG_DIR
from fault_tolerant_design.design.dh import DHTable
from fault_tolerant_design.engine import urdf_dh
from fault_tolerant_design.errors import (
    DHError,
    FaultTolerantDesignError,
    InputFileError,
    InvalidArgumentError,
    InvalidJacobianError,
    UnknownNameError,
    URDFError,
)
from fault_tolerant_design.io import atomic_write_text, remove_stale_temporaries

NAN, INF = math.nan, math.inf

#: The library's public functions by name, wherever they live (the top-level namespace exports
#: only the main entry points).
SWEPT_MODULES = (
    ftd,
    jacobians,
    signed_permutations,
    measures,
    measure_report,
    nullspace,
    dh,
    planar,
    planar_designs,
    catalog,
    reference_designs,
    urdf_dh,
)
api = SimpleNamespace(
    **{name: getattr(mod, name) for mod in reversed(SWEPT_MODULES) for name in mod.__all__},
    make_rng=__import__("fault_tolerant_design.seeds", fromlist=["make_rng"]).make_rng,
)


class _Hang(BaseException):
    pass


@contextmanager
def time_limit(seconds: int) -> Iterator[None]:
    """Fail a call that runs past ``seconds`` (a hang) instead of blocking the suite."""

    def alarm(*_: Any) -> None:
        raise _Hang

    old = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def _dh() -> DHTable:
    return DHTable(alpha=[0.0, 1.0, 0.5], a=[1.0, 0.5, 0.2], d=[0.0, 0.1, 0.0])


# ---------------------------------------------------------------------------------------------
# The issue's API cases.
_CASES: list[tuple[str, Callable[[], Any], type[Exception], str]] = [
    (
        "analyze(seed=1.5)",
        lambda: ftd.analyze("planar3r_1", samples=10, seed=1.5),
        InvalidArgumentError,
        "seed",
    ),
    ("failure_sets(3.5, 1)", lambda: api.failure_sets(3.5, 1), InvalidArgumentError, "3.5"),
    ("failure_sets(30, 15)", lambda: api.failure_sets(30, 15), InvalidArgumentError, "1.551e+08"),
    (
        "signed_permutation_matrix({})",
        lambda: api.signed_permutation_matrix({}),
        InvalidArgumentError,
        "non-empty",
    ),
    (
        "signed_permutation_matrix([])",
        lambda: api.signed_permutation_matrix([]),
        InvalidArgumentError,
        "non-empty",
    ),
    (
        "signed_permutation_matrix([1.5])",
        lambda: api.signed_permutation_matrix([1.5]),
        InvalidArgumentError,
        "integers",
    ),
    (
        "signed_permutations(12)",
        lambda: api.signed_permutations(12),
        InvalidArgumentError,
        "1,961,990,553,600",
    ),
    (
        "signed_permutations(10**30)",
        lambda: api.signed_permutations(10**30),
        InvalidArgumentError,
        "at most n = 8",
    ),
    (
        "dh_jacobian(q=nan)",
        lambda: api.dh_jacobian(_dh(), [NAN, 0, 0]),
        InvalidArgumentError,
        "non-finite",
    ),
    (
        "dh_jacobian(q=inf)",
        lambda: api.dh_jacobian(_dh(), [INF, 0, 0]),
        InvalidArgumentError,
        "non-finite",
    ),
    (
        "dh_jacobian(q=1e308)",
        lambda: api.dh_jacobian(_dh(), [1e308, 0, 0]),
        InvalidArgumentError,
        "1e+06",
    ),
    (
        "dh_jacobian(q=complex)",
        lambda: api.dh_jacobian(_dh(), [1j, 0, 0]),
        InvalidArgumentError,
        "complex",
    ),
    ("dh_jacobian(None)", lambda: api.dh_jacobian(None), DHError, "DHTable"),
    (
        "dh_tool_pose(q=nan)",
        lambda: api.dh_tool_pose(_dh(), [0, NAN, 0]),
        InvalidArgumentError,
        "non-finite",
    ),
    (
        "damped_least_squares(rate=nan)",
        lambda: api.damped_least_squares(named_jacobian("eq32"), [NAN, 0], 0.1),
        InvalidArgumentError,
        "non-finite",
    ),
    (
        "damped_least_squares(damping=inf)",
        lambda: api.damped_least_squares(named_jacobian("eq32"), [1, 0], INF),
        InvalidArgumentError,
        "damping",
    ),
    (
        "damped_least_squares(J=inf)",
        lambda: api.damped_least_squares([[INF, 0, 0], [0, 1, 0]], [1, 0], 0.1),
        InvalidJacobianError,
        "non-finite",
    ),
    (
        "project_gradient(grad=nan)",
        lambda: api.project_gradient(named_jacobian("eq32"), [NAN, 0, 0]),
        InvalidArgumentError,
        "non-finite",
    ),
    (
        "project_gradient(grad=inf)",
        lambda: api.project_gradient(named_jacobian("eq32"), [INF, 0, 0]),
        InvalidArgumentError,
        "non-finite",
    ),
    (
        "nullspace_projector(rank_tolerance=nan)",
        lambda: api.nullspace_projector(named_jacobian("eq32"), rank_tolerance=NAN),
        InvalidArgumentError,
        "rank_tolerance",
    ),
    (
        "pseudoinverse(rcond=-1)",
        lambda: api.pseudoinverse(named_jacobian("eq32"), rcond=-1),
        InvalidArgumentError,
        "rcond",
    ),
    (
        "write_catalog(None)",
        lambda: api.write_catalog(None, names=["planar3r_1"]),
        InputFileError,
        "destination",
    ),
    (
        "write_catalog('')",
        lambda: api.write_catalog("", names=["planar3r_1"]),
        InputFileError,
        "destination",
    ),
    (
        "write_catalog(package)",
        lambda: api.write_catalog(CATALOG_DIR, names=["planar3r_1"]),
        InputFileError,
        "package's own catalog",
    ),
    (
        "as_jacobian(complex)",
        lambda: api.as_jacobian(np.ones((2, 3)) * 1j),
        InvalidJacobianError,
        "complex",
    ),
    (
        "as_jacobian(datetime)",
        lambda: api.as_jacobian(np.zeros((2, 3), dtype="datetime64[s]")),
        InvalidJacobianError,
        "datetime64",
    ),
    (
        "as_jacobian(10**400)",
        lambda: api.as_jacobian([[10**400, 0, 0], [0, 1, 0]]),
        InvalidJacobianError,
        "real numbers",
    ),
    ("measure(2 x 2e6)", lambda: api.measure(np.ones((2, 2_000_000))), InvalidArgumentError, "GiB"),
    ("named_jacobian([])", lambda: api.named_jacobian([]), UnknownNameError, "known names"),
    (
        "parse_signed_permutation('1,2', 2.5)",
        lambda: api.parse_signed_permutation("1,2", 2.5),
        InvalidArgumentError,
        "integer",
    ),
    (
        "load_robot(no movable joint)",
        lambda: ftd.load_robot('<robot name="x"><link name="a"/></robot>'),
        URDFError,
        "no revolute",
    ),
    (
        "dh_from_urdf(fixed only)",
        lambda: api.dh_from_urdf(
            '<robot name="x"><link name="a"/><link name="b"/><joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint></robot>',
            [],
        ),
        URDFError,
        "no revolute",
    ),
    (
        "dh_from_urdf(q=1e308)",
        lambda: api.dh_from_urdf(GOOD, [1e308, 0, 0]),
        InvalidArgumentError,
        "1e+06",
    ),
    ("dh_from_urdf('')", lambda: api.dh_from_urdf("", [0]), InputFileError, "empty URDF path"),
    (
        "reproduce(out_dir=-1)",
        lambda: ftd.reproduce(-1, only=["jacobians"]),
        InputFileError,
        "path",
    ),
    ("reproduce(only=[])", lambda: ftd.reproduce("x", only=[]), InvalidArgumentError, "non-empty"),
    (
        "RobotModel.random_angles(1e12)",
        lambda: ftd.load_robot("planar3r_1").random_angles(10**12),
        InvalidArgumentError,
        "at most",
    ),
    (
        "RobotModel.random_angles(1.5)",
        lambda: ftd.load_robot("planar3r_1").random_angles(1.5),
        InvalidArgumentError,
        "integer",
    ),
    (
        "planar_jacobian(complex)",
        lambda: api.planar_jacobian([1, 1], [1j, 0]),
        InvalidArgumentError,
        "complex",
    ),
    (
        "write_arms_html(path=-1)",
        lambda: ftd.write_arms_html("planar3r_1", -1),
        InputFileError,
        "path",
    ),
]


@pytest.mark.parametrize("label, call, error, word", _CASES, ids=[c[0] for c in _CASES])
def test_issue_api_cases(label, call, error, word):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no ComplexWarning / RuntimeWarning on the way
        with time_limit(60), pytest.raises(error) as info:
            call()
    assert word.lower() in str(info.value).lower(), str(info.value)
    assert "\n" not in str(info.value)


@pytest.mark.slow  # builds the whole catalog (about a minute)
def test_write_catalog_into_a_user_directory_still_works(tmp_path):
    before = sorted(p.stat().st_mtime_ns for p in CATALOG_DIR.iterdir())
    written = api.write_catalog(tmp_path, names=["planar3r_1"])
    assert [p.name for p in written] == ["planar3r_1.urdf", "planar3r_1.json"]
    assert sorted(p.stat().st_mtime_ns for p in CATALOG_DIR.iterdir()) == before


def test_mimic_joint_off_the_tool_chain_is_allowed():
    from fuzz_inputs import planar3r_urdf

    text = planar3r_urdf().replace(
        "</robot>",
        '<link name="finger"/><joint name="finger_joint" type="revolute"><parent link="link3"/>'
        '<child link="finger"/><axis xyz="0 0 1"/><mimic joint="joint3"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>',
    )
    robot = ftd.load_robot(text, "tool")
    assert robot.joint_names == ("joint1", "joint2", "joint3")  # the mimic finger is locked
    with pytest.raises(URDFError, match=r"finger_joint.*mimic"):
        ftd.load_robot(text, "finger")


def test_signed_permutations_up_to_the_limit_stream():
    it = api.signed_permutations(8)
    assert next(it) == (1, 2, 3, 4, 5, 6, 7, 8)
    assert sum(1 for _ in api.signed_permutations(4)) == math.factorial(4) * 2**4


def test_planar_designs_reports_progress():
    seen: list[int] = []
    designs = api.planar_designs(np.random.default_rng(1).normal(size=(2, 4)), progress=seen.append)
    assert sum(seen) == math.factorial(4) * 2**4  # every signed permutation accounted for
    assert len(seen) == len(designs)


def test_stale_temporaries_of_dead_writers_are_removed(tmp_path):
    target = tmp_path / "out.txt"
    dead = tmp_path / ".out.txt.999999999.abcdefgh.tmp"  # no such pid
    mine = tmp_path / f".out.txt.{__import__('os').getpid()}.abcdefgh.tmp"
    other = tmp_path / ".other.txt.999999999.abcdefgh.tmp"
    for p in (dead, mine, other):
        p.write_bytes(b"x" * 1000)
    atomic_write_text(target, "hello")
    assert target.read_text() == "hello"
    assert not dead.exists() and mine.exists() and other.exists()  # ours and others' kept
    assert remove_stale_temporaries(tmp_path / "other.txt") == [other]


def test_sidecar_one_rule_for_every_reader(tmp_path):
    from fault_tolerant_design.design.sidecar import read_sidecar

    (tmp_path / "arm.urdf").write_text(GOOD)
    (tmp_path / "arm.json").write_text('{"design_q_rad": [0.1, 0.2]}')  # 2 angles, 3 joints
    html = tmp_path / "v.html"
    for load in (
        ftd.load_robot,
        lambda p: ftd.write_arms_html(p, html),
        lambda p: ftd.analyze(p, samples=5, starts=0),
    ):
        with pytest.raises(InputFileError, match="design_q_rad has 2 angles"):
            load(str(tmp_path / "arm.urdf"))
    assert not html.exists()
    (tmp_path / "arm.json").write_text('{"design_q_rad": [0.1, 0.2, 0.3], "task": "planar"}')
    side = read_sidecar(tmp_path / "arm.urdf")
    assert side.design_q_rad == (0.1, 0.2, 0.3) and side.task == "planar"
    robot = ftd.load_robot(str(tmp_path / "arm.urdf"))
    np.testing.assert_array_equal(robot.design_q, [0.1, 0.2, 0.3])
    assert robot.task == "planar"


# ---------------------------------------------------------------------------------------------
# Sweep: every exported function, every required argument bad at once.
_BAD: list[Any] = [
    NAN,
    INF,
    -1,
    1.5,
    {},
    [[1, 2], [3]],
    np.zeros((0, 0)),
    object(),
    True,
    10**30,
    1 + 1j,
    np.full((2, 3), NAN),
]


_TYPE_BAD = [_BAD[i] for i in (0, 1, 4, 5, 7, 10)]  # nan, inf, {}, ragged, object(), complex


def _functions() -> list[str]:
    """Exported functions of ``fault_tolerant_design.__all__`` and of the core/design modules
    (type aliases such as ``Literal[...]`` are callable but are not functions)."""
    out = []
    for mod in SWEPT_MODULES:
        for name in mod.__all__:
            obj = getattr(mod, name)
            alias = typing.get_origin(obj) is not None
            if callable(obj) and not inspect.isclass(obj) and not alias and name not in out:
                out.append(name)
    return sorted(out)


def _sweep_calls(fn: Callable[..., Any]) -> list[tuple[tuple[Any, ...], dict[str, Any]]]:
    """The calls the sweep makes of ``fn``: every required argument bad at once; with no
    required argument, the first optional one set to a value no parameter accepts; with no
    argument at all, one plain call."""
    params = inspect.signature(fn).parameters.values()
    required = [
        p
        for p in params
        if p.default is p.empty and p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)
    ]
    optional = [p for p in params if p.default is not p.empty and p.kind is not p.VAR_KEYWORD]
    calls: list[tuple[tuple[Any, ...], dict[str, Any]]] = []
    for bad in _BAD:
        if required:
            calls.append(((bad,) * len(required), {}))
        elif optional and any(bad is t for t in _TYPE_BAD):  # a value no parameter accepts
            calls.append(((), {optional[0].name: bad}))
    if not calls and not required and not optional:
        calls.append(((), {}))  # a zero-argument function: it must run or raise our error
    return calls


#: Fewest functions, and fewest calls in all, the sweep must make (58 functions and 646 calls
#: when written): an export list or signature change that empties the sweep fails here.
_MIN_SWEPT_FUNCTIONS = 50
_MIN_SWEPT_CALLS = 500


def test_the_sweep_calls_every_function():
    names = _functions()
    assert len(names) >= _MIN_SWEPT_FUNCTIONS, names
    counts = {name: len(_sweep_calls(getattr(api, name))) for name in names}
    assert not [n for n, c in counts.items() if c == 0], "functions the sweep would not call"
    assert sum(counts.values()) >= _MIN_SWEPT_CALLS, counts


@pytest.mark.parametrize("name", _functions())
def test_exported_functions_raise_only_our_errors(name):
    fn = getattr(api, name)
    made = 0
    for args, kwargs in _sweep_calls(fn):
        # A plain call may do the function's whole work (catalog_designs builds every design,
        # about 15 s of CPU, cached for the session); a bad argument must be refused at once.
        limit = 120 if not args and not kwargs else 30
        try:
            with warnings.catch_warnings(), time_limit(limit):
                warnings.simplefilter("ignore")
                made += 1
                r = fn(*args, **kwargs)
                if hasattr(r, "__next__"):
                    next(r)
        except FaultTolerantDesignError:
            pass
        except _Hang:  # pragma: no cover - the failure being tested for
            pytest.fail(f"{name}(*{args!r:.60}, **{kwargs!r:.60}) did not return in {limit} s")
        except Exception as exc:
            pytest.fail(
                f"{name}(*{args!r:.40}, **{kwargs!r:.40}) raised {type(exc).__name__}: {exc}"
            )
    assert made >= 1, f"the sweep called {name} not once"


# Keyword sweeps of the main entry points: one bad keyword at a time, everything else valid.
_KW_BAD = [NAN, INF, -1, 1.5, "x", object(), 10**30, None]
_ENTRY: dict[str, tuple[Callable[..., Any], tuple[Any, ...], dict[str, Any], list[str]]] = {
    "measure": (api.measure, (named_jacobian("eq32"),), {}, ["failures", "tolerance"]),
    "fault_tolerance_index": (
        api.fault_tolerance_index,
        (named_jacobian("eq32"),),
        {},
        ["k", "method"],
    ),
    "sigma_after_failure": (
        api.sigma_after_failure,
        (named_jacobian("eq32"),),
        {},
        ["k", "method"],
    ),
    "failure_sets": (api.failure_sets, (3,), {}, ["k"]),
    "dh_from_jacobian": (
        ftd.dh_from_jacobian,
        (named_jacobian("eq98"),),
        {},
        ["convention", "columns", "tolerance"],
    ),
    "pseudoinverse": (api.pseudoinverse, (named_jacobian("eq32"),), {}, ["rcond"]),
    "nullspace_projector": (
        api.nullspace_projector,
        (named_jacobian("eq32"),),
        {},
        ["rank_tolerance"],
    ),
    "are_equivalent": (
        api.are_equivalent,
        (named_jacobian("eq32"), named_jacobian("eq32")),
        {},
        ["atol"],
    ),
    "analyze": (
        ftd.analyze,
        ("planar3r_1",),
        {"samples": 20, "starts": 0},
        ["samples", "seed", "failures", "task"],
    ),
    "planar_designs": (api.planar_designs, (named_jacobian("eq32"),), {}, ["atol"]),
    "positioning_design": (ftd.positioning_design, (np.zeros(4),), {}, ["convention"]),
    "dh_to_urdf": (ftd.dh_to_urdf, (_dh(), "arm"), {}, ["joint_limit", "radius"]),
    "make_rng": (api.make_rng, (), {}, ["seed"]),
}


@pytest.mark.parametrize("entry", sorted(_ENTRY))
def test_bad_keywords_raise_only_our_errors(entry):
    fn, args, base, names = _ENTRY[entry]
    for kw in names:
        for bad in _KW_BAD:
            if bad is None and kw in ("seed", "columns", "task", "radius"):
                continue  # None is the documented default there
            try:
                with warnings.catch_warnings(), time_limit(60):
                    warnings.simplefilter("ignore")
                    fn(*args, **{**base, kw: bad})
            except FaultTolerantDesignError:
                continue
            except Exception as exc:
                pytest.fail(f"{entry}({kw}={bad!r:.40}) raised {type(exc).__name__}: {exc}")
            if isinstance(bad, float) and not math.isfinite(bad):
                pytest.fail(f"{entry}({kw}={bad!r}) accepted a non-finite value")


# ---------------------------------------------------------------------------------------------
# Properties.
@settings(max_examples=25, deadline=None)
@given(
    e=st.integers(min_value=-1070, max_value=1020),
    seed=st.integers(min_value=0, max_value=2**31),
)
def test_k_scales_exactly_with_a_power_of_two(e, seed):
    J = np.random.default_rng(seed).normal(size=(2, 4))
    rep = api.measure(J)
    c = 2.0**e
    scaled = api.measure(J * c)
    if e >= -1020:  # J * c is exact (no subnormal entries): K, sigma scale exactly
        assert scaled.K == rep.K * c
        np.testing.assert_array_equal(scaled.sigma, rep.sigma * c)
    else:  # subnormal entries carry fewer bits
        assert scaled.K == pytest.approx(rep.K * c, rel=1e-9)
    assert scaled.optimal == rep.optimal and scaled.critical == rep.critical


@settings(
    max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    text=st.one_of(
        st.text(max_size=80),
        st.recursive(
            st.one_of(st.integers(), st.floats(), st.text(max_size=3), st.none(), st.booleans()),
            lambda c: st.lists(c, max_size=4),
            max_leaves=12,
        ).map(lambda x: __import__("json").dumps(x)),
    )
)
def test_any_json_jacobian_file_gives_an_array_or_our_error(text, tmp_path_factory):
    p = tmp_path_factory.mktemp("j") / "J.json"
    p.write_text(text, encoding="utf-8")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            J = api.load_jacobian(p)
        except FaultTolerantDesignError:
            return
    assert J.ndim == 2 and J.dtype == np.float64 and np.isfinite(J).all()


@settings(max_examples=40, deadline=None)
@given(
    xyz=st.lists(st.one_of(st.floats(), st.just(1e308), st.just(0.0)), min_size=3, max_size=3),
    axis=st.lists(st.sampled_from([0.0, 1.0, -1.0, 1e-12, math.nan]), min_size=3, max_size=3),
    lo=st.floats(-10, 10),
    hi=st.floats(-10, 10),
)
def test_urdf_joint_values_give_a_model_or_our_error(xyz, axis, lo, hi):
    from fuzz_inputs import planar3r_urdf

    text = planar3r_urdf(
        **{
            "2": {
                "xyz": " ".join(repr(v) for v in xyz),
                "axis": " ".join(repr(v) for v in axis),
                "lo": repr(lo),
                "hi": repr(hi),
            }
        }
    )
    try:
        robot = ftd.load_robot(text)
    except FaultTolerantDesignError:
        return
    J = robot.jacobian(np.zeros(robot.nv))
    assert np.isfinite(J).all() and np.all(robot.lower < robot.upper)


def test_inputs_module_writes_every_case(tmp_path):
    files = write_inputs(tmp_path)
    assert all(Path(p).exists() for p in files.values())


_CONSTRUCTORS: dict[str, Callable[[Any], Any]] = {
    "Kinematics(robot)": lambda b: ftd.Kinematics(b),
    "Kinematics(task=)": lambda b: ftd.Kinematics(ftd.load_robot("planar3r_1"), task=b),
    "DHTable": lambda b: ftd.DHTable([0.0], [1.0], [b, b] if isinstance(b, (int, float)) else b),
    "RobotModel.from_dh": lambda b: ftd.RobotModel.from_dh(b),
    "RobotModel.from_urdf": lambda b: ftd.RobotModel.from_urdf(b),
    "RobotModel.from_pinocchio": lambda b: ftd.RobotModel.from_pinocchio(b),
    "RobotModel.from_catalog": lambda b: ftd.RobotModel.from_catalog(b),
    "RobotModel.random_angles(seed=)": lambda b: ftd.load_robot("planar3r_1").random_angles(3, b),
    "RobotModel.jacobian": lambda b: ftd.load_robot("planar3r_1").jacobian(b),
}


@pytest.mark.parametrize("label", sorted(_CONSTRUCTORS))
def test_exported_classes_raise_only_our_errors(label):
    for bad in [NAN, -1, 1.5, {}, object(), 1 + 1j, "x", np.full((2, 3), NAN)]:
        try:
            with warnings.catch_warnings(), time_limit(30):
                warnings.simplefilter("ignore")
                _CONSTRUCTORS[label](bad)
        except FaultTolerantDesignError:
            continue
        except Exception as exc:
            pytest.fail(f"{label}({bad!r:.40}) raised {type(exc).__name__}: {exc}")
        pytest.fail(f"{label}({bad!r:.40}) accepted a bad argument")
