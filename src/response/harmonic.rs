//! Steady harmonic response of the constrained blade: per forcing
//! frequency ω, the augmented system of Eq. (7) with X(t) = Re(X̂ e^{iωt}):
//!
//! ```text
//! | −ω²Ã + iωB̃ + C̃   (R1 + iωR2)ᵀ | |q̂|   |f̂|
//! | R1 + iωR2              0       | |λ̂| = |r̂|
//! ```
//!
//! (iωE + F)X = G of the paper, with the q̇ block eliminated. f̂ and r̂ are
//! the complex amplitudes of f̃(t) and r(t) at ω, taken by a discrete
//! Fourier transform of the [`Forcing`] over one period: exact for loads
//! written as `F0*cos(omega*t)` or `F0*sin(omega*t)` (and for any sum of
//! harmonics below half the sample count). A load that is not periodic at
//! ω is detected (its samples are not reproduced by the transform) and
//! refused, never silently projected. ω = 0 is the static response:
//! C̃ q = f̃ − R1ᵀλ, R1 q = r, at t = 0.
//!
//! The periodic response to loads periodic in Ωt (the rotor speed) is the
//! same solve at ω = kΩ for each harmonic k (Sec. II.D: "periodic response
//! in terms of a series of harmonic functions").

use super::forcing::Forcing;
use crate::constraints::System;
use faer::c64;
use nalgebra::{Complex, DMatrix, DVector};

type C = Complex<f64>;

/// Complex amplitudes (f̂, r̂) of one harmonic.
pub type Amplitudes = (Vec<C>, Vec<C>);

/// The response at one frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct Harmonic {
    /// The forcing frequency ω (rad/s).
    pub omega: f64,
    /// The harmonic number k (ω = kΩ) of a periodic response; None for a
    /// frequency response.
    pub k: Option<usize>,
    /// q̂: q(t) = Re(q̂ e^{iωt}) (for ω = 0, the static q).
    pub q: Vec<c64>,
    /// λ̂, the reactions' amplitudes.
    pub lambda: Vec<c64>,
}

/// Why a harmonic solve failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HarmonicError {
    /// The matrix is singular at ω: an undamped natural frequency (or, at
    /// ω = 0, a mechanism with a static load).
    #[error("the response is unbounded at ω = {omega} rad/s: it is a natural frequency of the undamped blade (or, at ω = 0, a free motion that a static load drives)")]
    Resonance { omega: f64 },
    /// The loads are not periodic at ω.
    #[error("the loads or right-hand sides are not harmonic at ω = {omega} rad/s (the one-period Fourier transform leaves {residual:.1e} of their size): write them as functions of `omega*t`, or use `simulate`")]
    NotHarmonic { omega: f64, residual: f64 },
    /// A load is not finite at some sample.
    #[error("a load or right-hand side is not finite at t = {t} s")]
    NonFinite { t: f64 },
}

/// Complex amplitudes (f̂, r̂) of the forcing at ω over one period of
/// `period` with M samples: harmonic `k` of the period (k = 0 the mean).
/// Also returns the residual of reproducing the samples from harmonics
/// 0..=k_max, relative to the largest sample.
pub fn fourier(
    forcing: &Forcing,
    period: f64,
    forcing_omega: f64,
    ks: &[usize],
    k_max: usize,
    m: usize,
) -> Result<(Vec<Amplitudes>, f64), HarmonicError> {
    let (n, nl) = forcing.sizes();
    let mut samples = Vec::with_capacity(m);
    let (mut f, mut r) = (vec![0.0; n], vec![0.0; nl]);
    for j in 0..m {
        let t = period * j as f64 / m as f64;
        forcing.eval(t, forcing_omega, &mut f, &mut r);
        if f.iter().chain(&r).any(|v| !v.is_finite()) {
            return Err(HarmonicError::NonFinite { t });
        }
        samples.push((f.clone(), r.clone()));
    }
    let coef = |k: usize| -> Amplitudes {
        let scale = if k == 0 { 1.0 / m as f64 } else { 2.0 / m as f64 };
        let (mut gf, mut gr) = (vec![C::new(0.0, 0.0); n], vec![C::new(0.0, 0.0); nl]);
        for (j, (f, r)) in samples.iter().enumerate() {
            let th = -2.0 * std::f64::consts::PI * (k * j) as f64 / m as f64;
            let e = C::new(th.cos(), th.sin()) * scale;
            for (g, v) in gf.iter_mut().zip(f) {
                *g += e * *v;
            }
            for (g, v) in gr.iter_mut().zip(r) {
                *g += e * *v;
            }
        }
        (gf, gr)
    };
    let all: Vec<Amplitudes> = (0..=k_max).map(coef).collect();
    // Reproduce the samples from harmonics 0..=k_max.
    let (mut worst, mut size) = (0.0f64, 0.0f64);
    for (j, (f, r)) in samples.iter().enumerate() {
        for (i, v) in f.iter().chain(r).enumerate() {
            let mut rec = 0.0;
            for (k, (gf, gr)) in all.iter().enumerate() {
                let g = if i < n { gf[i] } else { gr[i - n] };
                let th = 2.0 * std::f64::consts::PI * (k * j) as f64 / m as f64;
                rec += (g * C::new(th.cos(), th.sin())).re;
            }
            worst = worst.max((rec - v).abs());
            size = size.max(v.abs());
        }
    }
    let residual = if size > 0.0 { worst / size } else { 0.0 };
    Ok((ks.iter().map(|&k| all[k].clone()).collect(), residual))
}

