//! The constrained polynomial of an ElastoDyn mode shape:
//!
//! ```text
//! p(ξ) = c₂ξ² + c₃ξ³ + c₄ξ⁴ + c₅ξ⁵ + c₆ξ⁶,   Σ cₖ = 1   (p(1) = 1, p(0) = p′(0) = 0)
//! ```
//!
//! ξ = x/L. ElastoDyn reads c₂…c₆ (`BldFl1Sh(2)` … `(6)`) and normalises
//! nothing, so the shape is divided by its tip value first. The constraint
//! is imposed by substitution, c₆ = 1 − c₂ − … − c₅, and the four free
//! coefficients minimise the weighted misfit
//!
//! ```text
//! Σᵢ wᵢ (p(ξᵢ) − yᵢ)² = ‖W^{1/2} (M c − (y − ξ⁶))‖²,   Mᵢₖ = ξᵢᵏ − ξᵢ⁶, k = 2..5
//! ```
//!
//! solved by SVD (nalgebra: a 4-column problem, no faer needed). With
//! Gauss–Legendre nodes and weights on [0, 1] ([`gauss_samples`]) this is
//! the continuous least squares `∫₀¹ (p − y)² dξ`, independent of any mesh;
//! the RMS misfit is then `(∫₀¹ (p − y)² dξ)^{1/2}`, in units of the tip
//! value. The condition number is that of `W^{1/2} M` (it depends on the
//! sampling only, not on y): it says how much the individual coefficients,
//! not the fitted shape, move with the data.

use nalgebra::{DMatrix, DVector};

/// A fitted shape: c₂…c₆, the RMS misfit and the condition number.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PolyFit {
    /// c₂, c₃, c₄, c₅, c₆ (sum 1 to rounding).
    pub coefficients: [f64; 5],
    /// The weighted RMS of p − y over the samples, y normalised to a unit
    /// tip value.
    pub rms: f64,
    /// The 2-norm condition number of the reduced, weighted design matrix.
    pub condition: f64,
}

/// Why a shape cannot be fitted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    #[error("the shape's tip value is {tip:e}: a shape that does not move its tip has no ElastoDyn polynomial")]
    ZeroTip { tip: f64 },
    #[error("{count} samples: the fit needs at least 4 with positive weight, at distinct ξ in (0, 1]")]
    TooFewSamples { count: usize },
    #[error("a sample is not finite or lies outside [0, 1]")]
    BadSample,
}

impl PolyFit {
    /// Fits samples `(ξ, y, weight)` of a shape whose tip value is `tip`
    /// (module docs).
    pub fn new(samples: &[(f64, f64, f64)], tip: f64) -> Result<PolyFit, FitError> {
        if !tip.is_finite() || tip.abs() < f64::MIN_POSITIVE.sqrt() {
            return Err(FitError::ZeroTip { tip });
        }
        if samples.iter().any(|&(x, y, w)| !(y.is_finite() && w.is_finite() && w >= 0.0 && (0.0..=1.0).contains(&x))) {
            return Err(FitError::BadSample);
        }
        let used: Vec<&(f64, f64, f64)> = samples.iter().filter(|s| s.2 > 0.0 && s.0 > 0.0).collect();
        if used.len() < 4 {
            return Err(FitError::TooFewSamples { count: used.len() });
        }
        let m = DMatrix::from_fn(used.len(), 4, |i, k| {
            let (x, _, w) = *used[i];
            w.sqrt() * (x.powi(k as i32 + 2) - x.powi(6))
        });
        let b = DVector::from_fn(used.len(), |i, _| {
            let (x, y, w) = *used[i];
            w.sqrt() * (y / tip - x.powi(6))
        });
        let svd = m.svd(true, true);
        let (smax, smin) = (svd.singular_values.max(), svd.singular_values.min());
        let c = svd.solve(&b, 0.0).map_err(|_| FitError::TooFewSamples { count: used.len() })?;
        let mut coefficients = [c[0], c[1], c[2], c[3], 0.0];
        coefficients[4] = 1.0 - c.iter().sum::<f64>();
        let fit = PolyFit { coefficients, rms: 0.0, condition: if smin > 0.0 { smax / smin } else { f64::INFINITY } };
        Ok(PolyFit { rms: fit.rms_of(samples, tip), ..fit })
    }

