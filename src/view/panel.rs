//! The egui panel: the curve's space, method, variant, samples and keys (edited live), the
//! display toggles, the playback, and the key labels over the 3-D view.

use super::state::{example_keys, Edit, EXAMPLES};
use crate::render::camera::Camera;
use crate::render::orbit::Playback;
use crate::render::scene;
use crate::{Method, Space, Variant};

/// `example` is set to the index in [`EXAMPLES`] of a scene chosen from the menu.
pub(super) fn panel(
    ui: &mut egui::Ui,
    e: &mut Edit,
    play: &mut Playback,
    info: &str,
    example: &mut Option<usize>,
) -> (bool, f32) {
    let before = e.clone();
    let r = egui::Panel::left("controls").show(ui, |ui| {
        ui.heading("slerpscope");
        egui::ComboBox::from_label("example").selected_text("open…").show_ui(ui, |ui| {
            for (i, (name, _)) in EXAMPLES.iter().enumerate() {
                if ui.selectable_label(false, *name).clicked() {
                    *example = Some(i);
                }
            }
        });
        egui::ComboBox::from_label("space").selected_text(e.curve.space.name()).show_ui(ui, |ui| {
            for s in Space::ALL {
                ui.selectable_value(&mut e.curve.space, s, s.name());
            }
        });
        egui::ComboBox::from_label("method").selected_text(e.curve.method.name()).show_ui(ui, |ui| {
            for m in Method::ALL {
                ui.selectable_value(&mut e.curve.method, m, m.name());
            }
        });
        egui::ComboBox::from_label("variant").selected_text(e.curve.variant.name()).show_ui(ui, |ui| {
            for v in Variant::ALL {
                ui.selectable_value(&mut e.curve.variant, v, v.name());
            }
        });
        ui.add(egui::Slider::new(&mut e.curve.samples, 2..=2000).text("samples").logarithmic(true));
        ui.checkbox(&mut e.curve.reparam, "reparametrise by angle");
        ui.checkbox(&mut e.curve.normalize, "normalize keys");
        ui.separator();
        let mut timed = e.times.is_some();
        if ui.checkbox(&mut timed, "key times (else 0, 1, …)").changed() {
            e.times = timed.then(|| (0..e.curve.keys.len()).map(|i| i as f64).collect());
        }
        ui.label(format!(
            "keys ({}{})",
            if timed { "time; " } else { "" },
            e.curve.space.coordinate_names().join(", ")
        ));
        let mut remove = None;
        for (i, k) in e.curve.keys.iter_mut().enumerate() {
            ui.horizontal(|ui| {
                ui.label(format!("q{}", scene::subscript(i)));
                if let Some(t) = e.times.as_mut().and_then(|t| t.get_mut(i)) {
                    ui.add(egui::DragValue::new(t).speed(0.01).max_decimals(4).prefix("t "));
                }
                for v in k.iter_mut() {
                    ui.add(egui::DragValue::new(v).speed(0.01).max_decimals(4));
                }
                if ui.small_button("✕").clicked() {
                    remove = Some(i);
                }
            });
        }
        if let Some(i) = remove {
            e.curve.keys.remove(i);
            if let Some(t) = e.times.as_mut().filter(|t| i < t.len()) {
                t.remove(i);
            }
        }
        ui.horizontal(|ui| {
            if ui.button("add key").clicked() {
                let mut k = e.curve.keys.last().cloned().unwrap_or_else(|| example_keys(e.curve.space)[0].clone());
                if let Some(v) = k.last_mut() {
                    *v += 0.2;
                }
                e.curve.keys.push(k);
                e.curve.normalize = true;
                if let Some(t) = e.times.as_mut() {
                    t.push(t.last().map_or(0.0, |l| l + 1.0));
                }
            }
            if ui.button("example keys").clicked() {
                e.curve.keys = example_keys(e.curve.space);
                e.curve.normalize = true;
                if let Some(t) = e.times.as_mut() {
                    *t = (0..e.curve.keys.len()).map(|i| i as f64).collect();
                }
            }
        });
        ui.separator();
        ui.checkbox(&mut e.show_surface, "surface");
        ui.checkbox(&mut e.show_grid, "grid");
        ui.checkbox(&mut e.show_cone, "light cone");
        ui.checkbox(&mut e.show_inner, "inner quadrangle points");
        ui.checkbox(&mut e.show_model, "model");
        ui.separator();
        ui.horizontal(|ui| {
            if ui.button(if play.playing { "pause" } else { "play" }).clicked() {
                play.playing = !play.playing;
            }
            ui.add(egui::Slider::new(&mut play.speed, 0.05..=5.0).text("speed").logarithmic(true));
        });
        ui.add(egui::Slider::new(&mut play.t, 0.0..=play.end.max(1e-9)).text("t"));
        ui.label(info);
        if let Some(err) = &e.error {
            ui.colored_label(egui::Color32::from_rgb(200, 40, 40), err.to_string());
        }
        ui.small("drag: turn · right/shift-drag: pan · wheel: zoom · R or double-click: reset · space: play · ←/→: step · S: screenshot · Esc: quit");
    });
    (*e != before, r.response.rect.width())
}

/// The key labels over the 3-D view (right of a panel `panel_width` points wide, in a window
/// of `window` pixels), where `cam` projects the keys.
pub(super) fn key_labels(
    ui: &mut egui::Ui,
    cam: &Camera,
    labels: &[(glam::DVec3, String, [u8; 4])],
    panel_width: f32,
    (ww, wh): (f32, f32),
) {
    let ppp = ui.ctx().pixels_per_point();
    let x0 = panel_width * ppp;
    let painter = ui.ctx().layer_painter(egui::LayerId::new(
        egui::Order::Foreground,
        egui::Id::unique("labels"),
    ));
    for (at, text, c) in labels {
        if let Some((x, y, z)) = cam.project(*at, (ww - x0).max(1.0) as u32, wh as u32) {
            if (0.0..=1.0).contains(&z) {
                let pos = egui::pos2((x0 + x) / ppp + 8.0, y / ppp - 10.0);
                painter.text(
                    pos,
                    egui::Align2::LEFT_CENTER,
                    text,
                    egui::FontId::proportional(15.0),
                    egui::Color32::from_rgb(c[0], c[1], c[2]),
                );
            }
        }
    }
}
