//! Text laid over rendered pictures: captions, key labels and legends, rasterised with the
//! embedded DejaVu Sans (Bitstream Vera licence, `assets/fonts/DejaVu-LICENSE.txt`).

use super::color::Color;
use ab_glyph::{point, Font, FontRef, PxScale, ScaleFont};

/// The embedded font.
pub static FONT_BYTES: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// The font, parsed.
#[must_use]
pub fn font() -> FontRef<'static> {
    FontRef::try_from_slice(FONT_BYTES).expect("the embedded font parses")
}

/// Width in pixels of `text` at `size` px.
#[must_use]
pub fn text_width(text: &str, size: f32) -> f32 {
    let f = font();
    let sf = f.as_scaled(PxScale::from(size));
    let mut w = 0.0;
    let mut prev = None;
    for ch in text.chars() {
        let id = sf.glyph_id(ch);
        if let Some(p) = prev {
            w += sf.kern(p, id);
        }
        w += sf.h_advance(id);
        prev = Some(id);
    }
    w
}

/// An RGBA8 picture being annotated.
pub struct Canvas<'a> {
    pub pixels: &'a mut [u8],
    pub width: u32,
    pub height: u32,
}

impl Canvas<'_> {
    fn blend(&mut self, x: i32, y: i32, c: [u8; 4], a: f32) {
        if x < 0 || y < 0 || x >= self.width as i32 || y >= self.height as i32 || a <= 0.0 {
            return;
        }
        let i = ((y as u32 * self.width + x as u32) * 4) as usize;
        let a = (a * c[3] as f32 / 255.0).clamp(0.0, 1.0);
        for (d, s) in self.pixels[i..i + 3].iter_mut().zip(c) {
            *d = (*d as f32 + (s as f32 - *d as f32) * a).round() as u8;
        }
        self.pixels[i + 3] = 255;
    }

    /// Fills a rectangle with a translucent colour.
    pub fn fill_rect(&mut self, x0: i32, y0: i32, w: i32, h: i32, c: Color) {
        let u = c.to_u8();
        for y in y0..y0 + h {
            for x in x0..x0 + w {
                self.blend(x, y, u, 1.0);
            }
        }
    }

    /// Draws `text` with its left end at `x` and its baseline at `y`, with a halo of the
    /// colour `halo` (for legibility over the picture).
    pub fn text(
        &mut self,
        x: f32,
        y: f32,
        size: f32,
        text: &str,
        color: Color,
        halo: Option<Color>,
    ) {
        let f = font();
        let scale = PxScale::from(size);
        let sf = f.as_scaled(scale);
        let mut glyphs = Vec::new();
        let mut pen = x;
        let mut prev = None;
        for ch in text.chars() {
            let id = sf.glyph_id(ch);
            if let Some(p) = prev {
                pen += sf.kern(p, id);
            }
            glyphs.push(id.with_scale_and_position(scale, point(pen, y)));
            pen += sf.h_advance(id);
            prev = Some(id);
        }
        let cover = |col: [u8; 4], dx: i32, dy: i32, canvas: &mut Self| {
            for g in &glyphs {
                if let Some(o) = f.outline_glyph(g.clone()) {
                    let b = o.px_bounds();
                    o.draw(|gx, gy, a| {
                        canvas.blend(
                            b.min.x as i32 + gx as i32 + dx,
                            b.min.y as i32 + gy as i32 + dy,
                            col,
                            a,
                        );
                    });
                }
            }
        };
        if let Some(h) = halo {
            let hc = h.to_u8();
            for (dx, dy) in [
                (-1, 0),
                (1, 0),
                (0, -1),
                (0, 1),
                (-1, -1),
                (1, 1),
                (-1, 1),
                (1, -1),
                (2, 0),
                (-2, 0),
                (0, 2),
                (0, -2),
            ] {
                cover(hc, dx, dy, self);
            }
        }
        cover(color.to_u8(), 0, 0, self);
    }

    /// Text centred horizontally at `cx`.
    pub fn text_centred(
        &mut self,
        cx: f32,
        y: f32,
        size: f32,
        text: &str,
        color: Color,
        halo: Option<Color>,
    ) {
        let w = text_width(text, size);
        self.text(cx - 0.5 * w, y, size, text, color, halo);
    }
}

/// The Unicode subscript of `c`, where the embedded font has it.
fn subscript_char(c: char) -> Option<char> {
    let s = match c {
        '0'..='9' => char::from_u32(0x2080 + c.to_digit(10)?)?,
        '+' => '₊',
        '-' | '−' => '₋',
        '=' => '₌',
        '(' => '₍',
        ')' => '₎',
        'a' => 'ₐ',
        'e' => 'ₑ',
        'o' => 'ₒ',
        'x' => 'ₓ',
        'h' => 'ₕ',
        'k' => 'ₖ',
        'l' => 'ₗ',
        'm' => 'ₘ',
        'n' => 'ₙ',
        'p' => 'ₚ',
        's' => 'ₛ',
        't' => 'ₜ',
        'i' => 'ᵢ',
        'j' => 'ⱼ',
        'r' => 'ᵣ',
        'u' => 'ᵤ',
        'v' => 'ᵥ',
        _ => return None,
    };
    (font().glyph_id(s).0 != 0).then_some(s)
}

/// Typesets TeX-like subscripts: `q_i` as `qᵢ`, `q_{i+1}` as `qᵢ₊₁`. A subscript whose
/// characters have no Unicode subscript in the font is left as it is written; a text without
/// `_` is returned unchanged.
#[must_use]
pub fn typeset(text: &str) -> String {
    if !text.contains('_') {
        return text.to_string();
    }
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < chars.len() {
        if chars[i] == '_' && i + 1 < chars.len() {
            let (group, next) = if chars[i + 1] == '{' {
                match chars[i + 2..].iter().position(|&c| c == '}') {
                    Some(e) => (&chars[i + 2..i + 2 + e], i + 3 + e),
                    None => (&chars[i + 1..i + 1], i + 1),
                }
            } else {
                (&chars[i + 1..i + 2], i + 2)
            };
            let sub: Option<String> = if group.is_empty() {
                None
            } else {
                group.iter().map(|&c| subscript_char(c)).collect()
            };
            if let Some(s) = sub {
                out.push_str(&s);
                i = next;
                continue;
            }
        }
        out.push(chars[i]);
        i += 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subscripts_are_typeset() {
        assert_eq!(typeset("V(q_i)"), "V(qᵢ)");
        assert_eq!(typeset("q_{i+1} and s_i"), "qᵢ₊₁ and sᵢ");
        assert_eq!(typeset("q_r"), "qᵣ");
        assert_eq!(typeset("no subscript"), "no subscript");
        // a subscript the font cannot set stays as written
        assert_eq!(typeset("a_Q"), "a_Q");
        assert_eq!(typeset("trailing_"), "trailing_");
    }
}
