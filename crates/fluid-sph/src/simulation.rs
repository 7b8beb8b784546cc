//! A WCSPH run: the particle state and the symplectic (kick–drift–kick) step of
//! eqs. (10)–(12) with the variable time step of eqs. (13)–(14).
//!
//! One step, as the code below reads:
//! 1. body kinematics at t; right-hand side at t (predictor); time step from it;
//! 2. half kick and drift: v^{n+½} = v^n + ½dt a^n, r^{n+½} = r^n + ½dt v^n,
//!    ρ^{n+½} = ρ^n + ½dt Dρ^n; body moved to t + ½dt;
//! 3. right-hand side at t + ½dt (corrector);
//! 4. v^{n+1} = v^n + dt a^{n+½}, r^{n+1} = r^{n+½} + ½dt v^{n+1},
//!    ρ^{n+1} = ρ^n + dt Dρ^{n+½}; body moved to t + dt;
//! 5. damping zones, periodic wrap and mirror reflection, stability checks;
//! 6. particles re-sorted by cell for memory locality.

use rayon::prelude::*;

use crate::SphError;
use crate::body::{BodyDriver, Kinematics, LinearBody};
use crate::cpu::pairs::PairConstants;
use crate::cpu::{CpuEvaluator, MdbcSettings, Rhs};
use crate::damping::DampingZone;
use crate::energy::{Dissipation, FluidEnergy};
use crate::ghosts::DomainCondition;
use crate::particles::{Kind, Particles};
use crate::scheme::{BoundaryModel, Constants, DensityDiffusion, SchemeSpec};

/// An axis-aligned box.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Bounds {
    /// Lower corner.
    pub lo: [f64; 3],
    /// Upper corner.
    pub hi: [f64; 3],
}

impl Bounds {
    /// The smallest box holding the points.
    pub fn of(points: &[[f64; 3]]) -> Self {
        let mut b = Bounds {
            lo: [f64::MAX; 3],
            hi: [f64::MIN; 3],
        };
        for p in points {
            for a in 0..3 {
                b.lo[a] = b.lo[a].min(p[a]);
                b.hi[a] = b.hi[a].max(p[a]);
            }
        }
        b
    }

    /// Grown by `m` on every side.
    pub fn grown(&self, m: f64) -> Self {
        Bounds {
            lo: self.lo.map(|x| x - m),
            hi: self.hi.map(|x| x + m),
        }
    }

    /// Whether p lies inside.
    pub fn contains(&self, p: &[f64; 3]) -> bool {
        (0..3).all(|a| p[a] >= self.lo[a] && p[a] <= self.hi[a])
    }
}

/// Everything a run is built from.
#[derive(Debug, Clone)]
pub struct Setup {
    /// Scheme settings.
    pub scheme: SchemeSpec,
    /// Initial particles (hydrostatic densities already set by the geometry helpers).
    pub particles: Particles,
    /// Deepest water of the case, for c₀ = coef_sound √(g d).
    pub water_depth: f64,
    /// Periodic boundaries and symmetry planes.
    pub conditions: Vec<DomainCondition>,
    /// Damping zones.
    pub damping: Vec<DampingZone>,
    /// The moving body (empty when there is none).
    pub body: LinearBody,
    /// Fluid particles outside this box stop the run as escaped; `None` takes the
    /// initial bounding box grown by 4h sideways and by the box height upwards.
    pub domain: Option<Bounds>,
}

/// What one step did.
#[derive(Debug, Clone, PartialEq)]
pub struct StepInfo {
    /// Index of the step (0 for the first).
    pub step: u64,
    /// Time at its start.
    pub time: f64,
    /// Its length.
    pub dt: f64,
    /// Generalised forces on the body at `time` (predictor stage), one per projection field.
    pub body_forces: Vec<f64>,
    /// Total fluid force on the body particles at `time`.
    pub body_force_total: [f64; 3],
    /// Body kinematics at `time`.
    pub body_kinematics: Kinematics,
}

