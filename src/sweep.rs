//! Design sweeps over parameter grids (Sec. II.C's motivation): A, B, C0
//! and C2 are built once; per point only the condition and load rows are
//! refilled from rows cached at compile time (no parsing, no quadrature),
//! and the undamped problem goes through the allocation-free kernel of
//! [`crate::fast`], the damped one through that of [`crate::damped`] (with
//! the same fallback to the full pencil as [`eigen::solve`]). Points are solved in parallel (rayon) and streamed out
//! in order; modes are tracked between neighbouring points by MAC and
//! eigenvalue continuity (see [`crate::track`]).

use crate::assemble::{assemble, quantity_row, AssembleError, System};
use crate::conditions::{blade_values, ConditionKind, ConstraintSet};
use crate::damped::{DampedError, DampedWorkspace};
use crate::eigen::{self, flat, Family, Options};
use crate::fast::{FastError, Workspace};
use crate::structural::StructuralModel;
use faer::c64;

/// A grid axis specification: `lin:A:B:N`, `log:A:B:N` or `list:a,b,c`.
#[derive(Debug, Clone, PartialEq)]
pub enum Spec {
    Lin { a: f64, b: f64, n: usize },
    Log { a: f64, b: f64, n: usize },
    List(Vec<f64>),
}

impl Spec {
    pub fn values(&self) -> Vec<f64> {
        match self {
            Spec::Lin { a, b, n } => (0..*n).map(|i| if *n == 1 { *a } else { a + (b - a) * i as f64 / (*n - 1) as f64 }).collect(),
            Spec::Log { a, b, n } => {
                let (la, lb) = (a.ln(), b.ln());
                (0..*n).map(|i| if *n == 1 { *a } else { (la + (lb - la) * i as f64 / (*n - 1) as f64).exp() }).collect()
            }
            Spec::List(v) => v.clone(),
        }
    }
    pub fn is_log(&self) -> bool {
        matches!(self, Spec::Log { .. })
    }
}

/// Errors in sweep specifications.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpecError {
    #[error("`{0}`: expected NAME=SPEC with SPEC lin:A:B:N, log:A:B:N or list:a,b,c")]
    Form(String),
    #[error("`{spec}`: `{value}` is not a number (units: deg, rad, rpm)")]
    Number { spec: String, value: String },
    #[error("`{0}`: the point count N must be at least 1")]
    Count(String),
    #[error("`{0}`: log bounds must be positive")]
    LogBounds(String),
    #[error("`{0}`: values must be finite")]
    NonFinite(String),
}

/// A number with an optional unit: `45deg`, `1e5`, `300rpm`, `0.5rad`.
/// Degrees become radians; `rpm` is accepted on rotor speeds (no change).
pub fn parse_value(s: &str) -> Option<f64> {
    let s = s.trim();
    let (num, factor) = if let Some(n) = s.strip_suffix("deg") {
        (n, std::f64::consts::PI / 180.0)
    } else if let Some(n) = s.strip_suffix("rad") {
        (n, 1.0)
    } else if let Some(n) = s.strip_suffix("rpm") {
        (n, 1.0)
    } else {
        (s, 1.0)
    };
    num.trim().parse::<f64>().ok().map(|v| v * factor)
}

/// Parse `NAME=SPEC`.
pub fn parse_vary(arg: &str) -> Result<(String, Spec), SpecError> {
    let (name, spec) = arg.split_once('=').ok_or_else(|| SpecError::Form(arg.into()))?;
    let (kind, rest) = spec.split_once(':').ok_or_else(|| SpecError::Form(arg.into()))?;
    let num = |v: &str| parse_value(v).ok_or_else(|| SpecError::Number { spec: arg.into(), value: v.into() });
    let spec = match kind {
        "lin" | "log" => {
            let parts: Vec<&str> = rest.split(':').collect();
            if parts.len() != 3 {
                return Err(SpecError::Form(arg.into()));
            }
            let (a, b) = (num(parts[0])?, num(parts[1])?);
            let n: i64 = parts[2].trim().parse().map_err(|_| SpecError::Count(arg.into()))?;
            if n < 1 {
                return Err(SpecError::Count(arg.into()));
            }
            if !a.is_finite() || !b.is_finite() {
                return Err(SpecError::NonFinite(arg.into()));
            }
            let n = n as usize;
            if kind == "log" {
                if a <= 0.0 || b <= 0.0 {
                    return Err(SpecError::LogBounds(arg.into()));
                }
                Spec::Log { a, b, n }
            } else {
                Spec::Lin { a, b, n }
            }
        }
        "list" => {
            let v = rest.split(',').map(num).collect::<Result<Vec<_>, _>>()?;
            if v.is_empty() {
                return Err(SpecError::Count(arg.into()));
            }
            if v.iter().any(|x| !x.is_finite()) {
                return Err(SpecError::NonFinite(arg.into()));
            }
            Spec::List(v)
        }
        _ => return Err(SpecError::Form(arg.into())),
    };
    Ok((name.trim().to_string(), spec))
}