    /// The weighted RMS of p − y/tip over samples `(ξ, y, weight)`: the
    /// fit's misfit, and a file's polynomial against a mode.
    pub fn rms_of(&self, samples: &[(f64, f64, f64)], tip: f64) -> f64 {
        let (mut sq, mut wsum) = (0.0, 0.0);
        for &(x, y, w) in samples {
            sq += w * (self.value(x) - y / tip).powi(2);
            wsum += w;
        }
        (sq / wsum).sqrt()
    }

    /// p(ξ).
    pub fn value(&self, x: f64) -> f64 {
        self.coefficients.iter().enumerate().map(|(k, c)| c * x.powi(k as i32 + 2)).sum()
    }

    /// dᵏp/dξᵏ for k = 0, 1, 2.
    pub fn derivative(&self, k: u32, x: f64) -> f64 {
        self.coefficients
            .iter()
            .enumerate()
            .map(|(j, c)| {
                let n = j as i32 + 2;
                let factor: f64 = (0..k as i32).map(|i| (n - i) as f64).product();
                if n < k as i32 {
                    0.0
                } else {
                    c * factor * x.powi(n - k as i32)
                }
            })
            .sum()
    }
}

/// Gauss–Legendre samples of `shape(ξ)` on [0, 1]: `(ξ, y, weight)`,
/// `points` nodes (weights summing to 1), for the continuous fit.
pub fn gauss_samples(points: usize, shape: impl Fn(f64) -> f64) -> Vec<(f64, f64, f64)> {
    let (x, w) = crate::model::quadrature::gauss_legendre(points);
    x.iter().zip(&w).map(|(&t, &wt)| (0.5 * (t + 1.0), shape(0.5 * (t + 1.0)), 0.5 * wt)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_polynomial_of_the_form_is_recovered_exactly() {
        let want = [0.7, 1.2, -1.5, 0.9, -0.3];
        let p = PolyFit { coefficients: want, rms: 0.0, condition: 0.0 };
        assert!((want.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        // Scaled by a tip value of −2.5: the fit divides it out.
        let s = gauss_samples(40, |x| -2.5 * p.value(x));
        let fit = PolyFit::new(&s, -2.5).unwrap();
        for (a, b) in fit.coefficients.iter().zip(want) {
            assert!((a - b).abs() < 1e-9, "{:?} vs {want:?}", fit.coefficients);
        }
        assert!(fit.rms < 1e-12 && fit.condition > 1.0 && fit.condition.is_finite());
        assert!((fit.coefficients.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        assert!((fit.derivative(1, 1.0) - (2.0 * 0.7 + 3.0 * 1.2 - 4.0 * 1.5 + 5.0 * 0.9 - 6.0 * 0.3)).abs() < 1e-9);
        assert!((fit.derivative(2, 0.0) - 2.0 * 0.7).abs() < 1e-9);
    }

    #[test]
    fn the_discrete_fit_matches_numpy_lstsq() {
        // pyBmodes 1.19.1 `fitting.poly_fit.fit_mode_shape` (numpy lstsq on
        // the same reduced system, unit weights) on y = sin(πξ/2)·ξ at
        // ξ = 0, 0.1, …, 1, run on 2026-12-24:
        // c = 1.5698697 0.0088848 −0.6764857 0.0465622 0.0511689,
        // rms 1.9773e-6, cond 1.7903e3.
        let s: Vec<(f64, f64, f64)> =
            (0..=10).map(|i| i as f64 / 10.0).map(|x| (x, (std::f64::consts::FRAC_PI_2 * x).sin() * x, 1.0)).collect();
        let fit = PolyFit::new(&s, 1.0).unwrap();
        let want = [1.5698697, 0.0088848, -0.6764857, 0.0465622, 0.0511689];
        for (a, b) in fit.coefficients.iter().zip(want) {
            assert!((a - b).abs() < 2e-7, "{:?}", fit.coefficients);
        }
        assert!((fit.rms / 1.9773e-6 - 1.0).abs() < 1e-3, "{}", fit.rms);
        assert!((fit.condition / 1.7903e3 - 1.0).abs() < 1e-3, "{}", fit.condition);
    }

    #[test]
    fn bad_shapes_are_refused() {
        let s = gauss_samples(10, |x| x * x);
        assert_eq!(PolyFit::new(&s, 0.0), Err(FitError::ZeroTip { tip: 0.0 }));
        assert!(matches!(PolyFit::new(&s[..3], 1.0), Err(FitError::TooFewSamples { count: 3 })));
        assert_eq!(PolyFit::new(&[(1.5, 1.0, 1.0); 5], 1.0), Err(FitError::BadSample));
    }
}
