//! The 2-D plots of the thesis: angular velocity V(q_i) against t (Figs. 2.1b, 2.6b, 2.7b,
//! 2.8f, 3.1c, 3.6f), with labelled axes and the keys marked, as PNG (plotters' bitmap
//! backend, DejaVu Sans) or SVG.

use super::color::Color;
use super::text::typeset;
use plotters::prelude::*;
use plotters::style::Color as _;
use std::sync::Once;

/// One series of a plot.
#[derive(Clone, Debug)]
pub struct Series {
    pub label: String,
    pub color: Color,
    pub points: Vec<(f64, f64)>,
    /// The x of this series' own key samples, marked with a dot; `None`: the samples at the
    /// plot's `keys`.
    pub marks: Option<Vec<f64>>,
}

/// A plot of one or more series against t.
#[derive(Clone, Debug)]
pub struct Plot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Where to draw vertical key markers (the integer t of the keys).
    pub keys: Vec<f64>,
    pub size: (u32, u32),
}

#[cfg_attr(target_arch = "wasm32", allow(dead_code))]
static FONT: Once = Once::new();

/// The font plotters draws text with (on wasm32, plotters draws with the browser's fonts).
fn register_font() {
    #[cfg(not(target_arch = "wasm32"))]
    FONT.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            plotters::style::FontStyle::Normal,
            super::text::FONT_BYTES,
        );
    });
}

fn rgb(c: Color) -> RGBColor {
    let u = c.to_u8();
    RGBColor(u[0], u[1], u[2])
}

fn draw<DB: DrawingBackend>(
    plot: &Plot,
    root: DrawingArea<DB, plotters::coord::Shift>,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| PlotError::Draw(e.to_string());
    root.fill(&WHITE).map_err(err)?;
    let (x0, x1) = plot
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    let y1 = plot
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .fold(0.0f64, f64::max);
    let (x0, x1) = if x0.is_finite() && x1 > x0 {
        (x0, x1)
    } else {
        (0.0, 1.0)
    };
    let y1 = if y1 > 0.0 { y1 * 1.15 } else { 1.0 };
    let s = plot.size.1.min(plot.size.0) as f64;
    let font = (s / 28.0).clamp(11.0, 28.0) as u32;
    let (margin, x_area, y_area) = (
        (s / 40.0) as u32,
        (font as f64 * 2.6) as u32,
        (font as f64 * 4.2) as u32,
    );
    // the plot area: the picture less the label areas, the caption's line and the margins
    let area = (
        (plot.size.0 as f64 - f64::from(y_area + 2 * margin)).max(1.0),
        (plot.size.1 as f64 - f64::from(x_area + 2 * margin) - f64::from(font + 2) * 1.6).max(1.0),
    );
    let (legend_at, y1) = legend_place(plot, (x0, x1), y1, font as f64, area);
    let mut chart = ChartBuilder::on(&root)
        .caption(typeset(&plot.title), ("sans-serif", font + 2))
        .margin(margin)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x0..x1, 0.0..y1)
        .map_err(err)?;
    // an axis of sample indices (every x an integer) prints its ticks as integers
    let index_axis = plot
        .series
        .iter()
        .flat_map(|s| &s.points)
        .all(|p| p.0.fract() == 0.0)
        && x1 - x0 >= 10.0;
    let x_ticks = |x: &f64| {
        if (x - x.round()).abs() < 1e-9 {
            format!("{}", x.round() as i64)
        } else {
            format!("{x:.1}")
        }
    };
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(typeset(&plot.x_label))
        .y_desc(typeset(&plot.y_label))
        .label_style(("sans-serif", font))
        .axis_desc_style(("sans-serif", font))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(215, 215, 215));
    if index_axis {
        mesh.x_label_formatter(&x_ticks);
    }
    mesh.draw().map_err(err)?;
    for &k in &plot.keys {
        chart
            .draw_series(LineSeries::new(
                [(k, 0.0), (k, y1)],
                RGBColor(150, 150, 150).stroke_width(1),
            ))
            .map_err(err)?;
    }
    let stroke = (s / 300.0).max(2.0) as u32;
    for ser in &plot.series {
        let c = rgb(ser.color);
        chart
            .draw_series(LineSeries::new(
                ser.points.iter().copied(),
                c.stroke_width(stroke),
            ))
            .map_err(err)?
            .label(typeset(&ser.label))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(3)));
        // mark the samples at the keys
        let marks: Vec<(f64, f64)> = ser
            .points
            .iter()
            .copied()
            .filter(|(t, _)| {
                ser.marks
                    .as_ref()
                    .unwrap_or(&plot.keys)
                    .iter()
                    .any(|k| (k - t).abs() < 1e-9)
            })
            .collect();
        chart
            .draw_series(
                marks
                    .into_iter()
                    .map(|p| Circle::new(p, stroke * 2 + 1, c.filled())),
            )
            .map_err(err)?;
    }
    if has_legend(plot) {
        chart
            .configure_series_labels()
            .label_font(("sans-serif", font))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .position(legend_at)
            .draw()
            .map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// Whether the plot draws a legend: several series, or one with a label.
fn has_legend(plot: &Plot) -> bool {
    plot.series.len() > 1 || plot.series.iter().any(|s| !s.label.is_empty())
}

/// Where the legend goes: the first corner of the plot area (lower right, upper right, upper
/// left, lower left) whose legend box covers no point of any series; where every corner
/// would, the upper right with the y range raised so that the data stay below the box.
/// `area` is the plot area in pixels (as `draw` lays it out). Returns the position and the top
/// of the y range.
fn legend_place(
    plot: &Plot,
    (x0, x1): (f64, f64),
    y1: f64,
    font: f64,
    (area_w, area_h): (f64, f64),
) -> (SeriesLabelPosition, f64) {
    if !has_legend(plot) {
        return (SeriesLabelPosition::LowerRight, y1);
    }
    let labelled: Vec<&Series> = plot.series.iter().collect();
    let chars = labelled
        .iter()
        .map(|s| typeset(&s.label).chars().count())
        .max()
        .unwrap_or(0) as f64;
    // the box with its offset from the corner, as a share of the area
    let bw = ((chars * 0.62 * font + 45.0) / area_w).min(1.0);
    let bh = ((labelled.len() as f64 * font * 1.45 + font * 0.8 + 10.0) / area_h).min(1.0);
    let covered = |left: bool, top: bool, top_y: f64| {
        plot.series.iter().flat_map(|s| &s.points).any(|&(x, y)| {
            let u = (x - x0) / (x1 - x0);
            let v = y / top_y;
            let in_x = if left { u <= bw } else { u >= 1.0 - bw };
            let in_y = if top { v >= 1.0 - bh } else { v <= bh };
            in_x && in_y
        })
    };
    let corners = [
        (false, false, SeriesLabelPosition::LowerRight),
        (false, true, SeriesLabelPosition::UpperRight),
        (true, true, SeriesLabelPosition::UpperLeft),
        (true, false, SeriesLabelPosition::LowerLeft),
    ];
    for (left, top, at) in corners {
        if !covered(left, top, y1) {
            return (at, y1);
        }
    }
    let top = plot
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .fold(0.0f64, f64::max);
    (
        SeriesLabelPosition::UpperRight,
        (top / (1.0 - bh - 0.04).max(0.2)).max(y1),
    )
}

/// A plot that cannot be drawn.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The picture would be too large: the plot of `width × height` pixels is beyond the
    /// limit of [`super::limits::picture`].
    #[error("{}", error.message(&format!("the plot of {width}x{height}")))]
    Size {
        width: u32,
        height: u32,
        error: super::limits::LimitError,
    },
    /// plotters failed.
    #[error("cannot draw the plot: {0}")]
    Draw(String),
}

