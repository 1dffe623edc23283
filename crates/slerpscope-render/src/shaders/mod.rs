//! The WGSL shaders of the renderer and their CPU mirrors, one file per shader:
//! [`eval`] mirrors `shaders/eval.wgsl` (the compute kernel that evaluates curves) and
//! [`scene`] mirrors `shaders/scene.wgsl` (meshes, surfaces, tubes and lines).
//!
//! Each file holds the shader's source, its buffer layouts as `#[repr(C)]` [`bytemuck::Pod`]
//! structs with the WGSL struct's member names, and the functions of the shader that the CPU
//! needs again, in f32 and in the same shape. A test per file checks every buffer layout
//! against the struct naga lays out from the WGSL (member names, offsets, sizes, struct
//! size).

pub mod eval;
pub mod scene;

/// The layout of the WGSL struct `name` in `module` as naga computes it: per member its name,
/// offset and size, and the struct's size.
#[cfg(test)]
pub(crate) fn wgsl_layout(module: &naga::Module, name: &str) -> (Vec<(String, u32, u32)>, u32) {
    let (_, ty) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("the shader has no struct {name}"));
    match &ty.inner {
        naga::TypeInner::Struct { members, span } => (
            members
                .iter()
                .map(|m| {
                    (
                        m.name.clone().unwrap_or_default(),
                        m.offset,
                        module.types[m.ty].inner.size(module.to_ctx()),
                    )
                })
                .collect(),
            *span,
        ),
        other => panic!("{name} is not a struct: {other:?}"),
    }
}

/// Asserts that the WGSL struct `$wgsl` of the naga module `$module` and the Rust struct
/// `$rust` have the same members (`$field`, in order), at the same offsets and of the same
/// sizes, and the same size.
#[cfg(test)]
macro_rules! assert_layout {
    ($module:expr, $wgsl:literal, $rust:ty, [$($field:ident),* $(,)?]) => {{
        let (members, span) = $crate::shaders::wgsl_layout(&$module, $wgsl);
        let rust: Vec<(String, u32, u32)> = vec![$((
            stringify!($field).to_string(),
            ::std::mem::offset_of!($rust, $field) as u32,
            $crate::shaders::size_of_field(|s: &$rust| &s.$field) as u32,
        )),*];
        assert_eq!(members, rust, "{} vs {}", $wgsl, stringify!($rust));
        assert_eq!(span as usize, ::std::mem::size_of::<$rust>(), "size of {}", $wgsl);
    }};
}
#[cfg(test)]
pub(crate) use assert_layout;

/// The size of the field that `f` picks (for [`assert_layout`]).
#[cfg(test)]
pub(crate) fn size_of_field<S, F>(_f: impl Fn(&S) -> &F) -> usize {
    std::mem::size_of::<F>()
}
