"""The URDF input gate (engine/urdf_input): every check of check_urdf with its message and value,
reading files and text, mimic joints, and the Pinocchio build with urdfdom's stderr captured."""

from __future__ import annotations

import os
import random
import re
import time
import xml.etree.ElementTree as ET

import pytest
from fuzz_inputs import BAD_URDFS, GOOD, planar3r_urdf

from fault_tolerant_design.engine.urdf_input import (
    MAX_URDF_ANGLE,
    MAX_URDF_AXIS_NORM,
    MAX_URDF_BYTES,
    MAX_URDF_CHILDREN,
    MAX_URDF_DEPTH,
    MAX_URDF_JOINTS,
    MAX_URDF_LENGTH,
    build_model,
    check_urdf,
    mimic_joints,
    read_urdf_text,
)
from fault_tolerant_design.errors import InputFileError, URDFError

#: name of a hostile URDF (tests/fuzz_inputs.py) -> (a phrase of the message, the error's value).
REFUSED: dict[str, tuple[str, object]] = {
    "no_movable_joint": ("has no revolute, continuous or prismatic joint", "<string>"),
    "fixed_joints_only": ("an arm needs at least one movable joint", "<string>"),
    "zero_axis": ("joint 'joint2' has a zero axis '0 0 0'", "joint2"),
    "origin_1e308": ("origin xyz '1e308 0 0' is beyond +-1000 m", "1e308 0 0"),
    "origin_nan": ("origin xyz 'nan 0 0' is not three finite numbers", "nan 0 0"),
    "origin_two_numbers": ("origin xyz '1 0' is not three finite numbers", "1 0"),
    "axis_text": ("joint 'joint1' axis 'a b c' is not three finite numbers", "a b c"),
    "limits_equal": ("joint 'joint2' has limits lower 0 >= upper 0", "joint2"),
    "limits_reversed": ("lower 1 >= upper -1; give lower < upper", "joint2"),
    "limit_not_number": ("lower limit 'abc' is not a finite number", "abc"),
    "revolute_without_limit": ("revolute joint 'joint2' has no <limit>", "joint2"),
    "unknown_joint_type": (
        "joint 'joint2' has type 'hinge'; valid: revolute, continuous, prismatic, fixed, "
        "floating, planar",
        "joint2",
    ),
    "unclosed_tag": ("is not well-formed XML", "<string>"),
    "wrong_root": ("has root <model>, not <robot>", "<string>"),
    "robot_without_name": ("<robot> has no name attribute", "<string>"),
    "link_without_name": ("a <link> has no name", "<string>"),
    "duplicate_link": ("link 'tool' is defined twice", "tool"),
    "duplicate_joint": ("joint 'joint2' is defined twice", "joint2"),
    "unknown_child_link": (
        "joint 'joint3' has child link 'nowhere', which is not a <link>",
        "joint3",
    ),
    "missing_parent": ("joint 'joint2' has parent link None", "joint2"),
    "two_root_links": ("has 2 root links (link0, island)", "<string>"),
    "link_with_two_parents": ("link 'link2' is the child of two joints", "link2"),
    "xxe_entity": ("declares XML entities (DTD); they are refused, not expanded", "<string>"),
    "billion_laughs": ("declares XML entities", "<string>"),
    "axis_1e300": ("joint 'joint2' has an axis '1e300 0 0' of norm 1e+300", "joint2"),
    "axis_1e200": ("axis '0 1e200 1e200' of norm 1.41e+200; give a direction of norm", "joint2"),
    "attlist_default_axis": ("declares a DTD (<!DOCTYPE>); a URDF needs none", "<string>"),
    "doctype_external": ("declares a DTD (<!DOCTYPE>)", "<string>"),
    "rpy_1e5": ("joint 'joint2' origin rpy '0 0 1e5' is beyond +-1000 rad", "0 0 1e5"),
    "visual_origin_1e308": ("link 'link1' visual origin xyz '1e308 0 0' is beyond", "1e308 0 0"),
    "wide_tree": ("link 'link1' is the parent of 71 joints; at most 64", "link1"),
    "deep_xml": ("nests XML elements more than 64 deep", "<string>"),
}


def test_every_hostile_text_urdf_is_covered():
    text_cases = {k for k, v in BAD_URDFS.items() if isinstance(v, str) and v.lstrip()[:1] == "<"}
    assert text_cases - {"mimic_joint"} == set(REFUSED)


@pytest.mark.parametrize("name", sorted(REFUSED))
def test_check_urdf_refuses_with_message_and_value(name):
    phrase, value = REFUSED[name]
    text = BAD_URDFS[name]
    assert isinstance(text, str)
    with pytest.raises(URDFError) as info:
        check_urdf(text)
    assert phrase in str(info.value), str(info.value)
    assert info.value.value == value
    assert "\n" not in str(info.value)


