//! The symplectic step of the resident state on the GPU (`integrate.wgsl`): particle
//! properties for the pair kernel, the time-step reduction, predictor, corrector with
//! the stability checks, and the step counter. The scheme is the host's
//! (`Simulation::step`), term for term.

use super::sort::StateBuffers;
use super::{GpuContext, bind, compile, storage_buffer, uniform_buffer, workgroups};
use crate::SphError;

/// The WGSL source of the stage, after the clock it shares with the other resident
/// stages.
pub const SHADER: &str = concat!(include_str!("clock.wgsl"), include_str!("integrate.wgsl"));

/// Invocations per workgroup of the per-particle kernels.
const WORKGROUP: u32 = 64;
/// Particles per workgroup of the time-step reduction.
const REDUCE: usize = 256;

/// No step or identity flagged.
pub(crate) const NONE: u32 = u32::MAX;

/// The uniform block `StepParams` of the shader.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct StepParams {
    pub n: u32,
    pub row_width: u32,
    pub groups: u32,
    pub floor_boundary: u32,
    pub h: f32,
    pub cfl: f32,
    pub fixed_dt: f32,
    pub dt_visc: f32,
    pub gravity: f32,
    pub rho0: f32,
    pub b: f32,
    pub c0: f32,
    pub gamma: f32,
    pub dt_floor: f32,
    pub band_lo: f32,
    pub band_hi: f32,
    pub cell: f32,
    pub ext_x: f32,
    pub ext_y: f32,
    pub ext_z: f32,
    pub cell_y: f32,
    pub periodic_y: u32,
    pub mirror: u32,
    pub zones: u32,
    pub ramp: f32,
    pub max_speed2: f32,
    pub settle_time: f32,
    pub settle_rate: f32,
}

/// The storage block `Clock` of the shader.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct Clock {
    pub dt: f32,
    pub step: u32,
    pub in_batch: u32,
    pub frozen: u32,
    pub t_hi: f32,
    pub t_lo: f32,
    pub g0: f32,
    pub g1: f32,
}

/// Pipelines, bind groups and the small buffers of the step.
pub(crate) struct Integrator {
    props: wgpu::ComputePipeline,
    dt_partial: wgpu::ComputePipeline,
    dt_final: wgpu::ComputePipeline,
    predict: wgpu::ComputePipeline,
    correct: wgpu::ComputePipeline,
    boundaries: wgpu::ComputePipeline,
    check: wgpu::ComputePipeline,
    advance: wgpu::ComputePipeline,
    gravity_now: wgpu::ComputePipeline,
    gravity_half: wgpu::ComputePipeline,
    gravity_bind: [wgpu::BindGroup; 2],
    props_bind: wgpu::BindGroup,
    dt_partial_bind: wgpu::BindGroup,
    dt_final_bind: wgpu::BindGroup,
    predict_bind: wgpu::BindGroup,
    correct_bind: wgpu::BindGroup,
    boundaries_bind: wgpu::BindGroup,
    check_bind: wgpu::BindGroup,
    advance_bind: wgpu::BindGroup,
    particle_groups: (u32, u32),
    reduce_groups: (u32, u32),
    /// The clock.
    pub clock: wgpu::Buffer,
    /// Flags: first flagged step, smallest flagged identity, reasons.
    pub flags: wgpu::Buffer,
    /// The time step of each step of a batch.
    pub dts: wgpu::Buffer,
    _keep: Vec<wgpu::Buffer>,
}

/// Outputs of the pair kernel and the properties it reads, per particle.
pub(crate) struct PairArrays<'a> {
    /// (acceleration, dρ/dt).
    pub acc: &'a wgpu::Buffer,
    /// ν.
    pub nu: &'a wgpu::Buffer,
    /// (P/ρ², c, m, V).
    pub props: &'a wgpu::Buffer,
    /// [0].x: gravity over its full value, for the pair kernel's Fourtakas term.
    pub gravity_ratio: &'a wgpu::Buffer,
}

