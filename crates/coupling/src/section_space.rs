//! Which space a case's fluid runs in: a 2-D section (`radiation.section_layers` or
//! `coupled.section_layers`) runs in native 2-D unless `fluid.dimensions = 3` asks for
//! the quasi-2-D periodic slab; a barge runs in 3-D and cannot run in 2-D.

use fluid_sph::{Dimensions, SchemeSpec};

use crate::CouplingError;

/// `scheme` with its dimensions settled for a section run (`section`) or a barge:
/// unset becomes 2 for a section and 3 for a barge; 2 for a barge is refused, naming
/// `section_key` as the key that makes a section run.
pub fn settle_dimensions(
    mut scheme: SchemeSpec,
    section: bool,
    section_key: &str,
) -> Result<SchemeSpec, CouplingError> {
    match (scheme.dimensions, section) {
        (None, true) => scheme.dimensions = Some(Dimensions::Two),
        (Some(Dimensions::Two), false) => {
            return Err(CouplingError::invalid(
                "fluid.dimensions",
                format!(
                    "= 2 runs a 2-D section, which needs {section_key}; a barge runs in 3-D (fluid.dimensions = 3 or unset)"
                ),
            ));
        }
        _ => {}
    }
    Ok(scheme)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_section_defaults_to_two_dimensions_and_a_barge_refuses_them() {
        let s = SchemeSpec::with_dx(0.1);
        let k = "radiation.section_layers";
        let sec = settle_dimensions(s.clone(), true, k).unwrap();
        assert_eq!(sec.dimensions, Some(Dimensions::Two));
        let barge = settle_dimensions(s.clone(), false, k).unwrap();
        assert_eq!(barge.dimensions(), Dimensions::Three);
        let slab = SchemeSpec {
            dimensions: Some(Dimensions::Three),
            ..s.clone()
        };
        assert_eq!(
            settle_dimensions(slab, true, k).unwrap().dimensions(),
            Dimensions::Three
        );
        let flat = SchemeSpec {
            dimensions: Some(Dimensions::Two),
            ..s
        };
        let e = settle_dimensions(flat, false, k).unwrap_err().to_string();
        assert!(e.contains("fluid.dimensions") && e.contains(k), "{e}");
    }
}
