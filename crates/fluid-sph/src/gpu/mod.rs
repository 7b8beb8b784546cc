//! The GPU backend (wgpu compute, WGSL): so far the pair terms of the right-hand side
//! ([`pairs`]), the stage that takes nearly all of a step's time. The host builds the
//! sorted view (cells, ghosts) and integrates, exactly as for the CPU backend, and the
//! GPU evaluates the same sums over the same view; tests prove the two agree. The pass
//! is labelled and, where the adapter has `TIMESTAMP_QUERY`, timed on the GPU
//! ([`pairs::StageTimings::kernel`]), so the kernel can be told from the transfers.
//!
//! Not yet on the GPU (see README): binning and sorting, the symplectic update, the
//! time-step reduction and the body-force reduction, so particles still travel to the
//! GPU and back every evaluation.

pub mod pairs;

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

impl GpuContext {
    /// The adapter wgpu offers first (honouring `WGPU_BACKEND` etc.), high performance
    /// preferred.
    fn request_adapter() -> Result<wgpu::Adapter, SphError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            ..Default::default()
        }))
        .map_err(|e| SphError::invalid("backend", format!("no GPU adapter: {e}")))
    }

    /// Whether an adapter exists, without opening a device on it (what `auto` would
    /// find).
    pub fn adapter_present() -> bool {
        Self::request_adapter().is_ok()
    }

    /// A device and queue on the first adapter wgpu offers, or an error saying there is
    /// none.
    pub fn new() -> Result<Self, SphError> {
        let adapter = Self::request_adapter()?;
        let info = adapter.get_info();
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
            adapter: format!("{} ({:?}, {:?})", info.name, info.backend, info.device_type),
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
            Backend::Auto => Ok(Self::new().ok()),
        }
    }
}
