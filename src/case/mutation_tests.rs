//! Property test of the case parser and checks: every shipped case, with lines
//! deleted, duplicated or given other values at random, is either accepted or refused
//! with an error that names a key or a line — never a panic.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

use proptest::prelude::*;

use super::Case;

/// Values put in place of a line's own: zero, negative, huge, tiny, not a number, the
/// wrong type.
const VALUES: [&str; 14] = [
    "0", "-1", "1e30", "1e-30", "nan", "inf", "-0.0", "\"x\"", "[]", "[1.0]", "true", "{}", "2",
    "0.5",
];

/// One edit of a case's lines.
#[derive(Debug, Clone)]
enum Edit {
    Delete(usize),
    Duplicate(usize),
    Value(usize, usize),
}

fn apply(lines: &mut Vec<String>, edit: &Edit) {
    if lines.is_empty() {
        return;
    }
    match *edit {
        Edit::Delete(i) => {
            lines.remove(i % lines.len());
        }
        Edit::Duplicate(i) => {
            let i = i % lines.len();
            let line = lines[i].clone();
            lines.insert(i, line);
        }
        Edit::Value(i, v) => {
            let i = i % lines.len();
            if let Some((key, _)) = lines[i].split_once(" = ") {
                lines[i] = format!("{key} = {}", VALUES[v % VALUES.len()]);
            }
        }
    }
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        any::<usize>().prop_map(Edit::Delete),
        any::<usize>().prop_map(Edit::Duplicate),
        (any::<usize>(), any::<usize>()).prop_map(|(i, v)| Edit::Value(i, v)),
    ]
}

/// Every `key` of a `key = value` line and every `[table]` name in `text`.
fn keys_of(text: &str) -> Vec<String> {
    text.lines()
        .filter_map(|l| {
            let l = l.trim();
            if let Some(t) = l.strip_prefix('[') {
                Some(t.trim_matches(|c| c == '[' || c == ']').to_string())
            } else {
                l.split_once(" = ").map(|(k, _)| k.trim().to_string())
            }
        })
        .filter(|k| !k.is_empty() && !k.starts_with('#'))
        .collect()
}

/// Whether `why` names something a user can find in the case: a line, a key or table
/// of `text`, a dotted key (`fluid.dx`) or a `[table]`.
fn names_a_key_or_line(why: &str, text: &str) -> bool {
    let word = |c: char| c.is_ascii_alphanumeric() || c == '_';
    let dotted = why.split(|c: char| !(word(c) || c == '.')).any(|t| {
        let parts: Vec<&str> = t.split('.').collect();
        parts.len() >= 2
            && parts
                .iter()
                .all(|p| p.starts_with(|c: char| c.is_ascii_lowercase()))
    });
    let table = why.split('[').skip(1).any(|t| {
        t.split_once(']')
            .is_some_and(|(name, _)| !name.is_empty() && name.chars().all(|c| word(c) || c == '.'))
    });
    why.contains("line")
        || dotted
        || table
        || keys_of(text).iter().any(|k| why.contains(k.as_str()))
}

/// What a case is refused with, or `None` where `check` (or, for a fluid-only case,
/// the particle set-up) accepts it.
fn verdict(text: &str, dir: &std::path::Path) -> Option<String> {
    let mut case = match Case::parse(text) {
        Ok(c) => c,
        Err(e) => return Some(format!("{e:#}")),
    };
    case.path = Some(dir.join("mutated.toml"));
    let result = if case.radiation.is_some() {
        crate::commands::radiation::check(&case)
    } else if case.coupled.is_some() {
        crate::commands::coupled::check(&case)
    } else if case.fluid.is_none() {
        coupling::dry_modes::analyse(&case)
            .map(|_| ())
            .map_err(anyhow::Error::from)
    } else {
        case.fluid()
            .and_then(|scheme| {
                let tables = case.fluid_tables();
                let n = tables.estimated_particles(scheme.dx);
                // a set-up of more than a million particles is what the memory guard is for
                if n.is_nan() || n >= 1e6 {
                    return Ok(());
                }
                tables.setup(scheme, &case.base_dir()).map(|_| ())
            })
            .map_err(anyhow::Error::from)
    };
    result.err().map(|e| format!("{e:#}"))
}

fn shipped_cases() -> Vec<(PathBuf, String)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("cases");
    let mut cases: Vec<(PathBuf, String)> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .collect();
    cases.sort();
    assert!(cases.len() >= 10, "{} shipped cases", cases.len());
    cases
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn edited_shipped_cases_never_panic_and_name_what_is_wrong(
        edits in proptest::collection::vec(edit(), 1..4)
    ) {
        for (path, text) in shipped_cases() {
            let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
            for e in &edits {
                apply(&mut lines, e);
            }
            let mutated = lines.join("\n");
            let dir = path.parent().unwrap().to_path_buf();
            let outcome = catch_unwind(AssertUnwindSafe(|| verdict(&mutated, &dir)));
            let Ok(refusal) = outcome else {
                panic!("{} with {edits:?} panicked:\n{mutated}", path.display());
            };
            if let Some(why) = refusal {
                prop_assert!(
                    names_a_key_or_line(&why, &mutated),
                    "{} with {:?}: the error names no key or line: {}",
                    path.display(),
                    edits,
                    why
                );
            }
        }
    }
}
