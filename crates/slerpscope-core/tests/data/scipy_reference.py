#!/usr/bin/env python3
"""Reference values of scipy's Slerp(times, rotations) and RotationSpline(times, rotations).

Writes scipy_reference.txt next to this script, read by tests/scipy.rs. Run it with a Python
that has numpy and scipy (the committed file was made with scipy 1.17.1, numpy 2.4.6):

    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install numpy scipy
    /tmp/venv/bin/python crates/slerpscope-core/tests/data/scipy_reference.py

Format, one record a line, numbers in repr (round-trip) form:
    case NAME                    a new key set
    times T0 T1 ...              its key times
    key w x y z                  a key, scalar FIRST (scipy's as_quat is scalar last)
    slerp tau w x y z            Slerp(times, rotations)(tau)
    spline tau w x y z           RotationSpline(times, rotations)(tau)
    rate tau wx wy wz            RotationSpline(...)(tau, 1)
    acc tau ax ay az             RotationSpline(...)(tau, 2)
    iterations N                 how many rate iterations scipy's loop ran
scipy's RotationSpline stops after MAX_ITER = 10 iterations whether its rates have converged
or not; for random keys or steps near pi they often have not. This script raises MAX_ITER to
200 (a class attribute) so that the references are scipy's construction converged to its own
tolerance, which is what slerpscope's spline computes (it refuses keys whose rates do not
converge); `iterations` records how many scipy then needed.
Quaternions are defined up to sign (q and -q are one rotation); the tests compare both.
"""
import os

import numpy as np
import scipy
from scipy.spatial.transform import Rotation, RotationSpline, Slerp
from scipy.spatial.transform import _rotation_spline as rs


def iterations(times, rotations):
    """The number of iterations scipy's _solve_for_angular_rates ran, by instrumenting
    solve_banded (called once per iteration)."""
    count = [0]
    orig = rs.solve_banded

    def counting(*a, **k):
        count[0] += 1
        return orig(*a, **k)

    rs.solve_banded = counting
    try:
        RotationSpline(times, rotations)
    finally:
        rs.solve_banded = orig
    return count[0]


def axis_angle(axis, angle):
    axis = np.asarray(axis, float)
    return Rotation.from_rotvec(axis / np.linalg.norm(axis) * angle)


def cases():
    rng = np.random.default_rng(20131213)
    out = []
    # Random rotations at uneven times.
    t = np.array([0.0, 0.3, 1.5, 2.0, 4.0, 4.1])
    out.append(("random", t, Rotation.from_quat(rng.normal(size=(len(t), 4)))))
    # Mild steps (the usual use), eight keys, times from exponential gaps.
    r = [Rotation.identity()]
    for _ in range(7):
        r.append(r[-1] * Rotation.from_rotvec(rng.normal(size=3) * 0.4))
    t = np.concatenate([[0.0], np.cumsum(rng.exponential(size=7) + 0.05)])
    out.append(("mild", t, Rotation.concatenate(r)))
    # Near-antipodal neighbours: steps of pi - 1e-3 (the quotient's w is about 5e-4).
    r = [Rotation.identity()]
    for ax in ([1, 0, 0], [0, 1, 0.2], [0.3, -1, 1]):
        r.append(r[-1] * axis_angle(ax, np.pi - 1e-3))
    out.append(("near-antipodal", np.array([0.0, 1.0, 1.7, 3.0]), Rotation.concatenate(r)))
    # Tiny steps, below scipy's 1e-4 switch to series.
    r = [Rotation.identity()]
    for ax in ([1, 2, 3], [-1, 0, 1], [0, 1, -1], [2, 1, 0]):
        r.append(r[-1] * axis_angle(ax, 3e-5))
    out.append(("tiny", np.array([0.0, 0.5, 0.6, 2.0, 2.2]), Rotation.concatenate(r)))
    # Two keys: the spline is the slerp.
    out.append(("two", np.array([-1.0, 2.5]), Rotation.from_quat(rng.normal(size=(2, 4)))))
    # Large times and offsets.
    t = np.array([1000.0, 1003.0, 1004.5, 1010.0])
    out.append(("offset", t, Rotation.from_quat(rng.normal(size=(4, 4)))))
    return out


def quat(r):
    q = r.as_quat()  # x, y, z, w
    return [q[3], q[0], q[1], q[2]]


def main():
    RotationSpline.MAX_ITER = 200
    lines = [f"# scipy {scipy.__version__}, numpy {np.__version__}, MAX_ITER 200; see scipy_reference.py"]
    for name, t, rots in cases():
        lines.append(f"case {name}")
        lines.append("times " + " ".join(repr(float(x)) for x in t))
        for r in rots:
            lines.append("key " + " ".join(repr(float(x)) for x in quat(r)))
        slerp = Slerp(t, rots)
        spline = RotationSpline(t, rots)
        lines.append(f"iterations {iterations(t, rots)}")
        taus = np.concatenate([np.linspace(t[0], t[-1], 23), t])
        for tau in taus:
            tau = float(tau)
            lines.append(f"slerp {tau!r} " + " ".join(repr(float(x)) for x in quat(slerp([tau])[0])))
            lines.append(f"spline {tau!r} " + " ".join(repr(float(x)) for x in quat(spline([tau])[0])))
            lines.append(f"rate {tau!r} " + " ".join(repr(float(x)) for x in spline([tau], 1)[0]))
            lines.append(f"acc {tau!r} " + " ".join(repr(float(x)) for x in spline([tau], 2)[0]))
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "scipy_reference.txt")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
