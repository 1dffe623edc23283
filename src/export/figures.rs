//! The thesis's figures written into a directory (`slerpscope figures`): each panel rendered
//! on the GPU and written as PNG, or drawn on the CPU and written as SVG, in order. The PNG
//! encoding and the writing of one panel run on another thread while the next panel renders
//! (the pipeline of the animations).

use super::{pipelined, ExportError};
use crate::figures::{self, FigureError, Panel, Prepared};
use crate::outfile;
use crate::render::picture::{png_bytes, Painter};
use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The file of panel `p` in `dir`: its PNG name (`fig-2.8c-….png`), with `.svg` for a
/// vector figure.
#[must_use]
pub fn panel_path(dir: &Path, p: &Panel, svg: bool) -> PathBuf {
    let mut path = dir.join(p.file_name());
    if svg {
        path.set_extension("svg");
    }
    path
}

/// The panel that stopped [`write_panels`]: its index among the panels, and why.
#[derive(Debug, thiserror::Error)]
#[error("{error}")]
pub struct PanelError {
    /// The index of the panel in the slice given; the panels before it are written.
    pub index: usize,
    /// What failed.
    pub error: Box<ExportError>,
}

/// A panel made, before it is written.
enum Made {
    /// RGBA8 pixels and their size, to be encoded as PNG.
    Rgba(Vec<u8>, u32, u32),
    /// A finished file (an SVG document).
    Bytes(Vec<u8>),
}

/// Writes `panels` into `dir`, in order: rendered by `painter` as PNG, or drawn on the CPU
/// as SVG where there is none. `first` is the first panel already prepared (while the GPU
/// opened); `written(i, path, seconds)` is called as each panel's file is complete, the
/// seconds counted from the start of its rendering.
///
/// # Errors
/// The first panel that cannot be made or written ([`PanelError`]). Every panel before it
/// is written; none after it is rendered.
pub fn write_panels(
    painter: Option<&Painter>,
    panels: &[&Panel],
    first: Option<Result<Prepared, FigureError>>,
    size: u32,
    dir: &Path,
    mut written: impl FnMut(usize, &Path, f64),
) -> Result<(), PanelError> {
    let svg = painter.is_none();
    let started = RefCell::new(Vec::with_capacity(panels.len()));
    let mut first = first;
    let mut count = 0;
    let res = pipelined(
        panels.len(),
        |i| {
            started.borrow_mut().push(Instant::now());
            let p = panels[i];
            let made = match painter {
                Some(painter) => match first.take() {
                    Some(prepared) => prepared.and_then(|pp| figures::paint(painter, &pp)),
                    None => figures::render_panel(painter, p, size),
                }
                .map(|(px, w, h)| Made::Rgba(px, w, h)),
                None => figures::panel_svg(p, size).map(|svg| Made::Bytes(svg.into_bytes())),
            };
            Ok(made?)
        },
        |made| match made {
            Made::Rgba(px, w, h) => Ok(png_bytes(&px, w, h)?),
            Made::Bytes(b) => Ok(b),
        },
        |i, bytes| {
            let path = panel_path(dir, panels[i], svg);
            outfile::write_file(&path, ".tmp", |wr| {
                wr.write_all(&bytes).map_err(ExportError::io(format!(
                    "cannot write '{}'",
                    path.display()
                )))
            })?;
            let secs = started.borrow()[i].elapsed().as_secs_f64();
            written(i, &path, secs);
            count += 1;
            Ok(())
        },
    );
    res.map_err(|e| PanelError {
        index: count,
        error: Box::new(e),
    })
}
