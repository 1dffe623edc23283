//! The orbit camera of the viewer and the animations, and the mapping from mouse and keys to
//! camera and playback actions. Pure logic, tested without a window.

use super::camera::{Camera, Projection};
use glam::DVec3;

/// A camera orbiting `target` at `distance`, at azimuth `yaw` about the `up` axis and
/// elevation `pitch` above the plane orthogonal to it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    pub target: DVec3,
    pub distance: f64,
    pub yaw: f64,
    pub pitch: f64,
    pub up: DVec3,
    pub fov: f32,
    home: (DVec3, f64, f64, f64),
}

/// Elevation limit, so that the view direction never becomes parallel to `up`.
pub const MAX_PITCH: f64 = 1.55;

impl OrbitCamera {
    /// The horizontal basis `(e1, e2)` orthogonal to `up`.
    fn basis(up: DVec3) -> (DVec3, DVec3) {
        let e1 = up.any_orthonormal_vector();
        (e1, up.cross(e1))
    }

    /// The orbit camera that sees what `cam` sees (perspective).
    #[must_use]
    pub fn from_camera(cam: &Camera) -> OrbitCamera {
        let up = cam.up.normalize_or(DVec3::Z);
        let d = cam.eye - cam.target;
        let distance = d.length().max(1e-6);
        let (e1, e2) = Self::basis(up);
        let pitch = (d.dot(up) / distance)
            .clamp(-1.0, 1.0)
            .asin()
            .clamp(-MAX_PITCH, MAX_PITCH);
        let yaw = d.dot(e2).atan2(d.dot(e1));
        let fov = match cam.projection {
            Projection::Perspective { fov_deg } => fov_deg,
            Projection::Orthographic { .. } => 30.0,
        };
        OrbitCamera {
            target: cam.target,
            distance,
            yaw,
            pitch,
            up,
            fov,
            home: (cam.target, distance, yaw, pitch),
        }
    }

    /// The eye position.
    #[must_use]
    pub fn eye(&self) -> DVec3 {
        let (e1, e2) = Self::basis(self.up);
        let h = e1 * self.yaw.cos() + e2 * self.yaw.sin();
        self.target + (h * self.pitch.cos() + self.up * self.pitch.sin()) * self.distance
    }

    #[must_use]
    pub fn camera(&self) -> Camera {
        Camera::perspective(self.eye(), self.target, self.up, self.fov)
    }

    /// Drag by `(dx, dy)` pixels: turn about the up axis and tilt.
    pub fn rotate(&mut self, dx: f64, dy: f64) {
        self.yaw -= dx * 0.008;
        self.pitch = (self.pitch + dy * 0.008).clamp(-MAX_PITCH, MAX_PITCH);
    }

    /// Turn about the up axis by `deg` degrees.
    pub fn orbit(&mut self, deg: f64) {
        self.yaw += deg.to_radians();
    }

    /// Scroll by `lines`: positive zooms in.
    pub fn zoom(&mut self, lines: f64) {
        self.distance = (self.distance * 0.88f64.powf(lines)).clamp(1e-3, 1e6);
    }

    /// Move the target with the picture by `(dx, dy)` pixels of a view `height` pixels high.
    pub fn pan(&mut self, dx: f64, dy: f64, height: f64) {
        let cam = self.camera();
        let f = (cam.target - cam.eye).normalize();
        let right = f.cross(self.up).normalize_or(DVec3::X);
        let upv = right.cross(f);
        let per_px =
            2.0 * self.distance * ((self.fov as f64).to_radians() * 0.5).tan() / height.max(1.0);
        self.target += (-right * dx + upv * dy) * per_px;
    }

    /// Back to where it started.
    pub fn reset(&mut self) {
        (self.target, self.distance, self.yaw, self.pitch) = self.home;
    }
}

/// What an input means.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    Rotate(f64, f64),
    Pan(f64, f64),
    Zoom(f64),
    Reset,
    TogglePlay,
    Step(i32),
    Faster,
    Slower,
    Screenshot,
    Quit,
}

/// A key, abstracted from the windowing library.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Key {
    Space,
    Left,
    Right,
    Escape,
    Char(char),
    Other,
}

