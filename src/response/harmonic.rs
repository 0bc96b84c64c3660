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
    /// The loads are not one harmonic at ω (plus a constant).
    #[error("the loads or right-hand sides are not a single harmonic at ω = {omega} rad/s ({residual:.1e} of their size is at other frequencies): a frequency response needs loads in cos(omega*t) and sin(omega*t) only; loads periodic in Omega*t take a periodic response (harmonics of the rotor speed), and any loads a time response")]
    NotHarmonic { omega: f64, residual: f64 },
    /// The loads hold harmonics the samples cannot resolve: their
    /// amplitudes would alias onto the harmonics asked.
    #[error("the loads hold harmonics of Ωt at or above {resolved} (the {samples} samples per period resolve fewer; {residual:.1e} of their size folds onto the harmonics asked): ask for harmonics up to the loads' highest, or use `simulate`")]
    Aliased { resolved: usize, samples: usize, residual: f64 },
    /// A load is not finite at some sample.
    #[error("a load or right-hand side is not finite at t = {t} s")]
    NonFinite { t: f64 },
}

/// The forcing f̃(t), r(t) at `t` as one vector (f̃ then r), or the time at
/// which it is not finite.
fn sample(forcing: &Forcing, t: f64, forcing_omega: f64, f: &mut [f64], r: &mut [f64]) -> Result<Vec<f64>, HarmonicError> {
    forcing.eval(t, forcing_omega, f, r);
    if f.iter().chain(r.iter()).any(|v| !v.is_finite()) {
        return Err(HarmonicError::NonFinite { t });
    }
    Ok(f.iter().chain(r.iter()).copied().collect())
}

