//! Tests of every result against faer and against A x = λ x.

use super::*;
use faer::Mat;

fn lcg(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
}

fn random(n: usize, seed: &mut u64) -> Vec<f64> {
    (0..n * n).map(|_| lcg(seed)).collect()
}

fn frobenius(a: &[f64]) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// An orthogonal matrix (row-major): the product of two random
/// Householder reflectors.
fn orthogonal(n: usize, seed: &mut u64) -> Vec<f64> {
    let mut q: Vec<f64> = (0..n * n).map(|k| if k / n == k % n { 1.0 } else { 0.0 }).collect();
    for _ in 0..2 {
        let u: Vec<f64> = (0..n).map(|_| lcg(seed)).collect();
        let uu: f64 = u.iter().map(|x| x * x).sum();
        // q ← q (I − 2 u uᵀ / uᵀu)
        for i in 0..n {
            let f = 2.0 * (0..n).map(|j| q[i * n + j] * u[j]).sum::<f64>() / uu;
            for j in 0..n {
                q[i * n + j] -= f * u[j];
            }
        }
    }
    q
}

/// Q B Qᵀ.
fn similar(n: usize, q: &[f64], b: &[f64]) -> Vec<f64> {
    let mut qb = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            qb[i * n + j] = (0..n).map(|k| q[i * n + k] * b[k * n + j]).sum();
        }
    }
    let mut a = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            a[i * n + j] = (0..n).map(|k| qb[i * n + k] * q[j * n + k]).sum();
        }
    }
    a
}

/// Pairs every eigenvalue of ours with the nearest unused one of
/// `want` and returns the largest distance.
fn spectrum_distance(wr: &[f64], wi: &[f64], want: &[(f64, f64)]) -> f64 {
    assert_eq!(wr.len(), want.len());
    let mut used = vec![false; want.len()];
    let mut worst: f64 = 0.0;
    for (&re, &im) in wr.iter().zip(wi) {
        let (k, d) = want
            .iter()
            .enumerate()
            .filter(|(k, _)| !used[*k])
            .map(|(k, &(a, b))| (k, (re - a).hypot(im - b)))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap();
        used[k] = true;
        worst = worst.max(d);
    }
    worst
}

fn faer_eigenvalues(n: usize, a: &[f64]) -> Vec<(f64, f64)> {
    let m = Mat::<f64>::from_fn(n, n, |i, j| a[i * n + j]);
    m.eigenvalues().unwrap().iter().map(|c| (c.re, c.im)).collect()
}

/// Conjugate pairs adjacent, positive imaginary part first.
fn assert_pair_layout(wr: &[f64], wi: &[f64]) {
    let mut j = 0;
    while j < wr.len() {
        if wi[j] == 0.0 {
            j += 1;
        } else {
            assert!(wi[j] > 0.0 && wi[j + 1] == -wi[j] && wr[j + 1] == wr[j], "pair at {j}: {wr:?} {wi:?}");
            j += 2;
        }
    }
}

/// max over j of ‖A x − λ x‖ / (‖A‖_F ‖x‖) for every pair from `eigen`.
fn max_residual(ws: &mut SchurWorkspace, n: usize, a: &[f64]) -> f64 {
    let mut h = a.to_vec();
    let (wr, wi) = ws.eigen(n, &mut h).unwrap();
    let (wr, wi) = (wr.to_vec(), wi.to_vec());
    assert_pair_layout(&wr, &wi);
    let norm = frobenius(a).max(f64::MIN_POSITIVE);
    let (mut re, mut im) = (vec![0.0; n], vec![0.0; n]);
    let mut worst: f64 = 0.0;
    for j in 0..n {
        ws.vector(j, &mut re, &mut im);
        let xnorm = re.iter().chain(&im).map(|x| x * x).sum::<f64>().sqrt();
        assert!((xnorm - 1.0).abs() < 1e-12, "vector {j} not normalised: {xnorm}");
        let mut res = 0.0;
        for i in 0..n {
            let ar: f64 = (0..n).map(|k| a[i * n + k] * re[k]).sum();
            let ai: f64 = (0..n).map(|k| a[i * n + k] * im[k]).sum();
            let dr = ar - (wr[j] * re[i] - wi[j] * im[i]);
            let di = ai - (wr[j] * im[i] + wi[j] * re[i]);
            res += dr * dr + di * di;
        }
        worst = worst.max(res.sqrt() / (norm * xnorm));
    }
    worst
}

