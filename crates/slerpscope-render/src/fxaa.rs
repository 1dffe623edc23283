//! Fast approximate anti-aliasing (FXAA) of a rendered picture, on the CPU.
//!
//! On a software rasteriser (Mesa's lavapipe and llvmpipe) 4× MSAA doubles the cost of a
//! picture: every covered sample is depth-tested and blended. FXAA instead finds the edges of
//! the single-sampled picture by its luma and blends each edge pixel along the edge. This is
//! T. Lottes' FXAA (NVIDIA, 2009, "FXAA" white paper; the compact form of its version 2):
//!
//! - luma `L = 0.299 R + 0.587 G + 0.114 B` of the sRGB values in [0, 1];
//! - a pixel whose 4-neighbourhood spans less than `max(1/16, max L / 8)` in luma is no edge
//!   and is kept (flat regions), and so is one whose largest step to a neighbour is under
//!   3/4 of that span (a ramp: a feature anti-aliased already, such as the surfaces' grid
//!   lines, which their shader anti-aliases by the derivatives of their coordinates);
//! - otherwise the edge direction is the gradient of the diagonal neighbours' luma turned by
//!   90°, `d = (−((NW + NE) − (SW + SE)), (NW + SW) − (NE + SE))`, scaled so that its
//!   smaller component is 1 (with a floor of `max((NW+NE+SW+SE)/32, 1/128)`) and clamped to
//!   ±8 pixels;
//! - the pixel becomes the mean of bilinear samples along `d`: `A` of the two at ±d/6, `B` of
//!   those and the two at ±d/2; `B` unless its luma leaves the 3×3 neighbourhood's range
//!   (the edge is thinner than the span), then `A`.
//!
//! A straight horizontal or vertical edge is left as it is (it blends along itself); a
//! staircase edge gets the intermediate tones MSAA would give it. The alpha channel is kept.
//! The text of pictures is drawn after this pass, so it stays as the glyph rasteriser made
//! it.

/// The luma of each pixel of RGBA8 `px`, ×255, rounded to a byte (the edge test and the
/// edge direction need no more: the thresholds are 8 and more in these units).
fn luma(px: &[u8]) -> Vec<u8> {
    px.chunks_exact(4)
        .map(|c| ((77 * c[0] as u32 + 150 * c[1] as u32 + 29 * c[2] as u32 + 128) >> 8) as u8)
        .collect()
}

/// Anti-aliases the RGBA8 picture `px` of `w`×`h` pixels in place (module docs). The edge
/// pixels are found and blended from the picture as it was, on up to two threads (the rows
/// split in halves), and written at the end.
///
/// # Panics
/// If `px` is not `4·w·h` bytes long.
pub fn fxaa(px: &mut [u8], w: u32, h: u32) {
    let (w, h) = (w as usize, h as usize);
    assert_eq!(px.len(), 4 * w * h, "fxaa: the picture is not 4·w·h bytes");
    if w < 3 || h < 3 {
        return;
    }
    let l = luma(px);
    // two threads for large pictures (none in a browser)
    let split = if w * h >= 1 << 16 && cfg!(not(target_arch = "wasm32")) {
        h / 2
    } else {
        h
    };
    let src: &[u8] = px;
    let (mut first, second) = std::thread::scope(|s| {
        let other = (split < h).then(|| {
            let l = &l;
            s.spawn(move || rows(src, l, w, h, split..h))
        });
        let mine = rows(src, &l, w, h, 0..split);
        (
            mine,
            other.map(|t| t.join().unwrap_or_else(|e| std::panic::resume_unwind(e))),
        )
    });
    first.extend(second.unwrap_or_default());
    for (i, c) in first {
        px[4 * i..4 * i + 3].copy_from_slice(&c);
    }
}

