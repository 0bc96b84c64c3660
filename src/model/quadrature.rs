//! Quadrature for the matrices of Eq. (1): Gauss–Legendre nodes and
//! weights (Newton's method on the Legendre recurrence, no tables), the
//! order for given coordinate counts, and the nodes on [0, L] per
//! smoothness interval of the blade (docs/blade.md).

use crate::model::blade::{Blade, Coordinates};

/// Gauss–Legendre nodes and weights on `[−1, 1]` (`n ≥ 1`), computed by
/// Newton's method on the three-term Legendre recurrence (no tables), once
/// per order and thread: a rotor rebuilt at each point of a sweep takes
/// its blades' quadrature again, and the Newton iterations were a fortieth
/// of its point.
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    /// An order and its nodes and weights.
    type Rule = (usize, Vec<f64>, Vec<f64>);
    thread_local! {
        static RULES: std::cell::RefCell<Vec<Rule>> = const { std::cell::RefCell::new(Vec::new()) };
    }
    RULES.with_borrow_mut(|rules| {
        if let Some((_, x, w)) = rules.iter().find(|r| r.0 == n) {
            return (x.clone(), w.clone());
        }
        let (x, w) = newton_rule(n);
        rules.push((n, x.clone(), w.clone()));
        (x, w)
    })
}

/// [`gauss_legendre`], computed.
fn newton_rule(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    let m = n.div_ceil(2);
    for i in 0..m {
        // Tricomi's initial guess.
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (p, d) = legendre(n, z);
            dp = d;
            let dz = p / d;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        let (_, d) = legendre(n, z);
        if d != 0.0 {
            dp = d;
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        let wi = 2.0 / ((1.0 - z * z) * dp * dp);
        w[i] = wi;
        w[n - 1 - i] = wi;
    }
    if n % 2 == 1 {
        x[n / 2] = 0.0;
    }
    (x, w)
}

/// P_n(z) and P_n'(z).
fn legendre(n: usize, z: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, z);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * z * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    let d = n as f64 * (z * p1 - p0) / (z * z - 1.0);
    (p1, d)
}

/// Gauss–Legendre points per interval used for coordinate counts `c`
/// (`3·max(lag, flap, torsion) + 20`; see the module docs).
pub fn quadrature_order(c: &Coordinates) -> usize {
    3 * c.lag.max(c.flap).max(c.torsion) + 20
}

/// Quadrature nodes and weights on `[0, L]`, per smoothness interval of the
/// blade (module docs).
pub(crate) fn blade_quadrature(blade: &Blade, order: usize) -> Vec<(f64, f64)> {
    piecewise_gauss(&blade.breakpoints(), order)
}

/// Gauss–Legendre nodes and weights of `order` points on each interval
/// between consecutive breakpoints `bp` (sorted; empty intervals skipped).
pub(crate) fn piecewise_gauss(bp: &[f64], order: usize) -> Vec<(f64, f64)> {
    let (gx, gw) = gauss_legendre(order);
    let mut out = Vec::with_capacity(order * bp.len());
    for win in bp.windows(2) {
        let (a, b) = (win[0], win[1]);
        let (h, c) = (0.5 * (b - a), 0.5 * (a + b));
        if h <= 0.0 {
            continue;
        }
        for (&t, &wt) in gx.iter().zip(&gw) {
            out.push((c + h * t, h * wt));
        }
    }
    out
}
