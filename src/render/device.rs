//! Adapter choice and device creation: Vulkan and GL adapters, sorted by a stable key so the
//! choice is the same on every run (a real GPU before a CPU rasteriser, Vulkan before GL, then
//! by name), optionally filtered by a case-insensitive name substring.

use super::AdapterSummary;
use crate::Error;

/// The environment variable that picks an adapter by (part of) its name.
pub const ADAPTER_ENV: &str = "SO3ANIM_ADAPTER";

/// The colour format rendered into (and read back): 8-bit sRGB with alpha.
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
/// The depth format.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Where an adapter's device type sorts: discrete, integrated, virtual GPU, then CPU.
fn type_rank(t: wgpu::DeviceType) -> u8 {
    match t {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Other => 3,
        wgpu::DeviceType::Cpu => 4,
    }
}

fn backend_rank(b: wgpu::Backend) -> u8 {
    match b {
        wgpu::Backend::Vulkan => 0,
        wgpu::Backend::Gl => 1,
        _ => 2,
    }
}

/// The summary of an adapter as the user sees it.
pub fn summary(info: &wgpu::AdapterInfo) -> AdapterSummary {
    AdapterSummary {
        name: info.name.clone(),
        backend: format!("{:?}", info.backend),
        driver: info.driver.clone(),
        driver_info: info.driver_info.clone(),
    }
}

/// The stable sort key of an adapter: preference first, then identity.
fn sort_key(info: &wgpu::AdapterInfo) -> (u8, u8, String, u32, u32, String) {
    (
        type_rank(info.device_type),
        backend_rank(info.backend),
        info.name.clone(),
        info.vendor,
        info.device,
        info.driver.clone(),
    )
}

/// The adapter filter in effect: the option if given, else the environment variable.
pub fn adapter_filter(option: Option<&str>) -> Option<String> {
    option
        .map(str::to_owned)
        .or_else(|| std::env::var(ADAPTER_ENV).ok())
        .map(|s| s.trim().to_lowercase())
        .filter(|s| !s.is_empty())
}

/// Picks the adapter: the first by `sort_key` among those whose "name backend" (lowercase,
/// e.g. "llvmpipe (llvm 15.0.6, 256 bits) vulkan") contains `filter`, so that `gl` or `vulkan`
/// pick a backend when two adapters share a name. GL adapters are only enumerated when no
/// Vulkan adapter matches (a GPU with a GL driver but no Vulkan driver loses to lavapipe then;
/// `gl` in the filter picks it).
pub fn choose_adapter(filter: Option<&str>) -> crate::Result<wgpu::Adapter> {
    let enumerate = |backends: wgpu::Backends| {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = backends;
        desc.flags = wgpu::InstanceFlags::empty();
        pollster::block_on(wgpu::Instance::new(desc).enumerate_adapters(backends))
    };
    let matches = |a: &wgpu::Adapter| {
        let i = a.get_info();
        filter.is_none_or(|f| format!("{} {:?}", i.name, i.backend).to_lowercase().contains(f))
    };
    // Vulkan first; GL (whose EGL probing is slow and noisy on headless machines) only when no
    // Vulkan adapter matches.
    let mut adapters = enumerate(wgpu::Backends::VULKAN);
    if !adapters.iter().any(matches) {
        adapters.extend(enumerate(wgpu::Backends::GL));
    }
    adapters.sort_by_cached_key(|a| sort_key(&a.get_info()));
    let seen: Vec<String> = adapters
        .iter()
        .map(|a| {
            let i = a.get_info();
            format!("{} ({:?}, {:?})", i.name, i.backend, i.device_type)
        })
        .collect();
    let seen_text = if seen.is_empty() {
        "none".to_owned()
    } else {
        seen.join("; ")
    };
    let filter_text = filter.map(|f| format!("named like {f:?} ")).unwrap_or_default();
    let chosen = adapters.into_iter().find(matches);
    if let Some(adapter) = &chosen {
        warn_if_gl_fallback(&adapter.get_info(), filter);
    }
    chosen.ok_or_else(|| match filter {
        Some(f) if !seen.is_empty() => Error::env(format!(
            "no graphics adapter matches {f:?} (from the adapter option or {ADAPTER_ENV}); adapters seen: \
             {seen_text}. Use part of one of these names, or `vulkan` / `gl` to pick a backend"
        )),
        _ => Error::env(format!(
            "no graphics adapter {filter_text}was found (adapters seen: {seen_text}). Install a Vulkan \
             driver: on Debian/Ubuntu without a GPU `apt-get install mesa-vulkan-drivers libvulkan1` \
             (lavapipe, a CPU rasteriser), or your GPU's driver; pick an adapter by name with \
             {ADAPTER_ENV}=NAME"
        )),
    })
}

