//! Binning and counting sort of the resident state on the GPU (`sort.wgsl`): once per
//! right-hand-side evaluation the particles are re-binned into the cells they now lie
//! in, counted per key, the counts prefix-summed into key starts, scattered, sorted by
//! identity within each key (so runs are deterministic) and every state array gathered
//! into the new order — the layout of the host's view, which the pair kernel reads.

use super::{GpuContext, bind, compile, storage_buffer, uniform_buffer, workgroups};
use crate::SphError;

/// The WGSL source of the stage.
pub const SHADER: &str = include_str!("sort.wgsl");

/// Invocations per workgroup of the per-particle and per-key kernels.
const WORKGROUP: u32 = 64;
/// Keys per workgroup of the prefix sum.
const SCAN_BLOCK: usize = 256;

/// The uniform block `SortParams` of the shader.
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct SortParams {
    n: u32,
    keys: u32,
    nx: u32,
    ny: u32,
    nz: u32,
    row_width: u32,
    cell: f32,
    key_row_width: u32,
    cell_y: f32,
    periodic_y: u32,
}

/// The uniform block `ScanParams` of one prefix-sum level.
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct ScanParams {
    len: u32,
    blocks: u32,
    pad0: u32,
    pad1: u32,
}

/// The resident particle state, one set of arrays in one order.
pub(crate) struct StateBuffers {
    /// (cell x, y, z, kind) as i32.
    pub cell: wgpu::Buffer,
    /// (offset from the cell's corner, cell x as f32).
    pub pos: wgpu::Buffer,
    /// (velocity, ρ − ρ₀).
    pub vel: wgpu::Buffer,
    /// (velocity, ρ − ρ₀ at the step's start: the predictor's saved state; positions
    /// need none, the corrector finishing from the half-step ones).
    pub vel0: wgpu::Buffer,
    /// Mass.
    pub mass: wgpu::Buffer,
    /// Stable identity (index into the host's template).
    pub id: wgpu::Buffer,
}

impl StateBuffers {
    /// Arrays for `n` particles.
    pub fn new(device: &wgpu::Device, n: usize) -> Self {
        let v4 = |l: &str| storage_buffer(device, l, n as u64 * 16);
        Self {
            cell: v4("cell"),
            pos: v4("pos"),
            vel: v4("vel"),
            vel0: v4("vel0"),
            mass: storage_buffer(device, "mass", n as u64 * 4),
            id: storage_buffer(device, "id", n as u64 * 4),
        }
    }

    /// The arrays of four words per particle.
    fn vec4s(&self) -> [&wgpu::Buffer; 4] {
        [&self.cell, &self.pos, &self.vel, &self.vel0]
    }

    /// The arrays of one word per particle.
    fn words(&self) -> [&wgpu::Buffer; 2] {
        [&self.mass, &self.id]
    }

    /// Bytes per particle.
    pub const BYTES: usize = 4 * 16 + 2 * 4;
}

/// One level of the prefix sum.
struct Level {
    /// For `scan_block`.
    scan: wgpu::BindGroup,
    /// The same buffers for `add_block` (a derived layout belongs to one pipeline).
    add: wgpu::BindGroup,
    groups: (u32, u32),
}

/// The pipelines, scratch buffers and bind groups of the sort.
pub(crate) struct Sorter {
    bin: wgpu::ComputePipeline,
    scan_block: wgpu::ComputePipeline,
    add_block: wgpu::ComputePipeline,
    scatter: wgpu::ComputePipeline,
    sort_cells: wgpu::ComputePipeline,
    permute4: wgpu::ComputePipeline,
    permute1: wgpu::ComputePipeline,
    bin_bind: wgpu::BindGroup,
    scatter_bind: wgpu::BindGroup,
    sort_bind: wgpu::BindGroup,
    /// Gathering each state array into `gathered` (the four vec4 arrays, then mass and
    /// identity), the array it is copied back to, and its bytes.
    permute_bind: Vec<(wgpu::BindGroup, wgpu::Buffer, u64)>,
    gathered: wgpu::Buffer,
    levels: Vec<Level>,
    particle_groups: (u32, u32),
    key_groups: (u32, u32),
    /// Start of each key's range (keys + 1 entries), read by the pair kernel.
    pub key_start: wgpu::Buffer,
    _scratch: Vec<wgpu::Buffer>,
}

