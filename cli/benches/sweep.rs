//! Whole-process time of the three 20 000-point CLI sweeps of
//! docs/performance.md with `--threads 1` and `--threads 2` (the target:
//! ≥ 1.8× from 1 to 2 threads). Each sample runs the release
//! binary, full CSV output to a new file. Run: `cargo bench --bench sweep`;
//! the speed-up is the ratio of the two medians of a sweep.
//! (`cli/benches/compare/sweep_scaling.py` alternates the 1- and 2-thread runs
//! instead, which is steadier on a machine whose speed drifts.)

use criterion::{criterion_group, criterion_main, Criterion};
use std::process::Command;
use std::time::Duration;

fn sweeps(c: &mut Criterion) {
    let exe = env!("CARGO_BIN_EXE_auxblade");
    let out = std::env::temp_dir().join(format!("auxblade-bench-sweep-{}.csv", std::process::id()));
    let aux = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/constraints");
    let delta3 = format!("{aux}/delta3_hinge.aux");
    let articulated = format!("{aux}/articulated.aux");
    let cases: [(&str, Vec<&str>); 3] = [
        ("undamped_tracked", vec!["--aux", &delta3, "--vary", "d3=lin:0deg:80deg:20000"]),
        ("undamped_no_track", vec!["--aux", &delta3, "--vary", "d3=lin:0deg:80deg:20000", "--no-track"]),
        ("damped_tracked", vec!["--aux", &articulated, "--set", "c_beta=300", "--set", "c_theta=10", "--vary", "c_zeta=log:30:1e5:20000"]),
    ];
    let mut g = c.benchmark_group("sweep_20k");
    g.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(8));
    for (name, args) in &cases {
        for threads in ["1", "2"] {
            g.bench_function(format!("{name}/threads_{threads}"), |b| {
                b.iter(|| {
                    let st = Command::new(exe)
                        .arg("sweep")
                        .args(args)
                        .args(["--out", out.to_str().expect("temp path is UTF-8"), "--threads", threads])
                        .status()
                        .expect("run auxblade");
                    assert!(st.success());
                });
            });
        }
    }
    g.finish();
    let _ = std::fs::remove_file(&out);
}

criterion_group!(benches, sweeps);
criterion_main!(benches);
