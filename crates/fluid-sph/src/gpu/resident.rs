//! The whole step on the GPU: the particle state lives in GPU buffers (positions as f32
//! offsets from their cell's corner plus the integer cell, so a 500 m tank keeps its
//! accuracy; densities as ρ − ρ₀), each evaluation re-bins and sorts it
//! ([`super::sort`]), the pair kernel of the pair stage ([`super::pairs`]) sums over it,
//! and the time step, predictor, corrector, damping zones, symmetry planes and stability
//! checks run there too ([`super::integrate`]), as do mDBC's boundary densities
//! ([`super::mdbc`]), particle shifting ([`super::shifting`]) and the body's placement
//! and force projection ([`super::body`]).
//! Without a body a batch of steps is one submission and only the time steps and the
//! flags come back; with one, each evaluation also returns the generalised forces. The
//! host copy is brought up to date by [`GpuResident::download`]. Which cases it takes:
//! [`unsupported`].

use super::body::{BodyStage, StepArrays};
use super::integrate::{Clock, Integrator, NONE, PairArrays, StepParams};
use super::mdbc::MdbcStage;
use super::pairs::{GpuPairs, Params, WORKGROUP};
use super::shifting::{ShiftInputs, ShiftingStage};
use super::sort::{Sorter, StateBuffers};
use super::{bind, host_buffer, map_read, read_back, storage_buffer, uniform_buffer, workgroups};
use crate::SphError;
use crate::body::{BodyDriver, Kinematics, LinearBody};
use crate::cpu::pairs::PairConstants;
use crate::damping::DampingZone;
use crate::ghosts::{Axis, DomainCondition};
use crate::particles::{Kind, Particles};
use crate::scheme::{BoundaryModel, Constants, DensityDiffusion, SchemeSpec};
use crate::simulation::{Bounds, Setup};

/// Steps recorded per submission.
const BATCH: usize = 32;

/// Bytes of the clock.
const CLOCK: u64 = std::mem::size_of::<Clock>() as u64;

/// Timestamp queries per submission (two per pass: a batch of 32 steps uses 1216, 1344
/// with shifting).
const MAX_QUERIES: u32 = 2048;

/// GPU time by stage of the resident step, from timestamps around its passes.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ResidentTimings {
    /// Steps timed.
    pub steps: u64,
    /// Binning and sorting (s).
    pub sort: f64,
    /// Particle properties and the pair terms (s).
    pub pairs: f64,
    /// Time step, predictor, corrector, damping, mirrors, checks (and, with a body, the
    /// force projection) (s).
    pub integrate: f64,
    /// Placing the body (s).
    pub body: f64,
    /// Particle shifting: its direction passes and the shift itself (s).
    pub shifting: f64,
}

/// The stage a pass belongs to.
#[derive(Debug, Clone, Copy)]
enum Stage {
    Sort,
    Pairs,
    Integrate,
    Body,
    Shifting,
}

/// The query set behind [`ResidentTimings`].
struct StageClock {
    queries: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    /// Nanoseconds per tick.
    period: f64,
    /// Queries used in the submission being recorded, and their passes' stages.
    used: std::cell::Cell<u32>,
    stages: std::cell::RefCell<Vec<Stage>>,
}

/// Storage buffers the largest kernels bind (eight, WebGPU's default limit); the test
/// `storage_buffer_check_covers_every_resident_kernel` counts them in the shaders.
const STORAGE_BUFFERS_NEEDED: u32 = 8;

/// Why `setup` cannot run resident on the GPU, or `None` if it can.
pub fn unsupported(setup: &Setup) -> Option<&'static str> {
    let s = &setup.scheme;
    let mut periodic_y = false;
    let mut mirror_y = false;
    for c in &setup.conditions {
        match *c {
            DomainCondition::Periodic { axis: Axis::Y, .. } if !periodic_y => periodic_y = true,
            DomainCondition::Periodic { .. } => return Some("periodicity other than along y"),
            DomainCondition::Mirror {
                axis: Axis::X,
                side,
                ..
            } if side > 0.0 => {}
            DomainCondition::Mirror {
                axis: Axis::Y,
                side,
                ..
            } if side > 0.0 => mirror_y = true,
            DomainCondition::Mirror { .. } => {
                return Some("a symmetry plane other than x or y = const with the fluid above it");
            }
        }
    }
    if periodic_y && mirror_y {
        Some("a symmetry plane across the periodic axis")
    } else if let Some(why) = BodyStage::unsupported(&setup.body) {
        Some(why)
    } else if setup.particles.count(Kind::Fluid) == 0 {
        Some("no fluid")
    } else {
        scheme_gap(s)
    }
}

