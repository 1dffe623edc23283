//! Triangle meshes: the three spheres of the thesis (S², H₀², S₁²) and the light cone with a
//! coordinate grid in their texture coordinates, planes, small spheres for keys, arrows, boxes.
//!
//! Every surface is built by [`param_surface`] from a parametrisation; its triangles are
//! oriented so that their winding agrees with the given normals.

use super::color::Color;
use bytemuck::{Pod, Zeroable};
use glam::{DMat3, DVec3, Vec3};

/// One vertex: position, normal, grid coordinates (grid lines where they cross integers) and
/// linear RGBA colour.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Vertex {
    pub pos: [f32; 3],
    pub normal: [f32; 3],
    pub uv: [f32; 2],
    pub color: [f32; 4],
}

/// An indexed triangle mesh.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub vertices: Vec<Vertex>,
    pub indices: Vec<u32>,
}

impl Mesh {
    /// Appends another mesh.
    pub fn append(&mut self, other: &Mesh) {
        let base = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        self.indices.extend(other.indices.iter().map(|i| i + base));
    }

    /// Sets every vertex colour.
    #[must_use]
    pub fn colored(mut self, c: Color) -> Mesh {
        let l = c.linear();
        for v in &mut self.vertices {
            v.color = l;
        }
        self
    }

    /// `p ↦ m p + t` with normals transformed by the inverse transpose of `m`.
    pub fn transformed(&self, m: DMat3, t: DVec3) -> Mesh {
        let nm = m.inverse().transpose();
        let mut out = self.clone();
        for v in &mut out.vertices {
            let p = m * DVec3::from(v.pos.map(f64::from)) + t;
            let n = (nm * DVec3::from(v.normal.map(f64::from))).normalize_or_zero();
            v.pos = p.as_vec3().to_array();
            v.normal = n.as_vec3().to_array();
        }
        out
    }

    /// Axis-aligned bounds `(min, max)`.
    #[must_use]
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        for v in &self.vertices {
            let p = Vec3::from(v.pos);
            lo = lo.min(p);
            hi = hi.max(p);
        }
        (lo, hi)
    }
}

/// A surface sampled on an `na × nb` grid of `(a, b) ∈ [0,1]²`. `f` gives position, normal and
/// grid coordinates. Triangles are wound counter-clockwise seen from the side the normals
/// point to.
pub fn param_surface(
    na: usize,
    nb: usize,
    color: Color,
    f: impl Fn(f64, f64) -> (DVec3, DVec3, [f32; 2]),
) -> Mesh {
    let c = color.linear();
    let mut m = Mesh::default();
    for i in 0..=na {
        for j in 0..=nb {
            let (p, n, uv) = f(i as f64 / na as f64, j as f64 / nb as f64);
            m.vertices.push(Vertex {
                pos: p.as_vec3().to_array(),
                normal: n.normalize_or_zero().as_vec3().to_array(),
                uv,
                color: c,
            });
        }
    }
    let idx = |i: usize, j: usize| (i * (nb + 1) + j) as u32;
    for i in 0..na {
        for j in 0..nb {
            for tri in [
                [idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)],
                [idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)],
            ] {
                let [a, b, c] = tri.map(|k| Vec3::from(m.vertices[k as usize].pos));
                let geo = (b - a).cross(c - a);
                let nsum: Vec3 = tri
                    .iter()
                    .map(|&k| Vec3::from(m.vertices[k as usize].normal))
                    .sum();
                if geo.length_squared() == 0.0 {
                    continue; // degenerate (a pole or an apex)
                }
                if geo.dot(nsum) >= 0.0 {
                    m.indices.extend_from_slice(&tri);
                } else {
                    m.indices.extend_from_slice(&[tri[0], tri[2], tri[1]]);
                }
            }
        }
    }
    m
}

const TAU: f64 = std::f64::consts::TAU;

/// Grid spacing of the surfaces: meridians every 30°, parallels every 30° (S²) or every 0.5
/// in rapidity / arc length (H₀², S₁², cone).
pub const MERIDIANS: f32 = 12.0;

/// The unit sphere S² (normals outward); grid: meridians and parallels every 30°.
#[must_use]
pub fn sphere_surface(color: Color) -> Mesh {
    param_surface(60, 120, color, |a, b| {
        let th = a * std::f64::consts::PI;
        let ph = b * TAU;
        let p = DVec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
        (p, p, [(b as f32) * MERIDIANS, (a as f32) * 6.0])
    })
}

