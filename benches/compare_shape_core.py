"""Shape core against the tools a user would otherwise pick, on the same inputs, in one process.

    pip install '.[bench]' && python benches/compare_shape_core.py

1. mask -> medial axis + LFS + gamma-samples (medialmark) vs ``skimage.morphology.medial_axis``
   (pixel skeleton + distance transform), on the synthetic hand rasterised at 256..1024 px.
2. boundary points -> medial axis: medialmark (``Shape.from_points``: resampling, constrained
   Delaunay, Voronoi, pruning *and* LFS) vs a scipy ``Voronoi`` medial axis of the same points with a
   shapely inside test (the usual recipe), and vs the constrained triangulation alone by Shewchuk's
   Triangle (``triangle`` on PyPI), at 2000 and 20000 boundary points.

Each timing is the median of repeated runs after one warm-up. Ratios are peer / medialmark.
"""

from __future__ import annotations

import numpy as np
from _support import hand_masks, median_seconds

import medialmark as mm


def scipy_voronoi_medial(points: np.ndarray) -> object:
    from scipy.spatial import Voronoi
    from shapely import Polygon, contains_xy

    vor = Voronoi(points)
    poly = Polygon(points)
    inside = contains_xy(poly, vor.vertices[:, 0], vor.vertices[:, 1])
    ridges = np.asarray(vor.ridge_vertices)
    ok = (ridges >= 0).all(axis=1)
    ridges = ridges[ok]
    keep = inside[ridges[:, 0]] & inside[ridges[:, 1]]
    return ridges[keep]


def triangle_cdt(points: np.ndarray) -> object:
    import triangle

    n = len(points)
    seg = np.stack([np.arange(n), (np.arange(n) + 1) % n], axis=1)
    return triangle.triangulate({"vertices": points, "segments": seg}, "p")


def circle_like(n: int) -> np.ndarray:
    hand = mm.synthetic.hands(1, seed=0)[0]
    s = mm.Shape.from_points(hand, samples=n)
    return np.asarray(s.contour)


def main() -> None:
    from skimage.morphology import medial_axis

    print("== mask -> medial axis + LFS + gamma-samples (synthetic hand)")
    print(f"{'size':>6} {'medialmark ms':>14} {'skimage ms':>11} {'ratio':>7}")
    for size in (256, 512, 1024):
        mask = hand_masks(1, size, seed=0)[0]

        def ours(mask: np.ndarray = mask) -> object:
            s = mm.Shape.from_mask(mask)
            return s.gamma_samples()

        def theirs(mask: np.ndarray = mask) -> object:
            return medial_axis(mask, return_distance=True)

        t_ours, t_sk = median_seconds(ours), median_seconds(theirs, repeat=5)
        print(f"{size:>6} {t_ours * 1e3:>14.3f} {t_sk * 1e3:>11.2f} {t_sk / t_ours:>6.1f}x")

    print("\n== boundary points -> medial axis")
    print(
        f"{'points':>7} {'medialmark ms':>14} {'scipy+shapely ms':>17} {'ratio':>7}"
        f" {'Triangle CDT ms':>16} {'ratio':>7}"
    )
    for n in (2000, 20000):
        pts = circle_like(n)

        def ours_pts(pts: np.ndarray = pts, n: int = n) -> object:
            return mm.Shape.from_points(pts, samples=n)

        t_ours = median_seconds(ours_pts)
        t_sp = median_seconds(lambda pts=pts: scipy_voronoi_medial(pts), repeat=5)
        t_tr = median_seconds(lambda pts=pts: triangle_cdt(pts), repeat=5)
        print(
            f"{n:>7} {t_ours * 1e3:>14.3f} {t_sp * 1e3:>17.2f} {t_sp / t_ours:>6.1f}x"
            f" {t_tr * 1e3:>16.2f} {t_tr / t_ours:>6.2f}x"
        )


if __name__ == "__main__":
    main()
