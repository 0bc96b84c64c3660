//! Design sweeps over parameter grids (Sec. II.C's motivation): A, B, C0
//! and C2 are built once; per point only the condition and load rows are
//! refilled from rows cached at compile time (no parsing, no quadrature),
//! and the undamped problem goes through the allocation-free kernel of
//! [`crate::modal::undamped`], the damped one through that of [`crate::modal::damped`] (with
//! the same fallback to the full pencil as [`modal::solve`](fn@crate::modal::solve::solve)). Points are solved in parallel (rayon) and streamed out
//! in order; modes are tracked between neighbouring points by MAC and
//! eigenvalue continuity (see [`crate::sweep::track`]).

use crate::constraints::assemble::{add_condition, assemble, Added, AssembleError, ConditionRows, RowMajor, System, SystemMut, SystemView};
use crate::constraints::{blade_values, ConstraintSet};
use crate::modal::damped::{DampedError, DampedWorkspace};
use crate::modal::describe::{block_energies, is_symmetric, roots_of};
use crate::modal::undamped::{FastError, Workspace};
use crate::modal::{self, flat, Family, Options};
use crate::model::structural::StructuralModel;
use crate::model::DofMap;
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

/// The unit an axis was given in and is shown in. Values are always held
/// in SI (radians for angles, rpm for rotor speeds).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AxisUnit {
    /// No unit written: SI as the parameter is declared.
    #[default]
    Si,
    /// Degrees (`45deg`): shown in degrees, held in radians.
    Degrees,
    /// Revolutions per minute (the rotor speed).
    Rpm,
}

impl AxisUnit {
    /// The unit of `spec` (the text after `NAME=`) for `target`: rpm for a
    /// rotor speed, degrees when any of its values is written in `deg`.
    pub fn of(spec: &str, target: Target) -> AxisUnit {
        if target == Target::RotorSpeedRpm {
            AxisUnit::Rpm
        } else if spec.split([':', ',']).any(|v| v.trim().ends_with("deg")) {
            AxisUnit::Degrees
        } else {
            AxisUnit::Si
        }
    }

    /// A held (SI) value in this unit.
    pub fn show(self, v: f64) -> f64 {
        match self {
            AxisUnit::Degrees => v.to_degrees(),
            AxisUnit::Si | AxisUnit::Rpm => v,
        }
    }

    /// The unit's symbol, `None` for [`AxisUnit::Si`].
    pub fn symbol(self) -> Option<&'static str> {
        match self {
            AxisUnit::Si => None,
            AxisUnit::Degrees => Some("deg"),
            AxisUnit::Rpm => Some("rpm"),
        }
    }
}

/// One axis of the grid.
#[derive(Debug, Clone)]
pub struct Axis {
    pub name: String,
    pub target: Target,
    pub spec: Spec,
    /// The grid values, in SI.
    pub values: Vec<f64>,
    /// The unit the axis was given in, for labels.
    pub unit: AxisUnit,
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

/// One mode at one point (its eigenvector is [`PointResult::q`]).
#[derive(Debug, Clone, Copy)]
pub struct PointMode {
    pub s: c64,
    pub frequency_rad_s: f64,
    pub damping_ratio: f64,
    pub dominant: Family,
    pub track: Option<usize>,
}

impl PointMode {
    /// The mode of eigenvalue `s`: frequency |Im s|, damping ratio −Re s/|s|
    /// (0 for s = 0), no track yet.
    fn new(s: c64, dominant: Family) -> PointMode {
        let damping_ratio = if s.norm() > 0.0 { -s.re / s.norm() + 0.0 } else { 0.0 };
        PointMode { s, frequency_rad_s: s.im.abs(), damping_ratio, dominant, track: None }
    }
}

/// All modes at one grid point.
#[derive(Debug, Clone)]
pub struct PointResult {
    pub point: usize,
    /// Values of the axes at this point (SI; rpm for the rotor speed).
    pub values: Vec<f64>,
    pub omega: f64,
    pub modes: Vec<PointMode>,
    /// The modes' eigenvectors q, unit Ã-norm, for MAC tracking, one after
    /// another in one buffer (one allocation per point, not per mode; see
    /// [`PointResult::q`]). Empty when the sweep does not track; [`Sweep::run`]
    /// frees it once the point is matched, so the results handed to its
    /// `sink` carry an empty `q`.
    pub q: Vec<c64>,
}

impl PointResult {
    /// A point from modes solved elsewhere (by [`modal::solve`](fn@crate::modal::solve::solve)),
    /// with their eigenvectors for tracking (MAC is scale-invariant, so the
    /// modes' own normalisation serves); no track ids yet.
    pub fn from_modes(point: usize, values: Vec<f64>, omega: f64, modes: &[modal::Mode]) -> PointResult {
        PointResult {
            point,
            values,
            omega,
            modes: modes.iter().map(|m| PointMode::new(c64::new(m.eigenvalue[0], m.eigenvalue[1]), m.dominant)).collect(),
            q: modes.iter().flat_map(|m| m.q.iter().copied()).collect(),
        }
    }