/// A run in progress.
pub struct Simulation {
    /// Scheme settings.
    pub scheme: SchemeSpec,
    /// Derived constants.
    pub constants: Constants,
    parts: Particles,
    time: f64,
    step: u64,
    conditions: Vec<DomainCondition>,
    damping: Vec<DampingZone>,
    body: LinearBody,
    domain: Bounds,
    cpu: CpuEvaluator,
    rhs: Rhs,
    saved_pos: Vec<[f64; 3]>,
    saved_vel: Vec<[f64; 3]>,
    saved_rho: Vec<f64>,
    shift: Vec<[f64; 3]>,
    /// The Taylor corrections (Δρ, Δv) of the shifted particles, when asked for.
    shift_correction: Vec<(f64, [f64; 3])>,
    /// Shifting's settings for this kernel and spacing, worked out once (a lattice sum);
    /// the coefficient is the scheme's, read at each step.
    lattice_shifting: crate::cpu::shifting::Shifting,
    body_force: Vec<[f64; 3]>,
    dt_floor: f64,
    /// The whole step on the GPU, when the GPU backend was chosen and the case allows
    /// it ([`crate::gpu::resident::unsupported`]); `parts` is then the state as of the
    /// last download.
    resident: Option<crate::gpu::resident::GpuResident>,
    /// On the resident path: the GPU has stepped since `parts` was last brought up to
    /// date; [`Simulation::particles`] reads the state back once into `gpu_copy`.
    host_stale: bool,
    gpu_copy: std::cell::OnceCell<Particles>,
    /// Why a GPU run evaluates only the pair terms there (the case needs what the
    /// resident step lacks).
    pair_stage_only: Option<&'static str>,
}

impl Simulation {
    /// Builds a run from its set-up, checking it.
    pub fn new(setup: Setup) -> Result<Self, SphError> {
        setup.scheme.validate()?;
        if !(setup.water_depth.is_finite() && setup.water_depth > 0.0) {
            return Err(SphError::invalid(
                "water depth",
                format!("must be positive (got {})", setup.water_depth),
            ));
        }
        for (i, c) in setup.conditions.iter().enumerate() {
            c.validate(&format!("conditions[{i}]"))?;
        }
        for (i, d) in setup.damping.iter().enumerate() {
            d.validate(&format!("damping[{i}]"))?;
        }
        setup.body.validate()?;
        let plane = setup
            .scheme
            .dimensions()
            .is_planar()
            .then(|| crate::dimensions::plane_of(&setup))
            .transpose()?;
        let resident_gap = crate::gpu::resident::unsupported(&setup);
        let parts = setup.particles;
        // a body alone (a structure in vacuum) is allowed; walls alone are not
        if parts.count(Kind::Fluid) == 0 && parts.count(Kind::Body) == 0 {
            return Err(SphError::invalid(
                "particles",
                "the case has no fluid particles",
            ));
        }
        let nbody = parts.count(Kind::Body);
        if nbody != setup.body.reference.len() {
            return Err(SphError::invalid(
                "body",
                format!(
                    "{nbody} body particles but the body description has {}",
                    setup.body.reference.len()
                ),
            ));
        }
        let constants = Constants::new(&setup.scheme, setup.water_depth);
        let mut domain = setup.domain.unwrap_or_else(|| {
            let b = Bounds::of(&parts.pos).grown(4.0 * constants.h);
            let height = b.hi[2] - b.lo[2];
            Bounds {
                lo: b.lo,
                hi: [b.hi[0], b.hi[1], b.hi[2] + height],
            }
        });
        if let Some(y) = plane {
            // the plane has no thickness: neither has the domain (nor the GPU's grid)
            domain.lo[1] = y;
            domain.hi[1] = y;
        }
        let dt_floor = 1e-4 * setup.scheme.cfl * constants.h / constants.eos.c0;
        let gpu = crate::gpu::GpuContext::for_backend(setup.scheme.backend)?
            .map(crate::gpu::pairs::GpuPairs::new)
            .transpose()?;
        if let Some(g) = &gpu {
            // up front, for the real particles and the grid around them (ghosts and
            // motion add to these; each evaluation checks again)
            let b = Bounds::of(&parts.pos);
            let grid = crate::grid::Grid::covering(
                b.lo,
                b.hi,
                constants.kernel.support(),
                setup.scheme.cells_per_support,
            )?;
            g.check_limits(parts.len(), grid.keys())?;
        }
        let lattice_shifting = crate::cpu::shifting::Shifting::for_lattice(
            setup.scheme.shifting.unwrap_or(0.0),
            &constants.kernel,
            constants.dx,
        );
        let mut sim = Self {
            scheme: setup.scheme,
            constants,
            body_force: vec![[0.0; 3]; nbody],
            parts,
            time: 0.0,
            step: 0,
            conditions: setup.conditions,
            damping: setup.damping,
            body: setup.body,
            domain,
            cpu: CpuEvaluator::with_gpu(gpu),
            rhs: Rhs::default(),
            saved_pos: Vec::new(),
            saved_vel: Vec::new(),
            saved_rho: Vec::new(),
            shift: Vec::new(),
            shift_correction: Vec::new(),
            lattice_shifting,
            dt_floor,
            resident: None,
            host_stale: false,
            gpu_copy: std::cell::OnceCell::new(),
            pair_stage_only: None,
        };
        if sim.cpu.gpu.is_some() {
            match resident_gap {
                None => {
                    let g = sim.cpu.gpu.take().expect("checked");
                    let k = sim.pair_constants(sim.constants.gravity);
                    sim.resident = Some(crate::gpu::resident::GpuResident::new(
                        g,
                        &sim.parts,
                        &sim.scheme,
                        &sim.constants,
                        &k,
                        sim.domain,
                        &sim.conditions,
                        &sim.damping,
                        &sim.body,
                        sim.dt_floor,
                    )?);
                }
                Some(why) => sim.pair_stage_only = Some(why),
            }
        }
        Ok(sim)
    }

