//! A modes request and its report: which modes are listed, their error
//! estimates, the refinement of automatic coordinates, and the notices of
//! the solve. Every front end lists, numbers and estimates modes this way.

use crate::error::{Error, RequestProblem};
use crate::front::notice::Notice;
use crate::front::problem::{rotor_error, study_error};
use crate::modal::{Kind, Method, Mode, Solution};
use crate::model::blade::Coordinates;
use crate::rotor::{PatternShare, Rotor};
use crate::study::{instability_unresolved, ErrorEstimates, Rung, Rungs, Study, StudyError};
use crate::sweep::table::{Cell, CellKind};

/// The tolerance of automatic coordinates when none is given.
pub const DEFAULT_TOL: f64 = 1e-4;

/// What to list.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ModesRequest {
    /// The first `count` listed modes (None: all).
    pub count: Option<usize>,
    /// Grow the series until every listed mode's estimate is within the
    /// tolerance (needs [`Self::count`]).
    pub auto: bool,
    /// The tolerance of [`Self::auto`] ([`DEFAULT_TOL`] when None).
    pub tol: Option<f64>,
    /// Also list the artefact roots of damped natural conditions.
    pub show_artefacts: bool,
}

/// The answer to a [`ModesRequest`].
#[derive(Debug, Clone)]
pub struct ModesReport {
    /// The study solved last (with the coordinates automatic refinement
    /// reached).
    pub study: Study,
    /// The listed modes, numbered from 1 in this order.
    pub modes: Vec<Mode>,
    /// The error estimate of each listed mode (None: no partner in the
    /// finer solve, or no finer solve).
    pub estimates: Vec<Option<f64>>,
    /// The coordinates of the estimate's first finer solve.
    pub refined: Option<Coordinates>,
    /// The coordinates of its second (None at the cap).
    pub finer: Option<Coordinates>,
    /// Why the estimate's finer solve failed, when it did.
    pub estimate_failed: Option<String>,
    pub method: Method,
    /// The notices of the solve, in the order they are shown.
    pub notices: Vec<Notice>,
    /// The rotor solved (with the coordinates refinement reached), when the
    /// request was [`ModesRequest::run_rotor`].
    pub rotor: Option<Rotor>,
    /// A rotor's listed modes' multiblade patterns ([`Rotor::pattern`];
    /// None where the blades do not move); empty for a blade.
    pub patterns: Vec<Option<PatternShare>>,
}

/// One row of the modes table: listed mode `k` (from 0) and its error
/// estimate.
#[derive(Debug, Clone, Copy)]
pub struct ModeRow<'a> {
    pub mode: &'a Mode,
    pub k: usize,
    pub estimate: Option<f64>,
    /// A rotor's mode's multiblade pattern.
    pub pattern: Option<PatternShare>,
}

/// One column of the modes table: its name (the CSV header and array
/// name), its unit (the JSON's `units`), what its cells are, its cell in a
/// row, and how the text table for people shows it (None: not shown).
#[derive(Clone, Copy)]
pub struct ModeColumn {
    pub name: &'static str,
    pub unit: &'static str,
    pub kind: CellKind,
    pub cell: fn(&ModeRow<'_>) -> Cell,
    pub text: Option<TextColumn>,
}

/// How the text table shows a column: its header, width (right-aligned
/// unless `left`), the spaces before it, and the form of its cells.
#[derive(Debug, Clone, Copy)]
pub struct TextColumn {
    pub header: &'static str,
    pub width: usize,
    pub left: bool,
    pub gap: usize,
    pub form: TextForm,
}

/// The form of a text-table cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TextForm {
    /// A whole number.
    Index,
    /// Scientific, with this many decimals (`-2.307713e0`).
    Sci(usize),
    /// Fixed with this many decimals, scientific when very large or small;
    /// `-` for a missing value.
    FixedOrExp(usize),
    /// A fraction as a percentage with one decimal.
    Percent,
    /// A name; an artefact root's row shows `artefact`.
    Family,
}

const fn text(header: &'static str, width: usize, gap: usize, form: TextForm) -> Option<TextColumn> {
    Some(TextColumn { header, width, left: false, gap, form })
}

impl std::fmt::Debug for ModeColumn {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "ModeColumn({}, {})", self.name, self.unit)
    }
}