    /// Eigenvector of mode `k` (empty if the vectors are not kept).
    pub fn q(&self, k: usize) -> &[c64] {
        let n = self.q.len() / self.modes.len().max(1);
        self.q.get(k * n..(k + 1) * n).unwrap_or_default()
    }

    /// Keep the first `k` modes and their vectors.
    pub fn truncate(&mut self, k: usize) {
        let n = self.q.len() / self.modes.len().max(1);
        self.modes.truncate(k);
        self.q.truncate(self.modes.len() * n);
    }
}

/// Errors of a sweep point.
#[derive(Debug, Clone, thiserror::Error)]
pub enum SweepError {
    #[error("point {point}: {source}")]
    Assemble { point: usize, source: AssembleError },
    #[error("point {point}: {source}")]
    Eigen { point: usize, source: modal::EigenError },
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
    blade: crate::constraints::BladeValues,
    rows: ConditionRows,
}

/// Per-thread buffers: allocated once per worker, reused for every point.
pub struct Scratch {
    ws: Workspace,
    dws: DampedWorkspace,
    cq: Vec<c64>,
    cl: Vec<c64>,
    /// The refilled system; `n_lambda` is the number of constraint rows kept
    /// at the last refill (rows the basis satisfies are dropped, as in
    /// [`assemble`]).
    sys: RowMajor,
    q: Vec<f64>,
    params: Vec<f64>,
    /// The coefficient values of one condition.
    k: Vec<f64>,
    /// Store each mode's q in the results (tracking needs it).
    pub keep_q: bool,
    /// A point's modes and vectors before sorting, and the sort order.
    modes: Vec<PointMode>,
    qs: Vec<c64>,
    order: Vec<usize>,
    mu: Vec<f64>,
}

impl Scratch {
    /// The refilled system of the last [`Sweep::refill`], as the kernels
    /// read it.
    pub fn view(&self) -> SystemView<'_> {
        self.sys.view()
    }

    /// Start collecting a point's modes.
    fn begin(&mut self) {
        self.modes.clear();
        self.qs.clear();
    }

