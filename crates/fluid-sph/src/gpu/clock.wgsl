// The resident step's clock (gpu/integrate.rs `Clock`), shared by the shaders that read
// it: time as an unevaluated f32 sum t_hi + t_lo (two-sum), gravity at t and t + dt/2,
// and the step counters; `frozen` once a check has failed. NONE marks an empty flag.
struct Clock {
    dt: f32,
    step: u32,
    in_batch: u32,
    frozen: u32,
    t_hi: f32,
    t_lo: f32,
    g0: f32,
    g1: f32,
}

const NONE: u32 = 0xffffffffu;

