"""Values the reference publishes, in one place, with where they are printed.

``None`` marks a value the reference withholds (printed as ``[withheld]``): the toolkit computes it
and the report shows it as withheld. Nothing here is used to tune a computation; the values are
only compared against (Table 3's row order comes from ``design.planar``, where it numbers the
designs).
"""

from __future__ import annotations

import math
from typing import Any

from fault_tolerant_design.design.planar_designs import NUMBERING_TABLE_3

__all__ = [
    "ANTHROPOMORPHIC",
    "COLUMN_ORDERS_7R",
    "EQ_90_J_OMEGA",
    "MODIFIED_ARM_K",
    "NAMED_JACOBIAN_K",
    "PA10",
    "SECTION_4_5_FLAT",
    "SYNTHESIS_7R",
    "TABLE_2",
    "TABLE_3_LINKS",
    "TABLE_3_ROWS",
    "TABLE_4",
    "TABLE_5",
    "TABLE_6_SIZES",
    "TABLE_7",
    "TABLE_8",
    "TABLE_8_ARM_GLOBAL",
    "TABLE_11",
    "TABLE_12",
    "TABLE_13",
    "TABLE_15",
    "TABLE_18",
    "TABLE_19",
]

_r = math.sqrt
L_S, L_L = _r(2 / 3), _r(2)
L_A, L_B, L_C, L_D = _r(1 - 1 / _r(2)), 1 / _r(2), 1.0, _r(1 + 1 / _r(2))

#: K (single failure unless stated) of the named Jacobians, with the printed precision.
NAMED_JACOBIAN_K: dict[str, dict[str, float | int | str]] = {
    "eq32": {"K": 0.57735, "decimals": 5, "where": "eq (34): sqrt(1/3)"},
    "eq46": {"K": 0.5, "decimals": 4, "where": "eq (48)"},
    "eq98": {"K": 0.5196, "decimals": 4, "where": "Section 7.2"},
    "eq99": {"K": 0.5714, "decimals": 4, "where": "Section 7.2"},
    "eq41 (2 failures)": {
        "K": 0.5 * _r(1 - 1 / _r(2)),
        "decimals": 4,
        "where": "Section 5.4: 'optimal value of (1/2) sqrt(1 - 1/sqrt 2)'",
    },
}

#: Table 2: (column order, theta_deg, link lengths) of the four 3R arms.
TABLE_2: tuple[tuple[str, tuple[int, int, int], tuple[float, float, float]], ...] = (
    ("J123", (60, 120, 150), (L_L, L_L, L_S)),
    ("J1(-2)3", (150, -60, -120), (L_S, L_S, L_S)),
    ("J1(-2)(-3)", (150, -150, 150), (L_S, L_L, L_S)),
    ("J12(-3)", (60, -150, -120), (L_L, L_S, L_S)),
)

#: Table 3: the 14 planar 4R arms (robot 1..14) as link-length letters of Section 5.3
#: (``a = sqrt(1 - 1/sqrt 2)``, ``b = 1/sqrt 2``, ``c = 1``, ``d = sqrt(1 + 1/sqrt 2)``). The printed
#: row order is design data -- ``design.planar`` numbers the designs by it -- so it is kept there
#: once, with its provenance, and shown here as the published table.
TABLE_3_ROWS: tuple[str, ...] = NUMBERING_TABLE_3

#: Table 3: link lengths [m] of the 14 planar 4R arms (robot 1..14).
TABLE_3_LINKS: tuple[tuple[float, float, float, float], ...] = tuple(
    tuple({"a": L_A, "b": L_B, "c": L_C, "d": L_D}[ch] for ch in row)  # type: ignore[misc]
    for row in TABLE_3_ROWS
)

#: Table 4: reach [m] (2 decimals), fault-tolerant workspace [%] (2 decimals), joint motion
#: [deg/m] (1 decimal); None = withheld; "-" printed for robot 1's joint motion.
TABLE_4: tuple[tuple[float, float | None, float | str | None], ...] = (
    (2.33, 0.00, "-"),
    (2.79, None, None),
    (3.10, None, None),
    (3.10, None, None),
    (3.10, None, None),
    (3.25, 47.76, 94.1),
    (3.56, None, None),
    (3.56, None, None),
    (3.86, None, None),
    (3.86, None, None),
    (3.86, None, None),
    (4.01, None, None),
    (4.32, None, None),
    (4.63, 80.23, 70.7),
)

