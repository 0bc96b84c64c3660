//! A prescribed root pitch on a δ3 blade. The pitch link drives
//! φ(0, t) + tan(δ3)·w'(0, t) = θ0 sin(Ωt), faded in over 0.3 s (a 1P
//! cyclic input, written inline with `constraint!`; a sudden start would
//! ring the undamped elastic torsion mode at ±150 N m); the flap hinge has a spring and a damper
//! (with no spring a zero-offset flap hinge is resonant at 1P and takes the
//! whole input as flapping, with no pitch and no moment). The time response
//! starts at rest, and the root reaction of the pitch condition (the
//! pitch-link moment, λ of Eq. 5a) is printed and plotted in text, against
//! the steady periodic response of `respond --harmonics 1` (the same
//! harmonic solve the library offers as `periodic_response`).
//!
//! `cargo run --release --example pitch_input`

use auxblade::modal::Options;
use auxblade::response::{self, Initial, Probe, SimulateOptions};
use auxblade::{constraint, Blade, Study};

fn main() {
    let set = constraint!(
        r#"
        param theta0 = 2 deg
        param d3 = 30 deg
        param k_beta = 2e4
        param c_beta = 2000
        param tau = 0.3
        at x = 0:
          v' = 0
          spring k_beta on w'; damper c_beta on w'
          M_eta + k_beta*w' + c_beta*dot(w') = 0
          phi + w'*tan(d3) = theta0*sin(Omega*t)*(1 - exp(-(t/tau)^2))
        "#
    );
    // The steady state of the input without its fade-in (tau → 0, so that
    // the input is periodic in Ωt for the harmonic solve).
    let periodic = Study::new(Blade::paper_sample(), set.clone(), &[("tau".into(), 1e-12)], Options::default()).expect("study");
    let study = Study::new(Blade::paper_sample(), set, &[], Options::default()).expect("study");
    let omega = study.system.omega;
    let period = 2.0 * std::f64::consts::PI / omega;
    let row = study.system.row_condition.iter().position(|&c| study.set.conditions[c].rest_uses_time).expect("the driven row");
    let forcing = response::Forcing::new(&periodic).expect("forcing");
    let (steady, above) = response::periodic_response(&periodic.system, &forcing, omega, &[1]).expect("periodic");
    assert!(above < 1e-12, "the input is one harmonic");
    let lam = steady[0].lambda[row];
    let probes = [Probe::new(&study, "phi@x=0").unwrap(), Probe::new(&study, "w'@x=0").unwrap()];
    let opts =
        SimulateOptions { t_end: 6.0 * period, dt: period / 400.0, rho_inf: 0.8, initial: Initial::Rest, every: 25, ..Default::default() };
    let h = response::simulate(&study, &probes, &opts).expect("simulate");
    println!("Ω = {omega:.3} rad/s, δ3 = 30°, θ0 = 2°: steady pitch-link moment amplitude {:.2} N m", lam.norm());
    println!("   t/T    phi(0) (deg)   flap w'(0) (deg)   lambda (N m)   steady (N m)");
    let width = 40.0;
    for (k, t) in h.t.iter().enumerate() {
        let l = h.lambda[k][row];
        let s = (lam * faer::c64::new(0.0, omega * t).exp()).re;
        let bar = ((l / lam.norm()).clamp(-1.5, 1.5) * width / 3.0 + width / 2.0).round() as usize;
        let mut line = vec![' '; width as usize + 1];
        line[(width / 2.0) as usize] = '|';
        line[bar.min(width as usize)] = '*';
        println!(
            "{:6.3}  {:12.4}  {:16.4}  {:13.3}  {:12.3}  {}",
            t / period,
            h.probes[0][k].to_degrees(),
            h.probes[1][k].to_degrees(),
            l,
            s,
            line.into_iter().collect::<String>()
        );
    }
    println!("largest condition residual {:.1e}", h.max_residual);
}
