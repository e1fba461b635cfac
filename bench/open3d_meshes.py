"""Ball pivoting and Poisson meshes of point clouds with Open3D, for bench/fit_baselines.py.

Open3D is far too heavy for the add-on and is no dependency of the project: this script runs in a
separate throw-away environment (numpy and open3d only; never the project's .venv), e.g.

    python3 -m venv /tmp/o3d-venv && /tmp/o3d-venv/bin/python -m pip install open3d
    python -m bench fit_baselines --open3d /tmp/o3d-venv/bin/python

Usage: ``PYTHON bench/open3d_meshes.py IN.npz OUT.npz``; IN holds one (N, 3) array of drop points
per scan (substrate frame, the plane z = 0), OUT holds ``NAME/bpa_v``, ``NAME/bpa_t``,
``NAME/poisson_v``, ``NAME/poisson_t`` (vertices (V, 3), triangles (T, 3)) for each. Normals are
estimated from 20 neighbours and turned away from a point under the drop's axis (the outward side
of a drop, dimple included). Ball radii are 1, 2 and 4 times the mean neighbour spacing; Poisson's
depth is 8 and its vertices of lowest density (5 %) are trimmed, as Open3D's tutorial does.
"""
import sys

import numpy as np
import open3d as o3d


def meshes(points: np.ndarray):
    pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    pcd.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(20))
    n = np.asarray(pcd.normals)
    inside = np.array([points[:, 0].mean(), points[:, 1].mean(), 0.5 * points[:, 2].max()])
    flip = np.einsum("ij,ij->i", n, points - inside) < 0
    n[flip] *= -1
    pcd.normals = o3d.utility.Vector3dVector(n)
    spacing = float(np.mean(pcd.compute_nearest_neighbor_distance()))
    bpa = o3d.geometry.TriangleMesh.create_from_point_cloud_ball_pivoting(
        pcd, o3d.utility.DoubleVector([spacing, 2 * spacing, 4 * spacing]))
    poisson, density = o3d.geometry.TriangleMesh.create_from_point_cloud_poisson(pcd, depth=8)
    density = np.asarray(density)
    poisson.remove_vertices_by_mask(density < np.quantile(density, 0.05))
    return [(np.asarray(m.vertices), np.asarray(m.triangles)) for m in (bpa, poisson)]


def main(argv) -> int:
    src, dst = argv
    out = {}
    with np.load(src) as data:
        for name in data.files:
            (bv, bt), (pv, pt) = meshes(data[name])
            out.update({f"{name}/bpa_v": bv, f"{name}/bpa_t": bt, f"{name}/poisson_v": pv, f"{name}/poisson_t": pt})
    np.savez(dst, **out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