    /// Which backend evaluates the pair terms: the GPU adapter, or the CPU.
    pub fn backend_name(&self) -> String {
        if let Some(r) = &self.resident {
            return format!("gpu: {} (whole step on the GPU)", r.adapter());
        }
        match &self.cpu.gpu {
            Some(g) => format!(
                "gpu: {} (pair terms only, because of {})",
                g.adapter(),
                self.pair_stage_only
                    .unwrap_or("what the resident step lacks")
            ),
            None => format!("cpu: rayon, {} threads", rayon::current_num_threads()),
        }
    }

    /// GPU time by stage of the resident step, when it runs on an adapter that records
    /// timestamps.
    pub fn resident_timings(&self) -> Option<crate::gpu::resident::ResidentTimings> {
        self.resident.as_ref().and_then(|r| r.timings())
    }

    /// GPU bytes per particle of the resident step, when it runs.
    pub fn resident_gpu_bytes_per_particle(&self) -> Option<f64> {
        self.resident.as_ref().map(|r| r.bytes_per_particle())
    }

    /// Takes `steps` steps: on the resident GPU path in batches without reading the
    /// particles back until the end (only the time steps and flags come back), else one
    /// [`Simulation::step`] after another.
    pub fn advance(&mut self, steps: u64, driver: &mut dyn BodyDriver) -> Result<(), SphError> {
        if self.resident.as_ref().is_none_or(|r| r.has_body()) {
            for _ in 0..steps {
                self.step(driver)?;
            }
            return Ok(());
        }
        let mut left = steps;
        while left > 0 {
            let g = self.gravity_at(self.time);
            let r = self.resident.as_mut().expect("checked");
            let batch = r.run_batch(self.step, self.time, g, left as usize)?;
            for dt in &batch.dts {
                self.time += dt;
                self.step += 1;
            }
            left -= batch.dts.len() as u64;
            self.gpu_stepped();
            if let Some(s) = batch.flagged_step {
                return Err(self.gpu_failure(s, batch.time_step_collapsed));
            }
            if batch.dts.is_empty() {
                break;
            }
        }
        Ok(())
    }

    /// The error for a resident GPU run that flagged step `flagged` and froze there
    /// (`time` and `step` already counting the steps it took): the time step collapsed,
    /// or the host's check, on the state read back, names the particle.
    fn gpu_failure(&mut self, flagged: u64, time_step_collapsed: bool) -> SphError {
        if let Err(e) = self.sync_host() {
            return e;
        }
        if time_step_collapsed {
            return SphError::Unstable(format!(
                "time step collapsed below {:e} s at step {flagged}, t = {:.6} s (on the GPU)",
                self.dt_floor, self.time
            ));
        }
        match self.check_stability() {
            Err(e) => e,
            Ok(()) => SphError::Unstable(format!(
                "at step {flagged}, t = {:.6} s: a particle failed the GPU's checks (non-finite value, density band, domain or speed)",
                self.time
            )),
        }
    }

    /// One step on the resident GPU path with a body: the driver gets the generalised
    /// forces from the GPU and gives the kinematics placed there.
    fn step_resident_body(&mut self, driver: &mut dyn BodyDriver) -> Result<StepInfo, SphError> {
        let t = self.time;
        let g = self.gravity_at(t);
        let r = self.resident.as_mut().expect("resident");
        let s = r.run_body_step(self.step, t, g, driver)?;
        self.gpu_stepped();
        if let Some(flagged) = s.flagged_step {
            if !s.time_step_collapsed {
                // the flagged step was taken
                self.time = t + s.dt;
                self.step += 1;
            }
            return Err(self.gpu_failure(flagged, s.time_step_collapsed));
        }
        self.time = t + s.dt;
        self.step += 1;
        Ok(StepInfo {
            step: self.step - 1,
            time: t,
            dt: s.dt,
            body_forces: s.forces,
            body_force_total: s.total,
            body_kinematics: s.kinematics,
        })
    }

