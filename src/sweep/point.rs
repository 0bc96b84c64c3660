//! Design sweeps over parameter grids (Sec. II.C's motivation): A, B, C0
//! and C2 are built once; per point only the condition and load rows are
//! refilled from rows cached at compile time (no parsing, no quadrature),
//! and the undamped problem goes through the allocation-free kernel of
//! [`crate::modal::undamped`], the damped one through that of [`crate::modal::damped`] (with
//! the same fallback to the full pencil as [`modal::solve`](fn@crate::modal::solve::solve)). Points are solved in parallel (rayon) and streamed out
//! in order; modes are tracked between neighbouring points by MAC and
//! eigenvalue continuity (see [`crate::sweep::track`]).

//!
//! This module holds one point's work: [`Sweep`], its cached rows, the
//! per-worker [`Scratch`], the refill and the kernels.

use super::grid::{Grid, Target};
use crate::constraints::assemble::row_major as flat;
use crate::constraints::assemble::{add_condition, assemble, Added, AssembleError, ConditionRows, RowMajor, System, SystemMut, SystemView};
use crate::constraints::{blade_values, ConstraintSet};
use crate::modal::blocks::same_bits;
use crate::modal::damped::{DampedError, DampedWorkspace};
use crate::modal::describe::{block_energies, is_artefact, is_real, is_symmetric, roots_of, Kind, ARTEFACT_STEP, ARTEFACT_THRESHOLD};
use crate::modal::undamped::{FastError, Workspace};
use crate::modal::{self, FamilyRef, Options};
use crate::model::structural::StructuralModel;
use crate::model::DofMap;
use faer::c64;

/// One mode at one point (its eigenvector is [`PointResult::q`]).
#[derive(Debug, Clone, Copy)]
pub struct PointMode {
    pub s: c64,
    pub frequency_rad_s: f64,
    pub damping_ratio: f64,
    /// The family with the largest kinetic-energy fraction, through its
    /// component.
    pub dominant: FamilyRef,
    /// A blade mode, or an artefact root of a damped natural condition.
    pub kind: Kind,
    pub track: Option<usize>,
    /// As [`crate::modal::Mode::stable`]: Re s ≤ 1e-9 |s| (a full solve's
    /// judgement where it made one).
    pub stable: bool,
    /// A rotor's mode: its hub share and multiblade pattern (the rotor
    /// columns of [`crate::sweep::table::ROTOR`]); None for a blade's.
    pub rotor: Option<RotorCells>,
}

/// What a rotor sweep's row adds: the hub coordinates' share of the
/// mode's kinetic energy, and the blades' pattern with a translating
/// hub's whirl ([`crate::rotor::Rotor::pattern`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorCells {
    pub hub: f64,
    pub pattern: Option<crate::rotor::PatternShare>,
}

impl PointMode {
    /// The mode of eigenvalue `s`: frequency |Im s|, damping ratio −Re s/|s|
    /// (0 for s = 0), no track yet.
    fn new(s: c64, dominant: FamilyRef) -> PointMode {
        let norm = s.norm();
        let damping_ratio = if norm > 0.0 { -s.re / norm + 0.0 } else { 0.0 };
        PointMode {
            s,
            frequency_rad_s: s.im.abs(),
            damping_ratio,
            dominant,
            kind: Kind::Blade,
            track: None,
            stable: s.re <= 1e-9 * norm,
            rotor: None,
        }
    }

