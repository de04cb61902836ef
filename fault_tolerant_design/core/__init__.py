"""core: the mathematics of a Jacobian, independent of any robot model.

Owns the named Jacobians and signed column permutations (``jacobians``), the fault-tolerance
measures K, isotropy and the failure-set semantics, with every K route (``measures``), other
local measures -- relative manipulability, user callables (``local_measures``) -- the compiled
single-failure K kernel (``_single_failure_k``, with the generated lane Jacobi ``_jacobi`` and the
Householder + QL eigensolver ``_eigh``; numba is imported only when they are used), and the
null-space tools: pseudoinverse, projector, damped least squares (``nullspace``). Imports only
the leaf utilities (``errors``, ``seeds``, ``io``). Nothing is imported at package import time.
"""
