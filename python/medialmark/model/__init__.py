"""Point distribution models and the Davies et al. model-quality measures.

A point distribution model (PDM; Cootes, Taylor, Cooper & Graham, "Active shape models - their
training and application", CVIU 61(1), 1995) is built in three steps:

1. the landmark sets are aligned by generalized Procrustes analysis
   (:func:`generalized_procrustes`),
2. the aligned shapes are flattened to vectors ``x = (x_0, y_0, x_1, y_1, ...)`` of length ``2L``,
3. principal component analysis of those vectors gives the mean shape, the modes ``P`` and their
   variances ``lambda``; a shape is then ``x = mean + P b``.

The quality of a model, and hence of the correspondences it was built from, is measured as in
Davies, Twining, Cootes, Waterton & Taylor, "A minimum description length approach to statistical
shape modeling", IEEE Trans. Med. Imaging 21(5), 2002: :func:`compactness`,
:func:`generalization` and :func:`specificity`, each as a function of the number of modes ``M``
and each with its standard error.

Distances
---------
All shape-to-shape distances in this module are the *mean point-to-point Euclidean distance*
in the aligned (model) frame::

    d(x, y) = (1 / L) * sum_i |x_i - y_i|

where ``x_i, y_i`` are the 2-D positions of landmark ``i``. With ``scale=True`` the model frame has
the mean shape at unit centroid size, so distances are fractions of the mean shape's size.
(Davies et al. use the squared Euclidean norm of the whole ``2L`` vector; the mean point-to-point
distance is the more common choice in later work and is in the units of the coordinates.)

Arrays use ``(S, L, 2)`` for ``S`` shapes of ``L`` landmarks with ``(x, y)`` coordinates.

Submodules: :mod:`~medialmark.model.procrustes` (alignment), :mod:`~medialmark.model.pca`
(:class:`ShapeModel`) and :mod:`~medialmark.model.measures` (the Davies et al. measures); every
name is importable from here.
"""

from __future__ import annotations

from medialmark.model.measures import compactness, generalization, specificity
from medialmark.model.pca import ShapeModel
from medialmark.model.procrustes import FloatArray as FloatArray  # model.py's type alias
from medialmark.model.procrustes import (
    SimilarityTransforms,
    align_similarity,
    generalized_procrustes,
    mean_point_distance,
    unreflect,
)

__all__ = [
    "ShapeModel",
    "SimilarityTransforms",
    "align_similarity",
    "compactness",
    "generalization",
    "generalized_procrustes",
    "mean_point_distance",
    "specificity",
    "unreflect",
]