    /// Time spent in the GPU pair stage so far, when it is in use.
    pub fn gpu_timings(&self) -> Option<crate::gpu::pairs::StageTimings> {
        self.cpu.gpu.as_ref().map(|g| g.timings())
    }

    /// The fluid now, with its periodic and mirror images, for probes (pressure at a
    /// point, free-surface elevation).
    pub fn snapshot(&self) -> crate::probes::FluidSnapshot {
        crate::probes::FluidSnapshot::new(
            self.particles(),
            &self.conditions,
            &self.constants.eos,
            self.constants.kernel.support(),
        )
    }

    /// The particles now (on the resident GPU path read back on the first call after
    /// the GPU has stepped; a failed read-back leaves the last copy, with a warning).
    pub fn particles(&self) -> &Particles {
        if !self.host_stale {
            return &self.parts;
        }
        self.gpu_copy
            .get_or_init(|| match self.resident.as_ref().map(|r| r.download()) {
                Some(Ok(p)) => p,
                Some(Err(e)) => {
                    eprintln!("warning: reading the particles back from the GPU: {e}");
                    self.parts.clone()
                }
                None => self.parts.clone(),
            })
    }

    /// Brings the host copy of the particles up to date (resident GPU path).
    fn sync_host(&mut self) -> Result<(), SphError> {
        if self.host_stale {
            self.parts = match self.gpu_copy.take() {
                Some(p) => p,
                None => self
                    .resident
                    .as_ref()
                    .expect("stale only when resident")
                    .download()?,
            };
            self.host_stale = false;
        }
        Ok(())
    }

    /// Marks the host copy out of date after GPU steps.
    fn gpu_stepped(&mut self) {
        self.host_stale = true;
        self.gpu_copy = std::cell::OnceCell::new();
    }

