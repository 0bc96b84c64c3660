//! A 6×6 cross-section (BeamDyn's and WindIO's `six_x_six`) reduced to
//! this model's beam properties, at the tension and shear centres and the
//! principal axes, never by taking the diagonal (docs/blade.md, "6×6
//! sections").
//!
//! The section frame is BeamDyn's: axis 1 normal to the chord (flapwise),
//! axis 2 along the chord towards the trailing edge, axis 3 along the span;
//! the strains are (γ₁, γ₂, ε, κ₁, κ₂, κ₃) and the matrices are about the
//! reference axis, in the frame turned by the twist. The stages:
//!
//! 1. Shear flexibility is condensed out (the model is Euler–Bernoulli):
//!    the classical 4×4 stiffness of (ε, κ₁, κ₂, κ₃) is the Schur complement
//!    `C = K_bb − K_bs K_ss⁻¹ K_sb` (free shear strains, zero shear force),
//!    the inverse of the 4×4 block of the compliance K⁻¹.
//! 2. Tension centre: `t₂ = C_εκ₁ / EA`, `t₁ = −C_εκ₂ / EA` (axial strain at
//!    a point is ε + x₂κ₁ − x₁κ₂); `C` is moved there by the congruence
//!    `Tᵀ C T` with ε_ref = ε − t₂κ₁ + t₁κ₂.
//! 3. Principal bending: the 2×2 bending block B at the tension centre has
//!    principal axes at `β = ½ atan(2B₁₂ / (B₁₁ − B₂₂))` from axis 1; the
//!    value about the axis nearest 1 is the edgewise (lag) stiffness
//!    `B₁₁ + B₁₂ tan β`, the other the flapwise one.
//! 4. Torsion: `GJ = C₃₃` (after stage 1, the torsional stiffness about the
//!    shear centre); the shear centre is where a transverse force does not
//!    twist, `s₂ = S₆₁/S₆₆`, `s₁ = −S₆₂/S₆₆` with S = K⁻¹.
//! 5. Inertia: mass centre `c₂ = M_εκ₁/m`, `c₁ = −M_εκ₂/m`; the rotary
//!    block moved to the shear centre by the parallel-axis rule, its
//!    principal values (the larger the chordwise one) and angle.
//!
//! What the model cannot hold is dropped and measured
//! ([`Dropped`]): the offsets normal to the principal chord, bend–twist
//! and extension–twist coupling (`C`'s torsion row at the tension centre),
//! and shear flexibility itself.
//!
//! The frame maps to the model's as v = −x₂ (towards the leading edge) and
//! w = x₁, so that the model's positive angles turn right-handed about the
//! span, as BeamDyn turns the section frame by the twist
//! (`BD_ComputeIniNodalCrv` in BeamDyn_Subs.f90 rotates it by +twist about
//! the tangent) and as the principal angle β is measured: the two add,
//! θ = twist + β. (The decks give that twist as ElastoDyn's `StrcTwst`,
//! the same numbers, so θ is the model's structural twist.) Hand-written:
//! the matrices are 6×6 and 2×2 and the algebra is closed-form; nalgebra
//! inverts the 6×6.

// Index loops read as the matrix algebra they implement.
#![allow(clippy::needless_range_loop)]

use crate::model::blade::{SectionProps, Station};
use nalgebra::Matrix6;

/// A 6×6 section matrix (row-major), about the reference axis.
pub(super) type M6 = [[f64; 6]; 6];

/// A table of 6×6 matrices at fractions of the length.
pub(super) type Table = Vec<(f64, M6)>;

/// The symmetric 6×6 of WindIO's 21 upper-triangle entries, row by row.
pub(super) fn from_upper(v: &[f64]) -> Option<M6> {
    if v.len() != 21 {
        return None;
    }
    let mut m = [[0.0; 6]; 6];
    let mut p = 0;
    for i in 0..6 {
        for j in i..6 {
            m[i][j] = v[p];
            m[j][i] = v[p];
            p += 1;
        }
    }
    Some(m)
}

