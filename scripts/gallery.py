"""Figure galleries of the shape core on the shared real data (issue 2), and the README picture.

    python scripts/gallery.py [--out docs]

Writes gallery_kimia_hands.png (the 11 Kimia-99 hands), gallery_mpeg7.png (two instances each
of MPEG-7 classes with limbs), readme_hand.png (one synthetic hand, larger,
with its exterior medial axis cut at a margin round the shape, and a legend) and
fig1_sampling.png (the paper's Fig. 1: gamma-samples against even and curvature-maxima sampling
of the same count), and match_kimia_hands.png / match_mpeg7_deer.png (two matches). Each
panel: contour (grey), pruned interior medial axis (blue), endings
(red dots) with their two ending tangents (red squares, dotted), gamma-samples at gamma = 1/3
(green).
"""

from __future__ import annotations

import argparse
import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import medialmark as mm
from medialmark import datasets, plot

MPEG7_CLASSES = ["bat", "beetle", "butterfly", "camel", "deer", "horse", "elephant", "lizzard"]


def fig1(shape: mm.Shape, path: Path) -> None:
    """The paper's Fig. 1: gamma-samples against even and curvature-maxima samples, same count."""
    g = shape.gamma_samples(1 / 3)
    n = len(g)
    sets = {
        f"γ-samples (γ = 1/3), n = {n}": g,
        f"even arc length, n = {n}": shape.even_samples(n),
        f"curvature maxima, n = {n}": shape.curvature_samples(n),
    }
    c = shape.contour
    fig, axes = plt.subplots(1, 3, figsize=(12, 4.6))
    for ax, (title, idx) in zip(axes, sets.items()):
        ax.plot(*np.vstack([c, c[:1]]).T, "-", color="0.6", lw=0.8)
        ax.plot(c[idx, 0], c[idx, 1], ".", color="tab:green", ms=5)
        ax.set_aspect("equal")
        ax.invert_yaxis()
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="docs")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    hand = mm.Shape.from_points(mm.synthetic.hands(1, seed=0)[0])
    fig, ax = plt.subplots(figsize=(5, 6.2))
    plot.plot_shape(hand, ax=ax, title="synthetic hand", exterior=True, legend=True)
    fig.tight_layout()
    fig.savefig(out / "readme_hand.png", dpi=110)
    plt.close(fig)

    fig1(hand, out / "fig1_sampling.png")

    if datasets.available("kimia99_rotnorm"):
        paths = datasets.kimia_paths(7)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            shapes = [mm.Shape.from_mask(p) for p in paths]
        fig = plot.plot_gallery(
            shapes, titles=[p.stem for p in paths], columns=6, save=out / "gallery_kimia_hands.png"
        )
        plt.close(fig)
    if datasets.available("mpeg7_ce1_partb"):
        paths = []
        for c in MPEG7_CLASSES:
            found = datasets.mpeg7_paths(c)
            paths += found[:2]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            shapes = [mm.Shape.from_mask(p) for p in paths]
        fig = plot.plot_gallery(
            shapes, titles=[p.stem for p in paths], columns=4, save=out / "gallery_mpeg7.png"
        )
        plt.close(fig)
    # Figures of a match (issue 3): a pair of Kimia hands and a pair of MPEG-7 shapes.
    pairs = []
    if datasets.available("kimia99_rotnorm"):
        k = datasets.kimia_paths(7)
        pairs.append(("match_kimia_hands.png", k[0], k[4]))
    if datasets.available("mpeg7_ce1_partb"):
        d = datasets.mpeg7_paths("deer")
        pairs.append(("match_mpeg7_deer.png", d[0], d[1]))
    for name, pa, pb in pairs:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            a, b = mm.Shape.from_mask(pa), mm.Shape.from_mask(pb)
        fig = plot.plot_match(
            mm.match(a, b), a, b, title=f"{pa.stem} -> {pb.stem}", save=out / name
        )
        plt.close(fig)
    print(f"wrote {out}/")


if __name__ == "__main__":
    main()
