//! Sweeps: grid specs, agreement with single solves, mode tracking through
//! the Fig. 2 veering, streaming output that survives a kill.

use crate::common::*;
use auxblade::modal::Options;
use auxblade::model::structural::StructuralModel;
use auxblade::sweep::{parse_vary, Axis, Grid, PointResult, RunOptions, Spec, Sweep, Target};
use auxblade::Blade;

fn run(model: &StructuralModel, set: &auxblade::ConstraintSet, axes: Vec<Axis>, track: bool) -> Vec<PointResult> {
    run_on(model, set, axes, track, 2)
}

fn run_on(model: &StructuralModel, set: &auxblade::ConstraintSet, axes: Vec<Axis>, track: bool, threads: usize) -> Vec<PointResult> {
    let base = set.bind(&[]).unwrap();
    let sw = Sweep::new(model, set, base, Grid { axes }, Options::default()).unwrap();
    let mut out = Vec::new();
    sw.run(
        RunOptions { threads, track, count: None, progress: None },
        |_, _| {},
        |r, _| {
            out.push(r.clone());
            Ok(())
        },
    )
    .unwrap();
    out
}

fn axis(set: &auxblade::ConstraintSet, arg: &str) -> Axis {
    let (name, spec) = parse_vary(arg).unwrap();
    let target = if name == "rotor_speed_rpm" { Target::RotorSpeedRpm } else { Target::Param(set.param_index(&name).unwrap()) };
    Axis { name, target, values: spec.values(), spec, unit: Default::default() }
}

#[test]
fn specs_parse_with_units_and_reject_bad_ones() {
    let (_, s) = parse_vary("d3=lin:0deg:90deg:91").unwrap();
    let v = s.values();
    assert_eq!(v.len(), 91);
    assert!((v[90] - std::f64::consts::FRAC_PI_2).abs() < 1e-15 && v[1] == 1f64.to_radians());
    let (_, s) = parse_vary("k=log:1:1e9:10").unwrap();
    let v = s.values();
    assert!((v[9] - 1e9).abs() < 1e-3 && (v[1] - 10.0).abs() < 1e-12);
    // The ends are the values given, bit for bit.
    for spec in ["k=log:1:1000:4", "k=lin:0.1:0.3:3", "k=log:0.1:7.3:9"] {
        let v = parse_vary(spec).unwrap().1.values();
        let (_, rest) = spec.split_once(':').unwrap();
        let ends: Vec<f64> = rest.split(':').take(2).map(|t| t.parse().unwrap()).collect();
        assert_eq!((v[0], *v.last().unwrap()), (ends[0], ends[1]), "{spec}: {v:?}");
    }
    assert_eq!(parse_vary("rotor_speed_rpm=list:0,100rpm,286").unwrap().1, Spec::List(vec![0.0, 100.0, 286.0]));
    for bad in ["k=log:0:1:5", "k=lin:0:1:0", "k=lin:0:1", "k=cubic:0:1:3", "k=list:", "k=lin:0:1x:3", "k"] {
        assert!(parse_vary(bad).is_err(), "{bad} should be rejected");
    }
}

#[test]
fn sweep_equals_single_solves() {
    let set = text("examples/constraints/articulated.aux");
    let blade = Blade::paper_sample();
    let m = model(&blade);
    let res = run(&m, &set, vec![axis(&set, "k_beta=log:1:1e8:9"), axis(&set, "rotor_speed_rpm=list:0,150,286")], false);
    assert_eq!(res.len(), 27);
    for r in &res {
        let (k, rpm) = (r.values[0], r.values[1]);
        let single_model = model(&blade.with_rpm(rpm));
        let sol = solve(&single_model, &set, &[("k_beta", k)]);
        // The sweep drops the artefact roots of the damped natural
        // conditions (tests/it/artefacts.rs); compare the blade's modes.
        let blade_modes: Vec<&auxblade::modal::Mode> = sol.modes.iter().filter(|m| m.kind == auxblade::modal::Kind::Blade).collect();
        assert_eq!(blade_modes.len(), r.modes.len(), "point {}", r.point);
        for (a, b) in r.modes.iter().zip(blade_modes.iter().copied()) {
            let (sa, sb) = (a.s, faer::c64::new(b.eigenvalue[0], b.eigenvalue[1]));
            assert!(
                (sa - sb).norm() <= 1e-12 * sb.norm().max(1e-300) || (sa - sb).norm() == 0.0,
                "point {} ({k}, {rpm} rpm): {sa} vs {sb}",
                r.point
            );
            assert_eq!(a.dominant, b.dominant);
        }
    }
}