/// A stiffness 6×6 reduced (stages 1–4), in the section frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Stiffness {
    pub(super) ea: f64,
    /// About the principal axis nearest axis 1 (edgewise bending).
    pub(super) lag: f64,
    pub(super) flap: f64,
    /// β: that axis from axis 1 towards axis 2 (rad).
    pub(super) beta: f64,
    pub(super) gj: f64,
    pub(super) tension: [f64; 2],
    pub(super) shear: [f64; 2],
    /// |C_κᵢκ₃| / √(C_κᵢκᵢ C₃₃), the larger of i = 1, 2, at the tension centre.
    pub(super) bend_twist: f64,
    /// |C_εκ₃| / √(EA C₃₃) at the tension centre.
    pub(super) extension_twist: f64,
}

/// An inertia 6×6 reduced (stage 5), in the section frame: the rotary block
/// about the mass centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Inertia {
    pub(super) mass: f64,
    pub(super) centre: [f64; 2],
    /// (J₁₁, J₂₂, J₁₂) about the mass centre.
    pub(super) rotary: [f64; 3],
}

/// What the reduction cannot give a field to.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct Dropped {
    /// The largest offset (m) of the mass or tension centre from the shear
    /// centre normal to the principal chord.
    pub(super) flapwise_offset: f64,
    pub(super) bend_twist: f64,
    pub(super) extension_twist: f64,
}

/// A section given per quantity, as HAWC2 gives it (windIO 1's
/// `timoschenko_hawc`), in this module's frame: principal axes turned by β
/// from axes 1, 2 (towards 2), the tension centre, shear centre and mass
/// centre at points of the frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct PerQuantity {
    pub(super) ea: f64,
    /// About the principal axis nearest axis 1 (edgewise bending).
    pub(super) lag: f64,
    /// About the other principal axis (flapwise bending).
    pub(super) flap: f64,
    /// About the shear centre.
    pub(super) gj: f64,
    /// Shear stiffnesses k·G·A along the principal axis nearest axis 1 and
    /// along the other.
    pub(super) shear_stiffness: [f64; 2],
    pub(super) beta: f64,
    pub(super) tension: [f64; 2],
    pub(super) shear: [f64; 2],
    pub(super) mass: f64,
    pub(super) centre: [f64; 2],
    /// Rotary inertias about the mass centre, about the principal axis
    /// nearest axis 1 (the chordwise spread of the mass) and the other;
    /// their sum is the polar inertia (a thin section).
    pub(super) rotary: [f64; 2],
}

/// The stiffness and inertia 6×6 of a [`PerQuantity`] section about the
/// reference axis: the inverse of stages 1–5. The stiffness is the Hessian
/// of the strain energy, K = Σ w a aᵀ over the linear strain measures a
/// and their stiffnesses w:
/// EA·(ε + t₂κ₁ − t₁κ₂)², the bending curvatures about the principal axes
/// (cos β κ₁ + sin β κ₂, −sin β κ₁ + cos β κ₂) with the lag and flap
/// stiffnesses, GJ·κ₃², and the shear strains at the shear centre,
/// (γ₁ − s₂κ₃, γ₂ + s₁κ₃), turned to the principal axes. The inertia is
/// the mass at its centre (a point's velocity u₁ = −x₂θ₃, u₂ = x₁θ₃,
/// u₃ = x₂θ₁ − x₁θ₂) plus the rotary tensor about the centre turned by β:
/// J₁₁ = r₁cos²β + r₂sin²β, J₂₂ = r₁sin²β + r₂cos²β,
/// M₄₅ = (r₁ − r₂) sin β cos β, M₆₆ = J₁₁ + J₂₂.
pub(super) fn per_quantity_matrices(p: &PerQuantity) -> (M6, M6) {
    let (sb, cb) = p.beta.sin_cos();
    let [t1, t2] = p.tension;
    let [s1, s2] = p.shear;
    let q1 = [1.0, 0.0, 0.0, 0.0, 0.0, -s2];
    let q2 = [0.0, 1.0, 0.0, 0.0, 0.0, s1];
    let turn = |a: [f64; 6], b: [f64; 6], c: f64, s: f64| -> [f64; 6] { std::array::from_fn(|i| c * a[i] + s * b[i]) };
    let terms = [
        (p.ea, [0.0, 0.0, 1.0, t2, -t1, 0.0]),
        (p.lag, [0.0, 0.0, 0.0, cb, sb, 0.0]),
        (p.flap, [0.0, 0.0, 0.0, -sb, cb, 0.0]),
        (p.gj, [0.0, 0.0, 0.0, 0.0, 0.0, 1.0]),
        (p.shear_stiffness[0], turn(q1, q2, cb, sb)),
        (p.shear_stiffness[1], turn(q2, q1, cb, -sb)),
    ];
    let mut k = [[0.0; 6]; 6];
    for (w, a) in terms {
        for i in 0..6 {
            for j in 0..6 {
                k[i][j] += w * a[i] * a[j];
            }
        }
    }
    let (m, [g1, g2], [r1, r2]) = (p.mass, p.centre, p.rotary);
    let mut mm = [[0.0; 6]; 6];
    for r in [[1.0, 0.0, 0.0, 0.0, 0.0, -g2], [0.0, 1.0, 0.0, 0.0, 0.0, g1], [0.0, 0.0, 1.0, g2, -g1, 0.0]] {
        for i in 0..6 {
            for j in 0..6 {
                mm[i][j] += m * r[i] * r[j];
            }
        }
    }
    let (j11, j22, j12) = (r1 * cb * cb + r2 * sb * sb, r1 * sb * sb + r2 * cb * cb, (r1 - r2) * sb * cb);
    mm[3][3] += j11;
    mm[4][4] += j22;
    mm[3][4] += j12;
    mm[4][3] += j12;
    mm[5][5] += j11 + j22;
    (k, mm)
}

