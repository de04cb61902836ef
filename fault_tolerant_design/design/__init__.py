"""design: arms as data -- from an optimal Jacobian to a DH table and a URDF file.

Owns the synthesis of optimal Jacobians (``synthesis``) and their equivalence study
(``equivalence``), planar arms and their enumeration (``planar``), the DH convention and its
forward kinematics (``dh``), the Chapter 3 DH solver (``dh_from_jacobian``), column orders by
reach (``column_orders``, ``reach``), the positioning beta family (``positioning``), the URDF
writer (``urdf``) and the catalog of the reference's designs in the top-level ``urdf/`` folder
(``catalog``). Imports core and the leaf utilities only. Nothing is imported at package import
time.
"""
