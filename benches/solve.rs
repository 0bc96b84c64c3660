//! Per-point solve costs of design sweeps, on the paper blade (N = 15),
//! and of a rotor's point (Hammond's four blades). Run: `cargo bench
//! --bench solve`. Medians go to docs/performance.md.

use auxblade::constraints::assemble::assemble;
use auxblade::modal::{pencil_eigenvalues, solve, Options};
use auxblade::model::structural::StructuralModel;
use auxblade::sweep::{Grid, Scratch, Sweep};
use auxblade::{Blade, ConstraintSet};
use criterion::{black_box, criterion_group, criterion_main, Criterion};

fn set(path: &str) -> ConstraintSet {
    let src = std::fs::read_to_string(path).unwrap();
    ConstraintSet::from_text(path, &src).unwrap()
}

fn bench(c: &mut Criterion) {
    let model = StructuralModel::new(&Blade::paper_sample());
    for (label, file) in
        [("delta3_3rows", "examples/constraints/delta3_hinge.aux"), ("articulated_3rows_6loads", "examples/constraints/articulated.aux")]
    {
        let set = set(file);
        let base = set.bind(&[]).unwrap();
        let sw = Sweep::new(&model, &set, base, Grid { axes: vec![] }, Options::default()).unwrap();
        let mut s = sw.scratch();
        c.bench_function(&format!("refill/{label}"), |b| b.iter(|| sw.refill(black_box(&mut s), 29.95).unwrap()));
        sw.refill(&mut s, model.omega()).unwrap();
        // The full cost (Ã and C̃ factored at every point, as a sweep over a
        // spring pays), then with the factorisation reused (a sweep that
        // changes only condition rows, such as δ3).
        c.bench_function(&format!("undamped_eigenvalues/{label}"), |b| {
            b.iter(|| {
                s.forget();
                sw.kernel_eigenvalues(black_box(&mut s)).unwrap()
            });
        });
        c.bench_function(&format!("undamped_with_vectors/{label}"), |b| {
            b.iter(|| {
                s.forget();
                sw.kernel_with_vectors(black_box(&mut s)).unwrap()
            });
        });
        c.bench_function(&format!("undamped_eigenvalues_reused/{label}"), |b| {
            b.iter(|| {
                s.forget_solutions();
                sw.kernel_eigenvalues(black_box(&mut s)).unwrap()
            });
        });
        c.bench_function(&format!("undamped_with_vectors_reused/{label}"), |b| {
            b.iter(|| {
                s.forget_solutions();
                sw.kernel_with_vectors(black_box(&mut s)).unwrap()
            });
        });
        // Nothing changed since the last point: every block keeps its
        // eigenpairs (the floor of the per-point kernel cost).
        c.bench_function(&format!("undamped_with_vectors_unchanged/{label}"), |b| {
            b.iter(|| sw.kernel_with_vectors(black_box(&mut s)).unwrap());
        });
    }
    // Damped: velocity rows (R2 ≠ 0) and damper loads on all three root
    // motions. The reduction of crate::damped (order 30) as a sweep runs
    // it, and the full pencil (order 33) by faer's QZ for comparison.
    let set = set("examples/constraints/articulated.aux");
    let p = set.bind(&[("c_beta".into(), 300.0), ("c_theta".into(), 10.0), ("c_zeta".into(), 100.0)]).unwrap();
    let sw = Sweep::new(&model, &set, p.clone(), Grid { axes: vec![] }, Options::default()).unwrap();
    let mut s = sw.scratch();
    sw.refill(&mut s, model.omega()).unwrap();
    damped_kernel(c, "articulated_reduced_30", &sw, &mut s);
    // One coupled block: a lag condition that reads M_eta and a δ3 hinge
    // with a damper (order 2(15 − 1) = 28, no block splitting).
    let coupled = ConstraintSet::from_text("coupled", COUPLED).unwrap();
    let cw = Sweep::new(&model, &coupled, coupled.bind(&[]).unwrap(), Grid { axes: vec![] }, Options::default()).unwrap();
    let mut cs = cw.scratch();
    cw.refill(&mut cs, model.omega()).unwrap();
    damped_kernel(c, "coupled_reduced_28", &cw, &mut cs);
    let sys = assemble(&model, model.omega(), &set, &p).unwrap();
    c.bench_function("damped_eigenvalues/articulated_pencil_33", |b| b.iter(|| pencil_eigenvalues(black_box(&sys)).unwrap()));
    let b3 = model.dofs();
    c.bench_function("damped_with_vectors/articulated_pencil_33", |b| {
        b.iter(|| solve(black_box(&sys), &b3, &Options { method: auxblade::modal::Method::Pencil, ..Options::default() }).unwrap());
    });
}

