//! The GPU backend (wgpu compute, WGSL), in two forms:
//!
//! * resident ([`resident`]): the whole step on the GPU — binning and counting sort
//!   ([`sort`]), the pair terms ([`pairs`]), the time-step reduction and the symplectic
//!   update with damping zones, periodic y, symmetry planes and the stability checks
//!   ([`integrate`]), mDBC's boundary densities ([`mdbc`]), particle shifting
//!   ([`shifting`]), the body's placement and force projection ([`body`]) — for DBC and
//!   mDBC without Antuono diffusion ([`resident::unsupported`]). Particles stay on the GPU: a batch
//!   of steps without a body reads back only the time steps and the flags; with a body,
//!   each evaluation reads back the generalised forces the driver needs.
//! * pair stage: for every other case the host builds the sorted view (cells, ghosts)
//!   and integrates, exactly as for the CPU backend, and the GPU evaluates the same
//!   pair sums over the same view. The pass is labelled and, where the adapter has
//!   `TIMESTAMP_QUERY`, timed on the GPU ([`pairs::StageTimings::kernel`]).
//!
//! Tests prove both agree with the CPU backend.

pub mod body;
pub mod integrate;
pub mod mdbc;
pub mod pairs;
pub mod resident;
pub mod shifting;
pub mod sort;

use crate::SphError;

/// Which backend evaluates the pair terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Backend {
    /// rayon on all cores [default].
    #[default]
    Cpu,
    /// A wgpu adapter; an error if there is none.
    Gpu,
    /// A GPU adapter if one exists, else the CPU.
    Auto,
}

impl std::str::FromStr for Backend {
    type Err = SphError;
    fn from_str(s: &str) -> Result<Self, SphError> {
        match s {
            "cpu" => Ok(Backend::Cpu),
            "gpu" => Ok(Backend::Gpu),
            "auto" => Ok(Backend::Auto),
            other => Err(SphError::invalid(
                "backend",
                format!("`{other}`: use cpu, gpu or auto"),
            )),
        }
    }
}

/// A device and its queue, with what the adapter is.
pub struct GpuContext {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// Adapter name, backend and type, for messages.
    pub adapter: String,
    /// The adapter's limits.
    pub limits: wgpu::Limits,
    /// Whether the device records GPU timestamps of compute passes (the adapter has
    /// `TIMESTAMP_QUERY`), so a stage's kernel time can be told from its transfers.
    pub timestamps: bool,
}

impl std::fmt::Debug for GpuContext {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "GpuContext({})", self.adapter)
    }
}

/// The environment variable that picks the GPU a run takes: an index into
/// [`gpu_adapters`]' list. `sweep --jobs N` sets it for each job on a machine with
/// several GPUs, so that the jobs spread over them; unset, a run takes the adapter wgpu
/// offers first (high performance preferred).
pub const ADAPTER_VARIABLE: &str = "HYDROELASTIC_GPU_ADAPTER";

fn instance() -> wgpu::Instance {
    wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env())
}

/// The adapter wgpu offers first (honouring `WGPU_BACKEND` etc.), high performance
/// preferred.
fn default_adapter(instance: &wgpu::Instance) -> Result<wgpu::Adapter, SphError> {
    pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        ..Default::default()
    }))
    .map_err(|e| SphError::invalid("backend", format!("no GPU adapter: {e}")))
}

/// Which of the adapters (backend, device type) wgpu lists count as the machine's GPUs:
/// those of the backend wgpu would take by default (`preferred`), since the other
/// backends list the same devices again, and of those the software (CPU) adapters only
/// where there is nothing else (lavapipe beside a real GPU is not one more GPU).
/// Returns their indices in the given order.
pub fn distinct_gpus(
    adapters: &[(wgpu::Backend, wgpu::DeviceType)],
    preferred: wgpu::Backend,
) -> Vec<usize> {
    let of_backend: Vec<usize> = (0..adapters.len())
        .filter(|&i| adapters[i].0 == preferred)
        .collect();
    let hardware: Vec<usize> = of_backend
        .iter()
        .copied()
        .filter(|&i| adapters[i].1 != wgpu::DeviceType::Cpu)
        .collect();
    if hardware.is_empty() {
        of_backend
    } else {
        hardware
    }
}

/// The machine's GPUs, in the order [`ADAPTER_VARIABLE`] counts them ([`distinct_gpus`]
/// of what wgpu lists); empty without an adapter.
pub fn gpu_adapters() -> Vec<wgpu::Adapter> {
    let instance = instance();
    let Ok(preferred) = default_adapter(&instance) else {
        return Vec::new();
    };
    let all = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()));
    let kinds: Vec<(wgpu::Backend, wgpu::DeviceType)> = all
        .iter()
        .map(|a| {
            let info = a.get_info();
            (info.backend, info.device_type)
        })
        .collect();
    let keep = distinct_gpus(&kinds, preferred.get_info().backend);
    all.into_iter()
        .enumerate()
        .filter(|(i, _)| keep.contains(i))
        .map(|(_, a)| a)
        .collect()
}