/// Says on stderr that rendering falls back to the GL backend, unless the filter asked for GL:
/// without a Vulkan driver (or with it hidden) the frames come from another driver, slower and
/// not byte-identical to Vulkan's, and golden references were made on Vulkan. A warning, so
/// printed even with `--quiet`.
fn warn_if_gl_fallback(info: &wgpu::AdapterInfo, filter: Option<&str>) {
    if info.backend == wgpu::Backend::Gl && !filter.is_some_and(|f| f.contains("gl")) {
        eprintln!("{}", gl_fallback_warning(&info.name));
    }
}

/// The text of [`warn_if_gl_fallback`].
fn gl_fallback_warning(adapter: &str) -> String {
    format!(
        "so3anim: no Vulkan adapter found; rendering with the GL backend on {adapter:?} (slower, \
         and its pixels differ slightly from Vulkan's). Install a Vulkan driver (without a GPU: \
         apt-get install mesa-vulkan-drivers libvulkan1), or pass --adapter gl to choose GL and \
         silence this"
    )
}

/// How a frame is antialiased: multisampled, or with the 3D edges' coverage computed.
///
/// The overlay (2D rects, plot strokes, text) antialiases itself in every mode: strokes by
/// analytic coverage `clamp(half width + 1/2 - |distance|, 0, 1)`, text by the glyph atlas'
/// coverage. What MSAA or the edge pass adds is the coverage of 3D edges (silhouettes, ribbon
/// sides and creases of meshes and tubes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Antialiasing {
    /// One sample per pixel everywhere (`--msaa 1`): jagged 3D silhouettes.
    None,
    /// The whole frame with `n`-fold MSAA (`--msaa 4`); the default on GPUs.
    Frame(u32),
    /// One sample per pixel, the depth read back with the colour; then, on the CPU, every pixel
    /// a visible 3D edge cuts gets the colour 4x MSAA would give it, from the share of the 4
    /// standard sample positions across the edge ([`super::edges`]). The default on CPU
    /// rasterisers (lavapipe, llvmpipe), which shade every sample of a multisampled target: for
    /// the five-panel 1280x720 frame of `bench render` it costs them about a tenth of the frame
    /// (43 against 48 fps end to end), where 4x MSAA of the 3D views alone cost half of it.
    Edges,
}

impl Antialiasing {
    /// The samples per pixel of the 3D views (what `render.msaa` in a manifest records).
    pub fn view_samples(self) -> u32 {
        match self {
            Antialiasing::None | Antialiasing::Edges => 1,
            Antialiasing::Frame(n) => n,
        }
    }

    /// The samples per pixel of the frame's own target, where the overlay is drawn.
    pub fn frame_samples(self) -> u32 {
        match self {
            Antialiasing::Frame(n) => n,
            Antialiasing::None | Antialiasing::Edges => 1,
        }
    }

    /// A short name, as manifests and golden-image records write it: `none (1x)`,
    /// `3d-edges 4x coverage, overlay 1x` or `whole frame 4x`.
    pub fn label(self) -> String {
        match self {
            Antialiasing::None => "none (1x)".to_string(),
            Antialiasing::Frame(n) => format!("whole frame {n}x"),
            Antialiasing::Edges => "3d-edges 4x coverage, overlay 1x".to_string(),
        }
    }
}