/// What of the scheme keeps a case off the resident GPU step, or `None`: the terms that
/// step does not have, or `fluid.gpu_whole_step = false`.
pub fn scheme_gap(s: &SchemeSpec) -> Option<&'static str> {
    if !s.gpu_whole_step {
        Some("fluid.gpu_whole_step = false")
    } else if s.density_diffusion == DensityDiffusion::Antuono && s.delta > 0.0 {
        Some("Antuono diffusion")
    } else {
        None
    }
}

/// A line for `check`: what the GPU backend would run of a case whose conditions and
/// body the resident step takes (radiation and coupled runs).
pub fn describe_gpu_form(s: &SchemeSpec) -> String {
    match scheme_gap(s) {
        None => "on the GPU backend the whole step runs on the GPU".into(),
        Some(why) => format!("on the GPU backend only the pair terms run there, because of {why}"),
    }
}

/// The resident neighbour grid: cubic cells of side 2h/R from the domain's lower
/// corner, except that a symmetry plane is the grid's lower face along its axis and a
/// periodic y is cut into a whole number of cells (at least one; the y stencil reaches
/// as many cells as the support needs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResidentGrid {
    /// Lower corner of cell (0, 0, 0).
    pub origin: [f64; 3],
    /// Cell side along x, y, z.
    pub cell: [f64; 3],
    /// Cells along x, y, z.
    pub dims: [usize; 3],
    /// Stencil half-width along y in cells.
    pub radius_y: usize,
    /// Periodic along y over the grid's n_y cells.
    pub periodic_y: bool,
    /// Bit 0: a symmetry plane at x = origin, bit 1 at y = origin.
    pub mirror: u32,
    /// The domain's upper corner from the origin (fluid beyond it has escaped).
    pub extent: [f64; 3],
}

impl ResidentGrid {
    /// The grid over `domain` for the conditions, with cells of `support / radius`.
    pub fn new(
        domain: Bounds,
        conditions: &[DomainCondition],
        support: f64,
        radius: usize,
    ) -> Result<Self, SphError> {
        let side = support / radius as f64;
        let mut g = Self {
            origin: domain.lo,
            cell: [side; 3],
            dims: [1; 3],
            radius_y: radius,
            periodic_y: false,
            mirror: 0,
            extent: [0.0; 3],
        };
        let mut period = None;
        for c in conditions {
            match *c {
                DomainCondition::Periodic { min, max, .. } => {
                    g.origin[1] = min;
                    period = Some(max - min);
                }
                DomainCondition::Mirror { axis, position, .. } => {
                    g.origin[axis.index()] = position;
                    g.mirror |= 1 << axis.index();
                }
            }
        }
        for a in 0..3 {
            g.extent[a] = domain.hi[a] - g.origin[a];
            g.dims[a] = (g.extent[a].max(0.0) / side).floor() as usize + 1;
        }
        if let Some(l) = period {
            let ny = ((l / side).floor() as usize).max(1);
            g.dims[1] = ny;
            g.cell[1] = l / ny as f64;
            g.radius_y = (support / g.cell[1] - 1e-9).ceil() as usize;
            g.periodic_y = true;
            g.extent[1] = l;
        }
        if g.dims.iter().product::<usize>() > 400_000_000 {
            return Err(SphError::invalid(
                "domain",
                format!("the GPU grid would have {:?} cells", g.dims),
            ));
        }
        Ok(g)
    }

    /// Keys (two per cell: fluid and boundary).
    pub fn keys(&self) -> usize {
        self.dims.iter().product::<usize>() * 2
    }

    /// The cell of a point (clamped to the grid; wrapped along a periodic y).
    pub fn cell_of(&self, p: [f64; 3]) -> [u32; 3] {
        let mut c = [0u32; 3];
        for a in 0..3 {
            let k = ((p[a] - self.origin[a]) / self.cell[a]).floor();
            c[a] = if a == 1 && self.periodic_y {
                (k as i64).rem_euclid(self.dims[1] as i64) as u32
            } else {
                (k.max(0.0) as usize).min(self.dims[a] - 1) as u32
            };
        }
        c
    }

    /// Lower corner of a cell, along a periodic y of the period's image the point
    /// lies in.
    pub fn corner(&self, c: [u32; 3]) -> [f64; 3] {
        [0, 1, 2].map(|a| self.origin[a] + c[a] as f64 * self.cell[a])
    }
}

