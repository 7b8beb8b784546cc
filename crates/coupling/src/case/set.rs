//! `--set table.key=value`: a case file's value changed from the command line, as if
//! the file said `key = value` in its `[table]`, so one case serves a study of a
//! parameter without a copy per value (`--set fluid.dx=0.125`,
//! `--set radiation.frequencies=[1.2,1.6]`, `--set fluid.boundary=mdbc`).

use super::errors::{Context, Result, bail, case_error};

use super::Case;

/// One `--set`: the dotted key and its value.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    /// The key's path, `["fluid", "dx"]`.
    pub path: Vec<String>,
    /// The value, as TOML reads it (a bare word that is not TOML is a string).
    pub value: toml::Value,
}

impl std::fmt::Display for Setting {
    /// As `--set` takes it: `table.key=value`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}={}", self.path.join("."), self.value)
    }
}

impl std::str::FromStr for Setting {
    type Err = crate::CouplingError;

    fn from_str(s: &str) -> Result<Self> {
        let Some((key, value)) = s.split_once('=') else {
            bail!("--set {s}: write table.key=value, e.g. --set fluid.dx=0.125");
        };
        let path: Vec<String> = key
            .trim()
            .split('.')
            .map(|p| p.trim().to_string())
            .collect();
        if path.iter().any(|p| p.is_empty()) {
            bail!("--set {s}: `{key}` is not a dotted key such as fluid.dx");
        }
        let value = value.trim();
        let value = match toml::from_str::<toml::Table>(&format!("v = {value}")) {
            Ok(mut t) => t.remove("v").context("parsed")?,
            Err(_) if !value.is_empty() && !value.contains(['[', '{', '"', '\'']) => {
                toml::Value::String(value.to_string())
            }
            Err(e) => bail!("--set {s}: `{value}` is not a TOML value: {e}"),
        };
        Ok(Setting { path, value })
    }
}

/// `text` (a case file's) with `settings` applied, in order; a table on the way to a
/// key is made where the file has none.
pub fn apply_to_text(text: &str, settings: &[Setting]) -> Result<String> {
    let mut root: toml::Table = toml::from_str(text).map_err(|e| case_error!("{e}"))?;
    apply_to_table(&mut root, settings)?;
    toml::to_string(&root).context("the case with --set applied")
}

/// `root` with `settings` applied, in order, as [`apply_to_text`] does to a file's.
fn apply_to_table(root: &mut toml::Table, settings: &[Setting]) -> Result<()> {
    for s in settings {
        let dotted = s.path.join(".");
        let (last, tables) = s.path.split_last().context("a key")?;
        let mut table = &mut *root;
        for (i, name) in tables.iter().enumerate() {
            let entry = table
                .entry(name.clone())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            table = match entry {
                toml::Value::Table(t) => t,
                toml::Value::Array(_) => bail!(
                    "--set {dotted}: {} is an array of tables ([[{}]]), which --set cannot address; edit the case file",
                    tables[..=i].join("."),
                    tables[..=i].join(".")
                ),
                other => bail!(
                    "--set {dotted}: {} is a value ({other}), not a table",
                    tables[..=i].join(".")
                ),
            };
        }
        table.insert(last.clone(), s.value.clone());
    }
    Ok(())
}

/// The settings as `--set` takes them, for an error's context.
fn named(settings: &[Setting]) -> String {
    settings
        .iter()
        .map(Setting::to_string)
        .collect::<Vec<_>>()
        .join(" --set ")
}

/// `scheme` with `settings` applied, for a command that builds its own tank and reads
/// no case file (`validate standing-wave`, `still-water`, `dam-break`): `fluid.*` keys
/// only, read and checked as a case file's `[fluid]` table is, after the command's own
/// options.
pub fn apply_to_scheme(
    scheme: &fluid_sph::SchemeSpec,
    settings: &[Setting],
    command: &str,
) -> Result<fluid_sph::SchemeSpec> {
    if settings.is_empty() {
        return Ok(scheme.clone());
    }
    if let Some(s) = settings
        .iter()
        .find(|s| s.path.len() < 2 || s.path[0] != "fluid")
    {
        bail!(
            "--set {s}: `{command}` builds its own tank and reads no case file, so --set takes [fluid] keys only (e.g. --set fluid.delta=0.05)"
        );
    }
    if let Some(s) = settings
        .iter()
        .find(|s| matches!(s.path[1].as_str(), "dx" | "dimensions"))
    {
        bail!(
            "--set {s}: `{command}` lays out its own tank, whose spacing and space are its options (--dx or --resolution, --slab)"
        );
    }
    let mut root = toml::Table::new();
    root.insert(
        "fluid".into(),
        toml::Value::try_from(scheme).context("the command's scheme as a [fluid] table")?,
    );
    apply_to_table(&mut root, settings)?;
    let fluid = root.remove("fluid").context("the [fluid] table")?;
    let changed: fluid_sph::SchemeSpec = fluid
        .try_into()
        .map_err(|e: toml::de::Error| case_error!("{}", e.message()))
        .with_context(|| format!("[fluid] with --set {}", named(settings)))?;
    changed
        .validate()
        .with_context(|| format!("with --set {}", named(settings)))?;
    Ok(changed)
}