impl Integrator {
    /// The step for `params` (its `row_width`, `groups` and `zones` are filled in
    /// here), over `state`, for batches of up to `batch` steps, with damping
    /// `zones` (axis, start, end, σ_max; positions from the grid's origin).
    pub fn new(
        ctx: &GpuContext,
        mut params: StepParams,
        state: &StateBuffers,
        pairs: &PairArrays,
        batch: usize,
        zones: &[[f32; 4]],
    ) -> Result<Self, SphError> {
        let d = &ctx.device;
        let max = ctx.limits.max_compute_workgroups_per_dimension;
        let p = compile(
            d,
            "integrate.wgsl",
            SHADER,
            &[
                "props_of",
                "dt_partial",
                "dt_final",
                "predict",
                "correct",
                "boundaries",
                "check",
                "advance",
                "gravity_now",
                "gravity_half",
            ],
        )?;
        let [
            props,
            dt_partial,
            dt_final,
            predict,
            correct,
            boundaries,
            check,
            advance,
            gravity_now,
            gravity_half,
        ] = <[wgpu::ComputePipeline; 10]>::try_from(p).expect("ten entry points");
        let n = params.n as usize;
        let particle_groups = workgroups(n, WORKGROUP, max);
        let reduce_groups = workgroups(n, REDUCE as u32, max);
        params.row_width = particle_groups.2;
        params.groups = n.div_ceil(REDUCE).max(1) as u32;
        params.zones = zones.len() as u32;
        let zone_buffer = storage_buffer(d, "damping zones", zones.len() as u64 * 16);
        ctx.queue
            .write_buffer(&zone_buffer, 0, bytemuck::cast_slice(zones));
        let uniform = uniform_buffer(d, &ctx.queue, "step params", &params);
        let clock = storage_buffer(d, "clock", std::mem::size_of::<Clock>() as u64);
        let flags = storage_buffer(d, "flags", 16);
        let dts = storage_buffer(d, "time steps", batch as u64 * 4);
        let partials = storage_buffer(d, "dt partials", params.groups as u64 * 8);
        let props_bind = {
            let st = state;
            bind(
                d,
                &props,
                "props",
                &[(0, &uniform), (4, &st.vel), (5, &st.mass), (9, pairs.props)],
            )
        };
        let dt_partial_bind = {
            bind(
                d,
                &dt_partial,
                "dt partial",
                &[
                    (0, &uniform),
                    (1, &clock),
                    (2, &state.cell),
                    (7, pairs.acc),
                    (8, pairs.nu),
                    (9, pairs.props),
                    (10, &partials),
                ],
            )
        };
        let dt_final_bind = bind(
            d,
            &dt_final,
            "dt final",
            &[
                (0, &uniform),
                (1, &clock),
                (10, &partials),
                (11, &dts),
                (12, &flags),
            ],
        );
        let predict_bind = {
            let st = state;
            bind(
                d,
                &predict,
                "predict",
                &[
                    (0, &uniform),
                    (1, &clock),
                    (2, &st.cell),
                    (3, &st.pos),
                    (4, &st.vel),
                    (6, &st.vel0),
                    (7, pairs.acc),
                ],
            )
        };
        // the corrector finishes from the half-step positions: no saved offsets
        let correct_bind = {
            let st = state;
            bind(
                d,
                &correct,
                "correct",
                &[
                    (0, &uniform),
                    (1, &clock),
                    (2, &st.cell),
                    (3, &st.pos),
                    (4, &st.vel),
                    (6, &st.vel0),
                    (7, pairs.acc),
                ],
            )
        };
        let boundaries_bind = {
            let st = state;
            bind(
                d,
                &boundaries,
                "boundaries",
                &[
                    (0, &uniform),
                    (1, &clock),
                    (2, &st.cell),
                    (3, &st.pos),
                    (4, &st.vel),
                    (14, &zone_buffer),
                ],
            )
        };
        let check_bind = {
            let st = state;
            bind(
                d,
                &check,
                "check",
                &[
                    (0, &uniform),
                    (1, &clock),
                    (2, &st.cell),
                    (3, &st.pos),
                    (4, &st.vel),
                    (12, &flags),
                    (13, &st.id),
                ],
            )
        };
        let advance_bind = bind(
            d,
            &advance,
            "advance",
            &[(0, &uniform), (1, &clock), (12, &flags)],
        );
        let gravity_bind = [&gravity_now, &gravity_half].map(|p| {
            bind(
                d,
                p,
                "gravity ratio",
                &[(0, &uniform), (1, &clock), (15, pairs.gravity_ratio)],
            )
        });
        Ok(Self {
            props,
            dt_partial,
            dt_final,
            predict,
            correct,
            boundaries,
            check,
            advance,
            gravity_now,
            gravity_half,
            gravity_bind,
            props_bind,
            dt_partial_bind,
            dt_final_bind,
            predict_bind,
            correct_bind,
            boundaries_bind,
            check_bind,
            advance_bind,
            particle_groups: (particle_groups.0, particle_groups.1),
            reduce_groups: (reduce_groups.0, reduce_groups.1),
            clock,
            flags,
            dts,
            _keep: vec![uniform, partials, zone_buffer],
        })
    }

    /// Bytes per particle of the step's own arrays (the reduction partials).
    pub const BYTES_PER_PARTICLE: f64 = 8.0 / REDUCE as f64;

