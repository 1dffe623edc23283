//! The GPU: an adapter and device on Vulkan (lavapipe on machines without a GPU) or, where no
//! Vulkan driver exists, wgpu's GL backend (EGL surfaceless on Mesa llvmpipe).

use std::fmt;

/// Which graphics API to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Api {
    /// Vulkan if an adapter exists, else GL.
    #[default]
    Auto,
    Vulkan,
    Gl,
}

impl Api {
    #[cfg(not(target_arch = "wasm32"))]
    fn backends(self) -> wgpu::Backends {
        match self {
            Api::Auto => wgpu::Backends::VULKAN | wgpu::Backends::GL,
            Api::Vulkan => wgpu::Backends::VULKAN,
            Api::Gl => wgpu::Backends::GL,
        }
    }

    /// From its name: `vulkan`, `gl`, or `auto` (or empty) for [`Api::Auto`].
    ///
    /// # Errors
    /// Any other name ([`GpuError::UnknownApi`], a message that lists the three).
    pub fn parse(name: &str) -> Result<Api, GpuError> {
        match name {
            "" | "auto" => Ok(Api::Auto),
            "vulkan" => Ok(Api::Vulkan),
            "gl" => Ok(Api::Gl),
            other => Err(GpuError::UnknownApi(other.to_string())),
        }
    }
}

/// What went wrong with the GPU: no adapter, no device, or an error the device reported.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum GpuError {
    /// A graphics API name other than `vulkan`, `gl` or `auto`.
    #[error("'{0}' is not a graphics API; expected vulkan, gl or auto")]
    UnknownApi(String),
    /// An anti-aliasing name other than `msaa`, `fxaa` or `off`.
    #[error("'{0}' is no anti-aliasing; expected msaa, fxaa or off")]
    UnknownAntialias(String),
    /// Neither a Vulkan nor a GL adapter ([`NO_ADAPTER`]).
    #[error("{NO_ADAPTER}")]
    NoAdapter,
    /// No Vulkan adapter (for [`Api::Vulkan`]); `reason` is wgpu's.
    #[error("no Vulkan adapter ({reason}); install mesa-vulkan-drivers and libvulkan1")]
    NoVulkan { reason: String },
    /// No GL adapter (for [`Api::Gl`]); `reason` is wgpu's.
    #[error("no OpenGL (EGL) adapter ({reason}); install libegl1 and libgl1-mesa-dri")]
    NoGl { reason: String },
    /// The adapter would not open a device.
    #[error("cannot open the GPU device on {adapter}: {reason}")]
    Device { adapter: String, reason: String },
    /// The device reported `error` (out of memory, a validation error) while the renderer
    /// was doing `what`.
    #[error("{what} failed: {error}")]
    Reported { what: String, error: String },
}

impl From<GpuError> for String {
    fn from(e: GpuError) -> String {
        e.to_string()
    }
}

/// An adapter, its device and queue.
///
/// The instance, adapter, device, queue and adapter info belong together (the device was
/// opened on the adapter, its error handler feeds [`Gpu::check`], the info is the adapter's),
/// so they are read through accessors and never replaced one by one.
#[derive(Clone)]
pub struct Gpu {
    instance: wgpu::Instance,
    adapter: wgpu::Adapter,
    device: wgpu::Device,
    queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
    /// Errors the device reported outside any error scope (out of memory, validation), kept
    /// for [`Gpu::check`] instead of wgpu's default of panicking.
    errors: std::sync::Arc<std::sync::Mutex<Vec<String>>>,
    /// How pictures are anti-aliased: [`Antialias::Msaa`] on a hardware GPU,
    /// [`Antialias::Fxaa`] on a software rasteriser (where 4× MSAA doubles a picture's cost),
    /// chosen when the device opens; the application may choose otherwise. A plain option:
    /// it is read when a [`crate::Renderer`] is made ([`Gpu::msaa_for`]) and when a picture is
    /// read back, and a renderer keeps the sample count it was made with, so setting it later
    /// changes only renderers made after.
    pub antialias: Antialias,
}

/// How pictures are anti-aliased.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Antialias {
    /// 4× multisampling, where the colour format supports it.
    Msaa,
    /// Single-sampled, then [`crate::fxaa::fxaa`] on the picture read back (before its text
    /// is drawn).
    Fxaa,
    /// Neither (drafts).
    Off,
}

