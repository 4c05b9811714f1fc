# Hand-written stubs of the native module medialmark._core (checked by `python -m mypy.stubtest`).
from collections.abc import Callable, Mapping, Sequence
from os import PathLike
from typing import Any, final

import numpy as np
import numpy.typing as npt

__version__: str
#: The default of every keyword argument of `match_shapes` and `GroupwiseConfig`, from the Rust
#: core's `Default` impls (read-only).
DEFAULTS: Mapping[str, Any]
#: The pose consensus's rule, shared by the quality flags' turned test: ``offset`` (degrees) and
#: ``concentration`` (read-only).
CONSENSUS: Mapping[str, float]
__all__ = [
    "CONSENSUS",
    "DEFAULTS",
    "BlockContext",
    "Correspondence",
    "DegenerateShapeError",
    "GroupwiseConfig",
    "GroupwiseResult",
    "ImageReadError",
    "InfeasibleError",
    "InvalidInputError",
    "MedialAxis",
    "MedialmarkError",
    "Shape",
    "__version__",
    "_shape_from_state",
    "chi2_cost",
    "landmark_shapes",
    "linear_assignment",
    "match_block",
    "match_shapes",
    "rasterize",
    "shape_context",
    "synthetic_hands",
    "synthetic_kidneys",
    "transfer_block",
]

class MedialmarkError(Exception): ...
class InvalidInputError(MedialmarkError, ValueError): ...
class DegenerateShapeError(InvalidInputError): ...
class ImageReadError(InvalidInputError): ...
class InfeasibleError(MedialmarkError): ...

@final
class MedialAxis:
    @property
    def vertices(self) -> npt.NDArray[np.float64]: ...
    @property
    def radii(self) -> npt.NDArray[np.float64]: ...
    @property
    def edges(self) -> npt.NDArray[np.int64]: ...
    @property
    def generators(self) -> npt.NDArray[np.int64]: ...
    @property
    def endings(self) -> npt.NDArray[np.int64]: ...
    @property
    def junctions(self) -> npt.NDArray[np.int64]: ...
    @property
    def branches(self) -> list[list[int]]: ...
    @property
    def tangents(self) -> npt.NDArray[np.float64]: ...
    @property
    def tangent_indices(self) -> npt.NDArray[np.int64]: ...
    def __reduce__(self) -> tuple[Any, tuple[Shape, str]]: ...

@final
class Shape:
    @staticmethod
    def from_points(
        points: npt.ArrayLike,
        *,
        samples: int = 1024,
        smoothing: float | None = None,
        prune: float | None = None,
    ) -> Shape: ...
    @staticmethod
    def from_mask(
        mask: npt.ArrayLike | str | PathLike[str],
        *,
        threshold: float | None = None,
        label: int | None = None,
        invert: bool = False,
        samples: int = 1024,
        smoothing: float | None = None,
        prune: float | None = None,
    ) -> Shape: ...
    @property
    def contour(self) -> npt.NDArray[np.float64]: ...
    @property
    def lfs(self) -> npt.NDArray[np.float64]: ...
    @property
    def medial_axis(self) -> MedialAxis: ...
    @property
    def exterior_axis(self) -> MedialAxis: ...
    @property
    def perimeter(self) -> float: ...
    @property
    def area(self) -> float: ...
    @property
    def source(self) -> str | None: ...
    @property
    def dropped_components(self) -> list[int]: ...
    def gamma_samples(self, gamma: float = ...) -> npt.NDArray[np.int64]: ...
    def even_samples(self, n: int) -> npt.NDArray[np.int64]: ...
    def curvature_samples(self, n: int) -> npt.NDArray[np.int64]: ...
    def __len__(self) -> int: ...
    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]: ...

@final
class Correspondence:
    @property
    def method(self) -> str: ...
    @property
    def points_a(self) -> npt.NDArray[np.float64]: ...
    @property
    def points_b(self) -> npt.NDArray[np.float64]: ...
    @property
    def positions_b(self) -> npt.NDArray[np.float64]: ...
    @property
    def indices_a(self) -> npt.NDArray[np.int64]: ...
    @property
    def indices_b(self) -> npt.NDArray[np.int64]: ...
    @property
    def pairs(self) -> npt.NDArray[np.int64]: ...
    @property
    def samples_a(self) -> npt.NDArray[np.int64]: ...
    @property
    def samples_b(self) -> npt.NDArray[np.int64]: ...
    @property
    def pair_costs(self) -> npt.NDArray[np.float64]: ...
    @property
    def cost(self) -> float: ...
    @property
    def histograms_a(self) -> npt.NDArray[np.float64]: ...
    @property
    def histograms_b(self) -> npt.NDArray[np.float64]: ...
    @property
    def endings_a(self) -> npt.NDArray[np.float64]: ...
    @property
    def endings_b(self) -> npt.NDArray[np.float64]: ...
    @property
    def ending_cost(self) -> npt.NDArray[np.float64]: ...
    @property
    def ending_assignment(self) -> npt.NDArray[np.int64]: ...
    @property
    def ending_matches(self) -> npt.NDArray[np.int64]: ...
    @property
    def anchors(self) -> npt.NDArray[np.int64]: ...
    @property
    def segments(self) -> npt.NDArray[np.int64]: ...
    @property
    def pair_segments(self) -> npt.NDArray[np.int64]: ...
    @property
    def fallback(self) -> bool: ...
    @property
    def rotation(self) -> float: ...
    @property
    def reflected(self) -> bool: ...
    @property
    def pose_margin(self) -> float | None: ...
    @property
    def mirror_margin(self) -> float | None: ...
    @property
    def energy(self) -> float | None: ...
    def __len__(self) -> int: ...
    def __reduce__(self) -> tuple[Any, tuple[Shape, Shape]]: ...