/// The damped kernel on the refilled point of `sw`, eigenvalues alone and
/// with every vector; each iteration first forgets the blocks' kept
/// solves, so that it measures a full solve.
fn damped_kernel(c: &mut Criterion, label: &str, sw: &Sweep<'_>, s: &mut Scratch) {
    c.bench_function(&format!("damped_eigenvalues/{label}"), |b| {
        b.iter(|| {
            s.forget();
            sw.damped_eigenvalues(black_box(&mut *s)).unwrap()
        });
    });
    c.bench_function(&format!("damped_with_vectors/{label}"), |b| {
        b.iter(|| {
            s.forget();
            sw.damped_with_vectors(black_box(&mut *s)).unwrap()
        });
    });
}

/// Damped conditions that couple lag, flap and torsion into one block.
const COUPLED: &str = "param c = 200\nat x = 0:\n  spring 1e4 on v'; damper c on v'\n  M_zeta - 1e4*v' - c*dot(v') + 0.3*M_eta = 0\n  w' * tan(30 deg) - phi = 0\n  damper 80 on w'\n  M_eta - M_x * tan(30 deg) + 80*dot(w') = 0\n";

fn compile(c: &mut Criterion) {
    let mut src = String::from("param d3 = 30 deg\nparam k_beta = 1e4\nparam c_beta = 10\nparam k_theta = 67787\n");
    src.push_str("at x = 0:\n");
    for i in 0..4 {
        src.push_str(&format!("  spring k_beta*{i} on w'; damper c_beta on w'\n  M_eta*cos(d3) - M_x*sin(d3) + {i}*dot(w') = 0\n  w'*sin(d3) - phi*cos(d3) = 0\n  load on phi = -k_theta*phi - 0.5*dot(phi) + {i}\n"));
    }
    let n_statements = src.lines().filter(|l| l.starts_with("  ")).map(|l| l.split(';').count()).sum::<usize>();
    assert_eq!(n_statements, 20);
    c.bench_function("compile/20_statements", |b| b.iter(|| ConstraintSet::from_text("bench.aux", black_box(&src)).unwrap()));
}

/// Model assembly against the number of `[[station]]` tables: linear, as the
/// station lookup bisects (a linear scan would make it quadratic).
fn stations(c: &mut Criterion) {
    use auxblade::model::blade::{Sections, Station};
    let base = Blade::paper_sample();
    let p = base.props_at(0.0);
    let mut g = c.benchmark_group("model_new/tabulated_stations");
    g.sample_size(10);
    for n in [100usize, 1000, 10_000] {
        let mut b = base.clone();
        b.sections = Sections::Tabulated(
            (0..n)
                .map(|i| Station { x: if i + 1 == n { base.length } else { base.length * i as f64 / (n - 1) as f64 }, props: p })
                .collect(),
        );
        g.bench_function(n.to_string(), |bch| bch.iter(|| StructuralModel::new(black_box(&b))));
    }
    g.finish();
}

