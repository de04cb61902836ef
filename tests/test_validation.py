"""Argument validation shared by every entry point (fault_tolerant_design.validation)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fault_tolerant_design import validation as V
from fault_tolerant_design.errors import InvalidArgumentError


@pytest.mark.parametrize("good", [1, 7, np.int64(3), np.uint8(200), 10**20])
def test_positive_count_accepts_integers_from_one(good):
    out = V.positive_count(good, "samples")
    assert out == int(good) and type(out) is int


@pytest.mark.parametrize("bad", [0, -1, True, False, 1.0, 2.5, "3", None, np.float64(2.0)])
def test_positive_count_refuses(bad):
    with pytest.raises(InvalidArgumentError) as info:
        V.positive_count(bad, "samples")
    assert str(info.value) == f"samples must be a positive integer; got {bad!r}"
    assert info.value.value is bad


def test_integer_range_and_message():
    assert V.integer(5, "k", minimum=0, maximum=5) == 5
    assert V.integer(-3, "k") == -3  # no bounds: any integer
    out = V.integer(np.int32(2), "k", minimum=2)
    assert out == 2 and type(out) is int
    with pytest.raises(InvalidArgumentError, match=r"^k must be an integer in 0\.\.5; got 6$") as e:
        V.integer(6, "k", minimum=0, maximum=5)
    assert e.value.value == 6
    with pytest.raises(InvalidArgumentError, match=r"k must be an integer in 1\.\.inf; got 0"):
        V.integer(0, "k", minimum=1)
    with pytest.raises(InvalidArgumentError, match=r"in -inf\.\.3; got 4"):
        V.integer(4, "k", maximum=3)


@pytest.mark.parametrize(
    "bad, kind", [(1.0, "float"), (True, "bool"), ("2", "str"), (None, "NoneType")]
)
def test_integer_refuses_non_integers_naming_the_type(bad, kind):
    with pytest.raises(InvalidArgumentError) as info:
        V.integer(bad, "seed", minimum=0)
    assert str(info.value) == f"seed must be an integer in 0..inf; got {bad!r} ({kind})"
    assert info.value.value is bad


def test_finite_float_ranges():
    assert V.finite_float(3, "tol") == 3.0 and type(V.finite_float(3, "tol")) is float
    assert V.finite_float(np.float32(0.5), "tol", minimum=0.0, maximum=1.0) == 0.5
    assert V.finite_float(0.0, "tol", minimum=0.0) == 0.0  # closed minimum by default
    with pytest.raises(InvalidArgumentError, match=r"^tol must be a finite number in \(0, inf\]"):
        V.finite_float(0.0, "tol", minimum=0.0, open_minimum=True)
    with pytest.raises(
        InvalidArgumentError, match=r"^a must be a finite number in \[-1, 2\]; got 2\.5$"
    ) as info:
        V.finite_float(2.5, "a", minimum=-1, maximum=2)
    assert info.value.value == 2.5
    with pytest.raises(InvalidArgumentError, match=r"\[-inf, 2\]; got 3\.0"):
        V.finite_float(3, "a", maximum=2)
    assert V.finite_float(-3, "a", maximum=2) == -3.0


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, np.float64("nan")])
def test_finite_float_refuses_non_finite(bad):
    with pytest.raises(InvalidArgumentError, match=r"tol must be a finite number in \[-inf, inf\]"):
        V.finite_float(bad, "tol")


@pytest.mark.parametrize(
    "bad, kind", [(True, "bool"), ("1", "str"), (1j, "complex"), ([1], "list")]
)
def test_finite_float_refuses_non_numbers(bad, kind):
    with pytest.raises(InvalidArgumentError) as info:
        V.finite_float(bad, "tol")
    assert str(info.value).endswith(f"got {bad!r} ({kind})")
    assert info.value.value is bad


def test_finite_array_converts_and_checks_shape():
    A = V.finite_array([[1, 2, 3], [4, 5, 6]], "J", shape=(2, None))
    assert A.dtype == np.float64 and A.shape == (2, 3)
    src = np.ones((2, 3))
    assert V.finite_array(src, "J") is src  # float64 input: no copy
    assert V.finite_array([True, False], "mask").tolist() == [1.0, 0.0]
    assert V.finite_array(np.zeros((0, 3)), "J", shape=(None, 3)).shape == (0, 3)
    with pytest.raises(
        InvalidArgumentError, match=r"^J must have shape \(2, \*\); got shape \(3, 3\)$"
    ) as info:
        V.finite_array(np.eye(3), "J", shape=(2, None))
    assert info.value.value == (3, 3)
    with pytest.raises(InvalidArgumentError, match=r"shape \(\*, 3\); got shape \(3,\)"):
        V.finite_array([1, 2, 3], "J", shape=(None, 3))  # wrong number of dimensions


def test_finite_array_names_the_first_non_finite_entry():
    A = np.zeros((2, 3))
    A[1, 2] = math.inf
    A[1, 0] = math.nan
    with pytest.raises(
        InvalidArgumentError, match=r"^q has a non-finite entry at index \(1, 0\)$"
    ) as e:
        V.finite_array(A, "q")
    assert e.value.value == (1, 0)


@pytest.mark.parametrize(
    "bad, dtype",
    [
        (np.ones(3) * 1j, "complex128"),
        (["a", "b"], "<U1"),
        (np.array([1, "x"], dtype=object), "object"),
        (np.zeros(2, dtype="datetime64[s]"), "datetime64[s]"),
    ],
)
def test_finite_array_refuses_non_real_dtypes(bad, dtype):
    with pytest.raises(InvalidArgumentError, match="must hold real numbers") as info:
        V.finite_array(bad, "J")
    assert f"dtype {dtype}" in str(info.value) and info.value.value == dtype


def test_finite_array_refuses_ragged_input():
    with pytest.raises(InvalidArgumentError, match=r"^J is not a numeric array$") as info:
        V.finite_array([[1, 2], [3]], "J")
    assert info.value.value is None


def test_available_memory_is_positive():
    assert V.available_memory_bytes() > 0


def test_check_work_limits(monkeypatch):
    V.check_work("x", V.MAX_ITEMS)  # at the limit: accepted
    with pytest.raises(InvalidArgumentError, match=r"^10 points: 1e\+08 items is more than") as e:
        V.check_work("10 points", V.MAX_ITEMS + 1)
    assert "at most 1e+08" in str(e.value) and e.value.value == V.MAX_ITEMS + 1
    monkeypatch.setattr(V, "available_memory_bytes", lambda: 2**30)
    V.check_work("a cloud", 10, bytes_needed=2**30)  # exactly what is available
    with pytest.raises(
        InvalidArgumentError, match=r"a cloud: needs about 2 GiB of memory, 1 GiB available"
    ) as e:
        V.check_work("a cloud", 10, bytes_needed=2**31)
    assert e.value.value == 10


def test_available_memory_falls_back_without_proc(monkeypatch):
    import builtins

    real_open = builtins.open

    def no_proc(path, *args, **kwargs):
        if str(path) == "/proc/meminfo":
            raise OSError("no /proc")
        return real_open(path, *args, **kwargs)

    monkeypatch.setattr(builtins, "open", no_proc)
    assert V.available_memory_bytes() == 8 << 30


def test_max_joint_angle_is_the_documented_bound():
    assert V.MAX_JOINT_ANGLE == 1e6 and V.MAX_ITEMS == 100_000_000
    assert set(V.__all__) == {
        "MAX_ITEMS",
        "MAX_JOINT_ANGLE",
        "available_memory_bytes",
        "check_work",
        "finite_array",
        "finite_float",
        "integer",
        "is_integer",
        "positive_count",
    }