/// The one definition of the modes table: the CLI's CSV, its text table
/// (headers, widths, forms), the units of its JSON and Python's
/// `Modes.to_pandas` are taken from it (the JSON carries more per mode than
/// a row: the eigenvector, the reactions, the joint loads).
pub const MODES_TABLE: [ModeColumn; 14] = [
    ModeColumn {
        name: "mode",
        unit: "1",
        kind: CellKind::Index,
        cell: |r| Cell::Index(r.k + 1),
        text: text("mode", 4, 0, TextForm::Index),
    },
    ModeColumn {
        name: "eigenvalue_re",
        unit: "1/s",
        kind: CellKind::Num,
        cell: |r| Cell::Num(r.mode.eigenvalue[0]),
        text: text("Re s (1/s)", 13, 2, TextForm::Sci(6)),
    },
    ModeColumn {
        name: "eigenvalue_im",
        unit: "1/s",
        kind: CellKind::Num,
        cell: |r| Cell::Num(r.mode.eigenvalue[1]),
        text: text("Im s (rad/s)", 12, 2, TextForm::FixedOrExp(4)),
    },
    ModeColumn {
        name: "frequency_rad_s",
        unit: "rad/s",
        kind: CellKind::Num,
        cell: |r| Cell::Num(r.mode.frequency_rad_s),
        text: text("freq (rad/s)", 11, 2, TextForm::FixedOrExp(4)),
    },
    ModeColumn {
        name: "frequency_hz",
        unit: "Hz",
        kind: CellKind::Num,
        cell: |r| Cell::Num(r.mode.frequency_hz),
        text: text("freq (Hz)", 10, 2, TextForm::FixedOrExp(4)),
    },
    ModeColumn {
        name: "per_rev",
        unit: "1 (frequency / rotor speed)",
        kind: CellKind::Maybe,
        cell: |r| Cell::Maybe(r.mode.per_rev),
        text: text("per-rev", 7, 2, TextForm::FixedOrExp(3)),
    },
    ModeColumn {
        name: "damping_ratio",
        unit: "1",
        kind: CellKind::Num,
        cell: |r| Cell::Num(r.mode.damping_ratio),
        text: text("damping ζ", 10, 2, TextForm::Sci(3)),
    },
    ModeColumn {
        name: "dominant",
        unit: "",
        kind: CellKind::Name,
        cell: |r| Cell::Name(r.mode.dominant.name()),
        text: Some(TextColumn { header: "family", width: 7, left: true, gap: 2, form: TextForm::Family }),
    },
    ModeColumn {
        name: "fraction_lag",
        unit: "1 (kinetic-energy share)",
        kind: CellKind::Num,
        cell: |r| Cell::Num(r.mode.blade_fractions()[0]),
        text: text("lag%", 5, 2, TextForm::Percent),
    },
    ModeColumn {
        name: "fraction_flap",
        unit: "1 (kinetic-energy share)",
        kind: CellKind::Num,
        cell: |r| Cell::Num(r.mode.blade_fractions()[1]),
        text: text("flap%", 5, 1, TextForm::Percent),
    },
    ModeColumn {
        name: "fraction_torsion",
        unit: "1 (kinetic-energy share)",
        kind: CellKind::Num,
        cell: |r| Cell::Num(r.mode.blade_fractions()[2]),
        text: text("tor%", 5, 1, TextForm::Percent),
    },
    ModeColumn {
        name: "residual",
        unit: "1",
        kind: CellKind::Num,
        cell: |r| Cell::Num(r.mode.residual),
        text: text("residual", 8, 2, TextForm::Sci(1)),
    },
    ModeColumn {
        name: "error_estimate",
        unit: "1",
        kind: CellKind::Maybe,
        cell: |r| Cell::Maybe(r.estimate),
        text: text("err est", 8, 2, TextForm::Sci(1)),
    },
    // false for a divergence or flutter (Re s > 0); the text table marks
    // such a row `UNSTABLE (Re s > 0)` at its end.
    ModeColumn { name: "stable", unit: "", kind: CellKind::Flag, cell: |r| Cell::Flag(r.mode.stable), text: None },
];

/// The column the modes table has when artefact roots are listed.
pub const MODES_KIND: ModeColumn =
    ModeColumn { name: "kind", unit: "", kind: CellKind::Name, cell: |r| Cell::Name(r.mode.kind.name()), text: None };