/// Joints: what moving a hinge costs. `with_joints` copies the
/// smooth A, C0, C2 and integrates the hinge's border; a hinge-placement
/// sweep point is that plus the full assemble and solve.
fn joints(c: &mut Criterion) {
    let src = std::fs::read_to_string("examples/constraints/outboard_hinge.aux").unwrap();
    let set = ConstraintSet::from_text("outboard_hinge.aux", &src).unwrap();
    for n in [10usize, 30] {
        let blade = Blade::paper_sample().with_coordinates(auxblade::model::blade::Coordinates::uniform(n));
        let model = StructuralModel::new(&blade);
        let at = |a: f64| [auxblade::model::basis::Release { field: auxblade::model::basis::Field::W, station: a * blade.length }];
        // Moving the hinge of a model that has one, as a sweep point does
        // (the smooth model is shared, not copied).
        let hinged = model.with_joints(&at(0.3));
        c.bench_function(&format!("joints/with_joints_{n}"), |b| b.iter(|| hinged.with_joints(black_box(&at(0.55)))));
        c.bench_function(&format!("joints/structural_model_{n}"), |b| b.iter(|| StructuralModel::new(black_box(&blade))));
        let p = set.bind(&[]).unwrap();
        c.bench_function(&format!("joints/hinge_point_{n}"), |b| {
            b.iter(|| {
                let m = auxblade::constraints::assemble::jointed(&hinged, &set, black_box(&p)).unwrap();
                let sys = assemble(&m, m.omega(), &set, &p).unwrap();
                solve(&sys, &m.dofs(), &Options::default()).unwrap()
            });
        });
    }
}

/// Response: the cost of one generalized-α step (forcing evaluated, the
/// step solved on the factored matrix) and of one frequency of a frequency
/// response, on the paper blade (N = 15) with the articulated root.
fn response(c: &mut Criterion) {
    use auxblade::response::{frequency_response, Alpha, Forcing, State, Stepper};
    let src = std::fs::read_to_string("examples/constraints/articulated.aux").unwrap() + "at x = L:\n  load on w = 100*cos(omega*t)\n";
    let set = ConstraintSet::from_text("articulated_tip_force.aux", &src).unwrap();
    let st = auxblade::Study::new(Blade::paper_sample(), set, &[("c_beta".into(), 300.0)], Options::default()).unwrap();
    let forcing = Forcing::new(&st).unwrap();
    let (n, nl) = (st.system.n(), st.system.n_lambda());
    let mut stepper = Stepper::new(&st.system, 1e-4, Alpha::new(0.9)).unwrap();
    let mut s = State::new(0.0, vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; nl], vec![0.0; nl]);
    let (mut f, mut r) = (vec![0.0; n], vec![0.0; nl]);
    c.bench_function("response/linear_step", |b| {
        b.iter(|| {
            let t = s.t + 1e-4;
            forcing.eval(t, 30.0, &mut f, &mut r);
            stepper.step(black_box(&mut s), &f, &r).unwrap();
        });
    });
    c.bench_function("response/frf_point", |b| b.iter(|| frequency_response(&st.system, &forcing, black_box(&[40.0])).unwrap()));
    // A nonlinear step: the hydraulic damper (load and natural condition),
    // Newton's method from the linear step, moving at a pitch rate where
    // |φ̇|φ̇ matters.
    let src = std::fs::read_to_string("examples/constraints/hydraulic_damper.aux").unwrap();
    let set = ConstraintSet::from_text("hydraulic_damper.aux", &src).unwrap();
    let st = auxblade::Study::new(Blade::paper_sample().with_rpm(0.0), set, &[], Options::default()).unwrap();
    let (n, nl) = (st.system.n(), st.system.n_lambda());
    let mut stepper = Stepper::for_study(&st, 1e-4, Alpha::new(0.9), 0.0).unwrap();
    let mut v0 = vec![0.0; n];
    v0[n - 4] = 1.0;
    let start = State::new(0.0, vec![0.0; n], v0, vec![0.0; n], vec![0.0; nl], vec![0.0; nl]);
    let (f, r) = (vec![0.0; n], vec![0.0; nl]);
    c.bench_function("response/nonlinear_step", |b| {
        b.iter_batched(|| start.clone(), |mut s| stepper.step(black_box(&mut s), &f, &r).unwrap(), criterion::BatchSize::SmallInput);
    });
}