#: Section 4.5: flat region of max sigma_2 with joint 3 locked, robot (L_s, L_l, L_s).
SECTION_4_5_FLAT = {"value": 0.5774, "d_min": 0.5977, "d_max": 2.2307, "decimals": 4}

#: Table 5: (i, alpha_i [deg]) -> list of (beta_i, beta_{i+1}) [deg].
TABLE_5: dict[tuple[int, int], tuple[tuple[int, int], ...]] = {
    (1, 0): ((90, 90),),
    (1, 180): ((90, 270),),
    (2, 0): ((30, 120), (210, 300)),
    (2, 180): ((30, 300), (210, 120)),
    (3, 0): ((60, 60), (240, 240)),
    (3, 180): ((60, 240), (240, 60)),
}

#: Table 6: group -> size (None = infinite, parameterised by beta_1).
TABLE_6_SIZES: dict[int, int | None] = {1: 0, 2: 0, 3: 0, 4: 8, 5: 8, 6: 8, 7: 8, 8: None}

#: Table 7: group -> (alpha_deg, beta_deg, W_K [%], max reach [m]).
TABLE_7: dict[int, tuple[tuple[int, ...], tuple[int, ...], float, float]] = {
    6: ((-90, 0, -90, 0), (150, 30, 120, 180), 67.0, 3.92),
    4: ((0, 90, 0, 0), (90, 90, 240, 240), 59.0, 5.19),
    7: ((90, 90, 0, 0), (0, 270, 240, 240), 48.0, 3.93),
    5: ((0, 90, 90, 0), (90, 90, 240, 330), 30.0, 4.96),
}

#: Table 8 (beta = (30, 330, 0, 300) deg): alpha_deg, a [m], d [m], theta_deg.
TABLE_8 = {
    "beta_deg": (30, 330, 0, 300),
    "alpha_deg": (90, -90, 90, 0),
    "a": (_r(2), _r(2), _r(2), _r(3) / 2),
    "d": (0.0, 1.0, -1.0, 0.5),
    "theta_deg": (0, 180, 180, 145),
}

#: Group 8 best arm and the Table 8 arm's global figures (Section 6.5.5).
TABLE_8_ARM_GLOBAL = {"W_K_pct": 75.0, "R_max": 5.5, "V_r": 560.0}

#: eq (90): J_omega of the Table 8 arm.
EQ_90_J_OMEGA = (
    (0.0, _r(2 / 3), 0.0, -_r(2 / 3)),
    (_r(3 / 4), _r(1 / 12), -_r(3 / 4), -_r(1 / 12)),
    (0.5, -0.5, -0.5, 0.5),
)

#: Table 11 (robot from eq 98): alpha_deg, a [m], d [m], theta_deg (integers / 2 decimals).
TABLE_11 = {
    "alpha_deg": (-98, -114, -66, 50, -92, -93, 0),
    "a": (0.17, 1.42, 1.42, 0.56, 1.32, 1.27, 1.0),
    "d": (0.0, 1.67, -0.69, -1.77, 2.42, -0.38, 0.95),
    "theta_deg": (0, 62, 126, -28, -172, 88, 152),
}

#: Table 13 (min robot from eq 98, columns 1,2,5,7,4,3,6).
TABLE_13 = {
    "columns": (1, 2, 5, 7, 4, 3, 6),
    "alpha_deg": (-98, -86, 92, -83, -66, -75, 0),
    "a": (0.17, 1.57, 0.50, 0.61, 1.42, 0.0, 1.0),
    "d": (0.0, -0.03, -1.07, -0.39, 0.72, 0.91, -0.001),
    "theta_deg": (0, 65, -148, -49, 109, -10, 180),
}

