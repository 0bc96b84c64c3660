//! A rotor's constant-coefficient system in multiblade coordinates, where
//! it falls apart into one block per blade harmonic (docs/rotor.md,
//! "Multiblade coordinates").
//!
//! With ψ_k = 2π k/N the azimuth of blade k (from 0), the blades'
//! coordinates are combined by the real orthogonal N × N matrix T of the
//! blades' harmonics (Coleman's transformation at t = 0):
//!
//! ```text
//! q_k = Σ_m T[k][m] Q_m,   T[k][0] = 1/√N,
//! T[k][2h−1] = √(2/N) cos(h ψ_k),   T[k][2h] = √(2/N) sin(h ψ_k)   (1 ≤ h < N/2),
//! T[k][N−1] = (−1)^k/√N   (N even),
//! ```
//!
//! the hub's coordinates kept, so q = S Q with S = (T ⊗ I_nb) ⊕ I_h, and
//! the blade rows alike, λ = U Λ with U = (T ⊗ I_lb) ⊕ I (the rotor's own
//! rows kept). The system becomes
//!
//! ```text
//! Sᵀ Ã S Q̈ + Sᵀ B̃ S Q̇ + Sᵀ C̃ S Q + Sᵀ R1ᵀ U Λ = Sᵀ f̃,   Uᵀ R1 S Q + Uᵀ R2 S Q̇ = Uᵀ r,
//! ```
//!
//! the same pencil of Eq. (28) under an orthogonal change of variables:
//! the same eigenvalues, each eigenvector mapped by S and U. Identical
//! blades on an isotropic hub make it block-diagonal by harmonic: a
//! blade family the hub does not reach is N copies of the blade's block,
//! and the hub joins only the harmonics it couples to (a translation the
//! first cyclic pair, a teeter the differential), so the 22 coordinates of
//! four lag blades and a translating hub become blocks of 5, 5 and 12.
//! [`crate::modal::blocks`] finds those blocks from the exact zeros of the
//! matrices, so each entry whose computed sum is within the rounding of
//! its own terms, |x| ≤ γ Σ|tᵢ|, is set to 0: a perturbation no larger
//! than the transformation's own rounding.

use crate::constraints::System;
use faer::Mat;

/// Where the blades' coordinates and rows lie in a rotor's system.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Layout {
    /// N, the blades.
    pub blades: usize,
    /// Coordinates per blade, the blades' first, blade by blade.
    pub nb: usize,
    /// Rows per blade, the blades' first, blade by blade.
    pub lb: usize,
}

/// T of the module docs, row-major: `t[k * n + m]`.
pub(crate) fn harmonics(n: usize) -> Vec<f64> {
    let mut t = vec![0.0; n * n];
    let (c0, c1) = (1.0 / (n as f64).sqrt(), (2.0 / n as f64).sqrt());
    for k in 0..n {
        t[k * n] = c0;
        for h in 1..n.div_ceil(2) {
            // The angle h·k reduced mod N first, so that equal azimuths give
            // equal values.
            let psi = 2.0 * std::f64::consts::PI * ((h * k) % n) as f64 / n as f64;
            let (s, c) = psi.sin_cos();
            // cos and sin that vanish (ψ a multiple of π/2) exactly 0, not
            // the rounding of π: every other value is at least sin(2π/N).
            let exact = |v: f64| if v.abs() < 1e-12 { 0.0 } else { v };
            t[k * n + 2 * h - 1] = c1 * exact(c);
            t[k * n + 2 * h] = c1 * exact(s);
        }
        if n.is_multiple_of(2) {
            t[k * n + n - 1] = if k % 2 == 0 { c0 } else { -c0 };
        }
    }
    t
}

/// The factor of γ in the test for a zero (module docs): the rounding of
/// a sum of at most 2N + 2 products, with room.
fn zero_factor(blades: usize) -> f64 {
    4.0 * (2 * blades + 2) as f64 * f64::EPSILON
}

