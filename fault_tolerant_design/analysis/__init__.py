"""analysis: what the engine computes about an arm over its joint space or workspace.

Owns the joint-space statistics of ``ftd analyze`` (``joint_space``), the self-motion manifold
stack (``manifolds``, ``workspace_kernels``), the planar global analysis of Table 4
(``planar_global``) and the Monte Carlo fault-tolerant workspace (``workspace``). Imports engine,
design, core and the leaf utilities. Nothing is imported at package import time.
"""
