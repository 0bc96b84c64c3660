//! The bending series of a beam whose EI varies, weighted by its
//! flexibility: functions whose curvature is a cantilever function's
//! curvature over EI, so that w″ = M(x)/EI(x) of a smooth bending moment is
//! in their span where EI kinks or steps.
//!
//! A uniform cantilever function F_n (Eq. 19c, d) has a smooth curvature.
//! On a beam whose EI changes slope at its stations (CertTest Test01's root, where
//! EI falls 6.6 times over 2 % of the span, then turns) or steps (a tower's
//! wall), the curvature M/EI of its motion kinks or jumps there, and the
//! smooth series converges only algebraically: N⁻³ for a kink (Test01's lag
//! 2 moves 1.0e-4 from 100 to 120 per series), N⁻¹ for a step. The weighted
//! functions
//!
//! ```text
//! G_n″(x) = F_n″(x) · E*/E(x),   G_n(0) = G_n′(0) = 0,   E* = L / ∫₀ᴸ dξ/E
//! ```
//!
//! carry the kinks and jumps exactly: their moment E G_n″ = E* F_n″ is
//! smooth, and vanishes with its slope at the free tip (F_n″(L) = F_n‴(L)
//! = 0), as a free tip's moment does. Where E is constant, G_n = F_n. E is
//! EI_vv for v and EI_ww for w, linear between the beam's stations, as the
//! tip functions take it ([`super::basis::TipShapes`]).
//!
//! G_n′ and G_n have no closed form (F_n″/E integrates to exponential
//! integrals), so they are integrated by Gauss–Legendre: the span is cut at
//! the stations and into pieces on which E changes by at most 25 % and the
//! highest F_n turns by at most π; G_n′, G_n are accumulated at the pieces'
//! ends once, and an evaluation at x integrates from its piece's start with
//! [`NODES`] points (F_n″ E*/E is analytic on the piece: the error is below
//! 1e-13 relative to the function's scale). Hand-written, since no crate
//! here integrates a family of functions cumulatively; it costs [`NODES`]
//! evaluations of F_n″ per point. Chebyshev interpolants per piece (one F″
//! and two recurrences per evaluation) agreed with these sums to 4e-11 and
//! were no faster end to end (docs/performance.md, "Real blades").
//!
//! The torsion sines and the axial series are weighted alike in their slope
//! (`Family`). The weighted basis reaches a round-off floor of about 1e-6
//! on the NREL 5MW blade past 40 per series: against converged pyBmodes its
//! second edge mode is +5.7e-7 at 40, +4.4e-7 at 60 and −2.9e-6 at 80 per
//! series, the other five within 5e-7 from 40 on.

use super::basis::Cantilever;

/// The functions a [`BendingFlex`] weights.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Family {
    /// Cantilever functions F_n, weighted in F_n″ (v, w).
    Bending(Vec<Cantilever>),
    /// Torsion sines sin κ_l x, weighted in their slope κ_l cos κ_l x (φ).
    Torsion(Vec<f64>),
    /// The axial series `x/L`, sin κ_l x, weighted in its slope (u).
    Axial(Vec<f64>),
}

impl Family {
    fn len(&self) -> usize {
        match self {
            Family::Bending(m) => m.len(),
            Family::Torsion(k) => k.len(),
            Family::Axial(k) => k.len() + 1,
        }
    }

    /// The derivative order that is weighted: 2, or 1 for torsion.
    fn lead(&self) -> usize {
        match self {
            Family::Bending(_) => 2,
            Family::Torsion(_) | Family::Axial(_) => 1,
        }
    }

    /// The largest wavenumber.
    fn beta_max(&self) -> f64 {
        match self {
            Family::Bending(m) => m.iter().map(|m| m.beta()).fold(0.0, f64::max),
            Family::Torsion(k) | Family::Axial(k) => k.iter().copied().fold(0.0, f64::max),
        }
    }

    /// d^(lead + j) F_n/dx^(lead + j) at x, j ≤ 2.
    #[inline]
    fn d(&self, n: usize, j: usize, x: f64, length: f64) -> f64 {
        match self {
            Family::Bending(m) => m[n].eval(2 + j, x, length),
            Family::Axial(_) if n == 0 => {
                if j == 0 {
                    1.0 / length
                } else {
                    0.0
                }
            }
            Family::Torsion(k) | Family::Axial(k) => {
                let k = if matches!(self, Family::Axial(_)) { k[n - 1] } else { k[n] };
                let (s, c) = (k * x).sin_cos();
                k.powi(1 + j as i32) * [c, -s, -c][j]
            }
        }
    }
}

