//! Allocation-free dense eigen-solver for small real nonsymmetric matrices
//! (n ≲ 40), for inner loops that solve thousands of such problems.
//!
//! A x = λ x is solved in three steps, all on buffers of a reusable
//! [`SchurWorkspace`]:
//!
//! 1. Balancing (EISPACK `balanc`, scaling only, no permutations): a diagonal
//!    D of powers of two makes each row and column of A_b = D⁻¹ A D have
//!    comparable 1-norms. Powers of two are exact, so the spectrum is
//!    unchanged, but the rounding errors of the later steps (∝ ‖A_b‖ rather
//!    than ‖A‖) shrink by orders of magnitude when the entries span many
//!    decades. An eigenvector y of A_b gives x = D y for A.
//! 2. Householder reduction to upper Hessenberg form H = Qᵀ A_b Q (EISPACK
//!    `orthes`); Q is accumulated (`ortran`) only when vectors are wanted.
//! 3. Francis double-shift QR on H, with Wilkinson's and MATLAB's
//!    exceptional shifts and a cap of 30·max(n, 10) sweeps in total. For
//!    eigenvalues only (`hqr`) each sweep updates just the active unreduced
//!    block. With vectors (`hqr2`) it updates the whole matrix and
//!    accumulates the transformations, giving the real Schur form
//!    T = Zᵀ H Z; back-substitution then finds the eigenvectors of T (a
//!    complex pair as adjacent real/imaginary columns, as in JAMA), and
//!    x = D Q Z y.
//!
//! Written by hand rather than calling faer: at n ≈ 25 the per-call setup
//! of a general library routine (allocation, dispatch, parallelism checks)
//! costs more than the arithmetic. Measured in release mode on random
//! matrices, faer takes ≈ 135 µs (eigenvalues) / ≈ 165 µs (with vectors) at
//! 24×24 and ≈ 270 / ≈ 350 µs at 33×33; this kernel ≈ 35 / ≈ 60 µs and
//! ≈ 75 / ≈ 140 µs. At these sizes the bulge chase is bound by the latency
//! of each step's square root and divisions, not by its short row and
//! column updates. The iteration follows JAMA's `EigenvalueDecomposition`
//! (itself EISPACK's orthes/hqr2). Its square roots are of sums of squares
//! that are either in a safe range or pre-scaled to ≤ 3, so no
//! overflow-safe `hypot` is needed. Tests check every result against faer
//! and against A x = λ x.

/// Reusable work arrays for matrices up to `nmax`×`nmax`.
#[derive(Debug, Clone)]
pub struct SchurWorkspace {
    nmax: usize,
    /// Order of the last solve.
    n: usize,
    /// Whether `v` holds the eigenvectors of the last solve.
    vectors: bool,
    wr: Vec<f64>,
    wi: Vec<f64>,
    /// Balancing scale factors d (A_b = D⁻¹ A D).
    scale: Vec<f64>,
    /// Householder vectors of the Hessenberg reduction.
    ort: Vec<f64>,
    work: Vec<f64>,
    /// Transformations, then eigenvectors, column-major with stride `n`
    /// (`v[j * n + i]` is component i of column j).
    v: Vec<f64>,
}

/// Why the solver failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum SchurError {
    #[error("the QR iteration did not converge")]
    NoConvergence,
    #[error("non-finite matrix entry")]
    NonFinite,
}

impl SchurWorkspace {
    pub fn new(nmax: usize) -> SchurWorkspace {
        let z = |m: usize| vec![0.0; m];
        SchurWorkspace {
            nmax,
            n: 0,
            vectors: false,
            wr: z(nmax),
            wi: z(nmax),
            scale: z(nmax),
            ort: z(nmax),
            work: z(nmax),
            v: z(nmax * nmax),
        }
    }