/// Whether M's blade-by-blade part (its first N·gl rows and N·gr columns)
/// is I_N ⊗ D: every blade's own block bit for bit the first blade's, and
/// no block joining two blades. Its image Lᵀ M R is then I_N ⊗ D exactly
/// (TᵀT = I), which [`mix`] writes without the sums.
fn blade_diagonal(m: &Mat<f64>, blades: usize, gl: usize, gr: usize) -> bool {
    (0..blades).all(|l| {
        (0..gr).all(|j| {
            let col = m.col_as_slice(l * gr + j);
            (0..blades).all(|k| {
                let block = &col[k * gl..(k + 1) * gl];
                if k == l {
                    block == &m.col_as_slice(j)[..gl]
                } else {
                    block.iter().all(|&v| v == 0.0)
                }
            })
        })
    })
}

/// `out = Lᵀ M R` with L = (T ⊗ I_gl) ⊕ I over M's rows (gl = 0: L = I) and
/// R = (T ⊗ I_gr) ⊕ I over its columns, each entry within the rounding of
/// its terms set to 0. Column by column (faer's storage). Where the
/// blades' part is I_N ⊗ D ([`blade_diagonal`]) that part is I_N ⊗ D,
/// exactly: each harmonic's block is then the blade's own, bit for bit, and
/// equal blocks share one solve (`modal::damped`'s twins).
fn mix(m: &Mat<f64>, t: &[f64], blades: usize, gl: usize, gr: usize) -> Mat<f64> {
    let (rows, cols) = (m.nrows(), m.ncols());
    let n = blades;
    let kron = blade_diagonal(m, n, gl, gr);
    // The rows of a blade column that the right product must give: all,
    // or only the hub's when the blades' part is I ⊗ D.
    let from = if kron { n * gl } else { 0 };
    // Right: column (h, j) of M R is Σ_k T[k][h] · column (k, j) of M; |M| |R| beside it.
    let mut mr = Mat::<f64>::zeros(rows, cols);
    let mut ar = Mat::<f64>::zeros(rows, cols);
    for c in n * gr..cols {
        let src = m.col_as_slice(c);
        mr.col_as_slice_mut(c).copy_from_slice(src);
        ar.col_as_slice_mut(c).iter_mut().zip(src).for_each(|(a, v)| *a = v.abs());
    }
    for j in 0..gr {
        for h in 0..n {
            let c = h * gr + j;
            for k in 0..n {
                let w = t[k * n + h];
                if w == 0.0 {
                    continue;
                }
                let src = &m.col_as_slice(k * gr + j)[from..];
                for (o, v) in mr.col_as_slice_mut(c)[from..].iter_mut().zip(src) {
                    *o += v * w;
                }
                for (o, v) in ar.col_as_slice_mut(c)[from..].iter_mut().zip(src) {
                    *o += (v * w).abs();
                }
            }
        }
    }
    // Left: entry (h, i) of each column is Σ_k T[k][h] · entry (k, i).
    let mut out = Mat::<f64>::zeros(rows, cols);
    let tol = zero_factor(n);
    let mut abs = vec![0.0; rows];
    for c in 0..cols {
        let (x, xa) = (mr.col_as_slice(c), ar.col_as_slice(c));
        let o = out.col_as_slice_mut(c);
        o[n * gl..].copy_from_slice(&x[n * gl..]);
        abs.copy_from_slice(xa);
        abs[..n * gl].fill(0.0);
        if kron && c < n * gr {
            // I ⊗ D: column (h, j) holds D's column j in harmonic h's rows.
            let (h, j) = (c / gr, c % gr);
            o[h * gl..(h + 1) * gl].copy_from_slice(&m.col_as_slice(j)[..gl]);
        } else {
            for h in 0..n {
                for k in 0..n {
                    let w = t[k * n + h];
                    if w == 0.0 {
                        continue;
                    }
                    for i in 0..gl {
                        o[h * gl + i] += w * x[k * gl + i];
                        abs[h * gl + i] += w.abs() * xa[k * gl + i];
                    }
                }
            }
        }
        for (v, a) in o.iter_mut().zip(&abs) {
            if v.abs() <= tol * a {
                *v = 0.0;
            }
        }
    }
    out
}