#[test]
fn damped_sweep_equals_single_solves_on_both_damped_paths() {
    // Dampers in the natural conditions (R2 ≠ 0): the sweep's allocation-
    // free reduction (crate::damped) against `modal::solve` point by point,
    // including a weak damper whose points both send to the full pencil.
    let set = text("examples/constraints/articulated.aux");
    let blade = Blade::paper_sample();
    let m = model(&blade);
    let base = set.bind(&[("c_beta".into(), 300.0), ("c_theta".into(), 10.0)]).unwrap();
    let axes = vec![axis(&set, "c_zeta=list:0.01,30,300,3000,1e5"), axis(&set, "rotor_speed_rpm=list:0,286")];
    let sw = Sweep::new(&m, &set, base, Grid { axes }, Options::default()).unwrap();
    let mut res = Vec::new();
    sw.run(
        RunOptions { threads: 2, track: true, count: None, progress: None },
        |_, _| {},
        |r, _| {
            res.push(r.clone());
            Ok(())
        },
    )
    .unwrap();
    assert_eq!(res.len(), 10);
    // The kernel the damped points use: base c_zeta = 0 makes the lag row
    // geometric, so the reduced order is 2(15 − 1) = 28.
    let mut scratch = sw.scratch();
    assert!(sw.refill(&mut scratch, m.omega()).is_ok_and(|undamped| !undamped));
    assert_eq!(sw.damped_with_vectors(&mut scratch), Ok(28));
    for r in &res {
        let (c, rpm) = (r.values[0], r.values[1]);
        let single_model = model(&blade.with_rpm(rpm));
        let sol = solve(&single_model, &set, &[("c_beta", 300.0), ("c_theta", 10.0), ("c_zeta", c)]);
        let want = if c < 1.0 { auxblade::modal::Method::Pencil } else { auxblade::modal::Method::Reduced };
        assert_eq!(sol.method, want, "c_zeta = {c}");
        // The sweep drops the artefact roots of the damped natural
        // conditions (tests/it/artefacts.rs); compare the blade's modes.
        let blade_modes: Vec<&auxblade::modal::Mode> = sol.modes.iter().filter(|m| m.kind == auxblade::modal::Kind::Blade).collect();
        assert_eq!(blade_modes.len(), r.modes.len(), "point {}", r.point);
        assert!(sol.modes.iter().any(|m| m.damping_ratio > 1e-3), "damping shows at c_zeta = {c}");
        for (a, b) in r.modes.iter().zip(blade_modes.iter().copied()) {
            let (sa, sb) = (a.s, faer::c64::new(b.eigenvalue[0], b.eigenvalue[1]));
            assert!((sa - sb).norm() <= 1e-12 * sb.norm().max(1.0), "point {} ({c}, {rpm} rpm): {sa} vs {sb}", r.point);
            assert_eq!(a.dominant, b.dominant, "point {}: {sa}", r.point);
            assert!(a.track.is_some());
        }
    }
}