impl Case {
    /// The case with `settings` applied to the text it was read from, checked as a file
    /// is (an unknown key or a wrong type names the key); its path and `--force` kept.
    pub fn with_settings(&self, settings: &[Setting]) -> Result<Case> {
        if settings.is_empty() {
            return Ok(self.clone());
        }
        let text = apply_to_text(&self.source, settings)?;
        let mut case =
            Case::parse(&text).with_context(|| format!("with --set {}", named(settings)))?;
        case.path.clone_from(&self.path);
        case.force_memory = self.force_memory;
        case.settings = [&self.settings[..], settings].concat();
        Ok(case)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(s: &str) -> Setting {
        s.parse().unwrap()
    }

    #[test]
    fn values_keep_their_toml_types_and_bare_words_are_strings() {
        assert_eq!(set("fluid.dx=0.125").value, toml::Value::Float(0.125));
        assert_eq!(
            set("radiation.tank.layers = 4").value,
            toml::Value::Integer(4)
        );
        assert_eq!(
            set("fluid.boundary=mdbc").value,
            toml::Value::String("mdbc".into())
        );
        assert_eq!(
            set("radiation.frequencies=[1.2, 1.6]").path,
            vec!["radiation".to_string(), "frequencies".to_string()]
        );
        for bad in ["fluid.dx", "=3", "fluid..dx=1", "fluid.dx=[1,"] {
            assert!(bad.parse::<Setting>().is_err(), "{bad}");
        }
    }

    #[test]
    fn a_setting_changes_the_case_and_an_unknown_key_is_named() {
        let text = include_str!("../../../../cases/default.toml");
        let mut case = Case::parse(text).unwrap();
        case.path = Some("default.toml".into());
        let changed = case
            .with_settings(&[set("fluid.dx=0.125"), set("radiation.tank.depth=6")])
            .unwrap();
        assert_eq!(changed.fluid().unwrap().dx, 0.125);
        assert_eq!(changed.radiation.as_ref().unwrap().tank.depth, 6.0);
        assert_eq!(changed.path, case.path);
        // as a parallel sweep passes them on to its jobs
        let passed: Vec<String> = changed.settings.iter().map(|s| s.to_string()).collect();
        assert_eq!(passed, ["fluid.dx=0.125", "radiation.tank.depth=6"]);
        let again = case
            .with_settings(&passed.iter().map(|s| set(s)).collect::<Vec<_>>())
            .unwrap();
        assert_eq!(again.source, changed.source);
        let e = format!(
            "{:#}",
            case.with_settings(&[set("fluid.dxx=0.1")]).unwrap_err()
        );
        assert!(e.contains("dxx") && e.contains("--set fluid.dxx"), "{e}");
        let e = format!(
            "{:#}",
            case.with_settings(&[set("fluid.dx.x=1")]).unwrap_err()
        );
        assert!(e.contains("fluid.dx is a value"), "{e}");
    }

    /// A validation's own scheme takes fluid.* settings as a case's [fluid] does, a
    /// wrong key or value names itself, and another table is refused naming the command.
    #[test]
    fn a_built_scheme_takes_fluid_settings_only() {
        let base = fluid_sph::SchemeSpec {
            h_coefficient: 2.0,
            shifting: Some(2.0),
            ..fluid_sph::SchemeSpec::with_dx(0.25)
        };
        let same = apply_to_scheme(&base, &[], "validate standing-wave").unwrap();
        assert_eq!(same, base);
        let changed = apply_to_scheme(
            &base,
            &[set("fluid.delta=0.05"), set("fluid.density_diffusion=none")],
            "validate standing-wave",
        )
        .unwrap();
        assert_eq!(changed.delta, 0.05);
        assert_eq!(changed.density_diffusion, fluid_sph::DensityDiffusion::None);
        assert_eq!(
            fluid_sph::SchemeSpec {
                delta: base.delta,
                density_diffusion: base.density_diffusion,
                ..changed.clone()
            },
            base,
            "nothing else changes"
        );
        let e = format!(
            "{:#}",
            apply_to_scheme(
                &base,
                &[set("radiation.amplitude=0.1")],
                "validate dam-break"
            )
            .unwrap_err()
        );
        assert!(
            e.contains("radiation.amplitude") && e.contains("validate dam-break"),
            "{e}"
        );
        let e = format!(
            "{:#}",
            apply_to_scheme(&base, &[set("fluid.deltaa=0.1")], "validate still-water").unwrap_err()
        );
        assert!(
            e.contains("deltaa") && e.contains("--set fluid.deltaa"),
            "{e}"
        );
        let e = format!(
            "{:#}",
            apply_to_scheme(&base, &[set("fluid.delta=2")], "validate still-water").unwrap_err()
        );
        assert!(e.contains("fluid.delta") && e.contains("[0, 1]"), "{e}");
        let e = format!(
            "{:#}",
            apply_to_scheme(&base, &[set("fluid.dx=0.1")], "validate still-water").unwrap_err()
        );
        assert!(
            e.contains("--set fluid.dx=0.1") && e.contains("--dx"),
            "{e}"
        );
    }
}
