//! The body on the resident GPU state (`body.wgsl`): body particles placed from the
//! generalised coordinates the host's driver gives, and the fluid force on them
//! projected on the body's fields on the GPU, so that per evaluation only the
//! generalised forces and the total force come back.

use super::resident::ResidentGrid;
use super::sort::StateBuffers;
use super::{GpuContext, bind, compile, storage_buffer, uniform_buffer, workgroups};
use crate::SphError;
use crate::body::{Kinematics, LinearBody};
use crate::particles::Particles;

/// The WGSL source of the stage, after the clock it shares with the other resident
/// stages.
pub const SHADER: &str = concat!(include_str!("clock.wgsl"), include_str!("body.wgsl"));

/// Invocations per workgroup of the per-particle kernels.
const WORKGROUP: u32 = 64;

/// Most generalised coordinates the GPU body takes.
pub const MAX_COORDINATES: usize = 16;

/// The uniform block `BodyParams` of the shader.
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct BodyParams {
    n: u32,
    nb: u32,
    coordinates: u32,
    projections: u32,
    row_width: u32,
    cell: f32,
    cell_y: f32,
    pad: u32,
}

/// The uniform block `Kin`: q and q̇, up to [`MAX_COORDINATES`] each.
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Kin {
    q: [f32; MAX_COORDINATES],
    qdot: [f32; MAX_COORDINATES],
}

/// Pipelines, fields and bind groups of the body.
pub(crate) struct BodyStage {
    place: wgpu::ComputePipeline,
    gather: wgpu::ComputePipeline,
    project: wgpu::ComputePipeline,
    place_bind: wgpu::BindGroup,
    gather_bind: wgpu::BindGroup,
    project_bind: wgpu::BindGroup,
    kin: wgpu::Buffer,
    /// Body-local index of each GPU identity.
    body_of: wgpu::Buffer,
    /// F_0 … F_{S−1}, then the total force (x, y, z).
    pub generalised: wgpu::Buffer,
    /// Number of values in `generalised`.
    pub outputs: usize,
    coordinates: usize,
    groups: (u32, u32),
    _keep: Vec<wgpu::Buffer>,
}

/// Buffers of the step the body stage reads.
pub(crate) struct StepArrays<'a> {
    /// Pair-kernel output (acceleration, dρ/dt).
    pub acc: &'a wgpu::Buffer,
    /// The clock (a frozen run places nothing).
    pub clock: &'a wgpu::Buffer,
}

