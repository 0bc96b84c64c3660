//! The frequency an ElastoDyn polynomial implies on a blade, by Rayleigh's
//! quotient over the blade's own properties (ξ = x/L, p from
//! [`super::fit::PolyFit`], untwisted, no offsets, no precone):
//!
//! ```text
//! ω² = [ ∫ EI p″² / L⁴ + Ω² ∫ T̂ p′² / L² − s Ω² 𝓜 ] / 𝓜,
//! 𝓜 = ∫ m p² + M (p(1) + d p′(1)/L)² + (M e² + J) (p′(1)/L)²
//! ```
//!
//! EI the flap or lag stiffness, T̂(x) = ∫ₓᴸ m (e + ξ) dξ + M (e + L) the
//! centrifugal tension per Ω² (M the tip mass), s = 1 for lag (the
//! in-plane softening) and 0 for flap. The tip body's kinetic energy in the
//! direction (its centre of mass `d` beyond the tip and `e` across, J its
//! inertia turning with the slope: [`crate::model::blade::TipMass::matrices`])
//! is 𝓜's last terms: a tower's top body; the recipe's blade has a point
//! mass, so d = e = J = 0 there. Gauss–Legendre of 40 points on each
//! station interval; T̂ by the same rule, each interval's integral once. An
//! upper bound for the first mode of the family, and a check of any shape
//! against the mode it stands for.

use crate::model::blade::Blade;

use super::fit::PolyFit;

/// Which bending direction a shape is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    Flap,
    Lag,
}

/// The frequency (rad/s) that `p` implies in `direction` on `blade`
/// (module docs).
pub fn frequency(blade: &Blade, p: &PolyFit, direction: Direction) -> f64 {
    let (l, e, w2, tip) = (blade.length, blade.hub_radius, blade.omega().powi(2), blade.tip_mass.mass);
    let (gx, gw) = crate::model::quadrature::gauss_legendre(40);
    let bp = blade.breakpoints();
    // (x, weight) over the span.
    let nodes: Vec<(f64, f64)> = bp
        .windows(2)
        .flat_map(|iv| {
            let (a, b) = (iv[0], iv[1]);
            gx.iter().zip(&gw).map(move |(&t, &wt)| (a + 0.5 * (b - a) * (t + 1.0), 0.5 * (b - a) * wt))
        })
        .collect();
    // T̂ at a node: the tip's pull, the whole intervals outboard (each
    // integral once, summed from the tip) and the rest of its own
    // interval, by the same rule.
    let part = |lo: f64, hi: f64| -> f64 {
        gx.iter()
            .zip(&gw)
            .map(|(&g, &wt)| {
                let xi = lo + 0.5 * (hi - lo) * (g + 1.0);
                0.5 * (hi - lo) * wt * blade.props_at(xi).mass * (e + xi)
            })
            .sum()
    };
    let mut tail = vec![tip * (e + l); bp.len()];
    for i in (0..bp.len().saturating_sub(1)).rev() {
        tail[i] = tail[i + 1] + part(bp[i], bp[i + 1]);
    }
    let pull = |x0: f64| -> f64 {
        let i = bp.partition_point(|&b| b <= x0).min(bp.len() - 1);
        tail[i] + part(x0, bp[i])
    };
    let soft = if direction == Direction::Lag { 1.0 } else { 0.0 };
    let body = &blade.tip_mass;
    let (across, inertia) =
        if direction == Direction::Lag { (body.cm_offset, body.lag_inertia) } else { (body.cm_flap_offset, body.flap_inertia) };
    let slope = p.derivative(1, 1.0) / l;
    let top = tip * (p.value(1.0) + body.cm_axial * slope).powi(2) + (tip * across * across + inertia) * slope * slope;
    let (mut stiff, mut mass) = (0.0, top);
    for &(x, wq) in &nodes {
        let props = blade.props_at(x);
        let ei = if direction == Direction::Lag { props.lag_stiffness } else { props.flap_stiffness };
        let xi = x / l;
        stiff += wq * (ei * (p.derivative(2, xi) / (l * l)).powi(2) + w2 * pull(x) * (p.derivative(1, xi) / l).powi(2));
        mass += wq * props.mass * p.value(xi).powi(2);
    }
    ((stiff - soft * w2 * mass) / mass).max(0.0).sqrt()
}
