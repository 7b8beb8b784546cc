//! The pair-term stage on the GPU (`pairs.wgsl`): uploads the sorted view, dispatches
//! one invocation per entry and reads back the sums in view order, the same
//! [`PairSums`] the CPU loop gives.

use super::{GpuContext, compile, host_buffer, map_read, storage_buffer};
use crate::SphError;
use crate::cpu::pairs::{PairConstants, PairSums};
use crate::cpu::view::View;
use crate::particles::Kind;

/// The WGSL source of the stage.
pub const SHADER: &str = include_str!("pairs.wgsl");

/// Invocations per workgroup (as in the shader).
pub(crate) const WORKGROUP: u32 = 64;

/// The uniform block of the shader.
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct Params {
    pub(crate) h: f32,
    pub(crate) inv_h: f32,
    pub(crate) gc: f32,
    pub(crate) eta2: f32,
    pub(crate) alpha: f32,
    pub(crate) laminar4: f32,
    pub(crate) diffusion: f32,
    pub(crate) hydrostatic: f32,
    pub(crate) cell: f32,
    pub(crate) support2: f32,
    pub(crate) radius: i32,
    pub(crate) nx: u32,
    pub(crate) ny: u32,
    pub(crate) nz: u32,
    pub(crate) entries: u32,
    pub(crate) n_real: u32,
    pub(crate) row_width: u32,
    pub(crate) gradient: u32,
    pub(crate) rho_base: f32,
    pub(crate) radius_y: i32,
    pub(crate) cell_y: f32,
    pub(crate) periodic_y: u32,
    pub(crate) mirror: u32,
    pub(crate) boundary_viscosity: f32,
    pub(crate) diffuse_with_boundary: u32,
}

impl Params {
    /// The block for `entries` view entries (`n_real` of them real particles) on a grid
    /// of `dims` cells, dispatched in rows of `row_width` invocations; `rho_base` is
    /// added to the stored densities.
    pub(crate) fn new(
        k: &PairConstants,
        dims: [usize; 3],
        entries: usize,
        n_real: usize,
        row_width: u32,
        rho_base: f32,
    ) -> Self {
        Self {
            h: k.h,
            inv_h: k.inv_h,
            gc: k.gc,
            eta2: k.eta2,
            alpha: k.alpha,
            laminar4: k.laminar4,
            diffusion: k.diffusion,
            hydrostatic: k.hydrostatic,
            cell: k.cell,
            support2: k.support2,
            radius: k.radius,
            nx: dims[0] as u32,
            ny: dims[1] as u32,
            nz: dims[2] as u32,
            entries: entries as u32,
            n_real: n_real as u32,
            row_width,
            gradient: k.gradient_diffusion as u32,
            rho_base,
            radius_y: k.radius,
            cell_y: k.cell,
            periodic_y: 0,
            mirror: 0,
            boundary_viscosity: k.boundary_viscosity,
            diffuse_with_boundary: k.diffuse_with_boundary as u32,
        }
    }
}

struct Buffers {
    entries: usize,
    keys: usize,
    posc: wgpu::Buffer,
    velr: wgpu::Buffer,
    props: wgpu::Buffer,
    cells: wgpu::Buffer,
    key_start: wgpu::Buffer,
    out_acc: wgpu::Buffer,
    out_nu: wgpu::Buffer,
    grad: wgpu::Buffer,
    with_grad: bool,
    read: wgpu::Buffer,
    uniform: wgpu::Buffer,
    bind: wgpu::BindGroup,
}

/// Time spent in the stage, for profiling: wall clock for packing and uploading the
/// view and for the dispatch with its read-back, and the kernel alone from GPU
/// timestamps where the adapter records them.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageTimings {
    /// Evaluations timed.
    pub evaluations: u64,
    /// Packing and uploading (s).
    pub upload: f64,
    /// Dispatch, wait and read-back (s).
    pub compute: f64,
    /// The compute pass alone, from GPU timestamps (s); `None` where the adapter has
    /// no timestamp queries.
    pub kernel: Option<f64>,
}