/// The hyperbolic sphere H₀²⁺ (upper sheet, or the lower one with `lower`), truncated at
/// `|x| ≤ x_max`: `(±cosh r, sinh r cos φ, sinh r sin φ)`. Normals `(−x, y, z)`; grid: meridians
/// every 30° and circles every 0.5 in rapidity r.
#[must_use]
pub fn hyperbolic_surface(x_max: f64, lower: bool, color: Color) -> Mesh {
    let r_max = x_max.max(1.0).acosh();
    let s = if lower { -1.0 } else { 1.0 };
    param_surface(40, 120, color, move |a, b| {
        let r = a * r_max;
        let ph = b * TAU;
        let p = DVec3::new(s * r.cosh(), r.sinh() * ph.cos(), r.sinh() * ph.sin());
        let n = DVec3::new(-p.x, p.y, p.z);
        (p, n, [(b as f32) * MERIDIANS, (r / 0.5) as f32])
    })
}

/// The Lorentzian (de Sitter) sphere S₁², truncated at `|x| ≤ x_max`:
/// `(sinh s, cosh s cos φ, cosh s sin φ)`. Normals `(−x, y, z)`; grid: meridians every 30° and
/// circles every 0.5 in s.
#[must_use]
pub fn lorentzian_surface(x_max: f64, color: Color) -> Mesh {
    let s_max = x_max.asinh();
    param_surface(60, 120, color, move |a, b| {
        let s = (2.0 * a - 1.0) * s_max;
        let ph = b * TAU;
        let p = DVec3::new(s.sinh(), s.cosh() * ph.cos(), s.cosh() * ph.sin());
        let n = DVec3::new(-p.x, p.y, p.z);
        (p, n, [(b as f32) * MERIDIANS, (s / 0.5) as f32])
    })
}

/// The light cone `−x² + y² + z² = 0`, both nappes, `|x| ≤ x_max`.
#[must_use]
pub fn light_cone(x_max: f64, color: Color) -> Mesh {
    let mut m = Mesh::default();
    for s in [1.0, -1.0] {
        m.append(&param_surface(16, 120, color, move |a, b| {
            let x = s * a.max(1e-4) * x_max;
            let ph = b * TAU;
            let p = DVec3::new(x, x.abs() * ph.cos(), x.abs() * ph.sin());
            let n = DVec3::new(-x, p.y, p.z);
            (p, n, [(b as f32) * MERIDIANS, (x.abs() / 0.5) as f32])
        }));
    }
    m
}

/// A square plane through `center` spanned by the unit vectors `u`, `v`, of half-width
/// `half`; grid lines every `step`.
#[must_use]
pub fn plane(center: DVec3, u: DVec3, v: DVec3, half: f64, step: f64, color: Color) -> Mesh {
    let n = u.cross(v);
    param_surface(8, 8, color, move |a, b| {
        let (x, y) = ((2.0 * a - 1.0) * half, (2.0 * b - 1.0) * half);
        let p = center + u * x + v * y;
        (p, n, [(x / step) as f32, (y / step) as f32])
    })
}

/// A small sphere (for keys and sample points).
#[must_use]
pub fn ball(center: DVec3, radius: f64, color: Color) -> Mesh {
    param_surface(12, 20, color, move |a, b| {
        let th = a * std::f64::consts::PI;
        let ph = b * TAU;
        let d = DVec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
        (center + d * radius, d, [0.0, 0.0])
    })
}

/// A cylinder from `a` to `b` of radius `r` (open ends).
#[must_use]
pub fn cylinder(a: DVec3, b: DVec3, r: f64, color: Color) -> Mesh {
    let axis = b - a;
    let t = axis.normalize_or(DVec3::Z);
    let e1 = t.any_orthonormal_vector();
    let e2 = t.cross(e1);
    param_surface(1, 16, color, move |s, ph| {
        let ph = ph * TAU;
        let d = e1 * ph.cos() + e2 * ph.sin();
        (a + axis * s + d * r, d, [0.0, 0.0])
    })
}

/// A cone with its base (radius `r`) at `a` and its tip at `b`, with a base disk.
#[must_use]
pub fn cone(a: DVec3, b: DVec3, r: f64, color: Color) -> Mesh {
    let axis = b - a;
    let len = axis.length();
    let t = axis.normalize_or(DVec3::Z);
    let e1 = t.any_orthonormal_vector();
    let e2 = t.cross(e1);
    let mut m = param_surface(1, 20, color, move |s, ph| {
        let ph = ph * TAU;
        let d = e1 * ph.cos() + e2 * ph.sin();
        let n = d * len + t * r;
        (a + axis * s + d * (r * (1.0 - s)), n, [0.0, 0.0])
    });
    m.append(&param_surface(1, 20, color, move |s, ph| {
        let ph = ph * TAU;
        let d = e1 * ph.cos() + e2 * ph.sin();
        (a + d * (r * s), -t, [0.0, 0.0])
    }));
    m
}

