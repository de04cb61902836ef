"""analysis: what the engine computes about an arm over its joint space or workspace.

Owns, in sub-packages by concept: the self-motion manifold stack (:mod:`.selfmotion`), planar global
analysis (:mod:`.planar`), the Monte Carlo workspace ``W_K`` (:mod:`.workspace`) and the
six-dimensional volumes with trajectories (:mod:`.volumes`); beside them the joint-space
statistics of ``ftd analyze`` (:mod:`.joint_space`), design-family searches
(:mod:`.design_search`) and the anthropomorphic sizing (:mod:`.anthropomorphic`). Imports
execution, engine, design, core and the leaf utilities; nothing is imported at package import
time (each sub-package exports its names when imported).
"""