impl BodyStage {
    /// Why `body` cannot move on the GPU, or `None`.
    pub fn unsupported(body: &LinearBody) -> Option<&'static str> {
        (body.coordinates() > MAX_COORDINATES).then_some("a body of more than 16 coordinates")
    }

    /// The stage for `body`, whose particles are those of `template` with a body
    /// index, over `state`; [`BodyStage::set_body_of`] must follow.
    pub fn new(
        ctx: &GpuContext,
        body: &LinearBody,
        template: &Particles,
        grid: &ResidentGrid,
        state: &StateBuffers,
        step: &StepArrays,
    ) -> Result<Self, SphError> {
        if let Some(why) = Self::unsupported(body) {
            return Err(SphError::invalid("body", why));
        }
        let d = &ctx.device;
        let p = compile(
            d,
            "body.wgsl",
            SHADER,
            &["place", "gather_forces", "project"],
        )?;
        let [place, gather, project] =
            <[wgpu::ComputePipeline; 3]>::try_from(p).expect("three entry points");
        let n = template.len();
        let nb = body.reference.len();
        let groups = workgroups(
            n,
            WORKGROUP,
            ctx.limits.max_compute_workgroups_per_dimension,
        );
        let params = BodyParams {
            n: n as u32,
            nb: nb as u32,
            coordinates: body.coordinates() as u32,
            projections: body.projection.len() as u32,
            row_width: groups.2,
            cell: grid.cell[0] as f32,
            cell_y: grid.cell[1] as f32,
            pad: 0,
        };
        let uniform = uniform_buffer(d, &ctx.queue, "body params", &params);
        let kin = uniform_buffer(d, &ctx.queue, "body kinematics", &Kin::zeroed());
        // written by set_body_of with each upload
        let body_of = storage_buffer(d, "body of", n as u64 * 4);
        let mut reference = Vec::with_capacity(2 * nb);
        for x in &body.reference {
            let c = grid.cell_of(*x);
            let corner = grid.corner(c);
            reference.push([
                (x[0] - corner[0]) as f32,
                (x[1] - corner[1]) as f32,
                (x[2] - corner[2]) as f32,
                0.0,
            ]);
            reference.push([c[0] as f32, c[1] as f32, c[2] as f32, 0.0]);
        }
        let fields = |f: &[Vec<[f64; 3]>]| -> Vec<[f32; 4]> {
            f.iter()
                .flatten()
                .map(|v| [v[0] as f32, v[1] as f32, v[2] as f32, 0.0])
                .collect()
        };
        let upload = |label: &str, data: &[[f32; 4]]| {
            let b = storage_buffer(d, label, data.len() as u64 * 16);
            ctx.queue.write_buffer(&b, 0, bytemuck::cast_slice(data));
            b
        };
        let reference = upload("body reference", &reference);
        let motion = upload("motion fields", &fields(&body.motion));
        let projection = upload("projection fields", &fields(&body.projection));
        let force = storage_buffer(d, "body forces", nb as u64 * 16);
        let outputs = body.projection.len() + 3;
        let generalised = storage_buffer(d, "generalised forces", outputs as u64 * 4);
        let place_bind = {
            let st = state;
            bind(
                d,
                &place,
                "place body",
                &[
                    (0, &uniform),
                    (1, &kin),
                    (2, &st.cell),
                    (3, &st.pos),
                    (4, &st.vel),
                    (5, &st.id),
                    (6, &body_of),
                    (7, &reference),
                    (8, &motion),
                    (9, step.clock),
                ],
            )
        };
        let gather_bind = {
            let st = state;
            bind(
                d,
                &gather,
                "body forces",
                &[
                    (0, &uniform),
                    (5, &st.id),
                    (6, &body_of),
                    (10, step.acc),
                    (11, &st.mass),
                    (12, &force),
                ],
            )
        };
        let project_bind = bind(
            d,
            &project,
            "project",
            &[
                (0, &uniform),
                (12, &force),
                (13, &projection),
                (14, &generalised),
            ],
        );
        Ok(Self {
            place,
            gather,
            project,
            place_bind,
            gather_bind,
            project_bind,
            kin,
            generalised,
            outputs,
            coordinates: body.coordinates(),
            groups: (groups.0, groups.1),
            body_of,
            _keep: vec![uniform, reference, motion, projection, force],
        })
    }

    /// Writes which body particle each GPU identity is: `template` is indexed by it.
    pub fn set_body_of(&self, queue: &wgpu::Queue, template: &Particles) {
        queue.write_buffer(&self.body_of, 0, bytemuck::cast_slice(&template.body));
    }

    /// Writes the kinematics the next placement uses.
    pub fn set_kinematics(&self, queue: &wgpu::Queue, k: &Kinematics) -> Result<(), SphError> {
        if k.q.len() != self.coordinates || k.qdot.len() != self.coordinates {
            return Err(SphError::invalid(
                "body",
                format!(
                    "the driver gave {} coordinates and {} velocities for a body of {}",
                    k.q.len(),
                    k.qdot.len(),
                    self.coordinates
                ),
            ));
        }
        let mut kin = Kin::zeroed();
        for r in 0..self.coordinates {
            kin.q[r] = k.q[r] as f32;
            kin.qdot[r] = k.qdot[r] as f32;
        }
        queue.write_buffer(&self.kin, 0, bytemuck::bytes_of(&kin));
        Ok(())
    }

    /// Records the placement of the body particles.
    pub fn encode_place(&self, pass: &mut wgpu::ComputePass) {
        pass.set_pipeline(&self.place);
        pass.set_bind_group(0, &self.place_bind, &[]);
        pass.dispatch_workgroups(self.groups.0, self.groups.1, 1);
    }

    /// Records the force on the body particles (the last evaluation's output) and its
    /// projection.
    pub fn encode_forces(&self, pass: &mut wgpu::ComputePass) {
        pass.set_pipeline(&self.gather);
        pass.set_bind_group(0, &self.gather_bind, &[]);
        pass.dispatch_workgroups(self.groups.0, self.groups.1, 1);
        pass.set_pipeline(&self.project);
        pass.set_bind_group(0, &self.project_bind, &[]);
        pass.dispatch_workgroups(self.outputs as u32, 1, 1);
    }
}

use bytemuck::Zeroable;

#[cfg(test)]
mod tests {
    use super::*;
    use naga::ScalarKind::{Float, Uint};

    #[test]
    fn wgsl_params_block_matches_the_rust_struct() {
        let body = crate::block_fields![BodyParams;
            n: Uint, nb: Uint, coordinates: Uint, projections: Uint, row_width: Uint,
            cell: Float, cell_y: Float, pad: Uint,
        ];
        super::super::check_block(SHADER, "BodyParams", size_of::<BodyParams>(), &body);
        // Kin is two arrays of four vec4<f32>: q then q̇, 64 bytes each
        assert_eq!(size_of::<Kin>(), 128);
        assert_eq!(std::mem::offset_of!(Kin, qdot), 64);
    }
}
