//! Tilts of the fixed frame (a swashplate's cyclic, a gimbal) and the rows
//! that turn with the rotor (docs/rotor.md, "Tilts, the swashplate and
//! `psi`").
//!
//! A tilt `hub tilt C, S` is a vector x = (C, S) of the fixed frame: its
//! cosine and sine components, the tilt about the axes at azimuth 0 and
//! 90°. The rotor's coordinates hold it in the turning frame of the hub's
//! translations, x = R(α)ζ with α = Ωt the hub's azimuth (blade 1's) and
//! ζ = (ξ, η) along the axes that turn with the rotor, so that
//!
//! ```text
//! C cos ψ_k + S sin ψ_k = ξ cos θ_k + η sin θ_k,   ψ_k = α + θ_k,  θ_k = 2πk/N:
//! ```
//!
//! a blade's pitch through a swashplate,
//! `phi = theta_0 + theta_1c*cos(psi) + theta_1s*sin(psi)`, is a row with
//! constant coefficients in ζ. The
//! tilt's own inertia I, damper c and spring k, the same about both axes,
//! are I ẍ + c ẋ + k x in the fixed frame; with ẋ = R(ζ̇ + ΩJζ) and
//! ẍ = R(ζ̈ + 2ΩJζ̇ − Ω²ζ) (J = [0 −1; 1 0]), projected by Rᵀ,
//!
//! ```text
//! I ζ̈ + (c + 2ΩI J) ζ̇ + (k − Ω²I + cΩ J) ζ,
//! ```
//!
//! the translation's block without the blades' masses (`translation`).
//!
//! **Rows in ψ.** A rotor row whose coefficients hold `psi` is sampled at
//! [`SAMPLES`] hub azimuths α. At each, a coefficient f on C and g on S
//! becomes Rᵀ(f, g) on ζ, and one on Ċ, Ṡ also Ω Jᵀ Rᵀ(f, g) on ζ (from
//! ẋ = R(ζ̇ + ΩJζ)). A row whose coefficients are then the same at every
//! α is that constant row ([`derotate`]). Rows that are not (a gimbal's
//! balance Σ_k M_eta[k]·cos ψ_k + k·C = 0 and its sine partner) are
//! constant as a set when the rows at every α span a space of their own
//! count: the set is then that space's basis ([`span`]), the same
//! manifold of motion. Anything else is periodic in the turning frame and
//! refused.

use super::Term;
use faer::Mat;

/// A tilt of the fixed frame: hub coordinates `coordinates` (indices into
/// [`Rotor::hub`](super::Rotor::hub), each with no inertia, damper or spring of its own)
/// are its components along the turning axes ξ, η, and `inertia`,
/// `damper`, `spring` (finite, ≥ 0) are the tilt's own, about both fixed
/// axes alike.
#[derive(Debug, Clone, PartialEq)]
pub struct HubTilt {
    pub coordinates: [usize; 2],
    pub inertia: f64,
    pub damper: f64,
    pub spring: f64,
}

/// Hub azimuths at which a row in `psi` is sampled: harmonics of α up to
/// the 7th are told apart.
pub(super) const SAMPLES: usize = 16;

/// The j-th sampling azimuth (rad), off the multiples of π/8 so that no
/// sample falls on a symmetry of the blades.
pub(super) fn sample(j: usize) -> f64 {
    2.0 * std::f64::consts::PI * j as f64 / SAMPLES as f64 + 0.3
}

/// Add tilt `t`'s own terms, its components at `at[0]`, `at[1]` of the
/// rotor's coordinates, to Ã, B̃, C̃ (see the module docs).
pub(super) fn add(t: &HubTilt, at: [usize; 2], omega: f64, [a, b, c]: [&mut Mat<f64>; 3]) {
    let (i, om) = (t.inertia, omega);
    for h in at {
        a[(h, h)] += i;
        b[(h, h)] += t.damper;
        c[(h, h)] += t.spring - om * om * i;
    }
    let [xi, eta] = at;
    b[(xi, eta)] += -2.0 * om * i;
    b[(eta, xi)] += 2.0 * om * i;
    c[(xi, eta)] += -t.damper * om;
    c[(eta, xi)] += t.damper * om;
}

/// One row sampled at the azimuths of [`sample`]: its terms (the tilts'
/// in the turning frame), and each term's coefficient at each azimuth
/// (`coefs[j][i]` for term i at azimuth j).
pub(super) struct Sampled {
    pub terms: Vec<Term>,
    pub coefs: Vec<Vec<f64>>,
}

impl Sampled {
    pub(super) fn new() -> Sampled {
        Sampled { terms: Vec::new(), coefs: Vec::new() }
    }