impl Dropped {
    /// The note a reader gives for `stations` reduced sections that
    /// dropped this.
    pub(super) fn note(&self, stations: usize) -> super::ReadNote {
        super::ReadNote::SectionsReduced {
            stations,
            flapwise_offset: self.flapwise_offset,
            bend_twist: self.bend_twist,
            extension_twist: self.extension_twist,
        }
    }
}

/// Stages 1–4; the error says why a section cannot be reduced.
pub(super) fn reduce_stiffness(k: &M6) -> Result<Stiffness, String> {
    let sym = |i: usize, j: usize| 0.5 * (k[i][j] + k[j][i]);
    // Stage 1: condense the shear strains (0, 1) out of (2, 3, 4, 5).
    let (a, b, d) = (sym(0, 0), sym(0, 1), sym(1, 1));
    let det = a * d - b * b;
    let mut c = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            c[i][j] = sym(i + 2, j + 2);
        }
    }
    let coupled = (2..6).any(|j| sym(0, j) != 0.0 || sym(1, j) != 0.0);
    if coupled {
        if det.is_nan() || det <= 0.0 || a <= 0.0 {
            return Err("its shear block (K11, K12, K22) is not positive definite, and shear couples with the other strains".into());
        }
        for i in 0..4 {
            for j in 0..4 {
                let (ui, vi) = (sym(0, i + 2), sym(1, i + 2));
                let (uj, vj) = (sym(0, j + 2), sym(1, j + 2));
                c[i][j] -= (d * ui * uj - b * (ui * vj + vi * uj) + a * vi * vj) / det;
            }
        }
    }
    let ea = c[0][0];
    if ea.is_nan() || ea <= 0.0 {
        return Err(format!("its axial stiffness K33 (after condensing shear) must be positive, found {ea}"));
    }
    // Stage 2: the tension centre, and C moved there.
    let tension = [-c[0][2] / ea, c[0][1] / ea];
    let mut t = [[0.0; 4]; 4];
    for (i, row) in t.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    t[0][1] = -tension[1];
    t[0][2] = tension[0];
    let mut ct = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            ct[i][j] = (0..4).flat_map(|p| (0..4).map(move |q| (p, q))).map(|(p, q)| t[p][i] * c[p][q] * t[q][j]).sum();
        }
    }
    // Stage 3: principal bending at the tension centre.
    let (lag, flap, beta) = principal(ct[1][1], ct[2][2], ct[1][2]);
    let gj = ct[3][3];
    if lag.is_nan() || flap.is_nan() || lag <= 0.0 || flap <= 0.0 {
        return Err(format!("its bending stiffness at the tension centre is not positive definite (principal values {lag:e}, {flap:e})"));
    }
    if gj.is_nan() || gj <= 0.0 {
        return Err(format!("its torsional stiffness K66 (after condensing shear) must be positive, found {gj}"));
    }
    let bend_twist = (ct[1][3].abs() / (ct[1][1] * gj).sqrt()).max(ct[2][3].abs() / (ct[2][2] * gj).sqrt());
    let extension_twist = ct[0][3].abs() / (ea * gj).sqrt();
    // Stage 4: the shear centre from the compliance; at the reference when
    // the shear block is not given (an Euler–Bernoulli 6×6).
    let shear = if det > 0.0 && a > 0.0 {
        let s = Matrix6::from_fn(sym).try_inverse().ok_or_else(|| "its 6×6 stiffness matrix is singular".to_string())?;
        [-s[(5, 1)] / s[(5, 5)], s[(5, 0)] / s[(5, 5)]]
    } else {
        [0.0, 0.0]
    };
    Ok(Stiffness { ea, lag, flap, beta, gj, tension, shear, bend_twist, extension_twist })
}

