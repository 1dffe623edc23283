"""Type stubs of slerpscope (the extension module slerpscope._slerpscope)."""

import os
from typing import Any, Literal, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
MAX_SAMPLES: int
"""The most samples one request may give: (K−1)·samples + 1 ≤ MAX_SAMPLES."""
SPACES: list[str]
"""The spaces, as `Space` lists them."""
METHODS: list[str]
"""The methods, as `Method` lists them."""
VARIANTS: list[str]
"""The variants, as `Variant` lists them."""
METRICS: list[str]
"""The metrics of `velocity`, as `Metric` lists them."""

Space = Literal["quaternion", "sphere", "split", "hyperbolic", "lorentzian"]
Method = Literal["slerp", "squad", "bezier", "spline", "lerp"]
Variant = Literal["definition", "sine", "gram-schmidt", "de-moivre", "fast-de-moivre"]
Metric = Literal["minkowski", "euclidean", "intrinsic"]
Keys = Union[npt.ArrayLike, Sequence[Sequence[float]]]
Scene = Union[str, Mapping[str, Any]]

def sample(
    space: Space,
    method: Method,
    keys: Keys,
    samples: int = 64,
    variant: Variant = "de-moivre",
    reparam: bool = False,
    times: Optional[npt.ArrayLike] = None,
    at: Optional[npt.ArrayLike] = None,
    normalize: bool = False,
) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Sample the curve of `method` through `keys` in `space`, as `slerpscope sample` does.

    Returns ``(t, points)``: `t` of shape (M,) and `points` of shape (M, 4) (quaternion,
    split: w, x, y, z) or (M, 3) (sphere, hyperbolic, lorentzian: x, y, z; x timelike in
    Minkowski space). Without `at`, M = (K−1)·samples + 1 at t = i + k/samples (with
    `reparam`, the samples shared among the segments in proportion to their angles).

    `times` (one per key, finite, strictly increasing; every method) gives the keys times,
    and `t` is returned in time units: segment i runs from times[i] to times[i+1], at
    constant speed for "slerp" (scipy's ``Slerp``); "squad" weighs its inner points by the
    intervals (C¹ in time); "spline" is the C² spline through the keys at their times
    (scipy's ``RotationSpline``); "bezier" and "lerp" run each segment over its interval. `at` (any
    shape) evaluates the curve at those parameters instead: global parameters in [0, K−1],
    or times in [times[0], times[-1]] with `times`; `points` then has shape
    ``at.shape + (dim,)`` and `samples`/`reparam` are not used. `normalize` projects keys
    onto the quadric by scaling instead of refusing them.

    Raises ValueError with the command line's one-line message (unknown names, keys off
    the quadric, pairs no curve joins, sample counts, a sample that is not a valid point
    in f64, an `at` value outside the range or not finite, bad `times`); TypeError for keys
    that are not sequences of numbers.
    """

def velocity(
    space: Space,
    method: Method,
    keys: Keys,
    samples: int = 64,
    variant: Variant = "de-moivre",
    reparam: bool = False,
    metric: Optional[Metric] = None,
    normalize: bool = False,
    times: Optional[npt.ArrayLike] = None,
) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """The approximate angular velocity V(q_i) = (d(q_i, q_{i−1}) + d(q_i, q_{i+1}))/2 of the
    sampled curve (thesis 2.1, 3.2; one-sided at the ends), as `slerpscope velocity` prints it:
    the step per sample, not divided by the step in t.

    Returns ``(t, speed)``, both of shape (M,). `metric`: "minkowski" (the chord in the
    space's own norm √|⟨Δ,Δ⟩|, as the thesis; the default on split, hyperbolic, lorentzian),
    "euclidean" (coordinate norm; the default on quaternion, sphere, where the two agree) or
    "intrinsic" (geodesic angle or rapidity). `times` as for `sample` (`t` is then in key
    time). Arguments and errors otherwise as `sample`.
    """

def slerp(
    q0: npt.ArrayLike,
    q1: npt.ArrayLike,
    t: npt.ArrayLike,
) -> npt.NDArray[np.float64]:
    """Slerp of rotations q0 (q0⁻¹ q1)^t (thesis 2.9) along the shortest arc.

    QUATERNIONS ARE SCALAR-FIRST: q0, q1 and the result are [w, x, y, z] (scipy's
    ``Rotation.as_quat()`` is [x, y, z, w]). Any finite non-zero q0, q1 is scaled onto the
    unit sphere. `t`: a number or an array of any shape; outside [0, 1] it extrapolates.
    Returns shape ``t.shape + (4,)``; `linspace(0, 1, n + 1)` runs on the dense kernels.

    Raises ValueError for a zero or non-finite quaternion or a non-finite t.
    """

def render(
    scene: Scene, size: Optional[Sequence[int]] = None
) -> npt.NDArray[np.uint8]:
    """Render a scene (TOML text or a dict of the same shape) on the GPU, as
    `slerpscope render` does; returns an (h, w, 4) uint8 RGBA array. `size=(w, h)`
    overrides the scene's size (a plot under the scene adds its height). The GPU device is
    made on the first call and kept for the process (`SLERPSCOPE_GPU=vulkan|gl`). Raises ValueError with the command line's message for a
    scene that does not parse or validate, a size beyond the limits or a GPU error;
    TypeError for a scene that is neither str nor dict.
    """

def render_png(
    scene: Scene,
    path: Union[str, "os.PathLike[str]"],
    size: Optional[Sequence[int]] = None,
) -> None:
    """Render as `render` and write a PNG to `path` (ending in .png), all or nothing.
    Raises ValueError as `render`, and for a path that is not .png or cannot be written.
    """
