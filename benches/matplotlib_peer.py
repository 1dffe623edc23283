"""The peer of benches/render.rs: matplotlib's 3-D rendering of the same figure as
Fig. 2.1a (a translucent sphere with a coordinate grid, a slerp arc and its two keys) at
1024x1024, encoded as PNG in memory. Prints the seconds that `n` figures took, measured
inside Python (interpreter start-up and imports excluded).

usage: python3 benches/matplotlib_peer.py N
"""
import io
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def keys():
    def lonlat(lon, lat):
        lo, la = np.radians(lon), np.radians(lat)
        return np.array([np.cos(la) * np.cos(lo), np.cos(la) * np.sin(lo), np.sin(la)])

    return lonlat(-20.0, 5.0), lonlat(35.0, 40.0)


def slerp(p0, p1, n=128):
    th = np.arccos(np.clip(p0 @ p1, -1, 1))
    h = np.linspace(0, 1, n + 1)[:, None]
    return (np.sin((1 - h) * th) * p0 + np.sin(h * th) * p1) / np.sin(th)


def figure():
    p0, p1 = keys()
    arc = slerp(p0, p1)
    fig = plt.figure(figsize=(10.24, 10.24), dpi=100)
    ax = fig.add_subplot(projection="3d")
    u, v = np.mgrid[0 : np.pi : 97j, 0 : 2 * np.pi : 193j]
    ax.plot_surface(np.sin(u) * np.cos(v), np.sin(u) * np.sin(v), np.cos(u), color="#9db4d0", alpha=0.32,
                    rstride=1, cstride=1, linewidth=0, shade=True)
    for lat in np.radians(np.arange(-60, 90, 30)):
        t = np.linspace(0, 2 * np.pi, 200)
        ax.plot(np.cos(lat) * np.cos(t), np.cos(lat) * np.sin(t), np.full_like(t, np.sin(lat)), color="#5c6679", lw=0.6)
    for lon in np.radians(np.arange(0, 360, 30)):
        t = np.linspace(0, np.pi, 100)
        ax.plot(np.sin(t) * np.cos(lon), np.sin(t) * np.sin(lon), np.cos(t), color="#5c6679", lw=0.6)
    ax.plot(arc[:, 0], arc[:, 1], arc[:, 2], color="#d62728", lw=4)
    ax.scatter(*np.array([p0, p1]).T, color="#222222", s=80, depthshade=False)
    ax.set_box_aspect((1, 1, 1))
    ax.set_axis_off()
    ax.set_title("Fig. 2.1a — slerp between two quaternions on the sphere")
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    plt.close(fig)
    return buf.getvalue()


if __name__ == "__main__":
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1
    figure()  # warm up
    t = time.perf_counter()
    for _ in range(n):
        figure()
    print(time.perf_counter() - t)
