//! A floating platform (or any rigid foundation) under a tower, as loads at
//! the tower base: BModes 3's `tow_support = 1` platform block.
//!
//! The platform is a rigid body fixed to the tower base. Its six motions,
//! in OpenFAST's order p = (surge, sway, heave, roll, pitch, yaw) at a
//! point a depth `d` below the base on the tower axis, follow from the
//! base's quantities b = (u, v, v′, w, w′, φ) (v fore-aft, w side-side, u
//! up the axis):
//!
//! ```text
//! surge = v − d v′,   sway = w − d w′,   heave = u,
//! roll = −w′,         pitch = v′,        yaw = φ          (p = T(d) b)
//! ```
//!
//! (a point below the base moves by θ × r, r = −d e_z; the roll about the
//! fore-aft axis turns the tower's top to −w). Its inertia about its
//! centre of mass M_p (mass on the translations, the 3×3 `i_matrix_pform`
//! on the rotations), the hydrodynamic added mass A and the hydrostatic and
//! mooring stiffnesses K_h, K_m about the hydrodynamic reference point are
//! carried to the base by the rigid arm:
//!
//! ```text
//! M_b = T(d_cm)ᵀ M_p T(d_cm) + T(d_ref)ᵀ A T(d_ref),   K_b = T(d_ref)ᵀ (K_h + K_m) T(d_ref)
//! ```
//!
//! with d_cm = `cm_pform − draft + hub_rad` and d_ref = `ref_msl − draft +
//! hub_rad` (`draft` the depth of the tower base below still water,
//! `cm_pform` and `ref_msl` depths below it too). The generalized force on
//! the base is −K_b b − M_b b̈: one `.aux` load per base quantity,
//! `load on b_i = −Σ_j K_ij b_j − Σ_j M_ij ddot(b_j)` (docs/dsl.md), so a
//! platform is conditions and loads like any other. K_b may be
//! unsymmetric (a mooring matrix is, slightly): its row i is the force on
//! b_i, as written.
//!
//! This is pyBmodes 1.19.1's reading of the block (`fem/nondim.py`,
//! `nondim_platform`, with `_rigid_arm_T` at zero horizontal arm), which
//! reproduces BModes' OC3 Hywind results; tests/it/tower.rs checks the OC3
//! Hywind tower against it.

use std::fmt::Write;

/// A 6×6 matrix, row-major.
pub type Mat6 = [[f64; 6]; 6];

/// The base quantities b, in the order of the matrices [`Platform::base`]
/// returns.
pub const BASE: [&str; 6] = ["u", "v", "v'", "w", "w'", "phi"];

/// A rigid platform: its matrices in OpenFAST's order (surge, sway, heave,
/// roll, pitch, yaw) and their reference depths below the tower base (m).
#[derive(Debug, Clone, PartialEq)]
pub struct Platform {
    /// Depth of the centre of mass below the base, d_cm.
    pub cm_depth: f64,
    /// Its horizontal offset from the tower axis (m): fore-aft (x, along v)
    /// and side-side (y, along w).
    pub cm_offset: [f64; 2],
    /// The rigid body's inertia about its centre of mass (kg, kg m²).
    pub inertia: Mat6,
    /// Depth of the hydrodynamic reference point below the base, d_ref.
    pub ref_depth: f64,
    /// Hydrodynamic added mass about the reference point.
    pub added_mass: Mat6,
    /// Hydrostatic plus mooring stiffness about the reference point.
    pub stiffness: Mat6,
}

/// T(d, r_x, r_y): p = T b at the point r = (r_x, r_y, −d) from the base
/// (module docs), whose translation is the base's plus θ × r, θ = (roll,
/// pitch, yaw) = (−w′, v′, φ).
fn arm(d: f64, rx: f64, ry: f64) -> Mat6 {
    let mut t = [[0.0; 6]; 6];
    // surge = v − d v′ − r_y φ, sway = w − d w′ + r_x φ,
    // heave = u − r_y w′ − r_x v′, roll = −w′, pitch = v′, yaw = φ.
    t[0][1] = 1.0;
    t[0][2] = -d;
    t[0][5] = -ry;
    t[1][3] = 1.0;
    t[1][4] = -d;
    t[1][5] = rx;
    t[2][0] = 1.0;
    t[2][4] = -ry;
    t[2][2] = -rx;
    t[3][4] = -1.0;
    t[4][2] = 1.0;
    t[5][5] = 1.0;
    t
}