impl Antialias {
    /// `msaa`, `fxaa` or `off`.
    ///
    /// # Errors
    /// Any other name ([`GpuError::UnknownAntialias`], a sentence that lists the three).
    pub fn parse(name: &str) -> Result<Antialias, GpuError> {
        match name {
            "msaa" => Ok(Antialias::Msaa),
            "fxaa" => Ok(Antialias::Fxaa),
            "off" => Ok(Antialias::Off),
            other => Err(GpuError::UnknownAntialias(other.to_string())),
        }
    }
}

impl fmt::Debug for Gpu {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Gpu({})", self.describe())
    }
}

/// The limits asked for: WebGPU's downlevel defaults, with the adapter's texture sizes, up to
/// 8 storage buffers per stage (the compute kernel binds six) and the adapter's largest
/// storage binding and buffer.
fn limits(adapter: &wgpu::Adapter) -> wgpu::Limits {
    let a = adapter.limits();
    // WebGL2 has no compute shaders and no storage buffers: its own defaults
    let base = if can(adapter, wgpu::DownlevelFlags::COMPUTE_SHADERS) {
        wgpu::Limits::downlevel_defaults()
    } else {
        wgpu::Limits::downlevel_webgl2_defaults()
    };
    let mut l = base.using_resolution(a.clone());
    l.max_storage_buffers_per_shader_stage = a.max_storage_buffers_per_shader_stage.min(8);
    l.max_storage_buffer_binding_size = a.max_storage_buffer_binding_size;
    l.max_buffer_size = a.max_buffer_size;
    l
}

/// Whether `adapter` has all of `flags` (the downlevel capabilities: every Vulkan, GL 4.3
/// and WebGPU device has them all; WebGL2 lacks compute and vertex storage).
fn can(adapter: &wgpu::Adapter, flags: wgpu::DownlevelFlags) -> bool {
    adapter.get_downlevel_capabilities().flags.contains(flags)
}

/// What to install when no adapter exists.
pub const NO_ADAPTER: &str = "no GPU adapter: neither Vulkan nor OpenGL (EGL) is available; install Mesa's software drivers (apt-get install mesa-vulkan-drivers libvulkan1, or libegl1 libgl1-mesa-dri for OpenGL)";

