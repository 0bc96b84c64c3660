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
    /// BModes tip-mass offsets (m): read as labelled, where BModes reads
    /// them otherwise, or (`bmodes`) as BModes reads them
    /// ([`super::ReadOptions::bmodes_compat`]): `cm_axial` taken as the
    /// transverse offset and `cm_loc` ignored.
    TipOffsets { transverse: f64, axial: f64, bmodes: bool },
    /// The tip mass as BModes models it, as asked
    /// ([`super::ReadOptions::bmodes_compat`]): in the mass matrix only.
    TipInertiaOnly { tower: bool },
    /// The beam as BModes' linear model has it, as asked
    /// ([`super::ReadOptions::bmodes_compat`]): without the T·e_A coupling
    /// of its tension centre off the shear centre
    /// ([`crate::model::Blade::bmodes_linear`]).
    BModesLinear,
    /// The rotary inertias interpolated per unit mass between stations, as
    /// BModes does, as asked ([`super::ReadOptions::bmodes_compat`],
    /// [`crate::model::Blade::inertia_per_mass`]).
    InertiaPerMass,
    /// A BModes tower (`beam_type = 2`): v is fore-aft and w side-side; the
    /// general parameters a tower does not have (`rot_rpm`, `precone`,
    /// `bl_thp`), given nonzero, are set to 0 as BModes sets them.
    Tower { zeroed: Vec<(&'static str, f64)> },
    /// BModes tension wires (`tow_support = 1`): per attachment, its height
    /// x (m from the flexible base) and the lateral stiffness
    /// `n_wires · wire_stfness · cos² th_wire` (N/m, BModes' definition),
    /// a grounded spring on v and on w.
    TowerWires { at: Vec<(f64, f64)> },
    /// A platform under the tower (BModes 3's `tow_support = 1` block):
    /// loads at the base ([`super::platform`]), its centre of mass and
    /// hydrodynamic reference point `cm_depth` and `ref_depth` (m) below
    /// the base; heave modelled or not (a tower without an axial field).
    Platform { cm_depth: f64, ref_depth: f64, heave: bool },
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
    /// 6×6 sections (WindIO, BeamDyn) reduced to the model's properties at
    /// `stations` stations (docs/blade.md, "6×6 sections"), with what the
    /// reduction drops at its largest: the offsets (m) of the mass and
    /// tension centres from the shear centre normal to the principal
    /// chord, and the bend–twist and extension–twist couplings (as
    /// fractions of the geometric mean of the diagonal terms they join).
    SectionsReduced { stations: usize, flapwise_offset: f64, bend_twist: f64, extension_twist: f64 },
    /// The reference axis leaves the straight line by up to `prebend`
    /// (flapwise) and `sweep` (edgewise), in metres: the blade is taken
    /// straight along it.
    Straightened { prebend: f64, sweep: f64 },
    /// A quantity the file does not give, and the value taken for it.
    Assumed(String),
    /// ElastoDyn's structural damping, as ratios of critical of the flap
    /// and edge modes (docs/blade.md, "Structural damping").
    StructuralDamping { flap: Vec<f64>, edge: Vec<f64>, tower: bool },
}

impl ReadNote {
    /// A warning (else a note).
    pub fn is_warning(&self) -> bool {
        matches!(
            self,
            ReadNote::Ignored { .. }
                | ReadNote::TipOffsets { .. }
                | ReadNote::TipInertiaOnly { .. }
                | ReadNote::BModesLinear
                | ReadNote::InertiaPerMass
        )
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
            ReadNote::TipOffsets { transverse, axial, bmodes: false } => write!(
                f,
                "tip-mass offsets read as labelled (cm_loc = {transverse} m transverse, cm_axial = {axial} m axial); BModes (BModes.f90, line 449) reads cm_axial into cm_loc, so its outputs take cm_axial as the transverse offset and ignore cm_loc"
            ),
            ReadNote::TipOffsets { transverse, axial, bmodes: true } => write!(
                f,
                "tip-mass offsets read as BModes reads them, as asked: cm_axial = {transverse} m taken as the transverse offset, cm_loc ignored, no axial offset (axial {axial} m); as labelled, cm_loc is the transverse offset and cm_axial the axial one"
            ),
            ReadNote::TipInertiaOnly { tower: false } => f.write_str(
                "the tip mass enters the mass matrix only, as BModes' element has it (as asked): its centrifugal tension on the span, in-plane softening and propeller moment are left out, which changes a rotating blade's modes (4 % on CertTest Test02's first flap mode at 60 rpm)",
            ),
            ReadNote::TipInertiaOnly { tower: true } => f.write_str(
                "the tower-top body is taken in the mass matrix only, as BModes' element has it (as asked): for a tower, which does not rotate, that leaves nothing out",
            ),
            ReadNote::BModesLinear => f.write_str(
                "the blade is modelled as BModes' linear beam (as asked): without the Hodges–Dowell T·e_A coupling of its tension centre off the shear centre, which BModes leaves out and which moves CertTest Test01's flap modes by up to 1.9e-3 at 60 rpm",
            ),
            ReadNote::InertiaPerMass => f.write_str(
                "the rotary inertias are interpolated between stations as BModes interpolates them (as asked): m·(I/m), the mass and the squared radius of gyration each linearly, not I linearly; the two readings of one table move CertTest Test01's torsion modes by 2–3e-3",
            ),
            ReadNote::Tower { zeroed } => {
                write!(f, "a tower (beam_type 2): v is fore-aft and w side-side, flp_stff and flp_iner fore-aft, edge_stff and edge_iner side-side, ixx_tip the side-side and iyy_tip the fore-aft inertia of the tower-top body")?;
                for (k, v) in zeroed {
                    write!(f, "; {k} = {v} set to 0, as BModes sets it for a tower")?;
                }
                Ok(())
            }
            ReadNote::TowerWires { at } => {
                write!(f, "tension wires as grounded springs on v and w, n_wires·wire_stfness·cos²(th_wire) as BModes defines them:")?;
                for (x, k) in at {
                    write!(f, " {k:e} N/m at x = {x} m;")?;
                }
                f.write_str(" the wires' tension on the tower is not modelled (nor by BModes)")
            }
            ReadNote::Platform { cm_depth, ref_depth, heave } => {
                write!(f, "a rigid platform under the tower, as loads at its base (docs/blade.md, \"Towers\"): its centre of mass {cm_depth} m and its hydrodynamic reference point {ref_depth} m below the base")?;
                if !heave {
                    f.write_str("; heave is not modelled (the tower has no axial field, and the platform's heave couples with nothing)")?;
                }
                Ok(())
            }
            ReadNote::SectionsReduced { stations, flapwise_offset, bend_twist, extension_twist } => write!(
                f,
                "6×6 sections reduced at {stations} stations to the beam's properties at the tension and shear centres and principal axes (docs/blade.md, \"6×6 sections\"); dropped: shear flexibility, offsets normal to the chord (largest {flapwise_offset:.3e} m), bend–twist coupling (largest {bend_twist:.2e}) and extension–twist coupling (largest {extension_twist:.2e})"
            ),
            ReadNote::Straightened { prebend, sweep } => write!(
                f,
                "the reference axis is taken straight: its prebend (up to {prebend} m) and sweep (up to {sweep} m) are not modelled"
            ),
            ReadNote::Assumed(what) => f.write_str(what),
            ReadNote::InventedTorsion => f.write_str(
                "ElastoDyn blades have no torsion: GJ = 100·max(FlpStff, EdgStff) and rotary inertias 1.6e-5·m, as pyBmodes builds them, so torsion modes are placeholders",
            ),
            ReadNote::AxialUnused => f.write_str("axial stiffness is read and not used: the model is inextensional (paper Sec. III.A)"),
            ReadNote::StructuralDamping { flap, edge, tower } => {
                // Percent as the file gives it (6 decimals, trailing zeros off).
                let pct = |z: &[f64]| {
                    z.iter()
                        .map(|z| format!("{:.6}", 100.0 * z).trim_end_matches('0').trim_end_matches('.').to_string() + " %")
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                if *tower {
                    write!(
                        f,
                        "structural damping {} of critical on fore-aft modes 1.. (TwrFADmp) and {} on side-side modes 1.. (TwrSSDmp), applied as ElastoDyn applies it: to the tower's own cantilever modes, whatever the conditions",
                        pct(edge),
                        pct(flap)
                    )
                } else {
                    write!(
                        f,
                        "structural damping {} of critical on flap modes 1.. and {} on edge modes 1.., applied as ElastoDyn applies it: to the blade's own non-rotating cantilever modes, whatever the conditions and rotor speed",
                        pct(flap),
                        pct(edge)
                    )
                }
            }
            ReadNote::EdgeAboutTensionCentre { rows, axial_hz } => write!(
                f,
                "{rows} row(s) have tc_offst ≠ sc_offst: the blade stretches, its axial motion coupled with edgewise bending through the offset (an axial family of coordinates; first axial frequency about {axial_hz:.3} Hz), and lag_stiffness is edge_stff − axial_stff·(tc_offst − sc_offst)², the edgewise stiffness about the tension centre (docs/blade.md, \"Offsets as BModes defines them\")"
            ),
        }
    }
}