/// Stage 5: the mass, its centre and the rotary block about it.
pub(super) fn reduce_inertia(m: &M6) -> Result<Inertia, String> {
    let sym = |i: usize, j: usize| 0.5 * (m[i][j] + m[j][i]);
    let mass = sym(0, 0);
    if mass.is_nan() || mass <= 0.0 {
        return Err(format!("its mass M11 must be positive, found {mass}"));
    }
    let centre = [-sym(2, 4) / mass, sym(2, 3) / mass];
    let rotary =
        [sym(3, 3) - mass * centre[1] * centre[1], sym(4, 4) - mass * centre[0] * centre[0], sym(3, 4) + mass * centre[0] * centre[1]];
    let (j1, j2, _) = principal(rotary[0], rotary[1], rotary[2]);
    if j1.is_nan() || j2.is_nan() || j1 <= 0.0 || j2 <= 0.0 {
        return Err(format!("its rotary inertia about the mass centre is not positive definite (principal values {j1:e}, {j2:e})"));
    }
    Ok(Inertia { mass, centre, rotary })
}

/// The principal values of the symmetric 2×2 `[[a, c], [c, b]]` about the
/// axis nearest axis 1 and the other, and that axis's angle β from axis 1
/// (|β| ≤ 45°).
fn principal(a: f64, b: f64, c: f64) -> (f64, f64, f64) {
    if c == 0.0 {
        return (a, b, 0.0);
    }
    let beta = if a == b { std::f64::consts::FRAC_PI_4.copysign(c) } else { 0.5 * (2.0 * c / (a - b)).atan() };
    let t = beta.tan();
    (a + c * t, b - c * t, beta)
}

/// Linear interpolation of a 6×6 between two stations.
fn lerp(a: &M6, b: &M6, t: f64) -> M6 {
    let mut m = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..6 {
            m[i][j] = a[i][j] + (b[i][j] - a[i][j]) * t;
        }
    }
    m
}

/// The value of a piecewise-linear table `(fraction, value)` at `f`.
pub(super) fn at<T: Copy>(table: &[(f64, T)], f: f64, mix: impl Fn(&T, &T, f64) -> T) -> T {
    let i = table.partition_point(|(g, _)| *g <= f).clamp(1, table.len().max(2) - 1);
    if table.len() == 1 {
        return table[0].1;
    }
    let ((f0, a), (f1, b)) = (table[i - 1], table[i]);
    mix(&a, &b, ((f - f0) / (f1 - f0)).clamp(0.0, 1.0))
}