/// What an axis varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// A declared parameter, by index.
    Param(usize),
    /// The rotor speed in rpm (a Campbell diagram).
    RotorSpeedRpm,
}

/// One axis of the grid.
#[derive(Debug, Clone)]
pub struct Axis {
    pub name: String,
    pub target: Target,
    pub spec: Spec,
    pub values: Vec<f64>,
}

/// A grid of up to three axes; point index = row-major, last axis fastest.
#[derive(Debug, Clone)]
pub struct Grid {
    pub axes: Vec<Axis>,
}

impl Grid {
    pub fn len(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Per-axis indices of point `p`.
    pub fn indices(&self, mut p: usize, out: &mut [usize]) {
        for (k, a) in self.axes.iter().enumerate().rev() {
            let n = a.values.len();
            out[k] = p % n;
            p /= n;
        }
    }
    /// The neighbour a point is tracked from: the previous point on the
    /// fastest axis, or the first point of the previous line.
    pub fn predecessor(&self, p: usize) -> Option<usize> {
        if p == 0 {
            return None;
        }
        let last = self.axes.last().map(|a| a.values.len()).unwrap_or(1);
        Some(if !p.is_multiple_of(last) { p - 1 } else { p - last })
    }
}

/// One mode at one point.
#[derive(Debug, Clone)]
pub struct PointMode {
    pub s: c64,
    pub frequency_rad_s: f64,
    pub damping_ratio: f64,
    pub dominant: Family,
    /// q, unit A-norm, for MAC tracking. [`Sweep::run`] frees it once a
    /// point is matched (and never fills it with tracking off), so the
    /// results handed to its `sink` carry an empty `q`.
    pub q: Vec<c64>,
    pub track: Option<usize>,
}

/// All modes at one grid point.
#[derive(Debug, Clone)]
pub struct PointResult {
    pub point: usize,
    /// Values of the axes at this point (SI; rpm for the rotor speed).
    pub values: Vec<f64>,
    pub omega: f64,
    pub modes: Vec<PointMode>,
}

/// Errors of a sweep point.
#[derive(Debug, Clone, thiserror::Error)]
pub enum SweepError {
    #[error("point {point}: {source}")]
    Assemble { point: usize, source: AssembleError },
    #[error("point {point}: {source}")]
    Eigen { point: usize, source: eigen::EigenError },
}

/// A compiled sweep: model, set, base parameters and cached rows.
pub struct Sweep<'a> {
    pub model: &'a StructuralModel,
    pub set: &'a ConstraintSet,
    pub base: Vec<f64>,
    pub grid: Grid,
    pub options: Options,
    cache: Cache,
}

/// Rows at fixed stations, evaluated once (a condition whose station
/// depends on parameters is refilled through [`assemble`] instead).
struct Cache {
    n: usize,
    a: Vec<f64>,
    b: Vec<f64>,
    c0: Vec<f64>,
    c2: Vec<f64>,
    /// Per condition: station-dependent blade values, target row (loads) and
    /// per-term rows.
    conds: Vec<CondRows>,
    dynamic_station: bool,
}

struct CondRows {
    blade: crate::conditions::BladeValues,
    target: Vec<f64>,
    terms: Vec<Vec<f64>>,
    /// Per term, [`crate::assemble::row_size`]: the scale for dropping rows.
    sizes: Vec<f64>,
}

