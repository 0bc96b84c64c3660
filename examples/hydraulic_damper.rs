//! A hydraulic (quadratic) root pitch damper on the paper's
//! blade at 0 rpm, the nonlinear condition of the paper's Sec. II.B. The
//! damper moment −c2·φ̇|φ̇| acts as a root load and in its natural
//! condition (Eq. 29d). The text is compiled once, with the damper's exact
//! symbolic Jacobian emitted as Rust code by `constraint!`. The time
//! response is solved by Newton's method at every step.
//!
//! From the first torsion mode at two amplitudes, the tip-pitch amplitude
//! per period is printed. A quadratic damper removes a larger fraction of
//! a larger motion (equivalent linearization: dA/dt = −(4/3π)·c·ω·A²),
//! unlike a linear damper, which decays at one rate at every amplitude.
//!
//! `cargo run --release --example hydraulic_damper`

use auxblade::modal::{Family, Options};
use auxblade::response::{self, Initial, Probe, SimulateOptions};
use auxblade::{constraint, Blade, Study};

fn main() {
    let set = constraint!(
        r#"
        param k_theta = 67787
        param c2 = 20
        at x = 0:
          v' = 0
          w' = 0
          spring k_theta on phi
          load on phi = -c2*dot(phi)*abs(dot(phi))
          M_x - k_theta*phi - c2*dot(phi)*abs(dot(phi)) = 0
        "#
    );
    let study = Study::new(Blade::paper_sample().with_rpm(0.0), set, &[], Options::default()).expect("study");
    // The modes of the linearization at rest (no damping there).
    let sol = study.solve().expect("modes");
    let m = sol.modes.iter().position(|m| m.dominant == Family::Torsion && m.eigenvalue[1] > 0.0).expect("a torsion mode");
    let w = sol.modes[m].eigenvalue[1];
    let period = 2.0 * std::f64::consts::PI / w;
    println!("first torsion mode {w:.2} rad/s; tip pitch amplitude per period (deg)");
    println!("period   start 1 deg    ratio     start 5 deg    ratio");
    let mut runs = Vec::new();
    for a in [1.0f64, 5.0] {
        let opts = SimulateOptions {
            t_end: 10.0 * period,
            dt: period / 200.0,
            rho_inf: 0.9,
            initial: Initial::Mode { index: m, amplitude: a.to_radians() },
            ..Default::default()
        };
        let p = Probe::new(&study, "phi@x=L").unwrap();
        let h = response::simulate(&study, &[p], &opts).expect("simulate");
        assert!(h.max_residual <= 1e-9, "the conditions hold: {:e}", h.max_residual);
        // The largest |phi| in each period.
        let per: Vec<f64> = (0..10)
            .map(|k| {
                h.t.iter()
                    .zip(&h.probes[0])
                    .filter(|(t, _)| **t >= k as f64 * period && **t < (k + 1) as f64 * period)
                    .map(|(_, v)| v.abs())
                    .fold(0.0, f64::max)
            })
            .collect();
        runs.push(per);
    }
    for k in 0..10 {
        let r = |p: &Vec<f64>| if k == 0 { f64::NAN } else { p[k] / p[k - 1] };
        println!("{k:6}  {:12.4}  {:8.4}  {:12.4}  {:8.4}", runs[0][k].to_degrees(), r(&runs[0]), runs[1][k].to_degrees(), r(&runs[1]));
    }
}