/// Mouse buttons that matter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Button {
    Left,
    Right,
    Middle,
}

/// Pointer and modifier state, turning raw events into [`Action`]s.
#[derive(Clone, Debug, Default)]
pub struct Input {
    left: bool,
    right: bool,
    middle: bool,
    shift: bool,
    last: Option<(f64, f64)>,
    last_click: Option<f64>,
}

/// Two clicks closer than this (seconds) are a double click.
pub const DOUBLE_CLICK: f64 = 0.35;

impl Input {
    pub fn set_shift(&mut self, on: bool) {
        self.shift = on;
    }

    /// A button pressed (`down`) or released at time `now` (seconds).
    pub fn button(&mut self, b: Button, down: bool, now: f64) -> Option<Action> {
        match b {
            Button::Left => self.left = down,
            Button::Right => self.right = down,
            Button::Middle => self.middle = down,
        }
        if b == Button::Left && down {
            let double = self.last_click.is_some_and(|t| now - t < DOUBLE_CLICK);
            self.last_click = if double { None } else { Some(now) };
            if double {
                return Some(Action::Reset);
            }
        }
        None
    }

    /// The pointer moved to `(x, y)`: left-drag rotates, right-, middle- or shift-drag pans.
    pub fn moved(&mut self, x: f64, y: f64) -> Option<Action> {
        let prev = self.last.replace((x, y));
        let (px, py) = prev?;
        let (dx, dy) = (x - px, y - py);
        if self.right || self.middle || (self.left && self.shift) {
            Some(Action::Pan(dx, dy))
        } else if self.left {
            Some(Action::Rotate(dx, dy))
        } else {
            None
        }
    }

    /// The wheel turned by `lines` (up is positive).
    pub fn wheel(&mut self, lines: f64) -> Option<Action> {
        (lines != 0.0).then_some(Action::Zoom(lines))
    }

    /// A key pressed.
    pub fn key(&mut self, k: Key) -> Option<Action> {
        match k {
            Key::Space => Some(Action::TogglePlay),
            Key::Left => Some(Action::Step(-1)),
            Key::Right => Some(Action::Step(1)),
            Key::Escape => Some(Action::Quit),
            Key::Char('r') | Key::Char('R') => Some(Action::Reset),
            Key::Char('s') | Key::Char('S') => Some(Action::Screenshot),
            Key::Char('+') | Key::Char('=') => Some(Action::Faster),
            Key::Char('-') => Some(Action::Slower),
            _ => None,
        }
    }
}

/// Playback of the model along the curve: the global parameter `t ∈ [0, end]` advancing at
/// `speed` per second, looping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Playback {
    pub t: f64,
    pub end: f64,
    pub playing: bool,
    /// Global-parameter units per second.
    pub speed: f64,
    /// Step of the arrow keys.
    pub step: f64,
}

impl Playback {
    #[must_use]
    pub fn new(end: f64) -> Playback {
        Playback {
            t: 0.0,
            end,
            playing: false,
            speed: 0.5,
            step: end / 64.0,
        }
    }

    /// Advances by `dt` seconds if playing.
    pub fn advance(&mut self, dt: f64) {
        if self.playing && self.end > 0.0 {
            self.t = (self.t + self.speed * dt)
                .rem_euclid(self.end + 1e-12)
                .min(self.end);
        }
    }

