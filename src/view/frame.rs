//! One frame of the viewer: the egui panel run over the edit and the playback, the 3-D view
//! drawn at full quality (or, while it moves, at half resolution), the panel painted over it,
//! then the panel's edits and the chosen example applied.

use super::panel::{key_labels, panel};
use super::passes::{color_pass, Moving};
use super::state::{App, EXAMPLES};

impl App {
    pub fn draw(&mut self) {
        self.update_scene();
        let cam = self.camera();
        let info = self.info();
        let Some(g) = self.gfx.as_mut() else { return };
        let frame = match g.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => return,
            wgpu::CurrentSurfaceTexture::Outdated
            | wgpu::CurrentSurfaceTexture::Lost
            | wgpu::CurrentSurfaceTexture::Validation => {
                // recover: reconfigure and try again next frame
                g.surface.configure(g.gpu.device(), &g.config);
                g.window.request_redraw();
                return;
            }
        };
        let view = frame.texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(g.view_format),
            ..Default::default()
        });
        let mut enc = g.gpu.device().create_command_encoder(&Default::default());
        // the panel first, to know how much of the window it takes
        let raw = g.egui_state.take_egui_input(&g.window);
        let mut edit = self.edit.clone();
        let mut play = self.play;
        let mut changed = false;
        let mut panel_width = 0.0f32;
        let labels: Vec<(glam::DVec3, String, [u8; 4])> = g
            .scene
            .as_ref()
            .map(|(b, _)| {
                b.labels
                    .iter()
                    .map(|l| (l.at, l.text.clone(), l.color.to_u8()))
                    .collect()
            })
            .unwrap_or_default();
        let (ww, wh) = (g.config.width as f32, g.config.height as f32);
        let show_panel = self.opts.panel;
        let mut example = None;
        let mut out = g.egui_ctx.run_ui(raw, |ui| {
            if show_panel {
                let (c, w) = panel(ui, &mut edit, &mut play, &info, &mut example);
                changed = c;
                panel_width = w;
            }
            if let Some(cam) = cam {
                key_labels(ui, &cam, &labels, panel_width, (ww, wh));
            }
        });
        let x0 = (panel_width * out.pixels_per_point)
            .min(g.config.width as f32 - 1.0)
            .max(0.0);
        let vp = Some((x0, 0.0, g.config.width as f32 - x0, g.config.height as f32));
        let view_now = cam.map(|c| (c, self.play.t));
        let moving = view_now.is_some() && view_now != self.last_view;
        self.last_view = view_now;
        if moving && g.renderer.samples() > 1 {
            // one more frame when the view stops: drawn at full quality
            g.window.request_redraw();
        }
        if let (Some((_, gs)), Some(cam)) = (g.scene.as_ref(), cam) {
            let dv = g.targets.depth.create_view(&Default::default());
            let size = (g.config.width, g.config.height);
            if moving && g.renderer.samples() > 1 {
                let stale = g.moving.as_ref().is_none_or(|m| {
                    m.size != (size.0.div_ceil(2).max(1), size.1.div_ceil(2).max(1))
                });
                if stale {
                    g.moving = Some(Moving::new(&g.gpu, &g.renderer, &g.config, g.view_format));
                }
                if let (Some(m), Some(vp)) = (&g.moving, vp) {
                    m.encode(&g.gpu, &mut enc, gs, &cam, size, vp, &view);
                }
            } else {
                match &g.targets.color {
                    Some(c) => {
                        let cv = c.create_view(&Default::default());
                        let rv = g
                            .targets
                            .resolve
                            .as_ref()
                            .map(|(t, _, _)| t.create_view(&Default::default()));
                        g.renderer.encode_in(
                            &g.gpu,
                            &mut enc,
                            gs,
                            &cam,
                            &cv,
                            Some(rv.as_ref().unwrap_or(&view)),
                            &dv,
                            size,
                            vp,
                        );
                        if let Some((_, blit, bind)) = &g.targets.resolve {
                            blit.draw(&mut enc, bind, &view, None);
                        }
                    }
                    None => g
                        .renderer
                        .encode_in(&g.gpu, &mut enc, gs, &cam, &view, None, &dv, size, vp),
                }
            }
        }
        g.egui_state
            .handle_platform_output(&g.window, std::mem::take(&mut out.platform_output));
        let jobs = g
            .egui_ctx
            .tessellate(std::mem::take(&mut out.shapes), out.pixels_per_point);
        let mut td = std::mem::take(&mut out.textures_delta);
        // a texture changed in place would leave the cached panel stale
        let textures_changed = !td.set.is_empty();
        for (id, deltas) in td.set.drain() {
            for d in &deltas {
                g.egui_renderer
                    .update_texture(g.gpu.device(), g.gpu.queue(), id, d);
            }
        }
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [g.config.width, g.config.height],
            pixels_per_point: out.pixels_per_point,
        };
        // the panel's columns (its antialiased edge included) from the cache where they are
        // as they were; the rest (key labels, pop-ups) painted on the frame
        let panel_px = (x0.ceil() as u32).min(g.config.width);
        let jobs = match g.panel.as_mut() {
            Some(cache) if panel_px > 0 && !textures_changed => cache.take(
                &g.gpu,
                &mut g.egui_renderer,
                jobs,
                panel_px,
                &screen,
                &mut enc,
                &frame.texture,
            ),
            Some(cache) => {
                cache.key = None;
                jobs
            }
            None => jobs,
        };
        let extra =
            g.egui_renderer
                .update_buffers(g.gpu.device(), g.gpu.queue(), &mut enc, &jobs, &screen);
        {
            let mut pass =
                color_pass(&mut enc, "panel", &view, wgpu::LoadOp::Load).forget_lifetime();
            g.egui_renderer.render(&mut pass, &jobs, &screen);
        }
        g.gpu
            .queue()
            .submit(extra.into_iter().chain([enc.finish()]));
        for id in td.free.drain() {
            g.egui_renderer.free_texture(&id);
        }
        g.window.pre_present_notify();
        g.gpu.queue().present(frame);
        self.play = play;
        if changed {
            self.edit = edit;
            self.rebuild();
        }
        if let Some((name, text)) = example.and_then(|i| EXAMPLES.get(i)) {
            // the examples build (tests/it/scenes.rs); a failure stays in the panel
            let _ = self.load(&format!("{name}.toml"), text);
        }
    }
}