def test_check_urdf_accepts_a_good_arm_and_returns_the_robot_element():
    root = check_urdf(GOOD)
    assert isinstance(root, ET.Element) and root.tag == "robot" and root.get("name") == "arm"
    assert [j.get("name") for j in root.findall("joint")] == [
        "joint1",
        "joint2",
        "joint3",
        "tool_joint",
    ]
    assert mimic_joints(root) == {}


def test_where_labels_the_messages():
    with pytest.raises(URDFError, match=r"^URDF arm\.urdf has root <model>") as info:
        check_urdf('<model name="x"/>', "arm.urdf")
    assert info.value.value == "arm.urdf"


def test_bounds_are_inclusive():
    at = planar3r_urdf(**{"2": {"xyz": f"{MAX_URDF_LENGTH:g} 0 0"}})
    check_urdf(at)  # exactly at the bound: accepted
    beyond = planar3r_urdf(**{"2": {"xyz": f"{MAX_URDF_LENGTH * 1.001:g} 0 0"}})
    with pytest.raises(URDFError, match="beyond"):
        check_urdf(beyond)
    big_rpy = GOOD.replace('rpy="0 0 0"', f'rpy="0 0 {MAX_URDF_ANGLE * 2:g}"', 1)
    with pytest.raises(URDFError, match=r"origin rpy .* is beyond \+-1000 rad"):
        check_urdf(big_rpy)
    wide = planar3r_urdf(**{"1": {"lo": "-2000", "hi": "1"}})
    with pytest.raises(URDFError, match=r"limits \[-2000, 1\] are beyond \+-1000 rad") as info:
        check_urdf(wide)
    assert info.value.value == "joint1"


def test_prismatic_and_continuous_joints():
    slide = planar3r_urdf(**{"2": {"type": "prismatic", "lo": "-0.5", "hi": "0.5"}})
    check_urdf(slide)
    long = planar3r_urdf(**{"2": {"type": "prismatic", "lo": "0", "hi": "5000"}})
    with pytest.raises(URDFError, match=r"prismatic joint 'joint2' limits \[0, 5000\] are beyond"):
        check_urdf(long)
    spin = planar3r_urdf(**{"1": {"type": "continuous", "lo": None}})
    check_urdf(spin)  # a continuous joint needs no <limit>
    # A missing axis defaults to x (1 0 0), which is not zero.
    check_urdf(GOOD.replace('<axis xyz="0 0 1"/>', "", 1))


def test_a_loop_of_joints_is_refused():
    loop = (
        '<robot name="r"><link name="base"/><link name="a"/><link name="b"/>'
        '<joint name="j0" type="revolute"><parent link="base"/><child link="a"/>'
        '<limit lower="-1" upper="1"/></joint>'
        '<joint name="j1" type="revolute"><parent link="b"/><child link="base"/>'
        '<limit lower="-1" upper="1"/></joint>'
        '<joint name="j2" type="revolute"><parent link="a"/><child link="b"/>'
        '<limit lower="-1" upper="1"/></joint></robot>'
    )
    with pytest.raises(URDFError, match="0 root links"):
        check_urdf(loop)


def test_mimic_joints_are_listed():
    root = check_urdf(BAD_URDFS["mimic_joint"])  # the gate lists them; model builders refuse
    assert mimic_joints(root) == {"joint3": "joint2"}


def test_read_urdf_text_from_text_path_and_pathlike(tmp_path):
    assert read_urdf_text(GOOD) == (GOOD, "<string>")
    assert read_urdf_text("  \n" + GOOD)[1] == "<string>"  # leading blanks: still XML text
    p = tmp_path / "arm.urdf"
    p.write_text(GOOD)
    assert read_urdf_text(str(p)) == (GOOD, str(p))
    assert read_urdf_text(p) == (GOOD, str(p))


def test_read_urdf_text_refuses_bad_sources(tmp_path):
    with pytest.raises(InputFileError, match=r"empty URDF path; give a \.urdf file") as info:
        read_urdf_text("   ")
    assert info.value.value == "   "
    missing = str(tmp_path / "none.urdf")
    with pytest.raises(InputFileError, match="no such file") as info:
        read_urdf_text(missing)
    assert info.value.value == missing
    with pytest.raises(InputFileError, match="no such file"):
        read_urdf_text(str(tmp_path))  # a directory is not a file
    with pytest.raises(InputFileError, match="a URDF is a file path or XML text; got int"):
        read_urdf_text(5)  # type: ignore[arg-type]
    latin = tmp_path / "latin.urdf"
    latin.write_bytes(BAD_URDFS["non_utf8"])  # type: ignore[arg-type]
    with pytest.raises(URDFError, match=r"is not UTF-8 text \(byte 0xe9 at offset \d+\)") as info:
        read_urdf_text(str(latin))
    assert info.value.value == str(latin)