#[test]
fn blocks_an_axis_leaves_alone_keep_their_solve_with_the_bits_of_a_fresh_one() {
    // A sweep axis moves the blocks its parameter enters: d3 the flap and
    // torsion block, k_beta the flap block, c_zeta the lag block. The other
    // blocks keep their last solve; every point then equals, bit for bit,
    // the same point solved on a scratch that kept nothing.
    let blade = Blade::paper_sample();
    let m = model(&blade);
    let dofs = m.dofs();
    let springs = [("c_beta".to_string(), 300.0), ("c_theta".into(), 10.0), ("c_zeta".into(), 100.0)];
    for (file, sets, vary, kept) in [
        ("examples/constraints/delta3_hinge.aux", &springs[..0], "d3=lin:5deg:60deg:6", (1, 0)),
        ("examples/constraints/articulated.aux", &springs[..], "k_beta=log:1e2:1e6:6", (0, 2)),
        ("examples/constraints/articulated.aux", &springs[..2], "c_zeta=log:30:1e5:6", (0, 2)),
    ] {
        let set = text(file);
        let sw = Sweep::new(&m, &set, set.bind(sets).unwrap(), Grid { axes: vec![axis(&set, vary)] }, Options::default()).unwrap();
        let (mut warm, mut cold) = (sw.scratch(), sw.scratch());
        for p in 0..6 {
            let got = sw.solve_point(p, &mut warm, &dofs).unwrap();
            if p > 0 {
                assert_eq!(warm.kept_blocks(), kept, "{vary}: point {p}");
            }
            cold.forget();
            let want = sw.solve_point(p, &mut cold, &dofs).unwrap();
            assert_eq!(cold.kept_blocks(), (0, 0), "{vary}: point {p}");
            assert_eq!(got.modes.len(), want.modes.len(), "{vary}: point {p}");
            for (a, b) in got.modes.iter().zip(&want.modes) {
                assert_eq!((a.s.re.to_bits(), a.s.im.to_bits()), (b.s.re.to_bits(), b.s.im.to_bits()), "{vary}: point {p}");
                assert_eq!((a.dominant, a.kind), (b.dominant, b.kind), "{vary}: point {p}");
            }
            assert!(got.q.iter().zip(&want.q).all(|(x, y)| x.re.to_bits() == y.re.to_bits() && x.im.to_bits() == y.im.to_bits()));
            assert_eq!(got.q.len(), want.q.len());
        }
    }
}

/// Branches of a fine sweep followed by eigenvalue continuity alone (linear
/// prediction, nearest frequency): the reference the tracker must agree with.
fn continuity_branches(points: &[PointResult]) -> Vec<Vec<f64>> {
    let n = points[0].modes.len();
    let mut br: Vec<Vec<f64>> = (0..n).map(|i| vec![points[0].modes[i].frequency_rad_s]).collect();
    for p in &points[1..] {
        let f: Vec<f64> = p.modes.iter().map(|m| m.frequency_rad_s).collect();
        let pred: Vec<f64> = br.iter().map(|b| if b.len() >= 2 { 2.0 * b[b.len() - 1] - b[b.len() - 2] } else { b[b.len() - 1] }).collect();
        let cost: Vec<Vec<f64>> = pred.iter().map(|q| f.iter().map(|x| (q - x).abs()).collect()).collect();
        let a = auxblade_dense::assignment::assign(&cost);
        for (i, j) in a.iter().enumerate() {
            br[i].push(f[j.unwrap()]);
        }
    }
    br
}

#[test]
fn tracks_follow_the_smooth_branches_through_the_fig2_veering() {
    let set = text("examples/constraints/delta3_sincos.aux");
    let m = model(&Blade::paper_sample());
    let fine = run(&m, &set, vec![axis(&set, "d3=lin:60deg:90deg:1201")], false);
    let branches = continuity_branches(&fine);
    let coarse = run(&m, &set, vec![axis(&set, "d3=lin:60deg:90deg:31")], true);
    // Every track must stay on one continuity branch.
    let mut tracks: std::collections::BTreeMap<usize, Vec<(usize, f64)>> = Default::default();
    for (k, p) in coarse.iter().enumerate() {
        for mode in &p.modes {
            tracks.entry(mode.track.unwrap()).or_default().push((k * 40, mode.frequency_rad_s));
        }
    }
    let mut checked = 0;
    for (id, pts) in &tracks {
        let branch_of = |(i, f): (usize, f64)| branches.iter().position(|b| (b[i] - f).abs() <= 1e-9 * f.max(1.0)).unwrap();
        let b0 = branch_of(pts[0]);
        for &pt in pts {
            assert_eq!(branch_of(pt), b0, "track {id} jumps branch at fine index {}", pt.0);
        }
        checked += 1;
    }
    assert_eq!(checked, coarse[0].modes.len(), "one track per mode, none restarted");
}

