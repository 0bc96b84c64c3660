//! How the blades of a rotor move together in a mode: its multiblade
//! harmonic content. With blade k's coordinates q_k (k = 0 … N−1) in the
//! rotating frame, the discrete Fourier transform over the blades
//!
//! ```text
//! Q_n = (1/√N) Σ_k q_k e^{−2πi n k/N},   n = 0 … N−1,
//! ```
//!
//! splits the blades' kinetic energy exactly (Parseval, with the blade's
//! own Ã_b): Σ_k q_kᴴ Ã_b q_k = Σ_n Q_nᴴ Ã_b Q_n. Harmonic 0 is the
//! collective pattern (every blade alike), N/2 for even N the differential
//! one (alternate blades opposite), and n with N − n a cyclic one (the
//! blades' motion a travelling wave around the rotor, which the fixed
//! frame sees as a whirl). A teetering pair's modes are collective (the
//! clamped blade's) or differential (the hinged blade's).

use super::Rotor;
use crate::modal::Mode;
use faer::c64;

/// A multiblade pattern (Coleman's naming).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Pattern {
    /// Every blade alike (harmonic 0).
    Collective,
    /// Alternate blades opposite (harmonic N/2, N even).
    Differential,
    /// Harmonics n and N − n, 1 ≤ n < N/2.
    Cyclic(u8),
}

/// The names of the cyclic patterns, by n (`cyclic 1` … ).
const CYCLIC: [&str; 32] = [
    "cyclic 0",
    "cyclic 1",
    "cyclic 2",
    "cyclic 3",
    "cyclic 4",
    "cyclic 5",
    "cyclic 6",
    "cyclic 7",
    "cyclic 8",
    "cyclic 9",
    "cyclic 10",
    "cyclic 11",
    "cyclic 12",
    "cyclic 13",
    "cyclic 14",
    "cyclic 15",
    "cyclic 16",
    "cyclic 17",
    "cyclic 18",
    "cyclic 19",
    "cyclic 20",
    "cyclic 21",
    "cyclic 22",
    "cyclic 23",
    "cyclic 24",
    "cyclic 25",
    "cyclic 26",
    "cyclic 27",
    "cyclic 28",
    "cyclic 29",
    "cyclic 30",
    "cyclic 31",
];

impl Pattern {
    pub fn name(self) -> &'static str {
        match self {
            Pattern::Collective => "collective",
            Pattern::Differential => "differential",
            Pattern::Cyclic(n) => CYCLIC.get(n as usize).copied().unwrap_or("cyclic"),
        }
    }
}

/// The hub's share of a mode's kinetic energy at or below which the hub is
/// at rest in it (rounding): no [`Whirl`] is named.
pub const WHIRL_SHARE: f64 = 1e-6;

/// A mode's pattern and the share of the blades' kinetic energy it holds.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PatternShare {
    pub pattern: Pattern,
    /// Its share of the blades' kinetic energy, in [0, 1].
    pub share: f64,
    /// How the hub whirls in the fixed frame, on a translating hub.
    pub whirl: Option<Whirl>,
}

/// The fixed-frame whirl of a translating hub in a mode s of the turning
/// frame. With the hub's turning-frame translations ξ = Re(ξ̂ e^{st}),
/// η = Re(η̂ e^{st}), its fixed-frame position x + iy = e^{iΩt}(ξ + iη) is
///
/// ```text
/// x + iy = P e^{(s + iΩ)t} + R e^{(s̄ + iΩ)t},   P = (ξ̂ + iη̂)/2,  R = (ξ̂* + iη̂*)/2,
/// ```
///
/// two circular whirls at Ω + Im s and Ω − Im s; the larger of |P|, |R|
/// is the mode's whirl. Re s is the same in both frames.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Whirl {
    /// The whirl's frequency in the fixed frame, |Ω ± Im s| (rad/s).
    pub frequency_rad_s: f64,
    /// −Re s / |Re s + i·frequency|: the damping ratio in the fixed frame.
    pub damping_ratio: f64,
    /// At Ω + Im s (progressive) or at |Ω − Im s| (regressive: the
    /// regressive lag mode of ground resonance).
    pub progressive: bool,
    /// The whirl's share of the hub's motion, |W|² / (|P|² + |R|²).
    pub share: f64,
}

/// The names and units of the columns a rotor's tables add (the modes
/// table's and the sweep's: [`crate::front::modes::MODES_ROTOR`],
/// [`crate::sweep::table::ROTOR`]): the hub coordinates' share of the
/// kinetic energy, the blades' pattern and its share, and a translating
/// hub's whirl, its fixed-frame frequency and damping ratio.
pub const ROTOR_COLUMNS: [(&str, &str); 6] = [
    ("fraction_hub", "1 (kinetic-energy share)"),
    ("pattern", ""),
    ("pattern_share", "1 (share of the blades' kinetic energy)"),
    ("whirl", ""),
    ("fixed_frequency_rad_s", "rad/s (the hub's whirl, fixed frame)"),
    ("fixed_damping_ratio", "1 (fixed frame)"),
];