def test_read_urdf_text_refuses_a_file_over_the_size_limit(tmp_path):
    big = tmp_path / "big.urdf"
    with open(big, "wb") as fh:  # sparse: no disk used
        fh.truncate(MAX_URDF_BYTES + 1)
    with pytest.raises(InputFileError, match=f"larger than {MAX_URDF_BYTES} bytes"):
        read_urdf_text(str(big))


def test_an_empty_file_reads_as_text_and_is_refused_as_xml(tmp_path):
    p = tmp_path / "empty.urdf"
    p.write_bytes(b"")
    text, where = read_urdf_text(os.fspath(p))
    assert text == "" and where == str(p)
    with pytest.raises(URDFError, match="is not well-formed XML") as info:
        check_urdf(text, where)
    assert info.value.value == str(p)


def test_build_model_builds_the_checked_text():
    model = build_model(GOOD)
    assert model.name == "arm" and model.nq == 3
    assert list(model.names)[1:] == ["joint1", "joint2", "joint3"]


def test_build_model_reports_urdfdom_on_one_line(capfd):
    # The Python gate does not read effort; urdfdom refuses a non-number there.
    bad = GOOD.replace('effort="1"', 'effort="abc"', 1)
    check_urdf(bad)
    with pytest.raises(URDFError, match=r"^Pinocchio cannot build URDF <string>: ") as info:
        build_model(bad)
    msg = str(info.value)
    assert "effort value (abc) is not a valid float" in msg  # urdfdom's own words, captured
    assert "\n" not in msg and len(msg) < 400 and info.value.value == "<string>"
    assert capfd.readouterr().err == ""  # nothing reached the process's stderr


# ---------------------------------------------------------------- size and magnitude caps