    pub fn apply(&mut self, a: Action) {
        match a {
            Action::TogglePlay => self.playing = !self.playing,
            Action::Step(k) => self.t = (self.t + k as f64 * self.step).clamp(0.0, self.end),
            Action::Faster => self.speed *= 1.5,
            Action::Slower => self.speed /= 1.5,
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cam() -> Camera {
        Camera::perspective(
            DVec3::new(3.0, 2.0, 1.5),
            DVec3::new(0.1, 0.0, 0.2),
            DVec3::Z,
            30.0,
        )
    }

    #[test]
    fn the_orbit_camera_reproduces_the_camera_it_came_from() {
        let o = OrbitCamera::from_camera(&cam());
        assert!((o.eye() - cam().eye).length() < 1e-12);
        let m = OrbitCamera::from_camera(&Camera::perspective(
            DVec3::new(2.0, 0.5, 0.3),
            DVec3::X,
            DVec3::X,
            30.0,
        ));
        assert!(
            (m.eye() - DVec3::new(2.0, 0.5, 0.3)).length() < 1e-12,
            "timelike x up"
        );
    }

    #[test]
    fn orbiting_keeps_distance_and_height_and_turns_about_up() {
        let mut o = OrbitCamera::from_camera(&cam());
        let (d0, h0) = (
            (o.eye() - o.target).length(),
            (o.eye() - o.target).dot(DVec3::Z),
        );
        let before = o.eye() - o.target;
        o.orbit(90.0);
        let after = o.eye() - o.target;
        assert!(((after.length()) - d0).abs() < 1e-12 && (after.dot(DVec3::Z) - h0).abs() < 1e-12);
        let (bh, ah) = (
            DVec3::new(before.x, before.y, 0.0),
            DVec3::new(after.x, after.y, 0.0),
        );
        assert!(bh.dot(ah).abs() < 1e-9, "a quarter turn");
        assert!(bh.cross(ah).z > 0.0, "counter-clockwise about up");
        o.reset();
        assert!((o.eye() - cam().eye).length() < 1e-12);
    }

    #[test]
    fn zoom_pan_and_pitch_limits() {
        let mut o = OrbitCamera::from_camera(&cam());
        let d = o.distance;
        o.zoom(1.0);
        assert!(o.distance < d);
        o.zoom(-1.0);
        assert!((o.distance - d).abs() < 1e-12);
        o.rotate(0.0, 1e6);
        assert!(o.pitch <= MAX_PITCH);
        let t = o.target;
        o.pan(10.0, 0.0, 500.0);
        assert!((o.target - t).length() > 0.0);
        let c = o.camera();
        let (x, _, _) = c.project(t, 500, 500).unwrap();
        assert!(
            x > 250.0,
            "the old target moves right when the picture is dragged right"
        );
    }

    #[test]
    fn input_maps_to_actions() {
        let mut i = Input::default();
        assert_eq!(i.moved(10.0, 10.0), None);
        i.button(Button::Left, true, 0.0);
        assert_eq!(i.moved(15.0, 12.0), Some(Action::Rotate(5.0, 2.0)));
        i.set_shift(true);
        assert_eq!(i.moved(16.0, 12.0), Some(Action::Pan(1.0, 0.0)));
        i.set_shift(false);
        i.button(Button::Left, false, 0.1);
        assert_eq!(
            i.button(Button::Left, true, 0.2),
            Some(Action::Reset),
            "double click"
        );
        i.button(Button::Left, false, 0.25);
        assert_eq!(i.button(Button::Left, true, 2.0), None);
        i.button(Button::Left, false, 2.0);
        i.button(Button::Right, true, 3.0);
        assert_eq!(i.moved(20.0, 20.0), Some(Action::Pan(4.0, 8.0)));
        assert_eq!(i.wheel(2.0), Some(Action::Zoom(2.0)));
        assert_eq!(i.key(Key::Space), Some(Action::TogglePlay));
        assert_eq!(i.key(Key::Char('s')), Some(Action::Screenshot));
        assert_eq!(i.key(Key::Escape), Some(Action::Quit));
        assert_eq!(i.key(Key::Char('r')), Some(Action::Reset));
    }

    #[test]
    fn playback_loops_and_steps() {
        let mut p = Playback::new(3.0);
        p.advance(1.0);
        assert_eq!(p.t, 0.0, "paused");
        p.apply(Action::TogglePlay);
        p.advance(2.0);
        assert!((p.t - 1.0).abs() < 1e-12);
        p.advance(10.0);
        assert!(p.t >= 0.0 && p.t <= 3.0);
        p.apply(Action::TogglePlay);
        p.t = 3.0;
        p.apply(Action::Step(1));
        assert_eq!(p.t, 3.0);
        p.apply(Action::Step(-1));
        assert!(p.t < 3.0);
    }
}
