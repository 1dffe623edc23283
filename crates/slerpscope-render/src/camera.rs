//! The camera: perspective or orthographic, eye / target / up, and the same projection the
//! shaders use (wgpu clip space: depth 0..1, y up), so that tests can predict where a 3-D
//! point lands in the image.

use glam::{DVec3, Mat4, Vec3, Vec4Swizzles};

/// Perspective or orthographic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// Vertical field of view in degrees.
    Perspective { fov_deg: f32 },
    /// Visible height in world units.
    Orthographic { height: f32 },
}

/// A camera looking from `eye` at `target` with `up` as the screen's up direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub eye: DVec3,
    pub target: DVec3,
    pub up: DVec3,
    pub projection: Projection,
    pub near: f32,
    pub far: f32,
}

impl Camera {
    /// A perspective camera with clip planes fitted to a scene of radius `radius` around
    /// `target`.
    #[must_use]
    pub fn perspective(eye: DVec3, target: DVec3, up: DVec3, fov_deg: f32) -> Camera {
        let d = (eye - target).length() as f32;
        Camera {
            eye,
            target,
            up,
            projection: Projection::Perspective { fov_deg },
            near: (d * 0.02).max(1e-3),
            far: d * 20.0 + 10.0,
        }
    }

    /// The view matrix (world → camera).
    #[must_use]
    pub fn view(&self) -> Mat4 {
        let up = if self.up.cross(self.target - self.eye).length_squared() < 1e-12 {
            self.up.any_orthonormal_vector()
        } else {
            self.up
        };
        glam::camera::rh::view::look_at_mat4(
            self.eye.as_vec3(),
            self.target.as_vec3(),
            up.as_vec3(),
        )
    }

    /// The projection matrix (camera → clip) for the aspect ratio `width/height`.
    #[must_use]
    pub fn proj(&self, aspect: f32) -> Mat4 {
        match self.projection {
            Projection::Perspective { fov_deg } => glam::camera::rh::proj::directx::perspective(
                fov_deg.to_radians(),
                aspect,
                self.near,
                self.far,
            ),
            Projection::Orthographic { height } => {
                let h = 0.5 * height;
                let w = h * aspect;
                let d = (self.eye - self.target).length() as f32;
                glam::camera::rh::proj::directx::orthographic(
                    -w,
                    w,
                    -h,
                    h,
                    -d * 10.0 - 10.0,
                    d * 10.0 + 10.0,
                )
            }
        }
    }

    /// `proj · view`.
    #[must_use]
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        self.proj(aspect) * self.view()
    }

    /// Where `p` lands in an image of `width × height` pixels: `(x, y)` with the origin at the
    /// top-left corner and y down (pixel centres at half-integers), and the depth in 0..1.
    /// `None` behind the camera.
    #[must_use]
    pub fn project(&self, p: DVec3, width: u32, height: u32) -> Option<(f32, f32, f32)> {
        let clip = self.view_proj(width as f32 / height as f32) * p.as_vec3().extend(1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.xyz() / clip.w;
        Some((
            (ndc.x * 0.5 + 0.5) * width as f32,
            (0.5 - ndc.y * 0.5) * height as f32,
            ndc.z,
        ))
    }

    /// The unit viewing direction (eye → target).
    #[must_use]
    pub fn direction(&self) -> Vec3 {
        (self.target - self.eye).normalize().as_vec3()
    }

    /// Whether the projection is orthographic.
    #[must_use]
    pub fn is_orthographic(&self) -> bool {
        matches!(self.projection, Projection::Orthographic { .. })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn target_projects_to_the_centre_and_up_is_up() {
        let c = Camera::perspective(DVec3::new(5.0, 0.0, 0.0), DVec3::ZERO, DVec3::Z, 40.0);
        let (x, y, z) = c.project(DVec3::ZERO, 200, 100).unwrap();
        assert!((x - 100.0).abs() < 1e-4 && (y - 50.0).abs() < 1e-4 && z > 0.0 && z < 1.0);
        let (_, y_up, _) = c.project(DVec3::new(0.0, 0.0, 0.5), 200, 100).unwrap();
        assert!(y_up < 50.0, "up is towards the top of the image");
        // right-handed: looking along −x with z up, +y is to the right (forward × up)
        let (x_r, _, _) = c.project(DVec3::new(0.0, 0.5, 0.0), 200, 100).unwrap();
        assert!(x_r > 100.0);
        assert!(c.project(DVec3::new(10.0, 0.0, 0.0), 200, 100).is_none());
    }
}
