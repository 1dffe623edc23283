//! What the application reads from its environment, in one place: the renderer itself takes
//! these as values.
//!
//! - `SLERPSCOPE_GPU=vulkan|gl|auto` picks the graphics API ([`gpu_api`]);
//! - `SLERPSCOPE_AA=msaa|fxaa|off` picks the anti-aliasing of pictures ([`antialias`]; the
//!   default is the device's: MSAA on a hardware GPU, FXAA on a software rasteriser);
//!   `SLERPSCOPE_MSAA=1`, the older switch, means `off`;
//! - `XDG_RUNTIME_DIR` is given a private directory when it has none ([`ensure_runtime_dir`]);
//! - `SLERPSCOPE_ISA=baseline|avx2|avx512` caps the instruction set of the dense kernels
//!   ([`apply_isa_cap`]).

#[cfg(feature = "render")]
use crate::render::gpu::{Antialias, Api, Gpu, GpuError};

/// `SLERPSCOPE_ISA` names no instruction set; the value it has.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("SLERPSCOPE_ISA: '{0}' is not an instruction set; expected baseline, avx2 or avx512")]
pub struct IsaError(pub String);

/// `SLERPSCOPE_ISA`, if set, caps the dense kernels' instruction set for this process
/// ([`crate::dense::Isa::set_cap`]). Call once, at start-up.
///
/// # Errors
/// A value that names no instruction set ([`IsaError`]).
pub fn apply_isa_cap() -> Result<(), IsaError> {
    use crate::dense::Isa;
    match std::env::var("SLERPSCOPE_ISA") {
        Err(_) => Ok(()),
        Ok(v) => {
            let isa = Isa::from_name(&v).ok_or(IsaError(v))?;
            Isa::set_cap(isa);
            Ok(())
        }
    }
}

#[cfg(feature = "render")]
/// What the environment asked for and could not get.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum EnvError {
    /// `SLERPSCOPE_GPU` names no graphics API.
    #[error("SLERPSCOPE_GPU: {0}")]
    Api(#[source] GpuError),
    /// No Vulkan adapter while `SLERPSCOPE_GPU` did not ask for GL: the advice names the
    /// variable that picks GL.
    #[error("{0}, or use SLERPSCOPE_GPU=gl")]
    NoVulkan(#[source] GpuError),
    /// `SLERPSCOPE_AA` names no anti-aliasing.
    #[error("SLERPSCOPE_AA: {0}")]
    Antialias(#[source] GpuError),
    /// Any other failure to open the GPU.
    #[error(transparent)]
    Gpu(#[from] GpuError),
}

#[cfg(feature = "render")]
/// The command line and the viewer report errors as one line.
impl From<EnvError> for String {
    fn from(e: EnvError) -> String {
        e.to_string()
    }
}

#[cfg(feature = "render")]
/// The graphics API named by `SLERPSCOPE_GPU`, else [`Api::Auto`].
///
/// # Errors
/// [`EnvError::Api`]: a value that names no API.
pub fn gpu_api() -> Result<Api, EnvError> {
    match std::env::var("SLERPSCOPE_GPU") {
        Err(_) => Ok(Api::Auto),
        Ok(v) => Api::parse(&v).map_err(EnvError::Api),
    }
}

#[cfg(feature = "render")]
/// The anti-aliasing `SLERPSCOPE_AA` names (`SLERPSCOPE_MSAA=1`: [`Antialias::Off`]), or
/// `None` for the device's default.
///
/// # Errors
/// [`EnvError::Antialias`]: a value that names none.
pub fn antialias() -> Result<Option<Antialias>, EnvError> {
    match std::env::var_os("SLERPSCOPE_AA").map(|v| v.to_string_lossy().into_owned()) {
        Some(v) => Antialias::parse(&v).map(Some).map_err(EnvError::Antialias),
        None if std::env::var("SLERPSCOPE_MSAA").as_deref() == Ok("1") => Ok(Some(Antialias::Off)),
        None => Ok(None),
    }
}

#[cfg(feature = "render")]
/// A [`Gpu`] as the environment asks for it (API and anti-aliasing).
///
/// # Errors
/// As [`gpu_api`] and [`Gpu::request`]; without Vulkan ([`EnvError::NoVulkan`]) the message
/// also names the variable that picks GL.
pub fn gpu() -> Result<Gpu, EnvError> {
    // the environment is read before the device opens, so that a bad value is the error
    let (api, aa) = (gpu_api()?, antialias()?);
    let mut g = Gpu::request(api).map_err(|e| match e {
        GpuError::NoVulkan { .. } => EnvError::NoVulkan(e),
        e => EnvError::Gpu(e),
    })?;
    if let Some(aa) = aa {
        g.antialias = aa;
    }
    Ok(g)
}

/// Mesa prints "error: XDG_RUNTIME_DIR is invalid or not set" when that variable does not
/// name a private directory; give it one (under the temporary directory) so that the only
/// lines starting `error:` are ours. Call before any threads are started.
pub fn ensure_runtime_dir() {
    #[cfg(unix)]
    {
        use std::os::unix::fs::{MetadataExt, PermissionsExt};
        let ok = std::env::var_os("XDG_RUNTIME_DIR")
            .map(std::path::PathBuf::from)
            .and_then(|p| std::fs::metadata(p).ok())
            .is_some_and(|m| m.is_dir() && m.permissions().mode() & 0o077 == 0);
        if ok {
            return;
        }
        let uid = std::fs::metadata("/proc/self")
            .map(|m| m.uid())
            .unwrap_or(0);
        let dir = std::env::temp_dir().join(format!("slerpscope-runtime-{uid}"));
        if std::fs::create_dir_all(&dir).is_ok()
            && std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700)).is_ok()
        {
            std::env::set_var("XDG_RUNTIME_DIR", &dir);
        }
    }
}
