//! Where the text of a picture goes: the font size, the legend's box at the top left, the
//! caption's lines at the bottom, the band between them that the camera frames the subject
//! in, and the key labels, each placed next to its point where it overprints no other label,
//! no marker, neither the legend nor the caption (a greedy placement over eight positions
//! around the point). The GPU pictures ([`crate::picture`]) and the vector figures
//! ([`crate::svg`]) both draw from this layout, so they agree.

use crate::camera::Camera;
use crate::color::Color;
use crate::text::text_width;
pub use crate::text::typeset;
use glam::DVec3;

/// Font size in pixels for a picture of `w × h`.
#[must_use]
pub fn font_px(w: u32, h: u32) -> f32 {
    (w.min(h) as f32 / 40.0).clamp(10.0, 30.0)
}

/// An axis-aligned rectangle in pixels (y down).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    pub x0: f32,
    pub y0: f32,
    pub x1: f32,
    pub y1: f32,
}

impl Rect {
    /// The area that `self` and `o` share (0 when they are apart).
    #[must_use]
    pub fn overlap(&self, o: &Rect) -> f32 {
        let w = (self.x1.min(o.x1) - self.x0.max(o.x0)).max(0.0);
        let h = (self.y1.min(o.y1) - self.y0.max(o.y0)).max(0.0);
        w * h
    }

    fn area(&self) -> f32 {
        (self.x1 - self.x0).max(0.0) * (self.y1 - self.y0).max(0.0)
    }

    fn contains(&self, x: f32, y: f32) -> bool {
        x >= self.x0 && x <= self.x1 && y >= self.y0 && y <= self.y1
    }
}

/// The legend's geometry: its box, the height of one entry, the padding.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegendBox {
    pub rect: Rect,
    pub line: f32,
    pub pad: f32,
}

/// The legend's box for `legend` at font size `size`, at the top left (8 px in); `None`
/// without entries.
pub fn legend_box(legend: &[(Color, String)], size: f32) -> Option<LegendBox> {
    if legend.is_empty() {
        return None;
    }
    let pad = 0.5 * size;
    let line = 1.35 * size;
    let wmax = legend
        .iter()
        .map(|(_, t)| text_width(&typeset(t), size))
        .fold(0.0, f32::max);
    let bw = wmax + 3.0 * size + 2.0 * pad;
    let bh = legend.len() as f32 * line + 2.0 * pad;
    Some(LegendBox {
        rect: Rect {
            x0: 8.0,
            y0: 8.0,
            x1: 8.0 + bw,
            y1: 8.0 + bh,
        },
        line,
        pad,
    })
}

/// The legend's height in pixels (0 without entries) for `n` entries at font size `size`,
/// with the 8 px above it.
#[must_use]
pub fn legend_height(n: usize, size: f32) -> f32 {
    if n == 0 {
        0.0
    } else {
        8.0 + n as f32 * 1.35 * size + size
    }
}

/// The caption's lines (typeset, wrapped to 94% of the width `w`) and the baseline of each.
#[must_use]
pub fn caption(title: &str, size: f32, w: u32, h: u32) -> Vec<(String, f32)> {
    let lines = wrap(&typeset(title), size * 1.05, 0.94 * w as f32);
    let n = lines.len() as f32;
    lines
        .into_iter()
        .enumerate()
        .map(|(i, l)| {
            let y = h as f32 - 0.6 * size - (n - 1.0 - i as f32) * 1.3 * size;
            (l, y)
        })
        .collect()
}

/// The height in pixels the caption `title` takes at the bottom of a picture of `w × h`.
#[must_use]
pub fn caption_height(title: Option<&str>, w: u32, h: u32) -> f32 {
    let size = font_px(w, h);
    match title {
        Some(t) if !t.trim().is_empty() => {
            let n = caption(t, size, w, h).len() as f32;
            0.6 * size + (n - 1.0) * 1.3 * size + 1.05 * size
        }
        _ => 0.0,
    }
}

/// The rows of a picture of `size` left for the subject: from the legend's bottom to the
/// caption's top, in pixels (`legend` entries, the caption `title`).
#[must_use]
pub fn free_band(size: (u32, u32), legend: usize, title: Option<&str>) -> (f32, f32) {
    let (w, h) = size;
    let f = font_px(w, h);
    let top = legend_height(legend, f);
    let bottom = h as f32 - caption_height(title, w, h);
    (top.min(h as f32 * 0.45), bottom.max(h as f32 * 0.55))
}

/// Breaks `text` into lines no wider than `max` pixels at `size` (at spaces).
#[must_use]
pub fn wrap(text: &str, size: f32, max: f32) -> Vec<String> {
    let mut lines = Vec::new();
    let mut cur = String::new();
    for word in text.split(' ') {
        let trial = if cur.is_empty() {
            word.to_string()
        } else {
            format!("{cur} {word}")
        };
        if text_width(&trial, size) > max && !cur.is_empty() {
            lines.push(std::mem::replace(&mut cur, word.to_string()));
        } else {
            cur = trial;
        }
    }
    if !cur.is_empty() {
        lines.push(cur);
    }
    lines
}