#[test]
fn tracks_keep_their_mode_through_true_crossings_of_a_campbell_diagram() {
    // Rigid flap (≈ Ω) crosses the first lag mode near 230 rpm: uncoupled
    // modes cross, and sorted index would swap them; tracks must not.
    let set = text("examples/constraints/delta3_hinge.aux");
    let m = model(&Blade::paper_sample());
    let fine = run(&m, &set, vec![axis(&set, "rotor_speed_rpm=lin:0:400:4001")], false);
    let branches = continuity_branches(&fine);
    let coarse = run(&m, &set, vec![axis(&set, "rotor_speed_rpm=lin:0:400:41")], true);
    let mut crossings = 0;
    for (k, p) in coarse.iter().enumerate().skip(1) {
        for mode in &p.modes {
            let prev = coarse[k - 1].modes.iter().find(|q| q.track == mode.track).expect("track continues");
            let b = |i: usize, f: f64| branches.iter().position(|b| (b[i] - f).abs() <= 1e-9 * f.max(1.0)).unwrap();
            assert_eq!(
                b(k * 100, mode.frequency_rad_s),
                b((k - 1) * 100, prev.frequency_rad_s),
                "track {:?} jumps at {} rpm",
                mode.track,
                p.values[0]
            );
            let (ia, ib) = (
                p.modes.iter().position(|q| q.track == mode.track).unwrap(),
                coarse[k - 1].modes.iter().position(|q| q.track == mode.track).unwrap(),
            );
            crossings += usize::from(ia != ib);
        }
    }
    assert!(crossings >= 2, "the test needs real crossings, found {crossings}");
}

#[test]
fn rows_the_basis_satisfies_are_dropped_in_sweeps_as_in_single_solves() {
    // `w = 0` at the root holds in the basis (no root translation); its row
    // is rounding noise and must be dropped, not imposed, at every point.
    let set = auxblade::ConstraintSet::from_text("z", "param k = 1e4\nat x = 0:\n  w = 0\n  v' = 0\n  spring k on w'\n").unwrap();
    let blade = Blade::paper_sample();
    let m = model(&blade);
    let res = run(&m, &set, vec![axis(&set, "k=log:1:1e6:4")], false);
    for r in &res {
        let sol = solve(&m, &set, &[("k", r.values[0])]);
        assert_eq!(sol.modes.len(), r.modes.len());
        for (a, b) in r.modes.iter().zip(&sol.modes) {
            assert!(
                (a.frequency_rad_s - b.frequency_rad_s).abs() <= 1e-10 * b.frequency_rad_s.max(1.0),
                "k = {}: {} vs {}",
                r.values[0],
                a.frequency_rad_s,
                b.frequency_rad_s
            );
        }
    }
}

#[test]
fn tracked_grids_agree_between_one_and_two_threads_across_chunks() {
    // 23 × 30 = 690 points: several chunks (CHUNK_PER_WORKER points per
    // worker: 64 with one thread, 128 with two), with line starts on both
    // sides of the boundaries. Track ids must not depend on the thread
    // count or the chunking, and results reach the sink with q freed.
    assert_eq!(512 % (2 * auxblade::sweep::CHUNK_PER_WORKER), 0, "512 is a chunk boundary for both");
    let set = text("examples/constraints/articulated.aux");
    let m = model(&Blade::paper_sample());
    let axes = || vec![axis(&set, "k_beta=log:1:1e8:23"), axis(&set, "rotor_speed_rpm=lin:0:400:30")];
    let (one, two) = (run_on(&m, &set, axes(), true, 1), run_on(&m, &set, axes(), true, 2));
    assert_eq!(one.len(), 690);
    for (a, b) in one.iter().zip(&two) {
        assert_eq!(a.point, b.point);
        let ta: Vec<_> = a.modes.iter().map(|m| m.track).collect();
        let tb: Vec<_> = b.modes.iter().map(|m| m.track).collect();
        assert_eq!(ta, tb, "point {}", a.point);
        assert!(a.q.is_empty() && a.modes.iter().all(|m| m.track.is_some()), "point {}", a.point);
    }
    // Tracks continue across the chunk boundary (points 511 → 512 lie on
    // one rotor-speed line): most ids at 512 were already in use at 511.
    let ids = |p: usize| one[p].modes.iter().filter_map(|m| m.track).collect::<std::collections::BTreeSet<_>>();
    let shared = ids(511).intersection(&ids(512)).count();
    assert!(shared >= one[512].modes.len() - 2, "{shared} of {} ids continue", one[512].modes.len());
}

