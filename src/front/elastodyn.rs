//! The ElastoDyn request: a blade's BldFl1Sh, BldFl2Sh and BldEdgSh, fitted
//! to its first two flap modes and its first edge (lag) mode on the blade of
//! Jonkman's recipe ([`mod@crate::elastodyn::recipe`]), with the same conditions
//! and parameters; a tower's TwFAM1Sh, TwFAM2Sh, TwSSM1Sh and TwSSM2Sh, to
//! its first two fore-aft and side-side modes, with its top body.
//!
//! Each shape is the mode's own displacement (w for flap, v for edge),
//! divided by its tip value and fitted by the continuous least squares of
//! [`crate::elastodyn::fit`] on [`FIT_POINTS`] Gauss–Legendre points over
//! the span. The report gives, per shape, the listed mode used (number,
//! family, its share of the family, frequency), the coefficients, the RMS
//! misfit, the condition number, and the frequency the polynomial implies
//! by Rayleigh's quotient ([`crate::elastodyn::rayleigh`]).

use crate::elastodyn::{self, Direction, PolyFit};
use crate::error::{Error, RequestProblem};
use crate::front::modes::ModesRequest;
use crate::front::notice::Notice;
use crate::modal::{Family, Mode};
use crate::model::basis::Field;
use crate::Study;
use faer::c64;

/// Gauss–Legendre points of the fit on [0, L]: the integrand is a
/// polynomial of degree 12 times the mode, which the fit resolves far
/// below its own misfit at this count.
pub const FIT_POINTS: usize = 64;

/// How many modes are solved for to find the three (the lowest flap, edge
/// and second flap modes are among the first few of every real blade).
pub const MODES_SEARCHED: usize = 12;

/// The least share of its family a mode of an ElastoDyn shape may have
/// without a warning.
pub const MIN_SHARE: f64 = 0.9;

/// The blade shapes ElastoDyn reads: name, family, which mode of it.
pub const BLADE_SHAPES: [(&str, Family, usize); 3] =
    [("BldFl1Sh", Family::Flap, 1), ("BldFl2Sh", Family::Flap, 2), ("BldEdgSh", Family::Lag, 1)];

/// The tower shapes ElastoDyn reads: fore-aft (v, [`Family::Lag`]) and
/// side-side (w, [`Family::Flap`]) modes 1 and 2.
pub const TOWER_SHAPES: [(&str, Family, usize); 4] =
    [("TwFAM1Sh", Family::Lag, 1), ("TwFAM2Sh", Family::Lag, 2), ("TwSSM1Sh", Family::Flap, 1), ("TwSSM2Sh", Family::Flap, 2)];

/// The shapes of a beam of `kind`: [`BLADE_SHAPES`] or [`TOWER_SHAPES`].
/// The shape names of a blade's (or a tower's) ElastoDyn file, in
/// [`shapes_of`] order: the lines `--check` and `--patch` read.
pub fn shape_names(kind: crate::model::ComponentKind) -> Vec<&'static str> {
    shapes_of(kind).iter().map(|s| s.0).collect()
}

pub fn shapes_of(kind: crate::model::ComponentKind) -> &'static [(&'static str, Family, usize)] {
    match kind {
        crate::model::ComponentKind::Tower => &TOWER_SHAPES,
        _ => &BLADE_SHAPES,
    }
}

/// What to fit: automatic coordinates to `tol` (as [`ModesRequest`]), or
/// the blade file's counts.
#[derive(Debug, Clone, Copy, Default)]
pub struct ElastoDynRequest {
    pub auto: bool,
    pub tol: Option<f64>,
}