impl Sorter {
    /// Bytes per particle of the scratch arrays (key, rank, order, and the array each
    /// state array is gathered into).
    pub const BYTES_PER_PARTICLE: usize = 12 + 16;

    /// The sort of the `n` particles of `state` over a grid of `dims` cells of side
    /// `cell` (`cell_y` along y, which wraps if `periodic_y`; 2 keys per cell).
    pub fn new(
        ctx: &GpuContext,
        n: usize,
        dims: [usize; 3],
        [cell, cell_y]: [f32; 2],
        periodic_y: bool,
        state: &StateBuffers,
    ) -> Result<Self, SphError> {
        let d = &ctx.device;
        let max = ctx.limits.max_compute_workgroups_per_dimension;
        let p = compile(
            d,
            "sort.wgsl",
            SHADER,
            &[
                "bin",
                "scan_block",
                "add_block",
                "scatter",
                "sort_cells",
                "permute4",
                "permute1",
            ],
        )?;
        let [
            bin,
            scan_block,
            add_block,
            scatter,
            sort_cells,
            permute4,
            permute1,
        ] = <[wgpu::ComputePipeline; 7]>::try_from(p).expect("seven entry points");
        let keys = dims[0] * dims[1] * dims[2] * 2;
        let particle_groups = workgroups(n, WORKGROUP, max);
        let key_groups = workgroups(keys, WORKGROUP, max);
        let params = SortParams {
            n: n as u32,
            keys: keys as u32,
            nx: dims[0] as u32,
            ny: dims[1] as u32,
            nz: dims[2] as u32,
            row_width: particle_groups.2,
            cell,
            key_row_width: key_groups.2,
            cell_y,
            periodic_y: periodic_y as u32,
        };
        let uniform = uniform_buffer(d, &ctx.queue, "sort params", &params);
        let key = storage_buffer(d, "key", n as u64 * 4);
        let rank = storage_buffer(d, "rank", n as u64 * 4);
        let order = storage_buffer(d, "order", n as u64 * 4);
        let key_start = storage_buffer(d, "key start", (keys as u64 + 1) * 4);
        let bin_bind = {
            let st = state;
            bind(
                d,
                &bin,
                "bin",
                &[
                    (0, &uniform),
                    (1, &st.cell),
                    (2, &st.pos),
                    (4, &key),
                    (5, &rank),
                    (6, &key_start),
                ],
            )
        };
        let scatter_bind = bind(
            d,
            &scatter,
            "scatter",
            &[
                (0, &uniform),
                (10, &key_start),
                (11, &key),
                (12, &rank),
                (13, &order),
            ],
        );
        let sort_bind = {
            bind(
                d,
                &sort_cells,
                "sort cells",
                &[
                    (0, &uniform),
                    (14, &key_start),
                    (15, &order),
                    (16, &state.id),
                ],
            )
        };
        // each array gathered into one scratch array and copied back
        let gathered = storage_buffer(d, "gathered", n as u64 * 16);
        let mut permute_bind: Vec<(wgpu::BindGroup, wgpu::Buffer, u64)> = state
            .vec4s()
            .iter()
            .map(|a| {
                let g = bind(
                    d,
                    &permute4,
                    "permute",
                    &[(0, &uniform), (17, &order), (18, a), (19, &gathered)],
                );
                (g, (*a).clone(), n as u64 * 16)
            })
            .collect();
        for a in state.words() {
            let g = bind(
                d,
                &permute1,
                "permute words",
                &[(0, &uniform), (17, &order), (20, a), (21, &gathered)],
            );
            permute_bind.push((g, a.clone(), n as u64 * 4));
        }
        // prefix-sum levels: the key counts, then each level's block sums, until one
        // block holds them all
        let mut levels = Vec::new();
        let mut scratch = Vec::new();
        let mut data = key_start.clone();
        let mut len = keys + 1;
        loop {
            let blocks = len.div_ceil(SCAN_BLOCK);
            let sums = storage_buffer(d, "block sums", blocks as u64 * 4);
            let u = uniform_buffer(
                d,
                &ctx.queue,
                "scan params",
                &ScanParams {
                    len: len as u32,
                    blocks: blocks as u32,
                    pad0: 0,
                    pad1: 0,
                },
            );
            let g = workgroups(len, SCAN_BLOCK as u32, max);
            levels.push(Level {
                scan: bind(d, &scan_block, "scan", &[(7, &u), (8, &data), (9, &sums)]),
                add: bind(d, &add_block, "add", &[(7, &u), (8, &data), (9, &sums)]),
                groups: (g.0, g.1),
            });
            scratch.push(u);
            data = sums.clone();
            scratch.push(sums);
            if blocks == 1 {
                break;
            }
            len = blocks;
        }
        scratch.extend([uniform, key, rank, order]);
        Ok(Self {
            bin,
            scan_block,
            add_block,
            scatter,
            sort_cells,
            permute4,
            permute1,
            bin_bind,
            scatter_bind,
            sort_bind,
            permute_bind,
            gathered,
            levels,
            particle_groups: (particle_groups.0, particle_groups.1),
            key_groups: (key_groups.0, key_groups.1),
            key_start,
            _scratch: scratch,
        })
    }