/// Starts the gravity ratio at 1 (full gravity).
fn start_at_full_gravity(queue: &wgpu::Queue, ratio: &wgpu::Buffer) {
    queue.write_buffer(ratio, 0, bytemuck::cast_slice(&[1.0f32, 0.0, 0.0, 0.0]));
}

/// A run's state on the GPU and the stages that step it.
pub struct GpuResident {
    pairs: GpuPairs,
    grid: ResidentGrid,
    n: usize,
    rho0: f64,
    template: Particles,
    state: StateBuffers,
    sorter: Sorter,
    integrator: Integrator,
    pair_bind: wgpu::BindGroup,
    pair_groups: (u32, u32),
    body: Option<BodyStage>,
    mdbc: Option<MdbcStage>,
    shifting: Option<ShiftingStage>,
    report: wgpu::Buffer,
    stage_clock: Option<StageClock>,
    timings: std::cell::Cell<ResidentTimings>,
    _keep: Vec<wgpu::Buffer>,
}

/// What a submission reads back: the clock, the flags, the time steps of the batch
/// and the generalised forces of the last evaluation (with a body).
struct Report {
    clock: Clock,
    flags: [u32; 4],
    dts: Vec<f32>,
    generalised: Vec<f32>,
}

/// What a step with a body did.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyStep {
    /// Its length (0 where the time step collapsed).
    pub dt: f64,
    /// Generalised forces at the step's start (predictor evaluation).
    pub forces: Vec<f64>,
    /// Total fluid force on the body then.
    pub total: [f64; 3],
    /// Body kinematics at the step's start.
    pub kinematics: Kinematics,
    /// As for a batch: the step flagged, and whether the time step collapsed.
    pub flagged_step: Option<u64>,
    /// Whether the time step collapsed.
    pub time_step_collapsed: bool,
}

impl std::fmt::Debug for GpuResident {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "GpuResident({}, {} particles)", self.adapter(), self.n)
    }
}

/// What a batch did.
#[derive(Debug, Clone, PartialEq)]
pub struct Batch {
    /// The time step of each step taken.
    pub dts: Vec<f64>,
    /// The first step whose state failed a check, if any (the run froze after it).
    pub flagged_step: Option<u64>,
    /// Whether that was the time step collapsing (else a particle's state).
    pub time_step_collapsed: bool,
}