/// `check`'s lines on the GPUs: the list [`ADAPTER_VARIABLE`] counts, and which of them
/// a run of this backend takes, so that a user sets the variable (or sees a sweep
/// spread its jobs) knowing the indices. Nothing for the CPU backend where the variable
/// is unset: such a run touches no GPU.
pub fn describe_gpus(backend: Backend) -> Option<String> {
    let index = adapter_index_from_env();
    if backend == Backend::Cpu && matches!(index, Ok(None)) {
        return None;
    }
    let gpus = gpu_adapters();
    let listed = if gpus.is_empty() {
        "no GPU adapter".to_string()
    } else {
        format!(
            "GPUs by {ADAPTER_VARIABLE} index: {}",
            numbered_gpus(&gpus).join(", ")
        )
    };
    let takes = match (backend, index) {
        (Backend::Cpu, _) => {
            format!("the case's backend is cpu, so {ADAPTER_VARIABLE} is not read")
        }
        (_, Err(e)) => format!("a run is refused: {e}"),
        (_, Ok(Some(k))) if k >= gpus.len() => {
            format!(
                "a run is refused: {ADAPTER_VARIABLE} {}",
                no_such_gpu(k, &gpus)
            )
        }
        (_, Ok(Some(k))) => format!("a run takes GPU {k} ({ADAPTER_VARIABLE} = {k})"),
        (Backend::Gpu, Ok(None)) if gpus.is_empty() => "a gpu run is refused".to_string(),
        (Backend::Auto, Ok(None)) if gpus.is_empty() => "an auto run takes the CPU".to_string(),
        (_, Ok(None)) => format!(
            "a run takes the adapter wgpu offers first ({ADAPTER_VARIABLE} unset; a parallel sweep spreads its jobs over the GPUs)"
        ),
    };
    Some(format!("{listed}; {takes}"))
}

/// The GPUs as `k: name (backend, type)`, k the index [`ADAPTER_VARIABLE`] takes.
fn numbered_gpus(gpus: &[wgpu::Adapter]) -> Vec<String> {
    gpus.iter()
        .enumerate()
        .map(|(i, a)| format!("{i}: {}", describe_adapter(a)))
        .collect()
}

/// Why GPU k cannot be had: the one wording of `check`'s line and of the refusal a run
/// gets, with the list the index counts.
fn no_such_gpu(k: usize, gpus: &[wgpu::Adapter]) -> String {
    let listed = numbered_gpus(gpus);
    format!(
        "asks for GPU {k}, but this machine has {} GPU adapter(s){}",
        gpus.len(),
        if listed.is_empty() {
            String::new()
        } else {
            format!(" ({})", listed.join(", "))
        }
    )
}

/// An adapter's name, backend and type, for messages.
fn describe_adapter(adapter: &wgpu::Adapter) -> String {
    let info = adapter.get_info();
    format!("{} ({:?}, {:?})", info.name, info.backend, info.device_type)
}

/// The index [`ADAPTER_VARIABLE`] gives, if it is set; an error naming it where it is
/// not a whole number.
fn adapter_index_from_env() -> Result<Option<usize>, SphError> {
    match std::env::var(ADAPTER_VARIABLE) {
        Err(std::env::VarError::NotPresent) => Ok(None),
        Ok(v) => v.trim().parse().map(Some).map_err(|_| {
            SphError::invalid(
                ADAPTER_VARIABLE,
                format!("`{v}` is not the index of a GPU (0 for the first)"),
            )
        }),
        Err(e) => Err(SphError::invalid(ADAPTER_VARIABLE, e.to_string())),
    }
}

impl GpuContext {
    /// The adapter [`ADAPTER_VARIABLE`] names, else the one wgpu offers first.
    fn request_adapter() -> Result<wgpu::Adapter, SphError> {
        match adapter_index_from_env()? {
            None => default_adapter(&instance()),
            Some(k) => {
                let mut gpus = gpu_adapters();
                if k < gpus.len() {
                    Ok(gpus.swap_remove(k))
                } else {
                    Err(SphError::invalid(ADAPTER_VARIABLE, no_such_gpu(k, &gpus)))
                }
            }
        }
    }

    /// Whether an adapter exists (the one [`ADAPTER_VARIABLE`] names, where it is set),
    /// without opening a device on it (what `auto` would find).
    pub fn adapter_present() -> bool {
        Self::request_adapter().is_ok()
    }