#: Table 18: modified anthropomorphic arm (design q of eq 125).
TABLE_18 = {
    "alpha_deg": (-90, 90, -90, 90, -90, 90, 0),
    "a": (0.0, 2.0, 0.0, 2.0, 0.0, 0.0, 0.0),
    "d": (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.1),
    "theta_deg": (0, 23, 132, 316, 307, 273, 114),
}

#: K of the modified arm at eq (125) as printed (Section 7.4.2).
MODIFIED_ARM_K = 0.3672

#: PA-10 (Table 16, Section 7.4.2): "very fault intolerant ... the fourth joint, i.e., the elbow,
#: is ... critical": K = 0 for the full 6-D task, joint 4 critical.
PA10 = {"K": 0.0, "critical_joint": 4}

#: Table 19: min robot from (98) vs the modified anthropomorphic arm; R_max [m], volumes [%].
TABLE_19 = {
    "7r_eq98_min": {"R_max": 6.0, "V_r": 99.0, "V_FT3d": 81.0, "V_6d": 49.0, "V_FT": 27.0},
    "modified_arm": {"R_max": 5.1, "V_r": 100.0, "V_FT3d": 78.0, "V_6d": 49.0, "V_FT": 10.0},
}

#: Table 12 (robot from (98), K >= 0.2): V_FT3d [m^3], V_FT6d [m^3 rad^3] per technique.
TABLE_12 = {
    "manifolds": {"V_FT3d": 2809.0, "V_FT": 8041.0},
    "gradient": {"V_FT3d": 2146.0, "V_FT": 487.0},
    "pseudoinverse": {"V_FT3d": 1653.0, "V_FT": 156.0},
}

#: Table 15 (percent; None = withheld): R_max [m] and volumes of the six arms.
TABLE_15: dict[str, dict[str, float | None]] = {
    "7r_eq98_min": {"R_max": 6.0, "V_r": 99.0, "V_FT3d": 81.0, "V_6d": 49.0, "V_FT": 27.0},
    "7r_eq98": {"R_max": 9.4, "V_r": None, "V_FT3d": None, "V_6d": None, "V_FT": None},
    "7r_eq98_max": {"R_max": None, "V_r": None, "V_FT3d": None, "V_6d": None, "V_FT": None},
    "7r_eq99_min": {"R_max": None, "V_r": None, "V_FT3d": None, "V_6d": None, "V_FT": None},
    "7r_eq99": {"R_max": 8.7, "V_r": None, "V_FT3d": None, "V_6d": None, "V_FT": None},
    "7r_eq99_max": {"R_max": None, "V_r": None, "V_FT3d": None, "V_6d": None, "V_FT": None},
}


#: Section 7.2: the two synthesis approaches (4 printed decimals).
SYNTHESIS_7R: dict[str, Any] = {
    "isotropy": {"K": 0.5196, "sigma_1": 1.5829, "sigma_6": 1.4726, "jacobian": "eq98"},
    "max-k": {"f_sigma_6": 0.5714, "sigma_1": 1.6455, "sigma_6": 1.4169, "jacobian": "eq99"},
    "bound": 0.5774,
    "isotropic_sigma": 1.5275,
}

#: Section 7.4.1: 7! = 5040 column orders; R_max [m] (one decimal) and the extreme orders.
COLUMN_ORDERS_7R: dict[str, Any] = {
    "designs": 5040,
    "eq98": {
        "min": (1, 2, 5, 7, 4, 3, 6),
        "max": (2, 7, 3, 5, 4, 1, 6),
        "R_min": 6.0,
        "R_mid": 9.4,
    },
    "eq99": {
        "min": (5, 1, 4, 6, 2, 3, 7),
        "max": (3, 5, 2, 4, 7, 1, 6),
        "R_min": None,
        "R_mid": 8.7,
    },
}

#: Section 7.4.2: the sizing (eq 113) and d7 sweep (eq 115) choices.
ANTHROPOMORPHIC: dict[str, Any] = {
    "a": 2.0,
    "sizing_d7": 1.0,
    "d7": 1.1,
    "K": 0.3672,
    "arms_sizing": 33,
    "arms_d7": 21,
}