#[test]
fn pipelined_tracks_equal_point_by_point_linking() {
    // 3 × 1300 points: many chunks, so every pipeline stage runs beside
    // the others, and a point's predecessor (1300 points back, along the
    // first axis) lies chunks behind it, in the tracker's window. The
    // reference solves each point on its own and links it to its grid
    // predecessor in order, with no pipeline.
    let set = text("examples/constraints/articulated.aux");
    let m = model(&Blade::paper_sample());
    let axes = || vec![axis(&set, "k_beta=list:0,300,1e5"), axis(&set, "rotor_speed_rpm=lin:0:400:1300")];
    let piped = run_on(&m, &set, axes(), true, 2);
    let sw = Sweep::new(&m, &set, set.bind(&[]).unwrap(), Grid { axes: axes() }, Options::default()).unwrap();

    let blocks = auxblade::model::DofMap::new(&m.basis);
    let mut s = sw.scratch();
    let mut seq: Vec<PointResult> = Vec::new();
    let mut next_id = 0;
    for p in 0..sw.grid.len() {
        let mut r = sw.solve_point(p, &mut s, &blocks).unwrap();
        match sw.grid.predecessor(p, sw.track_stride(None)) {
            None => auxblade::sweep::track::start(&mut r.modes, &mut next_id),
            Some(q) => auxblade::sweep::track::link(&seq[q], &mut r, &mut next_id),
        }
        seq.push(r);
    }
    assert_eq!(piped.len(), seq.len());
    for (a, b) in piped.iter().zip(&seq) {
        assert_eq!(a.point, b.point);
        let ta: Vec<_> = a.modes.iter().map(|m| m.track).collect();
        let tb: Vec<_> = b.modes.iter().map(|m| m.track).collect();
        assert_eq!(ta, tb, "point {}", a.point);
        for (x, y) in a.modes.iter().zip(&b.modes) {
            assert_eq!(x.s, y.s, "point {}", a.point);
        }
    }
}

#[test]
fn a_failing_point_ends_the_sweep_after_every_point_before_it_is_written() {
    // tan(90°) makes a coefficient non-finite. Every point before the
    // failing one reaches the sink, in order, tracked; none after it does,
    // even though the chunk was solved in parallel past it.
    let set = auxblade::ConstraintSet::from_text(
        "tan.aux",
        "param d3 = 30 deg\nat x = 0:\n  v' = 0\n  w' * tan(d3) - phi = 0\n  M_eta - M_x * tan(d3) = 0\n",
    )
    .unwrap();
    let m = model(&Blade::paper_sample());
    for (vary, bad) in [("d3=lin:0deg:90deg:1500", 1499), ("d3=list:0deg,10deg,90deg,20deg,30deg", 2)] {
        let sw = Sweep::new(&m, &set, set.bind(&[]).unwrap(), Grid { axes: vec![axis(&set, vary)] }, Options::default()).unwrap();
        for threads in [1, 2] {
            let mut got = Vec::new();
            let res = sw.run(
                RunOptions { threads, track: true, count: None, progress: None },
                |_, _| {},
                |r, _| {
                    got.push((r.point, r.modes.iter().all(|m| m.track.is_some())));
                    Ok(())
                },
            );
            match res {
                Err(auxblade::sweep::RunError::Point(e)) => assert!(e.to_string().starts_with(&format!("point {bad}:")), "{e}"),
                other => panic!("{vary}: expected the point error, got {other:?}"),
            }
            assert_eq!(got.len(), bad, "{vary}, {threads} thread(s)");
            assert!(got.iter().enumerate().all(|(i, &(p, tracked))| p == i && tracked), "{vary}, {threads} thread(s)");
        }
    }
}

#[test]
fn axes_carry_the_unit_they_were_given_in() {
    use auxblade::sweep::AxisUnit;
    let p = Target::Param(0);
    assert_eq!(AxisUnit::of("lin:0:80deg:9", p), AxisUnit::Degrees);
    assert_eq!(AxisUnit::of("list:10deg,40deg", p), AxisUnit::Degrees);
    assert_eq!(AxisUnit::of("log:1:1e9:60", p), AxisUnit::Si);
    assert_eq!(AxisUnit::of("lin:0:400:81", Target::RotorSpeedRpm), AxisUnit::Rpm);
    // Held in SI, shown in the unit given.
    assert_eq!(AxisUnit::Degrees.show(std::f64::consts::FRAC_PI_2), 90.0);
    assert_eq!(AxisUnit::Si.show(0.5), 0.5);
    assert_eq!((AxisUnit::Degrees.symbol(), AxisUnit::Si.symbol()), (Some("deg"), None));
}