/// A label placed in the picture: its text (typeset), the left end of its baseline, its
/// colour.
#[derive(Clone, Debug, PartialEq)]
pub struct PlacedLabel {
    pub x: f32,
    pub y: f32,
    pub text: String,
    pub color: Color,
}

/// What labels are placed among: the picture's size, its legend and caption, the balls
/// drawn at points (centre, radius) and the curves' samples.
pub struct Scenery<'a> {
    pub size: (u32, u32),
    pub legend: &'a [(Color, String)],
    pub title: Option<&'a str>,
    pub markers: &'a [(DVec3, f64)],
    pub samples: Vec<DVec3>,
    /// The triangles of the models drawn, which a label should not cover either.
    pub solids: Vec<[DVec3; 3]>,
}

/// Which cells of a grid over the picture the models' triangles cover, with a summed-area
/// table for the covered area of a rectangle.
struct Occupancy {
    cell: f32,
    cols: usize,
    rows: usize,
    /// `sum[(r, c)]`: covered cells above and left of cell (r, c), `(rows+1)·(cols+1)`.
    sum: Vec<u32>,
}

impl Occupancy {
    fn new(
        tris: impl Iterator<Item = [(f32, f32); 3]>,
        (w, h): (u32, u32),
        cell: f32,
    ) -> Occupancy {
        let cols = ((w as f32 / cell).ceil() as usize).max(1);
        let rows = ((h as f32 / cell).ceil() as usize).max(1);
        let mut hit = vec![false; cols * rows];
        for [a, b, c] in tris {
            let edge = |p: (f32, f32), q: (f32, f32), x: f32, y: f32| {
                (q.0 - p.0) * (y - p.1) - (q.1 - p.1) * (x - p.0)
            };
            let area = edge(a, b, c.0, c.1);
            if area.abs() < 1e-6 {
                continue;
            }
            let lo = |v: f32| ((v / cell).floor().max(0.0)) as usize;
            let (x0, x1) = (
                lo(a.0.min(b.0).min(c.0)),
                lo(a.0.max(b.0).max(c.0)).min(cols - 1),
            );
            let (y0, y1) = (
                lo(a.1.min(b.1).min(c.1)),
                lo(a.1.max(b.1).max(c.1)).min(rows - 1),
            );
            for r in y0..=y1 {
                for col in x0..=x1 {
                    let (x, y) = ((col as f32 + 0.5) * cell, (r as f32 + 0.5) * cell);
                    let (e0, e1, e2) = (edge(a, b, x, y), edge(b, c, x, y), edge(c, a, x, y));
                    let inside = if area > 0.0 {
                        e0 >= 0.0 && e1 >= 0.0 && e2 >= 0.0
                    } else {
                        e0 <= 0.0 && e1 <= 0.0 && e2 <= 0.0
                    };
                    if inside {
                        hit[r * cols + col] = true;
                    }
                }
            }
        }
        let mut sum = vec![0u32; (rows + 1) * (cols + 1)];
        for r in 0..rows {
            for c in 0..cols {
                sum[(r + 1) * (cols + 1) + c + 1] = u32::from(hit[r * cols + c])
                    + sum[r * (cols + 1) + c + 1]
                    + sum[(r + 1) * (cols + 1) + c]
                    - sum[r * (cols + 1) + c];
            }
        }
        Occupancy {
            cell,
            cols,
            rows,
            sum,
        }
    }

    /// The covered area (pixels²) of the cells whose centres lie in `r`.
    fn area(&self, r: &Rect) -> f32 {
        let idx = |v: f32, n: usize| ((v / self.cell - 0.5).ceil().max(0.0) as usize).min(n);
        let (c0, c1) = (idx(r.x0, self.cols), idx(r.x1, self.cols));
        let (r0, r1) = (idx(r.y0, self.rows), idx(r.y1, self.rows));
        if c1 <= c0 || r1 <= r0 {
            return 0.0;
        }
        let w = self.cols + 1;
        let n = self.sum[r1 * w + c1] + self.sum[r0 * w + c0]
            - self.sum[r0 * w + c1]
            - self.sum[r1 * w + c0];
        n as f32 * self.cell * self.cell
    }
}

