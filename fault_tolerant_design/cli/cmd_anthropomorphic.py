"""``ftd anthropomorphic [--configurations N] [--cloud N] [--starts N] [--seed S] [--json]``.

Section 7.4.2: size the modified anthropomorphic arm by eq 113, then sweep d7 by the eq 115
K + I null-space ascent; the PA-10 beside it.
"""

from __future__ import annotations

import argparse

from fault_tolerant_design.analysis.anthropomorphic import anthropomorphic_study

from .common import add_seed_option, emit_json, positive_int, progress_bar


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "anthropomorphic",
        help="size the modified anthropomorphic arm (eqs 113, 115; Tables 16-18)",
        description="Eq 113: mean singular value over random configurations for a in {1, 2, 3} "
        "and d7 = 0..100 %% of a (33 arms), closest to (98); then eq 115: K + I null-space ascent "
        "for d7 = 0..2 in steps of 0.1 at the chosen a; the PA-10 (Table 16) beside it.",
    )
    p.add_argument(
        "--configurations",
        type=positive_int,
        default=1_000_000,
        help="configurations of the sizing sweep (default 1000000, as the reference)",
    )
    p.add_argument(
        "--cloud", type=positive_int, default=200_000, help="cloud of the d7 sweep (default 200000)"
    )
    p.add_argument("--starts", type=positive_int, default=256, help="ascents per arm (default 256)")
    add_seed_option(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    total = args.configurations + 21
    with progress_bar(total, "sizing + d7 sweep") as advance:
        st = anthropomorphic_study(
            configurations=args.configurations,
            cloud=args.cloud,
            starts=args.starts,
            seed=args.seed,
            progress=lambda _stage, k: advance(k),
        )
    out = st.to_dict()
    if args.json:
        emit_json(out)
        return 0
    print(
        "\n".join(
            [
                f"sizing (eq 113, {out['configurations']} configurations): target sigma_ave "
                f"{out['sigma_target_eq98']:.4f} (eq 98) -> a = {out['chosen_a']:g}, "
                f"d7 = {out['chosen_sizing_d7']:g}",
                f"d7 sweep (eq 115, {out['starts']} ascents per arm): d7 = {out['chosen_d7']:g}, "
                f"K = {out['K']:.5f} at q = "
                + ", ".join(f"{x:.0f}" for x in out["q_deg"])
                + " deg",
                f"K at the printed eq 125 pose: {out['K_eq125']:.5f}",
                f"PA-10: sigma_ave {out['pa10']['sigma_mean']:.4f}, K at Fig. 36's pose "
                f"{out['pa10']['K_design']:.4f}, best K {out['pa10']['K_best']:.4f}",
            ]
        )
    )
    return 0