/// Solve the harmonic system of `sys` (stiff springs folded in) at ω for
/// amplitudes (f̂, r̂).
pub fn solve(sys: &System, omega: f64, gf: &[C], gr: &[C]) -> Result<(Vec<c64>, Vec<c64>), HarmonicError> {
    let folded;
    let sys = if sys.stiff.is_empty() {
        sys
    } else {
        folded = sys.folded();
        &folded
    };
    let (n, nl) = (sys.n(), sys.n_lambda());
    let iw = C::new(0.0, omega);
    let mut k = DMatrix::<C>::zeros(n + nl, n + nl);
    for i in 0..n {
        for j in 0..n {
            k[(i, j)] = C::new(sys.c[(i, j)] - omega * omega * sys.a[(i, j)], omega * sys.b[(i, j)]);
        }
    }
    let s_scale =
        (0..n).map(|i| k[(i, i)].norm()).fold(0.0, f64::max).max((0..n).map(|i| sys.c[(i, i)].abs()).fold(0.0, f64::max)).max(1e-300);
    let mut rhs = DVector::<C>::zeros(n + nl);
    for i in 0..n {
        rhs[i] = gf[i];
    }
    let mut tau = vec![1.0; nl];
    for r in 0..nl {
        let g: Vec<C> = (0..n).map(|j| C::new(sys.r1[(r, j)], 0.0) + iw * sys.r2[(r, j)]).collect();
        let norm = g.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt().max(1e-300);
        let sigma = s_scale / norm;
        tau[r] = sigma;
        for j in 0..n {
            k[(n + r, j)] = g[j] * sigma;
            k[(j, n + r)] = g[j] * sigma;
        }
        rhs[n + r] = gr[r] * sigma;
    }
    let lu = k.lu();
    let u = lu.u();
    let pivot_min = (0..n + nl).map(|i| u[(i, i)].norm()).fold(f64::INFINITY, f64::min);
    if pivot_min.is_nan() || pivot_min <= 1e-12 * s_scale {
        return Err(HarmonicError::Resonance { omega });
    }
    let x = lu.solve(&rhs).ok_or(HarmonicError::Resonance { omega })?;
    let q = (0..n).map(|i| c64::new(x[i].re, x[i].im)).collect();
    let lambda = (0..nl).map(|r| c64::new(x[n + r].re * tau[r], x[n + r].im * tau[r])).collect();
    Ok((q, lambda))
}

/// Samples per period for a frequency response (harmonic 1 and the mean
/// are exact with any M ≥ 3; 8 also detects a second or third harmonic).
pub const FRF_SAMPLES: usize = 8;

/// The frequency response at each ω of `omegas` (rad/s, ≥ 0).
pub fn frequency_response(sys: &System, forcing: &Forcing, omegas: &[f64]) -> Result<Vec<Harmonic>, HarmonicError> {
    omegas
        .iter()
        .map(|&w| {
            let (gf, gr) = if w == 0.0 {
                let (n, nl) = forcing.sizes();
                let (mut f, mut r) = (vec![0.0; n], vec![0.0; nl]);
                forcing.eval(0.0, 0.0, &mut f, &mut r);
                if f.iter().chain(&r).any(|v| !v.is_finite()) {
                    return Err(HarmonicError::NonFinite { t: 0.0 });
                }
                (f.iter().map(|&v| C::new(v, 0.0)).collect(), r.iter().map(|&v| C::new(v, 0.0)).collect())
            } else {
                let period = 2.0 * std::f64::consts::PI / w;
                let (mut g, residual) = fourier(forcing, period, w, &[1], 1, FRF_SAMPLES)?;
                if residual > 1e-9 {
                    return Err(HarmonicError::NotHarmonic { omega: w, residual });
                }
                g.pop().expect("one harmonic asked")
            };
            let (q, lambda) = solve(sys, w, &gf, &gr)?;
            Ok(Harmonic { omega: w, k: None, q, lambda })
        })
        .collect()
}

/// The periodic response to loads periodic in Ωt (`rotor`, rad/s > 0),
/// harmonics `ks` (0 the mean, static). Also returns the part of the loads
/// above the largest harmonic asked, relative to their size (0 when the
/// harmonics asked reproduce them).
pub fn periodic_response(sys: &System, forcing: &Forcing, rotor: f64, ks: &[usize]) -> Result<(Vec<Harmonic>, f64), HarmonicError> {
    let k_max = ks.iter().copied().max().unwrap_or(0);
    let m = (4 * (k_max + 1)).max(64);
    let period = 2.0 * std::f64::consts::PI / rotor;
    let (g, residual) = fourier(forcing, period, rotor, ks, k_max, m)?;
    let out = ks
        .iter()
        .zip(g)
        .map(|(&k, (gf, gr))| {
            let w = k as f64 * rotor;
            let (q, lambda) = solve(sys, w, &gf, &gr)?;
            Ok(Harmonic { omega: w, k: Some(k), q, lambda })
        })
        .collect::<Result<Vec<_>, HarmonicError>>()?;
    Ok((out, residual))
}