    /// The collected modes sorted by frequency (then real part), as in
    /// [`modal::solve`], with their vectors in the same order.
    fn finish(&mut self, n: usize) -> (Vec<PointMode>, Vec<c64>) {
        let m = &self.modes;
        self.order.clear();
        self.order.extend(0..m.len());
        self.order.sort_by(|&a, &b| m[a].frequency_rad_s.total_cmp(&m[b].frequency_rad_s).then(m[a].s.re.total_cmp(&m[b].s.re)));
        let modes = self.order.iter().map(|&i| m[i]).collect();
        let q = if self.keep_q {
            let mut q = Vec::with_capacity(self.order.len() * n);
            self.order.iter().for_each(|&i| q.extend_from_slice(&self.qs[i * n..(i + 1) * n]));
            q
        } else {
            Vec::new()
        };
        (modes, q)
    }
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
        // Validate once with the base values (stations, finiteness, counts).
        assemble(model, model.omega(), set, &base)?;
        for c in &set.conditions {
            dynamic_station |= c.station_uses_params;
            let x = c.station.eval(&base, &crate::constraints::station_values(blade, model.omega())).clamp(0.0, blade.length);
            let rows = ConditionRows::at(model, c, x).map_err(|message| AssembleError::Basis { origin: c.origin.clone(), message })?;
            conds.push(CondRows { blade: blade_values(blade, model.omega(), x), rows });
        }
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
            sys: RowMajor {
                n,
                n_lambda: nl,
                a: vec![0.0; n * n],
                b: vec![0.0; n * n],
                c: vec![0.0; n * n],
                r1: vec![0.0; nl.max(1) * n],
                r2: vec![0.0; nl.max(1) * n],
            },
            q: vec![0.0; n],
            params: self.base.clone(),
            k: Vec::with_capacity(self.set.conditions.iter().map(|c| c.terms.len()).max().unwrap_or(0)),
            keep_q: true,
            modes: Vec::with_capacity(2 * n),
            qs: Vec::with_capacity(2 * n * n),
            order: Vec::with_capacity(2 * n),
            mu: Vec::with_capacity(n),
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
            s.sys.a[i] = cache.a[i];
            s.sys.b[i] = cache.b[i];
            s.sys.c[i] = cache.c0[i] + w2 * cache.c2[i];
        }
        let nl = self.set.n_constraints();
        s.sys.r1[..nl * n].fill(0.0);
        s.sys.r2[..nl * n].fill(0.0);
        let mut undamped = cache.b.iter().all(|&v| v == 0.0);
        let mut row = 0;
        let mut m = SystemMut { n, a: &mut s.sys.a, b: &mut s.sys.b, c: &mut s.sys.c, r1: &mut s.sys.r1, r2: &mut s.sys.r2 };
        for (c, rows) in self.set.conditions.iter().zip(&cache.conds) {
            let mut bv = rows.blade;
            bv[crate::constraints::BladeSym::Omega.index()] = omega;
            s.k.clear();
            s.k.extend(c.terms.iter().map(|(_, coef)| coef.eval(&s.params, &bv)));
            if let Some(i) = s.k.iter().position(|v| !v.is_finite()) {
                return Err(AssembleError::NonFinite {
                    origin: c.origin.clone(),
                    what: format!("the coefficient of {}", c.terms[i].0),
                    value: s.k[i],
                    hint: crate::constraints::assemble::non_finite_hint(&c.origin.text),
                });
            }
            // The same row path as `assemble`.
            match add_condition(&mut m, row, c, &s.k, &rows.rows) {
                Added::Row { velocity } => {
                    undamped &= !velocity;
                    row += 1;
                }
                Added::Dropped { .. } => {}
                Added::Load { damping } => undamped &= !damping,
            }
        }
        s.sys.n_lambda = row;
        Ok(undamped)
    }

    /// Solve point `p`.
    pub fn solve_point(&self, p: usize, s: &mut Scratch, dofs: &DofMap) -> Result<PointResult, SweepError> {
        let mut params = std::mem::take(&mut s.params);
        let (omega, values) = self.point_values(p, &mut params);
        s.params = params;
        let n = self.cache.n;
        let undamped = if self.cache.dynamic_station {
            false
        } else {
            self.refill(s, omega).map_err(|source| SweepError::Assemble { point: p, source })?
        };
        let sym = undamped && is_sym(&s.sys.a, n) && is_sym(&s.sys.c, n);
        let auto = self.options.method == modal::Method::Auto;
        let damped = auto && !sym && !self.cache.dynamic_station && self.damped_kernel(s, dofs).is_ok();
        let (modes, q) = if sym && auto {
            let nl = s.sys.n_lambda;
            self.kernel(s, n, nl, dofs).map_err(|source| SweepError::Eigen { point: p, source })?;
            s.finish(n)
        } else if damped {
            s.finish(n)
        } else {
            let sys: System =
                assemble(self.model, omega, self.set, &s.params).map_err(|source| SweepError::Assemble { point: p, source })?;
            let sol = modal::solve(&sys, dofs, &self.options).map_err(|source| SweepError::Eigen { point: p, source })?;
            let mut q = Vec::new();
            let modes = sol
                .modes
                .into_iter()
                .map(|m| {
                    if s.keep_q {
                        q.extend(a_normalised(&sys.a, m.q));
                    }
                    PointMode {
                        s: c64::new(m.eigenvalue[0], m.eigenvalue[1]),
                        frequency_rad_s: m.frequency_rad_s,
                        damping_ratio: m.damping_ratio,
                        dominant: m.dominant,
                        track: None,
                    }
                })
                .collect();
            (modes, q)
        };
        Ok(PointResult { point: p, values, omega, modes, q })
    }

    /// Eigenvalues μ = ω² of the refilled undamped point (no vectors);
    /// returns how many. The per-point cost that design sweeps pay.
    pub fn kernel_eigenvalues(&self, s: &mut Scratch) -> Result<usize, FastError> {
        s.ws.solve(&s.sys.view(), false).map(|m| m.len())
    }

    /// Eigenvalues of the refilled damped point by the reduction of
    /// [`crate::modal::damped`] (no vectors); returns how many.
    pub fn damped_eigenvalues(&self, s: &mut Scratch) -> Result<usize, DampedError> {
        s.dws.solve(&s.sys.view(), false).map(|(re, _)| re.len())
    }

    /// As [`Sweep::damped_eigenvalues`], plus every eigenvector q and λ.
    pub fn damped_with_vectors(&self, s: &mut Scratch) -> Result<usize, DampedError> {
        let nl = s.sys.n_lambda;
        let m = s.dws.solve(&s.sys.view(), true)?.0.len();
        for j in 0..m {
            s.dws.vector(j, &mut s.cq, &mut s.cl[..nl]);
        }
        Ok(m)
    }

    /// Modes of the refilled damped point (one per conjugate pair), q unit
    /// in the Ã-norm, collected in the scratch for [`Scratch::finish`].
    fn damped_kernel(&self, s: &mut Scratch, dofs: &DofMap) -> Result<(), DampedError> {
        let (n, nl) = (self.cache.n, s.sys.n_lambda);
        let m = s.dws.solve(&s.sys.view(), true)?.0.len();
        let symmetric = is_sym(&s.sys.a, n) && is_sym(&s.sys.b, n) && is_sym(&s.sys.c, n);
        s.begin();
        for j in 0..m {
            let sv = s.dws.eigenvalue(j);
            let is_real = sv.im.abs() <= 1e-9 * sv.norm().max(1e-12);
            if !is_real && sv.im < 0.0 {
                continue;
            }
            s.dws.vector(j, &mut s.cq, &mut s.cl[..nl]);
            // The same polish as modal::solve, so sweeps equal `modes`.
            let sv = if symmetric { modal::damped::rayleigh_polish(&s.sys.view(), sv, &s.cq, &s.cl[..nl]) } else { sv };
            let sv = if is_real { c64::new(sv.re, 0.0) } else { sv };
            let q = &s.cq;
            let quad = |r: std::ops::Range<usize>| -> f64 {
                r.clone().map(|i| r.clone().map(|k| (q[i].conj() * s.sys.a[i * n + k] * q[k]).re).sum::<f64>()).sum()
            };
            let e = block_energies(dofs, q, |i, k| s.sys.a[i * n + k]);
            let tot = quad(0..n);
            let dominant = Family::dominant(&e);
            let scale = if tot > 0.0 { 1.0 / tot.sqrt() } else { 1.0 };
            if s.keep_q {
                s.qs.extend(s.cq.iter().map(|&v| v * scale));
            }
            s.modes.push(PointMode::new(sv, dominant));
        }
        Ok(())
    }

    /// As [`Sweep::kernel_eigenvalues`], plus every eigenvector q.
    pub fn kernel_with_vectors(&self, s: &mut Scratch) -> Result<usize, FastError> {
        let (n, nl) = (self.cache.n, s.sys.n_lambda);
        let m = s.ws.solve(&s.sys.view(), true)?.len();
        for j in 0..m {
            s.ws.vector(n, nl, j, &mut s.q);
        }
        Ok(m)
    }

    fn kernel(&self, s: &mut Scratch, n: usize, nl: usize, dofs: &DofMap) -> Result<(), modal::EigenError> {
        let mu = s.ws.solve(&s.sys.view(), true).map_err(|e| modal::EigenError::from_kernel(e, nl))?;
        s.mu.clear();
        s.mu.extend_from_slice(mu);
        let mu_max = s.mu.iter().fold(0.0f64, |a, m| a.max(m.abs()));
        s.begin();
        for j in 0..s.mu.len() {
            let m = s.mu[j];
            s.ws.vector(n, nl, j, &mut s.q);
            // Kinetic-energy fractions from the family blocks of Ã (q is
            // A-normalised by construction: qᵀÃq = 1).
            let e = block_energies(dofs, &s.q, |i, k| s.sys.a[i * n + k]);
            let dominant = Family::dominant(&e);
            for sv in roots_of(m, mu_max).into_iter().flatten() {
                if s.keep_q {
                    s.qs.extend(s.q.iter().map(|&v| c64::new(v, 0.0)));
                }
                s.modes.push(PointMode::new(sv, dominant));
            }
        }
        Ok(())
    }
}