    /// Eigenvalues of the n×n row-major `a` (overwritten). Returns (wr, wi) slices of length n
    /// (conjugate pairs adjacent, positive imaginary part first, as hqr produces).
    pub fn eigenvalues(&mut self, n: usize, a: &mut [f64]) -> Result<(&[f64], &[f64]), SchurError> {
        self.solve(n, a, false)?;
        Ok((&self.wr[..n], &self.wi[..n]))
    }

    /// Eigenvalues and right eigenvectors. After this, `vector(j, re, im)` writes eigenvector j
    /// (length n, real part into re, imaginary into im; for a real eigenvalue im = 0; for a pair
    /// j/j+1 the vector of j is re + i·im and of j+1 its conjugate).
    pub fn eigen(&mut self, n: usize, a: &mut [f64]) -> Result<(&[f64], &[f64]), SchurError> {
        self.solve(n, a, true)?;
        Ok((&self.wr[..n], &self.wi[..n]))
    }

    /// Eigenvector `j` of the last [`SchurWorkspace::eigen`], scaled to unit
    /// Euclidean norm, into `re` + i·`im` (each at least n long).
    pub fn vector(&self, j: usize, re: &mut [f64], im: &mut [f64]) {
        let n = self.n;
        assert!(self.vectors && j < n, "no eigenvector {j} from the last solve");
        let col = |k: usize| &self.v[k * n..(k + 1) * n];
        let (re, im) = (&mut re[..n], &mut im[..n]);
        if self.wi[j] == 0.0 {
            re.copy_from_slice(col(j));
            im.fill(0.0);
        } else if self.wi[j] > 0.0 {
            re.copy_from_slice(col(j));
            im.copy_from_slice(col(j + 1));
        } else {
            re.copy_from_slice(col(j - 1));
            for (x, &y) in im.iter_mut().zip(col(j)) {
                *x = -y;
            }
        }
        let norm = re.iter().chain(im.iter()).map(|x| x * x).sum::<f64>().sqrt();
        if norm > 0.0 {
            let s = 1.0 / norm;
            re.iter_mut().chain(im.iter_mut()).for_each(|x| *x *= s);
        }
    }

    fn solve(&mut self, n: usize, a: &mut [f64], vectors: bool) -> Result<(), SchurError> {
        assert!(n <= self.nmax, "workspace too small");
        assert!(a.len() >= n * n, "matrix slice shorter than n²");
        self.n = n;
        self.vectors = false;
        let a = &mut a[..n * n];
        if a.iter().any(|x| !x.is_finite()) {
            return Err(SchurError::NonFinite);
        }
        let (wr, wi) = (&mut self.wr[..n], &mut self.wi[..n]);
        let (scale, ort, work) = (&mut self.scale[..n], &mut self.ort[..n], &mut self.work[..n]);
        balance(n, a, scale);
        hessenberg(n, a, ort, work);
        let mut norm = 0.0;
        for i in 0..n {
            norm += a[i * n + i.saturating_sub(1)..(i + 1) * n].iter().map(|x| x.abs()).sum::<f64>();
        }
        if vectors {
            let v = &mut self.v[..n * n];
            accumulate_hessenberg(n, a, ort, v);
            francis::<true>(n, a, wr, wi, v, norm)?;
            if norm > 0.0 {
                back_substitute(n, a, wr, wi, norm);
                back_transform(n, a, v);
            }
            for j in 0..n {
                for (x, &d) in v[j * n..(j + 1) * n].iter_mut().zip(scale.iter()) {
                    *x *= d;
                }
            }
        } else {
            francis::<false>(n, a, wr, wi, &mut [], norm)?;
        }
        if wr.iter().chain(wi.iter()).any(|x| !x.is_finite()) {
            return Err(SchurError::NoConvergence);
        }
        self.vectors = vectors;
        Ok(())
    }
}