/// Gauss–Legendre points per piece.
pub const NODES: usize = 10;

/// Largest ratio of E across one piece.
const PIECE_RATIO: f64 = 1.25;

/// The flexibility-weighted bending series of one field (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct BendingFlex {
    length: f64,
    /// The pieces' ends, increasing from 0 to L (every station among them).
    ends: Vec<f64>,
    /// Per piece: E at its start and E′ on it.
    stiffness: Vec<(f64, f64)>,
    /// E*, the harmonic mean of E over the length.
    e_ref: f64,
    modes: Family,
    /// G_n′ and G_n at each piece's start (torsion: G_n and 0), piece-major: `start[p·K + n]`.
    start: Vec<[f64; 2]>,
    /// Gauss–Legendre nodes and weights on [0, 1].
    gauss: [(f64, f64); NODES],
}

/// Whether the weighted series is used: wherever E varies along the beam
/// (a tabulated stiffness that is not constant), within [`MAX_RATIO`] of
/// itself. Measured against the smooth series on the reference blades
/// (docs/blade.md, "Basis"): at 15 per series the weighted one is 10 to 40
/// times closer to the converged modes on the NREL 5MW, IEA-3.4 and IEA-15
/// blades, CertTest Test01 and the IEA-15 monopile, and never further.
pub fn wanted(x: &[f64], e: &[f64]) -> bool {
    let (lo, hi) = e.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    lo > 0.0 && hi.is_finite() && hi / lo <= MAX_RATIO && x.len() >= 2 && hi - lo > 1e-12 * hi
}

/// Largest ratio of E over the beam for which the weighted series is
/// used: where E spans many orders of magnitude every weighted function
/// bends only in the soft part, and the series turns numerically dependent,
/// as the axial series weighted in x did on a 1e7 step
/// ([`crate::model::axial_flex`]). Real blades span 3e4 (CertTest Test01's
/// flap stiffness) and are better for it; no deck here comes near 1e9.
pub const MAX_RATIO: f64 = 1e9;

impl BendingFlex {
    /// From the stations `x` (increasing, 0 to `length`), E > 0 at each,
    /// and the cantilever functions it weights.
    pub(crate) fn new(length: f64, x: &[f64], e: &[f64], modes: Family) -> BendingFlex {
        let beta_max = modes.beta_max();
        let turn = if beta_max > 0.0 { std::f64::consts::PI / beta_max } else { length };
        let (mut ends, mut stiffness) = (vec![x[0]], Vec::new());
        for i in 0..x.len() - 1 {
            let h = x[i + 1] - x[i];
            if h <= 0.0 {
                continue;
            }
            let ratio = e[i].max(e[i + 1]) / e[i].min(e[i + 1]);
            let pieces = ((h / turn).ceil() as usize).max((ratio.ln() / PIECE_RATIO.ln()).ceil() as usize).max(1);
            let slope = (e[i + 1] - e[i]) / h;
            for j in 0..pieces {
                let a = x[i] + h * j as f64 / pieces as f64;
                stiffness.push((e[i] + slope * (a - x[i]), slope));
                ends.push(if j + 1 == pieces { x[i + 1] } else { x[i] + h * (j + 1) as f64 / pieces as f64 });
            }
        }
        let compliance: f64 = stiffness
            .iter()
            .zip(ends.windows(2))
            .map(|(&(e0, de), w)| {
                let h = w[1] - w[0];
                if de == 0.0 {
                    h / e0
                } else {
                    ((e0 + de * h) / e0).ln() / de
                }
            })
            .sum();
        let (gx, gw) = crate::model::quadrature::gauss_legendre(NODES);
        let gauss = std::array::from_fn(|i| (0.5 * (gx[i] + 1.0), 0.5 * gw[i]));
        let mut f = BendingFlex { length, ends, stiffness, e_ref: length / compliance, modes, start: Vec::new(), gauss };
        let k = f.modes.len();
        let mut start = vec![[0.0; 2]; f.stiffness.len() * k];
        let mut tail = vec![[0.0; 2]; k];
        for p in 0..f.stiffness.len() - 1 {
            f.across(p, f.ends[p + 1], &start[p * k..(p + 1) * k], &mut tail);
            start[(p + 1) * k..(p + 2) * k].copy_from_slice(&tail);
        }
        f.start = start;
        f
    }

    /// The number of functions.
    pub fn len(&self) -> usize {
        self.modes.len()
    }

    /// Whether it has no functions.
    pub fn is_empty(&self) -> bool {
        self.modes.len() == 0
    }