#[test]
fn refill_writes_exactly_the_rows_of_assemble() {
    // One row path: a sweep's refilled scratch equals `assemble`'s system
    // bit for bit, dropped rows included (w = 0 at the root is satisfied by
    // the basis up to rounding: both must drop it).
    let m = model(&Blade::paper_sample());
    let extra = "param k = 5e3\nparam c = 40\nat x = 0:\n  w = 0\n  v' = 0\n  spring k on w'; damper c on w'\n  M_eta + k*w' + c*dot(w') = 0\nat x = 0.5*L:\n  mass 3 on w\n";
    let sets = [
        (text("examples/constraints/delta3_hinge.aux"), vec![("d3", 0.7)]),
        (text("examples/constraints/articulated.aux"), vec![("c_beta", 300.0), ("c_theta", 10.0), ("c_zeta", 100.0)]),
        (auxblade::ConstraintSet::from_text("extra.aux", extra).unwrap(), vec![]),
    ];
    for (set, p) in &sets {
        let p: Vec<(String, f64)> = p.iter().map(|(k, v)| (k.to_string(), *v)).collect();
        let base = set.bind(&p).unwrap();
        let sw = Sweep::new(&m, set, base.clone(), Grid { axes: vec![] }, Options::default()).unwrap();
        let mut s = sw.scratch();
        for omega in [0.0, 12.0, m.omega(), 41.9] {
            sw.refill(&mut s, omega).unwrap();
            let sys = auxblade::constraints::assemble(&m, omega, set, &base).unwrap();
            let want = sys.row_major();
            let (got, want) = (s.view(), want.view());
            assert_eq!(got.n_lambda, want.n_lambda, "{} at Ω = {omega}: rows kept", set.name);
            for (name, g, w) in
                [("A", got.a, want.a), ("B", got.b, want.b), ("C", got.c, want.c), ("R1", got.r1, want.r1), ("R2", got.r2, want.r2)]
            {
                assert!(g == w, "{} at Ω = {omega}: {name} differs", set.name);
            }
        }
    }
}

#[test]
fn a_parameter_used_as_a_rate_carries_its_unit() {
    // For plot axis labels: the unit of a parameter that
    // is a whole spring, damper or mass rate.
    let src = "param k = 1\nparam kt = 2\nparam c = 3\nparam cw = 4\nparam mt = 5\nparam j = 6\nparam mixed = 7\nparam free = 8\n\
               at x = 0:\n  spring k on w'; spring 2*kt on w\n  damper c on phi; damper -cw on v\n  mass mt on v; mass j on phi\n\
               at x = L:\n  spring mixed on w; spring mixed on phi\n  w' = free * w\n";
    let set = auxblade::ConstraintSet::from_text("units.aux", src).unwrap();
    let unit = |n: &str| set.param_rate_unit(set.param_index(n).unwrap());
    assert_eq!(unit("k"), Some("N m/rad"));
    assert_eq!(unit("kt"), Some("N/m"));
    assert_eq!(unit("c"), Some("N m s/rad"));
    assert_eq!(unit("cw"), Some("N s/m"));
    assert_eq!(unit("mt"), Some("kg"));
    assert_eq!(unit("j"), Some("kg m^2"));
    assert_eq!(unit("mixed"), None, "two uses with different units");
    assert_eq!(unit("free"), None, "not a load rate");
}

/// Shards are the grid's outermost axis cut into contiguous blocks whose
/// sizes differ by at most one; together, in order, they are the grid.
#[test]
fn shards_partition_the_grid_in_order() {
    let set = text("examples/constraints/articulated.aux");
    let ax = |n: &str, v: Vec<f64>| Axis::resolve(&set, n, Spec::List(v), auxblade::sweep::Written::default()).unwrap();
    let grid = Grid {
        axes: vec![
            ax("k_beta", (0..7).map(|i| 1e3 * (i + 1) as f64).collect()),
            ax("k_zeta", vec![1e4, 1e5]),
            ax("rotor_speed_rpm", vec![0.0, 200.0, 300.0]),
        ],
    };
    for n in 1..=7 {
        let mut next = 0;
        let mut values = Vec::new();
        let sizes: Vec<usize> = (0..n).map(|i| grid.shard(i, n).unwrap().outer.len()).collect();
        assert!(sizes.iter().max().unwrap() - sizes.iter().min().unwrap() <= 1, "{sizes:?}");
        for i in 0..n {
            let s = grid.shard(i, n).unwrap();
            assert_eq!(s.first_point, next, "shard {i}/{n}");
            assert_eq!(s.grid.axes[1].values, grid.axes[1].values);
            next += s.grid.len();
            values.extend(s.grid.axes[0].values.clone());
        }
        assert_eq!(next, grid.len());
        assert_eq!(values, grid.axes[0].values);
    }
    assert!(matches!(grid.shard(0, 8), Err(auxblade::sweep::ShardError::TooMany { len: 7, .. })));
    assert!(matches!(grid.shard(3, 3), Err(auxblade::sweep::ShardError::Index { .. })));
    assert!(matches!(grid.shard(0, 0), Err(auxblade::sweep::ShardError::Index { .. })));
}

