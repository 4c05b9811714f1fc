"""medialmark: automatic landmarks and statistical shape models of 2D shapes.

Masks or outline polygons go in; the medial axis, local feature size and gamma-samples of each
shape (Xie & Heng, MICCAI 2005, section 2), correspondences between shapes (section 3), groupwise
landmarks and a point distribution model (section 4) come out.

>>> import medialmark as mm
>>> a, b = (mm.Shape.from_points(h) for h in mm.synthetic.hands(2, seed=0))
>>> len(a.medial_axis.endings) >= 5
True
>>> m = mm.match(a, b)
>>> m.points_a.shape == m.points_b.shape
True
"""

from __future__ import annotations

from medialmark import synthetic
from medialmark._api import Landmarks, as_shape, expand_inputs, landmark, match, read_outline
from medialmark._core import (
    Correspondence,
    DegenerateShapeError,
    ImageReadError,
    InfeasibleError,
    InvalidInputError,
    MedialAxis,
    MedialmarkError,
    Shape,
    __version__,
)
from medialmark.io import read_landmarks, write_landmarks
from medialmark.model import (
    ShapeModel,
    compactness,
    generalization,
    generalized_procrustes,
    specificity,
)
from medialmark.semilandmarks import Sliding, slide_semilandmarks

__all__ = [
    "Correspondence",
    "DegenerateShapeError",
    "ImageReadError",
    "InfeasibleError",
    "InvalidInputError",
    "Landmarks",
    "MedialAxis",
    "MedialmarkError",
    "Shape",
    "ShapeModel",
    "Sliding",
    "__version__",
    "as_shape",
    "compactness",
    "expand_inputs",
    "generalization",
    "generalized_procrustes",
    "landmark",
    "match",
    "read_landmarks",
    "read_outline",
    "slide_semilandmarks",
    "specificity",
    "synthetic",
    "write_landmarks",
]