    /// The piece holding `x` (the last for x ≥ L).
    fn piece(&self, x: f64) -> usize {
        self.ends[1..self.ends.len() - 1].partition_point(|&b| b <= x)
    }

    /// The weight E*/E at `x` in piece `p`, and its first two derivatives.
    fn weight(&self, p: usize, x: f64) -> [f64; 3] {
        let (e0, de) = self.stiffness[p];
        let e = e0 + de * (x - self.ends[p]);
        let w = self.e_ref / e;
        [w, -w * de / e, 2.0 * w * de * de / (e * e)]
    }

    /// (G_n′, G_n) (torsion: (G_n, 0)) at `x` in piece `p` from their values
    /// `lower` at the piece's start, into `out`.
    fn across(&self, p: usize, x: f64, lower: &[[f64; 2]], out: &mut [[f64; 2]]) {
        let a = self.ends[p];
        let h = x - a;
        let bending = self.modes.lead() == 2;
        for (o, l) in out.iter_mut().zip(lower) {
            *o = if bending { [l[0], l[1] + l[0] * h] } else { *l };
        }
        if h <= 0.0 {
            return;
        }
        for &(t, wt) in &self.gauss {
            let xi = a + h * t;
            let w = self.weight(p, xi)[0] * wt * h;
            for (n, o) in out.iter_mut().enumerate() {
                let g = self.modes.d(n, 0, xi, self.length) * w;
                o[0] += g;
                if bending {
                    o[1] += (x - xi) * g;
                }
            }
        }
    }

    /// d^order G_n/dx^order of every function at `x` into `out[..len]`
    /// (orders 0 to 4; torsion 0 to 3).
    pub fn eval(&self, order: usize, x: f64, out: &mut [f64]) {
        let k = self.len();
        let p = self.piece(x);
        let lead = self.modes.lead();
        if order < lead {
            let mut g = [[0.0; 2]; crate::model::basis::Basis::MAX_SERIES_LEN];
            self.across(p, x, &self.start[p * k..(p + 1) * k], &mut g[..k]);
            for (o, g) in out[..k].iter_mut().zip(&g) {
                *o = g[lead - 1 - order];
            }
            return;
        }
        let w = self.weight(p, x);
        for (n, o) in out[..k].iter_mut().enumerate() {
            // (F^(lead) w)^(order − lead) by Leibniz.
            let f = |j: usize| self.modes.d(n, j, x, self.length);
            *o = match order - lead {
                0 => f(0) * w[0],
                1 => f(1) * w[0] + f(0) * w[1],
                _ => f(2) * w[0] + 2.0 * f(1) * w[1] + f(0) * w[2],
            };
        }
    }