/// A 4-axis grid (more than the three the command line once took): every
/// point equals its single solve, and a shard's points are the whole
/// sweep's, shifted by the shard's first point.
#[test]
fn a_four_axis_sweep_and_its_shards_equal_single_solves() {
    let blade = Blade::paper_sample();
    let model = StructuralModel::new(&blade);
    let set = text("examples/constraints/articulated.aux");
    let ax = |n: &str, v: Vec<f64>| Axis::resolve(&set, n, Spec::List(v), auxblade::sweep::Written::default()).unwrap();
    let axes = vec![
        ax("k_beta", vec![1e3, 1e4, 1e5]),
        ax("k_zeta", vec![1e4, 1e6]),
        ax("k_theta", vec![3e4, 7e4]),
        ax("rotor_speed_rpm", vec![0.0, 286.0]),
    ];
    let whole = run(&model, &set, axes.clone(), true);
    assert_eq!(whole.len(), 24);
    for r in whole.iter().step_by(5) {
        let [kb, kz, kt, rpm] = r.values[..] else { panic!() };
        let study = auxblade::Study::new(
            blade.with_rpm(rpm),
            set.clone(),
            &[("k_beta".into(), kb), ("k_zeta".into(), kz), ("k_theta".into(), kt)],
            Options::default(),
        )
        .unwrap();
        let sol = study.solve().unwrap();
        for (m, s) in r.modes.iter().zip(&sol.modes) {
            assert!(
                (m.s.im - s.eigenvalue[1]).abs() <= 1e-9 * s.eigenvalue[1].abs().max(1.0),
                "point {}: {} vs {}",
                r.point,
                m.s,
                s.eigenvalue[1]
            );
        }
    }
    let grid = Grid { axes };
    let shard = grid.shard(1, 2).unwrap();
    let part = run(&model, &set, shard.grid.axes.clone(), true);
    for r in &part {
        let w = &whole[shard.first_point + r.point];
        assert_eq!(r.values, w.values);
        let (a, b): (Vec<_>, Vec<_>) = (r.modes.iter().map(|m| m.s).collect(), w.modes.iter().map(|m| m.s).collect());
        assert_eq!(a, b, "point {}", w.point);
    }
}

/// Axis names and units resolve once for every front end: bare values in
/// the declared unit, units that do not apply refused.
#[test]
fn axes_resolve_names_and_units() {
    use auxblade::sweep::{AxisError, AxisUnit, Written};
    let set = text("examples/constraints/delta3_hinge.aux");
    let a = Axis::resolve(&set, "d3", Spec::List(vec![30.0]), Written::default()).unwrap();
    assert_eq!((a.unit, a.column()), (AxisUnit::Degrees, "d3_deg".to_string()));
    assert!((a.values[0] - std::f64::consts::PI / 6.0).abs() < 1e-15);
    let r = Axis::resolve(&set, "rotor_speed_rpm", Spec::List(vec![0.0, 300.0]), Written::default()).unwrap();
    assert_eq!((r.unit, r.target, r.values.clone()), (AxisUnit::Rpm, Target::RotorSpeedRpm, vec![0.0, 300.0]));
    let e = Axis::resolve(&set, "d4", Spec::List(vec![1.0]), Written::default()).unwrap_err();
    assert!(matches!(&e, AxisError::Unknown { suggestion: Some(s), .. } if s == "d3"), "{e}");
    let e = Axis::resolve(&set, "rotor_speed_rpm", Spec::List(vec![-1.0]), Written::default()).unwrap_err();
    assert_eq!(e, AxisError::NegativeRpm);
    let e = Axis::resolve(&set, "d3", Spec::List(vec![1.0]), Written { rpm: true, ..Written::default() }).unwrap_err();
    assert_eq!(e, AxisError::RpmOnParam("d3".into()));
    let e = Axis::resolve(&set, "d3", Spec::List(vec![f64::NAN]), Written::default()).unwrap_err();
    assert_eq!(e, AxisError::Values("d3".into()));
}

