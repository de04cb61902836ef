"""analysis: what the engine computes about an arm over its joint space or workspace.

Owns the joint-space statistics of ``ftd analyze`` (``joint_space``); the self-motion manifold
stack -- one task adapter (``tasks``), one IK projection (``ik``), the K objective
(``objective``), the lockstep tracer (``manifolds``), local maximisation (``manifold_max``), all
manifolds at many task points (``manifold_search``) and a sampling cross-check (``crosscheck``);
the planar global analysis of Table 4 (``planar_global``); the Monte Carlo workspace W_K
(``workspace``), design-family searches (``design_search``), 6-D volumes (``volumes``,
``orientations``), trajectories (``trajectory``) and the anthropomorphic sizing
(``anthropomorphic``); and the chunked, seeded execution layer (``chunked_job``, ``execution``,
``execution_dask``, ``checkpoint``). Imports engine, design, core and the leaf utilities.
Nothing is imported at package import time.
"""
