"""viewer: arms drawn in MeshCat, live in a browser or as one offline HTML page.

Owns the scene (``scene``: layout, joint axes, highlights, camera; robots come from
``engine.model`` and poses from ``engine.kinematics``) and the MeshCat server process and
recording window (``meshcat_backend``). Imports engine, core and the leaf utilities. Nothing is
imported at package import time.
"""
