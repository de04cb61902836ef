"""engine: robots on Pinocchio and their batched kinematics.

Owns the robot model -- Pinocchio model, tool frame, limits, design pose, task and visual
geometry; the only reader of catalog sidecars (``model``) -- and the batched FK, Jacobians,
dJ/dq, K and grad K over arrays of configurations with the one ``Task`` type (``kinematics``,
its compiled kernels in ``_batched_kinematics``). Imports design, core and the leaf utilities.
Nothing is imported at package import time.
"""
