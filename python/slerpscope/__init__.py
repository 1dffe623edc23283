"""slerpscope: slerp and squad on unit quaternions and the sphere, and their Minkowski
counterparts MSlerp and MSquad on split quaternions, the hyperbolic sphere H₀² and the
de Sitter sphere S₁², after the thesis "Kuaterniyonlar ve İnterpolasyonlar" (Ankara
University, 2013); equation numbers such as (2.18) are the thesis's.

Functions (numpy arrays in and out; every number returned has passed the same checks as
the command line's output):

- ``sample(space, method, keys, samples=64, ...)`` -> ``(t, points)``
- ``velocity(space, method, keys, samples=64, ...)`` -> ``(t, speed)``

The names they take are ``SPACES``, ``METHODS`` (slerp, squad, bezier, spline, lerp),
``VARIANTS`` and ``METRICS``.
- ``slerp(q0, q1, t)`` -> points of shape ``t.shape + (4,)``, quaternions **[w, x, y, z]**
- ``render(scene, size=None)`` -> ``(h, w, 4)`` uint8 RGBA
- ``render_png(scene, path, size=None)``

Coordinates are those of the command line: w, x, y, z for "quaternion" and "split";
x, y, z for "sphere", "hyperbolic" and "lorentzian" (in Minkowski space x is timelike).
Errors raise ``ValueError`` with the line the command line prints after ``error: ``.
"""

from ._slerpscope import (
    MAX_SAMPLES,
    METHODS,
    METRICS,
    SPACES,
    VARIANTS,
    render,
    render_png,
    sample,
    slerp,
    velocity,
)

__all__ = [
    "sample",
    "velocity",
    "slerp",
    "render",
    "render_png",
    "MAX_SAMPLES",
    "SPACES",
    "METHODS",
    "VARIANTS",
    "METRICS",
]
__version__ = "0.1.0"