/// The column the modes table has when the blade stretches: the axial
/// family's share ([`crate::modal::Family::Axial`]).
pub const MODES_AXIAL: ModeColumn = ModeColumn {
    name: "fraction_axial",
    unit: "1 (kinetic-energy share)",
    kind: CellKind::Num,
    cell: |r| Cell::Num(r.mode.axial_fraction().unwrap_or(0.0)),
    text: text("ax%", 5, 1, TextForm::Percent),
};

/// The columns a rotor's modes table has after the torsion share: the hub
/// coordinates' share, the blades' multiblade pattern
/// ([`crate::rotor::Pattern`]) with its share of their energy, and a
/// translating hub's whirl in the fixed frame ([`crate::rotor::Whirl`]:
/// its direction, frequency and damping ratio; `-` without one).
pub const MODES_ROTOR: [ModeColumn; 6] = {
    use crate::rotor::ROTOR_COLUMNS as C;
    [
        ModeColumn {
            name: C[0].0,
            unit: C[0].1,
            kind: CellKind::Num,
            cell: |r| Cell::Num(r.mode.fractions.hub()),
            text: text("hub%", 5, 1, TextForm::Percent),
        },
        ModeColumn {
            name: C[1].0,
            unit: C[1].1,
            kind: CellKind::Name,
            cell: |r| Cell::Name(r.pattern.map_or("-", |p| p.label())),
            text: Some(TextColumn { header: "blades", width: 12, left: true, gap: 2, form: TextForm::Family }),
        },
        ModeColumn {
            name: C[2].0,
            unit: C[2].1,
            kind: CellKind::Maybe,
            cell: |r| Cell::Maybe(r.pattern.map(|p| p.share)),
            text: text("pat%", 5, 1, TextForm::Percent),
        },
        // A translating hub's whirl in the fixed frame (`rotor::Whirl`).
        ModeColumn {
            name: C[3].0,
            unit: C[3].1,
            kind: CellKind::Name,
            cell: |r| Cell::Name(crate::rotor::Whirl::name(r.pattern.and_then(|p| p.whirl).as_ref())),
            text: Some(TextColumn { header: "whirl", width: 11, left: true, gap: 2, form: TextForm::Family }),
        },
        ModeColumn {
            name: C[4].0,
            unit: C[4].1,
            kind: CellKind::Maybe,
            cell: |r| Cell::Maybe(r.pattern.and_then(|p| p.whirl).map(|w| w.frequency_rad_s)),
            text: text("fixed (rad/s)", 13, 1, TextForm::FixedOrExp(4)),
        },
        ModeColumn {
            name: C[5].0,
            unit: C[5].1,
            kind: CellKind::Maybe,
            cell: |r| Cell::Maybe(r.pattern.and_then(|p| p.whirl).map(|w| w.damping_ratio)),
            text: text("fixed ζ", 10, 2, TextForm::Sci(3)),
        },
    ]
};

/// A tower's shares in place of lag and flap: fore-aft (v) and side-side
/// (w).
pub const MODES_TOWER: [ModeColumn; 2] = [
    ModeColumn {
        name: "fraction_fore_aft",
        unit: "1 (kinetic-energy share)",
        kind: CellKind::Num,
        cell: |r| Cell::Num(r.mode.blade_fractions()[0]),
        text: text("fa%", 5, 2, TextForm::Percent),
    },
    ModeColumn {
        name: "fraction_side_side",
        unit: "1 (kinetic-energy share)",
        kind: CellKind::Num,
        cell: |r| Cell::Num(r.mode.blade_fractions()[1]),
        text: text("ss%", 5, 1, TextForm::Percent),
    },
];

/// The columns of the table of `modes`: [`MODES_TABLE`], with a tower's
/// [`MODES_TOWER`] for the lag and flap shares, [`MODES_AXIAL`] after the
/// torsion share when the beam stretches ([`has_axial`]), a rotor's
/// [`MODES_ROTOR`] after them ([`is_rotor`]), and [`MODES_KIND`] with
/// `kinds`.
pub fn mode_columns(kinds: bool, modes: &[Mode]) -> impl Iterator<Item = &'static ModeColumn> {
    let (axial, tower, rotor) = (has_axial(modes), is_tower(modes), is_rotor(modes));
    let at = MODES_TABLE.iter().position(|c| c.name == "fraction_torsion").map_or(MODES_TABLE.len(), |i| i + 1);
    let named = move |c: &'static ModeColumn| match (tower, c.name) {
        (true, "fraction_lag") => &MODES_TOWER[0],
        (true, "fraction_flap") => &MODES_TOWER[1],
        _ => c,
    };
    let rotor: &'static [ModeColumn] = if rotor { &MODES_ROTOR } else { &[] };
    MODES_TABLE[..at]
        .iter()
        .map(named)
        .chain(axial.then_some(&MODES_AXIAL))
        .chain(rotor)
        .chain(&MODES_TABLE[at..])
        .chain(kinds.then_some(&MODES_KIND))
}