/// Per-thread buffers: allocated once per worker, reused for every point.
pub struct Scratch {
    ws: Workspace,
    dws: DampedWorkspace,
    cq: Vec<c64>,
    cl: Vec<c64>,
    a: Vec<f64>,
    c: Vec<f64>,
    b: Vec<f64>,
    r1: Vec<f64>,
    r2: Vec<f64>,
    q: Vec<f64>,
    params: Vec<f64>,
    /// Constraint rows kept at the last refill (rows the basis satisfies
    /// are dropped, as in [`assemble`]).
    nl: usize,
    /// Store each mode's q in the results (tracking needs it).
    pub keep_q: bool,
}

impl<'a> Sweep<'a> {
    pub fn new(
        model: &'a StructuralModel,
        set: &'a ConstraintSet,
        base: Vec<f64>,
        grid: Grid,
        options: Options,
    ) -> Result<Sweep<'a>, AssembleError> {
        let n = model.n();
        let blade = model.blade();
        let mut conds = Vec::new();
        let mut dynamic_station = false;
        for c in &set.conditions {
            dynamic_station |= c.station_uses_params;
            let x = c.station.eval(&base, &crate::conditions::station_values(blade, model.omega())).clamp(0.0, blade.length);
            let mut target = vec![0.0; n];
            if let ConditionKind::Load { target: t } = c.kind {
                let _ = quantity_row(model, t, x, &mut target);
            }
            let mut buf = vec![0.0; n];
            let (terms, sizes) = c
                .terms
                .iter()
                .map(|(q, _)| {
                    let mut r = vec![0.0; n];
                    let _ = quantity_row(model, *q, x, &mut r);
                    let size = crate::assemble::row_size(model, *q, &r, &mut buf);
                    (r, size)
                })
                .unzip();
            conds.push(CondRows { blade: blade_values(blade, model.omega(), x), target, terms, sizes });
        }
        // Validate once with the base values (stations, finiteness, counts).
        assemble(model, model.omega(), set, &base)?;
        Ok(Sweep {
            model,
            set,
            base,
            grid,
            options,
            cache: Cache { n, a: flat(&model.a), b: flat(&model.b), c0: flat(&model.c0), c2: flat(&model.c2), conds, dynamic_station },
        })
    }

    pub fn scratch(&self) -> Scratch {
        let n = self.cache.n;
        let nl = self.set.n_constraints();
        Scratch {
            ws: Workspace::new(n),
            dws: DampedWorkspace::new(n),
            cq: vec![c64::new(0.0, 0.0); n],
            cl: vec![c64::new(0.0, 0.0); nl.max(1)],
            a: vec![0.0; n * n],
            c: vec![0.0; n * n],
            b: vec![0.0; n * n],
            r1: vec![0.0; nl.max(1) * n],
            r2: vec![0.0; nl.max(1) * n],
            q: vec![0.0; n],
            params: self.base.clone(),
            nl,
            keep_q: true,
        }
    }

    /// Parameters and Ω of point `p` into `params`; returns (Ω, axis values).
    fn point_values(&self, p: usize, params: &mut [f64]) -> (f64, Vec<f64>) {
        let mut idx = [0usize; 3];
        self.grid.indices(p, &mut idx[..self.grid.axes.len()]);
        params.copy_from_slice(&self.base);
        let mut omega = self.model.omega();
        let mut vals = Vec::with_capacity(self.grid.axes.len());
        for (k, ax) in self.grid.axes.iter().enumerate() {
            let v = ax.values[idx[k]];
            vals.push(v);
            match ax.target {
                Target::Param(i) => params[i] = v,
                Target::RotorSpeedRpm => omega = v * std::f64::consts::PI / 30.0,
            }
        }
        (omega, vals)
    }

    /// Refill the rows for `params` at rotor speed `omega` into the scratch
    /// (Eqs. 2, 16–18). Returns false when a velocity or damping term is
    /// present (the kernel's R2 = 0, B̃ = 0 case does not apply).
    pub fn refill(&self, s: &mut Scratch, omega: f64) -> Result<bool, AssembleError> {
        let cache = &self.cache;
        let n = cache.n;
        let w2 = omega * omega;
        for i in 0..n * n {
            s.a[i] = cache.a[i];
            s.b[i] = cache.b[i];
            s.c[i] = cache.c0[i] + w2 * cache.c2[i];
        }
        let nl = self.set.n_constraints();
        s.r1[..nl * n].fill(0.0);
        s.r2[..nl * n].fill(0.0);
        let mut undamped = cache.b.iter().all(|&v| v == 0.0);
        let mut row = 0;
        for (c, rows) in self.set.conditions.iter().zip(&cache.conds) {
            let mut bv = rows.blade;
            bv[crate::conditions::BladeSym::Omega.index()] = omega;
            let fin = |what: &str, v: f64| -> Result<f64, AssembleError> {
                if v.is_finite() {
                    Ok(v)
                } else {
                    Err(AssembleError::NonFinite { origin: c.origin.clone(), what: what.into(), value: v, hint: String::new() })
                }
            };
            match c.kind {
                ConditionKind::Constraint => {
                    let (mut scale, mut velocity) = (0.0, false);
                    for (((q, coef), g), size) in c.terms.iter().zip(&rows.terms).zip(&rows.sizes) {
                        let k = fin("a coefficient", coef.eval(&s.params, &bv))?;
                        let r = if q.t_order == 0 { &mut s.r1 } else { &mut s.r2 };
                        velocity |= q.t_order > 0 && k != 0.0;
                        scale += k.abs() * size;
                        for j in 0..n {
                            r[row * n + j] += k * g[j];
                        }
                    }
                    let span = row * n..(row + 1) * n;
                    if crate::assemble::row_is_negligible(&s.r1[span.clone()], &s.r2[span.clone()], scale) {
                        // The basis already satisfies it: dropped, as in `assemble`.
                        s.r1[span.clone()].fill(0.0);
                        s.r2[span].fill(0.0);
                    } else {
                        undamped &= !velocity;
                        row += 1;
                    }
                }
                ConditionKind::Load { .. } => {
                    for ((q, coef), g) in c.terms.iter().zip(&rows.terms) {
                        let k = fin("a coefficient", coef.eval(&s.params, &bv))?;
                        let m = match q.t_order {
                            0 => &mut s.c,
                            1 => {
                                if k != 0.0 {
                                    undamped = false;
                                }
                                &mut s.b
                            }
                            _ => &mut s.a,
                        };
                        for (i, &si) in rows.target.iter().enumerate() {
                            if si != 0.0 {
                                let ks = k * si;
                                for j in 0..n {
                                    m[i * n + j] -= ks * g[j];
                                }
                            }
                        }
                    }
                }
            }
        }
        s.nl = row;
        Ok(undamped)
    }

    /// Solve point `p`.
    pub fn solve_point(&self, p: usize, s: &mut Scratch, blocks: &[std::ops::Range<usize>; 3]) -> Result<PointResult, SweepError> {
        let mut params = std::mem::take(&mut s.params);
        let (omega, values) = self.point_values(p, &mut params);
        s.params = params;
        let n = self.cache.n;
        let undamped = if self.cache.dynamic_station {
            false
        } else {
            self.refill(s, omega).map_err(|source| SweepError::Assemble { point: p, source })?
        };
        let sym = undamped && is_sym(&s.a, n) && is_sym(&s.c, n);
        let auto = self.options.method == eigen::Method::Auto;
        let damped = if auto && !sym && !self.cache.dynamic_station { self.damped_kernel(s, blocks).ok() } else { None };
        let modes = if sym && auto {
            let nl = s.nl;
            self.kernel(s, n, nl, blocks).map_err(|source| SweepError::Eigen { point: p, source })?
        } else if let Some(modes) = damped {
            modes
        } else {
            let sys: System =
                assemble(self.model, omega, self.set, &s.params).map_err(|source| SweepError::Assemble { point: p, source })?;
            let sol = eigen::solve(&sys, blocks.clone(), &self.options).map_err(|source| SweepError::Eigen { point: p, source })?;
            sol.modes
                .into_iter()
                .map(|m| PointMode {
                    s: c64::new(m.eigenvalue[0], m.eigenvalue[1]),
                    frequency_rad_s: m.frequency_rad_s,
                    damping_ratio: m.damping_ratio,
                    dominant: m.dominant,
                    q: if s.keep_q { a_normalised(&sys.a, m.q) } else { Vec::new() },
                    track: None,
                })
                .collect()
        };
        Ok(PointResult { point: p, values, omega, modes })
    }

    /// Eigenvalues μ = ω² of the refilled undamped point (no vectors);
    /// returns how many. The per-point cost that design sweeps pay.
    pub fn kernel_eigenvalues(&self, s: &mut Scratch) -> Result<usize, FastError> {
        let (n, nl) = (self.cache.n, s.nl);
        s.ws.solve(n, &s.a, &s.c, nl, &s.r1[..nl * n], false).map(|m| m.len())
    }

    /// Eigenvalues of the refilled damped point by the reduction of
    /// [`crate::damped`] (no vectors); returns how many.
    pub fn damped_eigenvalues(&self, s: &mut Scratch) -> Result<usize, DampedError> {
        let (n, nl) = (self.cache.n, s.nl);
        s.dws.solve(n, &s.a, &s.b, &s.c, nl, &s.r1[..nl * n], &s.r2[..nl * n], false).map(|(re, _)| re.len())
    }

    /// As [`Sweep::damped_eigenvalues`], plus every eigenvector q and λ.
    pub fn damped_with_vectors(&self, s: &mut Scratch) -> Result<usize, DampedError> {
        let (n, nl) = (self.cache.n, s.nl);
        let m = s.dws.solve(n, &s.a, &s.b, &s.c, nl, &s.r1[..nl * n], &s.r2[..nl * n], true)?.0.len();
        for j in 0..m {
            s.dws.vector(j, &mut s.cq, &mut s.cl[..nl]);
        }
        Ok(m)
    }

    /// Modes of the refilled damped point (one per conjugate pair, sorted
    /// by frequency as in [`eigen::solve`]), q unit in the Ã-norm.
    fn damped_kernel(&self, s: &mut Scratch, blocks: &[std::ops::Range<usize>; 3]) -> Result<Vec<PointMode>, DampedError> {
        let (n, nl) = (self.cache.n, s.nl);
        let m = s.dws.solve(n, &s.a, &s.b, &s.c, nl, &s.r1[..nl * n], &s.r2[..nl * n], true)?.0.len();
        let symmetric = is_sym(&s.a, n) && is_sym(&s.b, n) && is_sym(&s.c, n);
        let mut out = Vec::with_capacity(m / 2 + 1);
        for j in 0..m {
            let sv = s.dws.eigenvalue(j);
            let is_real = sv.im.abs() <= 1e-9 * sv.norm().max(1e-12);
            if !is_real && sv.im < 0.0 {
                continue;
            }
            s.dws.vector(j, &mut s.cq, &mut s.cl[..nl]);
            // The same polish as eigen::solve, so sweeps equal `modes`.
            let sv = if symmetric {
                crate::damped::rayleigh_polish(n, &s.a, &s.b, &s.c, nl, &s.r1[..nl * n], &s.r2[..nl * n], sv, &s.cq, &s.cl[..nl])
            } else {
                sv
            };
            let sv = if is_real { c64::new(sv.re, 0.0) } else { sv };
            let q = &s.cq;
            let quad = |r: std::ops::Range<usize>| -> f64 {
                r.clone().map(|i| r.clone().map(|k| (q[i].conj() * s.a[i * n + k] * q[k]).re).sum::<f64>()).sum()
            };
            let e = [quad(blocks[0].clone()), quad(blocks[1].clone()), quad(blocks[2].clone())];
            let tot = quad(0..n);
            let dominant = [Family::Lag, Family::Flap, Family::Torsion][(0..3).max_by(|&a, &b| e[a].total_cmp(&e[b])).unwrap_or(0)];
            let scale = if tot > 0.0 { 1.0 / tot.sqrt() } else { 1.0 };
            out.push(PointMode {
                s: sv,
                frequency_rad_s: sv.im.abs(),
                damping_ratio: if sv.norm() > 0.0 { -sv.re / sv.norm() + 0.0 } else { 0.0 },
                dominant,
                q: if s.keep_q { q.iter().map(|&v| v * scale).collect() } else { Vec::new() },
                track: None,
            });
        }
        out.sort_by(|a, b| a.frequency_rad_s.total_cmp(&b.frequency_rad_s).then(a.s.re.total_cmp(&b.s.re)));
        Ok(out)
    }

    /// As [`Sweep::kernel_eigenvalues`], plus every eigenvector q.
    pub fn kernel_with_vectors(&self, s: &mut Scratch) -> Result<usize, FastError> {
        let (n, nl) = (self.cache.n, s.nl);
        let m = s.ws.solve(n, &s.a, &s.c, nl, &s.r1[..nl * n], true)?.len();
        for j in 0..m {
            s.ws.vector(n, nl, j, &mut s.q);
        }
        Ok(m)
    }

    fn kernel(
        &self,
        s: &mut Scratch,
        n: usize,
        nl: usize,
        blocks: &[std::ops::Range<usize>; 3],
    ) -> Result<Vec<PointMode>, eigen::EigenError> {
        let mu: Vec<f64> =
            s.ws.solve(n, &s.a, &s.c, nl, &s.r1[..nl * n], true).map_err(|e| eigen::EigenError::from_kernel(e, nl))?.to_vec();
        let mu_max = mu.iter().fold(0.0f64, |a, m| a.max(m.abs()));
        let mut out = Vec::with_capacity(mu.len());
        for (j, &m) in mu.iter().enumerate() {
            s.ws.vector(n, nl, j, &mut s.q);
            // Kinetic-energy fractions from the family blocks of Ã (q is
            // A-normalised by construction: qᵀÃq = 1).
            let mut e = [0.0; 3];
            for (fi, r) in blocks.iter().enumerate() {
                let mut acc = 0.0;
                for i in r.clone() {
                    for k in r.clone() {
                        acc += s.q[i] * s.a[i * n + k] * s.q[k];
                    }
                }
                e[fi] = acc.max(0.0);
            }
            let dominant = [Family::Lag, Family::Flap, Family::Torsion][(0..3).max_by(|&a, &b| e[a].total_cmp(&e[b])).unwrap_or(0)];
            let roots: &[c64] = &if m.abs() <= 1e-12 * mu_max {
                [c64::new(0.0, 0.0), c64::new(f64::NAN, 0.0)]
            } else if m > 0.0 {
                [c64::new(0.0, m.sqrt()), c64::new(f64::NAN, 0.0)]
            } else {
                [c64::new(-(-m).sqrt(), 0.0), c64::new((-m).sqrt(), 0.0)]
            };
            for &sv in roots.iter().filter(|r| !r.re.is_nan()) {
                out.push(PointMode {
                    s: sv,
                    frequency_rad_s: sv.im.abs(),
                    damping_ratio: if sv.norm() > 0.0 { -sv.re / sv.norm() + 0.0 } else { 0.0 },
                    dominant,
                    q: if s.keep_q { s.q.iter().map(|&v| c64::new(v, 0.0)).collect() } else { Vec::new() },
                    track: None,
                });
            }
        }
        out.sort_by(|a, b| a.frequency_rad_s.total_cmp(&b.frequency_rad_s).then(a.s.re.total_cmp(&b.s.re)));
        Ok(out)
    }
}