    /// A device and queue on the adapter [`ADAPTER_VARIABLE`] names, else on the first
    /// adapter wgpu offers; or an error saying there is none.
    pub fn new() -> Result<Self, SphError> {
        let adapter = Self::request_adapter()?;
        let limits = adapter.limits();
        let features = adapter.features() & wgpu::Features::TIMESTAMP_QUERY;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("hydroelastic"),
            required_features: features,
            required_limits: limits.clone(),
            ..Default::default()
        }))
        .map_err(|e| SphError::invalid("backend", format!("GPU device: {e}")))?;
        Ok(Self {
            device,
            queue,
            adapter: describe_adapter(&adapter),
            limits,
            timestamps: features.contains(wgpu::Features::TIMESTAMP_QUERY),
        })
    }

    /// The context `backend` asks for: `None` for the CPU. `Auto` falls back to the CPU
    /// when there is no adapter; `Gpu` fails then.
    pub fn for_backend(backend: Backend) -> Result<Option<Self>, SphError> {
        match backend {
            Backend::Cpu => Ok(None),
            Backend::Gpu => Self::new().map(Some),
            // an adapter named by the environment is asked for, not fallen back from
            Backend::Auto if adapter_index_from_env()?.is_some() => Self::new().map(Some),
            Backend::Auto => Ok(Self::new().ok()),
        }
    }
}

/// Compiles the named entry points of a WGSL module, each with the layout wgpu derives
/// from the bindings it uses; a validation error names the module.
pub(crate) fn compile(
    device: &wgpu::Device,
    label: &str,
    source: &str,
    entry_points: &[&str],
) -> Result<Vec<wgpu::ComputePipeline>, SphError> {
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let pipelines = entry_points
        .iter()
        .map(|e| {
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(e),
                layout: None,
                module: &module,
                entry_point: Some(e),
                compilation_options: Default::default(),
                cache: None,
            })
        })
        .collect();
    if let Some(e) = pollster::block_on(scope.pop()) {
        return Err(SphError::invalid(
            "backend",
            format!("GPU shader {label}: {e}"),
        ));
    }
    Ok(pipelines)
}

/// A bind group of `pipeline`'s group 0 with the given (binding, buffer) pairs: exactly
/// the bindings its entry point uses.
pub(crate) fn bind(
    device: &wgpu::Device,
    pipeline: &wgpu::ComputePipeline,
    label: &str,
    buffers: &[(u32, &wgpu::Buffer)],
) -> wgpu::BindGroup {
    let entries: Vec<wgpu::BindGroupEntry> = buffers
        .iter()
        .map(|(b, buf)| wgpu::BindGroupEntry {
            binding: *b,
            resource: buf.as_entire_binding(),
        })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &entries,
    })
}

/// Workgroups for `items` invocations in groups of `size`: (x, y) counts within the
/// adapter's per-dimension limit and the row width (invocations per row of x groups).
pub(crate) fn workgroups(items: usize, size: u32, max_per_dim: u32) -> (u32, u32, u32) {
    let groups = (items.max(1) as u32).div_ceil(size);
    let gx = groups.min(max_per_dim);
    (gx, groups.div_ceil(gx), gx * size)
}

/// A storage buffer of `bytes` (at least 16) usable as a copy source and destination.
pub(crate) fn storage_buffer(device: &wgpu::Device, label: &str, bytes: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: bytes.max(16),
        usage: wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::COPY_DST
            | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    })
}

/// A uniform buffer holding `value`.
pub(crate) fn uniform_buffer<T: bytemuck::Pod>(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    value: &T,
) -> wgpu::Buffer {
    let b = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: std::mem::size_of::<T>() as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    queue.write_buffer(&b, 0, bytemuck::bytes_of(value));
    b
}

/// Maps the first `bytes` of `buffer` (a `MAP_READ` buffer whose copies into it have been
/// submitted), waits, hands the bytes to `read` and unmaps.
pub(crate) fn map_read<R>(
    ctx: &GpuContext,
    buffer: &wgpu::Buffer,
    bytes: u64,
    read: impl FnOnce(&[u8]) -> R,
) -> Result<R, SphError> {
    let fail = |e: String| SphError::Unstable(format!("GPU read-back: {e}"));
    let slice = buffer.slice(0..bytes);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    ctx.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| fail(e.to_string()))?;
    rx.recv()
        .map_err(|e| fail(e.to_string()))?
        .map_err(|e| fail(e.to_string()))?;
    let out = {
        let data = slice.get_mapped_range().map_err(|e| fail(e.to_string()))?;
        read(&data)
    };
    buffer.unmap();
    Ok(out)
}

