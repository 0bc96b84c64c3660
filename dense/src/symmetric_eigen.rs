//! Symmetric eigenproblem S v = μ v for small dense matrices, eigenvalues
//! ascending, on reusable buffers: [`SymmetricEigen`].
//!
//! It calls nalgebra's `SymmetricEigen` (Householder tridiagonalisation,
//! then implicit symmetric QR with Wilkinson shifts) rather than a
//! hand-written kernel. The hand-written EISPACK `tred2`/`tql2` pair that
//! this module held before was measured against nalgebra and faer at the
//! sizes auxblade solves (`cargo bench -p auxblade-dense --bench kernels`,
//! docs/performance.md): with eigenvectors, which every mode description
//! and every sweep needs, it was only 1.06× faster than nalgebra at n = 12
//! and slower at n = 24 (0.89×) and n = 40 (0.67×); eigenvalues alone, it
//! was 1.36–1.51× faster. Below the 1.5× that justifies keeping a
//! hand-written kernel, so the library does the work.
//!
//! Orders 2 to 10 (a blade block's at a few coordinates per series: 8 for
//! the flap–torsion block of a δ3 sweep) use nalgebra's fixed-size
//! matrices, the same algorithm on stack arrays, which gives the same bits
//! (tested) without allocation: with vectors 5–11 % faster than the
//! dynamic matrices at n = 4, 6, 8 and 10 in one criterion run (19 % at
//! n = 8 in another), and 8 % fewer instructions per undamped δ3 sweep
//! point (docs/performance.md). At n = 11 and 12 the fixed size was
//! slower (the matrices are moved by value), so larger orders stay
//! dynamic.
//!
//! nalgebra returns the eigenvalues unordered; [`SymmetricEigen::solve`]
//! sorts them (and the vectors with them) ascending. Above order 10 each
//! call allocates nalgebra's matrices (a few small blocks); the buffers of
//! this type are reused.

/// The iteration did not converge, or the matrix has a non-finite entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NoConvergence;

impl std::fmt::Display for NoConvergence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("the symmetric eigen iteration did not converge")
    }
}

impl std::error::Error for NoConvergence {}

/// Eigenvalues (ascending) and unit eigenvectors of the last solve.
#[derive(Debug, Clone, Default)]
pub struct SymmetricEigen {
    n: usize,
    values: Vec<f64>,
    /// Eigenvector j is `vectors[j * n..(j + 1) * n]`.
    vectors: Vec<f64>,
    order: Vec<usize>,
    raw: Vec<f64>,
    raw_vectors: Vec<f64>,
}

impl SymmetricEigen {
    pub fn new() -> SymmetricEigen {
        SymmetricEigen::default()
    }

    /// Eigenvalues, ascending, of the symmetric n×n matrix `a` (row-major;
    /// only its lower triangle is read), and with `vectors` the eigenvectors
    /// ([`SymmetricEigen::vector`]).
    pub fn solve(&mut self, n: usize, a: &[f64], vectors: bool) -> Result<&[f64], NoConvergence> {
        let a = &a[..n * n];
        if a.iter().any(|v| !v.is_finite()) {
            return Err(NoConvergence);
        }
        self.n = n;
        self.raw.clear();
        self.raw_vectors.clear();
        // Fixed-size matrices for the orders a blade block takes (the same
        // algorithm and the same bits, without the dynamic matrices'
        // allocation and bounds arithmetic); any other order dynamically.
        macro_rules! fixed {
            ($($k:literal)*) => {
                match n {
                    $($k => self.decompose::<nalgebra::Const<$k>>(nalgebra::Const::<$k>, a, vectors)?,)*
                    _ => self.decompose::<nalgebra::Dyn>(nalgebra::Dyn(n), a, vectors)?,
                }
            };
        }
        fixed!(2 3 4 5 6 7 8 9 10);
        self.order.clear();
        self.order.extend(0..n);
        let raw = &self.raw;
        self.order.sort_by(|&x, &y| raw[x].total_cmp(&raw[y]));
        self.values.clear();
        self.values.extend(self.order.iter().map(|&k| raw[k]));
        self.vectors.clear();
        if vectors {
            self.vectors.reserve(n * n);
            for &k in &self.order {
                self.vectors.extend_from_slice(&self.raw_vectors[k * n..(k + 1) * n]);
            }
        }
        Ok(&self.values)
    }

    /// nalgebra's decomposition at dimension `d` (n = d.value()) into `raw`
    /// and, with `vectors`, `raw_vectors` (column-major).
    fn decompose<D>(&mut self, d: D, a: &[f64], vectors: bool) -> Result<(), NoConvergence>
    where
        nalgebra::DefaultAllocator: nalgebra::allocator::Allocator<D, D>
            + nalgebra::allocator::Allocator<D>
            + nalgebra::allocator::Allocator<nalgebra::DimDiff<D, nalgebra::U1>>,
        D: nalgebra::DimSub<nalgebra::U1>,
    {
        let n = d.value();
        // Column-major from the lower triangle: entry (i, j), i ≥ j, is a[i n + j].
        let m = nalgebra::OMatrix::<f64, D, D>::from_fn_generic(d, d, |i, j| if i >= j { a[i * n + j] } else { a[j * n + i] });
        if vectors {
            let e = nalgebra::SymmetricEigen::try_new(m, f64::EPSILON, 30 * n.max(10)).ok_or(NoConvergence)?;
            self.raw.extend_from_slice(e.eigenvalues.as_slice());
            self.raw_vectors.extend_from_slice(e.eigenvectors.as_slice());
        } else {
            self.raw.extend_from_slice(m.symmetric_eigenvalues().as_slice());
        }
        Ok(())
    }

