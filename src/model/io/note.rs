//! What a blade-file reader says of a file it read, typed: the fields it
//! dropped on request (warnings) and the facts a user should know (notes).

use std::fmt;

/// A warning or note of a blade-file reader.
#[derive(Debug, Clone, PartialEq)]
pub enum ReadNote {
    /// A field not modelled, nonzero, dropped because the caller asked
    /// ([`super::ReadOptions::ignore`]): `key` as the file writes it,
    /// `group` the name asked for (`FlStTunr` for `FlStTunr(1)`), `at`
    /// where it is (`line 12` or `FILE:12`), `why` it is not modelled.
    Ignored { key: String, group: String, value: f64, at: String, why: &'static str },
    /// The pitch setting (`key`: `bl_thp`, `BlPitch(1)`), in degrees, folded
    /// into the structural twist, and into the inertial twist when
    /// `inertial`.
    PitchInTwist { key: &'static str, degrees: f64, inertial: bool },
    /// BModes tip-mass offsets, read as labelled where BModes as ported by
    /// pyBmodes reads them otherwise (m).
    TipOffsets { transverse: f64, axial: f64 },
    /// An ElastoDyn blade has no torsion: GJ and the rotary inertias are
    /// made up, as pyBmodes makes them.
    InventedTorsion,
    /// Axial stiffness is read and not used (the model is inextensional).
    AxialUnused,
    /// `rows` rows have their tension centre off the shear centre, so the
    /// blade stretches: it gets its axial field u, coupled with edgewise
    /// bending through the offset (first axial frequency about `axial_hz`
    /// Hz, estimated), and its edgewise stiffness is referred to the
    /// tension centre, edge_stff − axial_stff·(tc_offst − sc_offst)²
    /// (docs/blade.md, "Offsets as BModes defines them").
    EdgeAboutTensionCentre { rows: usize, axial_hz: f64 },
    /// ElastoDyn's structural damping, as ratios of critical of the flap
    /// and edge modes (docs/blade.md, "Structural damping").
    StructuralDamping { flap: Vec<f64>, edge: Vec<f64> },
}

impl ReadNote {
    /// A warning (else a note).
    pub fn is_warning(&self) -> bool {
        matches!(self, ReadNote::Ignored { .. } | ReadNote::TipOffsets { .. })
    }

    /// The name asked to be ignored that this note answers, if any.
    pub fn ignored(&self) -> Option<&str> {
        match self {
            ReadNote::Ignored { group, .. } => Some(group),
            _ => None,
        }
    }
}

impl fmt::Display for ReadNote {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReadNote::Ignored { key, group, value, at, why } => write!(f, "`{key}` = {value} ({at}) is ignored as asked (`{group}`): {why}"),
            ReadNote::PitchInTwist { key, degrees, inertial } => write!(
                f,
                "the {} {key} = {degrees} deg is added to the structural {}twist (the section turns as a whole)",
                if *inertial { "pitch setting" } else { "initial pitch" },
                if *inertial { "and inertial " } else { "" }
            ),
            ReadNote::TipOffsets { transverse, axial } => write!(
                f,
                "tip-mass offsets read as labelled (cm_loc = {transverse} m transverse, cm_axial = {axial} m axial); BModes, as ported by pyBmodes 1.19.1, takes a blade's cm_axial as the transverse offset and ignores cm_loc"
            ),
            ReadNote::InventedTorsion => f.write_str(
                "ElastoDyn blades have no torsion: GJ = 100·max(FlpStff, EdgStff) and rotary inertias 1.6e-5·m, as pyBmodes builds them, so torsion modes are placeholders",
            ),
            ReadNote::AxialUnused => f.write_str("axial stiffness is read and not used: the model is inextensional (paper Sec. III.A)"),
            ReadNote::StructuralDamping { flap, edge } => {
                // Percent as the file gives it (6 decimals, trailing zeros off).
                let pct = |z: &[f64]| {
                    z.iter()
                        .map(|z| format!("{:.6}", 100.0 * z).trim_end_matches('0').trim_end_matches('.').to_string() + " %")
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                write!(
                    f,
                    "structural damping {} of critical on flap modes 1.. and {} on edge modes 1.., applied as ElastoDyn applies it: to the blade's own non-rotating cantilever modes, whatever the conditions and rotor speed",
                    pct(flap),
                    pct(edge)
                )
            }
            ReadNote::EdgeAboutTensionCentre { rows, axial_hz } => write!(
                f,
                "{rows} row(s) have tc_offst ≠ sc_offst: the blade stretches, its axial motion coupled with edgewise bending through the offset (an axial family of coordinates; first axial frequency about {axial_hz:.3} Hz), and lag_stiffness is edge_stff − axial_stff·(tc_offst − sc_offst)², the edgewise stiffness about the tension centre (docs/blade.md, \"Offsets as BModes defines them\")"
            ),
        }
    }
}