fn is_sym(m: &[f64], n: usize) -> bool {
    is_symmetric(n, |i, j| m[i * n + j])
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
/// the first point (see [`crate::sweep::track::matches`]).
type Matches = Option<Vec<Option<usize>>>;

/// Where point p's predecessor (p − 1 along the last axis, else p −
/// `last`) is: in p's own chunk (at this index, the chunk's first point
/// being `first`), else the previous chunk's last point, or, for a 2- or
/// 3-axis grid, the latest line start before the chunk.
#[derive(Clone, Copy)]
enum Pred {
    InChunk(usize),
    PrevLast,
    LineStart,
}

fn predecessor(p: usize, last: usize, first: usize) -> Pred {
    let q = if !p.is_multiple_of(last) { p - 1 } else { p - last };
    if q >= first {
        Pred::InChunk(q - first)
    } else if !p.is_multiple_of(last) {
        Pred::PrevLast
    } else {
        Pred::LineStart
    }
}

/// A chunk's results with their track matches.
type Matched = (Vec<PointResult>, Vec<Matches>);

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

/// Progress of a sweep: called with the number of points solved so far
/// and the total (the library draws nothing; the command line draws a bar).
pub type Progress<'p> = &'p (dyn Fn(usize, usize) + Sync);

/// How [`Sweep::run`] behaves.
#[derive(Clone, Copy)]
pub struct RunOptions<'p> {
    /// Worker threads (0: rayon's default, one per core).
    pub threads: usize,
    /// Track modes across points (else every `track` stays `None`).
    pub track: bool,
    /// Keep at most this many modes per point (lowest frequencies).
    pub count: Option<usize>,
    /// Report progress after every chunk.
    pub progress: Option<Progress<'p>>,
}

