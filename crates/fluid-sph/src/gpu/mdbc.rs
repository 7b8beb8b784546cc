//! mDBC on the resident GPU state (`mdbc.wgsl`): after each sort, every boundary
//! particle with a ghost node takes the fluid's density there, extrapolated to itself,
//! as [`crate::cpu::mdbc`] does on the host, so mDBC cases (the radiation and coupled
//! cases' default boundary) run the whole step on the GPU.

use super::resident::ResidentGrid;
use super::sort::StateBuffers;
use super::{GpuContext, bind, compile, storage_buffer, uniform_buffer, workgroups};
use crate::SphError;
use crate::kernel::Wendland;
use crate::particles::{Kind, Particles};

/// The WGSL source of the stage.
pub const SHADER: &str = include_str!("mdbc.wgsl");

/// Invocations per workgroup.
const WORKGROUP: u32 = 64;

/// The uniform block `MdbcParams` of the shader.
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct MdbcParams {
    n: u32,
    row_width: u32,
    nx: u32,
    ny: u32,
    nz: u32,
    radius: i32,
    radius_y: i32,
    periodic_y: u32,
    mirror: u32,
    floor: u32,
    cell: f32,
    cell_y: f32,
    inv_h: f32,
    alpha: f32,
    rho0: f32,
    planar: u32,
}

/// The ghost-density pass and its ghost-node offsets (by GPU identity).
pub(crate) struct MdbcStage {
    pipeline: wgpu::ComputePipeline,
    bind: wgpu::BindGroup,
    ghost: wgpu::Buffer,
    groups: (u32, u32),
    _keep: wgpu::Buffer,
}

impl MdbcStage {
    /// The stage for `n` particles on `grid` (stencil half-width `radius` cells) over
    /// `state`; `floor` raises densities below ρ₀ to it. [`MdbcStage::set_ghosts`] must
    /// follow.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        ctx: &GpuContext,
        n: usize,
        grid: &ResidentGrid,
        radius: usize,
        kernel: &Wendland,
        rho0: f64,
        floor: bool,
        state: &StateBuffers,
        key_start: &wgpu::Buffer,
    ) -> Result<Self, SphError> {
        let d = &ctx.device;
        let mut p = compile(d, "mdbc.wgsl", SHADER, &["ghost_densities"])?;
        let pipeline = p.pop().expect("one entry point");
        let groups = workgroups(
            n,
            WORKGROUP,
            ctx.limits.max_compute_workgroups_per_dimension,
        );
        let params = MdbcParams {
            n: n as u32,
            row_width: groups.2,
            nx: grid.dims[0] as u32,
            ny: grid.dims[1] as u32,
            nz: grid.dims[2] as u32,
            radius: radius as i32,
            radius_y: grid.radius_y as i32,
            periodic_y: grid.periodic_y as u32,
            mirror: grid.mirror,
            floor: floor as u32,
            cell: grid.cell[0] as f32,
            cell_y: grid.cell[1] as f32,
            inv_h: (1.0 / kernel.h) as f32,
            alpha: kernel.alpha as f32,
            rho0: rho0 as f32,
            planar: kernel.dimensions.is_planar() as u32,
        };
        let uniform = uniform_buffer(d, &ctx.queue, "mdbc params", &params);
        let ghost = storage_buffer(d, "ghost nodes", n as u64 * 16);
        let bind = bind(
            d,
            &pipeline,
            "mdbc",
            &[
                (0, &uniform),
                (1, &state.pos),
                (2, &state.vel),
                (3, &state.mass),
                (4, &state.cell),
                (5, key_start),
                (6, &state.id),
                (7, &ghost),
            ],
        );
        Ok(Self {
            pipeline,
            bind,
            ghost,
            groups: (groups.0, groups.1),
            _keep: uniform,
        })
    }

    /// Writes the ghost-node offsets: `template` is indexed by GPU identity.
    pub fn set_ghosts(&self, queue: &wgpu::Queue, template: &Particles) {
        let rows: Vec<[f32; 4]> = (0..template.len())
            .map(|i| {
                let o = template.ghost[i];
                let has = template.kind[i] != Kind::Fluid && o != [0.0; 3];
                [o[0] as f32, o[1] as f32, o[2] as f32, has as u32 as f32]
            })
            .collect();
        queue.write_buffer(&self.ghost, 0, bytemuck::cast_slice(&rows));
    }

    /// Records the pass.
    pub fn encode(&self, pass: &mut wgpu::ComputePass) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind, &[]);
        pass.dispatch_workgroups(self.groups.0, self.groups.1, 1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use naga::ScalarKind::{Float, Sint, Uint};

    #[test]
    fn wgsl_params_block_matches_the_rust_struct() {
        let fields = crate::block_fields![MdbcParams;
            n: Uint, row_width: Uint, nx: Uint, ny: Uint, nz: Uint, radius: Sint,
            radius_y: Sint, periodic_y: Uint, mirror: Uint, floor: Uint, cell: Float,
            cell_y: Float, inv_h: Float, alpha: Float, rho0: Float, planar: Uint,
        ];
        super::super::check_block(SHADER, "MdbcParams", size_of::<MdbcParams>(), &fields);
    }
}