/// The new colours of the edge pixels of the rows `range` of the picture `src` (luma `l`),
/// as (pixel index, RGB).
fn rows(
    src: &[u8],
    l: &[u8],
    w: usize,
    h: usize,
    range: std::ops::Range<usize>,
) -> Vec<(usize, [u8; 3])> {
    let mut out = Vec::new();
    let pix: &[[u8; 4]] = bytemuck::cast_slice(src);
    // bilinear sample of the RGB of `src` at (fx, fy), pixel centres at integers; fx, fy
    // lie within 8 pixels of the picture, so truncating fx + 16 floors it
    let sample = |fx: f32, fy: f32| -> [f32; 3] {
        let (xf, yf) = ((fx + 16.0) as i32 - 16, (fy + 16.0) as i32 - 16);
        let (tx, ty) = (fx - xf as f32, fy - yf as f32);
        let cx = |x: i32| x.clamp(0, w as i32 - 1) as usize;
        let cy = |y: i32| y.clamp(0, h as i32 - 1) as usize;
        let (x0, x1, y0, y1) = (cx(xf), cx(xf + 1), cy(yf), cy(yf + 1));
        let (q00, q10, q01, q11) = (
            pix[y0 * w + x0],
            pix[y0 * w + x1],
            pix[y1 * w + x0],
            pix[y1 * w + x1],
        );
        let (w00, w10, w01, w11) = (
            (1.0 - tx) * (1.0 - ty),
            tx * (1.0 - ty),
            (1.0 - tx) * ty,
            tx * ty,
        );
        let ch = |k: usize| {
            w00 * q00[k] as f32 + w10 * q10[k] as f32 + w01 * q01[k] as f32 + w11 * q11[k] as f32
        };
        [ch(0), ch(1), ch(2)]
    };
    let lum = |c: [f32; 3]| 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2];
    let mut flags: Vec<bool> = Vec::with_capacity(w);
    for y in range {
        // the rows above and below (clamped at the picture's edges)
        let (up, row, down) = (
            &l[y.saturating_sub(1) * w..][..w],
            &l[y * w..][..w],
            &l[(y + 1).min(h - 1) * w..][..w],
        );
        // the edge test of every pixel of the row, branch-free (it vectorises): the
        // neighbourhood's range spans at least max(1/16, max/8) of full scale, and an
        // aliased edge steps across most of its range between two neighbours (a feature
        // anti-aliased already, such as the surfaces' grid lines, ramps)
        let test = |m: u8, n: u8, s: u8, e: u8, wl: u8| -> bool {
            let lo = m.min(n).min(s).min(e).min(wl);
            let hi = m.max(n).max(s).max(e).max(wl);
            let range = (hi - lo) as u16;
            let step = n
                .abs_diff(m)
                .max(s.abs_diff(m))
                .max(e.abs_diff(m))
                .max(wl.abs_diff(m)) as u16;
            (range * 8 >= (hi as u16).max(128)) & (step * 4 >= 3 * range)
        };
        flags.clear();
        flags.push(test(row[0], up[0], down[0], row[1], row[0]));
        flags.extend(
            row[1..w - 1]
                .iter()
                .zip(&up[1..w - 1])
                .zip(&down[1..w - 1])
                .zip(&row[2..])
                .zip(&row[..w - 2])
                .map(|((((&m, &n), &s), &e), &wl)| test(m, n, s, e, wl)),
        );
        flags.push(test(
            row[w - 1],
            up[w - 1],
            down[w - 1],
            row[w - 1],
            row[w - 2],
        ));
        for x in (0..w).filter(|&x| flags[x]) {
            let (xl, xr) = (x.saturating_sub(1), (x + 1).min(w - 1));
            let m = row[x];
            let (n, s, e, wl) = (up[x], down[x], row[xr], row[xl]);
            let lo = m.min(n).min(s).min(e).min(wl);
            let hi = m.max(n).max(s).max(e).max(wl);
            let f = |v: u8| v as f32;
            let (nw, ne, sw, se) = (f(up[xl]), f(up[xr]), f(down[xl]), f(down[xr]));
            let lo = f(lo).min(nw).min(ne).min(sw).min(se);
            let hi = f(hi).max(nw).max(ne).max(sw).max(se);
            let dx = -((nw + ne) - (sw + se));
            let dy = (nw + sw) - (ne + se);
            let reduce = ((nw + ne + sw + se) / 32.0).max(255.0 / 128.0);
            let rcp = 1.0 / (dx.abs().min(dy.abs()) + reduce);
            let (dx, dy) = ((dx * rcp).clamp(-8.0, 8.0), (dy * rcp).clamp(-8.0, 8.0));
            let (fx, fy) = (x as f32, y as f32);
            let a1 = sample(fx - dx / 6.0, fy - dy / 6.0);
            let a2 = sample(fx + dx / 6.0, fy + dy / 6.0);
            let a = [0, 1, 2].map(|k| 0.5 * (a1[k] + a2[k]));
            let b1 = sample(fx - dx * 0.5, fy - dy * 0.5);
            let b2 = sample(fx + dx * 0.5, fy + dy * 0.5);
            let b = [0, 1, 2].map(|k| 0.5 * a[k] + 0.25 * (b1[k] + b2[k]));
            // the range in the luma of `lum`, within a rounding of the byte luma
            let lb = lum(b);
            let c = if lb < lo - 0.5 || lb > hi + 0.5 { a } else { b };
            out.push((y * w + x, c.map(|v| (v + 0.5).clamp(0.0, 255.0) as u8)));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::fxaa;

    fn picture(w: usize, h: usize, f: impl Fn(usize, usize) -> [u8; 4]) -> Vec<u8> {
        let mut v = Vec::with_capacity(4 * w * h);
        for y in 0..h {
            for x in 0..w {
                v.extend_from_slice(&f(x, y));
            }
        }
        v
    }

    const DARK: [u8; 4] = [20, 30, 40, 255];
    const LIGHT: [u8; 4] = [230, 220, 210, 255];

    #[test]
    fn flat_and_straight_edges_are_kept() {
        for (w, h) in [(64, 48), (300, 300)] {
            let flat = picture(w, h, |_, _| [120, 130, 140, 200]);
            let mut p = flat.clone();
            fxaa(&mut p, w as u32, h as u32);
            assert_eq!(p, flat);
            let vertical = picture(w, h, |x, _| if x < w / 3 { DARK } else { LIGHT });
            let mut p = vertical.clone();
            fxaa(&mut p, w as u32, h as u32);
            assert_eq!(p, vertical);
            let horizontal = picture(w, h, |_, y| if y < h / 2 { DARK } else { LIGHT });
            let mut p = horizontal.clone();
            fxaa(&mut p, w as u32, h as u32);
            assert_eq!(p, horizontal);
        }
    }

    /// A staircase edge of slope 1/4 (a line drawn without MSAA) gets intermediate tones
    /// on its edge pixels, each between the two sides, and stays put: the area on either
    /// side of the edge (the sum of the tones) moves by under a pixel per row.
    #[test]
    fn a_staircase_edge_is_smoothed() {
        let (w, h) = (128usize, 64usize);
        let dark = |x: usize, y: usize| x < 20 + y / 4;
        let p0 = picture(w, h, |x, y| if dark(x, y) { DARK } else { LIGHT });
        let mut p = p0.clone();
        fxaa(&mut p, w as u32, h as u32);
        let mut mixed = 0;
        for y in 2..h - 2 {
            let row = |q: &[u8]| (0..w).map(|x| q[4 * (y * w + x)] as f64).sum::<f64>();
            assert!((row(&p) - row(&p0)).abs() <= 255.0, "row {y}");
            for x in 0..w {
                let v = p[4 * (y * w + x)];
                assert!(v >= DARK[0] && v <= LIGHT[0]);
                if v > DARK[0] && v < LIGHT[0] {
                    mixed += 1;
                }
                assert_eq!(p[4 * (y * w + x) + 3], 255, "alpha kept");
            }
        }
        assert!(mixed >= h, "{mixed} edge pixels blended");
    }
}