/// EISPACK `balanc` without permutations: A ← D⁻¹ A D with D = diag(d) of
/// powers of two, until no row/column pair's off-diagonal 1-norm sum drops
/// by 5 % or more.
fn balance(n: usize, a: &mut [f64], d: &mut [f64]) {
    const RADIX: f64 = 2.0;
    d.fill(1.0);
    // Every accepted step lowers the off-diagonal 1-norm by ≥ 5 % of a
    // row+column sum, so this terminates; the cap is only a safeguard.
    for _sweep in 0..100 {
        let mut converged = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += a[j * n + i].abs();
                    r += a[i * n + j].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            if !s.is_finite() {
                continue;
            }
            let mut f = 1.0;
            let g = r / RADIX;
            while c < g {
                f *= RADIX;
                c *= RADIX * RADIX;
            }
            let g = r * RADIX;
            while c >= g {
                f /= RADIX;
                c /= RADIX * RADIX;
            }
            if (c + r) / f < 0.95 * s {
                converged = false;
                d[i] *= f;
                let g = 1.0 / f;
                a[i * n..(i + 1) * n].iter_mut().for_each(|x| *x *= g);
                for j in 0..n {
                    a[j * n + i] *= f;
                }
            }
        }
        if converged {
            break;
        }
    }
}

/// Householder reduction to upper Hessenberg form (EISPACK `orthes`). The
/// vector of step m is left in `ort[m]` and below the subdiagonal of
/// column m − 1, for [`accumulate_hessenberg`].
fn hessenberg(n: usize, h: &mut [f64], ort: &mut [f64], work: &mut [f64]) {
    for m in 1..n.saturating_sub(1) {
        let scale: f64 = (m..n).map(|i| h[i * n + m - 1].abs()).sum();
        if scale == 0.0 {
            continue;
        }
        let mut hh = 0.0;
        for i in m..n {
            ort[i] = h[i * n + m - 1] / scale;
            hh += ort[i] * ort[i];
        }
        let mut g = hh.sqrt();
        if ort[m] > 0.0 {
            g = -g;
        }
        hh -= ort[m] * g;
        ort[m] -= g;
        // H ← (I − u uᵀ/h) H on rows m.., columns m.. (row-wise, so the
        // inner loops run along contiguous rows).
        let w = &mut work[m..n];
        w.fill(0.0);
        for i in m..n {
            let u = ort[i];
            for (wj, &x) in w.iter_mut().zip(&h[i * n + m..(i + 1) * n]) {
                *wj += u * x;
            }
        }
        w.iter_mut().for_each(|x| *x /= hh);
        for i in m..n {
            let u = ort[i];
            for (x, &wj) in h[i * n + m..(i + 1) * n].iter_mut().zip(w.iter()) {
                *x -= u * wj;
            }
        }
        // H ← H (I − u uᵀ/h) on all rows, columns m...
        for i in 0..n {
            let row = &mut h[i * n + m..(i + 1) * n];
            let f = row.iter().zip(&ort[m..]).map(|(x, u)| x * u).sum::<f64>() / hh;
            for (x, &u) in row.iter_mut().zip(&ort[m..]) {
                *x -= f * u;
            }
        }
        ort[m] *= scale;
        h[m * n + m - 1] = scale * g;
    }
}

/// Forms Q of [`hessenberg`] in `v` (column-major), EISPACK `ortran`.
fn accumulate_hessenberg(n: usize, h: &[f64], ort: &mut [f64], v: &mut [f64]) {
    v.fill(0.0);
    for i in 0..n {
        v[i * n + i] = 1.0;
    }
    for m in (1..n.saturating_sub(1)).rev() {
        let hm = h[m * n + m - 1];
        if hm == 0.0 {
            continue;
        }
        for i in m + 1..n {
            ort[i] = h[i * n + m - 1];
        }
        for j in m..n {
            let col = &mut v[j * n + m..(j + 1) * n];
            let g = col.iter().zip(&ort[m..]).map(|(x, u)| x * u).sum::<f64>();
            // Double division avoids possible underflow.
            let g = (g / ort[m]) / hm;
            for (x, &u) in col.iter_mut().zip(&ort[m..]) {
                *x += g * u;
            }
        }
    }
}