    /// The derivatives of orders 0 to `lead` (G, G′, G″; torsion G, G′) of
    /// every function at `x` into `out[order][i0..i0 + len]`.
    pub fn eval012(&self, x: f64, out: &mut [[f64; crate::model::basis::Basis::MAX_SERIES_LEN]; 3], i0: usize) {
        let k = self.len();
        let p = self.piece(x);
        let lead = self.modes.lead();
        let mut g = [[0.0; 2]; crate::model::basis::Basis::MAX_SERIES_LEN];
        self.across(p, x, &self.start[p * k..(p + 1) * k], &mut g[..k]);
        let w = self.weight(p, x)[0];
        for n in 0..k {
            for order in 0..lead {
                out[order][i0 + n] = g[n][lead - 1 - order];
            }
            out[lead][i0 + n] = self.modes.d(n, 0, x, self.length) * w;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::basis::{clamped_free_roots, Cantilever};

    fn cantilevers(l: f64, n: usize) -> Vec<Cantilever> {
        clamped_free_roots(n).into_iter().map(|z| Cantilever::new(z, l)).collect()
    }

    fn modes(l: f64, n: usize) -> Family {
        Family::Bending(cantilevers(l, n))
    }

    /// A constant E: G_n = F_n, every derivative.
    #[test]
    fn a_uniform_beam_has_the_cantilever_functions() {
        let l = 7.0;
        let f = BendingFlex::new(l, &[0.0, 3.0, l], &[2.0, 2.0, 2.0], modes(l, 12));
        for &x in &[0.0, 0.3, 2.9, 3.0, 5.5, l] {
            for order in 0..=4 {
                let mut g = [0.0; 12];
                f.eval(order, x, &mut g);
                for (n, m) in cantilevers(l, 12).iter().enumerate() {
                    let want = m.eval(order, x, l);
                    let scale = m.beta().powi(order as i32);
                    assert!((g[n] - want).abs() < 1e-12 * scale, "n {n} order {order} x {x}: {} vs {want}", g[n]);
                }
            }
        }
    }

    /// E = 1 on [0, a), 4 on (a, L]: the curvature jumps by 1/4 at a; G′
    /// and G are G″'s integrals (a fine midpoint sum); G‴ is G″'s slope.
    #[test]
    fn a_step_in_e_is_a_jump_in_every_curvature() {
        let (l, a) = (10.0, 4.0);
        let f = BendingFlex::new(l, &[0.0, a, a + 1e-9, l], &[1.0, 1.0, 4.0, 4.0], modes(l, 6));
        let (mut lo, mut hi) = ([0.0; 6], [0.0; 6]);
        f.eval(2, a - 1e-7, &mut lo);
        f.eval(2, a + 1e-7, &mut hi);
        for n in 0..6 {
            assert!((hi[n] / lo[n] - 0.25).abs() < 1e-5, "{n}: {lo:?} {hi:?}");
        }
        let x = 7.3;
        let steps = 200_000;
        let (mut d1, mut d0) = ([0.0; 6], [0.0; 6]);
        // Midpoint sums on each side of the step.
        for (p, q) in [(0.0, a), (a + 1e-9, x)] {
            let h = (q - p) / steps as f64;
            for j in 0..steps {
                let xi = p + (j as f64 + 0.5) * h;
                let mut g2 = [0.0; 6];
                f.eval(2, xi, &mut g2);
                for n in 0..6 {
                    d1[n] += g2[n] * h;
                    d0[n] += (x - xi) * g2[n] * h;
                }
            }
        }
        let (mut g1, mut g0) = ([0.0; 6], [0.0; 6]);
        f.eval(1, x, &mut g1);
        f.eval(0, x, &mut g0);
        for n in 0..6 {
            assert!((g1[n] - d1[n]).abs() < 1e-8 * (1.0 + d1[n].abs()), "G' {n}: {} vs {}", g1[n], d1[n]);
            assert!((g0[n] - d0[n]).abs() < 1e-8 * (1.0 + d0[n].abs()), "G {n}: {} vs {}", g0[n], d0[n]);
        }
        let mut out = [[0.0; crate::model::basis::Basis::MAX_SERIES_LEN]; 3];
        f.eval012(x, &mut out, 0);
        for n in 0..6 {
            assert_eq!((out[0][n], out[1][n]), (g0[n], g1[n]));
        }
        for order in [3, 4] {
            let (mut a, mut b, mut d) = ([0.0; 6], [0.0; 6], [0.0; 6]);
            f.eval(order - 1, 6.0 - 1e-5, &mut a);
            f.eval(order - 1, 6.0 + 1e-5, &mut b);
            f.eval(order, 6.0, &mut d);
            for n in 0..6 {
                assert!(((b[n] - a[n]) / 2e-5 - d[n]).abs() < 1e-5 * (1.0 + d[n].abs()), "order {order}, {n}");
            }
        }
    }

    /// A linear E on two stations (3 to 1): G_1″ = F_1″ E*/E, E* the
    /// harmonic mean `L (e1 − e0)/(L ln(e1/e0))`, and G′(L) is the integral.
    #[test]
    fn the_weight_is_the_harmonic_mean_over_e() {
        let l = 2.0;
        let f = BendingFlex::new(l, &[0.0, l], &[3.0, 1.0], modes(l, 1));
        let e_ref = 2.0 / 3.0f64.ln();
        let m = &cantilevers(l, 1)[0];
        let mut g = [0.0];
        f.eval(2, 0.5, &mut g);
        assert!((g[0] - m.eval(2, 0.5, l) * e_ref / 2.5).abs() < 1e-12);
    }

    /// Which beams want it.
    #[test]
    fn varying_stiffness_wants_it_and_constant_or_huge_ratios_do_not() {
        assert!(!wanted(&[0.0, 1.0], &[3.0, 3.0]));
        assert!(wanted(&[0.0, 0.5, 1.0], &[3.0, 2.0, 1.0]));
        assert!(wanted(&[0.0, 0.5, 0.5 + 1e-9, 1.0], &[3.0, 3.0, 1.0, 1.0]));
        assert!(wanted(&[0.0, 0.02, 1.0], &[7.0, 1.2, 0.1]));
        assert!(!wanted(&[0.0, 0.5, 0.5 + 1e-9, 1.0], &[1e10, 1e10, 1.0, 1.0]));
    }
}
