"""report: ``ftd reproduce`` -- the reference's results beside the published values.

Owns what a section is (``base``), the registry of sections in report order (``sections``, with
``sections_planar_designs``, ``sections_planar``, ``sections_positioning``, ``sections_workspace``, ``sections_7r_arms``,
``sections_volumes`` and the others), rendering to Markdown/HTML/JSON (``render``), the
computations several sections share (``shared``), the run (``runner``; on worker processes:
``parallel``), the figures (``figures*``, ``plot_planar``) and the published values
(``published``: compared against, never fed into a computation). May import every layer but
``cli``. Nothing is imported at package import time.
"""