/// Whether the modes are a rotor's (their map has more than one
/// component), so that the table has [`MODES_ROTOR`].
pub fn is_rotor(modes: &[Mode]) -> bool {
    modes.first().is_some_and(|m| m.fractions.iter().any(|(f, _)| f.component > 0))
}

/// Whether the modes are a tower's (their map's component is one).
pub fn is_tower(modes: &[Mode]) -> bool {
    modes.first().is_some_and(|m| m.dominant.kind == crate::model::ComponentKind::Tower)
}

/// Whether the modes come from a blade that stretches (their map has the
/// axial family), so that the table has [`MODES_AXIAL`].
pub fn has_axial(modes: &[Mode]) -> bool {
    modes.first().is_some_and(|m| m.axial_fraction().is_some())
}

/// Whether a mode is listed (numbered, counted, returned): a blade mode,
/// or an artefact root with `show_artefacts`.
pub fn is_listed(m: &Mode, show_artefacts: bool) -> bool {
    show_artefacts || m.kind == Kind::Blade
}

/// The index in `sol.modes` of listed mode `k` (from 1).
pub fn listed_index(sol: &Solution, k: usize, show_artefacts: bool) -> Result<usize, Error> {
    let listed: Vec<usize> = (0..sol.modes.len()).filter(|&i| is_listed(&sol.modes[i], show_artefacts)).collect();
    k.checked_sub(1)
        .and_then(|i| listed.get(i).copied())
        .ok_or(Error::Request { problem: RequestProblem::NoSuchMode { given: k, listed: listed.len() } })
}

/// The notice of artefact roots that are not listed, if any.
pub fn hidden_artefacts(modes: &[Mode], show_artefacts: bool) -> Option<Notice> {
    let roots: Vec<[f64; 2]> = modes.iter().filter(|m| m.kind == Kind::Artefact).map(|m| m.eigenvalue).collect();
    (!show_artefacts && !roots.is_empty()).then_some(Notice::HiddenArtefacts { roots })
}

/// Solve `study`, rendering its error with its conditions.
pub fn solve(study: &Study) -> Result<Solution, Error> {
    study.solve().map_err(|e| study_error(&study.set, e))
}

impl ModesRequest {
    /// Check the request before anything is solved.
    pub fn validate(&self) -> Result<(), Error> {
        if self.auto && self.count.is_none() {
            return Err(RequestProblem::AutoNeedsCount.into());
        }
        if self.tol.is_some() && !self.auto {
            return Err(RequestProblem::TolWithoutAuto.into());
        }
        Ok(())
    }

    /// Solve `study`, estimate each mode's error by a finer solve
    /// ([`Study::error_estimates`]), and with [`Self::auto`] grow the series
    /// ([`Study::refined`]) until the listed modes meet the tolerance or the
    /// cap is reached.
    pub fn run(&self, study: Study) -> Result<ModesReport, Error> {
        let (study, r) = self.run_on(study)?;
        Ok(ModesReport { study, rotor: None, patterns: Vec::new(), ..r })
    }

    /// [`Self::run`] for a rotor ([`Rotor::solve`], its estimates through
    /// finer blades, [`Rotor::with_coordinates`]); each listed mode's
    /// multiblade pattern is in [`ModesReport::patterns`].
    pub fn run_rotor(&self, rotor: Rotor) -> Result<ModesReport, Error> {
        let (rotor, r) = self.run_on(rotor)?;
        let patterns = r.modes.iter().map(|m| rotor.pattern(m)).collect();
        Ok(ModesReport { study: rotor.blade.clone(), rotor: Some(rotor), patterns, ..r })
    }