def match_shapes(
    a: Shape,
    b: Shape,
    *,
    gamma: float = ...,
    method: str = ...,
    samples: int | None = None,
    dummy_cost: float = ...,
    radial_bins: int = ...,
    angular_bins: int = ...,
    r_inner: float = ...,
    r_outer: float = ...,
    rotation_invariant: bool = ...,
    pose: str = ...,
    reflection: bool = ...,
    density: int = ...,
    regularization: float = ...,
    refine: bool = ...,
    pose_candidates: int = ...,
    mirror_check: bool = ...,
) -> Correspondence: ...

@final
class GroupwiseConfig:
    def __new__(
        cls,
        *,
        gamma: float = ...,
        method: str = ...,
        samples: int | None = None,
        unmatched: str = ...,
        dummy_cost: float = ...,
        radial_bins: int = ...,
        angular_bins: int = ...,
        r_inner: float = ...,
        r_outer: float = ...,
        rotation_invariant: bool = ...,
        pose: str = ...,
        reflection: bool = ...,
        regularization: float = ...,
        refine: bool = ...,
        pose_candidates: int = ...,
        consensus: bool = ...,
        density: int = ...,
        reference: str = ...,
        candidates: int = ...,
        rounds: int = ...,
        seed: int = ...,
        block_size: int = ...,
    ) -> GroupwiseConfig: ...
    def __reduce__(self) -> tuple[Any, tuple[()]]: ...

@final
class GroupwiseResult:
    @property
    def points(self) -> npt.NDArray[np.float64]: ...
    @property
    def matched(self) -> npt.NDArray[np.bool_]: ...
    @property
    def reference(self) -> int: ...
    @property
    def reference_samples(self) -> npt.NDArray[np.int64]: ...
    @property
    def cost_rows(self) -> npt.NDArray[np.int64]: ...
    @property
    def costs(self) -> npt.NDArray[np.float64]: ...
    @property
    def pair_counts(self) -> npt.NDArray[np.int64]: ...
    @property
    def fallback(self) -> npt.NDArray[np.bool_]: ...
    @property
    def transfer_costs(self) -> npt.NDArray[np.float64]: ...
    @property
    def rotations(self) -> npt.NDArray[np.float64]: ...
    @property
    def reflected(self) -> npt.NDArray[np.bool_]: ...
    @property
    def pose_margins(self) -> npt.NDArray[np.float64]: ...
    @property
    def energies(self) -> npt.NDArray[np.float64]: ...
    @property
    def mirror_margins(self) -> npt.NDArray[np.float64]: ...
    @property
    def consensus_ratios(self) -> npt.NDArray[np.float64]: ...

@final
class BlockContext:
    def advance(self, n: int) -> None: ...
    def cancelled(self) -> bool: ...

def landmark_shapes(
    shapes: Sequence[Shape],
    config: GroupwiseConfig,
    *,
    runner: Callable[[str, list[Any], int | None, BlockContext], list[Any]] | None = None,
    progress: Callable[[int, int], Any] | None = None,
) -> GroupwiseResult: ...
def match_block(
    config: GroupwiseConfig,
    samples: int | None,
    row_shapes: Sequence[Shape],
    rows: Sequence[int],
    col_shapes: Sequence[Shape],
    cols: Sequence[int],
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.int64]]: ...
def transfer_block(
    config: GroupwiseConfig,
    samples: int | None,
    reference_shape: Shape,
    reference: int,
    target_shapes: Sequence[Shape],
    targets: Sequence[int],
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.bool_], npt.NDArray[np.float64]]: ...
def _shape_from_state(
    contour: npt.ArrayLike,
    perimeter: float,
    area: float,
    prune: float,
    protrusion: float,
    dropped: list[int],
    holes_filled: int,
    source: str | None,
) -> Shape: ...
def linear_assignment(
    cost: npt.ArrayLike,
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64], float]: ...
def shape_context(
    points: npt.ArrayLike,
    queries: npt.ArrayLike | None = None,
    query_angles: npt.ArrayLike | None = None,
    *,
    radial_bins: int = ...,
    angular_bins: int = ...,
    r_inner: float = ...,
    r_outer: float = ...,
    rotation_invariant: bool = ...,
) -> npt.NDArray[np.float64]: ...
def chi2_cost(a: npt.ArrayLike, b: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
def synthetic_hands(count: int, seed: int) -> list[npt.NDArray[np.float64]]: ...
def synthetic_kidneys(count: int, seed: int) -> list[npt.NDArray[np.float64]]: ...
def rasterize(polygon: npt.ArrayLike, width: int, height: int) -> npt.NDArray[np.bool_]: ...