#[test]
fn eigenvalues_match_faer_on_random_matrices() {
    let mut ws = SchurWorkspace::new(33);
    let mut seed = 11;
    for n in [1usize, 2, 3, 7, 24, 33] {
        for _ in 0..4 {
            let a = random(n, &mut seed);
            let want = faer_eigenvalues(n, &a);
            let norm = frobenius(&a);
            for vectors in [false, true] {
                let mut h = a.clone();
                let (wr, wi) = if vectors { ws.eigen(n, &mut h) } else { ws.eigenvalues(n, &mut h) }.unwrap();
                assert_pair_layout(wr, wi);
                let d = spectrum_distance(wr, wi, &want);
                assert!(d <= 1e-10 * norm, "n = {n}, vectors = {vectors}: eigenvalues off by {d:e}");
            }
        }
    }
}

#[test]
fn eigenpairs_satisfy_the_defining_identity() {
    let mut ws = SchurWorkspace::new(40);
    let mut seed = 5;
    for n in [1usize, 2, 3, 7, 24, 33, 40] {
        for _ in 0..4 {
            let a = random(n, &mut seed);
            let res = max_residual(&mut ws, n, &a);
            assert!(res <= 1e-12, "n = {n}: residual {res:e}");
        }
    }
}

#[test]
fn balancing_handles_badly_scaled_matrices() {
    let mut ws = SchurWorkspace::new(24);
    let mut seed = 3;
    for n in [7usize, 24] {
        let a = random(n, &mut seed);
        // D A D⁻¹ with D spanning 1e-4..1e4: entries from ≈1e-9 to ≈1e8.
        let d: Vec<f64> = (0..n).map(|i| 10f64.powf(-4.0 + 8.0 * i as f64 / (n - 1) as f64)).collect();
        let s: Vec<f64> = (0..n * n).map(|k| d[k / n] * a[k] / d[k % n]).collect();
        // Same spectrum as the well-scaled A, to the accuracy of A.
        let want = faer_eigenvalues(n, &a);
        let mut h = s.clone();
        let (wr, wi) = ws.eigenvalues(n, &mut h).unwrap();
        let dist = spectrum_distance(wr, wi, &want);
        assert!(dist <= 1e-10 * frobenius(&a), "n = {n}: eigenvalues off by {dist:e}");
        let res = max_residual(&mut ws, n, &s);
        assert!(res <= 1e-12, "n = {n}: residual {res:e}");
        // Stronger: y = D⁻¹ x is an eigenvector of A to A's accuracy.
        let (wr, wi) = ws.eigen(n, &mut s.clone()).unwrap();
        let (wr, wi) = (wr.to_vec(), wi.to_vec());
        let (mut re, mut im) = (vec![0.0; n], vec![0.0; n]);
        for j in 0..n {
            ws.vector(j, &mut re, &mut im);
            let yr: Vec<f64> = (0..n).map(|i| re[i] / d[i]).collect();
            let yi: Vec<f64> = (0..n).map(|i| im[i] / d[i]).collect();
            let (mut res, mut ynorm) = (0.0, 0.0);
            for i in 0..n {
                let ar: f64 = (0..n).map(|k| a[i * n + k] * yr[k]).sum();
                let ai: f64 = (0..n).map(|k| a[i * n + k] * yi[k]).sum();
                let dr = ar - (wr[j] * yr[i] - wi[j] * yi[i]);
                let di = ai - (wr[j] * yi[i] + wi[j] * yr[i]);
                res += dr * dr + di * di;
                ynorm += yr[i] * yr[i] + yi[i] * yi[i];
            }
            let rel = res.sqrt() / (frobenius(&a) * ynorm.sqrt());
            assert!(rel <= 1e-10, "n = {n}, vector {j}: unscaled residual {rel:e}");
        }
    }
}