impl GpuResident {
    /// Uploads `parts` and builds the stages for a case `unsupported` accepts, with the
    /// grid covering `domain` (particles leaving it stop the run).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        pairs: GpuPairs,
        parts: &Particles,
        scheme: &SchemeSpec,
        constants: &Constants,
        k: &PairConstants,
        domain: Bounds,
        conditions: &[DomainCondition],
        damping: &[DampingZone],
        body: &LinearBody,
        dt_floor: f64,
    ) -> Result<Self, SphError> {
        let ctx = &pairs.ctx;
        let stage_limit = ctx.limits.max_storage_buffers_per_shader_stage;
        if stage_limit < STORAGE_BUFFERS_NEEDED {
            return Err(SphError::invalid(
                "backend",
                format!(
                    "the adapter binds {stage_limit} storage buffers per shader stage, the resident GPU step needs {STORAGE_BUFFERS_NEEDED}"
                ),
            ));
        }
        let n = parts.len();
        let grid = ResidentGrid::new(
            domain,
            conditions,
            constants.kernel.support(),
            scheme.cells_per_support,
        )?;
        pairs.check_limits(n, grid.keys())?;
        let d = &ctx.device;
        let state = StateBuffers::new(d, n);
        let cell = grid.cell[0] as f32;
        let cell_y = grid.cell[1] as f32;
        let sorter = Sorter::new(ctx, n, grid.dims, [cell, cell_y], grid.periodic_y, &state)?;
        let acc = storage_buffer(d, "acc", n as u64 * 16);
        let nu = storage_buffer(d, "nu", n as u64 * 4);
        let props = storage_buffer(d, "props", n as u64 * 16);
        // the pair kernel's gradient binding carries the gravity ratio here
        let gravity_ratio = storage_buffer(d, "gravity ratio", 16);
        start_at_full_gravity(&ctx.queue, &gravity_ratio);
        let max = ctx.limits.max_compute_workgroups_per_dimension;
        let g = workgroups(n, WORKGROUP, max);
        let eos = &constants.eos;
        let rho0 = eos.rho0;
        let pair_params = Params {
            // the Fourtakas term follows a ramped gravity through the ratio
            gradient: if scheme.gravity_ramp.is_some() { 2 } else { 0 },
            radius_y: grid.radius_y as i32,
            cell_y,
            periodic_y: grid.periodic_y as u32,
            mirror: grid.mirror,
            ..Params::new(k, grid.dims, n, n, g.2, rho0 as f32)
        };
        let pair_uniform = uniform_buffer(d, &ctx.queue, "pair params", &pair_params);
        let pair_bind = {
            let st = &state;
            bind(
                d,
                &pairs.pipeline,
                "pair terms (resident)",
                &[
                    (0, &pair_uniform),
                    (1, &st.pos),
                    (2, &st.vel),
                    (3, &props),
                    (4, &st.cell),
                    (5, &sorter.key_start),
                    (6, &acc),
                    (7, &nu),
                    (8, &gravity_ratio),
                ],
            )
        };
        let ext = grid.extent.map(|x| x as f32);
        let [lo, hi] = scheme.density_band;
        let params = StepParams {
            n: n as u32,
            floor_boundary: scheme.boundary_density_floor as u32,
            h: constants.h as f32,
            cfl: scheme.cfl as f32,
            fixed_dt: scheme.fixed_dt.unwrap_or(0.0) as f32,
            dt_visc: scheme
                .viscous_time_step_limit(constants.h)
                .unwrap_or(f64::MAX)
                .min(3.0e38) as f32,
            gravity: constants.gravity as f32,
            rho0: rho0 as f32,
            b: eos.b as f32,
            c0: eos.c0 as f32,
            gamma: eos.gamma as f32,
            dt_floor: dt_floor as f32,
            band_lo: ((lo - 1.0) * rho0) as f32,
            band_hi: ((hi - 1.0) * rho0) as f32,
            cell,
            ext_x: ext[0],
            ext_y: ext[1],
            ext_z: ext[2],
            cell_y,
            periodic_y: grid.periodic_y as u32,
            mirror: grid.mirror,
            ramp: scheme.gravity_ramp.unwrap_or(0.0) as f32,
            max_speed2: (scheme.speed_limit * eos.c0).powi(2).min(3.0e38) as f32,
            settle_time: scheme.settling.map_or(0.0, |s| s.time) as f32,
            settle_rate: scheme.settling.map_or(0.0, |s| s.rate) as f32,
            ..Default::default()
        };
        let zones: Vec<[f32; 4]> = damping
            .iter()
            .map(|z| {
                let a = z.axis.index();
                [
                    a as f32,
                    (z.start - grid.origin[a]) as f32,
                    (z.end - grid.origin[a]) as f32,
                    z.strength as f32,
                ]
            })
            .collect();
        let integrator = Integrator::new(
            ctx,
            params,
            &state,
            &PairArrays {
                acc: &acc,
                nu: &nu,
                props: &props,
                gravity_ratio: &gravity_ratio,
            },
            BATCH,
            &zones,
        )?;
        let body = if body.reference.is_empty() {
            None
        } else {
            Some(BodyStage::new(
                ctx,
                body,
                parts,
                &grid,
                &state,
                &StepArrays {
                    acc: &acc,
                    clock: &integrator.clock,
                },
            )?)
        };
        let mdbc = (scheme.boundary == BoundaryModel::Mdbc)
            .then(|| {
                MdbcStage::new(
                    ctx,
                    n,
                    &grid,
                    scheme.cells_per_support,
                    &constants.kernel,
                    rho0,
                    scheme.boundary_density_floor,
                    &state,
                    &sorter.key_start,
                )
            })
            .transpose()?;
        let shifting = scheme
            .shifting
            .map(|coefficient| {
                let settings = crate::cpu::shifting::Shifting::for_lattice(
                    coefficient,
                    &constants.kernel,
                    constants.dx,
                );
                ShiftingStage::new(
                    ctx,
                    n,
                    &grid,
                    scheme.cells_per_support,
                    &constants.kernel,
                    &settings,
                    scheme.shifting_correction,
                    &state,
                    &ShiftInputs {
                        props: &props,
                        key_start: &sorter.key_start,
                        clock: &integrator.clock,
                    },
                )
            })
            .transpose()?;
        let outputs = body.as_ref().map_or(0, |b| b.outputs);
        let stage_clock = ctx.timestamps.then(|| StageClock {
            queries: d.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("resident pass timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: MAX_QUERIES,
            }),
            resolve: d.create_buffer(&wgpu::BufferDescriptor {
                label: Some("resident timestamps"),
                size: MAX_QUERIES as u64 * 8,
                usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            }),
            period: ctx.queue.get_timestamp_period() as f64,
            used: std::cell::Cell::new(0),
            stages: std::cell::RefCell::new(Vec::new()),
        });
        // copied into directly and mapped: no staging buffer per step
        let report = host_buffer(
            d,
            "report",
            CLOCK + 16 + (BATCH + outputs) as u64 * 4 + MAX_QUERIES as u64 * 8,
        );
        let mut me = Self {
            stage_clock,
            timings: std::cell::Cell::new(ResidentTimings::default()),
            body,
            mdbc,
            shifting,
            grid,
            n,
            rho0,
            template: Particles::default(),
            state,
            sorter,
            integrator,
            pair_bind,
            pair_groups: (g.0, g.1),
            report,
            _keep: vec![acc, nu, props, gravity_ratio, pair_uniform],
            pairs,
        };
        me.upload(parts)?;
        Ok(me)
    }

    /// The adapter, for messages.
    pub fn adapter(&self) -> &str {
        &self.pairs.ctx.adapter
    }

    /// GPU bytes per particle: the state, the pair kernel's properties and outputs, the
    /// sort's scratch arrays, and the key starts spread over the particles.
    pub fn bytes_per_particle(&self) -> f64 {
        (StateBuffers::BYTES + 16 + 16 + 4 + Sorter::BYTES_PER_PARTICLE) as f64
            + Integrator::BYTES_PER_PARTICLE
            + if self.mdbc.is_some() { 16.0 } else { 0.0 }
            + if self.shifting.is_some() {
                ShiftingStage::BYTES_PER_PARTICLE
            } else {
                0.0
            }
            + (self.grid.keys() + 1) as f64 * 4.0 / self.n as f64
    }

    /// Replaces the GPU state by `parts` (same count), e.g. after a checkpoint restore.
    pub fn upload(&mut self, parts: &Particles) -> Result<(), SphError> {
        if parts.len() != self.n {
            return Err(SphError::invalid(
                "particles",
                format!("{} particles for a GPU state of {}", parts.len(), self.n),
            ));
        }
        let grid = &self.grid;
        let mut cell = Vec::with_capacity(self.n);
        let mut pos = Vec::with_capacity(self.n);
        let mut vel = Vec::with_capacity(self.n);
        let mut mass = Vec::with_capacity(self.n);
        for i in 0..self.n {
            let p = parts.pos[i];
            let c = grid.cell_of(p);
            let corner = grid.corner(c);
            let kind = match parts.kind[i] {
                Kind::Fluid => 0,
                Kind::Wall => 1,
                Kind::Body => 2,
            };
            cell.push([c[0] as i32, c[1] as i32, c[2] as i32, kind]);
            pos.push([
                (p[0] - corner[0]) as f32,
                (p[1] - corner[1]) as f32,
                (p[2] - corner[2]) as f32,
                c[0] as f32,
            ]);
            let v = parts.vel[i];
            vel.push([
                v[0] as f32,
                v[1] as f32,
                v[2] as f32,
                (parts.rho[i] - self.rho0) as f32,
            ]);
            mass.push(parts.mass[i] as f32);
        }
        // the GPU's identities: the particles' own where they number them 0 … n − 1
        // (so a restored state sorts within its cells as the uninterrupted run did),
        // else the upload order
        let mut slot = vec![u32::MAX; self.n];
        let numbered = parts.id.iter().enumerate().all(|(i, &id)| {
            let free = (id as usize) < self.n && slot[id as usize] == u32::MAX;
            if free {
                slot[id as usize] = i as u32;
            }
            free
        });
        let (ids, template) = if numbered {
            let mut t = parts.clone();
            t.permute(&slot);
            (parts.id.clone(), t)
        } else {
            ((0..self.n as u32).collect(), parts.clone())
        };
        let q = &self.pairs.ctx.queue;
        let s = &self.state;
        q.write_buffer(&s.cell, 0, bytemuck::cast_slice(&cell));
        q.write_buffer(&s.pos, 0, bytemuck::cast_slice(&pos));
        q.write_buffer(&s.vel, 0, bytemuck::cast_slice(&vel));
        q.write_buffer(&s.mass, 0, bytemuck::cast_slice(&mass));
        q.write_buffer(&s.vel0, 0, bytemuck::cast_slice(&vel));
        q.write_buffer(&s.id, 0, bytemuck::cast_slice(&ids));
        if let Some(b) = &self.body {
            b.set_body_of(q, &template);
        }
        if let Some(m) = &self.mdbc {
            m.set_ghosts(q, &template);
        }
        self.template = template;
        Ok(())
    }

    /// GPU time by stage so far (where the adapter records timestamps).
    pub fn timings(&self) -> Option<ResidentTimings> {
        self.stage_clock.as_ref().map(|_| self.timings.get())
    }

    /// Counts `steps` timed steps.
    fn count_steps(&self, steps: usize) {
        let mut t = self.timings.get();
        t.steps += steps as u64;
        self.timings.set(t);
    }

    /// Timestamp writes around the next pass, counted to `stage`, while queries last.
    fn stamps(&self, stage: Stage) -> Option<wgpu::ComputePassTimestampWrites<'_>> {
        let c = self.stage_clock.as_ref()?;
        let k = c.used.get();
        if k + 2 > MAX_QUERIES {
            return None;
        }
        c.used.set(k + 2);
        c.stages.borrow_mut().push(stage);
        Some(wgpu::ComputePassTimestampWrites {
            query_set: &c.queries,
            beginning_of_pass_write_index: Some(k),
            end_of_pass_write_index: Some(k + 1),
        })
    }

    /// A labelled pass of `stage`.
    fn begin<'e>(
        &self,
        enc: &'e mut wgpu::CommandEncoder,
        label: &str,
        stage: Stage,
    ) -> wgpu::ComputePass<'e> {
        enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some(label),
            timestamp_writes: self.stamps(stage),
        })
    }

    /// Records one evaluation: sort, mDBC's boundary densities, gravity ratio (at the
    /// step's start for the `predictor`, else at its middle), properties, pairs.
    fn encode_evaluation(&self, enc: &mut wgpu::CommandEncoder, predictor: bool) {
        self.sorter.encode(enc, &|| self.stamps(Stage::Sort));
        let mut pass = self.begin(enc, "pair terms", Stage::Pairs);
        if let Some(m) = &self.mdbc {
            m.encode(&mut pass);
        }
        self.integrator.encode_gravity(&mut pass, predictor);
        self.integrator.encode_props(&mut pass);
        pass.set_pipeline(&self.pairs.pipeline);
        pass.set_bind_group(0, &self.pair_bind, &[]);
        pass.dispatch_workgroups(self.pair_groups.0, self.pair_groups.1, 1);
    }

    /// Records `corrector` in a pass labelled `label`, with the shifting from the
    /// corrector's evaluation in passes of its own around it (timed apart).
    fn encode_corrector(
        &self,
        enc: &mut wgpu::CommandEncoder,
        label: &str,
        corrector: impl FnOnce(&mut wgpu::ComputePass),
    ) {
        if let Some(s) = &self.shifting {
            s.encode_directions(&mut self.begin(enc, "shifting directions", Stage::Shifting));
        }
        corrector(&mut self.begin(enc, label, Stage::Integrate));
        if let Some(s) = &self.shifting {
            s.encode_apply(&mut self.begin(enc, "shift", Stage::Shifting));
        }
    }

    /// Takes up to `steps` steps (at most one batch) from step number `first` at time
    /// `t`, where gravity is `g`, for a state without a body.
    pub fn run_batch(
        &mut self,
        first: u64,
        t: f64,
        g: f64,
        steps: usize,
    ) -> Result<Batch, SphError> {
        let steps = steps.min(BATCH);
        let ctx = &self.pairs.ctx;
        self.integrator.start_batch(&ctx.queue, first as u32, t, g);
        let mut enc = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("resident steps"),
            });
        for _ in 0..steps {
            self.encode_evaluation(&mut enc, true);
            {
                let mut pass = self.begin(&mut enc, "time step and predictor", Stage::Integrate);
                self.integrator.encode_predict(&mut pass);
            }
            self.encode_evaluation(&mut enc, false);
            self.encode_corrector(&mut enc, "corrector", |p| self.integrator.encode_correct(p));
            let mut pass = self.begin(&mut enc, "finish", Stage::Integrate);
            self.integrator.encode_finish(&mut pass);
        }
        let Report {
            clock, flags, dts, ..
        } = self.report(enc, steps)?;
        self.count_steps(steps);
        let done = (clock.step as u64).saturating_sub(first) as usize;
        Ok(Batch {
            dts: dts[..done.min(steps)].iter().map(|&x| x as f64).collect(),
            flagged_step: (flags[0] != NONE).then_some(flags[0] as u64),
            time_step_collapsed: flags[2] & 2 != 0,
        })
    }

    /// Submits `enc` after copying the clock, flags, first time step and (with a body)
    /// the generalised forces into the report, and reads the report back.
    fn report(&self, mut enc: wgpu::CommandEncoder, steps: usize) -> Result<Report, SphError> {
        let ctx = &self.pairs.ctx;
        let i = &self.integrator;
        enc.copy_buffer_to_buffer(&i.clock, 0, &self.report, 0, CLOCK);
        enc.copy_buffer_to_buffer(&i.flags, 0, &self.report, CLOCK, 16);
        let dts = steps.max(1) as u64 * 4;
        let head = CLOCK + 16;
        enc.copy_buffer_to_buffer(&i.dts, 0, &self.report, head, dts);
        let mut bytes = head + dts;
        if let Some(b) = &self.body {
            let g = b.outputs as u64 * 4;
            enc.copy_buffer_to_buffer(&b.generalised, 0, &self.report, bytes, g);
            bytes += g;
        }
        let stamps_at = bytes;
        let used = self.stage_clock.as_ref().map_or(0, |c| c.used.get());
        if let Some(c) = &self.stage_clock
            && used > 0
        {
            enc.resolve_query_set(&c.queries, 0..used, &c.resolve, 0);
            enc.copy_buffer_to_buffer(&c.resolve, 0, &self.report, bytes, used as u64 * 8);
            bytes += used as u64 * 8;
        }
        ctx.queue.submit([enc.finish()]);
        let data = map_read(ctx, &self.report, bytes, |d| d.to_vec())?;
        if let Some(c) = &self.stage_clock {
            let stages = std::mem::take(&mut *c.stages.borrow_mut());
            c.used.set(0);
            let mut timings = self.timings.get();
            for (k, stage) in stages.iter().enumerate() {
                let at = stamps_at as usize + 16 * k;
                let t: [u64; 2] = bytemuck::pod_read_unaligned(&data[at..at + 16]);
                let s = t[1].saturating_sub(t[0]) as f64 * c.period * 1e-9;
                let slot = match stage {
                    Stage::Sort => &mut timings.sort,
                    Stage::Pairs => &mut timings.pairs,
                    Stage::Integrate => &mut timings.integrate,
                    Stage::Body => &mut timings.body,
                    Stage::Shifting => &mut timings.shifting,
                };
                *slot += s;
            }
            self.timings.set(timings);
        }
        let c = CLOCK as usize;
        let clock: Clock = bytemuck::pod_read_unaligned(&data[..c]);
        let flags: [u32; 4] = bytemuck::pod_read_unaligned(&data[c..c + 16]);
        let end = head as usize + dts as usize;
        let generalised_end = stamps_at as usize;
        let floats = |b: &[u8]| -> Vec<f32> {
            b.chunks_exact(4)
                .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
                .collect()
        };
        Ok(Report {
            clock,
            flags,
            dts: floats(&data[head as usize..end]),
            generalised: floats(&data[end..generalised_end]),
        })
    }

    /// One step at time `t` (gravity `g`) with the body moved by `driver` (whose forces
    /// come from the GPU):
    /// three submissions, as the driver needs the forces at t to give the kinematics at
    /// t + dt/2, and those at t + dt/2 for t + dt. Only the generalised forces, the
    /// time step and the flags come back.
    pub fn run_body_step(
        &mut self,
        step: u64,
        t: f64,
        g: f64,
        driver: &mut dyn BodyDriver,
    ) -> Result<BodyStep, SphError> {
        let body = self.body.as_ref().expect("a body stage");
        let ctx = &self.pairs.ctx;
        let encoder = |label| {
            ctx.device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some(label) })
        };
        self.integrator.start_batch(&ctx.queue, step as u32, t, g);
        // predictor: body at t, evaluation, forces, time step, half kick and drift
        let kinematics = driver.start(t);
        body.set_kinematics(&ctx.queue, &kinematics)?;
        let mut enc = encoder("body step: predictor");
        body.encode_place(&mut self.begin(&mut enc, "place body", Stage::Body));
        self.encode_evaluation(&mut enc, true);
        {
            let mut p = self.begin(&mut enc, "body forces and predictor", Stage::Integrate);
            body.encode_forces(&mut p);
            self.integrator.encode_predict(&mut p);
        }
        let Report {
            clock,
            flags,
            dts,
            generalised: g0,
        } = self.report(enc, 1)?;
        let split = |g: &[f32]| -> (Vec<f64>, [f64; 3]) {
            let s = g.len() - 3;
            (
                g[..s].iter().map(|&x| x as f64).collect(),
                [g[s] as f64, g[s + 1] as f64, g[s + 2] as f64],
            )
        };
        let (forces, total) = split(&g0);
        let collapsed = clock.frozen != 0;
        let dt = dts[0] as f64;
        let outcome = |flags: [u32; 4], dt| BodyStep {
            dt,
            forces: forces.clone(),
            total,
            kinematics: kinematics.clone(),
            flagged_step: (flags[0] != NONE).then_some(flags[0] as u64),
            time_step_collapsed: flags[2] & 2 != 0,
        };
        if collapsed {
            return Ok(outcome(flags, 0.0));
        }
        // corrector: body at t + dt/2, evaluation, forces, full kick and drift
        let body = self.body.as_ref().expect("a body stage");
        body.set_kinematics(&ctx.queue, &driver.half_step(t, dt, &forces))?;
        let mut enc = encoder("body step: corrector");
        body.encode_place(&mut self.begin(&mut enc, "place body", Stage::Body));
        self.encode_evaluation(&mut enc, false);
        self.encode_corrector(&mut enc, "body forces and corrector", |p| {
            body.encode_forces(p);
            self.integrator.encode_correct(p);
        });
        let (forces_half, _) = split(&self.report(enc, 1)?.generalised);
        // the body at t + dt, then damping, mirrors, checks
        body.set_kinematics(&ctx.queue, &driver.full_step(t, dt, &forces_half))?;
        let mut enc = encoder("body step: end");
        {
            let mut p = self.begin(&mut enc, "place body and finish", Stage::Integrate);
            body.encode_place(&mut p);
            self.integrator.encode_finish(&mut p);
        }
        let flags = self.report(enc, 1)?.flags;
        self.count_steps(1);
        Ok(outcome(flags, dt))
    }

    /// Whether the state has a body.
    pub fn has_body(&self) -> bool {
        self.body.is_some()
    }

    /// The particles as they are on the GPU, in its order (identities, kinds and
    /// masses from the uploaded set).
    pub fn download(&self) -> Result<Particles, SphError> {
        let ctx = &self.pairs.ctx;
        // offsets brought into their cells first, as the next evaluation's binning
        // would do (it then changes nothing), so that uploading what comes back
        // restores the state the GPU had
        let mut enc = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("bin before read-back"),
            });
        self.sorter.encode_bin(&mut enc);
        ctx.queue.submit([enc.finish()]);
        let s = &self.state;
        let n = self.n as u64;
        let cell = read_back(ctx, &s.cell, n * 16)?;
        let pos = read_back(ctx, &s.pos, n * 16)?;
        let vel = read_back(ctx, &s.vel, n * 16)?;
        let ids = read_back(ctx, &s.id, n * 4)?;
        let cell: &[[i32; 4]] = bytemuck::cast_slice(&cell);
        let pos: &[[f32; 4]] = bytemuck::cast_slice(&pos);
        let vel: &[[f32; 4]] = bytemuck::cast_slice(&vel);
        let ids: &[u32] = bytemuck::cast_slice(&ids);
        let t = &self.template;
        let mut out = Particles::default();
        for k in 0..self.n {
            let src = ids[k] as usize;
            let c = cell[k];
            let corner =
                self.grid
                    .corner([c[0].max(0) as u32, c[1].max(0) as u32, c[2].max(0) as u32]);
            let p = pos[k];
            let v = vel[k];
            out.pos.push([
                corner[0] + p[0] as f64,
                corner[1] + p[1] as f64,
                corner[2] + p[2] as f64,
            ]);
            out.vel.push([v[0] as f64, v[1] as f64, v[2] as f64]);
            out.rho.push(self.rho0 + v[3] as f64);
            out.mass.push(t.mass[src]);
            out.kind.push(t.kind[src]);
            out.id.push(t.id[src]);
            out.body.push(t.body[src]);
            out.ghost.push(t.ghost[src]);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::super::{
        body, integrate, mdbc, pairs, shifting, sort, storage_buffers_per_entry_point,
    };
    use super::STORAGE_BUFFERS_NEEDED;

    /// The adapter check in `GpuResident::new` must name the most storage buffers any
    /// kernel of the resident step binds, or a smaller adapter fails at pipeline creation
    /// instead of with the check's message.
    #[test]
    fn storage_buffer_check_covers_every_resident_kernel() {
        let shaders = [
            ("sort", sort::SHADER),
            ("pairs", pairs::SHADER),
            ("integrate", integrate::SHADER),
            ("body", body::SHADER),
            ("mdbc", mdbc::SHADER),
            ("shifting", shifting::SHADER),
        ];
        let mut most = (String::new(), 0);
        for (file, shader) in shaders {
            let counts = storage_buffers_per_entry_point(shader);
            assert!(!counts.is_empty(), "{file}.wgsl has entry points");
            for (entry, n) in counts {
                if n > most.1 {
                    most = (format!("{file}.wgsl {entry}"), n);
                }
            }
        }
        assert_eq!(
            most.1, STORAGE_BUFFERS_NEEDED,
            "the largest binding count is {} ({}); the check asks for {STORAGE_BUFFERS_NEEDED}",
            most.1, most.0
        );
    }
}
