//! The axial series of a beam whose EA varies, in the compliance
//! coordinate: functions whose strain is smooth over EA, so that u′ =
//! N(x)/EA(x) of a smooth axial force N is in their span even where EA
//! steps.
//!
//! A uniform beam's axial series ([`super::basis::Basis::with_axial`]) is
//! `x/L` and `sin κ_l x`, κ_l = (2l−1)π/2L. On a beam whose EA steps (a
//! tower's wall, or a tower's placeholder EA above a monopile's real one)
//! the strain of its motion jumps at every step, and a smooth series
//! converges to it only as about N⁻¹ (the IEA-15 monopile's third fore-aft
//! mode, which feels the axial field through the top body's offset: 8e-4
//! at 30 per series, 2.5e-4 at 90). In the compliance coordinate
//!
//! ```text
//! s(x) = ∫₀ˣ EA*/EA(ξ) dξ,   EA* = L / ∫₀ᴸ dξ/EA   (so s(L) = L)
//! ```
//!
//! the series is `s/L` and `sin κ_l s`: its strains `EA*/(L EA)` and
//! `κ_l cos(κ_l s) EA*/EA` carry the jumps exactly, `u_l′(L) = 0` stays,
//! and where EA is constant s = x and the series is the uniform one. The
//! functions are a whole sine series in s, so they stay independent where
//! EA varies by orders of magnitude (the same sines weighted in x, restricted
//! in effect to the compliant part, were numerically dependent at 30 on the
//! IEA-15 monopile). EA is linear between the beam's stations, as the
//! sections are, so s is closed-form: `EA*·ln(EA(x)/EA_i)/EA′` in each
//! interval.

/// Whether EA steps: changes by more than 0.1 % across an interval shorter
/// than 1e-3 of the length (a property step written as two stations, as
/// BModes decks and the readers' steps are).
pub fn steps(length: f64, x: &[f64], ea: &[f64]) -> bool {
    x.windows(2).zip(ea.windows(2)).any(|(x, e)| x[1] - x[0] < 1e-3 * length && (e[1] - e[0]).abs() > 1e-3 * e[0].abs().min(e[1].abs()))
}

/// The compliance coordinate of one beam and the axial series in it.
#[derive(Debug, Clone, PartialEq)]
pub struct AxialFlex {
    length: f64,
    /// The stations, increasing from 0 to L, EA there, and s there.
    x: Vec<f64>,
    ea: Vec<f64>,
    s: Vec<f64>,
    /// EA*, the harmonic mean of EA over the length.
    ea_ref: f64,
    /// κ_l of the sines.
    kappa: Vec<f64>,
}

impl AxialFlex {
    /// From the stations `x` (increasing, 0 to `length`) with EA > 0 at
    /// each, and the wavenumbers κ_l of the series. `None` unless EA steps
    /// ([`steps`]): where it varies smoothly the uniform series converges
    /// as fast (on the offsets decks of `real_blades`, faster: the
    /// compliance coordinate crowds the sines where EA is low).
    pub fn new(length: f64, x: Vec<f64>, ea: Vec<f64>, kappa: Vec<f64>) -> Option<AxialFlex> {
        if x.len() < 2 || !steps(length, &x, &ea) || ea.iter().any(|&e| !(e > 0.0 && e.is_finite())) {
            return None;
        }
        let mut f = AxialFlex { length, x, ea, s: Vec::new(), ea_ref: 1.0, kappa };
        // s with EA* = 1 first: the compliance ∫ dx/EA.
        let mut s = vec![0.0; f.x.len()];
        for i in 1..f.x.len() {
            s[i] = s[i - 1] + f.within(i - 1, f.x[i]);
        }
        f.ea_ref = f.length / s[s.len() - 1];
        f.s = s.iter().map(|v| v * f.ea_ref).collect();
        Some(f)
    }

    /// The interval [x_i, x_{i+1}] holding `x` (the last for x ≥ L).
    fn interval(&self, x: f64) -> usize {
        self.x.partition_point(|&s| s <= x).clamp(1, self.x.len() - 1) - 1
    }

    /// EA(x) within interval `i`, and its slope there.
    fn ea_at(&self, i: usize, x: f64) -> (f64, f64) {
        let h = self.x[i + 1] - self.x[i];
        let slope = if h > 0.0 { (self.ea[i + 1] - self.ea[i]) / h } else { 0.0 };
        (self.ea[i] + slope * (x - self.x[i]).clamp(0.0, h), slope)
    }

    /// EA*·∫_{x_i}^{x} dξ/EA(ξ) within interval `i` (x clamped to it):
    /// EA*·ln(1 + t)/EA′, t = EA′ (x − x_i)/EA_i.
    fn within(&self, i: usize, x: f64) -> f64 {
        let d = (x - self.x[i]).clamp(0.0, self.x[i + 1] - self.x[i]);
        let (_, slope) = self.ea_at(i, x);
        let t = slope * d / self.ea[i];
        let ln = if t.abs() < 1e-8 { t * (1.0 - 0.5 * t) } else { t.ln_1p() };
        self.ea_ref * if slope == 0.0 { d / self.ea[i] } else { ln / slope }
    }