/// One fitted shape.
#[derive(Debug, Clone, serde::Serialize)]
pub struct FittedShape {
    /// ElastoDyn's name (`BldFl1Sh`).
    pub name: &'static str,
    /// The listed mode used (from 1), its family and that family's share
    /// of its kinetic energy.
    pub mode: usize,
    #[serde(skip)]
    pub family: Family,
    /// The family's name on this beam (`flap`, `lag`; a tower's
    /// `fore-aft`, `side-side`).
    #[serde(rename = "family")]
    pub family_name: &'static str,
    pub share: f64,
    /// The mode's frequency (Hz) on the recipe's blade.
    pub frequency_hz: f64,
    /// c₂…c₆, RMS misfit, condition number.
    pub fit: PolyFit,
    /// The frequency the polynomial implies on the same blade (Hz).
    pub implied_hz: f64,
    /// The mode's shape over its tip value at the fit's points, (ξ, y,
    /// weight).
    #[serde(skip)]
    pub samples: Vec<(f64, f64, f64)>,
    /// The same at the beam's stations, root included, weight 1: the
    /// points pyBmodes' validator measures a file's polynomial at (its FE
    /// nodes, the deck's stations).
    #[serde(skip)]
    pub station_samples: Vec<(f64, f64, f64)>,
}

/// A file's polynomial for one shape, checked against the computed mode
/// ([`ElastoDynReport::check`]).
#[derive(Debug, Clone, serde::Serialize)]
pub struct DeckCheck {
    pub name: &'static str,
    /// The file's c₂…c₆ and their sum.
    pub coefficients: [f64; 5],
    pub sum: f64,
    /// The RMS of the file's polynomial less the computed mode (tip value
    /// 1) over the span, as the fit's misfit is measured.
    pub rms: f64,
    /// The same over the beam's stations, root included, each weighted
    /// alike: `(Σᵢ (p(ξᵢ) − yᵢ)² / n)^{1/2}`, as pyBmodes' validator takes it
    /// over its FE nodes (an ElastoDyn tower's HtFract stations).
    pub rms_stations: f64,
    /// The frequency the file's polynomial implies (Hz), and the mode's.
    pub implied_hz: f64,
    pub frequency_hz: f64,
    /// The RMS of this blade's own fit, for comparison.
    pub fit_rms: f64,
}

/// The shapes, the study they were solved on (the recipe's blade) and the
/// notices.
#[derive(Debug, Clone)]
pub struct ElastoDynReport {
    pub study: Study,
    pub shapes: Vec<FittedShape>,
    pub notices: Vec<Notice>,
}