/// An error and its sources, joined with `: `.
fn chain(e: &(dyn std::error::Error + 'static)) -> String {
    let mut parts = vec![e.to_string()];
    let mut cur = e.source();
    while let Some(s) = cur {
        parts.push(s.to_string());
        cur = s.source();
    }
    parts.join(": ")
}

#[cfg(not(target_arch = "wasm32"))]
fn instance(backends: wgpu::Backends) -> wgpu::Instance {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = backends;
    desc.flags = wgpu::InstanceFlags::empty();
    wgpu::Instance::new(desc)
}

impl Gpu {
    /// Opens the device for `api`. `Auto` prefers Vulkan and falls back to GL.
    ///
    /// # Errors
    /// No adapter for `api` ([`GpuError::NoAdapter`], [`GpuError::NoVulkan`],
    /// [`GpuError::NoGl`], each saying what to install), or no device on it.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn request(api: Api) -> Result<Gpu, GpuError> {
        let order: &[Api] = match api {
            Api::Auto => &[Api::Vulkan, Api::Gl],
            Api::Vulkan => &[Api::Vulkan],
            Api::Gl => &[Api::Gl],
        };
        let mut last = None;
        for &a in order {
            let instance = instance(a.backends());
            let adapter =
                pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                    power_preference: wgpu::PowerPreference::HighPerformance,
                    force_fallback_adapter: false,
                    compatible_surface: None,
                    ..Default::default()
                }));
            match adapter {
                Ok(adapter) => return Self::open(instance, adapter),
                Err(e) => last = Some(e.to_string()),
            }
        }
        let reason = last.unwrap_or_default();
        Err(match api {
            Api::Auto => GpuError::NoAdapter,
            Api::Vulkan => GpuError::NoVulkan { reason },
            Api::Gl => GpuError::NoGl { reason },
        })
    }

    /// Opens a device on an adapter already chosen (the viewer chooses one for its surface).
    ///
    /// # Errors
    /// The adapter would not open a device ([`GpuError::Device`]).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn open(instance: wgpu::Instance, adapter: wgpu::Adapter) -> Result<Gpu, GpuError> {
        pollster::block_on(Self::open_async(instance, adapter))
    }

    /// [`Gpu::open`] without blocking (the only way in a browser, where the device comes in
    /// a later task).
    ///
    /// # Errors
    /// As [`Gpu::open`].
    pub async fn open_async(
        instance: wgpu::Instance,
        adapter: wgpu::Adapter,
    ) -> Result<Gpu, GpuError> {
        let info = adapter.get_info();
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("slerpscope"),
                required_features: wgpu::Features::empty(),
                required_limits: limits(&adapter),
                experimental_features: wgpu::ExperimentalFeatures::disabled(),
                memory_hints: wgpu::MemoryHints::Performance,
                trace: wgpu::Trace::Off,
            })
            .await
            .map_err(|e| GpuError::Device {
                adapter: info.name.clone(),
                reason: e.to_string(),
            })?;
        let errors = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
        let sink = errors.clone();
        device.on_uncaptured_error(std::sync::Arc::new(move |e: wgpu::Error| {
            // the description (or the chain of sources), one line, short
            let (kind, text) = match &e {
                wgpu::Error::OutOfMemory { source } => {
                    ("out of GPU memory", chain(source.as_ref()))
                }
                wgpu::Error::Validation {
                    source,
                    description,
                } => (
                    "GPU validation error",
                    if description.trim().is_empty() || description.trim() == "Validation Error" {
                        chain(source.as_ref())
                    } else {
                        description.clone()
                    },
                ),
                other => ("GPU error", other.to_string()),
            };
            let words: Vec<&str> = text.split_whitespace().collect();
            let one = words.join(" ");
            let short: String = if one.chars().count() > 200 {
                one.chars().take(200).collect::<String>() + "…"
            } else {
                one
            };
            if let Ok(mut v) = sink.lock() {
                v.push(format!("{kind}: {short}"));
            }
        }));
        let antialias = if info.device_type == wgpu::DeviceType::Cpu {
            Antialias::Fxaa
        } else {
            Antialias::Msaa
        };
        Ok(Gpu {
            instance,
            adapter,
            device,
            queue,
            info,
            errors,
            antialias,
        })
    }

    /// Fails with the first error the device reported since the last check (`what` says what
    /// was being done), and forgets the errors.
    ///
    /// # Errors
    /// The device reported an error: out of memory or a validation error
    /// ([`GpuError::Reported`]).
    pub fn check(&self, what: &str) -> Result<(), GpuError> {
        let mut v = self.errors.lock().unwrap_or_else(|e| e.into_inner());
        match v.first().cloned() {
            None => Ok(()),
            Some(error) => {
                v.clear();
                Err(GpuError::Reported {
                    what: what.to_string(),
                    error,
                })
            }
        }
    }

    /// Whether the device runs compute shaders (`shaders/eval.wgsl`; not WebGL2).
    #[must_use]
    pub fn has_compute(&self) -> bool {
        can(&self.adapter, wgpu::DownlevelFlags::COMPUTE_SHADERS)
    }

    /// Whether its vertex shaders read storage buffers (the tubes' `vs_tube`; not WebGL2).
    #[must_use]
    pub fn has_vertex_storage(&self) -> bool {
        can(&self.adapter, wgpu::DownlevelFlags::VERTEX_STORAGE)
            && self.device.limits().max_storage_buffers_per_shader_stage > 0
    }

    /// The instance the adapter was found on.
    #[must_use]
    pub fn instance(&self) -> &wgpu::Instance {
        &self.instance
    }

    /// The adapter the device was opened on.
    #[must_use]
    pub fn adapter(&self) -> &wgpu::Adapter {
        &self.adapter
    }

    /// The device (its uncaptured errors are kept for [`Gpu::check`]).
    #[must_use]
    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    /// A 2-D texture of `size` pixels, one mip level, `samples` samples: the render targets
    /// of pictures, windows and the web canvas.
    #[must_use]
    pub fn texture_2d(
        &self,
        label: &str,
        (width, height): (u32, u32),
        samples: u32,
        format: wgpu::TextureFormat,
        usage: wgpu::TextureUsages,
    ) -> wgpu::Texture {
        self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: samples,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        })
    }

    /// The device's queue.
    #[must_use]
    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    /// The adapter's name, backend and driver.
    #[must_use]
    pub fn info(&self) -> &wgpu::AdapterInfo {
        &self.info
    }

    /// `name (backend)`.
    #[must_use]
    pub fn describe(&self) -> String {
        format!("{} ({:?})", self.info.name, self.info.backend)
    }

    /// The largest texture side the device allows.
    #[must_use]
    pub fn max_texture_side(&self) -> u32 {
        self.device.limits().max_texture_dimension_2d
    }

    /// Whether a picture of `width × height` fits the device's textures.
    ///
    /// # Errors
    /// [`TextureLimit`] naming the size and the limit, where a side exceeds
    /// [`Gpu::max_texture_side`].
    pub fn check_texture_size(&self, width: u32, height: u32) -> Result<(), TextureLimit> {
        let max = self.max_texture_side();
        if width > max || height > max {
            return Err(TextureLimit { width, height, max });
        }
        Ok(())
    }

    /// The MSAA sample count to use for `format`: 4 where supported and [`Gpu::antialias`] is
    /// [`Antialias::Msaa`], else 1.
    #[must_use]
    pub fn msaa_for(&self, format: wgpu::TextureFormat) -> u32 {
        if self.antialias != Antialias::Msaa {
            return 1;
        }
        let f = self.adapter.get_texture_format_features(format).flags;
        if f.sample_count_supported(4)
            && f.contains(wgpu::TextureFormatFeatureFlags::MULTISAMPLE_RESOLVE)
        {
            4
        } else {
            1
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_carry_their_values_and_say_what_to_do() {
        assert_eq!(Api::parse("gl"), Ok(Api::Gl));
        let e = Api::parse("metal").unwrap_err();
        assert_eq!(e, GpuError::UnknownApi("metal".into()));
        assert_eq!(
            e.to_string(),
            "'metal' is not a graphics API; expected vulkan, gl or auto"
        );
        assert_eq!(GpuError::NoAdapter.to_string(), NO_ADAPTER);
        let e = GpuError::Reported {
            what: "rendering".into(),
            error: "out of GPU memory: x".into(),
        };
        assert_eq!(String::from(e), "rendering failed: out of GPU memory: x");
    }
}

/// A picture larger than the device's textures ([`Gpu::check_texture_size`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TextureLimit {
    pub width: u32,
    pub height: u32,
    /// The device's largest texture side.
    pub max: u32,
}