    /// The eigenvalues of the last [`SymmetricEigen::solve`], ascending.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Eigenvector `j` (unit 2-norm) of the last [`SymmetricEigen::solve`]
    /// with `vectors`.
    pub fn vector(&self, j: usize) -> &[f64] {
        &self.vectors[j * self.n..(j + 1) * self.n]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::{Mat, Side};

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
    }

    fn random_symmetric(n: usize, seed: &mut u64) -> Mat<f64> {
        let m = Mat::<f64>::from_fn(n, n, |_, _| lcg(seed));
        Mat::from_fn(n, n, |i, j| m[(i, j)] + m[(j, i)])
    }

    /// Eigenvalues and the eigenvector matrix V (row-major, columns = vectors).
    fn solve(s: &Mat<f64>, vectors: bool) -> (Vec<f64>, Vec<f64>) {
        let n = s.nrows();
        let a: Vec<f64> = (0..n * n).map(|k| s[(k / n, k % n)]).collect();
        let mut ws = SymmetricEigen::new();
        let d = ws.solve(n, &a, vectors).unwrap().to_vec();
        let v = if vectors { (0..n * n).map(|k| ws.vector(k % n)[k / n]).collect() } else { Vec::new() };
        (d, v)
    }

    #[test]
    fn eigenvalues_match_faer_on_random_symmetric_matrices() {
        let mut seed = 7;
        for n in [1usize, 2, 3, 7, 12, 25, 40] {
            let s = random_symmetric(n, &mut seed);
            let want = s.self_adjoint_eigenvalues(Side::Lower).unwrap();
            for vectors in [false, true] {
                let (d, _) = solve(&s, vectors);
                for i in 0..n {
                    assert!((d[i] - want[i]).abs() <= 1e-12 * (1.0 + want[i].abs()), "n={n} i={i}: {} vs {}", d[i], want[i]);
                }
                assert!(d.windows(2).all(|w| w[0] <= w[1]), "n={n}: not ascending");
            }
        }
    }

    #[test]
    fn fixed_size_orders_give_the_bits_of_the_dynamic_solve() {
        // The orders 2..=10 go through nalgebra's fixed-size matrices; the
        // same algorithm on the same entries must give the same bits.
        let mut seed = 5;
        for n in 2usize..=12 {
            let s = random_symmetric(n, &mut seed);
            let a: Vec<f64> = (0..n * n).map(|k| s[(k / n, k % n)]).collect();
            for vectors in [false, true] {
                let mut fixed = SymmetricEigen::new();
                fixed.solve(n, &a, vectors).unwrap();
                let mut dynamic = SymmetricEigen::new();
                dynamic.decompose::<nalgebra::Dyn>(nalgebra::Dyn(n), &a, vectors).unwrap();
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&fixed.raw), bits(&dynamic.raw), "n={n} vectors={vectors}: eigenvalues");
                assert_eq!(bits(&fixed.raw_vectors), bits(&dynamic.raw_vectors), "n={n}: eigenvectors");
                assert_eq!(fixed.raw_vectors.len(), if vectors { n * n } else { 0 });
            }
        }
    }

    #[test]
    fn eigenpairs_satisfy_the_defining_identities() {
        // S V = V Λ, VᵀV = I and S = V Λ Vᵀ (reconstruction).
        let mut seed = 19;
        for n in [2usize, 5, 12, 24, 40] {
            let s = random_symmetric(n, &mut seed);
            let (d, v) = solve(&s, true);
            let vm = Mat::<f64>::from_fn(n, n, |i, j| v[i * n + j]);
            let lam = Mat::<f64>::from_fn(n, n, |i, j| if i == j { d[i] } else { 0.0 });
            let scale = s.norm_l2();
            let av = &s * &vm - &vm * &lam;
            assert!(av.norm_l2() <= 1e-13 * scale * n as f64, "n={n}: ‖SV − VΛ‖ = {:e}", av.norm_l2());
            let orth = vm.transpose() * &vm - Mat::<f64>::identity(n, n);
            assert!(orth.norm_l2() <= 1e-13 * n as f64, "n={n}: ‖VᵀV − I‖ = {:e}", orth.norm_l2());
            let rec = &vm * &lam * vm.transpose() - &s;
            assert!(rec.norm_l2() <= 1e-13 * scale * n as f64, "n={n}: ‖VΛVᵀ − S‖ = {:e}", rec.norm_l2());
        }
    }

    #[test]
    fn non_finite_input_is_an_error() {
        let mut ws = SymmetricEigen::new();
        assert_eq!(ws.solve(2, &[1.0, f64::NAN, f64::NAN, 1.0], true), Err(NoConvergence));
    }

    #[test]
    fn known_spectra() {
        // Diagonal: itself, ascending. The 1-D Laplacian tridiag(-1, 2, -1):
        // μ_k = 2 − 2 cos(kπ/(n+1)).
        let n = 9;
        let diag = Mat::<f64>::from_fn(n, n, |i, j| if i == j { (n - i) as f64 } else { 0.0 });
        let (d, _) = solve(&diag, true);
        for (i, di) in d.iter().enumerate() {
            assert_eq!(*di, (i + 1) as f64);
        }
        let lap = Mat::<f64>::from_fn(n, n, |i, j| match i.abs_diff(j) {
            0 => 2.0,
            1 => -1.0,
            _ => 0.0,
        });
        let (d, _) = solve(&lap, false);
        for (k, dk) in d.iter().enumerate() {
            let want = 2.0 - 2.0 * (((k + 1) as f64) * std::f64::consts::PI / (n + 1) as f64).cos();
            assert!((dk - want).abs() < 1e-14, "k={k}: {dk} vs {want}");
        }
    }
}