    /// f = ω / 2π, in Hz: the `frequency_hz` column of every sweep output.
    pub fn frequency_hz(&self) -> f64 {
        self.frequency_rad_s / (2.0 * std::f64::consts::PI)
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
    /// Whether a blade mode here is unstable (not [`PointMode::stable`]).
    pub fn unstable(&self) -> bool {
        self.modes.iter().any(|m| m.kind == Kind::Blade && !m.stable)
    }

    /// ω / Ω of mode `m` at this point (the `per_rev` column); none at
    /// Ω = 0.
    pub fn per_rev(&self, m: &PointMode) -> Option<f64> {
        (self.omega > 0.0).then(|| m.frequency_rad_s / self.omega)
    }

    /// A point from modes solved elsewhere (by [`modal::solve`](fn@crate::modal::solve::solve)),
    /// with their eigenvectors for tracking (MAC is scale-invariant, so the
    /// modes' own normalisation serves); no track ids yet.
    pub fn from_modes(point: usize, values: Vec<f64>, omega: f64, modes: &[modal::Mode]) -> PointResult {
        PointResult {
            point,
            values,
            omega,
            modes: modes
                .iter()
                .map(|m| PointMode {
                    kind: m.kind,
                    stable: m.stable,
                    ..PointMode::new(c64::new(m.eigenvalue[0], m.eigenvalue[1]), m.dominant)
                })
                .collect(),
            q: modes.iter().flat_map(|m| m.q.iter().copied()).collect(),
        }
    }

    /// Eigenvector of mode `k` (empty if the vectors are not kept).
    pub fn q(&self, k: usize) -> &[c64] {
        let n = self.q.len() / self.modes.len().max(1);
        self.q.get(k * n..(k + 1) * n).unwrap_or_default()
    }

    /// Drop the artefact roots and their vectors.
    pub fn drop_artefacts(&mut self) {
        // In place: no allocation per point.
        let n = self.q.len() / self.modes.len().max(1);
        let mut kept = 0;
        for i in 0..self.modes.len() {
            if self.modes[i].kind == Kind::Blade {
                self.modes[kept] = self.modes[i];
                if n > 0 {
                    self.q.copy_within(i * n..(i + 1) * n, kept * n);
                }
                kept += 1;
            }
        }
        self.modes.truncate(kept);
        self.q.truncate(kept * n);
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
    #[error("point {point}: {source}")]
    Rotor { point: usize, source: Box<crate::rotor::RotorError> },
}

/// A compiled sweep: model, set, base parameters and cached rows.
pub struct Sweep<'a> {
    pub model: &'a StructuralModel,
    pub set: &'a ConstraintSet,
    pub base: Vec<f64>,
    pub grid: Grid,
    pub options: Options,
    /// Keep the artefact roots of damped natural conditions in the results
    /// (labelled [`Kind::Artefact`]); by default they are dropped before
    /// counting and tracking.
    pub show_artefacts: bool,
    /// A rotor of the set's blade: each point solves it, rebound there
    /// ([`crate::rotor::Rotor::bound`]), instead of one blade.
    pub rotor: Option<&'a crate::rotor::Rotor>,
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
    /// B of the blade is zero (no structural damping): a point is then
    /// undamped unless its loads or rows add velocity terms.
    b_zero: bool,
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
    /// The modes a point keeps, lowest first (None: all); a rotor point
    /// takes its hub shares, patterns and vectors for those only.
    pub count: Option<usize>,
    /// A point's modes and vectors before sorting, and the sort order.
    modes: Vec<PointMode>,
    qs: Vec<c64>,
    order: Vec<usize>,
    mu: Vec<f64>,
    /// R2 while the artefact test scales it, its own workspace (sized once,
    /// like the other), and the roots it gives.
    r2_saved: Vec<f64>,
    dws_perturbed: DampedWorkspace,
    perturbed: Vec<c64>,
    /// Whether Ã, B̃ and C̃ were symmetric at their last tests, with the
    /// copies they were tested as: a sweep keeps Ã (and over a condition
    /// parameter C̃ too), and the same matrix gives the same answer.
    sym_a: SymmetryMemo,
    sym_b: SymmetryMemo,
    sym_c: SymmetryMemo,
    /// Per block of the damped and of the undamped kernel, its modes as
    /// described at one of its solves.
    described: Vec<Described<(c64, bool, FamilyRef)>>,
    described_undamped: Vec<Described<FamilyRef>>,
    /// The map of components and families both were described under (the
    /// families depend on it).
    described_dofs: Option<DofMap>,
}

/// Whether a matrix was symmetric ([`is_symmetric`]) at its last test, and
/// the copy it was tested as.
#[derive(Debug, Clone, Default)]
struct SymmetryMemo {
    known: Option<bool>,
    copy: Vec<f64>,
}

impl SymmetryMemo {
    fn test(&mut self, m: &[f64], n: usize) -> bool {
        if let Some(known) = self.known {
            if same_bits(&self.copy, m) {
                return known;
            }
        }
        let sym = is_sym(m, n);
        self.copy.clear();
        self.copy.extend_from_slice(m);
        self.known = Some(sym);
        sym
    }
}

/// The modes of one block described at its solve `stamp`
/// ([`DampedWorkspace::origin`], [`Workspace::origin`]), on its
/// coordinates, with the whole system's symmetry and row count: per
/// eigenvalue of the block, what was found for it (damped: the polished s,
/// the artefact flag and the dominant family; undamped: the dominant
/// family). A block the next point keeps has the same eigenpairs on the
/// same entries of Ã, B̃, C̃ and rows, which the polish and the energies
/// read only (q and λ vanish off the block), so its modes are not polished
/// and described again.
#[derive(Debug, Clone)]
struct Described<T> {
    stamp: u64,
    coords: Vec<usize>,
    symmetric: bool,
    nl: usize,
    modes: Vec<Option<T>>,
}

impl<T: Copy> Described<T> {
    /// What is known of eigenvalue `jj` of block `k` under this key, in
    /// `memo` (grown as needed); the block's entries start afresh when the
    /// key changed.
    fn entry<'m>(memo: &'m mut Vec<Described<T>>, k: usize, jj: usize, key: (u64, &[usize], bool, usize)) -> &'m mut Option<T> {
        let (stamp, coords, symmetric, nl) = key;
        if memo.len() <= k {
            memo.resize_with(k + 1, || Described { stamp: 0, coords: Vec::new(), symmetric: false, nl: 0, modes: Vec::new() });
        }
        let d = &mut memo[k];
        if d.stamp != stamp || d.symmetric != symmetric || d.nl != nl || d.coords.as_slice() != coords {
            d.stamp = stamp;
            d.symmetric = symmetric;
            d.nl = nl;
            d.coords.clear();
            d.coords.extend_from_slice(coords);
            d.modes.clear();
        }
        if d.modes.len() <= jj {
            d.modes.resize(jj + 1, None);
        }
        &mut d.modes[jj]
    }
}

