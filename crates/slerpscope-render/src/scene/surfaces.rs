//! `[[surface]]`: the sphere, the hyperboloids, the light cone and planes as translucent
//! meshes with their grids.

use super::spec::{SurfaceKind, SurfaceSpec};
use super::validate::{bad, fmt32};
use super::{color_or, Parts, SceneError};
use crate::color::Color;
use crate::draw::SurfaceShape;
use crate::mesh;
use glam::DVec3;

impl SurfaceKind {
    /// The colour of a surface of this kind without one.
    #[must_use]
    pub fn default_color(self) -> Color {
        match self {
            SurfaceKind::Sphere => Color::from_u8(0x9d, 0xb4, 0xd0),
            SurfaceKind::Hyperbolic => Color::from_u8(0xa9, 0xc8, 0xa0),
            SurfaceKind::Lorentzian => Color::from_u8(0xd8, 0xb4, 0x8c),
            SurfaceKind::LightCone => Color::from_u8(0xe0, 0xd0, 0x70),
            SurfaceKind::Plane => Color::from_u8(0xc8, 0xc8, 0xd8),
        }
    }

    /// The opacity of a surface of this kind without one.
    #[must_use]
    pub fn default_opacity(self) -> f32 {
        match self {
            SurfaceKind::LightCone => 0.18,
            _ => 0.32,
        }
    }

    /// The truncation `|x| ≤ height` of a surface of this kind without one.
    #[must_use]
    pub fn default_height(self) -> f64 {
        match self {
            SurfaceKind::Hyperbolic => 3.0,
            _ => 2.0,
        }
    }

    /// Whether the surface lives in Minkowski space E₁³ (the scene is then seen with the
    /// timelike x axis up).
    #[must_use]
    pub fn is_minkowski(self) -> bool {
        matches!(
            self,
            SurfaceKind::Hyperbolic | SurfaceKind::Lorentzian | SurfaceKind::LightCone
        )
    }
}

/// Adds surface `i` of the scene.
pub(super) fn add(parts: &mut Parts, i: usize, s: &SurfaceSpec) -> Result<(), SceneError> {
    let key = |k: &str| format!("surface[{i}].{k}");
    let color = color_or(&key("color"), &s.color, s.kind.default_color())?;
    let opacity = s.opacity.unwrap_or(s.kind.default_opacity());
    if !(0.0..=1.0).contains(&opacity) {
        return Err(bad(
            &key("opacity"),
            format!("{} is outside 0..1", fmt32(opacity)),
        ));
    }
    let height = s.height.unwrap_or(s.kind.default_height());
    if !(height > 0.0 && height.is_finite()) {
        return Err(bad(
            &key("height"),
            format!("{} must be positive", slerpscope_core::fmt_num(height)),
        ));
    }
    parts.minkowski |= s.kind.is_minkowski();
    let lower = s.lower_sheet.unwrap_or(false);
    let mut shape = match s.kind {
        SurfaceKind::Sphere => SurfaceShape::Sphere,
        SurfaceKind::Hyperbolic => SurfaceShape::Hyperbolic { height, lower },
        SurfaceKind::Lorentzian => SurfaceShape::Lorentzian { height },
        SurfaceKind::LightCone => SurfaceShape::LightCone { height },
        SurfaceKind::Plane => SurfaceShape::Sphere, // set below, with its checked directions
    };
    let mesh = match s.kind {
        SurfaceKind::Sphere => mesh::sphere_surface(color),
        SurfaceKind::Hyperbolic => {
            if height <= 1.0 {
                return Err(bad(
                    &key("height"),
                    format!(
                        "{} must exceed 1 (the apex of H₀² is at x = 1)",
                        slerpscope_core::fmt_num(height)
                    ),
                ));
            }
            let mut m = mesh::hyperbolic_surface(height, false, color);
            if lower {
                m.append(&mesh::hyperbolic_surface(height, true, color));
            }
            m
        }
        SurfaceKind::Lorentzian => mesh::lorentzian_surface(height, color),
        SurfaceKind::LightCone => mesh::light_cone(height, color),
        SurfaceKind::Plane => {
            let c = DVec3::from(s.center.unwrap_or([0.0; 3]));
            let u = DVec3::from(s.u.unwrap_or([1.0, 0.0, 0.0])).normalize_or_zero();
            let v = DVec3::from(s.v.unwrap_or([0.0, 1.0, 0.0])).normalize_or_zero();
            if u == DVec3::ZERO || v == DVec3::ZERO || u.cross(v).length() < 1e-9 {
                return Err(bad(&key("u"), "u and v must be two independent directions"));
            }
            let (half, step) = (s.half.unwrap_or(1.5), s.step.unwrap_or(0.5));
            shape = SurfaceShape::Plane {
                center: c,
                u,
                v,
                half,
                step,
            };
            mesh::plane(c, u, v, half, step, color)
        }
    };
    let grid = if s.grid.unwrap_or(true) {
        Some(color_or(
            &key("grid_color"),
            &s.grid_color,
            Color::rgb(0.36, 0.40, 0.48).with_alpha((opacity + 0.22).min(1.0)),
        )?)
    } else {
        None
    };
    parts.list.shapes.push(shape);
    parts
        .list
        .surfaces
        .push((mesh, color.with_alpha(opacity), grid));
    Ok(())
}
