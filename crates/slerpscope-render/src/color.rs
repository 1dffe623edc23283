//! Colours: parsing `#rrggbb` / names, sRGB ↔ linear, and the viridis colour map for
//! colouring a curve by a scalar (angular velocity, segment).

/// An sRGB colour with alpha, components in 0..1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Color {
    pub r: f32,
    pub g: f32,
    pub b: f32,
    pub a: f32,
}

impl Color {
    #[must_use]
    pub const fn rgb(r: f32, g: f32, b: f32) -> Color {
        Color { r, g, b, a: 1.0 }
    }

    /// From 8-bit sRGB components.
    #[must_use]
    pub const fn from_u8(r: u8, g: u8, b: u8) -> Color {
        Color::rgb(r as f32 / 255.0, g as f32 / 255.0, b as f32 / 255.0)
    }

    #[must_use]
    pub fn with_alpha(self, a: f32) -> Color {
        Color { a, ..self }
    }

    /// Parses `#rgb`, `#rrggbb`, `#rrggbbaa` or one of the names of [`Color::NAMES`].
    ///
    /// # Errors
    /// A [`ColorError`] quoting the text and listing what a colour may be.
    pub fn parse(s: &str) -> Result<Color, ColorError> {
        let t = s.trim();
        if let Some(hex) = t.strip_prefix('#') {
            let v = |i: usize, n: usize| u8::from_str_radix(&hex[i..i + n], 16).ok();
            let c = match hex.len() {
                3 => (v(0, 1), v(1, 1), v(2, 1), Some(15))
                    .into_option()
                    .map(|(r, g, b, a)| (r * 17, g * 17, b * 17, a * 17)),
                6 => (v(0, 2), v(2, 2), v(4, 2), Some(255)).into_option(),
                8 => (v(0, 2), v(2, 2), v(4, 2), v(6, 2)).into_option(),
                _ => None,
            };
            if let Some((r, g, b, a)) = c {
                return Ok(Color::from_u8(r, g, b).with_alpha(a as f32 / 255.0));
            }
        } else if let Some((_, c)) = Color::NAMES.iter().find(|(n, _)| *n == t) {
            return Ok(*c);
        }
        Err(ColorError {
            text: s.to_string(),
        })
    }

    /// Named colours (a colour-blind-friendly palette first).
    pub const NAMES: [(&'static str, Color); 14] = [
        ("blue", Color::from_u8(0x1f, 0x77, 0xb4)),
        ("orange", Color::from_u8(0xff, 0x7f, 0x0e)),
        ("green", Color::from_u8(0x2c, 0xa0, 0x2c)),
        ("red", Color::from_u8(0xd6, 0x27, 0x28)),
        ("purple", Color::from_u8(0x94, 0x67, 0xbd)),
        ("brown", Color::from_u8(0x8c, 0x56, 0x4b)),
        ("pink", Color::from_u8(0xe3, 0x77, 0xc2)),
        ("gray", Color::from_u8(0x7f, 0x7f, 0x7f)),
        ("olive", Color::from_u8(0xbc, 0xbd, 0x22)),
        ("cyan", Color::from_u8(0x17, 0xbe, 0xcf)),
        ("black", Color::from_u8(0, 0, 0)),
        ("white", Color::from_u8(255, 255, 255)),
        ("gold", Color::from_u8(0xe8, 0xb0, 0x20)),
        ("navy", Color::from_u8(0x1a, 0x2a, 0x6c)),
    ];

    /// Linear RGB + alpha, for the shaders.
    #[must_use]
    pub fn linear(self) -> [f32; 4] {
        [
            srgb_to_linear(self.r),
            srgb_to_linear(self.g),
            srgb_to_linear(self.b),
            self.a,
        ]
    }

    /// 8-bit sRGB RGBA.
    #[must_use]
    pub fn to_u8(self) -> [u8; 4] {
        let q = |v: f32| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
        [q(self.r), q(self.g), q(self.b), q(self.a)]
    }
}

trait IntoOption<T> {
    fn into_option(self) -> Option<T>;
}

impl<A, B, C, D> IntoOption<(A, B, C, D)> for (Option<A>, Option<B>, Option<C>, Option<D>) {
    fn into_option(self) -> Option<(A, B, C, D)> {
        Some((self.0?, self.1?, self.2?, self.3?))
    }
}

/// The sRGB transfer function, inverted.
#[must_use]
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Viridis at `t ∈ [0, 1]` (a piecewise-linear fit through 9 samples of the map).
#[must_use]
pub fn viridis(t: f32) -> Color {
    const V: [[u8; 3]; 9] = [
        [68, 1, 84],
        [71, 44, 122],
        [59, 81, 139],
        [44, 113, 142],
        [33, 144, 141],
        [39, 173, 129],
        [92, 200, 99],
        [170, 220, 50],
        [253, 231, 37],
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * 8.0;
    let i = (x.floor() as usize).min(7);
    let f = x - i as f32;
    let a = V[i];
    let b = V[i + 1];
    let m = |k: usize| (a[k] as f32 + f * (b[k] as f32 - a[k] as f32)) / 255.0;
    Color::rgb(m(0), m(1), m(2))
}

/// A text that is not a colour.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "'{text}' is not a colour; expected #rrggbb, #rgb, #rrggbbaa or one of {}",
    color_names()
)]
pub struct ColorError {
    text: String,
}

impl ColorError {
    /// The text that was given.
    #[must_use]
    pub fn text(&self) -> &str {
        &self.text
    }
}

fn color_names() -> String {
    Color::NAMES
        .iter()
        .map(|(n, _)| *n)
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_hex_and_names() {
        assert_eq!(Color::parse("#ff0000").unwrap().to_u8(), [255, 0, 0, 255]);
        assert_eq!(Color::parse("#00ff0088").unwrap().to_u8(), [0, 255, 0, 136]);
        assert_eq!(Color::parse("#0f0").unwrap().to_u8(), [0, 255, 0, 255]);
        assert_eq!(
            Color::parse("red").unwrap().to_u8(),
            [0xd6, 0x27, 0x28, 255]
        );
        assert!(Color::parse("#12")
            .unwrap_err()
            .to_string()
            .contains("not a colour"));
        assert!(Color::parse("reddish").is_err());
        assert!((srgb_to_linear(1.0) - 1.0).abs() < 1e-6);
        assert_eq!(viridis(0.0).to_u8()[..3], [68, 1, 84]);
        assert_eq!(viridis(1.0).to_u8()[..3], [253, 231, 37]);
    }
}
