//! Models turned by q(t): an axis triad, a non-symmetric airplane (so that orientation reads
//! at a glance), and Wavefront OBJ files.

use super::color::Color;
use super::limits;
use super::mesh::{self, Mesh, Vertex};
use glam::{DVec3, Vec3};
use std::path::Path;

/// Three arrows: x red, y green, z blue, of length 1.
#[must_use]
pub fn triad() -> Mesh {
    let mut m = Mesh::default();
    for (axis, c) in [
        (DVec3::X, Color::from_u8(0xd6, 0x27, 0x28)),
        (DVec3::Y, Color::from_u8(0x2c, 0xa0, 0x2c)),
        (DVec3::Z, Color::from_u8(0x1f, 0x77, 0xb4)),
    ] {
        m.append(&mesh::arrow(DVec3::ZERO, axis, 0.05, c));
    }
    m.append(&mesh::ball(DVec3::ZERO, 0.09, Color::rgb(0.2, 0.2, 0.2)));
    m
}

/// A small airplane about the origin, nose along +x, up along +z, right wing along −y:
/// grey fuselage, yellow nose, a red tail fin on top, a red left (port) and a green right
/// (starboard) wing tip, as on real aircraft. Size about 1.
#[must_use]
pub fn airplane() -> Mesh {
    let grey = Color::from_u8(0x6e, 0x76, 0x82);
    let blue = Color::from_u8(0x3a, 0x5d, 0xa8);
    let mut m = Mesh::default();
    m.append(&mesh::cuboid(
        DVec3::new(-0.5, -0.09, -0.09),
        DVec3::new(0.38, 0.09, 0.09),
        grey,
    ));
    m.append(&mesh::cone(
        DVec3::new(0.38, 0.0, 0.0),
        DVec3::new(0.58, 0.0, 0.0),
        0.09,
        Color::from_u8(0xf0, 0xc0, 0x20),
    ));
    m.append(&mesh::cuboid(
        DVec3::new(-0.2, -0.5, -0.025),
        DVec3::new(0.16, 0.5, 0.025),
        blue,
    ));
    m.append(&mesh::cuboid(
        DVec3::new(-0.2, 0.42, -0.03),
        DVec3::new(0.16, 0.52, 0.03),
        Color::from_u8(0xd6, 0x27, 0x28),
    ));
    m.append(&mesh::cuboid(
        DVec3::new(-0.2, -0.52, -0.03),
        DVec3::new(0.16, -0.42, 0.03),
        Color::from_u8(0x2c, 0xa0, 0x2c),
    ));
    m.append(&mesh::cuboid(
        DVec3::new(-0.5, -0.2, -0.02),
        DVec3::new(-0.36, 0.2, 0.02),
        blue,
    ));
    m.append(&mesh::cuboid(
        DVec3::new(-0.5, -0.02, 0.0),
        DVec3::new(-0.34, 0.02, 0.28),
        Color::from_u8(0xd6, 0x27, 0x28),
    ));
    m
}

/// An OBJ model that cannot be loaded; its text names the file.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ObjError {
    /// Not a regular file, too large, or unreadable (the input checks' own words).
    #[error("{0}")]
    Input(String),
    /// Not a Wavefront OBJ file.
    #[error("cannot read the OBJ file '{path}': {message}")]
    Parse { path: String, message: String },
    /// No faces.
    #[error("the OBJ file '{0}' has no faces")]
    NoFaces(String),
    /// All its vertices at one point.
    #[error("the OBJ file '{0}' has no extent")]
    NoExtent(String),
    /// A vertex position or normal that is not a finite number (NaN, or beyond f32's range).
    #[error("the OBJ file '{path}' has a {what} ({value}); expected finite numbers")]
    NotFinite {
        path: String,
        /// `vertex` or `normal`.
        what: &'static str,
        /// Its coordinates as written in the message (`NaN, 0, 1`).
        value: String,
    },
}

/// Loads a Wavefront OBJ file (all its objects), centres it at the origin and scales it to
/// radius 1; missing normals are computed from the faces. Its materials are not read (models
/// have one colour).
///
/// # Errors
/// An [`ObjError`] naming the file: it is not a regular file (a directory, `/dev/zero`), is
/// larger than [`limits::MAX_MODEL_BYTES`], cannot be parsed, has no faces or no extent.
pub fn load_obj(path: &Path) -> Result<Mesh, ObjError> {
    let opts = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    let bytes = limits::read_input("OBJ file", path, limits::MAX_MODEL_BYTES, false)
        .map_err(|e| ObjError::Input(e.to_string()))?;
    let (models, _) = tobj::load_obj_buf(&mut bytes.as_slice(), &opts, |_| {
        Ok((Vec::new(), Default::default()))
    })
    .map_err(|e| ObjError::Parse {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    let mut out = Mesh::default();
    let color = Color::from_u8(0xc8, 0xa0, 0x70).linear();
    for model in &models {
        let m = &model.mesh;
        let base = out.vertices.len() as u32;
        let n = m.positions.len() / 3;
        let finite =
            |what, v: &[f32]| match v.chunks(3).position(|c| !c.iter().all(|x| x.is_finite())) {
                Some(index) => Err(ObjError::NotFinite {
                    path: path.display().to_string(),
                    what,
                    value: v[3 * index..3 * index + 3]
                        .iter()
                        .map(|x| format!("{x}"))
                        .collect::<Vec<_>>()
                        .join(", "),
                }),
                None => Ok(()),
            };
        finite("vertex", &m.positions)?;
        finite("normal", &m.normals)?;
        for i in 0..n {
            let normal = if m.normals.len() == m.positions.len() {
                [m.normals[3 * i], m.normals[3 * i + 1], m.normals[3 * i + 2]]
            } else {
                [0.0; 3]
            };
            out.vertices.push(Vertex {
                pos: [
                    m.positions[3 * i],
                    m.positions[3 * i + 1],
                    m.positions[3 * i + 2],
                ],
                normal,
                uv: [0.0, 0.0],
                color,
            });
        }
        out.indices.extend(m.indices.iter().map(|i| i + base));
    }
    if out.indices.is_empty() {
        return Err(ObjError::NoFaces(path.display().to_string()));
    }
    if out.vertices.iter().all(|v| v.normal == [0.0; 3]) {
        for t in out.indices.chunks(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|k| Vec3::from(out.vertices[k as usize].pos));
            let n = (b - a).cross(c - a);
            for &k in t {
                let v = &mut out.vertices[k as usize];
                v.normal = (Vec3::from(v.normal) + n).to_array();
            }
        }
        for v in &mut out.vertices {
            v.normal = Vec3::from(v.normal).normalize_or_zero().to_array();
        }
    }
    // in f64: the centre and the radius of finite f32 positions cannot overflow there
    let (lo, hi) = out.bounds();
    let c = 0.5 * (lo.as_dvec3() + hi.as_dvec3());
    let r = out
        .vertices
        .iter()
        .map(|v| (Vec3::from(v.pos).as_dvec3() - c).length())
        .fold(0.0f64, f64::max);
    if !(r > 0.0 && r.is_finite()) {
        return Err(ObjError::NoExtent(path.display().to_string()));
    }
    for v in &mut out.vertices {
        v.pos = ((Vec3::from(v.pos).as_dvec3() - c) / r)
            .as_vec3()
            .to_array();
    }
    Ok(out)
}