#[test]
fn known_spectrum_of_rotated_block_diagonal_matrix() {
    // Blocks [[a, b], [−b, a]] (eigenvalues a ± ib) and real diagonal
    // entries, hidden by an orthogonal similarity.
    let pairs = [(0.5, 2.0), (-1.0, 0.25), (3.0, 1.0), (0.5, 0.5)];
    let reals = [1.5, -2.0, 0.0, 4.0, -0.75];
    let n = 2 * pairs.len() + reals.len();
    let mut b = vec![0.0; n * n];
    let mut want = Vec::new();
    for (k, &(re, im)) in pairs.iter().enumerate() {
        let i = 2 * k;
        b[i * n + i] = re;
        b[(i + 1) * n + i + 1] = re;
        b[i * n + i + 1] = im;
        b[(i + 1) * n + i] = -im;
        want.push((re, im));
        want.push((re, -im));
    }
    for (k, &re) in reals.iter().enumerate() {
        let i = 2 * pairs.len() + k;
        b[i * n + i] = re;
        want.push((re, 0.0));
    }
    let mut seed = 99;
    let q = orthogonal(n, &mut seed);
    let a = similar(n, &q, &b);
    let mut ws = SchurWorkspace::new(n);
    for vectors in [false, true] {
        let mut h = a.clone();
        let (wr, wi) = if vectors { ws.eigen(n, &mut h) } else { ws.eigenvalues(n, &mut h) }.unwrap();
        assert_pair_layout(wr, wi);
        assert_eq!(wi.iter().filter(|&&x| x != 0.0).count(), 2 * pairs.len());
        let d = spectrum_distance(wr, wi, &want);
        assert!(d <= 1e-12 * frobenius(&a), "eigenvalues off by {d:e}");
    }
    assert!(max_residual(&mut ws, n, &a) <= 1e-12);
}

#[test]
fn cyclic_permutations_need_exceptional_shifts() {
    // The cyclic shift has all its eigenvalues (the n-th roots of
    // unity) on the unit circle: the standard Francis shifts are 0 and
    // the plain iteration stagnates.
    let mut ws = SchurWorkspace::new(8);
    for n in [3usize, 4, 5, 8] {
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            a[((i + 1) % n) * n + i] = 1.0;
        }
        let want: Vec<(f64, f64)> = (0..n).map(|k| (std::f64::consts::TAU * k as f64 / n as f64).sin_cos()).map(|(s, c)| (c, s)).collect();
        for vectors in [false, true] {
            let mut h = a.clone();
            let (wr, wi) = if vectors { ws.eigen(n, &mut h) } else { ws.eigenvalues(n, &mut h) }.unwrap();
            assert_pair_layout(wr, wi);
            let d = spectrum_distance(wr, wi, &want);
            assert!(d <= 1e-12, "n = {n}: eigenvalues off by {d:e}");
        }
        assert!(max_residual(&mut ws, n, &a) <= 1e-12);
    }
}

#[test]
fn fixed_orders_give_the_bits_of_the_general_code() {
    // `solve` runs the even orders up to 16 through code compiled for
    // that order; the general code (`solve_at` with a run-time order)
    // must give the same bits: eigenvalues, the Schur form left in the
    // matrix, and every eigenvector. Random, badly scaled (balancing at
    // work) and cyclic (exceptional shifts) matrices, every order from
    // 1 to 18, with and without vectors.
    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    let mut seed = 11;
    for n in 1usize..=18 {
        let d: Vec<f64> = (0..n).map(|i| 10f64.powf(-3.0 + 6.0 * i as f64 / n as f64)).collect();
        let graded: Vec<f64> = random(n, &mut seed).iter().enumerate().map(|(k, x)| d[k / n] * x / d[k % n]).collect();
        let mut cyclic = vec![0.0; n * n];
        for i in 0..n {
            cyclic[((i + 1) % n) * n + i] = 1.0;
        }
        for a in [random(n, &mut seed), graded, cyclic] {
            for vectors in [false, true] {
                let (mut fixed, mut general) = (SchurWorkspace::new(n), SchurWorkspace::new(n));
                let (mut hf, mut hg) = (a.clone(), a.clone());
                fixed.solve(n, &mut hf, vectors).unwrap();
                general.solve_at(n, &mut hg, vectors).unwrap();
                assert_eq!(bits(&fixed.wr[..n]), bits(&general.wr[..n]), "n = {n}: real parts");
                assert_eq!(bits(&fixed.wi[..n]), bits(&general.wi[..n]), "n = {n}: imaginary parts");
                assert_eq!(bits(&hf), bits(&hg), "n = {n}, vectors = {vectors}: the matrix left behind");
                if vectors {
                    assert_eq!(bits(&fixed.v[..n * n]), bits(&general.v[..n * n]), "n = {n}: eigenvectors");
                }
            }
        }
    }
}

#[test]
fn extreme_entries_do_not_panic() {
    // Outcome unspecified (Ok or Err) but it must return.
    let mut ws = SchurWorkspace::new(6);
    let mut seed = 31;
    for big in [1e150, 1e300, f64::MAX] {
        for tiny in [1e-150, 1e-300, f64::MIN_POSITIVE * 0.5] {
            let mut a = random(6, &mut seed);
            a[3] *= big;
            a[17] *= big;
            a[20] *= tiny;
            a[35] = tiny;
            let _ = ws.eigenvalues(6, &mut a.clone());
            let _ = ws.eigen(6, &mut a.clone());
        }
    }
}