    /// Add the row's `terms` at azimuth α, the tilts' fixed-frame
    /// components replaced by their turning-frame ones (see the module
    /// docs), Ω the rotor speed.
    pub(super) fn push(&mut self, tilts: &[HubTilt], omega: f64, terms: &[(f64, Term)], alpha: f64) {
        let (sn, cs) = alpha.sin_cos();
        let mut row = vec![0.0; self.terms.len()];
        let keys = &mut self.terms;
        let mut put = |term: Term, v: f64| {
            let i = keys.iter().position(|k| *k == term).unwrap_or_else(|| {
                keys.push(term);
                keys.len() - 1
            });
            if row.len() <= i {
                row.resize(i + 1, 0.0);
            }
            row[i] += v;
        };
        for &(coef, term) in terms {
            let tilt = match term {
                Term::Hub { coordinate, t_order } => tilts
                    .iter()
                    .find_map(|t| t.coordinates.iter().position(|&c| c == coordinate).map(|axis| (t.coordinates, axis, t_order))),
                Term::Blade { .. } => None,
            };
            let Some(([xi, eta], axis, t_order)) = tilt else {
                put(term, coef);
                continue;
            };
            // (f, g) on (C, S); Rᵀ(f, g) on ζ.
            let (f, g) = if axis == 0 { (coef, 0.0) } else { (0.0, coef) };
            let (on_xi, on_eta) = (cs * f + sn * g, -sn * f + cs * g);
            put(Term::Hub { coordinate: xi, t_order }, on_xi);
            put(Term::Hub { coordinate: eta, t_order }, on_eta);
            if t_order == 1 {
                // u·(ζ̇ + ΩJζ): Ω Jᵀu on ζ, Jᵀ(u₁, u₂) = (u₂, −u₁).
                put(Term::Hub { coordinate: xi, t_order: 0 }, omega * on_eta);
                put(Term::Hub { coordinate: eta, t_order: 0 }, -omega * on_xi);
            }
        }
        self.coefs.push(row);
    }

    /// Every sample's coefficients over every term (earlier samples padded
    /// with zeros for terms a later one added).
    fn padded(&self) -> Vec<Vec<f64>> {
        self.coefs.iter().map(|c| (0..self.terms.len()).map(|i| c.get(i).copied().unwrap_or(0.0)).collect()).collect()
    }
}

/// Relative size below which a turned coefficient is zero (sin π, not a
/// term).
const ZERO: f64 = 1e-12;
/// Relative spread over the samples below which a coefficient is constant.
const CONSTANT: f64 = 1e-9;

/// The largest coefficient of a sampled row.
fn scale(s: &Sampled) -> f64 {
    s.coefs.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// The constant row a sampled row is, or None where its coefficients turn.
pub(super) fn derotate(s: &Sampled) -> Option<Vec<(f64, Term)>> {
    let top = scale(s);
    let coefs = s.padded();
    let first = coefs.first()?;
    let same = coefs.iter().all(|c| c.iter().zip(first).all(|(v, w)| (v - w).abs() <= CONSTANT * top));
    same.then(|| s.terms.iter().zip(first).filter(|(_, v)| v.abs() > ZERO * top).map(|(t, v)| (*v, *t)).collect())
}

/// The constant rows a set of sampled rows is, as many as the set holds,
/// or None where the rows at all azimuths span more (see the module
/// docs). Each row of the basis is scaled to the set's largest
/// coefficient.
pub(super) fn span(rows: &[Sampled]) -> Option<Vec<Vec<(f64, Term)>>> {
    let mut keys: Vec<Term> = Vec::new();
    for r in rows {
        for t in &r.terms {
            if !keys.contains(t) {
                keys.push(*t);
            }
        }
    }
    let top = rows.iter().map(scale).fold(0.0f64, f64::max);
    if top == 0.0 {
        return None;
    }
    let m = rows.iter().map(|r| r.coefs.len()).sum::<usize>();
    let mut stack = Mat::<f64>::zeros(m, keys.len());
    let mut at = 0;
    for r in rows {
        for c in &r.padded() {
            for (t, v) in r.terms.iter().zip(c) {
                let k = keys.iter().position(|x| x == t).expect("every term is a key");
                stack[(at, k)] += v / top;
            }
            at += 1;
        }
    }
    let svd = stack.svd().ok()?;
    let sv = svd.S().column_vector();
    let smax = (0..sv.nrows()).map(|i| sv[i]).fold(0.0f64, f64::max);
    let rank = (0..sv.nrows()).filter(|&i| sv[i] > CONSTANT * smax).count();
    if rank != rows.len() {
        return None;
    }
    let v = svd.V();
    Some(
        (0..rank)
            .map(|i| {
                let col: Vec<f64> = (0..keys.len()).map(|k| v[(k, i)]).collect();
                let big = col.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                keys.iter().zip(&col).filter(|(_, x)| x.abs() > ZERO * big).map(|(t, x)| (x / big * top, *t)).collect()
            })
            .collect(),
    )
}
