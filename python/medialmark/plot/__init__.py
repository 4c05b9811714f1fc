"""Figures (matplotlib, the ``plot`` extra): shapes, matches, landmarks, modes and measures.

Every function draws into the given axes (or a new figure), returns the axes or figure, and saves
PNG or SVG when ``save`` is a path. Images are drawn with y pointing down, as in the image the
shape came from. One module per kind of figure: :mod:`.shapes`, :mod:`.match`, :mod:`.landmarks`,
:mod:`.model`.
"""

from __future__ import annotations

from ._common import _pyplot as _pyplot  # re-exported: the CLI and the report fail early with it
from .landmarks import _label_step as _label_step  # used by the report
from .landmarks import _landmark_panel as _landmark_panel
from .landmarks import plot_all_landmarks, plot_landmarks
from .match import plot_match
from .model import _measure_lines as _measure_lines  # used by the report
from .model import plot_measures, plot_modes
from .shapes import plot_gallery, plot_shape

__all__ = [
    "plot_all_landmarks",
    "plot_gallery",
    "plot_landmarks",
    "plot_match",
    "plot_measures",
    "plot_modes",
    "plot_shape",
]