/// An arrow from `a` to `b`: a shaft of radius `r` and a head of length `6r`.
#[must_use]
pub fn arrow(a: DVec3, b: DVec3, r: f64, color: Color) -> Mesh {
    let len = (b - a).length();
    let head = (6.0 * r).min(0.4 * len);
    let t = (b - a).normalize_or(DVec3::Z);
    let neck = b - t * head;
    let mut m = cylinder(a, neck, r, color);
    m.append(&cone(neck, b, 2.5 * r, color));
    m
}

/// An axis-aligned box between `lo` and `hi`.
#[must_use]
pub fn cuboid(lo: DVec3, hi: DVec3, color: Color) -> Mesh {
    let c = color.linear();
    let mut m = Mesh::default();
    let faces: [(DVec3, [DVec3; 4]); 6] = [
        (
            DVec3::X,
            [
                DVec3::new(hi.x, lo.y, lo.z),
                DVec3::new(hi.x, hi.y, lo.z),
                DVec3::new(hi.x, hi.y, hi.z),
                DVec3::new(hi.x, lo.y, hi.z),
            ],
        ),
        (
            -DVec3::X,
            [
                DVec3::new(lo.x, lo.y, lo.z),
                DVec3::new(lo.x, lo.y, hi.z),
                DVec3::new(lo.x, hi.y, hi.z),
                DVec3::new(lo.x, hi.y, lo.z),
            ],
        ),
        (
            DVec3::Y,
            [
                DVec3::new(lo.x, hi.y, lo.z),
                DVec3::new(lo.x, hi.y, hi.z),
                DVec3::new(hi.x, hi.y, hi.z),
                DVec3::new(hi.x, hi.y, lo.z),
            ],
        ),
        (
            -DVec3::Y,
            [
                DVec3::new(lo.x, lo.y, lo.z),
                DVec3::new(hi.x, lo.y, lo.z),
                DVec3::new(hi.x, lo.y, hi.z),
                DVec3::new(lo.x, lo.y, hi.z),
            ],
        ),
        (
            DVec3::Z,
            [
                DVec3::new(lo.x, lo.y, hi.z),
                DVec3::new(hi.x, lo.y, hi.z),
                DVec3::new(hi.x, hi.y, hi.z),
                DVec3::new(lo.x, hi.y, hi.z),
            ],
        ),
        (
            -DVec3::Z,
            [
                DVec3::new(lo.x, lo.y, lo.z),
                DVec3::new(lo.x, hi.y, lo.z),
                DVec3::new(hi.x, hi.y, lo.z),
                DVec3::new(hi.x, lo.y, lo.z),
            ],
        ),
    ];
    for (n, q) in faces {
        let base = m.vertices.len() as u32;
        for p in q {
            m.vertices.push(Vertex {
                pos: p.as_vec3().to_array(),
                normal: n.as_vec3().to_array(),
                uv: [0.0, 0.0],
                color: c,
            });
        }
        m.indices
            .extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    fn windings_agree_with_normals(m: &Mesh) -> bool {
        m.indices.chunks(3).all(|t| {
            let [a, b, c] = [t[0], t[1], t[2]].map(|k| Vec3::from(m.vertices[k as usize].pos));
            let n: Vec3 = t
                .iter()
                .map(|&k| Vec3::from(m.vertices[k as usize].normal))
                .sum();
            (b - a).cross(c - a).dot(n) >= 0.0
        })
    }

    #[test]
    fn surfaces_lie_on_their_quadrics_and_are_consistently_wound() {
        let c = Color::rgb(0.5, 0.5, 0.5);
        let lor = |p: [f32; 3]| -p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
        let s = sphere_surface(c);
        assert!(s
            .vertices
            .iter()
            .all(|v| (Vec3::from(v.pos).length() - 1.0).abs() < 1e-5));
        let h = hyperbolic_surface(3.0, false, c);
        assert!(h.vertices.iter().all(|v| (lor(v.pos) + 1.0).abs()
            < 1e-4 * (1.0 + v.pos[0] * v.pos[0])
            && v.pos[0] >= 1.0 - 1e-6
            && v.pos[0] <= 3.0 + 1e-4));
        let l = lorentzian_surface(2.0, c);
        assert!(l
            .vertices
            .iter()
            .all(|v| (lor(v.pos) - 1.0).abs() < 1e-4 * (1.0 + v.pos[0] * v.pos[0])));
        for m in [
            &s,
            &h,
            &l,
            &light_cone(2.0, c),
            &cuboid(DVec3::ZERO, DVec3::ONE, c),
            &arrow(DVec3::ZERO, DVec3::X, 0.02, c),
        ] {
            assert!(windings_agree_with_normals(m));
            assert!(!m.indices.is_empty());
        }
    }
}