/// Places `labels` (anchor, text, colour) of a picture seen by `camera`: each at the first of
/// eight positions around its point (up-right first, as a reader expects) at five distances
/// that costs least, the cost being the area it shares with labels placed before it, the
/// markers (keys, inner points, sample dots), the legend, the caption and the outside of the
/// picture, and, less, the curves' samples and the models' vertices it covers. Labels behind the camera are left
/// out.
pub fn place_labels(
    labels: &[(DVec3, &str, Color)],
    scenery: &Scenery,
    camera: &Camera,
) -> Vec<PlacedLabel> {
    let (w, h) = scenery.size;
    let size = font_px(w, h);
    let mut blocked: Vec<Rect> = Vec::new();
    if let Some(lb) = legend_box(scenery.legend, size) {
        blocked.push(lb.rect);
    }
    if let Some(t) = scenery.title {
        let top = h as f32 - caption_height(Some(t), w, h);
        blocked.push(Rect {
            x0: 0.0,
            y0: top,
            x1: w as f32,
            y1: h as f32,
        });
    }
    // the screen radius of a ball of world radius r at p
    let right = camera
        .direction()
        .as_dvec3()
        .cross(camera.up)
        .normalize_or(DVec3::X);
    let disc = |p: DVec3, r: f64| -> Option<(f32, f32, f32)> {
        let (x, y, z) = camera.project(p, w, h)?;
        if !(0.0..=1.0).contains(&z) {
            return None;
        }
        let rr = camera
            .project(p + right * r, w, h)
            .map_or(0.0, |(x2, y2, _)| {
                ((x2 - x).powi(2) + (y2 - y).powi(2)).sqrt()
            });
        Some((x, y, rr))
    };
    let markers: Vec<Rect> = scenery
        .markers
        .iter()
        .filter_map(|(p, r)| disc(*p, *r))
        .map(|(x, y, r)| Rect {
            x0: x - r,
            y0: y - r,
            x1: x + r,
            y1: y + r,
        })
        .collect();
    let samples: Vec<(f32, f32)> = scenery
        .samples
        .iter()
        .filter_map(|p| disc(*p, 0.0).map(|(x, y, _)| (x, y)))
        .collect();
    let solids = Occupancy::new(
        scenery.solids.iter().filter_map(|t| {
            let a = disc(t[0], 0.0)?;
            let b = disc(t[1], 0.0)?;
            let c = disc(t[2], 0.0)?;
            Some([(a.0, a.1), (b.0, b.1), (c.0, c.1)])
        }),
        (w, h),
        (0.25 * size).max(1.0),
    );
    let frame = Rect {
        x0: 0.0,
        y0: 0.0,
        x1: w as f32,
        y1: h as f32,
    };
    let mut out: Vec<PlacedLabel> = Vec::new();
    for &(at, text, color) in labels {
        let Some((ax, ay, _)) = disc(at, 0.0) else {
            continue;
        };
        // the radius of the label's own marker (the ball at its point), if it has one
        let own = scenery
            .markers
            .iter()
            .filter(|(p, _)| p.distance(at) < 1e-9)
            .filter_map(|(p, r)| disc(*p, *r))
            .map(|d| d.2)
            .fold(0.0, f32::max);
        let text = typeset(text);
        let tw = text_width(&text, size);
        let th = 1.02 * size;
        let gap = own + 0.25 * size;
        let mut best: Option<(f32, Rect)> = None;
        for ring in 0..5 {
            let d = gap + ring as f32 * 0.9 * size;
            for (k, deg) in [45.0f32, 0.0, -45.0, 135.0, 180.0, -135.0, 90.0, -90.0]
                .into_iter()
                .enumerate()
            {
                let (s, c) = deg.to_radians().sin_cos();
                let (px, py) = (ax + d * c, ay - d * s);
                // the box touches the ring on the side facing the point
                let x0 = if c > 0.3 {
                    px
                } else if c < -0.3 {
                    px - tw
                } else {
                    px - 0.5 * tw
                };
                let y0 = if s > 0.3 {
                    py - th
                } else if s < -0.3 {
                    py
                } else {
                    py - 0.5 * th
                };
                let r = Rect {
                    x0,
                    y0,
                    x1: x0 + tw,
                    y1: y0 + th,
                };
                let outside = r.area() - r.overlap(&frame);
                let hard: f32 = blocked.iter().map(|b| b.overlap(&r)).sum::<f32>() + outside;
                let soft: f32 = markers.iter().map(|m| m.overlap(&r)).sum();
                let covered = samples.iter().filter(|(x, y)| r.contains(*x, *y)).count();
                let cost = 20.0 * hard
                    + 6.0 * (soft + solids.area(&r))
                    + covered as f32 * 0.12 * size * size
                    + (ring * 8 + k) as f32 * 0.01 * size * size;
                if best.is_none_or(|(b, _)| cost < b) {
                    best = Some((cost, r));
                }
            }
        }
        let Some((_, r)) = best else { continue };
        blocked.push(r);
        out.push(PlacedLabel {
            x: r.x0,
            y: r.y1 - 0.24 * size,
            text,
            color,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangles_overlap_by_their_shared_area() {
        let a = Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 10.0,
            y1: 10.0,
        };
        let b = Rect {
            x0: 5.0,
            y0: 8.0,
            x1: 20.0,
            y1: 20.0,
        };
        assert_eq!(a.overlap(&b), 10.0);
        assert_eq!(a.overlap(&Rect { x0: 11.0, ..b }), 0.0);
    }
}