/// A buffer the host reads: copy destination, mappable.
pub(crate) fn host_buffer(device: &wgpu::Device, label: &str, bytes: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: bytes.max(16),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// Reads `bytes` bytes from the start of `src` back to the host (blocking), through a
/// staging buffer made for the purpose (for occasional reads: outputs, checkpoints).
pub(crate) fn read_back(
    ctx: &GpuContext,
    src: &wgpu::Buffer,
    bytes: u64,
) -> Result<Vec<u8>, SphError> {
    let staging = host_buffer(&ctx.device, "read back", bytes);
    let mut enc = ctx
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("read back"),
        });
    enc.copy_buffer_to_buffer(src, 0, &staging, 0, bytes);
    ctx.queue.submit([enc.finish()]);
    map_read(ctx, &staging, bytes, |d| d.to_vec())
}

/// (name, offset, scalar kind) of each field of a Rust struct, for [`check_block`].
#[cfg(test)]
#[macro_export]
macro_rules! block_fields {
    ($t:ty; $($f:ident: $k:expr),* $(,)?) => {
        vec![$((stringify!($f), std::mem::offset_of!($t, $f), $k)),*]
    };
}

/// A WGSL struct is written by hand beside the Rust struct uploaded into it; naga's
/// layout of the shader's struct `name` must give the same member names, offsets,
/// 4-byte scalar kinds and size, or the shader reads the wrong constants.
#[cfg(test)]
pub(crate) fn check_block(
    shader: &str,
    name: &str,
    size: usize,
    rust: &[(&str, usize, naga::ScalarKind)],
) {
    let module = naga::front::wgsl::parse_str(shader).expect("the shader parses");
    let (members, span) = module
        .types
        .iter()
        .find_map(|(_, t)| match &t.inner {
            naga::TypeInner::Struct { members, span } if t.name.as_deref() == Some(name) => {
                Some((members.clone(), *span))
            }
            _ => None,
        })
        .unwrap_or_else(|| panic!("the shader declares struct {name}"));
    assert_eq!(span as usize, size, "size of {name}");
    assert_eq!(members.len(), rust.len(), "member count of {name}");
    for (m, &(field, offset, kind)) in members.iter().zip(rust) {
        assert_eq!(m.name.as_deref(), Some(field), "member order of {name}");
        assert_eq!(m.offset as usize, offset, "offset of {name}.{field}");
        match module.types[m.ty].inner {
            naga::TypeInner::Scalar(s) => {
                assert_eq!((s.kind, s.width), (kind, 4), "type of {name}.{field}")
            }
            ref other => panic!("{name}.{field} is {other:?}, not a 4-byte scalar"),
        }
    }
}

/// The storage buffers each entry point of `shader` uses, as wgpu counts them against
/// `max_storage_buffers_per_shader_stage` for a pipeline with an automatic layout (the
/// one [`compile`] builds): the storage-space globals the entry point reaches.
#[cfg(test)]
pub(crate) fn storage_buffers_per_entry_point(shader: &str) -> Vec<(String, u32)> {
    let module = naga::front::wgsl::parse_str(shader).expect("the shader parses");
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .expect("the shader validates");
    module
        .entry_points
        .iter()
        .enumerate()
        .map(|(i, entry)| {
            let uses = info.get_entry_point(i);
            let storage = module
                .global_variables
                .iter()
                .filter(|(handle, global)| {
                    matches!(global.space, naga::AddressSpace::Storage { .. })
                        && !uses[*handle].is_empty()
                })
                .count();
            (entry.name.clone(), storage as u32)
        })
        .collect()
}

#[cfg(test)]
mod adapter_tests {
    use super::distinct_gpus;
    use wgpu::{Backend as B, DeviceType as D};

    #[test]
    fn the_gpus_are_the_default_backends_hardware_adapters() {
        // two GPUs seen by Vulkan and again by GL, and lavapipe beside them
        let listed = [
            (B::Vulkan, D::DiscreteGpu),
            (B::Vulkan, D::Cpu),
            (B::Vulkan, D::DiscreteGpu),
            (B::Gl, D::DiscreteGpu),
            (B::Gl, D::DiscreteGpu),
        ];
        assert_eq!(distinct_gpus(&listed, B::Vulkan), vec![0, 2]);
        assert_eq!(distinct_gpus(&listed, B::Gl), vec![3, 4]);
        // a machine with lavapipe alone (CI) has that one
        let software = [(B::Vulkan, D::Cpu), (B::Gl, D::Cpu)];
        assert_eq!(distinct_gpus(&software, B::Vulkan), vec![0]);
        assert_eq!(distinct_gpus(&[], B::Vulkan), Vec::<usize>::new());
    }
}
