//! The energy budget of a job: the mean powers of `energy.csv` over the steady window, by term and by region.

use super::*;

pub(crate) fn job_dir(out: &Path, job: &Job) -> PathBuf {
    out.join(job.folder())
}

/// The force history in a `forces.csv` (time, q, q̇, one force per mode), the forces
/// in the order of the case's modes; a mode without its column is an error naming it.
pub(super) fn history_from_table(table: &NumericCsv, rc: &RadiationCase) -> Result<ForceHistory> {
    Ok(ForceHistory {
        t: table.column("time")?.to_vec(),
        q: table.column("q")?.to_vec(),
        forces: rc
            .modes
            .iter()
            .map(|m| Ok(table.column(&force_column(&m.name))?.to_vec()))
            .collect::<Result<_>>()?,
    })
}

/// The `forces.csv` column of the force projected on mode `name`.
pub(super) fn force_column(name: &str) -> String {
    format!("F_{name}")
}

/// The `waves.csv` column of the probe `distance` wavelengths from the body.
pub(super) fn wave_column(distance: f64) -> String {
    format!("eta_{distance}lambda")
}

/// The columns of `forces.csv`: time, q, q̇ and the force projected on each of the
/// case's modes, in the case's order.
pub(super) fn force_header(rc: &RadiationCase) -> Vec<String> {
    let mut header = vec!["time".to_string(), "q".into(), "qdot".into()];
    header.extend(rc.modes.iter().map(|m| force_column(&m.name)));
    header
}

/// The probes' elevations in `waves.csv`, in the order of `probes` (distances in
/// wavelengths); a probe without its column is an error naming it.
pub(super) fn read_waves(path: &Path, probes: &[f64]) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
    let table = NumericCsv::read(path)?;
    let e = probes
        .iter()
        .map(|&d| Ok(table.column(&wave_column(d))?.to_vec()))
        .collect::<Result<_>>()?;
    Ok((table.column("time")?.to_vec(), e))
}
