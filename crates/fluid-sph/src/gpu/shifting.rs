//! Particle shifting on the resident GPU state (`shifting.wgsl`): the host's scheme of
//! [`crate::cpu::shifting`] (Lind et al.'s Fickian shift with the free-surface
//! treatment, and optionally their Taylor correction), so the radiation cases' α = 0
//! scheme with shifting runs the whole step on the GPU. The shift comes from the
//! corrector's evaluation, as on the host: its direction and the fields' derivatives
//! along it are found before the corrector overwrites the half-step state, and the
//! shift, which scales with |v^{n+1}| dt, is applied after it.

use super::resident::ResidentGrid;
use super::sort::StateBuffers;
use super::{GpuContext, bind, compile, storage_buffer, uniform_buffer, workgroups};
use crate::SphError;
use crate::cpu::shifting::Shifting;
use crate::kernel::Wendland;

/// The WGSL source of the stage, after the clock it reads.
pub const SHADER: &str = concat!(include_str!("clock.wgsl"), include_str!("shifting.wgsl"));

/// Invocations per workgroup.
const WORKGROUP: u32 = 64;

/// The uniform block `ShiftParams` of the shader.
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ShiftParams {
    n: u32,
    row_width: u32,
    nx: u32,
    ny: u32,
    nz: u32,
    radius: i32,
    radius_y: i32,
    periodic_y: u32,
    mirror: u32,
    correction: u32,
    cell: f32,
    cell_y: f32,
    inv_h: f32,
    gc: f32,
    support2: f32,
    threshold: f32,
    coefficient_h: f32,
    limit: f32,
    pad0: u32,
    pad1: u32,
}

/// The buffers the stage reads besides the particle state.
pub(crate) struct ShiftInputs<'a> {
    /// (P/ρ², c, m, V) of the evaluation.
    pub props: &'a wgpu::Buffer,
    /// The sorted keys' starts.
    pub key_start: &'a wgpu::Buffer,
    /// The step's clock (dt, frozen).
    pub clock: &'a wgpu::Buffer,
}

/// The three shifting passes and their per-particle arrays.
pub(crate) struct ShiftingStage {
    concentration: wgpu::ComputePipeline,
    direction: wgpu::ComputePipeline,
    apply: wgpu::ComputePipeline,
    binds: [wgpu::BindGroup; 3],
    groups: (u32, u32),
    _keep: Vec<wgpu::Buffer>,
}

impl ShiftingStage {
    /// Bytes per particle of the stage's arrays.
    pub const BYTES_PER_PARTICLE: f64 = 48.0;

    /// The stage for `n` particles on `grid` (stencil half-width `radius` cells), with
    /// the host's settings `s` and Taylor correction if `correction`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        ctx: &GpuContext,
        n: usize,
        grid: &ResidentGrid,
        radius: usize,
        kernel: &Wendland,
        s: &Shifting,
        correction: bool,
        state: &StateBuffers,
        inputs: &ShiftInputs,
    ) -> Result<Self, SphError> {
        let d = &ctx.device;
        let p = compile(
            d,
            "shifting.wgsl",
            SHADER,
            &["concentration", "shift_direction", "apply_shift"],
        )?;
        let [concentration, direction, apply] =
            <[wgpu::ComputePipeline; 3]>::try_from(p).expect("three entry points");
        let groups = workgroups(
            n,
            WORKGROUP,
            ctx.limits.max_compute_workgroups_per_dimension,
        );
        let h = kernel.h;
        let params = ShiftParams {
            n: n as u32,
            row_width: groups.2,
            nx: grid.dims[0] as u32,
            ny: grid.dims[1] as u32,
            nz: grid.dims[2] as u32,
            radius: radius as i32,
            radius_y: grid.radius_y as i32,
            periodic_y: grid.periodic_y as u32,
            mirror: grid.mirror,
            correction: correction as u32,
            cell: grid.cell[0] as f32,
            cell_y: grid.cell[1] as f32,
            inv_h: (1.0 / h) as f32,
            // the host's walk: W'(r)/r = −5α/h² (1 − q/2)³
            gc: (-5.0 * kernel.alpha / (h * h)) as f32,
            support2: (kernel.support() * kernel.support()) as f32,
            threshold: s.surface_threshold as f32,
            coefficient_h: (s.coefficient * h) as f32,
            limit: (s.max_fraction_of_h * h) as f32,
            pad0: 0,
            pad1: 0,
        };
        let uniform = uniform_buffer(d, &ctx.queue, "shifting params", &params);
        let measures = storage_buffer(d, "shifting measures", n as u64 * 16);
        let dir = storage_buffer(d, "shift directions", n as u64 * 16);
        let along = storage_buffer(d, "shift derivatives", n as u64 * 16);
        let st = state;
        let neighbours = [
            (0, &uniform),
            (1, &st.pos),
            (2, &st.vel),
            (3, inputs.props),
            (4, &st.cell),
            (5, inputs.key_start),
            (6, &measures),
        ];
        let with_outputs: Vec<_> = neighbours
            .iter()
            .copied()
            .chain([(7, &dir), (8, &along)])
            .collect();
        let binds = [
            bind(d, &concentration, "shifting: concentration", &neighbours),
            bind(d, &direction, "shifting: direction", &with_outputs),
            bind(
                d,
                &apply,
                "shifting: apply",
                &[
                    (0, &uniform),
                    (7, &dir),
                    (8, &along),
                    (9, &st.pos),
                    (10, &st.vel),
                    (11, inputs.clock),
                ],
            ),
        ];
        Ok(Self {
            concentration,
            direction,
            apply,
            binds,
            groups: (groups.0, groups.1),
            _keep: vec![uniform, measures, dir, along],
        })
    }

    /// Records the concentration and direction passes: after the corrector's pair
    /// terms, before the corrector.
    pub fn encode_directions(&self, pass: &mut wgpu::ComputePass) {
        for (p, b) in [
            (&self.concentration, &self.binds[0]),
            (&self.direction, &self.binds[1]),
        ] {
            pass.set_pipeline(p);
            pass.set_bind_group(0, b, &[]);
            pass.dispatch_workgroups(self.groups.0, self.groups.1, 1);
        }
    }

    /// Records the shift itself: after the corrector, before damping and mirrors.
    pub fn encode_apply(&self, pass: &mut wgpu::ComputePass) {
        pass.set_pipeline(&self.apply);
        pass.set_bind_group(0, &self.binds[2], &[]);
        pass.dispatch_workgroups(self.groups.0, self.groups.1, 1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use naga::ScalarKind::{Float, Sint, Uint};

    #[test]
    fn wgsl_params_block_matches_the_rust_struct() {
        let fields = crate::block_fields![ShiftParams;
            n: Uint, row_width: Uint, nx: Uint, ny: Uint, nz: Uint, radius: Sint,
            radius_y: Sint, periodic_y: Uint, mirror: Uint, correction: Uint, cell: Float,
            cell_y: Float, inv_h: Float, gc: Float, support2: Float, threshold: Float,
            coefficient_h: Float, limit: Float, pad0: Uint, pad1: Uint,
        ];
        super::super::check_block(SHADER, "ShiftParams", size_of::<ShiftParams>(), &fields);
    }
}