/// `v` mapped as a column (`transpose`: Tᵀ, into multiblade coordinates;
/// otherwise T, back), over groups of `g` entries per blade.
fn mix_vec<T>(v: &[T], t: &[f64], blades: usize, g: usize, transpose: bool) -> Vec<T>
where
    T: Copy + std::ops::Mul<f64, Output = T> + std::ops::AddAssign + Default,
{
    let n = blades;
    let mut out = v.to_vec();
    for x in out.iter_mut().take(n * g) {
        *x = T::default();
    }
    for k in 0..n {
        for h in 0..n {
            let w = if transpose { t[k * n + h] } else { t[h * n + k] };
            for j in 0..g {
                // transpose: out[(h, j)] += T[k][h] v[(k, j)]; else out[(h, j)] += T[h][k] v[(k, j)].
                let x = v[k * g + j];
                out[h * g + j] += x * w;
            }
        }
    }
    out
}

/// The system in multiblade coordinates (module docs), or None where the
/// transformation does not apply: springs kept out of C̃ (each a blade's
/// own rank-one term, which the harmonics would spread over every block).
pub(crate) fn transform(sys: &System, lay: Layout) -> Option<(System, Vec<f64>)> {
    if !sys.stiff.is_empty() || lay.blades < 2 || sys.n() < lay.blades * lay.nb || sys.n_lambda() < lay.blades * lay.lb {
        return None;
    }
    let t = harmonics(lay.blades);
    let (n, nb, lb) = (lay.blades, lay.nb, lay.lb);
    let out = System {
        a: mix(&sys.a, &t, n, nb, nb),
        b: mix(&sys.b, &t, n, nb, nb),
        c: mix(&sys.c, &t, n, nb, nb),
        r1: mix(&sys.r1, &t, n, lb, nb),
        r2: mix(&sys.r2, &t, n, lb, nb),
        f: mix_vec(&sys.f, &t, n, nb, true),
        r: mix_vec(&sys.r, &t, n, lb, true),
        row_condition: sys.row_condition.clone(),
        row_divisor: sys.row_divisor.clone(),
        omega: sys.omega,
        warnings: sys.warnings.clone(),
        negative_rates: sys.negative_rates.clone(),
        stiff: Vec::new(),
    };
    Some((out, t))
}

/// An eigenvector's q and λ in multiblade coordinates mapped back to the
/// blades' (q = S Q, λ = U Λ).
pub(crate) fn back(q: &[faer::c64], l: &[faer::c64], t: &[f64], lay: Layout) -> (Vec<faer::c64>, Vec<faer::c64>) {
    (mix_vec(q, t, lay.blades, lay.nb, false), mix_vec(l, t, lay.blades, lay.lb, false))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_harmonics_are_orthogonal() {
        for n in 2..=7 {
            let t = harmonics(n);
            for a in 0..n {
                for b in 0..n {
                    let dot: f64 = (0..n).map(|k| t[k * n + a] * t[k * n + b]).sum();
                    let want = if a == b { 1.0 } else { 0.0 };
                    assert!((dot - want).abs() < 1e-15, "N = {n}, columns {a}, {b}: {dot}");
                }
            }
        }
    }

    #[test]
    fn a_vector_maps_there_and_back() {
        let t = harmonics(3);
        let v: Vec<f64> = (0..8).map(|i| (i as f64 * 0.7).sin()).collect();
        let there = mix_vec(&v, &t, 3, 2, true);
        let again = mix_vec(&there, &t, 3, 2, false);
        for (a, b) in v.iter().zip(&again) {
            assert!((a - b).abs() < 1e-15);
        }
        // The hub's entries after the blades' stay.
        assert_eq!(there[6..], v[6..]);
    }
}