    /// Simulated time.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.step
    }

    /// The box outside which fluid particles count as escaped.
    pub fn domain(&self) -> Bounds {
        self.domain
    }

    /// The body.
    pub fn body(&self) -> &LinearBody {
        &self.body
    }

    /// The domain conditions.
    pub fn conditions(&self) -> &[DomainCondition] {
        &self.conditions
    }

    /// Restores a state saved by a checkpoint.
    pub fn restore(&mut self, parts: Particles, time: f64, step: u64) -> Result<(), SphError> {
        if parts.len() != self.parts.len() || parts.count(Kind::Body) != self.body.reference.len() {
            return Err(SphError::invalid(
                "checkpoint",
                format!(
                    "holds {} particles but the case makes {}",
                    parts.len(),
                    self.parts.len()
                ),
            ));
        }
        if let Some(r) = self.resident.as_mut() {
            r.upload(&parts)?;
        }
        self.host_stale = false;
        self.gpu_copy = std::cell::OnceCell::new();
        self.parts = parts;
        self.time = time;
        self.step = step;
        Ok(())
    }

    /// Gravity at time t (ramped in if asked).
    pub fn gravity_at(&self, t: f64) -> f64 {
        let g = self.constants.gravity;
        match self.scheme.gravity_ramp {
            Some(tr) if t < tr => {
                let s = t / tr;
                g * 0.5 * ((std::f64::consts::PI * (s - 0.5)).sin() + 1.0)
            }
            _ => g,
        }
    }

    fn pair_constants(&self, g: f64) -> PairConstants {
        let c = &self.constants;
        let radius = self.scheme.cells_per_support;
        let strength = 2.0 * self.scheme.delta * c.h * c.eos.c0;
        let (diffusion, hydrostatic) = match self.scheme.density_diffusion {
            DensityDiffusion::None => (0.0, 0.0),
            DensityDiffusion::Molteni | DensityDiffusion::Antuono => (strength, 0.0),
            DensityDiffusion::Fourtakas => (strength, c.eos.rho0 * g / (c.eos.c0 * c.eos.c0)),
        };
        let gradient_diffusion =
            self.scheme.density_diffusion == DensityDiffusion::Antuono && self.scheme.delta > 0.0;
        PairConstants {
            h: c.h as f32,
            inv_h: (1.0 / c.h) as f32,
            gc: c.kernel.gradient_constant(),
            eta2: c.eta2 as f32,
            alpha: self.scheme.alpha as f32,
            laminar4: (4.0 * self.scheme.laminar_viscosity) as f32,
            boundary_viscosity: self.scheme.boundary_viscosity as f32,
            diffusion: diffusion as f32,
            hydrostatic: hydrostatic as f32,
            gradient_diffusion,
            diffuse_with_boundary: self.scheme.diffuse_with_boundary,
            cell: (c.kernel.support() / radius as f64) as f32,
            radius: radius as i32,
            support2: (4.0 * c.h * c.h) as f32,
            planar: c.kernel.dimensions.is_planar(),
        }
    }

    /// Evaluates the right-hand side for the current state at gravity g; returns the
    /// generalised body forces and the total body force.
    fn evaluate(&mut self, g: f64) -> Result<(Vec<f64>, [f64; 3]), SphError> {
        let k = self.pair_constants(g);
        let mut rhs = std::mem::take(&mut self.rhs);
        let evaluated = self.evaluate_with(&k, &mut rhs);
        self.rhs = rhs;
        evaluated?;
        if self.scheme.boundary == BoundaryModel::Mdbc {
            for (rho, &b) in self.parts.rho.iter_mut().zip(&self.cpu.boundary_rho) {
                if b.is_finite() {
                    *rho = b;
                }
            }
        }
        let mut total = [0.0; 3];
        for i in 0..self.parts.len() {
            if self.parts.kind[i] == Kind::Body {
                let b = self.parts.body[i] as usize;
                let a = self.rhs.acc[i];
                let m = self.parts.mass[i];
                self.body_force[b] = [m * a[0] as f64, m * a[1] as f64, m * a[2] as f64];
            }
        }
        for f in &self.body_force {
            for a in 0..3 {
                total[a] += f[a];
            }
        }
        Ok((self.body.project(&self.body_force), total))
    }

    /// The variable time step of eqs. (13)–(14) times the CFL number, or the fixed one.
    fn time_step(&self, g: f64) -> f64 {
        if let Some(dt) = self.scheme.fixed_dt {
            return dt;
        }
        let h = self.constants.h;
        let (parts, rhs) = (&self.parts, &self.rhs);
        let (fmax, cv) = (0..parts.len())
            .into_par_iter()
            .filter(|&i| parts.kind[i] == Kind::Fluid)
            .map(|i| {
                let a = rhs.acc[i];
                let f = ((a[0] as f64).powi(2) + (a[1] as f64).powi(2) + (a[2] as f64 - g).powi(2))
                    .sqrt();
                (f, h / (rhs.cs[i] as f64 + rhs.nu[i] as f64))
            })
            .reduce(|| (0.0, f64::MAX), |a, b| (a.0.max(b.0), a.1.min(b.1)));
        let dt_f = if fmax > 0.0 {
            (h / fmax).sqrt()
        } else {
            f64::MAX
        };
        // without fluid (vacuum) the acoustic limit of eq. 14 at rest, h/c₀
        let cv = if cv == f64::MAX {
            h / self.constants.eos.c0
        } else {
            cv
        };
        let dt_visc = self.scheme.viscous_time_step_limit(h).unwrap_or(f64::MAX);
        (self.scheme.cfl * dt_f.min(cv)).min(dt_visc)
    }

    fn place_body(&mut self, kin: &Kinematics) {
        if self.body.reference.is_empty() {
            return;
        }
        let body = &self.body;
        let kind = &self.parts.kind;
        let bidx = &self.parts.body;
        self.parts
            .pos
            .par_iter_mut()
            .zip(self.parts.vel.par_iter_mut())
            .enumerate()
            .filter(|(i, _)| kind[*i] == Kind::Body)
            .for_each(|(i, (p, v))| {
                let (np, nv) = body.kinematics_of(bidx[i] as usize, kin);
                *p = np;
                *v = nv;
            });
    }

    /// One symplectic step (see the module documentation).
    pub fn step(&mut self, driver: &mut dyn BodyDriver) -> Result<StepInfo, SphError> {
        if self.resident.as_ref().is_some_and(|r| r.has_body()) {
            return self.step_resident_body(driver);
        }
        let t = self.time;
        let kin0 = driver.start(t);
        if self.resident.is_some() {
            // no body on this path: the driver has nothing to move
            self.advance(1, driver)?;
            return Ok(StepInfo {
                step: self.step - 1,
                time: t,
                dt: self.time - t,
                body_forces: self.body.project(&self.body_force),
                body_force_total: [0.0; 3],
                body_kinematics: kin0,
            });
        }
        self.place_body(&kin0);
        let g0 = self.gravity_at(t);
        let (forces0, total0) = self.evaluate(g0)?;
        let dt = self.time_step(g0);
        if !dt.is_finite() || dt < self.dt_floor {
            return Err(SphError::Unstable(format!(
                "time step collapsed to {dt:e} s at step {}, t = {t:.6} s (floor {:e} s)",
                self.step, self.dt_floor
            )));
        }
        self.saved_pos.clone_from(&self.parts.pos);
        self.saved_vel.clone_from(&self.parts.vel);
        self.saved_rho.clone_from(&self.parts.rho);
        let floor = self
            .scheme
            .boundary_density_floor
            .then_some(self.constants.eos.rho0);
        self.kick_drift(0.5 * dt, g0, false, floor);
        let kin_half = driver.half_step(t, dt, &forces0);
        self.place_body(&kin_half);
        let g1 = self.gravity_at(t + 0.5 * dt);
        let (forces_half, _) = self.evaluate(g1)?;
        self.kick_drift(dt, g1, true, floor);
        self.shift_particles(dt);
        let kin1 = driver.full_step(t, dt, &forces_half);
        self.place_body(&kin1);
        self.apply_damping(t, dt);
        self.apply_conditions();
        self.time = t + dt;
        self.step += 1;
        self.check_stability()?;
        let order = self.cpu.sorted_order(self.parts.len());
        self.parts.permute(&order);
        Ok(StepInfo {
            step: self.step - 1,
            time: t,
            dt,
            body_forces: forces0,
            body_force_total: total0,
            body_kinematics: kin0,
        })
    }

    /// Predictor (`corrector == false`): state at n + ½ from n with step `h` = dt/2.
    /// Corrector: state at n + 1 from the saved state at n with step `h` = dt, the
    /// positions finishing from the half-step ones.
    fn kick_drift(&mut self, h: f64, g: f64, corrector: bool, floor: Option<f64>) {
        let (saved_pos, saved_vel, saved_rho) = (&self.saved_pos, &self.saved_vel, &self.saved_rho);
        let rhs = &self.rhs;
        let kind = &self.parts.kind;
        (
            &mut self.parts.pos,
            &mut self.parts.vel,
            &mut self.parts.rho,
        )
            .into_par_iter()
            .enumerate()
            .for_each(|(i, (p, v, rho))| {
                let drho = rhs.drho[i] as f64;
                *rho = saved_rho[i] + h * drho;
                if kind[i] != Kind::Fluid {
                    if let Some(f) = floor
                        && *rho < f
                    {
                        *rho = f;
                    }
                    return;
                }
                let a = rhs.acc[i];
                let acc = [a[0] as f64, a[1] as f64, a[2] as f64 - g];
                let v0 = saved_vel[i];
                for c in 0..3 {
                    v[c] = v0[c] + h * acc[c];
                }
                if corrector {
                    // r^{n+1} = r^{n+½} + ½dt v^{n+1}
                    for c in 0..3 {
                        p[c] += 0.5 * h * v[c];
                    }
                } else {
                    // r^{n+½} = r^n + ½dt v^n
                    let p0 = saved_pos[i];
                    for c in 0..3 {
                        p[c] = p0[c] + h * v0[c];
                    }
                }
            });
    }

    /// Particle shifting ([`crate::cpu::shifting`]) from the configuration of the
    /// corrector's evaluation, when the scheme asks for it.
    fn shift_particles(&mut self, dt: f64) {
        let Some(coefficient) = self.scheme.shifting else {
            return;
        };
        let s = crate::cpu::shifting::Shifting {
            coefficient,
            ..self.lattice_shifting
        };
        crate::cpu::shifting::shifts(
            &self.cpu.view,
            self.cpu.ghosts(),
            &self.parts,
            &self.constants.kernel,
            &s,
            dt,
            &mut self.shift,
        );
        if self.scheme.shifting_correction {
            crate::cpu::shifting::taylor_corrections(
                &self.cpu.view,
                &self.parts,
                &self.constants.kernel,
                &self.shift,
                &mut self.shift_correction,
            );
            (&mut self.parts.rho, &mut self.parts.vel)
                .into_par_iter()
                .zip(self.shift_correction.par_iter())
                .for_each(|((rho, v), (drho, dv))| {
                    *rho += drho;
                    for c in 0..3 {
                        v[c] += dv[c];
                    }
                });
        }
        self.parts
            .pos
            .par_iter_mut()
            .zip(self.shift.par_iter())
            .for_each(|(p, d)| {
                for c in 0..3 {
                    p[c] += d[c];
                }
            });
    }

    /// Damping zones and the start's settling (see [`crate::Settling`]) over the step
    /// that began at `t`.
    fn apply_damping(&mut self, t: f64, dt: f64) {
        let settling = match self.scheme.settling {
            Some(s) if t < s.time => (-s.rate * dt).exp(),
            _ => 1.0,
        };
        if self.damping.is_empty() && settling == 1.0 {
            return;
        }
        let zones = &self.damping;
        let kind = &self.parts.kind;
        self.parts
            .vel
            .par_iter_mut()
            .zip(self.parts.pos.par_iter())
            .enumerate()
            .filter(|(i, _)| kind[*i] == Kind::Fluid)
            .for_each(|(_, (v, p))| {
                let f: f64 = settling * zones.iter().map(|z| z.factor(p, dt)).product::<f64>();
                if f < 1.0 {
                    for c in v.iter_mut() {
                        *c *= f;
                    }
                }
            });
    }

    fn apply_conditions(&mut self) {
        if self.conditions.is_empty() {
            return;
        }
        let conds = &self.conditions;
        let kind = &self.parts.kind;
        self.parts
            .pos
            .par_iter_mut()
            .zip(self.parts.vel.par_iter_mut())
            .enumerate()
            .filter(|(i, _)| kind[*i] == Kind::Fluid)
            .for_each(|(_, (p, v))| {
                for c in conds {
                    c.enforce(p, v);
                }
            });
    }

    /// Stops the run on NaN or infinite values, fluid density outside the band, or
    /// fluid particles outside the domain box, naming the step, time, particle and
    /// position.
    fn check_stability(&self) -> Result<(), SphError> {
        let [lo, hi] = self.scheme.density_band;
        let rho0 = self.constants.eos.rho0;
        let limit = self.scheme.speed_limit;
        let max_speed = limit * self.constants.eos.c0;
        let parts = &self.parts;
        let domain = self.domain;
        let why = |i: usize| -> Option<String> {
            let (p, v, rho) = (&parts.pos[i], &parts.vel[i], parts.rho[i]);
            if !(p.iter().chain(v).all(|x| x.is_finite()) && rho.is_finite()) {
                return Some("has non-finite values".to_string());
            }
            if rho < lo * rho0 || rho > hi * rho0 {
                return Some(format!(
                    "has density {rho:.2} kg/m³, outside the band [{:.1}, {:.1}] (fluid.density_band)",
                    lo * rho0,
                    hi * rho0
                ));
            }
            if parts.kind[i] != Kind::Fluid {
                return None;
            }
            if !domain.contains(p) {
                return Some(format!(
                    "left the domain [{:?} – {:?}]",
                    domain.lo.map(|x| (x * 1e3).round() / 1e3),
                    domain.hi.map(|x| (x * 1e3).round() / 1e3)
                ));
            }
            let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            (speed > max_speed).then(|| {
                format!(
                    "moves at {speed:.2} m/s, faster than {max_speed:.2} m/s ({limit} c0, fluid.speed_limit)"
                )
            })
        };
        let bad = (0..parts.len())
            .into_par_iter()
            .find_first(|&i| why(i).is_some());
        if let Some(i) = bad {
            let p = parts.pos[i];
            let v = parts.vel[i];
            let why = why(i).unwrap_or_default();
            return Err(SphError::Unstable(format!(
                "at step {}, t = {:.6} s: {:?} particle {} at ({:.4}, {:.4}, {:.4}) m, velocity ({:.3}, {:.3}, {:.3}) m/s, {why}",
                self.step,
                self.time,
                parts.kind[i],
                parts.id[i],
                p[0],
                p[1],
                p[2],
                v[0],
                v[1],
                v[2]
            )));
        }
        Ok(())
    }

    /// Pressure of every particle from its density.
    pub fn pressures(&self) -> Vec<f64> {
        self.particles()
            .rho
            .iter()
            .map(|&r| self.constants.eos.pressure(r))
            .collect()
    }

    /// Bytes of particle state and work buffers held by the run (host memory).
    pub fn memory_bytes(&self) -> usize {
        fn b<T>(v: &Vec<T>) -> usize {
            v.capacity() * std::mem::size_of::<T>()
        }
        let p = &self.parts;
        b(&p.pos)
            + b(&p.vel)
            + b(&p.rho)
            + b(&p.mass)
            + b(&p.kind)
            + b(&p.id)
            + b(&p.body)
            + b(&p.ghost)
            + b(&self.saved_pos)
            + b(&self.saved_vel)
            + b(&self.saved_rho)
            + b(&self.rhs.acc)
            + b(&self.rhs.drho)
            + b(&self.rhs.nu)
            + b(&self.rhs.cs)
            + b(&self.body_force)
            + self.cpu.memory_bytes()
    }

    /// Mean neighbours and candidates per fluid particle at the last evaluation.
    pub fn neighbour_statistics(&self) -> (f64, f64) {
        self.cpu
            .neighbour_statistics(self.particles(), self.constants.kernel.support())
    }

    /// Kinetic, potential and elastic energy of the fluid particles now.
    pub fn fluid_energy(&self) -> FluidEnergy {
        let (p, eos, g) = (
            self.particles(),
            &self.constants.eos,
            self.gravity_at(self.time),
        );
        (0..p.len())
            .into_par_iter()
            .filter(|&i| p.kind[i] == Kind::Fluid)
            .map(|i| {
                let (v, m) = (p.vel[i], p.mass[i]);
                FluidEnergy {
                    kinetic: 0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]),
                    potential: m * g * p.pos[i][2],
                    elastic: m * eos.elastic_energy(p.rho[i]),
                }
            })
            .reduce(FluidEnergy::default, |a, b| FluidEnergy {
                kinetic: a.kinetic + b.kinetic,
                potential: a.potential + b.potential,
                elastic: a.elastic + b.elastic,
            })
    }

    /// The power each dissipative term takes from the fluid in the current state
    /// (see [`crate::energy`]): three extra right-hand-side evaluations, the state is
    /// not changed.
    pub fn dissipation(&mut self) -> Result<Dissipation, SphError> {
        self.dissipation_below(None)
    }

    /// [`Self::dissipation`], with the density diffusion's hydrostatic part
    /// ([`Dissipation::density_diffusion_hydrostatic`]) for still water whose surface
    /// is at height `surface`.
    pub fn dissipation_below(&mut self, surface: Option<f64>) -> Result<Dissipation, SphError> {
        Ok(self.dissipation_by_region(surface, 1, &|_| 0)?[0])
    }

    /// [`Self::dissipation_below`] by region: each particle's share of every power goes
    /// to region `region_of(position)` of `regions` (an index past them drops it).
    pub fn dissipation_by_region(
        &mut self,
        surface: Option<f64>,
        regions: usize,
        region_of: &(dyn Fn(&[f64; 3]) -> usize + Sync),
    ) -> Result<Vec<Dissipation>, SphError> {
        self.sync_host()?;
        let k = self.pair_constants(self.gravity_at(self.time));
        let no_diffusion = PairConstants {
            diffusion: 0.0,
            hydrostatic: 0.0,
            gradient_diffusion: false,
            ..k
        };
        let mut rates = |k: &PairConstants, on: bool| -> Result<Option<Rhs>, SphError> {
            if !on {
                return Ok(None);
            }
            let mut out = Rhs::default();
            self.evaluate_with(k, &mut out)?;
            Ok(Some(out))
        };
        let full = rates(&k, true)?.expect("evaluated");
        let no_av = rates(&PairConstants { alpha: 0.0, ..k }, k.alpha != 0.0)?;
        let no_lam = rates(&PairConstants { laminar4: 0.0, ..k }, k.laminar4 != 0.0)?;
        let no_diff = rates(&no_diffusion, k.diffusion != 0.0)?;
        let evaluations = crate::energy::Evaluations {
            full: &full,
            no_artificial_viscosity: no_av.as_ref(),
            no_laminar_viscosity: no_lam.as_ref(),
            no_diffusion: no_diff.as_ref(),
        };
        Ok(crate::energy::powers(
            &self.parts,
            &evaluations,
            &self.constants.eos,
            self.gravity_at(self.time),
            surface,
            &self.cpu.boundary_rho,
            regions,
            region_of,
        ))
    }

    /// The pair terms of the current state with constants `k`, into `out`; particle
    /// densities are left as they are (mDBC boundary densities are not stored).
    fn evaluate_with(&mut self, k: &PairConstants, out: &mut Rhs) -> Result<(), SphError> {
        let mdbc = self.mdbc_settings();
        self.cpu.evaluate(
            &self.parts,
            &self.conditions,
            &self.constants.eos,
            &self.constants.kernel,
            k,
            mdbc,
            out,
        )
    }

    fn mdbc_settings(&self) -> Option<MdbcSettings> {
        (self.scheme.boundary == BoundaryModel::Mdbc).then(|| MdbcSettings {
            kernel: self.constants.kernel,
            rho0: self.constants.eos.rho0,
            floor: self
                .scheme
                .boundary_density_floor
                .then_some(self.constants.eos.rho0),
        })
    }

    /// Evaluates the right-hand side of the current state without stepping and returns
    /// the pair-term accelerations (without gravity) and density rates in master order
    /// (of [`Simulation::particles`]; on the host, also on the resident GPU path).
    pub fn evaluate_rates(&mut self) -> Result<(Vec<[f32; 3]>, Vec<f32>), SphError> {
        self.sync_host()?;
        let g = self.gravity_at(self.time);
        self.evaluate(g)?;
        Ok((self.rhs.acc.clone(), self.rhs.drho.clone()))
    }
}