    fn run_on<S: Subject>(&self, subject: S) -> Result<(S, ModesReport), Error> {
        self.validate()?;
        let tol = self.tol.unwrap_or(DEFAULT_TOL);
        let mut notices = Vec::new();
        let sol = subject.solve_modes().map_err(|e| subject.front_error(e))?;
        // Each count's problem built and solved once: growing the series
        // reuses the estimate's finer solves.
        let mut rungs = Rungs::new(subject, sol);
        // A failed finer solve leaves the modes standing without an
        // estimate, and says why.
        let estimate = |rungs: &mut Rungs<S>| match rungs.estimates() {
            Ok(e) => (e, None),
            Err(e) => (None, Some(e.to_string())),
        };
        let (mut est, mut failed) = estimate(&mut rungs);
        if self.auto {
            // A mode with no partner in the finer solve counts as not
            // converged.
            let mut last: Option<(usize, f64)> = None;
            loop {
                let e: Vec<Option<f64>> = self.listed(rungs.current().1, est.as_ref()).into_iter().map(|(_, e)| e).collect();
                let worst = e.iter().map(|e| e.unwrap_or(f64::INFINITY)).fold(0.0, f64::max);
                if worst <= tol {
                    break;
                }
                if e.iter().any(Option::is_some) {
                    last = Some((rungs.current().0.study().blade.coordinates.flap, worst));
                }
                if !rungs.climb().map_err(|e| rungs.current().0.front_error(e))? {
                    notices.push(Notice::AutoNotConverged { listed: e.len(), tol, cap: Coordinates::MAX_PER_SERIES, last });
                    break;
                }
                (est, failed) = estimate(&mut rungs);
            }
        }
        let (p, sol) = rungs.into_current();
        notices.extend(sol.warnings.iter().cloned().map(Notice::Solve));
        notices.extend(hidden_artefacts(&sol.modes, self.show_artefacts));
        let rows = self.listed(&sol, est.as_ref());
        // An instability within the mode's estimated error is not resolved.
        let unresolved: Vec<(usize, f64, f64)> = rows
            .iter()
            .enumerate()
            .filter_map(|(k, (m, e))| {
                let abs = m.eigenvalue[0].hypot(m.eigenvalue[1]);
                e.filter(|&e| instability_unresolved(m, e)).map(|e| (k + 1, m.eigenvalue[0], e * abs))
            })
            .collect();
        if let Some(&first) = unresolved.first() {
            notices.push(Notice::UnresolvedInstability {
                modes: unresolved.iter().map(|u| u.0).collect(),
                first,
                per_series: p.study().blade.coordinates.flap,
            });
        }
        if let Some(why) = &failed {
            notices.push(Notice::EstimateFailed(why.clone()));
        }
        let (modes, estimates) = rows.into_iter().map(|(m, e)| (m.clone(), e)).unzip();
        let report = ModesReport {
            refined: est.as_ref().map(|e| e.refined),
            finer: est.as_ref().and_then(|e| e.finer),
            modes,
            estimates,
            estimate_failed: failed,
            method: sol.method,
            notices,
            study: p.study().clone(),
            rotor: None,
            patterns: Vec::new(),
        };
        Ok((p, report))
    }

    /// The first [`Self::count`] listed modes of `sol` with their estimates.
    fn listed<'m>(&self, sol: &'m Solution, est: Option<&ErrorEstimates>) -> Vec<(&'m Mode, Option<f64>)> {
        let mut rows: Vec<(&Mode, Option<f64>)> = sol
            .modes
            .iter()
            .enumerate()
            .filter(|(_, m)| is_listed(m, self.show_artefacts))
            .map(|(i, m)| (m, est.and_then(|e| e.per_mode.get(i).copied().flatten())))
            .collect();
        rows.truncate(self.count.unwrap_or(rows.len()));
        rows
    }
}

/// What a modes request solves: a blade's study or a rotor, at growing
/// counts ([`Rung`]).
trait Subject: Rung<Error: std::fmt::Display> {
    /// The blade study (a rotor's blade).
    fn study(&self) -> &Study;
    /// Its error, rendered with its conditions.
    fn front_error(&self, e: Self::Error) -> Error;
}

impl Subject for Study {
    fn study(&self) -> &Study {
        self
    }
    fn front_error(&self, e: StudyError) -> Error {
        study_error(&self.set, e)
    }
}

impl Subject for Rotor {
    fn study(&self) -> &Study {
        &self.blade
    }
    fn front_error(&self, e: crate::rotor::RotorError) -> Error {
        rotor_error(&self.blade.set, e)
    }
}