impl Scratch {
    /// The refilled system of the last [`Sweep::refill`], as the kernels
    /// read it.
    pub fn view(&self) -> SystemView<'_> {
        self.sys.view()
    }

    /// Ã and C̃ of the refilled system are symmetric (to 1e-13 of their
    /// norm; [`is_symmetric`]), each tested again only when it changed.
    fn symmetric_system(&mut self, n: usize) -> bool {
        self.sym_a.test(&self.sys.a[..n * n], n) && self.sym_c.test(&self.sys.c[..n * n], n)
    }

    /// B̃ of the refilled system is symmetric (as [`Scratch::symmetric_system`]).
    fn symmetric_damping(&mut self, n: usize) -> bool {
        self.sym_b.test(&self.sys.b[..n * n], n)
    }

    /// Uncoupled blocks the last undamped kernel solve went through
    /// ([`Workspace::blocks`]).
    pub fn undamped_blocks(&self) -> usize {
        self.ws.blocks()
    }

    /// Blocks of the last undamped and damped kernel solves that kept
    /// their previous solve ([`Workspace::kept_blocks`],
    /// [`DampedWorkspace::kept_blocks`]).
    pub fn kept_blocks(&self) -> (usize, usize) {
        (self.ws.kept_blocks(), self.dws.kept_blocks())
    }

    /// Drop the kernels' cached factorisations of Ã and C̃ and the blocks'
    /// kept solutions (see [`crate::modal::undamped`] and
    /// [`crate::modal::damped`]): the next point pays the full cost.
    pub fn forget(&mut self) {
        self.ws.forget();
        self.dws.forget();
        self.dws_perturbed.forget();
    }

    /// Drop the blocks' kept solutions but keep the factorisations: the next
    /// point pays what a point whose rows changed in every block costs.
    pub fn forget_solutions(&mut self) {
        self.ws.forget_solutions();
        self.dws.forget();
        self.dws_perturbed.forget();
    }

    /// Forget the kept descriptions when `dofs` is not the map they were
    /// made with.
    fn describe_with(&mut self, dofs: &DofMap) {
        if self.described_dofs.as_ref() != Some(dofs) {
            self.described.clear();
            self.described_undamped.clear();
            self.described_dofs = Some(dofs.clone());
        }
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
        let by = |a: &PointMode, b: &PointMode| a.frequency_rad_s.total_cmp(&b.frequency_rad_s).then(a.s.re.total_cmp(&b.s.re));
        self.order.clear();
        self.order.extend(0..m.len());
        // The undamped kernel's modes come in order already; a stable sort
        // of a sorted list leaves it as it is.
        if !m.is_sorted_by(|a, b| by(a, b).is_le()) {
            self.order.sort_by(|&a, &b| by(&m[a], &m[b]));
        }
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

/// A full solve's modes as a point's, with their eigenvectors
/// Ã-normalised for tracking when `keep_q`.
fn solution_modes(a: &faer::Mat<f64>, sol: modal::Solution, keep_q: bool) -> (Vec<PointMode>, Vec<c64>) {
    let mut q = Vec::new();
    let modes = sol
        .modes
        .into_iter()
        .map(|m| {
            if keep_q {
                q.extend(a_normalised(a, m.q));
            }
            PointMode {
                s: c64::new(m.eigenvalue[0], m.eigenvalue[1]),
                frequency_rad_s: m.frequency_rad_s,
                damping_ratio: m.damping_ratio,
                dominant: m.dominant,
                kind: m.kind,
                track: None,
                stable: m.stable,
                rotor: None,
            }
        })
        .collect();
    (modes, q)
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
        // A joint whose station moves changes the model itself: each point
        // then takes the full path with the model rebuilt for its joints.
        dynamic_station |= set.joints.iter().any(|j| j.station_uses_params);
        for c in &set.conditions {
            dynamic_station |= c.station_uses_params;
            let x = c.station.eval(&base, &crate::constraints::station_values(blade, model.omega())).clamp(0.0, blade.length);
            let x = crate::constraints::assemble::snap_to_joint(model, x);
            let rows = ConditionRows::at(model, c, x).map_err(|message| AssembleError::Basis { origin: c.origin.clone(), message })?;
            conds.push(CondRows { blade: blade_values(blade, model.omega(), x), rows });
        }
        Ok(Sweep {
            model,
            set,
            base,
            grid,
            options,
            show_artefacts: false,
            rotor: None,
            cache: Cache {
                n,
                a: flat(&model.a),
                b_zero: flat(&model.b).iter().all(|&v| v == 0.0),
                b: flat(&model.b),
                c0: flat(&model.c0),
                c2: flat(&model.c2),
                conds,
                dynamic_station,
            },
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
                stiff: Vec::new(),
            },
            q: vec![0.0; n],
            params: self.base.clone(),
            k: Vec::with_capacity(self.set.conditions.iter().map(|c| c.terms.len()).max().unwrap_or(0)),
            keep_q: true,
            count: None,
            modes: Vec::with_capacity(2 * n),
            qs: Vec::with_capacity(2 * n * n),
            order: Vec::with_capacity(2 * n),
            mu: Vec::with_capacity(n),
            r2_saved: Vec::with_capacity(nl * n),
            dws_perturbed: DampedWorkspace::new(n),
            perturbed: Vec::with_capacity(2 * n),
            sym_a: SymmetryMemo::default(),
            sym_b: SymmetryMemo::default(),
            sym_c: SymmetryMemo::default(),
            described: Vec::new(),
            described_undamped: Vec::new(),
            described_dofs: None,
        }
    }

    /// Parameters and Ω of point `p` into `params`; returns (Ω, axis values).
    fn point_values(&self, p: usize, params: &mut [f64]) -> (f64, Vec<f64>) {
        // Any number of axes (a 4-axis grid panicked on a fixed [_; 3]);
        // up to MAX_AXES without an allocation per point.
        let n_axes = self.grid.axes.len();
        let (mut small, mut big) = ([0usize; super::grid::MAX_AXES], Vec::new());
        let idx: &mut [usize] = if n_axes <= small.len() {
            &mut small[..n_axes]
        } else {
            big.resize(n_axes, 0);
            &mut big
        };
        self.grid.indices(p, idx);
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
        s.sys.a[..n * n].copy_from_slice(&cache.a[..n * n]);
        s.sys.b[..n * n].copy_from_slice(&cache.b[..n * n]);
        for ((c, &c0), &c2) in s.sys.c[..n * n].iter_mut().zip(&cache.c0[..n * n]).zip(&cache.c2[..n * n]) {
            *c = c0 + w2 * c2;
        }
        let distributed_damping = crate::constraints::assemble::add_distributed_terms(
            self.model,
            self.set,
            &s.params,
            omega,
            [&mut s.sys.a[..n * n], &mut s.sys.b[..n * n], &mut s.sys.c[..n * n]],
        )?;
        let nl = self.set.n_constraints();
        s.sys.r1[..nl * n].fill(0.0);
        s.sys.r2[..nl * n].fill(0.0);
        let mut undamped = cache.b_zero && !distributed_damping;
        let mut row = 0;
        s.sys.stiff.clear();
        let mut m = SystemMut {
            n,
            a: &mut s.sys.a,
            b: &mut s.sys.b,
            c: &mut s.sys.c,
            r1: &mut s.sys.r1,
            r2: &mut s.sys.r2,
            stiff: &mut s.sys.stiff,
            omega2: w2,
        };
        // Loads, then rows, as `assemble` does.
        for pass_loads in [true, false] {
            for (ci, (c, rows)) in self.set.conditions.iter().zip(&cache.conds).enumerate() {
                if matches!(c.kind, crate::constraints::ConditionKind::Load { .. }) != pass_loads {
                    continue;
                }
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
                match add_condition(&mut m, row, ci, c, &s.k, &rows.rows) {
                    Added::Row { velocity, .. } => {
                        undamped &= !velocity;
                        row += 1;
                    }
                    Added::Dropped { .. } => {}
                    Added::Load { damping } => undamped &= !damping,
                }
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
        if let Some(rotor) = self.rotor {
            return self.rotor_point(rotor, p, s, omega, values);
        }
        let n = self.cache.n;
        let undamped = if self.cache.dynamic_station {
            false
        } else {
            self.refill(s, omega).map_err(|source| SweepError::Assemble { point: p, source })?
        };
        let sym = undamped && s.symmetric_system(n);
        let auto = self.options.method == modal::Method::Auto;
        let kernel_splits = sym && auto;
        if !kernel_splits && !s.sys.stiff.is_empty() {
            // Only the undamped kernel splits stiff springs off; the damped
            // kernel gets them back in C̃ (as `modal::solve` does).
            for sp in std::mem::take(&mut s.sys.stiff) {
                for i in 0..n {
                    for j in 0..n {
                        s.sys.c[i * n + j] += sp.k * sp.s[i] * sp.s[j];
                    }
                }
            }
        }
        let damped = auto && !sym && !self.cache.dynamic_station && self.damped_kernel(s, dofs).is_ok();
        let (modes, q) = if sym && auto {
            let nl = s.sys.n_lambda;
            self.kernel(s, n, nl, dofs).map_err(|source| SweepError::Eigen { point: p, source })?;
            s.finish(n)
        } else if damped {
            s.finish(n)
        } else {
            let model = crate::constraints::assemble::jointed(self.model, self.set, &s.params)
                .map_err(|source| SweepError::Assemble { point: p, source })?;
            let sys: System = assemble(&model, omega, self.set, &s.params).map_err(|source| SweepError::Assemble { point: p, source })?;
            let sol = modal::solve(&sys, dofs, &self.options).map_err(|source| SweepError::Eigen { point: p, source })?;
            solution_modes(&sys.a, sol, s.keep_q)
        };
        Ok(self.result(p, values, omega, modes, q))
    }

    /// The point's result, without the artefact roots unless they are shown.
    fn result(&self, point: usize, values: Vec<f64>, omega: f64, modes: Vec<PointMode>, q: Vec<c64>) -> PointResult {
        let mut r = PointResult { point, values, omega, modes, q };
        if !self.show_artefacts && r.modes.iter().any(|m| m.kind == Kind::Artefact) {
            r.drop_artefacts();
        }
        r
    }

    /// Point `p` of a rotor sweep: the rotor at the point's parameters and
    /// speed, its full system solved (`modal::solve`), its eigenvectors
    /// Ã-normalised for tracking as a blade's.
    fn rotor_point(
        &self,
        rotor: &crate::rotor::Rotor,
        p: usize,
        s: &Scratch,
        omega: f64,
        values: Vec<f64>,
    ) -> Result<PointResult, SweepError> {
        let err = |e: crate::rotor::RotorError| SweepError::Rotor { point: p, source: Box::new(e) };
        let overrides: Vec<(String, f64)> = self.set.params.iter().zip(&s.params).map(|(q, &v)| (q.name.clone(), v)).collect();
        let r = rotor.bound(&overrides, Some(omega * 30.0 / std::f64::consts::PI)).map_err(err)?;
        let (sys, mut sol) = if r.periodic() {
            // Floquet exponents on the averaged rotor's modes.
            let sys = r.averaged().system().map_err(err)?;
            let (sol, _) = r.solve_periodic(&self.options, &crate::rotor::FloquetOptions::default()).map_err(err)?;
            (sys, sol)
        } else {
            let sys = r.system().map_err(err)?;
            let dofs = r.dofs().map_err(err)?;
            let sol = r.solve_system(&sys, &dofs, &self.options).map_err(err)?;
            (sys, sol)
        };
        // The modes the point keeps (as `result` and the run's count would
        // leave them), before their cells and vectors are taken.
        if !self.show_artefacts {
            sol.modes.retain(|m| m.kind != Kind::Artefact);
        }
        if let Some(k) = s.count {
            sol.modes.truncate(k);
        }
        let cells: Vec<RotorCells> = sol.modes.iter().map(|m| RotorCells { hub: m.fractions.hub(), pattern: r.pattern(m) }).collect();
        let (mut modes, q) = solution_modes(&sys.a, sol, s.keep_q);
        for (m, c) in modes.iter_mut().zip(cells) {
            m.rotor = Some(c);
        }
        Ok(self.result(p, values, omega, modes, q))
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
        let symmetric = s.symmetric_system(n) && s.symmetric_damping(n);
        s.describe_with(dofs);
        s.begin();
        for j in 0..m {
            let sv = s.dws.eigenvalue(j);
            let real = is_real(sv);
            if sv.im < 0.0 && !real {
                continue;
            }
            let (k, jj, stamp) = s.dws.origin(j);
            let slot = Described::entry(&mut s.described, k, jj, (stamp, s.dws.coords(k), symmetric, nl));
            let known = *slot;
            if known.is_none() || s.keep_q {
                s.dws.vector(j, &mut s.cq, &mut s.cl[..nl]);
            }
            let (sv, artefact, dominant) = match known {
                Some(m) => m,
                None => {
                    // The same polish as modal::solve, so sweeps equal `modes`; with it
                    // the root's sensitivity to R2 (the artefact test, no extra solve).
                    let (sv, artefact) = if symmetric {
                        let (p, sens) = modal::damped::polish_and_sensitivity(&s.sys.view(), sv, &s.cq, &s.cl[..nl]);
                        (p, nl > 0 && sens.re < ARTEFACT_THRESHOLD)
                    } else {
                        (sv, false)
                    };
                    let sv = if real { c64::new(sv.re, 0.0) } else { sv };
                    let e = block_energies(dofs, &s.cq, a_rows(&s.sys.a, n));
                    let mode = (sv, artefact, e.dominant());
                    *slot = Some(mode);
                    mode
                }
            };
            let q = &s.cq;
            let quad = |r: std::ops::Range<usize>| -> f64 {
                r.clone().map(|i| r.clone().map(|k| (q[i].conj() * s.sys.a[i * n + k] * q[k]).re).sum::<f64>()).sum()
            };
            if s.keep_q {
                // Unit Ã-norm for MAC tracking (not needed without tracking).
                let tot = quad(0..n);
                let scale = if tot > 0.0 { 1.0 / tot.sqrt() } else { 1.0 };
                s.qs.extend(s.cq.iter().map(|&v| v * scale));
            }
            let kind = if artefact { Kind::Artefact } else { Kind::Blade };
            s.modes.push(PointMode { kind, ..PointMode::new(sv, dominant) });
        }
        if nl > 0 && !symmetric {
            // Not symmetric: the artefact test by a forward difference, the
            // roots again with every velocity row scaled by 1 + h (rows
            // restored bit for bit).
            s.r2_saved.clear();
            s.r2_saved.extend_from_slice(&s.sys.r2[..nl * n]);
            s.sys.r2[..nl * n].iter_mut().for_each(|v| *v *= 1.0 + ARTEFACT_STEP);
            let solved = s.dws_perturbed.solve(&s.sys.view(), false).map(|(re, im)| {
                s.perturbed.clear();
                s.perturbed.extend(re.iter().zip(im).map(|(&r, &i)| c64::new(r, i)));
            });
            s.sys.r2[..nl * n].copy_from_slice(&s.r2_saved);
            solved?;
            for m in s.modes.iter_mut() {
                if is_artefact(m.s, &s.perturbed) {
                    m.kind = Kind::Artefact;
                }
            }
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
        s.describe_with(dofs);
        s.begin();
        for j in 0..s.mu.len() {
            let m = s.mu[j];
            // A kept block's modes keep their family (see `Described`).
            let (k, jj, stamp) = s.ws.origin(j);
            let slot = Described::entry(&mut s.described_undamped, k, jj, (stamp, s.ws.coords(k), true, nl));
            let known = *slot;
            if known.is_none() || s.keep_q {
                s.ws.vector(n, nl, j, &mut s.q);
            }
            let dominant = match known {
                Some(f) => f,
                None => {
                    // Kinetic-energy fractions from the family blocks of Ã (q is
                    // A-normalised by construction: qᵀÃq = 1).
                    let e = block_energies(dofs, &s.q, a_rows(&s.sys.a, n));
                    let f = e.dominant();
                    *slot = Some(f);
                    f
                }
            };
            for sv in roots_of(m, s.ws.scale_of(j)).into_iter().flatten() {
                if s.keep_q {
                    s.qs.extend(s.q.iter().map(|&v| c64::new(v, 0.0)));
                }
                s.modes.push(PointMode::new(sv, dominant));
            }
        }
        Ok(())
    }
}

/// The rows of the n × n row-major `a` as [`block_energies`] reads them.
fn a_rows<'a>(a: &'a [f64], n: usize) -> impl Fn(usize, std::ops::Range<usize>) -> std::iter::Copied<std::slice::Iter<'a, f64>> + 'a {
    move |i, r| a[i * n + r.start..i * n + r.end].iter().copied()
}

fn is_sym(m: &[f64], n: usize) -> bool {
    is_symmetric(n, |i, j| m[i * n + j])
}

/// Scale q to unit Ã-norm (qᴴÃq = 1) for MAC comparisons.
fn a_normalised(a: &faer::Mat<f64>, mut q: Vec<c64>) -> Vec<c64> {
    // Over the entries where q ≠ 0 (a block's vector, a rotor's mode of
    // one blade family): the same sum in the same order, less exact zeros.
    let zero = c64::new(0.0, 0.0);
    let on: Vec<usize> = (0..q.len()).filter(|&j| q[j] != zero).collect();
    let mut acc = 0.0;
    for &i in &on {
        for &j in &on {
            acc += (q[i].conj() * a[(i, j)] * q[j]).re;
        }
    }
    if acc > 0.0 {
        let s = 1.0 / acc.sqrt();
        q.iter_mut().for_each(|v| *v *= s);
    }
    q
}
