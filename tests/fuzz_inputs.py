"""Hostile inputs of issue 12, written into a directory: URDFs, sidecars and Jacobian files.

Shared by ``tests/test_fuzz_cli.py`` and ``tests/test_fuzz_api.py``.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from fault_tolerant_design.core.jacobians import named_jacobian

_JOINT = """  <joint name="joint{i}" type="{type}">
    <parent link="link{p}"/><child link="link{i}"/><origin xyz="{xyz}" rpy="0 0 0"/>
    <axis xyz="{axis}"/>{limit}{extra}
  </joint>
"""
_LIMIT = '<limit lower="{lo}" upper="{hi}" effort="1" velocity="1"/>'


def planar3r_urdf(**over: dict[str, str]) -> str:
    """A planar 3R arm with unit links (tool frame ``tool``); ``over[i]`` changes joint ``i``."""
    links = "".join(f'  <link name="link{i}"/>\n' for i in range(4)) + '  <link name="tool"/>\n'
    joints = ""
    for i in (1, 2, 3):
        o = {"type": "revolute", "xyz": "1 0 0" if i > 1 else "0 0 0", "axis": "0 0 1"}
        o.update({"lo": "-3", "hi": "3", "extra": ""})
        o.update(over.get(str(i), {}))
        limit = _LIMIT.format(lo=o["lo"], hi=o["hi"]) if o["lo"] is not None else ""
        joints += _JOINT.format(
            i=i, p=i - 1, limit=limit, **{k: o[k] for k in ("type", "xyz", "axis", "extra")}
        )
    joints += (
        '  <joint name="tool_joint" type="fixed"><parent link="link3"/><child link="tool"/>'
        '<origin xyz="1 0 0"/></joint>\n'
    )
    return f'<?xml version="1.0"?>\n<robot name="arm">\n{links}{joints}</robot>\n'


GOOD = planar3r_urdf()

#: name -> URDF text (or bytes) that must be refused with one line.
BAD_URDFS: dict[str, str | bytes] = {
    "no_movable_joint": '<robot name="x"><link name="a"/></robot>',
    "fixed_joints_only": (
        '<robot name="x"><link name="a"/><link name="b"/><joint name="j" type="fixed">'
        '<parent link="a"/><child link="b"/></joint></robot>'
    ),
    "zero_axis": planar3r_urdf(**{"2": {"axis": "0 0 0"}}),
    "origin_1e308": planar3r_urdf(**{"2": {"xyz": "1e308 0 0"}}),
    "origin_nan": planar3r_urdf(**{"2": {"xyz": "nan 0 0"}}),
    "origin_two_numbers": planar3r_urdf(**{"2": {"xyz": "1 0"}}),
    "axis_text": planar3r_urdf(**{"1": {"axis": "a b c"}}),
    "mimic_joint": planar3r_urdf(**{"3": {"extra": '<mimic joint="joint2"/>'}}),
    "limits_equal": planar3r_urdf(**{"2": {"lo": "0", "hi": "0"}}),
    "limits_reversed": planar3r_urdf(**{"2": {"lo": "1", "hi": "-1"}}),
    "limit_not_number": planar3r_urdf(**{"2": {"lo": "abc"}}),
    "revolute_without_limit": planar3r_urdf(**{"2": {"lo": None}}),
    "unknown_joint_type": planar3r_urdf(**{"2": {"type": "hinge"}}),
    "non_utf8": GOOD.replace("<robot", "<!-- caf\xe9 -->\n<robot").encode("latin-1"),
    "empty_file": b"",
    "not_xml": "this is not a URDF",
    "unclosed_tag": '<robot name="x"><link name="a"></robot>',
    "wrong_root": '<model name="x"><link name="a"/></model>',
    "robot_without_name": GOOD.replace('<robot name="arm">', "<robot>"),
    "link_without_name": GOOD.replace('<link name="tool"/>', "<link/>"),
    "duplicate_link": GOOD.replace('<link name="tool"/>', '<link name="tool"/><link name="tool"/>'),
    "duplicate_joint": GOOD.replace('name="joint3"', 'name="joint2"'),
    "unknown_child_link": GOOD.replace('<child link="link3"/>', '<child link="nowhere"/>'),
    "missing_parent": GOOD.replace('<parent link="link1"/>', ""),
    "two_root_links": GOOD.replace(
        '<link name="tool"/>', '<link name="tool"/><link name="island"/>'
    ),
    "link_with_two_parents": GOOD.replace('<child link="link3"/>', '<child link="link2"/>'),
    "xxe_entity": (
        '<?xml version="1.0"?><!DOCTYPE robot [<!ENTITY x SYSTEM "file:///etc/passwd">]>'
        + GOOD.split("?>", 1)[1].replace('name="arm"', 'name="&x;"')
    ),
    "billion_laughs": (
        '<?xml version="1.0"?><!DOCTYPE robot [<!ENTITY a "aaaaaaaaaa">'
        + "".join(
            f'<!ENTITY {c} "{("&" + p + ";") * 10}">'
            for p, c in zip("abcdefgh", "bcdefghi", strict=True)
        )
        + "]>"
        + GOOD.split("?>", 1)[1].replace('name="arm"', 'name="&i;"')
    ),
    "axis_1e300": planar3r_urdf(**{"2": {"axis": "1e300 0 0"}}),
    "axis_1e200": planar3r_urdf(**{"2": {"axis": "0 1e200 1e200"}}),
    "attlist_default_axis": (
        '<?xml version="1.0"?><!DOCTYPE robot [<!ATTLIST axis xyz CDATA "1e300 0 0">]>'
        + GOOD.split("?>", 1)[1].replace('<axis xyz="0 0 1"/>', "<axis/>")
    ),
    "doctype_external": (
        '<?xml version="1.0"?><!DOCTYPE robot SYSTEM "robot.dtd">' + GOOD.split("?>", 1)[1]
    ),
    "rpy_1e5": planar3r_urdf(**{"2": {"extra": ""}}).replace(
        '<origin xyz="1 0 0" rpy="0 0 0"/>', '<origin xyz="1 0 0" rpy="0 0 1e5"/>', 1
    ),
    "visual_origin_1e308": GOOD.replace(
        '<link name="link1"/>',
        '<link name="link1"><visual><origin xyz="1e308 0 0"/><geometry><box size="1 1 1"/>'
        "</geometry></visual></link>",
    ),
    "wide_tree": GOOD.replace(
        "</robot>",
        "".join(
            f'<link name="leaf{i}"/><joint name="leaf_joint{i}" type="fixed">'
            f'<parent link="link1"/><child link="leaf{i}"/></joint>'
            for i in range(70)
        )
        + "</robot>",
    ),
    "deep_xml": GOOD.replace(
        '<link name="tool"/>', '<link name="tool">' + "<a>" * 70 + "</a>" * 70 + "</link>"
    ),
}

#: name -> sidecar content beside a good URDF that must be refused (by analyze and view alike).
BAD_SIDECARS: dict[str, str] = {
    "tool_frame_number": json.dumps({"tool_frame": 5}),
    "design_q_number": json.dumps({"design_q_rad": 5}),
    "top_level_list": json.dumps([1, 2, 3]),
    "design_q_wrong_length": json.dumps({"design_q_rad": [0.1, 0.2]}),
    "design_q_text": json.dumps({"design_q_rad": ["a", "b", "c"]}),
    "design_q_nan": '{"design_q_rad": [NaN, 0, 0]}',
    "design_q_400_digits": '{"design_q_rad": [' + "9" * 400 + ", 0, 0]}",
    "design_q_huge": json.dumps({"design_q_rad": [1e300, 0, 0]}),
    "deeply_nested": '{"x": ' + "[" * 100_000 + "]" * 100_000 + "}",
    "task_unknown": json.dumps({"task": "orbit"}),
    "not_json": "{design_q_rad: [",
}


def write_inputs(d: Path) -> dict[str, Path]:
    """Write every hostile input into ``d``; returns name -> path."""
    out: dict[str, Path] = {}
    for name, text in BAD_URDFS.items():
        p = d / f"{name}.urdf"
        p.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8"))
        out[f"urdf:{name}"] = p
    (d / "good.urdf").write_text(GOOD)
    out["urdf:good"] = d / "good.urdf"
    for name, text in BAD_SIDECARS.items():
        sub = d / f"side_{name}"
        sub.mkdir()
        (sub / "arm.urdf").write_text(GOOD)
        (sub / "arm.json").write_text(text)
        out[f"sidecar:{name}"] = sub / "arm.urdf"
    jac = {
        "empty.npy": b"",
        "deep.json": b"[" * 200_000 + b"]" * 200_000,
        "bigint.json": ("[[" + "9" * 400 + ", 0, 0], [0, 1, 0]]").encode(),
        "string.json": b'[["a", "b", "c"], [1, 2, 3]]',
        "object.json": b'{"J": [[1, 2, 3]]}',
        "ragged.json": b"[[1, 2, 3], [1, 2]]",
        "empty_list.json": b"[]",
        "inf.json": b"[[1e999, 0, 0], [0, 1, 0]]",
        "nan.csv": b"nan,0,0\n0,1,0\n",
        "text.csv": b"a,b,c\n1,2,3\n",
        "latin1.csv": "1,2,3\n\xe9,0,0\n".encode("latin-1"),
        "scalar.json": b"3.5",
        "bad.txt": b"1 2 3",
    }
    for name, data in jac.items():
        (d / name).write_bytes(data)
        out[f"jac:{name}"] = d / name
    J32 = named_jacobian("eq32")
    arrays = {
        "complex.npy": J32.astype(complex) + 1j,
        "datetime.npy": np.array([["2020-01-01"] * 3] * 2, dtype="datetime64[D]"),
        "three_d.npy": np.zeros((2, 2, 3)),
        "eq32_x1e308.npy": J32 * 1e308,
        "eq32_x1e-308.npy": J32 * 1e-308,
        "eq98_x1e300.npy": named_jacobian("eq98") * 1e300,
        "skew_x1e-308.npy": np.array([[1.0, 0.2, 0.1], [0.0, 1.0, 0.3]]) * 1e-308,
        "wide_2x2000000.npy": np.ones((2, 2_000_000)),
        "cols30.npy": np.random.default_rng(0).normal(size=(6, 30)),
        "planar_2x5.npy": np.random.default_rng(1).normal(size=(2, 5)),
    }
    for name, arr in arrays.items():
        np.save(d / name, arr)
        out[f"jac:{name}"] = d / name
    (d / "a_file").write_text("x")
    out["file"] = d / "a_file"
    return out