/// The antialiasing: `--msaa 1` none, `--msaa N` the whole frame at N samples, if colour and
/// depth formats support it; by default the whole frame at 4 samples on a GPU, and the edge pass
/// ([`Antialiasing::Edges`]) on a CPU rasteriser or where 4 samples are unsupported, if the
/// adapter can copy depth textures (wgpu's GL backend cannot: there 4x, or none). CPU
/// rasterisers shade every sample, so whole-frame 4x MSAA costs them about 3x the frame time
/// (measured 10 vs 26-41 fps for the five-panel 1280x720 frame).
pub fn antialiasing(adapter: &wgpu::Adapter, requested: Option<u32>) -> crate::Result<Antialiasing> {
    let ok = |n: u32| {
        let color = adapter.get_texture_format_features(COLOR_FORMAT);
        let depth = adapter.get_texture_format_features(DEPTH_FORMAT);
        n == 1
            || (color.flags.sample_count_supported(n)
                && depth.flags.sample_count_supported(n)
                && color
                    .flags
                    .contains(wgpu::TextureFormatFeatureFlags::MULTISAMPLE_RESOLVE))
    };
    match requested {
        Some(1) => Ok(Antialiasing::None),
        Some(n) if ok(n) => Ok(Antialiasing::Frame(n)),
        Some(n) => Err(Error::input(format!(
            "the adapter {:?} cannot render with {n}x MSAA; use one of {:?}",
            adapter.get_info().name,
            [1, 2, 4, 8, 16]
                .into_iter()
                .filter(|&k| ok(k))
                .collect::<Vec<_>>()
        ))),
        None => {
            // The edge pass reads the depth back: wgpu's GL backend cannot copy depth textures.
            let depth_copies = adapter
                .get_downlevel_capabilities()
                .flags
                .contains(wgpu::DownlevelFlags::DEPTH_TEXTURE_AND_BUFFER_COPIES);
            let cpu = adapter.get_info().device_type == wgpu::DeviceType::Cpu;
            Ok(match (depth_copies, ok(4)) {
                (true, four) if cpu || !four => Antialiasing::Edges,
                (_, true) => Antialiasing::Frame(4),
                (_, false) => Antialiasing::None,
            })
        }
    }
}

/// Opens the device with the adapter's own limits (so large images work where it allows).
pub fn open_device(adapter: &wgpu::Adapter) -> crate::Result<(wgpu::Device, wgpu::Queue)> {
    let desc = wgpu::DeviceDescriptor {
        label: Some("so3anim"),
        required_limits: adapter.limits(),
        ..Default::default()
    };
    pollster::block_on(adapter.request_device(&desc)).map_err(|e| {
        Error::env(format!(
            "the adapter {:?} refused to open a device: {e}",
            adapter.get_info().name
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn info(name: &str, device_type: wgpu::DeviceType, backend: wgpu::Backend) -> wgpu::AdapterInfo {
        wgpu::AdapterInfo {
            name: name.into(),
            ..wgpu::AdapterInfo::new(device_type, backend)
        }
    }

    #[test]
    fn gpus_sort_before_cpu_rasterisers_and_vulkan_before_gl_whatever_the_order_seen() {
        use wgpu::{Backend, DeviceType};
        let mut seen = vec![
            info("llvmpipe", DeviceType::Cpu, Backend::Gl),
            info("llvmpipe", DeviceType::Cpu, Backend::Vulkan),
            info("Intel Arc", DeviceType::IntegratedGpu, Backend::Vulkan),
            info("NVIDIA H100", DeviceType::DiscreteGpu, Backend::Gl),
            info("NVIDIA H100", DeviceType::DiscreteGpu, Backend::Vulkan),
        ];
        let expected: Vec<_> = [4, 3, 2, 1, 0].map(|i| seen[i].clone()).into();
        for rotation in 0..seen.len() {
            seen.rotate_left(rotation);
            let mut sorted = seen.clone();
            sorted.sort_by_cached_key(sort_key);
            assert_eq!(sorted, expected);
        }
    }
}