impl ElastoDynRequest {
    /// Solves the recipe's blade of `study` and fits the three blade shapes.
    pub fn run(&self, study: Study) -> Result<ElastoDynReport, Error> {
        let (blade, dropped) = elastodyn::recipe(&study.blade);
        let tower = blade.kind == crate::model::ComponentKind::Tower;
        let mut notices = vec![Notice::ElastoDynRecipe { rpm: blade.rotor_speed_rpm, dropped, tower }];
        if dropped.has_offsets() {
            notices.push(Notice::ElastoDynOffsets { dropped });
        }
        if dropped.coupling_twist > 0.0 {
            // The modes of the blade as given: how pure are its lowest flap
            // and edge modes with the twist in?
            let sol = crate::front::modes::solve(&study)?;
            let listed: Vec<&Mode> = sol.modes.iter().filter(|m| m.kind == crate::modal::Kind::Blade).take(MODES_SEARCHED).collect();
            for &(name, family, nth) in shapes_of(study.blade.kind) {
                if let Some(m) = listed.iter().filter(|m| m.dominant == family).nth(nth - 1) {
                    let share = m.fractions.get(m.dominant).unwrap_or(0.0);
                    if share < MIN_SHARE {
                        notices.push(Notice::ElastoDynTwistCoupling { shape: name, share, twist: dropped.coupling_twist });
                    }
                }
            }
        }
        let recipe = study.with_blade(blade).map_err(|e| crate::front::problem::study_error(&study.set, e))?;
        let modes = ModesRequest { count: Some(MODES_SEARCHED), auto: self.auto, tol: self.tol, show_artefacts: false };
        let report = modes.run(recipe)?;
        notices.extend(report.notices);
        let p = report.study;
        let wanted = shapes_of(p.blade.kind);
        let mut shapes = Vec::with_capacity(wanted.len());
        for &(name, family, nth) in wanted {
            let of_family: Vec<(usize, &Mode)> = report.modes.iter().enumerate().filter(|(_, m)| m.dominant == family).collect();
            let Some(&(i, mode)) = of_family.get(nth - 1) else {
                return Err(Error::Request {
                    problem: RequestProblem::ElastoDynModeMissing {
                        shape: name,
                        family,
                        nth,
                        found: of_family.len(),
                        listed: report.modes.len(),
                    },
                });
            };
            let share = mode.fractions.get(mode.dominant).unwrap_or(0.0);
            if share < MIN_SHARE {
                notices.push(Notice::ElastoDynMixed { shape: name, mode: i + 1, share });
            }
            let (field, direction) = if family == Family::Flap { (Field::W, Direction::Flap) } else { (Field::V, Direction::Lag) };
            let l = p.blade.length;
            let at = |x: f64| -> c64 {
                let mut row = vec![0.0; p.model.n()];
                if p.model.field_row(field, 0, x, &mut row).is_err() {
                    return c64::new(0.0, 0.0);
                }
                row.iter().zip(&mode.q).map(|(r, q)| q * *r).sum()
            };
            let tip = at(l);
            if tip.norm() == 0.0 {
                return Err(Error::Request {
                    problem: RequestProblem::ElastoDynFit { shape: name, error: elastodyn::FitError::ZeroTip { tip: 0.0 } },
                });
            }
            // The shape over its tip value: real for an undamped mode (the
            // imaginary part is round-off), the in-phase part otherwise.
            let samples = elastodyn::fit::gauss_samples(FIT_POINTS, |xi| (at(xi * l) / tip).re);
            let fit = PolyFit::new(&samples, 1.0)
                .map_err(|error| Error::Request { problem: RequestProblem::ElastoDynFit { shape: name, error } })?;
            let implied_hz = elastodyn::rayleigh::frequency(&p.blade, &fit, direction) / (2.0 * std::f64::consts::PI);
            let family_name = p.blade.kind.family_name(family);
            let station_samples = p.blade.breakpoints().iter().map(|&x| (x / l, (at(x) / tip).re, 1.0)).collect();
            shapes.push(FittedShape {
                name,
                mode: i + 1,
                family,
                family_name,
                share,
                frequency_hz: mode.frequency_hz,
                fit,
                implied_hz,
                samples,
                station_samples,
            });
        }
        Ok(ElastoDynReport { study: p, shapes, notices })
    }
}

impl ElastoDynReport {
    /// Each of a file's shapes (read by [`crate::elastodyn::deck::read`])
    /// against the mode this report fitted for it: the RMS of the file's
    /// polynomial less the mode, and the frequency the polynomial implies.
    /// `text` with its coefficient lines replaced by the fitted ones, every
    /// other byte kept ([`elastodyn::deck::patch`]).
    pub fn patched(&self, text: &str) -> Result<String, elastodyn::DeckError> {
        let shapes: Vec<(&'static str, [f64; 5])> = self.shapes.iter().map(|s| (s.name, s.fit.coefficients)).collect();
        elastodyn::deck::patch(text, &shapes)
    }

    pub fn check(&self, deck: &[elastodyn::DeckShape]) -> Vec<DeckCheck> {
        deck.iter()
            .filter_map(|d| {
                let f = self.shapes.iter().find(|f| f.name == d.name)?;
                let p = PolyFit { coefficients: d.coefficients, rms: 0.0, condition: 0.0 };
                let direction = if f.family == Family::Flap { Direction::Flap } else { Direction::Lag };
                Some(DeckCheck {
                    name: d.name,
                    coefficients: d.coefficients,
                    sum: d.coefficients.iter().sum(),
                    rms: p.rms_of(&f.samples, 1.0),
                    rms_stations: p.rms_of(&f.station_samples, 1.0),
                    implied_hz: elastodyn::rayleigh::frequency(&self.study.blade, &p, direction) / (2.0 * std::f64::consts::PI),
                    frequency_hz: f.frequency_hz,
                    fit_rms: f.fit.rms,
                })
            })
            .collect()
    }
}