impl std::fmt::Debug for RunOptions<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunOptions")
            .field("threads", &self.threads)
            .field("track", &self.track)
            .field("count", &self.count)
            .field("progress", &self.progress.is_some())
            .finish()
    }
}

impl<'a> Sweep<'a> {
    /// Solve every point in parallel, in chunks, and hand the results to
    /// `sink` in point order as soon as each chunk is done (so output can be
    /// streamed and a killed sweep leaves everything before it).
    ///
    /// A chunk goes through five stages, each a pass later than the last:
    /// solve, match (each point's modes against its predecessor's, which
    /// needs no track ids), apply (the sequential propagation of track ids),
    /// format, and write. One pass on the pool runs the stages of five
    /// chunks at once: solve chunk i, match i − 1, format i − 3 and free
    /// i − 5 in parallel, and, as one more task beside them, apply the track
    /// ids of i − 2 and write i − 4 (which is why `sink` must be `Send`).
    /// Each pass ends on a single barrier, and no core waits on tracking or
    /// output.
    ///
    /// If a point fails, nothing after it is solved, every point before it
    /// still reaches `sink` (tracked), and then its error is returned.
    pub fn run(
        &self,
        opts: RunOptions<'_>,
        format: impl Fn(&PointResult, &mut String) + Sync,
        mut sink: impl FnMut(&PointResult, &str) -> std::io::Result<()> + Send,
    ) -> Result<(), RunError> {
        use rayon::prelude::*;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(opts.threads)
            .build()
            .map_err(|e| RunError::Threads(opts.threads, e.to_string()))?;
        let total = self.grid.len();
        let dofs = self.model.dofs();
        let last = self.grid.axes.last().map(|a| a.values.len()).unwrap_or(1);
        let chunk = 512usize.max(4 * pool.current_num_threads());
        let track = opts.track;
        // One scratch per worker for the whole run (rayon's map_init would
        // build one per split task).
        let scratches: Vec<std::sync::Mutex<Scratch>> = (0..pool.current_num_threads())
            .map(|_| {
                let mut s = self.scratch();
                s.keep_q = track;
                std::sync::Mutex::new(s)
            })
            .collect();
        // A chunk's points up to the first that fails, and that failure.
        let solve = |start: usize, end: usize| -> (Vec<PointResult>, Option<SweepError>) {
            let all: Vec<Result<PointResult, SweepError>> = (start..end)
                .into_par_iter()
                // Small tasks: the pass ends on a barrier, and a large last
                // task would idle the other workers.
                .with_max_len(4)
                .map(|p| {
                    let i = rayon::current_thread_index().unwrap_or(0) % scratches.len();
                    let mut s = scratches[i].lock().unwrap_or_else(|e| e.into_inner());
                    let mut r = self.solve_point(p, &mut s, &dofs)?;
                    if let Some(k) = opts.count {
                        r.truncate(k);
                    }
                    Ok(r)
                })
                .collect();
            let mut ok = Vec::with_capacity(all.len());
            for r in all {
                match r {
                    Ok(r) => ok.push(r),
                    Err(e) => return (ok, Some(e)),
                }
            }
            (ok, None)
        };
        let match_chunk = |c: &[PointResult], prev: &Option<PointResult>, line: &Option<PointResult>| -> Vec<Matches> {
            c.par_iter()
                .with_max_len(8)
                .map(|r| {
                    if r.point == 0 {
                        return None;
                    }
                    let pm = match predecessor(r.point, last, c[0].point) {
                        Pred::InChunk(i) => c.get(i),
                        Pred::PrevLast => prev.as_ref(),
                        Pred::LineStart => line.as_ref(),
                    };
                    pm.map(|pm| crate::sweep::track::matches(pm, r))
                })
                .collect()
        };
        // Formatting also frees the eigenvectors and the matches, on the
        // workers (not on the calling thread, which would free into the
        // workers' allocator arenas).
        let format_chunk = |(mut v, found): Matched| -> Formatted {
            let (texts, ()) = rayon::join(
                || {
                    v.par_iter_mut()
                        .with_max_len(16)
                        .map(|r| {
                            // ≈ 150 bytes per CSV row: no regrowth while formatting.
                            let mut s = String::with_capacity(64 + 192 * r.modes.len());
                            format(r, &mut s);
                            r.q = Vec::new();
                            s
                        })
                        .collect()
                },
                || found.into_par_iter().with_max_len(64).for_each(drop),
            );
            (v, texts)
        };
        let mut failed: Option<SweepError> = None;
        // The whole pipeline runs on the pool, so a pass starts without
        // waking a thread from outside it (in a VM, a woken thread placed
        // beside its waker waited ≈ 0.3 ms per pass for the CPU).
        let piped = pool.install(|| -> Result<(), RunError> {
            // Pipeline state: a chunk moves one slot per pass.
            let mut solved: Option<Vec<PointResult>> = None;
            let mut matched: Option<Matched> = None;
            let mut applied: Option<Matched> = None;
            let mut formatted: Option<Formatted> = None;
            let mut written: Option<Formatted> = None;
            // Copies (with q) that the match stage needs from earlier chunks,
            // and copies (with track ids) that the apply stage needs.
            let (mut match_prev, mut match_line): (Option<PointResult>, Option<PointResult>) = (None, None);
            let (mut apply_prev, mut apply_line): (Option<Vec<PointMode>>, Option<Vec<PointMode>>) = (None, None);
            let mut next_id = 0usize;
            let mut start = 0;
            while start < total || solved.is_some() || matched.is_some() || applied.is_some() || formatted.is_some() {
                let end = (start + chunk).min(total);
                let to_match = solved.take();
                let to_apply = matched.take();
                let to_format = applied.take();
                let to_write = formatted.take();
                let to_free = written.take();
                let (mp, ml) = (&match_prev, &match_line);
                // The pool's share of a pass: every stage that can run in parallel.
                let parallel = || {
                    rayon::join(
                        || (start < end).then(|| solve(start, end)),
                        || {
                            rayon::join(
                                || {
                                    to_match.map(|c| {
                                        let found = if track { match_chunk(&c, mp, ml) } else { Vec::new() };
                                        (c, found)
                                    })
                                },
                                || {
                                    rayon::join(
                                        || to_format.map(format_chunk),
                                        || {
                                            // Freed by the workers whose allocator arenas hold them.
                                            if let Some((r, t)) = to_free {
                                                r.into_par_iter().with_max_len(64).for_each(drop);
                                                t.into_par_iter().with_max_len(64).for_each(drop);
                                            }
                                        },
                                    )
                                },
                            )
                        },
                    )
                };
                // The sequential share: track ids (sequential by nature) and
                // output. It is one task beside the parallel ones, so it never
                // oversubscribes the cores, and no thread outside the pool has
                // to be woken between passes.
                let serial_part = || -> (Option<Matched>, std::io::Result<()>, Option<Formatted>) {
                    let applied = to_apply.map(|(mut c, found)| {
                        if track {
                            let first = c.first().map(|r| r.point).unwrap_or(0);
                            for (k, m) in found.iter().enumerate() {
                                let (before, rest) = c.split_at_mut(k);
                                let p = rest[0].point;
                                match m {
                                    None => crate::sweep::track::start(&mut rest[0].modes, &mut next_id),
                                    Some(m) => {
                                        let pm = match predecessor(p, last, first) {
                                            Pred::InChunk(i) => Some(before[i].modes.as_slice()),
                                            Pred::PrevLast => apply_prev.as_deref(),
                                            Pred::LineStart => apply_line.as_deref(),
                                        };
                                        crate::sweep::track::apply(pm.unwrap_or_default(), &mut rest[0].modes, m, &mut next_id);
                                    }
                                }
                            }
                            if let Some(r) = c.iter().rev().find(|r| r.point.is_multiple_of(last)) {
                                apply_line = Some(r.modes.clone());
                            }
                            apply_prev = c.last().map(|r| r.modes.clone());
                        }
                        // The matches go back to the pool to be freed.
                        (c, found)
                    });
                    let mut w = Ok(());
                    if let Some((results, texts)) = &to_write {
                        for (r, t) in results.iter().zip(texts) {
                            w = sink(r, t);
                            if w.is_err() {
                                break;
                            }
                        }
                    }
                    (applied, w, to_write)
                };
                // With one thread, the two shares simply run one after the other.
                let ((new_solved, (new_matched, (new_formatted, ()))), (new_applied, w, done)) = rayon::join(parallel, serial_part);
                w?;
                written = done;
                formatted = new_formatted;
                applied = new_applied;
                if let Some((c, found)) = new_matched {
                    if track {
                        // The next match stage's predecessors from this chunk.
                        if let Some(r) = c.iter().rev().find(|r| r.point.is_multiple_of(last)) {
                            match_line = Some(r.clone());
                        }
                        match_prev = c.last().cloned();
                    }
                    matched = Some((c, found));
                }
                if let Some((ok, err)) = new_solved {
                    if let Some(report) = opts.progress {
                        report(start + ok.len(), total);
                    }
                    if !ok.is_empty() {
                        solved = Some(ok);
                    }
                    start = end;
                    if let Some(e) = err {
                        // Solve nothing more, but finish (and write) every
                        // point before the one that failed.
                        failed = Some(e);
                        start = total;
                    }
                }
            }
            Ok(())
        });
        piped?;
        match failed {
            Some(e) => Err(e.into()),
            None => Ok(()),
        }
    }
}