fn is_sym(m: &[f64], n: usize) -> bool {
    let s = m.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-300);
    (0..n).all(|i| (0..i).all(|j| (m[i * n + j] - m[j * n + i]).abs() <= 1e-13 * s))
}

/// Scale q to unit Ã-norm (qᴴÃq = 1) for MAC comparisons.
fn a_normalised(a: &faer::Mat<f64>, mut q: Vec<c64>) -> Vec<c64> {
    let n = q.len();
    let mut acc = 0.0;
    for i in 0..n {
        for j in 0..n {
            acc += (q[i].conj() * a[(i, j)] * q[j]).re;
        }
    }
    if acc > 0.0 {
        let s = 1.0 / acc.sqrt();
        q.iter_mut().for_each(|v| *v *= s);
    }
    q
}

/// For each mode of a point, the predecessor mode it continues; `None` for
/// the first point (see [`crate::track::matches`]).
type Matches = Option<Vec<Option<usize>>>;

/// A chunk's results with their formatted output.
type Formatted = (Vec<PointResult>, Vec<String>);

/// Why a sweep stopped.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Point(#[from] SweepError),
    #[error("writing output: {0}")]
    Io(#[from] std::io::Error),
    #[error("cannot start {0} threads: {1}")]
    Threads(usize, String),
}