/// Range of p² + q² + r² in which the reflector of a QR step needs no
/// scaling: its largest component squared is then a normal number.
const SAFE_MIN: f64 = 1e-280;
const SAFE_MAX: f64 = 1e280;

/// Francis double-shift QR iteration on the Hessenberg `h` (EISPACK
/// `hqr` / `hqr2`, as in JAMA). With `VECTORS` the whole matrix is updated
/// (leaving the real Schur form, with the eigenvalue shifts added back on
/// the diagonal) and the transformations accumulate into `v`; without, each
/// sweep touches only the active unreduced block.
fn francis<const VECTORS: bool>(
    n: usize,
    h: &mut [f64],
    wr: &mut [f64],
    wi: &mut [f64],
    v: &mut [f64],
    norm: f64,
) -> Result<(), SchurError> {
    let eps = f64::EPSILON;
    let max_sweeps = 30 * n.max(10);
    let mut sweeps = 0;
    let mut exshift = 0.0;
    let mut iter = 0;
    // Rows/columns top.. have converged; `en` is the last active index.
    let mut top = n;
    while top > 0 {
        let en = top - 1;
        // Look for a single small subdiagonal element.
        let mut l = en;
        while l > 0 {
            let mut s = h[(l - 1) * n + l - 1].abs() + h[l * n + l].abs();
            if s == 0.0 {
                s = norm;
            }
            // (≤ so that an all-zero block, s = norm = 0, deflates.)
            if h[l * n + l - 1].abs() <= eps * s {
                break;
            }
            l -= 1;
        }
        if l == en {
            // One root found.
            h[en * n + en] += exshift;
            wr[en] = h[en * n + en];
            wi[en] = 0.0;
            top -= 1;
            iter = 0;
            continue;
        }
        let na = en - 1;
        if l == na {
            // Two roots found.
            let w = h[en * n + na] * h[na * n + en];
            let p = (h[na * n + na] - h[en * n + en]) / 2.0;
            let q = p * p + w;
            let mut z = q.abs().sqrt();
            h[en * n + en] += exshift;
            h[na * n + na] += exshift;
            let x = h[en * n + en];
            if q >= 0.0 {
                // Real pair.
                z = if p >= 0.0 { p + z } else { p - z };
                wr[na] = x + z;
                wr[en] = if z != 0.0 { x - w / z } else { x + z };
                wi[na] = 0.0;
                wi[en] = 0.0;
                if VECTORS {
                    // Rotate the 2×2 block to upper triangular.
                    let x = h[en * n + na];
                    let s = x.abs() + z.abs();
                    let (p, q) = (x / s, z / s);
                    let r = (p * p + q * q).sqrt();
                    let (p, q) = (p / r, q / r);
                    for j in na..n {
                        let z = h[na * n + j];
                        h[na * n + j] = q * z + p * h[en * n + j];
                        h[en * n + j] = q * h[en * n + j] - p * z;
                    }
                    for i in 0..=en {
                        let z = h[i * n + na];
                        h[i * n + na] = q * z + p * h[i * n + en];
                        h[i * n + en] = q * h[i * n + en] - p * z;
                    }
                    let (c0, c1) = v[na * n..(en + 1) * n].split_at_mut(n);
                    for (a, b) in c0.iter_mut().zip(c1.iter_mut()) {
                        let z = *a;
                        *a = q * z + p * *b;
                        *b = q * *b - p * z;
                    }
                }
            } else {
                // Complex pair, positive imaginary part first.
                wr[na] = x + p;
                wr[en] = x + p;
                wi[na] = z;
                wi[en] = -z;
            }
            top -= 2;
            iter = 0;
            continue;
        }

        // No convergence yet: one double-shift sweep on rows/columns l..=en.
        sweeps += 1;
        if sweeps > max_sweeps {
            return Err(SchurError::NoConvergence);
        }
        let mut x = h[en * n + en];
        let mut y = h[na * n + na];
        let mut w = h[en * n + na] * h[na * n + en];
        // Exceptional shifts every ten sweeps without a deflation.
        let exceptional = iter > 0 && iter % 10 == 0;
        if exceptional && iter % 30 != 0 {
            // Wilkinson's ad hoc shift.
            exshift += x;
            for i in 0..=en {
                h[i * n + i] -= x;
            }
            let s = h[en * n + na].abs() + h[na * n + en - 2].abs();
            x = 0.75 * s;
            y = x;
            w = -0.4375 * s * s;
        }
        if exceptional && iter % 30 == 0 {
            // MATLAB's ad hoc shift.
            let s = (y - x) / 2.0;
            let s = s * s + w;
            if s > 0.0 {
                let mut s = s.sqrt();
                if y < x {
                    s = -s;
                }
                let s = x - w / ((y - x) / 2.0 + s);
                for i in 0..=en {
                    h[i * n + i] -= s;
                }
                exshift += s;
                x = 0.964;
                y = x;
                w = x;
            }
        }
        iter += 1;

        // Look for two consecutive small subdiagonal elements.
        let (mut p, mut q, mut r);
        let mut m = en - 2;
        loop {
            let z = h[m * n + m];
            let rr = x - z;
            let ss = y - z;
            p = (rr * ss - w) / h[(m + 1) * n + m] + h[m * n + m + 1];
            q = h[(m + 1) * n + m + 1] - z - rr - ss;
            r = h[(m + 2) * n + m + 1];
            // (EISPACK scales p, q, r by |p| + |q| + |r| here; the test
            // below is homogeneous in them and the QR step rescales if
            // needed, so that is left out.)
            if m == l {
                break;
            }
            let lhs = h[m * n + m - 1].abs() * (q.abs() + r.abs());
            let rhs = eps * (p.abs() * (h[(m - 1) * n + m - 1].abs() + z.abs() + h[(m + 1) * n + m + 1].abs()));
            if lhs < rhs {
                break;
            }
            m -= 1;
        }
        for i in m + 2..=en {
            h[i * n + i - 2] = 0.0;
            if i > m + 2 {
                h[i * n + i - 3] = 0.0;
            }
        }

        // Double QR step on rows l..=en and columns m..=en.
        for k in m..en {
            let notlast = k != en - 1;
            // The reflector's first column (p, q, r) is used unscaled when
            // its squared norm is safely representable (the update below is
            // scale invariant), saving three divisions on the critical path
            // of this inner loop; otherwise it is scaled as in EISPACK.
            let mut scale = 1.0;
            if k != m {
                p = h[k * n + k - 1];
                q = h[(k + 1) * n + k - 1];
                r = if notlast { h[(k + 2) * n + k - 1] } else { 0.0 };
            }
            let mut ss = p * p + q * q + r * r;
            if !(ss > SAFE_MIN && ss < SAFE_MAX) {
                scale = p.abs() + q.abs() + r.abs();
                if scale == 0.0 {
                    continue;
                }
                p /= scale;
                q /= scale;
                r /= scale;
                ss = p * p + q * q + r * r;
            }
            let mut s = ss.sqrt();
            if p < 0.0 {
                s = -s;
            }
            if k != m {
                h[k * n + k - 1] = -s * scale;
            } else if l != m {
                h[k * n + k - 1] = -h[k * n + k - 1];
            }
            p += s;
            let (inv_s, inv_p) = (1.0 / s, 1.0 / p);
            let (x, y, z) = (p * inv_s, q * inv_s, r * inv_s);
            let (q, r) = (q * inv_p, r * inv_p);
            let jend = if VECTORS { n } else { en + 1 };
            let istart = if VECTORS { 0 } else { l };
            let iend = en.min(k + 3) + 1;
            if notlast {
                // Row modification.
                let (r0, rest) = h[k * n..].split_at_mut(n);
                let (r1, r2) = rest.split_at_mut(n);
                for ((a, b), c) in r0[k..jend].iter_mut().zip(&mut r1[k..jend]).zip(&mut r2[k..jend]) {
                    let p = *a + q * *b + r * *c;
                    *a -= p * x;
                    *b -= p * y;
                    *c -= p * z;
                }
                // Column modification, bottom up: rows k+1..=k+3 hold the
                // next step's reflector, so finishing them first shortens
                // the loop-carried dependency chain.
                for row in h[istart * n..iend * n].chunks_exact_mut(n).rev() {
                    let e = &mut row[k..k + 3];
                    let p = x * e[0] + y * e[1] + z * e[2];
                    e[0] -= p;
                    e[1] -= p * q;
                    e[2] -= p * r;
                }
                if VECTORS {
                    let (c0, rest) = v[k * n..(k + 3) * n].split_at_mut(n);
                    let (c1, c2) = rest.split_at_mut(n);
                    for ((a, b), c) in c0.iter_mut().zip(c1.iter_mut()).zip(c2.iter_mut()) {
                        let p = x * *a + y * *b + z * *c;
                        *a -= p;
                        *b -= p * q;
                        *c -= p * r;
                    }
                }
            } else {
                let (r0, r1) = h[k * n..(k + 2) * n].split_at_mut(n);
                for (a, b) in r0[k..jend].iter_mut().zip(&mut r1[k..jend]) {
                    let p = *a + q * *b;
                    *a -= p * x;
                    *b -= p * y;
                }
                for row in h[istart * n..iend * n].chunks_exact_mut(n).rev() {
                    let e = &mut row[k..k + 2];
                    let p = x * e[0] + y * e[1];
                    e[0] -= p;
                    e[1] -= p * q;
                }
                if VECTORS {
                    let (c0, c1) = v[k * n..(k + 2) * n].split_at_mut(n);
                    for (a, b) in c0.iter_mut().zip(c1.iter_mut()) {
                        let p = x * *a + y * *b;
                        *a -= p;
                        *b -= p * q;
                    }
                }
            }
        }
    }
    Ok(())
}