/// The model's properties of one section: the stiffness and inertia 6×6
/// at a point of the span and its twist (rad, towards feather).
pub(super) fn props(k: &Stiffness, m: &Inertia, twist: f64, dropped: &mut Dropped) -> SectionProps {
    // The model's chord is the principal lag axis, θ_l = β from the
    // frame's (v = −x₂, w = x₁); offsets from the shear centre, along it
    // and normal to it.
    let theta = k.beta;
    let (s, c) = theta.sin_cos();
    let along = |p: [f64; 2]| {
        let (d1, d2) = (p[0] - k.shear[0], p[1] - k.shear[1]);
        (-d2 * c + d1 * s, d2 * s + d1 * c)
    };
    let (e_g, f_g) = along(m.centre);
    let (e_t, f_t) = along(k.tension);
    dropped.flapwise_offset = dropped.flapwise_offset.max(f_g.abs()).max(f_t.abs());
    dropped.bend_twist = dropped.bend_twist.max(k.bend_twist);
    dropped.extension_twist = dropped.extension_twist.max(k.extension_twist);
    // The rotary block about the shear centre (parallel axes).
    let (d1, d2) = (m.centre[0] - k.shear[0], m.centre[1] - k.shear[1]);
    let j11 = m.rotary[0] + m.mass * d2 * d2;
    let j22 = m.rotary[1] + m.mass * d1 * d1;
    let j12 = m.rotary[2] - m.mass * d1 * d2;
    let (mut chord, mut flapwise, mut beta_i) = principal(j11, j22, j12);
    if chord < flapwise {
        (chord, flapwise, beta_i) = (flapwise, chord, beta_i + std::f64::consts::FRAC_PI_2);
    }
    SectionProps {
        flap_stiffness: k.flap,
        lag_stiffness: k.lag,
        torsion_stiffness: k.gj,
        mass: m.mass,
        chordwise_inertia: chord,
        flapwise_inertia: flapwise,
        structural_twist: twist + theta,
        inertial_twist: twist + beta_i,
        cg_offset: e_g,
        tension_centre_offset: e_t,
        shear_centre_offset: 0.0,
        axial_stiffness: k.ea,
    }
}

/// Where a 6×6 table breaks a rule: the table, the station's index in it,
/// and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Bad {
    Stiffness(usize, String),
    Inertia(usize, String),
}

