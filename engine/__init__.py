"""droplet engine: NURBS surfaces, lofting, differential geometry and liquid-droplet equilibria.

Pure numpy + scipy; it never imports Blender. Sub-packages:
- ``engine.nurbs``: knot vectors, basis functions, NurbsCurve, NurbsSurface;
- ``engine.loft``: global interpolation (A9.1, A9.4) and the frozen re-loft used by solvers;
- ``engine.geometry``: normals and curvature from derivatives;
- ``engine.grids``: the report's point-cloud storage P[i][j][k] and hemisphere grids;
- ``engine.droplet``: the droplet model, energies, diagnostics and solvers.
"""
__version__ = "0.1.0"
