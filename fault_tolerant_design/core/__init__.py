"""core: the mathematics of a Jacobian, independent of any robot model.

Owns the named Jacobians and signed column permutations (``jacobians``), the fault-tolerance
measures K, isotropy and the failure-set semantics (``measures``), and the null-space tools:
pseudoinverse, projector, damped least squares (``nullspace``). Imports only the leaf utilities
(``errors``, ``seeds``, ``io``). Nothing is imported at package import time.
"""