    /// The compliance coordinate s(x), and s′ = EA*/EA and s″ there.
    fn coordinate(&self, x: f64) -> [f64; 3] {
        let i = self.interval(x);
        let (ea, slope) = self.ea_at(i, x);
        let ds = self.ea_ref / ea;
        [self.s[i] + self.within(i, x), ds, -ds * slope / ea]
    }

    /// The number of functions (`s/L` and the sines).
    pub fn len(&self) -> usize {
        self.kappa.len() + 1
    }

    /// Whether it has no functions (never: `s/L` is always there).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// d^order u_k/dx^order of every function at `x` into `out[..len]`
    /// (orders 0 to 2; higher ones are 0).
    pub fn eval(&self, order: usize, x: f64, out: &mut [f64]) {
        let [s, ds, dds] = self.coordinate(x);
        let l = self.length;
        out[0] = match order {
            0 => s / l,
            1 => ds / l,
            2 => dds / l,
            _ => 0.0,
        };
        for (o, &k) in out[1..self.len()].iter_mut().zip(&self.kappa) {
            let (sn, cs) = (k * s).sin_cos();
            *o = match order {
                0 => sn,
                1 => k * cs * ds,
                2 => -k * k * sn * ds * ds + k * cs * dds,
                _ => 0.0,
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// EA = EA_0 on [0, a), 4 EA_0 on (a, L]: s is two lines with slopes
    /// 4:1 and s(L) = L; every function's strain jumps by 4 at a; u_l′(L)
    /// = 0; and the values are the strains' integrals.
    #[test]
    fn a_step_in_ea_is_a_kink_in_every_function() {
        let (l, a) = (10.0, 4.0);
        let x = vec![0.0, a, a + 1e-9, l];
        let ea = vec![1.0, 1.0, 4.0, 4.0];
        let kappa = vec![std::f64::consts::PI / (2.0 * l), 3.0 * std::f64::consts::PI / (2.0 * l)];
        let f = AxialFlex::new(l, x, ea, kappa).unwrap();
        let ea_ref = l / (a + (l - a) / 4.0);
        let mut v = [0.0; 3];
        f.eval(0, l, &mut v);
        assert!((v[0] - 1.0).abs() < 1e-12, "{v:?}");
        f.eval(0, a, &mut v);
        // (EA* also holds the 1e-9 ramp between the two stations at a.)
        assert!((v[0] - a * ea_ref / l).abs() < 1e-9, "{v:?}");
        let (mut lo, mut hi) = ([0.0; 3], [0.0; 3]);
        f.eval(1, a - 1e-6, &mut lo);
        f.eval(1, a + 1e-6, &mut hi);
        for k in 0..3 {
            assert!((lo[k] / hi[k] - 4.0).abs() < 1e-5, "{k}: {lo:?} {hi:?}");
        }
        f.eval(1, l, &mut v);
        assert!(v[1].abs() < 1e-12 && v[2].abs() < 1e-12, "{v:?}");
        // Midpoint sums on each side of the step.
        let n = 100_000;
        let mut s = 0.0;
        for (p, q) in [(0.0, a), (a + 1e-9, 7.3)] {
            for j in 0..n {
                let xi = p + (j as f64 + 0.5) * (q - p) / n as f64;
                let mut d = [0.0; 3];
                f.eval(1, xi, &mut d);
                s += d[2] * (q - p) / n as f64;
            }
        }
        f.eval(0, 7.3, &mut v);
        assert!((v[2] - s).abs() < 1e-9, "{} {s}", v[2]);
    }

    /// EA linear on [0, 1.5] (1 to 2), then a step to 5: s is
    /// EA*·ln(EA(x)/EA(0))/EA′ on the ramp, and u″ is the derivative of u′
    /// (a central difference).
    #[test]
    fn a_linear_ea_has_a_logarithmic_coordinate() {
        let l = 2.0;
        let kappa = vec![std::f64::consts::PI / (2.0 * l)];
        let f = AxialFlex::new(l, vec![0.0, 1.5, 1.5 + 1e-9, l], vec![1.0, 2.0, 5.0, 5.0], kappa).unwrap();
        let b = 1.0 / 1.5;
        let ea_ref = l / (2.0f64.ln() / b + 0.5 / 5.0);
        let mut v = [0.0; 2];
        f.eval(0, 1.3, &mut v);
        assert!((v[0] - ea_ref * (1.0 + b * 1.3).ln() / b / l).abs() < 1e-9, "{v:?}");
        let (mut a, mut b, mut d2) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        f.eval(1, 1.3 - 1e-6, &mut a);
        f.eval(1, 1.3 + 1e-6, &mut b);
        f.eval(2, 1.3, &mut d2);
        for k in 0..2 {
            assert!(((b[k] - a[k]) / 2e-6 - d2[k]).abs() < 1e-6, "{k}");
        }
    }

    /// Constant or smoothly varying EA: none (the uniform series).
    #[test]
    fn only_a_step_needs_it() {
        assert!(AxialFlex::new(1.0, vec![0.0, 1.0], vec![3.0, 3.0], vec![1.0]).is_none());
        assert!(AxialFlex::new(1.0, vec![0.0, 0.5, 1.0], vec![3.0, 2.0, 1.0], vec![1.0]).is_none());
        assert!(AxialFlex::new(1.0, vec![0.0, 0.5, 0.5 + 1e-9, 1.0], vec![3.0, 3.0, 1.0, 1.0], vec![1.0]).is_some());
    }
}