/// How [`Sweep::run`] behaves.
#[derive(Debug, Clone, Copy)]
pub struct RunOptions {
    /// Worker threads (0: rayon's default, one per core).
    pub threads: usize,
    /// Track modes across points (else every `track` stays `None`).
    pub track: bool,
    /// Keep at most this many modes per point (lowest frequencies).
    pub count: Option<usize>,
    /// Draw a progress bar on stderr.
    pub progress: bool,
}

impl<'a> Sweep<'a> {
    /// Solve every point in parallel, in chunks, and hand the results to
    /// `sink` in point order as soon as each chunk is done (so output can be
    /// streamed and a killed sweep leaves everything before it). Within a
    /// chunk the solves and the tracking matches (each point against its
    /// predecessor) run in parallel; the propagation of track ids is
    /// sequential; `format` runs on the pool beside the next chunk's solves,
    /// and `sink` on the calling thread meanwhile, so no core waits on
    /// output.
    pub fn run(
        &self,
        opts: RunOptions,
        format: impl Fn(&PointResult, &mut String) + Sync,
        mut sink: impl FnMut(&PointResult, &str) -> std::io::Result<()>,
    ) -> Result<(), RunError> {
        use rayon::prelude::*;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(opts.threads)
            .build()
            .map_err(|e| RunError::Threads(opts.threads, e.to_string()))?;
        let total = self.grid.len();
        let bar = if opts.progress {
            let b = indicatif::ProgressBar::new(total as u64);
            b.set_style(
                indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} points, {per_sec}, eta {eta}")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            Some(b)
        } else {
            None
        };
        let b = &self.model.basis;
        use crate::basis::Field;
        let blocks = [b.range(Field::V), b.range(Field::W), b.range(Field::Phi)];
        let last = self.grid.axes.last().map(|a| a.values.len()).unwrap_or(1);
        let chunk = 512usize.max(4 * pool.current_num_threads());
        let pred_of = |p: usize| if !p.is_multiple_of(last) { p - 1 } else { p - last };
        // Stage 1 of a chunk, all parallel: solve, truncate, and match each
        // point's modes against its predecessor's (which needs no track ids,
        // so the previous chunk may still be being written meanwhile).
        let scratches: Vec<std::sync::Mutex<Scratch>> = (0..pool.current_num_threads())
            .map(|_| {
                let mut s = self.scratch();
                s.keep_q = opts.track;
                std::sync::Mutex::new(s)
            })
            .collect();
        let stage1 = |start: usize, end: usize, before: Option<&[PointResult]>, line_start: Option<&[PointMode]>| {
            pool.install(|| -> Result<(Vec<PointResult>, Vec<Matches>), SweepError> {
                let mut results = (start..end)
                    .into_par_iter()
                    // Small tasks: the chunk ends on a barrier, and a large last task
                    // would idle the other workers.
                    .with_max_len(4)
                    .map(|p| {
                        // One scratch per worker for the whole run (rayon's
                        // map_init would build one per split task).
                        let i = rayon::current_thread_index().unwrap_or(0) % scratches.len();
                        let mut s = scratches[i].lock().unwrap_or_else(|e| e.into_inner());
                        self.solve_point(p, &mut s, &blocks)
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                if let Some(k) = opts.count {
                    results.iter_mut().for_each(|r| r.modes.truncate(k));
                }
                let found = if opts.track {
                    results
                        .par_iter()
                        .with_max_len(8)
                        .map(|r| {
                            let p = r.point;
                            if p == 0 {
                                return None;
                            }
                            let q = pred_of(p);
                            let pm: &[PointMode] = if q >= start {
                                &results[q - start].modes
                            } else if !p.is_multiple_of(last) {
                                &before?.last()?.modes
                            } else {
                                line_start?
                            };
                            Some(crate::track::matches(pm, &r.modes))
                        })
                        .collect()
                } else {
                    Vec::new()
                };
                // Matched: free the eigenvectors here, on the workers that
                // made them, except where the next chunk still matches
                // against them (its predecessor and line starts), which
                // are copied after tracking and freed then.
                if opts.track {
                    let keep = |p: usize| p + 1 == end || p.is_multiple_of(last);
                    results
                        .par_iter_mut()
                        .with_max_len(16)
                        .filter(|r| !keep(r.point))
                        .for_each(|r| r.modes.iter_mut().for_each(|m| m.q = Vec::new()));
                }
                Ok((results, found))
            })
        };
        let mut next_id = 0usize;
        let mut line_start: Option<Vec<PointMode>> = None;
        // A three-stage pipeline over chunks: while the pool solves chunk i
        // and, in the same parallel pass, formats chunk i − 1 (tracked by
        // then), this thread writes chunk i − 2 and frees it. All the CPU
        // work is on the pool; this thread only moves bytes. `prev_last` is
        // a copy of the last point of the latest tracked chunk: the
        // predecessor of the next chunk's first point.
        let mut to_format: Option<Vec<PointResult>> = None;
        let mut to_write: Option<Formatted> = None;
        let mut to_free: Option<Formatted> = None;
        let mut prev_last: Option<PointResult> = None;
        let mut start = 0;
        let serial = pool.current_num_threads() == 1;
        let format_all = |v: Vec<PointResult>| -> (Vec<PointResult>, Vec<String>) {
            let texts = pool.install(|| {
                v.par_iter()
                    .with_max_len(16)
                    .map(|r| {
                        // ≈ 150 bytes per CSV row: no regrowth while formatting.
                        let mut s = String::with_capacity(64 + 192 * r.modes.len());
                        format(r, &mut s);
                        s
                    })
                    .collect()
            });
            (v, texts)
        };
        while start < total || to_format.is_some() || to_write.is_some() {
            let end = (start + chunk).min(total);
            let out = to_write.take();
            let fmt = to_format.take();
            // Written chunks go back to the pool to be freed next pass, by
            // the workers whose allocator arenas hold them.
            let mut emit = |out: Option<Formatted>| -> (std::io::Result<()>, Option<Formatted>) {
                let mut written = Ok(());
                if let Some((results, texts)) = &out {
                    for (r, t) in results.iter().zip(texts) {
                        written = sink(r, t);
                        if written.is_err() {
                            break;
                        }
                    }
                }
                (written, out)
            };
            let dead = to_free.take();
            let before = prev_last.as_ref().map(std::slice::from_ref);
            let ls = line_start.as_deref();
            let work = || {
                let (solved, formatted) = pool.install(|| {
                    rayon::join(
                        || (start < end).then(|| stage1(start, end, before, ls)),
                        || {
                            if let Some((r, t)) = dead {
                                rayon::join(
                                    || r.into_par_iter().with_max_len(64).for_each(drop),
                                    || t.into_par_iter().with_max_len(64).for_each(drop),
                                );
                            }
                            fmt.map(format_all)
                        },
                    )
                });
                (solved, formatted)
            };
            let ((next, formatted), (written, done)) = if serial {
                // One thread means one: output, then the next solves.
                let w = emit(out);
                (work(), w)
            } else {
                std::thread::scope(|sc| {
                    let h = sc.spawn(work);
                    let w = emit(out);
                    (h.join().expect("sweep worker panicked"), w)
                })
            };
            written?;
            to_free = done;
            to_write = formatted;
            let Some(next) = next else { continue };
            let (mut results, found) = next?;
            if opts.track {
                for (k, m) in found.iter().enumerate() {
                    let p = results[k].point;
                    let (before_k, rest) = results.split_at_mut(k);
                    let cur = &mut rest[0].modes;
                    match m {
                        None => crate::track::start(cur, &mut next_id),
                        Some(m) => {
                            let q = pred_of(p);
                            let pm: &[PointMode] = if q >= start {
                                &before_k[q - start].modes
                            } else if !p.is_multiple_of(last) {
                                prev_last.as_ref().map(|r| r.modes.as_slice()).unwrap_or_default()
                            } else {
                                line_start.as_deref().unwrap_or_default()
                            };
                            crate::track::apply(pm, cur, m, &mut next_id);
                        }
                    }
                    if p.is_multiple_of(last) {
                        line_start = Some(cur.clone());
                    }
                }
            }
            prev_last = results.last().cloned();
            for r in results.iter_mut().filter(|r| r.modes.iter().any(|m| !m.q.is_empty())) {
                r.modes.iter_mut().for_each(|m| m.q = Vec::new());
            }
            to_format = Some(results);
            if let Some(b) = &bar {
                b.set_position(end as u64);
            }
            start = end;
        }
        if let Some(b) = bar {
            b.finish_and_clear();
        }
        Ok(())
    }
}