    /// Records the binning alone: offsets moved into the cells the particles lie in
    /// (the counts it leaves are cleared by the next sort).
    pub fn encode_bin(&self, enc: &mut wgpu::CommandEncoder) {
        let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("bin"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&self.bin);
        pass.set_bind_group(0, &self.bin_bind, &[]);
        pass.dispatch_workgroups(self.particle_groups.0, self.particle_groups.1, 1);
    }

    /// Records the sort: binning, counts, prefix sum, scatter and the sort within
    /// keys in one pass, then each state array gathered into the new order (a pass
    /// each) and copied back; every pass is timed with what `timestamps` gives.
    pub fn encode<'q>(
        &self,
        enc: &mut wgpu::CommandEncoder,
        timestamps: &dyn Fn() -> Option<wgpu::ComputePassTimestampWrites<'q>>,
    ) {
        enc.clear_buffer(&self.key_start, 0, None);
        let (px, py) = self.particle_groups;
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("bin and sort"),
                timestamp_writes: timestamps(),
            });
            pass.set_pipeline(&self.bin);
            pass.set_bind_group(0, &self.bin_bind, &[]);
            pass.dispatch_workgroups(px, py, 1);
            pass.set_pipeline(&self.scan_block);
            for l in &self.levels {
                pass.set_bind_group(0, &l.scan, &[]);
                pass.dispatch_workgroups(l.groups.0, l.groups.1, 1);
            }
            pass.set_pipeline(&self.add_block);
            for l in self.levels[..self.levels.len() - 1].iter().rev() {
                pass.set_bind_group(0, &l.add, &[]);
                pass.dispatch_workgroups(l.groups.0, l.groups.1, 1);
            }
            pass.set_pipeline(&self.scatter);
            pass.set_bind_group(0, &self.scatter_bind, &[]);
            pass.dispatch_workgroups(px, py, 1);
            pass.set_pipeline(&self.sort_cells);
            pass.set_bind_group(0, &self.sort_bind, &[]);
            pass.dispatch_workgroups(self.key_groups.0, self.key_groups.1, 1);
        }
        for (k, (bind, array, bytes)) in self.permute_bind.iter().enumerate() {
            {
                let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some("gather"),
                    timestamp_writes: timestamps(),
                });
                pass.set_pipeline(if k < 4 {
                    &self.permute4
                } else {
                    &self.permute1
                });
                pass.set_bind_group(0, bind, &[]);
                pass.dispatch_workgroups(px, py, 1);
            }
            enc.copy_buffer_to_buffer(&self.gathered, 0, array, 0, *bytes);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use naga::ScalarKind::{Float, Uint};

    #[test]
    fn wgsl_blocks_match_the_rust_structs() {
        let sort = crate::block_fields![SortParams;
            n: Uint, keys: Uint, nx: Uint, ny: Uint, nz: Uint, row_width: Uint, cell: Float,
            key_row_width: Uint, cell_y: Float, periodic_y: Uint,
        ];
        super::super::check_block(SHADER, "SortParams", size_of::<SortParams>(), &sort);
        let scan = crate::block_fields![ScanParams;
            len: Uint, blocks: Uint, pad0: Uint, pad1: Uint,
        ];
        super::super::check_block(SHADER, "ScanParams", size_of::<ScanParams>(), &scan);
    }
}