    /// Resets the clock for a batch starting at `step`, time `t` and gravity `g`, and
    /// clears the flags.
    pub fn start_batch(&self, queue: &wgpu::Queue, step: u32, t: f64, g: f64) {
        let t_hi = t as f32;
        let c = Clock {
            dt: 0.0,
            step,
            in_batch: 0,
            frozen: 0,
            t_hi,
            t_lo: (t - t_hi as f64) as f32,
            g0: g as f32,
            g1: g as f32,
        };
        queue.write_buffer(&self.clock, 0, bytemuck::bytes_of(&c));
        queue.write_buffer(&self.flags, 0, bytemuck::cast_slice(&[NONE, NONE, 0, 0]));
    }

    /// Records the gravity ratio for the next evaluation: at the step's start
    /// (`predictor`) or at its middle.
    pub fn encode_gravity(&self, pass: &mut wgpu::ComputePass, predictor: bool) {
        let (p, b) = if predictor {
            (&self.gravity_now, &self.gravity_bind[0])
        } else {
            (&self.gravity_half, &self.gravity_bind[1])
        };
        pass.set_pipeline(p);
        pass.set_bind_group(0, b, &[]);
        pass.dispatch_workgroups(1, 1, 1);
    }

    /// Records the properties for the pair kernel.
    pub fn encode_props(&self, pass: &mut wgpu::ComputePass) {
        pass.set_pipeline(&self.props);
        pass.set_bind_group(0, &self.props_bind, &[]);
        pass.dispatch_workgroups(self.particle_groups.0, self.particle_groups.1, 1);
    }

    /// Records the time-step reduction and the predictor.
    pub fn encode_predict(&self, pass: &mut wgpu::ComputePass) {
        pass.set_pipeline(&self.dt_partial);
        pass.set_bind_group(0, &self.dt_partial_bind, &[]);
        pass.dispatch_workgroups(self.reduce_groups.0, self.reduce_groups.1, 1);
        pass.set_pipeline(&self.dt_final);
        pass.set_bind_group(0, &self.dt_final_bind, &[]);
        pass.dispatch_workgroups(1, 1, 1);
        pass.set_pipeline(&self.predict);
        pass.set_bind_group(0, &self.predict_bind, &[]);
        pass.dispatch_workgroups(self.particle_groups.0, self.particle_groups.1, 1);
    }

    /// Records the corrector.
    pub fn encode_correct(&self, pass: &mut wgpu::ComputePass) {
        pass.set_pipeline(&self.correct);
        pass.set_bind_group(0, &self.correct_bind, &[]);
        pass.dispatch_workgroups(self.particle_groups.0, self.particle_groups.1, 1);
    }

    /// Records the damping zones, mirror reflections, checks and step count (after the
    /// body has been placed at the step's end).
    pub fn encode_finish(&self, pass: &mut wgpu::ComputePass) {
        let (gx, gy) = self.particle_groups;
        pass.set_pipeline(&self.boundaries);
        pass.set_bind_group(0, &self.boundaries_bind, &[]);
        pass.dispatch_workgroups(gx, gy, 1);
        pass.set_pipeline(&self.check);
        pass.set_bind_group(0, &self.check_bind, &[]);
        pass.dispatch_workgroups(gx, gy, 1);
        pass.set_pipeline(&self.advance);
        pass.set_bind_group(0, &self.advance_bind, &[]);
        pass.dispatch_workgroups(1, 1, 1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use naga::ScalarKind::{Float, Uint};

    #[test]
    fn wgsl_blocks_match_the_rust_structs() {
        let step = crate::block_fields![StepParams;
            n: Uint, row_width: Uint, groups: Uint, floor_boundary: Uint, h: Float,
            cfl: Float, fixed_dt: Float, dt_visc: Float, gravity: Float, rho0: Float,
            b: Float, c0: Float, gamma: Float, dt_floor: Float, band_lo: Float,
            band_hi: Float, cell: Float, ext_x: Float, ext_y: Float, ext_z: Float,
            cell_y: Float, periodic_y: Uint, mirror: Uint, zones: Uint, ramp: Float,
            max_speed2: Float, settle_time: Float, settle_rate: Float,
        ];
        super::super::check_block(SHADER, "StepParams", size_of::<StepParams>(), &step);
        let clock = crate::block_fields![Clock;
            dt: Float, step: Uint, in_batch: Uint, frozen: Uint, t_hi: Float, t_lo: Float,
            g0: Float, g1: Float,
        ];
        super::super::check_block(SHADER, "Clock", size_of::<Clock>(), &clock);
    }
}
