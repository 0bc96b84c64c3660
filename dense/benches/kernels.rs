//! This crate's kernels against nalgebra and faer at the sizes auxblade
//! solves (hand-written kernels, measured): the symmetric
//! eigenproblem (the undamped reduced problem, order N − Nλ; now nalgebra
//! behind a sorting wrapper, since the hand-written tred2/tql2 was not 1.5×
//! faster) and the real nonsymmetric one (the damped reduction, order
//! 2(N − N_g); hand-written), each with and without eigenvectors, at
//! n = 12, 24 and 40. Every library call includes its own allocation, as it
//! would in the kernel's place; the hand-written kernels reuse a workspace,
//! as the sweeps do. Results go to docs/performance.md.

use auxblade_dense::{real_eigen::SchurWorkspace, symmetric_eigen};
use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};

fn lcg(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
}

fn random(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    (0..n * n).map(|_| lcg(&mut s)).collect()
}

fn symmetric(n: usize, seed: u64) -> Vec<f64> {
    let m = random(n, seed);
    (0..n * n).map(|k| m[k] + m[(k % n) * n + k / n]).collect()
}

const SIZES: [usize; 3] = [12, 24, 40];

fn symmetric_eigen(c: &mut Criterion) {
    let mut g = c.benchmark_group("symmetric_eigen");
    // 8: the flap–torsion block of a δ3 sweep (a fixed-size order).
    for n in [8].into_iter().chain(SIZES) {
        let s = symmetric(n, n as u64);
        for vectors in [false, true] {
            let tag = if vectors { "vectors" } else { "values" };
            let mut ws = symmetric_eigen::SymmetricEigen::new();
            g.bench_with_input(BenchmarkId::new(format!("auxblade_dense/{tag}"), n), &n, |b, &n| {
                b.iter(|| black_box(ws.solve(n, black_box(&s), vectors).unwrap()[0]));
            });
            let na = nalgebra::DMatrix::from_row_slice(n, n, &s);
            g.bench_with_input(BenchmarkId::new(format!("nalgebra/{tag}"), n), &n, |b, _| {
                b.iter(|| {
                    if vectors {
                        black_box(nalgebra::SymmetricEigen::new(black_box(na.clone())).eigenvalues[0])
                    } else {
                        black_box(black_box(&na).symmetric_eigenvalues()[0])
                    }
                });
            });
            let fa = faer::Mat::<f64>::from_fn(n, n, |i, j| s[i * n + j]);
            g.bench_with_input(BenchmarkId::new(format!("faer/{tag}"), n), &n, |b, _| {
                b.iter(|| {
                    if vectors {
                        black_box(black_box(&fa).self_adjoint_eigen(faer::Side::Lower).unwrap().S()[0])
                    } else {
                        black_box(black_box(&fa).self_adjoint_eigenvalues(faer::Side::Lower).unwrap()[0])
                    }
                });
            });
        }
    }
    g.finish();
}

fn real_eigen(c: &mut Criterion) {
    let mut g = c.benchmark_group("real_eigen");
    // 10: the paper blade's damped flap block (a fixed order, see the
    // kernel's `Order`).
    for n in [10].into_iter().chain(SIZES) {
        let m = random(n, 100 + n as u64);
        let mut ws = SchurWorkspace::new(n);
        let mut a = vec![0.0; n * n];
        g.bench_with_input(BenchmarkId::new("hand/values", n), &n, |b, &n| {
            b.iter(|| {
                a.copy_from_slice(&m);
                black_box(ws.eigenvalues(n, &mut a).unwrap().0[0])
            });
        });
        g.bench_with_input(BenchmarkId::new("hand/vectors", n), &n, |b, &n| {
            b.iter(|| {
                a.copy_from_slice(&m);
                black_box(ws.eigen(n, &mut a).unwrap().0[0])
            });
        });
        let na = nalgebra::DMatrix::from_row_slice(n, n, &m);
        // nalgebra has no eigenvectors of a general real matrix: its Schur
        // form (T and the orthogonal Z) is the nearest equivalent.
        g.bench_with_input(BenchmarkId::new("nalgebra/values", n), &n, |b, _| {
            b.iter(|| black_box(black_box(na.clone()).complex_eigenvalues()[0]));
        });
        g.bench_with_input(BenchmarkId::new("nalgebra/schur", n), &n, |b, _| {
            b.iter(|| black_box(nalgebra::Schur::new(black_box(na.clone())).unpack().1[(0, 0)]));
        });
        let fa = faer::Mat::<f64>::from_fn(n, n, |i, j| m[i * n + j]);
        g.bench_with_input(BenchmarkId::new("faer/values", n), &n, |b, _| b.iter(|| black_box(black_box(&fa).eigenvalues().unwrap()[0])));
        g.bench_with_input(BenchmarkId::new("faer/vectors", n), &n, |b, _| b.iter(|| black_box(black_box(&fa).eigen().unwrap().S()[0])));
    }
    g.finish();
}

fn assignment(c: &mut Criterion) {
    let mut g = c.benchmark_group("assignment");
    for n in [12usize, 24] {
        let m = random(n, 7);
        let cost: Vec<Vec<f64>> = (0..n).map(|i| (0..n).map(|j| m[i * n + j] + 0.5).collect()).collect();
        g.bench_with_input(BenchmarkId::new("hand", n), &n, |b, _| {
            b.iter(|| black_box(auxblade_dense::assignment::assign(black_box(&cost))));
        });
    }
    g.finish();
}

criterion_group!(benches, symmetric_eigen, real_eigen, assignment);
criterion_main!(benches);