/// Complex amplitudes (f̂, r̂) of the forcing over one period `period`,
/// from `m` uniform samples: harmonic k of the period for each k of `ks`
/// (k = 0 the mean). Returns them with two relative residuals, each the
/// largest difference against the largest sample:
///
/// - **above**: the samples reproduced from harmonics 0..=k_max only, i.e.
///   what harmonics above k_max carry;
/// - **aliased**: the forcing at `m` further times between the samples
///   (offset by the golden fraction of a sample step) reproduced from every
///   harmonic the samples resolve (k < m/2). Content at or above m/2
///   folds onto lower harmonics on the sample grid and is invisible there;
///   between the samples it is not. A nonzero value means the amplitudes
///   are wrong, not merely truncated.
pub fn fourier(
    forcing: &Forcing,
    period: f64,
    forcing_omega: f64,
    ks: &[usize],
    k_max: usize,
    m: usize,
) -> Result<(Vec<Amplitudes>, f64, f64), HarmonicError> {
    let (n, nl) = forcing.sizes();
    let (mut f, mut r) = (vec![0.0; n], vec![0.0; nl]);
    let samples =
        (0..m).map(|j| sample(forcing, period * j as f64 / m as f64, forcing_omega, &mut f, &mut r)).collect::<Result<Vec<_>, _>>()?;
    let width = n + nl;
    let k_res = (m - 1) / 2; // harmonics the grid resolves
    let coef = |k: usize| -> Vec<C> {
        let scale = if k == 0 { 1.0 / m as f64 } else { 2.0 / m as f64 };
        let mut g = vec![C::new(0.0, 0.0); width];
        for (j, s) in samples.iter().enumerate() {
            let th = -2.0 * std::f64::consts::PI * (k * j) as f64 / m as f64;
            let e = C::new(th.cos(), th.sin()) * scale;
            for (gi, v) in g.iter_mut().zip(s) {
                *gi += e * *v;
            }
        }
        g
    };
    let all: Vec<Vec<C>> = (0..=k_res.max(k_max)).map(coef).collect();
    let rebuild = |t: f64, upto: usize, i: usize| -> f64 {
        (0..=upto).map(|k| (all[k][i] * C::new(0.0, 2.0 * std::f64::consts::PI * k as f64 * t / period).exp()).re).sum()
    };
    let size = samples.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
    let rel = |d: f64| if size > 0.0 { d / size } else { d };
    let mut above = 0.0f64;
    for (j, s) in samples.iter().enumerate() {
        let t = period * j as f64 / m as f64;
        for (i, v) in s.iter().enumerate() {
            above = above.max((rebuild(t, k_max, i) - v).abs());
        }
    }
    let offset = 0.5 * (5f64.sqrt() - 1.0);
    let mut aliased = 0.0f64;
    for j in 0..m {
        let t = period * (j as f64 + offset) / m as f64;
        let s = sample(forcing, t, forcing_omega, &mut f, &mut r)?;
        for (i, v) in s.iter().enumerate() {
            aliased = aliased.max((rebuild(t, k_res, i) - v).abs());
        }
    }
    let split = |g: &Vec<C>| (g[..n].to_vec(), g[n..].to_vec());
    Ok((ks.iter().map(|&k| split(&all[k])).collect(), rel(above), rel(aliased)))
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

/// Samples per period for a frequency response: harmonic 1 and the mean
/// are exact with any M ≥ 3; anything else is detected between the samples
/// ([`fourier`]).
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
                let (mut g, above, aliased) = fourier(forcing, period, w, &[1], 1, FRF_SAMPLES)?;
                // Harmonic 1 and the mean only: anything above, on the
                // grid or between it, is refused.
                let residual = above.max(aliased);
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
    let (g, residual, aliased) = fourier(forcing, period, rotor, ks, k_max, m)?;
    if aliased > 1e-9 {
        return Err(HarmonicError::Aliased { resolved: (m - 1) / 2 + 1, samples: m, residual: aliased });
    }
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

/// `v` with parts below rounding of its column cleared: a component under
/// 1e-12 of |z| is 0, and a value under 1e-13 of the column's largest is 0,
/// so that the phase of an undamped response is 0 or 180° (not ±180° by
/// the sign of a 1e-17 remainder) and a vanishing harmonic reads 0.
pub fn clean(v: &[c64]) -> Vec<c64> {
    let big = v.iter().fold(0.0f64, |m, z| m.max(z.norm()));
    v.iter()
        .map(|z| {
            let n = z.norm();
            if n <= 1e-13 * big {
                return c64::new(0.0, 0.0);
            }
            let keep = |x: f64| if x.abs() <= 1e-12 * n { 0.0 } else { x };
            c64::new(keep(z.re), keep(z.im))
        })
        .collect()
}

/// Relative share below which a mode counts as not driven or not seen by
/// [`excited_modes`].
pub const EXCITED_SHARE: f64 = 1e-6;

/// Which of `modes` the loads of `study` drive and one of `probes` sees,
/// the modes a frequency response can show a resonance of. A mode is
/// driven when its share of the load, |φᵀf̃| at three samples of the loads'
/// time functions, is above [`EXCITED_SHARE`] of the largest among the
/// modes; seen when a probe's reading of φ is, likewise (φ scaled as the
/// solve gives it). A condition driven in time (a prescribed motion)
/// reaches every mode through its multiplier, and then only the probes
/// decide; with no probes, or loads that cannot be evaluated, every mode
/// counts.
pub fn excited_modes(study: &crate::Study, probes: &[crate::response::Probe], modes: &[crate::modal::Mode]) -> Vec<bool> {
    let relative = |v: Vec<f64>| -> Vec<bool> {
        let big = v.iter().copied().fold(0.0f64, f64::max);
        v.iter().map(|&x| big == 0.0 || x > EXCITED_SHARE * big).collect()
    };
    let driven = match Forcing::new(study) {
        Ok(forcing) if forcing.driven_rows().is_empty() => {
            let (n, nl) = forcing.sizes();
            let (mut f, mut r) = (vec![0.0; n], vec![0.0; nl]);
            let samples: Vec<Vec<f64>> = [(0.0, 1.0), (0.31, 1.7), (1.13, 0.9)]
                .iter()
                .map(|&(t, w)| {
                    forcing.eval(t, w, &mut f, &mut r);
                    f.clone()
                })
                .collect();
            relative(
                modes
                    .iter()
                    .map(|m| samples.iter().map(|f| m.q.iter().zip(f).map(|(q, f)| q * f).sum::<c64>().norm()).fold(0.0, f64::max))
                    .collect(),
            )
        }
        _ => vec![true; modes.len()],
    };
    let seen = if probes.is_empty() {
        vec![true; modes.len()]
    } else {
        let per_probe: Vec<Vec<bool>> = probes
            .iter()
            .map(|p| relative(modes.iter().map(|m| p.amplitude(&m.q, m.eigenvalue[0].hypot(m.eigenvalue[1])).norm()).collect()))
            .collect();
        (0..modes.len()).map(|k| per_probe.iter().any(|v| v[k])).collect()
    };
    driven.iter().zip(&seen).map(|(d, s)| *d && *s).collect()
}