/// The pair-term stage: pipeline and buffers, grown as needed.
pub struct GpuPairs {
    pub(crate) ctx: GpuContext,
    pub(crate) pipeline: wgpu::ComputePipeline,
    buffers: Option<Buffers>,
    staging: Staging,
    timings: StageTimings,
    clock: Option<Clock>,
}

/// Two timestamps around the compute pass and the buffer they resolve into.
struct Clock {
    queries: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    /// Nanoseconds per timestamp tick.
    period: f64,
}

/// Bytes of the two resolved timestamps.
const CLOCK_BYTES: u64 = 16;

#[derive(Default)]
struct Staging {
    posc: Vec<[f32; 4]>,
    velr: Vec<[f32; 4]>,
    props: Vec<[f32; 4]>,
    cells: Vec<[u32; 4]>,
    grad: Vec<[f32; 4]>,
}

impl std::fmt::Debug for GpuPairs {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "GpuPairs({})", self.ctx.adapter)
    }
}

impl GpuPairs {
    /// Compiles the stage on the context's device.
    pub fn new(ctx: GpuContext) -> Result<Self, SphError> {
        let device = &ctx.device;
        let pipeline = compile(device, "pairs.wgsl", SHADER, &["pair_terms"])?
            .pop()
            .expect("one entry point");
        let clock = ctx.timestamps.then(|| Clock {
            queries: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("pair pass timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: 2,
            }),
            resolve: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("timestamps"),
                size: CLOCK_BYTES,
                usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            }),
            period: ctx.queue.get_timestamp_period() as f64,
        });
        let timings = StageTimings {
            kernel: clock.as_ref().map(|_| 0.0),
            ..Default::default()
        };
        Ok(Self {
            ctx,
            pipeline,
            buffers: None,
            staging: Staging::default(),
            timings,
            clock,
        })
    }

    /// The adapter, for messages.
    pub fn adapter(&self) -> &str {
        &self.ctx.adapter
    }

    /// Time spent so far.
    pub fn timings(&self) -> StageTimings {
        self.timings
    }

    /// Bytes per view entry on the GPU (inputs and outputs), without Antuono's density
    /// gradients (16 more with them).
    pub const BYTES_PER_ENTRY: usize = 4 * 16 + 16 + 4;

    /// The largest storage array the adapter binds (bytes): its binding limit, or its
    /// buffer limit where that is lower.
    pub(crate) fn largest_array(&self) -> u64 {
        let l = &self.ctx.limits;
        l.max_storage_buffer_binding_size.min(l.max_buffer_size)
    }

    /// Refuses a view of `entries` particles and ghosts, or a neighbour grid of `keys`
    /// cell keys (two per cell: fluid and boundary), whose arrays exceed what the
    /// adapter binds, with the numbers.
    pub fn check_limits(&self, entries: usize, keys: usize) -> Result<(), SphError> {
        let limit = self.largest_array();
        let per_entry = entries as u64 * 16;
        if per_entry > limit {
            return Err(SphError::invalid(
                "backend",
                format!(
                    "{entries} particles and ghosts need {per_entry} bytes per array, more than the adapter binds ({limit} bytes: storage binding limit {}, buffer limit {}); use the CPU backend or a larger GPU",
                    self.ctx.limits.max_storage_buffer_binding_size,
                    self.ctx.limits.max_buffer_size
                ),
            ));
        }
        let key_bytes = (keys as u64 + 1) * 4;
        if key_bytes > limit {
            return Err(SphError::invalid(
                "backend",
                format!(
                    "the neighbour grid has {keys} cell keys ({key_bytes} bytes of key starts), more than the adapter binds ({limit} bytes): the particles span too large a box for their spacing; use the CPU backend or a larger GPU"
                ),
            ));
        }
        Ok(())
    }

    fn ensure(&mut self, entries: usize, keys: usize, with_grad: bool) {
        if let Some(b) = &self.buffers
            && b.entries >= entries
            && b.keys >= keys
            && (b.with_grad || !with_grad)
        {
            return;
        }
        // grown by powers of two, but never past what the adapter binds (checked above
        // for the sizes asked for)
        let limit = self.largest_array() as usize;
        let e = entries.next_power_of_two().min(limit / 16).max(entries);
        let k = keys.next_power_of_two().min(limit / 4 - 1).max(keys);
        let d = &self.ctx.device;
        let posc = storage_buffer(d, "posc", (e * 16) as u64);
        let velr = storage_buffer(d, "velr", (e * 16) as u64);
        let props = storage_buffer(d, "props", (e * 16) as u64);
        let cells = storage_buffer(d, "cells", (e * 16) as u64);
        let key_start = storage_buffer(d, "key_start", ((k + 1) * 4) as u64);
        let out_acc = storage_buffer(d, "out_acc", (e * 16) as u64);
        let out_nu = storage_buffer(d, "out_nu", (e * 4) as u64);
        // a placeholder unless the density gradients are used
        let grad = storage_buffer(d, "grad", if with_grad { e as u64 * 16 } else { 16 });
        let uniform = d.create_buffer(&wgpu::BufferDescriptor {
            label: Some("pair params"),
            size: std::mem::size_of::<Params>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        // the bind group lives as long as the buffers it binds
        let layout = self.pipeline.get_bind_group_layout(0);
        let entries: Vec<wgpu::BindGroupEntry> = [
            &uniform, &posc, &velr, &props, &cells, &key_start, &out_acc, &out_nu, &grad,
        ]
        .iter()
        .enumerate()
        .map(|(i, buf)| wgpu::BindGroupEntry {
            binding: i as u32,
            resource: buf.as_entire_binding(),
        })
        .collect();
        let bind = d.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("pair terms"),
            layout: &layout,
            entries: &entries,
        });
        self.buffers = Some(Buffers {
            entries: e,
            keys: k,
            read: host_buffer(d, "read back", (e * 20) as u64 + CLOCK_BYTES),
            posc,
            velr,
            props,
            cells,
            key_start,
            out_acc,
            out_nu,
            grad,
            with_grad,
            uniform,
            bind,
        });
    }

    /// The pair sums of every entry of `view` (ghosts get zero), as the CPU's
    /// `evaluate_chunk` gives them.
    pub fn evaluate(
        &mut self,
        view: &View,
        n_real: usize,
        k: &PairConstants,
        out: &mut Vec<PairSums>,
    ) -> Result<(), SphError> {
        let n = view.len();
        out.clear();
        out.resize(n, PairSums::default());
        if n == 0 {
            return Ok(());
        }
        let keys = view.key_start.len() - 1;
        self.check_limits(n, keys)?;
        let started = std::time::Instant::now();
        let grid = view.grid.expect("view built");
        self.ensure(n, keys, k.gradient_diffusion);
        let s = &mut self.staging;
        s.grad.clear();
        if k.gradient_diffusion {
            s.grad
                .extend((0..n).map(|i| [view.gx[i], view.gy[i], view.gz[i], 0.0]));
        }
        s.posc.clear();
        s.velr.clear();
        s.props.clear();
        s.cells.clear();
        for i in 0..n {
            s.posc
                .push([view.ox[i], view.oy[i], view.oz[i], view.cx[i]]);
            s.velr
                .push([view.vx[i], view.vy[i], view.vz[i], view.rho[i]]);
            s.props
                .push([view.prs[i], view.cs[i], view.mass[i], view.vol[i]]);
            let kind = match view.kind[i] {
                Kind::Fluid => 0,
                Kind::Wall => 1,
                Kind::Body => 2,
            };
            let ghost = if (view.src[i] as usize) < n_real {
                0
            } else {
                4
            };
            let c = view.cell[i];
            s.cells.push([c[0], c[1], c[2], kind + ghost]);
        }
        let groups = (n as u32).div_ceil(WORKGROUP);
        let gx = groups.min(self.ctx.limits.max_compute_workgroups_per_dimension);
        let gy = groups.div_ceil(gx);
        let params = Params::new(k, grid.dims, n, n_real, gx * WORKGROUP, 0.0);
        let (device, queue) = (&self.ctx.device, &self.ctx.queue);
        let b = self.buffers.as_ref().expect("ensured");
        queue.write_buffer(&b.posc, 0, bytemuck::cast_slice(&s.posc));
        queue.write_buffer(&b.velr, 0, bytemuck::cast_slice(&s.velr));
        queue.write_buffer(&b.props, 0, bytemuck::cast_slice(&s.props));
        queue.write_buffer(&b.cells, 0, bytemuck::cast_slice(&s.cells));
        queue.write_buffer(&b.key_start, 0, bytemuck::cast_slice(&view.key_start));
        if k.gradient_diffusion {
            queue.write_buffer(&b.grad, 0, bytemuck::cast_slice(&s.grad));
        }
        queue.write_buffer(&b.uniform, 0, bytemuck::bytes_of(&params));
        let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("pair terms"),
        });
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("pair terms"),
                timestamp_writes: self
                    .clock
                    .as_ref()
                    .map(|c| wgpu::ComputePassTimestampWrites {
                        query_set: &c.queries,
                        beginning_of_pass_write_index: Some(0),
                        end_of_pass_write_index: Some(1),
                    }),
            });
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &b.bind, &[]);
            pass.dispatch_workgroups(gx, gy, 1);
        }
        let acc_bytes = (n * 16) as u64;
        enc.copy_buffer_to_buffer(&b.out_acc, 0, &b.read, 0, acc_bytes);
        let nu_bytes = (n * 4) as u64;
        enc.copy_buffer_to_buffer(&b.out_nu, 0, &b.read, acc_bytes, nu_bytes);
        let stamps_at = acc_bytes + nu_bytes;
        let mut read_bytes = stamps_at;
        if let Some(c) = &self.clock {
            enc.resolve_query_set(&c.queries, 0..2, &c.resolve, 0);
            enc.copy_buffer_to_buffer(&c.resolve, 0, &b.read, stamps_at, CLOCK_BYTES);
            read_bytes += CLOCK_BYTES;
        }
        let uploaded = std::time::Instant::now();
        queue.submit([enc.finish()]);
        let (clock, kernel) = (&self.clock, &mut self.timings.kernel);
        map_read(&self.ctx, &b.read, read_bytes, |data| {
            let acc: &[[f32; 4]] = bytemuck::cast_slice(&data[..acc_bytes as usize]);
            let nu: &[f32] = bytemuck::cast_slice(&data[acc_bytes as usize..stamps_at as usize]);
            if let (Some(c), Some(k)) = (clock, kernel.as_mut()) {
                // 20 n bytes in, not necessarily 8-aligned
                let t: [u64; 2] = bytemuck::pod_read_unaligned(&data[stamps_at as usize..]);
                *k += t[1].saturating_sub(t[0]) as f64 * c.period * 1e-9;
            }
            for (i, o) in out.iter_mut().enumerate() {
                let a = acc[i];
                *o = PairSums {
                    acc: [a[0], a[1], a[2]],
                    drho: a[3],
                    nu: nu[i],
                };
            }
        })?;
        self.timings.evaluations += 1;
        self.timings.upload += (uploaded - started).as_secs_f64();
        self.timings.compute += uploaded.elapsed().as_secs_f64();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use naga::ScalarKind::{Float, Sint, Uint};

    /// The WGSL `Params` block matches the Rust struct uploaded into it.
    #[test]
    fn wgsl_params_block_matches_the_rust_struct() {
        let rust = crate::block_fields![Params;
            h: Float, inv_h: Float, gc: Float, eta2: Float, alpha: Float, laminar4: Float,
            diffusion: Float, hydrostatic: Float, cell: Float, support2: Float,
            radius: Sint, nx: Uint, ny: Uint, nz: Uint, entries: Uint, n_real: Uint,
            row_width: Uint, gradient: Uint, rho_base: Float, radius_y: Sint, cell_y: Float,
            periodic_y: Uint, mirror: Uint, boundary_viscosity: Float, diffuse_with_boundary: Uint,
        ];
        super::super::check_block(SHADER, "Params", std::mem::size_of::<Params>(), &rust);
    }
}