/// The sweep's accuracy check and automatic coordinates
/// (`front::SweepRequest::resolve`): on the paper's cantilever blade over
/// 0–286 rpm, the default five per series are reported as not within 1e-4
/// at the checked points; `auto` to 1e-6 grows them until the estimate
/// there meets it, and the kept modes there then agree with a converged
/// solve (60 per series, which moves them by less than 1e-6 from 40)
/// to within 10× the tolerance.
#[test]
fn a_sweep_checks_its_accuracy_and_grows_its_series_to_a_tolerance() {
    use auxblade::front::{AxisRequest, SweepRequest};
    use auxblade::model::blade::Coordinates;
    use auxblade::sweep::Written;
    let set = text("examples/constraints/cantilever.aux");
    let study = auxblade::Study::new(Blade::paper_sample(), set, &[], Options::default()).unwrap();
    let axes = vec![AxisRequest {
        name: "rotor_speed_rpm".into(),
        spec: Spec::List(vec![0.0, 100.0, 200.0, 286.0]),
        written: Written::default(),
        text: "rotor_speed_rpm=list:0,100,200,286".into(),
    }];
    assert_eq!(
        auxblade::front::sweep::checked_points(&SweepRequest { axes: axes.clone(), ..Default::default() }.prepare(&study).unwrap().full),
        [0, 2, 3]
    );
    let fixed = SweepRequest { axes: axes.clone(), count: Some(6), ..Default::default() };
    let mut prepared = fixed.prepare(&study).unwrap();
    let (_, acc, notice) = fixed.resolve(study.clone(), &mut prepared).unwrap();
    assert_eq!((acc.per_series, acc.points, acc.tol), (5, 3, None));
    assert!(acc.worst.is_some_and(|w| w > 1e-4), "{acc:?}");
    assert_eq!(notice.level(), auxblade::front::Level::Warning, "{notice:?}");
    // Without a count, auto keeps the default 12 once the grown series hold
    // more modes (at 5 per series there are 12, all kept).
    let free = SweepRequest { axes: axes.clone(), auto: true, ..Default::default() };
    let mut prep = free.prepare(&study).unwrap();
    assert_eq!(prep.count, None);
    let (_, acc, _) = free.resolve(study.clone(), &mut prep).unwrap();
    assert!(acc.per_series < 60 && acc.worst.is_some_and(|w| w <= 1e-4), "{acc:?}");
    assert_eq!(prep.count, Some(auxblade::sweep::DEFAULT_COUNT));
    assert!(prep.notices.iter().any(|n| matches!(n, auxblade::front::Notice::DefaultCount { .. })), "{:?}", prep.notices);
    let auto = SweepRequest { axes, count: Some(6), auto: true, tol: Some(1e-6), ..Default::default() };
    let (resolved, acc, notice) = auto.resolve(study.clone(), &mut prepared).unwrap();
    assert!(acc.per_series > 5 && acc.worst.is_some_and(|w| w <= 1e-6), "{acc:?}");
    assert_eq!(notice.level(), auxblade::front::Level::Note, "{notice:?}");
    assert_eq!(resolved.blade.coordinates.flap, acc.per_series);
    let low = |s: &auxblade::Study, rpm: f64| {
        let sol = s.rebind(&[], Some(rpm)).unwrap().solve().unwrap();
        sol.modes.iter().take(6).map(|m| m.frequency_hz).collect::<Vec<f64>>()
    };
    let fine = |k: usize| study.with_coordinates(Coordinates { lag: k, flap: k, torsion: k, ..study.blade.coordinates }).unwrap();
    let (f40, f60) = (fine(40), fine(60));
    for rpm in [0.0, 200.0, 286.0] {
        assert_rel("40 vs 60 per series", &low(&f40, rpm), &low(&f60, rpm), 1e-6);
        assert_rel(&format!("auto at {rpm} rpm"), &low(&resolved, rpm), &low(&f60, rpm), 1e-5);
    }
    // A tolerance without auto is refused.
    let e = SweepRequest { tol: Some(1e-6), ..auto.clone() };
    assert!(SweepRequest { auto: false, ..e }.resolve(study, &mut prepared).is_err());
}
