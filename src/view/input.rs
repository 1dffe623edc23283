//! The viewer's input: winit's window events (the same on a native window and on the
//! browser's canvas) as the orbit camera's and the playback's actions.

use crate::render::orbit::{Action, Button, Input, Key};
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::keyboard::{Key as WKey, NamedKey};

/// The action of a pointer, wheel or key event that egui did not take (`consumed`), at
/// `now` seconds (for double clicks); `None` for the events the shell handles itself.
pub(super) fn action(
    input: &mut Input,
    event: &WindowEvent,
    consumed: bool,
    now: f64,
) -> Option<Action> {
    match event {
        WindowEvent::CloseRequested => Some(Action::Quit),
        WindowEvent::ModifiersChanged(m) => {
            input.set_shift(m.state().shift_key());
            None
        }
        WindowEvent::CursorMoved { position, .. } if !consumed => {
            input.moved(position.x, position.y)
        }
        WindowEvent::MouseInput { state, button, .. } if !consumed => {
            let b = match button {
                MouseButton::Left => Some(Button::Left),
                MouseButton::Right => Some(Button::Right),
                MouseButton::Middle => Some(Button::Middle),
                _ => None,
            };
            b.and_then(|b| input.button(b, *state == ElementState::Pressed, now))
        }
        WindowEvent::MouseWheel { delta, .. } if !consumed => input.wheel(match delta {
            MouseScrollDelta::LineDelta(_, y) => *y as f64,
            MouseScrollDelta::PixelDelta(p) => p.y / 50.0,
        }),
        WindowEvent::KeyboardInput { event: k, .. }
            if !consumed && k.state == ElementState::Pressed =>
        {
            let key = match &k.logical_key {
                WKey::Named(NamedKey::Space) => Key::Space,
                WKey::Named(NamedKey::ArrowLeft) => Key::Left,
                WKey::Named(NamedKey::ArrowRight) => Key::Right,
                WKey::Named(NamedKey::Escape) => Key::Escape,
                WKey::Character(s) => s.chars().next().map_or(Key::Other, Key::Char),
                _ => Key::Other,
            };
            input.key(key)
        }
        _ => None,
    }
}