impl TextureLimit {
    /// The message, with the request named in the caller's words (`--size`, `size`).
    #[must_use]
    pub fn message(&self, what: &str) -> String {
        format!(
            "{what} {}x{} exceeds the adapter's texture limit of {} pixels per side",
            self.width, self.height, self.max
        )
    }
}

/// Maps `slice` for reading once `submission` is done, without blocking: the native backends
/// are polled to completion first (so the future is ready when it is first polled); in a
/// browser the map completes in a later task and the future waits for it.
///
/// # Errors
/// The map failed (the device was lost, or the buffer destroyed).
pub async fn map_read(
    gpu: &Gpu,
    slice: wgpu::BufferSlice<'_>,
    submission: wgpu::SubmissionIndex,
) -> Result<(), wgpu::BufferAsyncError> {
    let slot = Slot::default();
    let set = slot.clone();
    slice.map_async(wgpu::MapMode::Read, move |r| set.set(r));
    let _ = gpu.device().poll(wgpu::PollType::Wait {
        submission_index: Some(submission),
        timeout: None,
    });
    slot.await
}

/// A value that a callback sets once and a future waits for.
struct Slot<T>(std::sync::Arc<std::sync::Mutex<(Option<T>, Option<std::task::Waker>)>>);

impl<T> Default for Slot<T> {
    fn default() -> Self {
        Slot(Default::default())
    }
}

impl<T> Clone for Slot<T> {
    fn clone(&self) -> Self {
        Slot(self.0.clone())
    }
}

impl<T> Slot<T> {
    fn set(&self, v: T) {
        let mut g = self.0.lock().unwrap_or_else(|e| e.into_inner());
        g.0 = Some(v);
        if let Some(w) = g.1.take() {
            w.wake();
        }
    }
}

impl<T> std::future::Future for Slot<T> {
    type Output = T;
    fn poll(self: std::pin::Pin<&mut Self>, cx: &mut std::task::Context<'_>) -> std::task::Poll<T> {
        let mut g = self.0.lock().unwrap_or_else(|e| e.into_inner());
        match g.0.take() {
            Some(v) => std::task::Poll::Ready(v),
            None => {
                g.1 = Some(cx.waker().clone());
                std::task::Poll::Pending
            }
        }
    }
}
