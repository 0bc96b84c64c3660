//! The blade ElastoDyn's mode shapes are computed on (Jonkman's recipe,
//! OpenFAST issue 631): the same stiffness and mass, with what ElastoDyn
//! adds itself or cannot carry taken out.
//!
//! - no structural or inertial twist: ElastoDyn twists its flap and edge
//!   shapes itself, by the deck's `StrcTwst`;
//! - no section offsets (cg, tension and shear centres) and no axial
//!   field: ElastoDyn's blade has none of them;
//! - no precone: ElastoDyn cones the blade itself;
//! - the tip body as a point mass (ElastoDyn's `TipMass`), with no offsets
//!   and no rotary inertia;
//! - no structural damping: ElastoDyn damps its modes itself, by
//!   `BldFlDmp` and `BldEdDmp`.
//!
//! With no twist and no offsets the families do not couple, so torsion
//! cannot enter the flap and edge shapes, and the bending has no rotary
//! inertia in this model: the rest of the recipe (torsion made stiff,
//! rotary inertia dropped) is met as it is. `AdjBlMs` and the stiffness
//! tuners are applied by the ElastoDyn reader.

use crate::model::blade::{Blade, SectionProps, Sections, TipMass};

/// What the recipe took out of a blade, each the largest magnitude over
/// the span (0 when absent).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Dropped {
    /// Largest |θ_s| (rad).
    pub structural_twist: f64,
    /// Largest |θ_s| where EI_lag ≠ EI_flap: twist that couples flap and
    /// lag, which ElastoDyn's separate shapes do not carry (rad).
    pub coupling_twist: f64,
    /// Largest |e_g|, |e_t − e_s| (m).
    pub cg_offset: f64,
    pub tension_centre_offset: f64,
    /// The precone (rad).
    pub precone: f64,
    /// True when the tip body had offsets or rotary inertia.
    pub tip_body: bool,
}

impl Dropped {
    /// True when the blade has section offsets, which ElastoDyn's blade
    /// cannot carry (twist it can: see
    /// [`crate::front::notice::Notice::ElastoDynTwistCoupling`]).
    pub fn has_offsets(&self) -> bool {
        self.cg_offset > 0.0 || self.tension_centre_offset > 0.0
    }
}

/// The blade of the recipe, and what it dropped (module docs).
pub fn recipe(blade: &Blade) -> (Blade, Dropped) {
    let d = Dropped {
        structural_twist: blade.largest(|p| p.structural_twist),
        coupling_twist: blade.largest(|p| if p.lag_stiffness != p.flap_stiffness { p.structural_twist } else { 0.0 }),
        cg_offset: blade.largest(|p| p.cg_offset),
        tension_centre_offset: blade.largest(|p| p.tension_centre_offset - p.shear_centre_offset),
        precone: blade.precone,
        tip_body: !blade.tip_mass.is_point(),
    };
    let plain = |p: &SectionProps| SectionProps {
        structural_twist: 0.0,
        inertial_twist: 0.0,
        cg_offset: 0.0,
        tension_centre_offset: 0.0,
        shear_centre_offset: 0.0,
        axial_stiffness: 0.0,
        ..*p
    };
    let mut out = blade.clone();
    out.sections = match &blade.sections {
        Sections::Uniform(p) => Sections::Uniform(plain(p)),
        Sections::Tabulated(st) => {
            let mut st = st.clone();
            st.iter_mut().for_each(|s| s.props = plain(&s.props));
            Sections::Tabulated(st)
        }
    };
    out.precone = 0.0;
    // A blade's tip body as a point mass (ElastoDyn's TipMass); a tower
    // keeps its top body, the rotor-nacelle assembly ElastoDyn carries as a
    // rigid body on the tower top (BModes' manual models it so).
    if blade.kind != crate::model::ComponentKind::Tower {
        out.tip_mass = TipMass { mass: blade.tip_mass.mass, ..TipMass::default() };
    }
    // The shapes are the undamped modes (ElastoDyn damps them itself).
    out.structural_damping = Default::default();
    (out, d)
}