/// Rotors: one point of a rotor's fan plot, Hammond's four blades
/// (`examples/rotor/hammond.aux`, 5 per series) at 250 rpm, on the
/// isotropic support of its x values (constant coefficients, one solve of
/// the rotor) and on its own anisotropic one (the averaged rotor's solve
/// and its Floquet analysis), against the single blade's solve.
fn rotor(c: &mut Criterion) {
    use auxblade::rotor::Rotor;
    let blade = Blade::from_toml_str(&std::fs::read_to_string("examples/rotor/hammond_blade.toml").unwrap()).unwrap().with_rpm(250.0);
    let text = std::fs::read_to_string("examples/rotor/hammond.aux").unwrap();
    let isotropic =
        text.replace("mass 8026.6, 3283.6", "mass 8026.6, 8026.6").replace("damper 51078.7, 25539.3", "damper 51078.7, 51078.7");
    let rotor = |src: &str| {
        let set = ConstraintSet::from_text("hammond.aux", src).unwrap();
        Rotor::from_study(auxblade::Study::new(blade.clone(), set, &[], Options::default()).unwrap()).unwrap()
    };
    let (constant, periodic) = (rotor(&isotropic), rotor(&text));
    assert!(!constant.periodic() && periodic.periodic());
    c.bench_function("rotor/blade_point", |b| b.iter(|| black_box(&constant.blade).solve().unwrap()));
    c.bench_function("rotor/constant_point", |b| b.iter(|| black_box(&constant).solve().unwrap()));
    c.bench_function("rotor/floquet_point", |b| b.iter(|| black_box(&periodic).solve().unwrap()));
    fan_plots(c, &constant);
}

/// Issue #32's fan plots: 200 rotor speeds, 50–400 rpm, the lowest 8
/// modes tracked, on one core ([`Sweep::run`], the sweep a `sweep --vary
/// rotor_speed_rpm=lin:50:400:200 --count 8 --threads 1` runs once its
/// grid is checked): the single blade's (its sweep kernel) and the
/// isotropic rotor's of four such blades (its multiblade solve per point).
fn fan_plots(c: &mut Criterion, rotor: &auxblade::rotor::Rotor) {
    use auxblade::front::{AxisRequest, SweepRequest};
    use auxblade::sweep::{parse_vary, RunOptions, Written};
    let study = &rotor.blade;
    let (name, spec) = parse_vary("rotor_speed_rpm=lin:50:400:200").unwrap();
    let axis =
        AxisRequest { name, spec, written: Written { rpm: true, ..Written::default() }, text: "rotor_speed_rpm=lin:50:400:200".into() };
    let request = SweepRequest { axes: vec![axis], count: Some(8), ..SweepRequest::default() };
    let grid = request.prepare(study).unwrap().grid;
    let opts = RunOptions { threads: 1, track: true, count: Some(8), progress: None };
    let run = |sweep: &Sweep<'_>| {
        let mut modes = 0;
        sweep
            .run(
                opts,
                |_, _| {},
                |r, _| {
                    modes += r.modes.len();
                    Ok(())
                },
            )
            .unwrap();
        assert_eq!(modes, 200 * 8);
    };
    let blade = Sweep::new(&study.model, &study.set, study.params.clone(), grid.clone(), study.options).unwrap();
    c.bench_function("fan_plot/blade_200", |b| b.iter(|| run(black_box(&blade))));
    let mut four = Sweep::new(&study.model, &study.set, study.params.clone(), grid, study.options).unwrap();
    four.rotor = Some(rotor);
    c.bench_function("fan_plot/rotor_200", |b| b.iter(|| run(black_box(&four))));
}

criterion_group!(benches, bench, compile, stations, joints, response, rotor);
criterion_main!(benches);