impl Whirl {
    /// `progressive`, `regressive`, or `-` without a whirl: the `whirl`
    /// column's cell.
    pub fn name(w: Option<&Whirl>) -> &'static str {
        match w {
            Some(w) if w.progressive => "progressive",
            Some(_) => "regressive",
            None => "-",
        }
    }
}

/// The share below which a mode is named `mixed`: its blades move in more
/// than one pattern (an eigenvector of equal roots of uncoupled blades
/// mixes them arbitrarily).
pub const PATTERN_NAMED: f64 = 0.9;

impl PatternShare {
    /// The pattern's name, or `mixed` below [`PATTERN_NAMED`].
    pub fn label(&self) -> &'static str {
        if self.share >= PATTERN_NAMED {
            self.pattern.name()
        } else {
            "mixed"
        }
    }
}

impl Rotor {
    /// The share of the blades' kinetic energy in each multiblade
    /// harmonic n = 0 … N−1 (see the module docs); None when the blades
    /// do not move (a mode of the hub alone).
    pub fn harmonics(&self, mode: &Mode) -> Option<Vec<f64>> {
        let (nb, nk) = (self.blade.system.n(), self.blades);
        if mode.q.len() < nb * nk {
            return None;
        }
        let a = &self.blade.system.a;
        let mut out = Vec::with_capacity(nk);
        for n in 0..nk {
            let mut qn = vec![c64::new(0.0, 0.0); nb];
            for k in 0..nk {
                let ang = -2.0 * std::f64::consts::PI * (n * k) as f64 / nk as f64;
                let e = c64::new(ang.cos(), ang.sin());
                for (j, v) in qn.iter_mut().enumerate() {
                    *v += mode.q[k * nb + j] * e;
                }
            }
            // Over the entries where qₙ ≠ 0: the same sum, less exact zeros.
            let on: Vec<usize> = (0..nb).filter(|&j| qn[j] != c64::new(0.0, 0.0)).collect();
            let mut energy = 0.0;
            for &i in &on {
                for &j in &on {
                    energy += a[(i, j)] * (qn[i].conj() * qn[j]).re;
                }
            }
            out.push(energy.max(0.0) / nk as f64);
        }
        let total: f64 = out.iter().sum();
        let scale = mode.q.iter().map(|v| v.norm_sqr()).sum::<f64>().max(f64::MIN_POSITIVE);
        // Blades at rest beside the hub's motion: no pattern.
        if total.is_nan() || total <= 1e-24 * scale {
            return None;
        }
        Some(out.into_iter().map(|e| e / total).collect())
    }

    /// The hub's fixed-frame whirl in `mode` (see [`Whirl`]); None without
    /// hub translations or where the hub does not move.
    pub fn whirl(&self, mode: &Mode) -> Option<Whirl> {
        self.translation.as_ref()?;
        let at = self.blades * self.blade.system.n() + self.hub.len();
        let (xi, eta) = (*mode.q.get(at)?, *mode.q.get(at + 1)?);
        let i = c64::new(0.0, 1.0);
        let p = (xi + i * eta) * 0.5;
        let r = (xi.conj() + i * eta.conj()) * 0.5;
        let (pp, rr) = (p.norm_sqr(), r.norm_sqr());
        // A hub at rest but for rounding (a collective or differential
        // mode, which the hub does not feel: its energy share below
        // `WHIRL_SHARE`) has no whirl.
        let at_rest = mode.fractions.hub() <= WHIRL_SHARE;
        if at_rest || pp + rr == 0.0 || pp.is_nan() || rr.is_nan() {
            return None;
        }
        let om = self.blade.system.omega;
        let (re, im) = (mode.eigenvalue[0], mode.eigenvalue[1]);
        // P turns at Ω + Im s, R at Ω − Im s (signed: negative is against
        // the rotation).
        let (signed, share) = if pp >= rr { (om + im, pp / (pp + rr)) } else { (om - im, rr / (pp + rr)) };
        let f = signed.abs();
        let mag = re.hypot(f);
        Some(Whirl { frequency_rad_s: f, damping_ratio: if mag > 0.0 { -re / mag } else { 0.0 }, progressive: pp >= rr, share })
    }

    /// The mode's dominant multiblade pattern and its share; None when
    /// the blades do not move.
    pub fn pattern(&self, mode: &Mode) -> Option<PatternShare> {
        let h = self.harmonics(mode)?;
        let nk = self.blades;
        let mut best: Option<PatternShare> = None;
        for n in 0..=nk / 2 {
            let (pattern, share) = if n == 0 {
                (Pattern::Collective, h[0])
            } else if 2 * n == nk {
                (Pattern::Differential, h[n])
            } else {
                (Pattern::Cyclic(n as u8), h[n] + h[nk - n])
            };
            if best.is_none_or(|b| share > b.share) {
                best = Some(PatternShare { pattern, share, whirl: None });
            }
        }
        best.map(|b| PatternShare { whirl: self.whirl(mode), ..b })
    }
}