/// Complex division (xr + i xi) / (yr + i yi) without needless overflow.
fn cdiv(xr: f64, xi: f64, yr: f64, yi: f64) -> (f64, f64) {
    if yr.abs() > yi.abs() {
        let r = yi / yr;
        let d = yr + r * yi;
        ((xr + r * xi) / d, (xi - r * xr) / d)
    } else {
        let r = yr / yi;
        let d = yi + r * yr;
        ((r * xr + xi) / d, (r * xi - xr) / d)
    }
}

/// Eigenvectors of the real Schur form `h` by back-substitution (the second
/// half of EISPACK `hqr2`), overwriting its upper triangle: column j holds
/// the vector of a real eigenvalue j, columns j, j+1 the real and imaginary
/// parts of the vector of the pair member with positive imaginary part.
fn back_substitute(n: usize, h: &mut [f64], wr: &[f64], wi: &[f64], norm: f64) {
    let eps = f64::EPSILON;
    let (mut z, mut s, mut r) = (0.0, 0.0, 0.0);
    for en in (0..n).rev() {
        let p = wr[en];
        let q = wi[en];
        if q == 0.0 {
            // Real vector.
            let mut l = en;
            h[en * n + en] = 1.0;
            for i in (0..en).rev() {
                let w = h[i * n + i] - p;
                let ra: f64 = (l..=en).map(|j| h[i * n + j] * h[j * n + en]).sum();
                if wi[i] < 0.0 {
                    z = w;
                    s = ra;
                    continue;
                }
                l = i;
                if wi[i] == 0.0 {
                    h[i * n + en] = if w != 0.0 { -ra / w } else { -ra / (eps * norm) };
                } else {
                    // Solve the real 2×2 system of a pair block.
                    let x = h[i * n + i + 1];
                    let y = h[(i + 1) * n + i];
                    let q = (wr[i] - p) * (wr[i] - p) + wi[i] * wi[i];
                    let t = (x * s - z * ra) / q;
                    h[i * n + en] = t;
                    h[(i + 1) * n + en] = if x.abs() > z.abs() { (-ra - w * t) / x } else { (-s - y * t) / z };
                }
                // Overflow control.
                let t = h[i * n + en].abs();
                if (eps * t) * t > 1.0 {
                    for j in i..=en {
                        h[j * n + en] /= t;
                    }
                }
            }
        } else if q < 0.0 {
            // Complex vector of the pair (na, en); its last component is
            // imaginary, so the block is triangular.
            let na = en - 1;
            let mut l = na;
            if h[en * n + na].abs() > h[na * n + en].abs() {
                h[na * n + na] = q / h[en * n + na];
                h[na * n + en] = -(h[en * n + en] - p) / h[en * n + na];
            } else {
                let (cr, ci) = cdiv(0.0, -h[na * n + en], h[na * n + na] - p, q);
                h[na * n + na] = cr;
                h[na * n + en] = ci;
            }
            h[en * n + na] = 0.0;
            h[en * n + en] = 1.0;
            for i in (0..na).rev() {
                let (mut ra, mut sa) = (0.0, 0.0);
                for j in l..=en {
                    ra += h[i * n + j] * h[j * n + na];
                    sa += h[i * n + j] * h[j * n + en];
                }
                let w = h[i * n + i] - p;
                if wi[i] < 0.0 {
                    z = w;
                    r = ra;
                    s = sa;
                    continue;
                }
                l = i;
                if wi[i] == 0.0 {
                    let (cr, ci) = cdiv(-ra, -sa, w, q);
                    h[i * n + na] = cr;
                    h[i * n + en] = ci;
                } else {
                    // Solve the complex 2×2 system of a pair block.
                    let x = h[i * n + i + 1];
                    let y = h[(i + 1) * n + i];
                    let mut vr = (wr[i] - p) * (wr[i] - p) + wi[i] * wi[i] - q * q;
                    let vi = (wr[i] - p) * 2.0 * q;
                    if vr == 0.0 && vi == 0.0 {
                        vr = eps * norm * (w.abs() + q.abs() + x.abs() + y.abs() + z.abs());
                    }
                    let (cr, ci) = cdiv(x * r - z * ra + q * sa, x * s - z * sa - q * ra, vr, vi);
                    h[i * n + na] = cr;
                    h[i * n + en] = ci;
                    if x.abs() > z.abs() + q.abs() {
                        h[(i + 1) * n + na] = (-ra - w * cr + q * ci) / x;
                        h[(i + 1) * n + en] = (-sa - w * ci - q * cr) / x;
                    } else {
                        let (cr, ci) = cdiv(-r - y * cr, -s - y * ci, z, q);
                        h[(i + 1) * n + na] = cr;
                        h[(i + 1) * n + en] = ci;
                    }
                }
                // Overflow control.
                let t = h[i * n + na].abs().max(h[i * n + en].abs());
                if (eps * t) * t > 1.0 {
                    for j in i..=en {
                        h[j * n + na] /= t;
                        h[j * n + en] /= t;
                    }
                }
            }
        }
    }
}

/// V ← V X with X the upper triangle of `h` left by [`back_substitute`]
/// (`v` column-major; columns are done last to first so each reads only
/// columns not yet overwritten).
fn back_transform(n: usize, h: &[f64], v: &mut [f64]) {
    for j in (0..n).rev() {
        let (left, right) = v.split_at_mut(j * n);
        let col = &mut right[..n];
        let d = h[j * n + j];
        col.iter_mut().for_each(|x| *x *= d);
        for k in 0..j {
            let t = h[k * n + j];
            if t != 0.0 {
                for (x, &y) in col.iter_mut().zip(&left[k * n..(k + 1) * n]) {
                    *x += t * y;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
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
            let want: Vec<(f64, f64)> =
                (0..n).map(|k| (std::f64::consts::TAU * k as f64 / n as f64).sin_cos()).map(|(s, c)| (c, s)).collect();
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
}