#[test]
fn two_by_two_complex_pair() {
    let mut ws = SchurWorkspace::new(2);
    // [[1, −2], [3, 1]]: 1 ± i√6.
    let a = [1.0, -2.0, 3.0, 1.0];
    let (wr, wi) = ws.eigenvalues(2, &mut a.clone()).unwrap();
    assert!((wr[0] - 1.0).abs() < 1e-15 && (wr[1] - 1.0).abs() < 1e-15);
    assert!((wi[0] - 6f64.sqrt()).abs() < 1e-15 && wi[1] == -wi[0]);
    assert!(max_residual(&mut ws, 2, &a) <= 1e-15);
    // A rotation: ±i.
    let a = [0.0, 1.0, -1.0, 0.0];
    let (wr, wi) = ws.eigen(2, &mut a.clone()).unwrap();
    assert_eq!((wr[0], wr[1], wi[0], wi[1]), (0.0, 0.0, 1.0, -1.0));
    let (mut re, mut im) = ([0.0; 2], [0.0; 2]);
    ws.vector(1, &mut re, &mut im);
    // A x = −i x: x₂ = −i x₁.
    assert!((re[1] - im[0]).abs() < 1e-15 && (im[1] + re[0]).abs() < 1e-15, "{re:?} {im:?}");
    assert!(max_residual(&mut ws, 2, &a) <= 1e-15);
}

#[test]
fn repeated_eigenvalues() {
    let mut ws = SchurWorkspace::new(6);
    let n = 5;
    let eye: Vec<f64> = (0..n * n).map(|k| if k / n == k % n { 1.0 } else { 0.0 }).collect();
    let (wr, wi) = ws.eigenvalues(n, &mut eye.clone()).unwrap();
    assert!(wr.iter().all(|&x| x == 1.0) && wi.iter().all(|&x| x == 0.0));
    assert_eq!(max_residual(&mut ws, n, &eye), 0.0);
    // Jordan block J₄(2), as is and hidden by an orthogonal similarity
    // (then the eigenvalues move by ≈ ε^¼).
    let n = 4;
    let mut j = vec![0.0; n * n];
    for i in 0..n {
        j[i * n + i] = 2.0;
        if i + 1 < n {
            j[i * n + i + 1] = 1.0;
        }
    }
    let (wr, wi) = ws.eigenvalues(n, &mut j.clone()).unwrap();
    assert!(wr.iter().all(|&x| x == 2.0) && wi.iter().all(|&x| x == 0.0));
    let mut seed = 17;
    let a = similar(n, &orthogonal(n, &mut seed), &j);
    for vectors in [false, true] {
        let mut h = a.clone();
        let (wr, wi) = if vectors { ws.eigen(n, &mut h) } else { ws.eigenvalues(n, &mut h) }.unwrap();
        for (&re, &im) in wr.iter().zip(wi) {
            assert!((re - 2.0).hypot(im) < 1e-3, "{re} + {im}i");
        }
    }
    assert!(max_residual(&mut ws, n, &a) <= 1e-12);
    assert!(max_residual(&mut ws, n, &j) <= 1e-12);
}

#[test]
fn zero_and_empty_matrices() {
    let mut ws = SchurWorkspace::new(6);
    let n = 6;
    let (wr, wi) = ws.eigenvalues(n, &mut [0.0; 36]).unwrap();
    assert!(wr.iter().chain(wi).all(|&x| x == 0.0));
    let (wr, wi) = ws.eigen(n, &mut [0.0; 36]).unwrap();
    assert!(wr.iter().chain(wi).all(|&x| x == 0.0));
    assert_eq!(max_residual(&mut ws, n, &[0.0; 36]), 0.0);
    let (wr, _) = ws.eigen(0, &mut []).unwrap();
    assert!(wr.is_empty());
}

#[test]
fn non_finite_input_is_an_error() {
    let mut ws = SchurWorkspace::new(7);
    let mut seed = 23;
    let n = 7;
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for at in [0, 24, n * n - 1] {
            let mut a = random(n, &mut seed);
            a[at] = bad;
            assert_eq!(ws.eigenvalues(n, &mut a.clone()), Err(SchurError::NonFinite));
            assert_eq!(ws.eigen(n, &mut a.clone()).map(|_| ()), Err(SchurError::NonFinite));
        }
    }
    // The workspace stays usable.
    let a = random(n, &mut seed);
    assert!(max_residual(&mut ws, n, &a) <= 1e-12);
}