/// The blade's stations from its stiffness and inertia 6×6 tables and its
/// twist (each `(fraction of the length, value)`, fractions increasing
/// from 0 to 1): one station at every point of any table, the matrices
/// interpolated linearly (as BeamDyn interpolates them) and reduced there.
pub(super) fn stations(
    length: f64,
    stiffness: &[(f64, M6)],
    inertia: &[(f64, M6)],
    twist: &[(f64, f64)],
) -> Result<(Vec<Station>, Dropped), Bad> {
    for (i, (_, k)) in stiffness.iter().enumerate() {
        reduce_stiffness(k).map_err(|e| Bad::Stiffness(i, e))?;
    }
    for (i, (_, m)) in inertia.iter().enumerate() {
        reduce_inertia(m).map_err(|e| Bad::Inertia(i, e))?;
    }
    let mut points: Vec<f64> = stiffness.iter().chain(inertia).map(|(f, _)| *f).chain(twist.iter().map(|(f, _)| *f)).collect();
    points.sort_by(f64::total_cmp);
    points.dedup_by(|a, b| (*a - *b).abs() <= 1e-12);
    let mut dropped = Dropped::default();
    let mut out = Vec::with_capacity(points.len());
    for f in points {
        let kf = at(stiffness, f, lerp);
        let mf = at(inertia, f, lerp);
        let tw = at(twist, f, |a, b, t| a + (b - a) * t);
        // An interpolated matrix between two valid ones: a failure here is
        // a loss of definiteness between stations, reported at the next.
        let next = |tab: &[(f64, M6)]| tab.partition_point(|(g, _)| *g < f).min(tab.len() - 1);
        let k = reduce_stiffness(&kf).map_err(|e| Bad::Stiffness(next(stiffness), e))?;
        let m = reduce_inertia(&mf).map_err(|e| Bad::Inertia(next(inertia), e))?;
        let p = props(&k, &m, tw, &mut dropped);
        // The reduced section is held to every format's rules (geometry):
        // each stiffness, the mass and the inertias within the magnitudes
        // the model resolves.
        let check = |what: &'static str, v: f64| super::geometry::positive(super::geometry::Value::derived(what, v)).map_err(|f| f.message);
        for (what, v) in [
            ("the reduced flap stiffness", p.flap_stiffness),
            ("the reduced lag stiffness", p.lag_stiffness),
            ("the reduced torsion stiffness", p.torsion_stiffness),
            ("the reduced axial stiffness", p.axial_stiffness),
        ] {
            check(what, v).map_err(|e| Bad::Stiffness(next(stiffness), e))?;
        }
        for (what, v) in [
            ("the mass", p.mass),
            ("the reduced chordwise inertia", p.chordwise_inertia),
            ("the reduced flapwise inertia", p.flapwise_inertia),
        ] {
            check(what, v).map_err(|e| Bad::Inertia(next(inertia), e))?;
        }
        out.push(Station { x: f * length, props: p });
    }
    Ok((out, dropped))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A decoupled section (EA, EI₁, EI₂, GJ, shear stiffnesses) with its
    /// tension and shear centres at `t` and `s` and principal axes at `β`,
    /// written about the reference axis: the congruences of stages 2–4 run
    /// backwards, built here from the strain map (not from the reduction).
    #[allow(clippy::too_many_arguments)]
    fn offset_section(ea: f64, ei1: f64, ei2: f64, gj: f64, ga: f64, t: [f64; 2], s: [f64; 2], beta: f64) -> M6 {
        // The strain energy of the reference strains; K_ij = ∂²U/∂e_i∂e_j,
        // exact by central differences since U is quadratic.
        let energy = |e: &[f64; 6]| {
            let [g1, g2, eps, k1, k2, k3] = *e;
            // Axial strain at the tension centre.
            let eps_t = eps + t[1] * k1 - t[0] * k2;
            // Bending in the principal axes.
            let (sb, cb) = beta.sin_cos();
            let (p1, p2) = (cb * k1 + sb * k2, -sb * k1 + cb * k2);
            // Shear strains at the shear centre: turning about the
            // reference moves the point s by θ₃(−s₂, s₁).
            let (q1, q2) = (g1 - s[1] * k3, g2 + s[0] * k3);
            0.5 * (ea * eps_t * eps_t + ei1 * p1 * p1 + ei2 * p2 * p2 + gj * k3 * k3 + ga * (q1 * q1 + q2 * q2))
        };
        let mut k = [[0.0; 6]; 6];
        for i in 0..6 {
            for j in 0..6 {
                let (mut pp, mut pm, mut mp, mut mm) = ([0.0; 6], [0.0; 6], [0.0; 6], [0.0; 6]);
                pp[i] += 1.0;
                pp[j] += 1.0;
                pm[i] += 1.0;
                pm[j] -= 1.0;
                mp[i] -= 1.0;
                mp[j] += 1.0;
                mm[i] -= 1.0;
                mm[j] -= 1.0;
                k[i][j] = (energy(&pp) - energy(&pm) - energy(&mp) + energy(&mm)) / 4.0;
            }
        }
        k
    }

    #[test]
    fn an_offset_rotated_section_reduces_to_its_own_properties() {
        let (t, s, beta) = ([0.03, -0.4], [-0.02, 0.15], 0.3);
        let k = offset_section(4e9, 2e9, 5e8, 3e8, 1e9, t, s, beta);
        let r = reduce_stiffness(&k).unwrap();
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        assert!(rel(r.ea, 4e9) < 1e-12, "{r:?}");
        assert!(rel(r.lag, 2e9) < 1e-12 && rel(r.flap, 5e8) < 1e-12, "{r:?}");
        assert!((r.beta - beta).abs() < 1e-12, "{r:?}");
        assert!(rel(r.gj, 3e8) < 1e-12, "{r:?}");
        for i in 0..2 {
            assert!((r.tension[i] - t[i]).abs() < 1e-12 && (r.shear[i] - s[i]).abs() < 1e-12, "{r:?}");
        }
        assert!(r.bend_twist < 1e-12 && r.extension_twist < 1e-12);
    }

    #[test]
    fn a_per_quantity_section_is_its_strain_energy_and_reduces_to_itself() {
        let (t, s, beta) = ([0.03, -0.4], [-0.02, 0.15], 0.3);
        let p = PerQuantity {
            ea: 4e9,
            lag: 2e9,
            flap: 5e8,
            gj: 3e8,
            shear_stiffness: [1e9, 1e9],
            beta,
            tension: t,
            shear: s,
            mass: 300.0,
            centre: [0.05, -0.6],
            rotary: [90.0, 12.0],
        };
        let (k, m) = per_quantity_matrices(&p);
        let e = offset_section(4e9, 2e9, 5e8, 3e8, 1e9, t, s, beta);
        for i in 0..6 {
            for j in 0..6 {
                assert!(
                    (k[i][j] - e[i][j]).abs() <= 1e-6 * e[i][i].abs().max(e[j][j].abs()),
                    "K{}{}: {} vs {}",
                    i + 1,
                    j + 1,
                    k[i][j],
                    e[i][j]
                );
            }
        }
        // Unequal shear stiffnesses leave the condensed section as it is.
        let r = reduce_stiffness(&per_quantity_matrices(&PerQuantity { shear_stiffness: [7e8, 2e8], ..p }).0).unwrap();
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        assert!(rel(r.lag, 2e9) < 1e-12 && rel(r.flap, 5e8) < 1e-12 && rel(r.gj, 3e8) < 1e-12 && (r.beta - beta).abs() < 1e-12, "{r:?}");
        assert!((0..2).all(|i| (r.tension[i] - t[i]).abs() < 1e-12 && (r.shear[i] - s[i]).abs() < 1e-12), "{r:?}");
        let q = reduce_inertia(&m).unwrap();
        assert!((q.mass - 300.0).abs() < 1e-12 && (q.centre[0] - 0.05).abs() < 1e-14 && (q.centre[1] + 0.6).abs() < 1e-14, "{q:?}");
        let (j1, j2, bi) = principal(q.rotary[0], q.rotary[1], q.rotary[2]);
        assert!(rel(j1, 90.0) < 1e-12 && rel(j2, 12.0) < 1e-12 && (bi - beta).abs() < 1e-12, "{q:?}");
        assert!(rel(m[5][5], 102.0 + 300.0 * (0.05f64.powi(2) + 0.36)) < 1e-12);
    }

    #[test]
    fn a_point_mass_ring_has_its_centre_and_parallel_axis_inertia() {
        // Four unit masses at (±a, 0) + c and (0, ±b) + c: J₁₁ = Σ x₂², J₂₂ = Σ x₁².
        let (a, b, c) = (0.5_f64, 0.2_f64, [0.1, -0.3]);
        let pts = [[a, 0.0], [-a, 0.0], [0.0, b], [0.0, -b]].map(|p| [p[0] + c[0], p[1] + c[1]]);
        let mut m = [[0.0; 6]; 6];
        for p in pts {
            // Velocity of a point: u₁ = -x₂θ₃, u₂ = x₁θ₃, u₃ = x₂θ₁ − x₁θ₂.
            let rows = [[1.0, 0.0, 0.0, 0.0, 0.0, -p[1]], [0.0, 1.0, 0.0, 0.0, 0.0, p[0]], [0.0, 0.0, 1.0, p[1], -p[0], 0.0]];
            for r in rows {
                for i in 0..6 {
                    for j in 0..6 {
                        m[i][j] += r[i] * r[j];
                    }
                }
            }
        }
        let r = reduce_inertia(&m).unwrap();
        assert!((r.mass - 4.0).abs() < 1e-14);
        assert!((r.centre[0] - c[0]).abs() < 1e-14 && (r.centre[1] - c[1]).abs() < 1e-14, "{r:?}");
        assert!(
            (r.rotary[0] - 2.0 * b * b).abs() < 1e-14 && (r.rotary[1] - 2.0 * a * a).abs() < 1e-14 && r.rotary[2].abs() < 1e-14,
            "{r:?}"
        );
    }

    #[test]
    fn the_models_twist_is_the_frames_twist_plus_the_principal_angle() {
        let k = offset_section(4e9, 2e9, 5e8, 3e8, 1e9, [0.0, 0.0], [0.0, 0.0], 0.1);
        let r = reduce_stiffness(&k).unwrap();
        let mut m = [[0.0; 6]; 6];
        for (i, v) in [1.0, 1.0, 1.0, 2.0, 1.0, 3.0].into_iter().enumerate() {
            m[i][i] = v;
        }
        let inertia = reduce_inertia(&m).unwrap();
        let p = props(&r, &inertia, 0.25, &mut Dropped::default());
        assert!((p.structural_twist - 0.35).abs() < 1e-14, "{p:?}");
        assert!((p.inertial_twist - 0.25).abs() < 1e-14 && p.chordwise_inertia == 2.0 && p.flapwise_inertia == 1.0);
    }
}