/// Tᵀ X T.
fn congruence(t: &Mat6, x: &Mat6) -> Mat6 {
    let mut out = [[0.0; 6]; 6];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, o) in row.iter_mut().enumerate() {
            let mut s = 0.0;
            for a in 0..6 {
                for b in 0..6 {
                    s += t[a][i] * x[a][b] * t[b][j];
                }
            }
            *o = s;
        }
    }
    out
}

impl Platform {
    /// (M_b, K_b) over the base quantities [`BASE`].
    pub fn base(&self) -> (Mat6, Mat6) {
        let (ti, th) = (arm(self.cm_depth, self.cm_offset[0], self.cm_offset[1]), arm(self.ref_depth, 0.0, 0.0));
        let mi = congruence(&ti, &self.inertia);
        let mh = congruence(&th, &self.added_mass);
        let mut m = [[0.0; 6]; 6];
        for i in 0..6 {
            for j in 0..6 {
                m[i][j] = mi[i][j] + mh[i][j];
            }
        }
        (m, congruence(&th, &self.stiffness))
    }

    /// True when heave (u at the base) couples with nothing else: no
    /// off-diagonal entry of its row or column in M_b or K_b.
    pub fn heave_decoupled(&self) -> bool {
        let (m, k) = self.base();
        (1..6).all(|j| m[0][j] == 0.0 && m[j][0] == 0.0 && k[0][j] == 0.0 && k[j][0] == 0.0)
    }

    /// The platform as `.aux` loads at x = 0, one per base quantity with a
    /// nonzero row, over the quantities `free` marks (in [`BASE`] order; a
    /// locked one is zero and drops out).
    pub fn aux(&self, free: [bool; 6]) -> String {
        let (m, k) = self.base();
        let mut o = String::from(
            "# The platform (BModes tow_support = 1) as loads at the tower base: -K_b*b - M_b*ddot(b),\n# its matrices carried from the platform's centre of mass and reference point by the rigid arm\nat x = 0:\n",
        );
        for i in (0..6).filter(|&i| free[i]) {
            let mut terms = Vec::new();
            for (j, q) in BASE.iter().enumerate().filter(|&(j, _)| free[j]) {
                if k[i][j] != 0.0 {
                    terms.push(format!("{:?}*{q}", -k[i][j]));
                }
                if m[i][j] != 0.0 {
                    terms.push(format!("{:?}*ddot({q})", -m[i][j]));
                }
            }
            if !terms.is_empty() {
                let _ = writeln!(o, "  load on {} = {}", BASE[i], terms.join(" + ").replace("+ -", "- "));
            }
        }
        o
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A point mass m at depth d below the base: its kinetic energy is
    /// ½ m ((v̇ − d v̇′)² + (ẇ − d ẇ′)² + u̇²), so M_b(v, v′) = −m d and
    /// M_b(v′, v′) = m d², and its roll and pitch inertias J add J to the
    /// slopes' diagonal.
    #[test]
    fn rigid_arm_carries_a_point_mass() {
        let (m, d, j) = (3.0, 2.0, 5.0);
        let mut inertia = [[0.0; 6]; 6];
        for (i, row) in inertia.iter_mut().enumerate().take(3) {
            row[i] = m;
        }
        inertia[3][3] = j;
        inertia[4][4] = j;
        let p = Platform { cm_depth: d, cm_offset: [0.0; 2], inertia, ref_depth: 0.0, added_mass: [[0.0; 6]; 6], stiffness: [[0.0; 6]; 6] };
        let (mb, kb) = p.base();
        assert_eq!(mb[0][0], m);
        assert_eq!((mb[1][1], mb[1][2], mb[2][1], mb[2][2]), (m, -m * d, -m * d, m * d * d + j));
        assert_eq!((mb[3][3], mb[3][4], mb[4][4]), (m, -m * d, m * d * d + j));
        assert!(kb.iter().flatten().all(|&x| x == 0.0));
        assert!(p.heave_decoupled());
    }

    /// A surge–pitch stiffness coupling K15 becomes a v–v′ term, and
    /// sway–roll K24 a w–w′ term of the opposite sign (roll = −w′).
    #[test]
    fn roll_is_minus_the_side_side_slope() {
        let mut stiffness = [[0.0; 6]; 6];
        stiffness[0][4] = -7.0;
        stiffness[1][3] = 7.0;
        let p =
            Platform { cm_depth: 0.0, cm_offset: [0.0; 2], inertia: [[0.0; 6]; 6], ref_depth: 0.0, added_mass: [[0.0; 6]; 6], stiffness };
        let (_, k) = p.base();
        assert_eq!((k[1][2], k[3][4]), (-7.0, -7.0));
        assert!(p.aux([true; 6]).contains("load on v = 7.0*v'"));
    }
}
