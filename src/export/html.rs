//! The interactive figure (`slerpscope render scene.toml --output fig.html`): one
//! self-contained HTML file holding the web viewer (its wasm, gzipped, and its JS glue) and
//! the scene, which opens from disk with no network and no server and takes the web page's
//! address parameters (`fig.html?panel=off`).

use super::ExportError;
use base64::Engine;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The files of the web bundle (`web/build` writes them to `web/dist/`).
const WASM: &str = "slerpscope_web_bg.wasm";
const GLUE: &str = "slerpscope_web.js";
const PAGE: &str = "index.html";

/// Where the web bundle is: `$SLERPSCOPE_WEB_DIST`, else `web/dist` in the source tree
/// this program was built in (above `target/release/`), else `web/dist` in the working
/// directory.
///
/// # Errors
/// None of them holds the bundle: a line saying how to build it.
pub fn web_bundle() -> Result<PathBuf, ExportError> {
    let has = |d: &Path| [WASM, GLUE, PAGE].iter().all(|f| d.join(f).is_file());
    if let Some(d) = std::env::var_os("SLERPSCOPE_WEB_DIST") {
        let d = PathBuf::from(d);
        return if has(&d) {
            Ok(d)
        } else {
            Err(ExportError::NoBundleAt(d))
        };
    }
    let exe = std::env::current_exe().ok();
    let candidates = exe
        .iter()
        .flat_map(|e| e.ancestors().skip(1).take(4))
        .map(|a| a.join("web/dist"))
        .chain([PathBuf::from("web/dist")]);
    for d in candidates {
        if has(&d) {
            return Ok(d);
        }
    }
    Err(ExportError::NoBundle)
}

/// The figure: `bundle`'s viewer and the scene `text` (named `name` in its errors).
///
/// # Errors
/// The bundle cannot be read.
pub fn figure_html(bundle: &Path, name: &str, text: &str) -> Result<String, ExportError> {
    let read = |f: &str| {
        let p = bundle.join(f);
        std::fs::read(&p).map_err(ExportError::io(format!(
            "cannot read the web bundle's '{}'",
            p.display()
        )))
    };
    let wasm = read(WASM)?;
    let glue = String::from_utf8(read(GLUE)?).map_err(|_| ExportError::BundleNotText(GLUE))?;
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
    gz.write_all(&wasm)
        .map_err(ExportError::io("cannot compress the viewer"))?;
    let gz = gz
        .finish()
        .map_err(ExportError::io("cannot compress the viewer"))?;
    let b64 = base64::engine::general_purpose::STANDARD.encode(gz);
    let js = |s: &str| {
        serde_json::to_string(s)
            .unwrap_or_default()
            .replace("</", "<\\/")
    };
    // the page web/build writes, its module import replaced by the glue itself and the
    // wasm inline, the scene set before it starts
    let page = String::from_utf8(read(PAGE)?).map_err(|_| ExportError::BundleNotText(PAGE))?;
    let (import, head) = (r#"import init from "./slerpscope_web.js";"#, "</head>");
    if !page.contains(import) || !page.contains(head) {
        return Err(ExportError::BundlePage(import));
    }
    let inline = format!(
        r#"{glue}
const slerpscopePacked = Uint8Array.from(atob("{b64}"), (c) => c.charCodeAt(0));
const slerpscopeWasm = await new Response(new Blob([slerpscopePacked]).stream().pipeThrough(new DecompressionStream("gzip"))).arrayBuffer();
const init = () => __wbg_init({{ module_or_path: slerpscopeWasm }});"#,
        glue = glue.replace("</script", "<\\/script"),
    );
    let scene = format!(
        "<script>window.SLERPSCOPE_SCENE = {}; window.SLERPSCOPE_SCENE_NAME = {};</script>\n{head}",
        js(text),
        js(name)
    );
    Ok(page.replacen(import, &inline, 1).replacen(head, &scene, 1))
}
