//! One colour table for a whole GIF: NeuQuant (`color_quant`, the quantiser the `gif` crate
//! uses frame by frame) trained once on a few frames of the animation, and the nearest entry
//! of every colour met remembered, so that a frame is mapped to indices at about one table
//! look-up per pixel instead of a quantisation of its own.
//!
//! A frame of an animation shows the same scene as its neighbours (the same surfaces, the
//! same curve colours, the model turned), so a palette trained on frames spread over it
//! covers the colours of all of them; a colour that is missing goes to its nearest entry, as
//! NeuQuant maps a colour it has not seen.

/// Bits per channel of the cells that find the colours NeuQuant serves worst.
const BITS: u32 = 6;

/// At most this many pixels train the network (the frames are subsampled beyond it).
const TRAIN_PIXELS: usize = 1 << 20;

/// Entries trained by NeuQuant; the rest go to the colours it serves worst.
const NEUQUANT: usize = 224;

/// The colour at the centre of cell `k`.
fn centre(k: usize) -> [i32; 3] {
    let half = 1 << (7 - BITS);
    let c = |shift: u32| ((((k >> shift) & ((1 << BITS) - 1)) << (8 - BITS)) + half) as i32;
    [c(2 * BITS), c(BITS), c(0)]
}

/// The cell of a colour.
fn key(r: u8, g: u8, b: u8) -> usize {
    let s = 8 - BITS;
    ((r as usize >> s) << (2 * BITS)) | ((g as usize >> s) << BITS) | (b as usize >> s)
}

fn dist2(a: [i32; 3], b: &[u8]) -> i32 {
    (0..3).map(|i| (a[i] - b[i] as i32).pow(2)).sum()
}

/// A global GIF palette and its colour → index table.
pub struct Palette {
    rgb: Vec<u8>,
    nq: color_quant::NeuQuant,
    /// 1 + the index of each 24-bit colour met so far, 0 for one not met (zeroed pages that
    /// a frame never touches cost nothing)
    memo: Vec<u16>,
}

impl Palette {
    /// Trains a 256-colour palette on `frames` (RGBA8 rows, alpha ignored): 224 entries by
    /// NeuQuant, then 32 more, one at a time, at the colour (a cell of 4³ colours seen in at
    /// least four pixels) farthest from every entry so far, so that a small patch of a colour
    /// of its own (a model's nose) keeps it instead of going to the nearest grey.
    pub fn train(frames: &[&[u8]]) -> Palette {
        let total: usize = frames.iter().map(|f| f.len() / 4).sum();
        let stride = total.div_ceil(TRAIN_PIXELS).max(1);
        let mut sample = Vec::with_capacity(4 * total / stride + 4);
        let mut count = vec![0u32; 1 << (3 * BITS)];
        for f in frames {
            for px in f.chunks_exact(4).step_by(stride) {
                sample.extend_from_slice(&[px[0], px[1], px[2], 255]);
                count[key(px[0], px[1], px[2])] += 1;
            }
        }
        // NeuQuant learns from one pixel in `samplefac`: every pixel of a small animation,
        // one in 10 (the `gif` crate's setting at speed 10) from 650,000 on
        let samplefac = (sample.len() / 4 / 65_536).clamp(1, 10) as i32;
        let nq = color_quant::NeuQuant::new(samplefac, NEUQUANT, &sample);
        let mut rgb = nq.color_map_rgb();
        let seen: Vec<usize> = (0..count.len()).filter(|&k| count[k] >= 4).collect();
        let mut far: Vec<i32> = seen
            .iter()
            .map(|&k| {
                let c = centre(k);
                rgb.chunks_exact(3)
                    .map(|e| dist2(c, e))
                    .min()
                    .unwrap_or(i32::MAX)
            })
            .collect();
        while rgb.len() < 256 * 3 {
            let Some((at, &d)) = far.iter().enumerate().max_by_key(|&(_, d)| *d) else {
                break;
            };
            if d == 0 {
                break;
            }
            let c = centre(seen[at]);
            let e = [c[0] as u8, c[1] as u8, c[2] as u8];
            rgb.extend_from_slice(&e);
            for (j, &k) in seen.iter().enumerate() {
                far[j] = far[j].min(dist2(centre(k), &e));
            }
        }
        rgb.resize(256 * 3, 0);
        Palette {
            rgb,
            nq,
            memo: vec![0; 1 << 24],
        }
    }

    /// The index of the entry nearest to a colour (NeuQuant's search among its own entries,
    /// then the added ones), remembered for the colour's next pixels.
    fn index(&mut self, r: u8, g: u8, b: u8) -> u8 {
        let k = (r as usize) << 16 | (g as usize) << 8 | b as usize;
        if let Some(i) = self.memo[k].checked_sub(1) {
            return i as u8;
        }
        let c = [r as i32, g as i32, b as i32];
        let n = self.nq.index_of(&[r, g, b, 255]);
        let mut best = (dist2(c, &self.rgb[3 * n..3 * n + 3]), n);
        for (j, e) in self.rgb[3 * NEUQUANT..].chunks_exact(3).enumerate() {
            let d = dist2(c, e);
            if d < best.0 {
                best = (d, NEUQUANT + j);
            }
        }
        self.memo[k] = best.1 as u16 + 1;
        best.1 as u8
    }

    /// The palette as `r, g, b` triples (256 of them).
    pub fn rgb(&self) -> &[u8] {
        &self.rgb
    }

    /// The palette indices of an RGBA8 frame, or `None` when a pixel of it is fully
    /// transparent (GIF then needs a transparent index: such a frame gets a palette of its
    /// own). Partly transparent pixels count as opaque, as in the `gif` crate.
    pub fn indices(&mut self, rgba: &[u8]) -> Option<Vec<u8>> {
        let mut out = Vec::with_capacity(rgba.len() / 4);
        for px in rgba.chunks_exact(4) {
            if px[3] == 0 {
                return None;
            }
            out.push(self.index(px[0], px[1], px[2]));
        }
        Some(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The colours a palette was trained on come back within the table's resolution plus
    /// NeuQuant's error on a handful of colours, and a transparent pixel asks for a frame
    /// palette.
    #[test]
    fn trained_colours_map_to_near_entries() {
        let colours: [[u8; 3]; 5] = [
            [255, 255, 255],
            [0, 0, 0],
            [200, 30, 40],
            [20, 120, 220],
            [90, 200, 90],
        ];
        let mut frame = Vec::new();
        for i in 0..20_000 {
            let c = colours[i % colours.len()];
            frame.extend_from_slice(&[c[0], c[1], c[2], 255]);
        }
        let mut p = Palette::train(&[&frame]);
        assert_eq!(p.rgb().len(), 256 * 3);
        let idx = p.indices(&frame).unwrap();
        for (i, &k) in idx.iter().enumerate().take(colours.len()) {
            let got = &p.rgb()[3 * k as usize..][..3];
            let want = colours[i];
            for ch in 0..3 {
                let d = (got[ch] as i32 - want[ch] as i32).abs();
                assert!(d <= 8, "colour {want:?} came back as {got:?}");
            }
        }
        let mut clear = frame.clone();
        clear[7] = 0;
        assert!(p.indices(&clear).is_none());
    }
}
