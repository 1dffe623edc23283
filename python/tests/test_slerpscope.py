"""Tests of the Python package against independent models: scipy's Slerp, numpy forms of
the quadrics, closed-form angles, and the command line's own messages."""

import os
import shutil
import struct
import subprocess
import zlib
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, RotationSpline, Slerp

import slerpscope

REPO = Path(__file__).resolve().parents[2]
RNG = np.random.default_rng(20131)


@pytest.fixture(autouse=True)
def _seeded():
    """Each test draws the same numbers whatever runs before it."""
    global RNG
    RNG = np.random.default_rng(20131)


def wxyz_to_xyzw(q):
    return np.asarray(q)[..., [1, 2, 3, 0]]


def same_rotation(a, b):
    """Quaternions [w,x,y,z] (…, 4) against scipy's: equal up to the sign of each."""
    sign = np.where(np.sum(a * b, axis=-1, keepdims=True) < 0, -1.0, 1.0)
    return np.max(np.abs(a - sign * b))


def random_rotations(k):
    q = RNG.normal(size=(k, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


# --- quaternion slerp against scipy ------------------------------------------------------


def test_sample_quaternion_slerp_matches_scipy():
    keys = random_rotations(5)
    t, pts = slerpscope.sample("quaternion", "slerp", keys, samples=16)
    assert t.shape == (4 * 16 + 1,) and pts.shape == (4 * 16 + 1, 4)
    assert np.array_equal(t[::16], np.arange(5.0))
    want = Slerp(np.arange(5.0), Rotation.from_quat(wxyz_to_xyzw(keys)))(t).as_quat()
    assert same_rotation(pts, want[:, [3, 0, 1, 2]]) < 1e-12


def test_sample_with_uneven_times_matches_scipy():
    keys = random_rotations(4)
    times = np.array([0.0, 0.3, 1.7, 2.0])
    spline = Slerp(times, Rotation.from_quat(wxyz_to_xyzw(keys)))
    t, pts = slerpscope.sample("quaternion", "slerp", keys, samples=10, times=times)
    assert t[0] == 0.0 and t[-1] == 2.0 and np.all(np.diff(t) > 0)
    assert np.array_equal(t[::10], times)
    assert same_rotation(pts, spline(t).as_quat()[:, [3, 0, 1, 2]]) < 1e-12
    # at, in time units, in any order and shape
    at = RNG.uniform(0.0, 2.0, size=(3, 5))
    at[0, 0], at[2, 4] = 2.0, 0.3
    t2, p2 = slerpscope.sample("quaternion", "slerp", keys, times=times, at=at)
    assert t2.shape == (3, 5) and p2.shape == (3, 5, 4)
    assert np.array_equal(t2, at)
    want = spline(at.ravel()).as_quat()[:, [3, 0, 1, 2]].reshape(3, 5, 4)
    assert same_rotation(p2, want) < 1e-12


def test_spline_with_uneven_times_matches_scipy_rotation_spline(monkeypatch):
    # scipy stops its rate iteration after 10 steps, converged or not (random keys often are
    # not); slerpscope iterates to convergence, so scipy is let converge too
    monkeypatch.setattr(RotationSpline, "MAX_ITER", 200)
    keys = random_rotations(6)
    times = np.array([0.0, 0.3, 1.7, 2.0, 3.5, 3.6])
    spline = RotationSpline(times, Rotation.from_quat(wxyz_to_xyzw(keys)))
    t, pts = slerpscope.sample("quaternion", "spline", keys, samples=12, times=times)
    assert np.array_equal(t[::12], times)
    assert same_rotation(pts, spline(t).as_quat()[:, [3, 0, 1, 2]]) < 1e-9
    at = RNG.uniform(0.0, 3.6, size=7)
    t2, p2 = slerpscope.sample("quaternion", "spline", keys, times=times, at=at)
    assert np.array_equal(t2, at)
    assert same_rotation(p2, spline(at).as_quat()[:, [3, 0, 1, 2]]) < 1e-9


def test_times_work_with_every_method():
    for space, keys in CASES.items():
        times = np.cumsum(np.linspace(0.2, 1.0, len(keys))) - 0.2
        for method in ("slerp", "squad", "bezier", "spline"):
            if method == "bezier" and space in ("quaternion", "split"):
                # not defined on the groups: refused in the command line's words
                with pytest.raises(ValueError, match="works on the surfaces"):
                    slerpscope.sample(space, method, keys, samples=4, times=times)
                continue
            t, pts = slerpscope.sample(space, method, keys, samples=4, times=times)
            assert np.array_equal(t[::4], times), (space, method)
            t2, _ = slerpscope.velocity(space, method, keys, samples=4, times=times)
            assert np.array_equal(t2, t)


def test_slerp_of_any_shape_matches_scipy():
    q0, q1 = random_rotations(2)
    spline = Slerp([0.0, 1.0], Rotation.from_quat(wxyz_to_xyzw([q0, q1])))
    t = RNG.uniform(size=(3, 4))
    out = slerpscope.slerp(q0, q1, t)
    assert out.shape == (3, 4, 4) and out.dtype == np.float64
    want = spline(t.ravel()).as_quat()[:, [3, 0, 1, 2]].reshape(3, 4, 4)
    assert same_rotation(out, want) < 1e-12
    # the grid linspace(0, 1, n + 1) runs on the dense kernels: the same points
    grid = np.linspace(0.0, 1.0, 1001)
    dense = slerpscope.slerp(q0, q1, grid)
    assert same_rotation(dense, spline(grid).as_quat()[:, [3, 0, 1, 2]]) < 1e-12
    assert same_rotation(dense[0], q0) < 1e-15 and same_rotation(dense[-1], q1) < 1e-15
    # a scalar t gives one quaternion; lists are accepted
    assert slerpscope.slerp(list(q0), tuple(q1), 0.5).shape == (4,)
    assert np.allclose(slerpscope.slerp(q0, q1, [0.5]), dense[500], atol=1e-15)


def test_slerp_takes_the_shortest_arc_and_scales_its_inputs():
    a = np.array([1.0, 0.0, 0.0, 0.0])
    b = np.array([np.cos(0.5), 0.0, 0.0, np.sin(0.5)])
    m = slerpscope.slerp(a, -b, 0.5)
    assert same_rotation(m, np.array([np.cos(0.25), 0, 0, np.sin(0.25)])) < 1e-15
    assert np.allclose(slerpscope.slerp(3 * a, 0.5 * b, 0.5), slerpscope.slerp(a, b, 0.5), atol=1e-15)
    far = slerpscope.slerp(a, b, np.array([-1e6, 1e6]))
    assert np.all(np.isfinite(far)) and np.allclose(np.linalg.norm(far, axis=-1), 1.0)


# --- every space: the samples lie on their quadric ----------------------------------------

R = 0.8
CASES = {
    "quaternion": [[1, 0, 0, 0], [0, 1, 0, 0], [-0.5, 0.5, 0.5, 0.5], [0.5, 0.5, -0.5, 0.5]],
    "sphere": [[1, 0, 0], [0, 1, 0], [0, 0.6, 0.8], [0.6, 0, 0.8]],
    "split": [
        [1, 0, 0, 0],
        [np.cosh(R), 0, np.sinh(R), 0],
        [np.cos(R), np.sin(R), 0, 0],
        [np.cosh(2 * R), 0, 0, np.sinh(2 * R)],
    ],
    "hyperbolic": [
        [1, 0, 0],
        [np.cosh(R), np.sinh(R), 0],
        [np.cosh(2 * R), 0, np.sinh(2 * R)],
        [np.cosh(R), -np.sinh(R), 0],
    ],
    "lorentzian": [[0, 0, 1], [np.sinh(R), 0, np.cosh(R)], [0, 1, 0], [0.5, 0.5, 1]],
}
SIGNATURE = {
    "quaternion": ([1, 1, 1, 1], 1),
    "sphere": ([1, 1, 1], 1),
    "split": ([1, 1, -1, -1], 1),
    "hyperbolic": ([-1, 1, 1], -1),
    "lorentzian": ([-1, 1, 1], 1),
}


def methods_of(space):
    both = ["slerp", "squad", "lerp"]
    return both + ["bezier"] if space in ("sphere", "hyperbolic", "lorentzian") else both


@pytest.mark.parametrize("space", list(CASES))
def test_samples_lie_on_the_quadric(space):
    sig, kappa = SIGNATURE[space]
    for method in methods_of(space):
        keys = CASES[space]
        if method == "bezier" and space == "lorentzian":
            keys = [[0, 1, 0], [0.5, 0.6, 1], [-0.3, -0.2, 1.1], [0.2, -1, 0.2]]
        # every case is a curve the core draws: a refusal fails the test
        t, pts = slerpscope.sample(space, method, keys, samples=32, normalize=True)
        assert pts.shape == (3 * 32 + 1, len(sig))
        assert np.all(np.isfinite(pts))
        form = np.sum(np.asarray(sig) * pts * pts, axis=1)
        scale = np.sum(pts * pts, axis=1)
        assert np.max(np.abs(form - kappa) / scale) < 1e-12, (space, method)
        if space == "hyperbolic":
            assert np.all(pts[:, 0] > 0)


@pytest.mark.parametrize("space", list(CASES))
def test_squad_passes_through_the_keys(space):
    keys = np.asarray(CASES[space], dtype=float)
    n = 8
    t, pts = slerpscope.sample(space, "squad", keys, samples=n, normalize=True)
    at_keys = pts[::n]
    _, exact = slerpscope.sample(space, "squad", keys, at=np.arange(len(keys)), normalize=True)
    assert np.array_equal(at_keys, exact)
    # the keys themselves (on their quadrics to an ulp here), up to the sign the group spaces
    # fix along the chain
    sign = np.where(np.sum(at_keys * keys, axis=1) < 0, -1.0, 1.0)[:, None]
    rel = np.abs(at_keys - sign * keys) / np.max(np.abs(keys), axis=1, keepdims=True)
    assert np.max(rel) < 1e-15


# --- velocity ----------------------------------------------------------------------------


def test_slerp_velocity_is_constant_and_the_closed_form():
    theta = 1.2
    keys = [[1, 0, 0], [np.cos(theta), np.sin(theta), 0]]
    n = 50
    t, v = slerpscope.velocity("sphere", "slerp", keys, samples=n)
    assert t.shape == v.shape == (n + 1,)
    assert np.allclose(v, 2 * np.sin(theta / (2 * n)), rtol=0, atol=1e-14)
    _, vi = slerpscope.velocity("sphere", "slerp", keys, samples=n, metric="intrinsic")
    assert np.allclose(vi, theta / n, rtol=0, atol=1e-14)
    # quaternions: the angle on S³ between samples is half the rotation angle per step
    q1 = [np.cos(theta / 2), 0, np.sin(theta / 2), 0]
    _, vq = slerpscope.velocity("quaternion", "slerp", [[1, 0, 0, 0], q1], samples=n, metric="intrinsic")
    assert np.allclose(vq, theta / (2 * n), rtol=0, atol=1e-14)


def test_mslerp_velocity_defaults_to_the_lorentz_norm():
    # Teorem 3.1.5: constant steps 2 sinh(φ/2N) in the space's own norm, the default there
    phi, n = 2.0, 16
    keys = [[1, 0, 0], [np.cosh(phi), np.sinh(phi), 0]]
    _, v = slerpscope.velocity("hyperbolic", "slerp", keys, samples=n)
    assert np.allclose(v, 2 * np.sinh(phi / (2 * n)), rtol=1e-13, atol=0)
    _, vm = slerpscope.velocity("hyperbolic", "slerp", keys, samples=n, metric="minkowski")
    assert np.array_equal(v, vm)
    _, ve = slerpscope.velocity("hyperbolic", "slerp", keys, samples=n, metric="euclidean")
    assert ve.max() / ve.min() > 2


def test_velocity_jumps_at_keys_unless_reparametrised():
    keys = [[1, 0, 0], [0, 1, 0], [0, 0.6, 0.8]]
    _, v = slerpscope.velocity("sphere", "slerp", keys, samples=8, metric="intrinsic")
    assert not np.allclose(v, v[0])
    _, vr = slerpscope.velocity("sphere", "slerp", keys, samples=8, metric="intrinsic", reparam=True)
    assert np.ptp(vr) < np.ptp(v) / 5


# --- errors: the command line's words ----------------------------------------------------


def cli_binary():
    env = os.environ.get("SLERPSCOPE_CLI")
    if env:  # CI names the binary it built: it must be there
        assert os.access(env, os.X_OK), f"SLERPSCOPE_CLI={env} is not an executable"
        return env
    for c in [
        str(REPO / "target" / p / "slerpscope") for p in ("debug", "release")
    ]:
        if c and os.access(c, os.X_OK):
            return c
    return shutil.which("slerpscope")


def cli_error(args, fallback):
    """The line the CLI prints after `error: ` (or the literal, when no CLI is built)."""
    exe = cli_binary()
    if exe is None:
        return fallback
    r = subprocess.run([exe, *args], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and r.stdout == ""
    line = r.stderr.strip()
    assert line.startswith("error: ")
    return line[len("error: "):]


@pytest.mark.parametrize(
    "kwargs, args, literal",
    [
        (
            dict(keys=[[1, 0, 0], [0, 2, 0]]),
            ["--key", "1,0,0", "--key", "0,2,0"],
            "key 1 (0,2,0) is not a point of the unit sphere S²: x²+y²+z² = 4, expected 1 "
            "(pass --normalize to project keys onto the quadric)",
        ),
        (
            dict(keys=[[1, 0, 0], [0, 1]]),
            ["--key", "1,0,0", "--key", "0,1"],
            "key 1 (0,1) has 2 coordinates; sphere keys have 3 (x,y,z)",
        ),
        (
            dict(keys=[[1, 0, 0], [0, float("nan"), 1]]),
            ["--key", "1,0,0", "--key", "0,nan,1"],
            None,
        ),
        (
            dict(keys=[[1, 0, 0], [-1, 0, 0]]),
            ["--key", "1,0,0", "--key", "-1,0,0"],
            None,
        ),
        (
            dict(keys=[[1, 0, 0], [0, 1, 0]], samples=0),
            ["--key", "1,0,0", "--key", "0,1,0", "--samples", "0"],
            "--samples is 0; each segment needs at least one sample",
        ),
        (
            dict(keys=[[1, 0, 0], [0, 1, 0]], samples=4_000_000_000),
            ["--key", "1,0,0", "--key", "0,1,0", "--samples", "4000000000"],
            "--samples 4000000000 with 1 segment asks for 4000000001 samples; at most 1000000000 are allowed",
        ),
    ],
)
def test_errors_are_the_command_lines_lines(kwargs, args, literal):
    with pytest.raises(ValueError) as e:
        slerpscope.sample("sphere", "slerp", **kwargs)
    msg = str(e.value)
    assert "\n" not in msg
    want = cli_error(["sample", "--space", "sphere", "--method", "slerp", *args], literal)
    if want is not None:
        assert msg == want
    else:
        assert msg.startswith("key") or msg.startswith("keys")


def test_errors_of_the_python_arguments():
    sphere = [[1, 0, 0], [0, 1, 0]]
    with pytest.raises(ValueError, match=r"^unknown space 'euclid'; expected one of quaternion"):
        slerpscope.sample("euclid", "slerp", sphere)
    with pytest.raises(ValueError, match=r"^1 key given; a curve needs at least two$"):
        slerpscope.sample("sphere", "slerp", sphere[:1])
    with pytest.raises(ValueError, match=r"^--method bezier works on the surfaces"):
        slerpscope.sample("quaternion", "bezier", CASES["quaternion"])
    with pytest.raises(TypeError, match="keys must be a sequence"):
        slerpscope.sample("sphere", "slerp", "1,0,0")
    with pytest.raises(TypeError, match=r"key 1: coordinate 2 \('x'\) is not a number"):
        slerpscope.sample("sphere", "slerp", [[1, 0, 0], [0, 1, "x"]])
    with pytest.raises(ValueError, match=r"^at\[1\] = 1.5 is outside the curve's parameters \[0, 1\]$"):
        slerpscope.sample("sphere", "slerp", sphere, at=[0.5, 1.5])
    with pytest.raises(ValueError, match=r"^at\[0\] = NaN is not finite$"):
        slerpscope.sample("sphere", "slerp", sphere, at=[np.nan])
    with pytest.raises(ValueError, match=r"^at\[1, 0\] = -0.5 is outside the curve's parameters \[0, 1\]$"):
        slerpscope.sample("sphere", "slerp", sphere, at=[[0, 1], [-0.5, 0]])
    with pytest.raises(ValueError, match=r"^times has 3 values for 2 keys"):
        slerpscope.sample("sphere", "slerp", sphere, times=[0, 1, 2])
    with pytest.raises(ValueError, match=r"^times\[1\] = 0 is not after times\[0\] = 0"):
        slerpscope.sample("sphere", "slerp", sphere, times=[0, 0])
    with pytest.raises(ValueError, match=r"^times\[1\] = inf is not finite$"):
        slerpscope.sample("sphere", "slerp", sphere, times=[0, np.inf])
    with pytest.raises(ValueError, match=r"^at\[0\] = 3 is outside the key times \[1, 2\]$"):
        slerpscope.sample("sphere", "slerp", sphere, times=[1, 2], at=[3])
    with pytest.raises(ValueError, match=r"^--samples -1 is negative"):
        slerpscope.sample("sphere", "slerp", sphere, samples=-1)
    with pytest.raises(ValueError, match=r"^unknown metric 'l2'"):
        slerpscope.velocity("sphere", "slerp", sphere, metric="l2")
    with pytest.raises(ValueError, match=r"^key 0 \(0,0,0,0\)"):
        slerpscope.slerp([0, 0, 0, 0], [1, 0, 0, 0], 0.5)
    with pytest.raises(ValueError, match=r"^t\[2\] = inf is not finite$"):
        slerpscope.slerp([1, 0, 0, 0], [0, 1, 0, 0], [0, 0.5, np.inf])
    with pytest.raises(ValueError, match=r"^t = NaN is not finite$"):
        slerpscope.slerp([1, 0, 0, 0], [0, 1, 0, 0], np.nan)


def test_keys_off_the_quadric_are_projected_with_normalize():
    t, pts = slerpscope.sample("sphere", "slerp", [[2, 0, 0], [0, 0.5, 0]], samples=2, normalize=True)
    assert np.allclose(pts, [[1, 0, 0], [np.sqrt(0.5), np.sqrt(0.5), 0], [0, 1, 0]], atol=1e-15)


# --- pictures ----------------------------------------------------------------------------

SCENE = {
    "title": "slerp on S²",
    "surface": [{"kind": "sphere"}],
    "curve": [{"space": "sphere", "method": "squad", "keys": CASES["sphere"], "label": "squad"}],
}


def png_pixels(data):
    """Decodes an 8-bit RGBA PNG (every filter type) with zlib and numpy."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, width = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos : pos + 4])
        kind, body = data[pos + 4 : pos + 8], data[pos + 8 : pos + 8 + length]
        assert zlib.crc32(kind + body) == struct.unpack(">I", data[pos + 8 + length : pos + 12 + length])[0]
        if kind == b"IHDR":
            width, height, depth, color = struct.unpack(">IIBB", body[:10])
            assert (depth, color) == (8, 6)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = np.frombuffer(zlib.decompress(idat), dtype=np.uint8).reshape(height, 1 + 4 * width)
    out = np.zeros((height, 4 * width), dtype=np.int32)
    for y in range(height):
        f, line = raw[y, 0], raw[y, 1:].astype(np.int32)
        prev = out[y - 1] if y else np.zeros(4 * width, dtype=np.int32)
        if f in (0, 2):
            out[y] = (line + (prev if f == 2 else 0)) % 256
            continue
        row = np.zeros(4 * width, dtype=np.int32)
        for i in range(4 * width):
            a = row[i - 4] if i >= 4 else 0
            b, c = prev[i], (prev[i - 4] if i >= 4 else 0)
            if f == 1:
                pred = a
            elif f == 3:
                pred = (a + b) // 2
            else:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            row[i] = (line[i] + pred) % 256
        out[y] = row
    return out.reshape(height, width, 4).astype(np.uint8)


def test_render_gives_an_rgba_picture():
    img = slerpscope.render(SCENE, size=[96, 64])
    assert img.shape == (64, 96, 4) and img.dtype == np.uint8
    assert len(np.unique(img.reshape(-1, 4), axis=0)) > 10
    # the same scene as TOML text, twice: the same picture (one device for the process)
    text = open(REPO / "examples" / "squad-sphere.toml").read()
    a = slerpscope.render(text, size=(80, 60))
    b = slerpscope.render(text, size=(80, 60))
    assert a.shape == (60, 80, 4) and np.array_equal(a, b) and np.ptp(a[..., :3]) > 0


def test_render_png_writes_the_picture(tmp_path):
    path = tmp_path / "squad.png"
    slerpscope.render_png(SCENE, path, size=(40, 30))
    assert np.array_equal(png_pixels(path.read_bytes()), slerpscope.render(SCENE, size=(40, 30)))
    with pytest.raises(ValueError, match=r"must end in \.png$"):
        slerpscope.render_png(SCENE, tmp_path / "squad.jpg")
    assert not (tmp_path / "squad.jpg").exists()


def test_render_errors_name_the_key_and_line():
    bad = '[[curve]]\nspace = "sphere"\nmethod = "slerp"\nkeys = [[2, 0, 0], [0, 1, 0]]\n'
    with pytest.raises(ValueError) as e:
        slerpscope.render(bad)
    assert str(e.value) == (
        "scene: curve[0].keys: key 0 (2,0,0) is not a point of the unit sphere S²: x²+y²+z² = 4, "
        "expected 1 (set normalize = true to project keys onto the quadric) (line 4)"
    )
    with pytest.raises(ValueError, match=r"^scene: line 1, column 1: unknown field `bogus`"):
        slerpscope.render("bogus = 1\n")
    with pytest.raises(ValueError, match=r"^size \(0, 10\) is not a size"):
        slerpscope.render(SCENE, size=(0, 10))
    with pytest.raises(ValueError, match=r"^size \(10, 10, 3\) is not a size"):
        slerpscope.render(SCENE, size=[10, 10, 3])
    with pytest.raises(ValueError, match=r"^size 9000x9000 has 81000000 pixels"):
        slerpscope.render(SCENE, size=(9000, 9000))
    with pytest.raises(TypeError, match="scene must be TOML text"):
        slerpscope.render(42)


def test_readme_example_runs():
    """The example of python/README.md, run as it is written."""
    text = (REPO / "python" / "README.md").read_text()
    code = text.split("```python\n", 1)[1].split("```", 1)[0]
    exec(compile(code, "README.md", "exec"), {})


def test_root_readme_example_runs(monkeypatch):
    """The "From Python" example of the top README, run from the repository's root."""
    text = (REPO / "README.md").read_text()
    code = text.split("## From Python", 1)[1].split("```python\n", 1)[1].split("```", 1)[0]
    monkeypatch.chdir(REPO)
    exec(compile(code, "README.md", "exec"), {})


@pytest.mark.parametrize(
    "space, method, variant, keys, extra",
    [
        ("hyperbolic", "slerp", "fast-de-moivre", [[1, 0, 0], [1.5430806348152437, 1.1752011936438014, 0]], []),
        ("quaternion", "squad", "de-moivre", [[1, 0, 0, 0], [0.6, 0.8, 0, 0], [0.5, 0.5, 0.5, 0.5]], []),
        ("lorentzian", "bezier", "sine", [[0, 1, 0], [0.5, 0.6, 1], [-0.3, -0.2, 1.1], [0.2, -1, 0.2]], ["--normalize"]),
        ("split", "slerp", "gram-schmidt", CASES["split"], ["--reparam"]),
    ],
)
def test_the_same_numbers_as_the_command_line(space, method, variant, keys, extra):
    exe = cli_binary()
    if exe is None:
        pytest.skip("no slerpscope binary built (cargo build)")
    args = ["sample", "--space", space, "--method", method, "--variant", variant, "--samples", "7", *extra]
    for k in keys:
        args += ["--key", ",".join(repr(float(c)) for c in k)]
    r = subprocess.run([exe, *args], capture_output=True, text=True, timeout=60, check=True)
    rows = np.array([[float(v) for v in line.split(",")] for line in r.stdout.splitlines()[1:]])
    t, pts = slerpscope.sample(
        space, method, keys, samples=7, variant=variant, reparam="--reparam" in extra, normalize="--normalize" in extra
    )
    assert np.array_equal(rows[:, 0], t) and np.array_equal(rows[:, 1:], pts)


@pytest.mark.parametrize("metric", ["minkowski", "euclidean", "intrinsic", None])
def test_the_same_velocity_as_the_command_line(metric):
    exe = cli_binary()
    if exe is None:
        pytest.skip("no slerpscope binary built (cargo build)")
    keys = [[1, 0, 0], [1.5, 1.1, 0.2], [2, 0, 1.7]]
    args = ["velocity", "--space", "hyperbolic", "--method", "squad", "--samples", "9", "--normalize"]
    if metric is not None:
        args += ["--metric", metric]
    for k in keys:
        args += ["--key", ",".join(repr(float(c)) for c in k)]
    r = subprocess.run([exe, *args], capture_output=True, text=True, timeout=60, check=True)
    rows = np.array([[float(v) for v in line.split(",")] for line in r.stdout.splitlines()[1:]])
    t, v = slerpscope.velocity("hyperbolic", "squad", keys, samples=9, metric=metric, normalize=True)
    assert np.array_equal(rows[:, 0], t) and np.array_equal(rows[:, 1], v)


def test_the_isa_cap_of_the_environment():
    """SLERPSCOPE_ISA caps the dense kernels as for the CLI: the same numbers (they are
    bit-identical on every ISA), and a bad value fails the import with the CLI's line."""
    import sys

    code = (
        "import hashlib, numpy as np, slerpscope; "
        "print(hashlib.sha256(slerpscope.slerp([1,0,0,0],[0.6,0,0.8,0],np.linspace(0,1,50001)).tobytes()).hexdigest())"
    )
    outs = []
    for isa in ("baseline", "avx512"):
        r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                           env={**os.environ, "SLERPSCOPE_ISA": isa})
        assert r.returncode == 0, r.stderr
        outs.append(r.stdout)
    assert outs[0] == outs[1]
    r = subprocess.run([sys.executable, "-c", "import slerpscope"], capture_output=True, text=True, timeout=60,
                       env={**os.environ, "SLERPSCOPE_ISA": "bogus"})
    assert r.returncode != 0
    assert r.stderr.strip().splitlines()[-1] == (
        "ValueError: SLERPSCOPE_ISA: 'bogus' is not an instruction set; expected baseline, avx2 or avx512"
    )


# --- hostile arguments: one line, the ValueError of the rest of the API, no crash ----------


SPHERE2 = [[1, 0, 0], [0, 1, 0]]
SCENE = {
    "size": [48, 48],
    "curve": [{"space": "sphere", "method": "slerp", "keys": SPHERE2, "samples": 8}],
}


def one_line(e):
    msg = str(e.value)
    assert "\n" not in msg, msg
    return msg


def test_scene_dicts_that_hold_themselves_or_nest_deeply_are_refused():
    d = {"title": "x"}
    d["self"] = d
    deep = {}
    cur = deep
    for _ in range(100_000):
        cur["a"] = {}
        cur = cur["a"]
    lst = []
    cur = lst
    for _ in range(100_000):
        nxt = []
        cur.append(nxt)
        cur = nxt
    for scene in [d, deep, {"curve": lst}, {"curve": [lst]}]:
        for f in (slerpscope.render, lambda s: slerpscope.render_png(s, "never.png")):
            with pytest.raises(ValueError) as e:
                f(scene)
            assert "nested more than 32 levels deep" in one_line(e)
    assert not Path("never.png").exists()


def test_numpy_scalars_in_a_scene_dict_are_their_values():
    scene = {
        "size": [np.int64(48), np.int32(48)],
        "curve": [
            {
                "space": "sphere",
                "method": "slerp",
                "keys": np.array(SPHERE2, dtype=float),
                "samples": np.int64(8),
                "radius": np.float32(0.02),
                "show_keys": np.bool_(False),
            }
        ],
    }
    assert slerpscope.render(scene).shape == (48, 48, 4)
    assert np.array_equal(slerpscope.render(scene), slerpscope.render(SCENE | {"curve": [SCENE["curve"][0] | {"radius": 0.019999999552965164, "show_keys": False}]}))


def test_times_of_the_wrong_shape_or_kind_are_one_line_value_errors():
    keys = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    for times, want in [
        ([[0, 1, 2]], "times must be a 1-D sequence of numbers, not an array of shape (1, 3)"),
        (np.array([0, 1j, 2]), "times must be real numbers, not an array of complex128"),
        (["0", "1", "2"], "times must be real numbers, not an array of <U1"),
        ([[0], [1, 2]], "times must be an array of numbers:"),
        ([True, False, True], "times must be real numbers, not an array of bool"),
    ]:
        for f in (slerpscope.sample, slerpscope.velocity):
            with pytest.raises(ValueError) as e:
                f("sphere", "slerp", keys, times=times)
            assert one_line(e).startswith(want), str(e.value)
    # integers and numpy integers are times like any other
    t, _ = slerpscope.sample("sphere", "slerp", keys, samples=2, times=np.array([0, 1, 3], dtype=np.int32))
    assert t.tolist() == [0.0, 0.5, 1.0, 2.0, 3.0]
    with pytest.raises(ValueError) as e:
        slerpscope.slerp([1, 0, 0, 0], [0, 1, 0, 0], np.array([0.5 + 1j]))
    assert one_line(e).startswith("t must be real numbers")
    with pytest.raises(ValueError) as e:
        slerpscope.sample("sphere", "slerp", SPHERE2, at=[0.5j])
    assert one_line(e).startswith("at must be real numbers")


def test_complex_keys_are_refused_not_truncated():
    for keys in (np.array([[1, 0, 0], [0, 1j, 0]]), [[1, 0, 0], [0, 1 + 0j, 0]], [[1, 0, 0], [0, np.complex64(1), 0]]):
        with pytest.raises(TypeError) as e:
            slerpscope.sample("sphere", "slerp", keys)
        assert "complex number" in one_line(e)
    with pytest.raises(TypeError):
        slerpscope.slerp([1, 0, 0, 1j], [0, 1, 0, 0], 0.5)
    # numpy reals are keys
    t, p = slerpscope.sample("sphere", "slerp", [[np.float32(1), np.int64(0), 0], [0, np.float64(1), 0]], samples=2)
    assert p.shape == (3, 3)


def test_counts_beyond_i64_are_value_errors_naming_them():
    for f in (slerpscope.sample, slerpscope.velocity):
        with pytest.raises(ValueError) as e:
            f("sphere", "slerp", SPHERE2, samples=2**64)
        assert one_line(e) == "--samples 18446744073709551616 is too large; at most 1000000000 samples are allowed"
        with pytest.raises(ValueError) as e:
            f("sphere", "slerp", SPHERE2, samples=-(2**70))
        assert one_line(e).startswith("--samples -1180591620717411303424 is negative")
        with pytest.raises(TypeError) as e:
            f("sphere", "slerp", SPHERE2, samples=4.0)
        assert one_line(e) == "samples must be a whole number, not float (4.0)"
        assert f("sphere", "slerp", SPHERE2, samples=np.int16(3))[0].shape == (4,)
    with pytest.raises(ValueError) as e:
        slerpscope.render(SCENE, size=(2**64, 16))
    assert one_line(e).startswith("size (18446744073709551616, 16) is not a size")
    assert slerpscope.render(SCENE, size=(np.int64(32), 24)).shape == (24, 32, 4)
    assert "samples=64" in slerpscope.sample.__text_signature__
