//! The CPU mirror of `shaders/scene.wgsl`: the uniform and storage layouts it reads, and the
//! tube vertex construction of `vs_tube`, written in the same shape so that the two can be
//! read side by side (and so that tests can predict the geometry the GPU draws).

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};

/// The WGSL source.
pub const SOURCE: &str = include_str!("../../shaders/scene.wgsl");

/// `struct Light`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct Light {
    /// xyz: direction towards the light, w: intensity.
    pub dir: [f32; 4],
    pub color: [f32; 4],
}

/// `struct Globals` (group 0, binding 0).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct Globals {
    pub view_proj: [[f32; 4]; 4],
    pub eye: [f32; 4],
    pub view_dir: [f32; 4],
    pub lights: [Light; 3],
    pub ambient: [f32; 4],
}

/// `draw.params.w` flag: colour from the vertices / curve points.
pub const FLAG_VERTEX_COLOR: u32 = 1;
/// `draw.params.w` flag: draw the surface grid.
pub const FLAG_GRID: u32 = 2;

/// `struct Draw` (group 1, binding 0).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct Draw {
    pub model: [[f32; 4]; 4],
    pub normal_matrix: [[f32; 4]; 4],
    pub color: [f32; 4],
    /// x: tube radius, y: tube sides, z: number of curve points, w: flags.
    pub params: [f32; 4],
    pub grid: [f32; 4],
}

impl Draw {
    /// A draw with the model matrix `model` (normal matrix derived), colour and flags.
    #[must_use]
    pub fn new(model: Mat4, color: [f32; 4], flags: u32) -> Draw {
        let nm = Mat4::from_mat3(glam::Mat3::from_mat4(model).inverse().transpose());
        Draw {
            model: model.to_cols_array_2d(),
            normal_matrix: nm.to_cols_array_2d(),
            color,
            params: [0.0, 0.0, 0.0, flags as f32],
            grid: [0.0; 4],
        }
    }
}

/// `struct CurvePoint` (group 1, binding 1): a point of a curve, the reference direction of
/// its tube frame, and its colour (linear RGBA).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct CurvePoint {
    pub pos: [f32; 4],
    pub nref: [f32; 4],
    pub color: [f32; 4],
}

/// Vertices `vs_tube` emits for a curve of `count` points with `sides` sides.
#[must_use]
pub fn tube_vertex_count(count: u32, sides: u32) -> u32 {
    count.saturating_sub(1) * sides * 6
}

fn safe_normalize(v: Vec3, fallback: Vec3) -> Vec3 {
    let l = v.length();
    if l > 1e-20 {
        v / l
    } else {
        fallback
    }
}

fn any_perpendicular(t: Vec3) -> Vec3 {
    let a = if t.x.abs() > 0.8 { Vec3::Y } else { Vec3::X };
    t.cross(a).normalize()
}

fn curve_tangent(points: &[CurvePoint], ring: usize) -> Vec3 {
    let count = points.len();
    let prev = Vec3::from_slice(&points[ring.saturating_sub(1)].pos[..3]);
    let next = Vec3::from_slice(&points[(ring + 1).min(count - 1)].pos[..3]);
    safe_normalize(next - prev, Vec3::Z)
}

/// `vs_tube`: the ring (the curve point) and the side of vertex `vi` of a tube of `count`
/// points and `sides` sides.
#[must_use]
pub fn tube_corner(count: u32, sides: u32, vi: u32) -> (usize, u32) {
    let per_seg = sides * 6;
    let seg = vi / per_seg;
    let r = vi % per_seg;
    let quad = r / 6;
    let corner = r % 6;
    const DRING: [u32; 6] = [0, 1, 1, 0, 1, 0];
    const DSIDE: [u32; 6] = [0, 0, 1, 0, 1, 1];
    let ring = (seg + DRING[corner as usize]).min(count - 1) as usize;
    (ring, (quad + DSIDE[corner as usize]) % sides)
}

/// `vs_tube`: the position (before the model matrix) and normal of vertex `vi`.
#[must_use]
pub fn tube_vertex(points: &[CurvePoint], radius: f32, sides: u32, vi: u32) -> (Vec3, Vec3) {
    let (ring, side) = tube_corner(points.len() as u32, sides, vi);
    let p = Vec3::from_slice(&points[ring].pos[..3]);
    let t = curve_tangent(points, ring);
    let nref = Vec3::from_slice(&points[ring].nref[..3]);
    let b = safe_normalize(nref - nref.dot(t) * t, any_perpendicular(t));
    let n = t.cross(b);
    let ang = side as f32 / sides as f32 * std::f32::consts::TAU;
    let dir = ang.cos() * n + ang.sin() * b;
    (p + radius * dir, dir)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every buffer layout of `shaders/scene.wgsl` against its Rust mirror, member by member.
    #[test]
    fn buffer_layouts_match_the_wgsl_structs() {
        let module = naga::front::wgsl::parse_str(SOURCE).expect("scene.wgsl parses");
        crate::shaders::assert_layout!(module, "Light", Light, [dir, color]);
        crate::shaders::assert_layout!(
            module,
            "Globals",
            Globals,
            [view_proj, eye, view_dir, lights, ambient]
        );
        crate::shaders::assert_layout!(
            module,
            "Draw",
            Draw,
            [model, normal_matrix, color, params, grid]
        );
        crate::shaders::assert_layout!(module, "CurvePoint", CurvePoint, [pos, nref, color]);
    }

    #[test]
    fn tube_vertices_lie_at_the_radius_around_the_curve() {
        let pts: Vec<CurvePoint> = (0..5)
            .map(|i| {
                let a = i as f32 * 0.3;
                CurvePoint {
                    pos: [a.cos(), a.sin(), 0.0, 1.0],
                    nref: [a.cos(), a.sin(), 0.0, 0.0],
                    color: [1.0; 4],
                }
            })
            .collect();
        for vi in 0..tube_vertex_count(5, 8) {
            let (p, n) = tube_vertex(&pts, 0.05, 8, vi);
            assert!((n.length() - 1.0).abs() < 1e-5);
            let d = pts
                .iter()
                .map(|c| (p - Vec3::from_slice(&c.pos[..3])).length())
                .fold(f32::INFINITY, f32::min);
            assert!((d - 0.05).abs() < 1e-5);
        }
    }
}