def chain_urdf(n: int, axis: str = "0 0 1", fixed_leaves: int = 0) -> str:
    """A serial chain of ``n`` revolute joints as text (never given to Pinocchio when huge)."""
    parts = ['<robot name="chain">', '<link name="l0"/>']
    for i in range(1, n + 1):
        parts.append(
            f'<link name="l{i}"/><joint name="j{i}" type="revolute"><parent link="l{i - 1}"/>'
            f'<child link="l{i}"/><origin xyz="0.1 0 0" rpy="0 0 0"/><axis xyz="{axis}"/>'
            '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        )
    for k in range(fixed_leaves):
        parts.append(
            f'<link name="leaf{k}"/><joint name="f{k}" type="fixed"><parent link="l0"/>'
            f'<child link="leaf{k}"/></joint>'
        )
    return "".join(parts) + "</robot>"


@pytest.mark.parametrize("n", [201, 1_000, 5_000, 10_000])
def test_a_huge_chain_is_refused_in_milliseconds_before_pinocchio(n):
    t0 = time.perf_counter()
    with pytest.raises(URDFError, match=f"at most {MAX_URDF_JOINTS} joints") as info:
        check_urdf(chain_urdf(n))
    assert time.perf_counter() - t0 < 1.0
    assert "\n" not in str(info.value) and info.value.value == "<string>"


def test_the_joint_cap_is_inclusive_and_counts_joints_not_links():
    check_urdf(chain_urdf(MAX_URDF_JOINTS))  # 200 joints, 201 links: accepted
    joints_first = chain_urdf(MAX_URDF_JOINTS + 1).replace(
        '<robot name="chain">', '<robot name="c">'
    )
    # joints listed before links: the joint count trips first
    body = re.findall(r"<joint .*?</joint>", joints_first)
    links = re.findall(r'<link name="[^"]+"/>', joints_first)
    text = '<robot name="c">' + "".join(body) + "".join(links) + "</robot>"
    with pytest.raises(URDFError, match=f"has more than {MAX_URDF_JOINTS} joints"):
        check_urdf(text)


def test_tree_width_cap():
    check_urdf(chain_urdf(2, fixed_leaves=MAX_URDF_CHILDREN - 1))  # l0: 1 joint + 63 leaves
    with pytest.raises(URDFError, match="link 'l0' is the parent of 65 joints; at most 64"):
        check_urdf(chain_urdf(2, fixed_leaves=MAX_URDF_CHILDREN))


def test_axis_norm_bounds_are_inclusive():
    check_urdf(chain_urdf(2, axis="0 0 2"))  # urdfdom normalises a moderate axis
    check_urdf(chain_urdf(2, axis=f"0 0 {MAX_URDF_AXIS_NORM:g}"))
    check_urdf(chain_urdf(2, axis=f"0 0 {1 / MAX_URDF_AXIS_NORM:g}"))
    with pytest.raises(
        URDFError, match="of norm 1e\\+10; give a direction of norm at most 1e\\+09"
    ):
        check_urdf(chain_urdf(2, axis="0 0 1e10"))
    with pytest.raises(URDFError, match="has a zero axis '0 0 1e-10'"):
        check_urdf(chain_urdf(2, axis="0 0 1e-10"))


def test_text_over_the_byte_cap_is_refused(monkeypatch):
    monkeypatch.setattr("fault_tolerant_design.engine.urdf_input.MAX_URDF_BYTES", 100)
    with pytest.raises(URDFError, match=r"is larger than 100 bytes \(\d+ bytes\)"):
        check_urdf(GOOD)


def test_a_fifo_or_device_is_never_opened_as_a_urdf(tmp_path):
    fifo = tmp_path / "arm.urdf"
    os.mkfifo(fifo)
    with pytest.raises(InputFileError, match="no such file"):
        read_urdf_text(str(fifo))  # would block forever if opened
    with pytest.raises(InputFileError, match="no such file"):
        read_urdf_text("/dev/zero")


#: Hostile mutations of a good chain: huge counts, magnitudes, widths, depths and DTD tricks.
def _mutations(rng: random.Random) -> str:
    kind = rng.choice(
        ["chain", "wide", "axis", "origin", "rpy", "visual", "dtd", "entity", "deep", "limit"]
    )
    if kind == "chain":
        return chain_urdf(rng.randint(MAX_URDF_JOINTS + 1, 12_000))
    if kind == "wide":
        return chain_urdf(1, fixed_leaves=rng.randint(MAX_URDF_CHILDREN, 3_000))
    big = f"{rng.choice(['', '-'])}{rng.randint(1, 9)}e{rng.randint(10, 308)}"
    good = chain_urdf(rng.randint(1, 12))
    if kind == "axis":
        v = ["0", "0", "0"]
        v[rng.randrange(3)] = big
        return good.replace('<axis xyz="0 0 1"/>', f'<axis xyz="{" ".join(v)}"/>', 1)
    if kind == "origin":
        return good.replace('xyz="0.1 0 0"', f'xyz="0 {big} 0"', 1)
    if kind == "rpy":
        return good.replace('rpy="0 0 0"', f'rpy="{big} 0 0"', 1)
    if kind == "visual":
        tag = rng.choice(["visual", "collision", "inertial"])
        return good.replace(
            '<link name="l1"/>', f'<link name="l1"><{tag}><origin xyz="{big} 0 0"/></{tag}></link>'
        )
    if kind == "dtd":
        decl = rng.choice(
            [
                '<!ATTLIST axis xyz CDATA "1e300 0 0">',
                '<!ATTLIST limit upper CDATA "-5">',
                "<!ELEMENT robot ANY>",
                "",
            ]
        )
        return f"<!DOCTYPE robot [{decl}]>" + good.replace('<axis xyz="0 0 1"/>', "<axis/>")
    if kind == "entity":
        ent = rng.choice(['<!ENTITY x "1e300 0 0">', '<!ENTITY x SYSTEM "file:///etc/passwd">'])
        return f"<!DOCTYPE robot [{ent}]>" + good.replace('xyz="0 0 1"', 'xyz="&x;"', 1)
    if kind == "deep":
        d = rng.randint(MAX_URDF_DEPTH, 5_000)
        return good.replace(
            '<link name="l0"/>', '<link name="l0">' + "<a>" * d + "</a>" * d + "</link>"
        )
    return good.replace('lower="-1"', f'lower="-{big}"', 1)


def test_generated_hostile_urdfs_are_refused_with_one_line_exit_2_fast(tmp_path, capsys):
    from fault_tolerant_design.cli import main

    rng = random.Random(20261224)
    for k in range(30):
        text = _mutations(rng)
        with pytest.raises(URDFError) as info:
            check_urdf(text)
        assert "\n" not in str(info.value)
        path = tmp_path / f"hostile{k}.urdf"
        path.write_text(text)
        t0 = time.perf_counter()
        status = main(["analyze", str(path), "--samples", "10"])
        elapsed = time.perf_counter() - t0
        out, err = capsys.readouterr()
        assert status == 2, (text[:300], err)
        assert out == "" and err.count("\n") == 1 and err.startswith("ftd analyze: error: URDF")
        assert elapsed < 1.0, (text[:200], elapsed)
