"""Figures (matplotlib, the ``plot`` extra): shapes, matches, landmarks, modes and measures.

Every function draws into the given axes (or a new figure), returns the axes or figure, and saves
PNG or SVG when ``save`` is a path. Figures of shapes take ``y_axis``: ``"down"`` (the default)
draws image coordinates as the image shows them (masks, ``.pts`` files), ``"up"`` draws outlines
digitised with y up (Momocs outlines, TPS files) the right way up; nothing but the drawing
changes. One module per kind of figure: :mod:`.shapes`, :mod:`.match`, :mod:`.landmarks`,
:mod:`.model`.
"""

from __future__ import annotations

from ._common import Y_AXES as Y_AXES  # the CLI's --y-axis choices
from ._common import YAxis as YAxis
from ._common import _check_y_axis as _check_y_axis  # used by the report
from ._common import _pyplot as _pyplot  # re-exported: the CLI and the report fail early with it
from ._common import _set_y_axis as _set_y_axis  # used by the report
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