impl From<PlotError> for String {
    fn from(e: PlotError) -> String {
        e.to_string()
    }
}

impl Plot {
    /// The plot as RGBA8 pixels.
    ///
    /// # Errors
    /// A size beyond [`super::limits::MAX_PIXELS`], or plotters failed.
    pub fn rgba(&self) -> Result<Vec<u8>, PlotError> {
        register_font();
        let (w, h) = self.size;
        super::limits::picture(w, h).map_err(|error| PlotError::Size {
            width: w,
            height: h,
            error,
        })?;
        let mut rgb = vec![255u8; w as usize * h as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
            draw(self, root)?;
        }
        Ok(rgb
            .chunks(3)
            .flat_map(|c| [c[0], c[1], c[2], 255])
            .collect())
    }

    /// The plot as an SVG document.
    ///
    /// # Errors
    /// plotters failed.
    pub fn svg(&self) -> Result<String, PlotError> {
        register_font();
        let mut out = String::new();
        {
            let root = SVGBackend::with_string(&mut out, self.size).into_drawing_area();
            draw(self, root)?;
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The plot area `draw` lays out for `plot_of`'s 800×400 picture at font 16.
    const AREA: (f64, f64) = (692.0, 310.0);

    fn plot_of(points: Vec<(f64, f64)>) -> Plot {
        Plot {
            title: "t".into(),
            x_label: "t".into(),
            y_label: "v".into(),
            series: vec![Series {
                label: "a series with a long label".into(),
                color: Color::rgb(1.0, 0.0, 0.0),
                points,
                marks: None,
            }],
            keys: Vec::new(),
            size: (800, 400),
        }
    }

    #[test]
    fn the_legend_goes_where_it_covers_no_data() {
        // low at the right end (as the key-times plot): the lower right is taken
        let falling: Vec<(f64, f64)> = (0..=100)
            .map(|i| (i as f64 / 25.0, 2.0 - i as f64 / 60.0))
            .collect();
        let (at, top) = legend_place(&plot_of(falling), (0.0, 4.0), 2.3, 16.0, AREA);
        assert!(matches!(at, SeriesLabelPosition::UpperRight), "{at:?}");
        assert_eq!(top, 2.3);
        // flat and high: the lower right is free, as before
        let flat: Vec<(f64, f64)> = (0..=100).map(|i| (i as f64, 1.0)).collect();
        let (at, _) = legend_place(&plot_of(flat), (0.0, 100.0), 1.15, 16.0, AREA);
        assert!(matches!(at, SeriesLabelPosition::LowerRight), "{at:?}");
        // data everywhere: the y range is raised above the data for the box
        let mut zigzag: Vec<(f64, f64)> = (0..=400)
            .map(|i| (i as f64 / 100.0, (i % 2) as f64))
            .collect();
        zigzag.push((0.0, 0.0));
        let (at, top) = legend_place(&plot_of(zigzag), (0.0, 4.0), 1.15, 16.0, AREA);
        assert!(matches!(at, SeriesLabelPosition::UpperRight), "{at:?}");
        assert!(top > 1.15, "{top}");
    }

    #[test]
    fn a_plot_too_large_is_refused_with_its_size() {
        let p = Plot {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            series: Vec::new(),
            keys: Vec::new(),
            size: (9000, 9000),
        };
        let e = p.rgba().unwrap_err();
        let want = crate::limits::picture(9000, 9000).unwrap_err();
        assert_eq!(
            e,
            PlotError::Size {
                width: 9000,
                height: 9000,
                error: want,
            }
        );
        assert_eq!(e.to_string(), want.message("the plot of 9000x9000"));
    }
}
