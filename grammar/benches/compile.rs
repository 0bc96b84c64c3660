//! Compile time against input size: a generated `.aux` file of 100 KB and
//! of 1 MB (the same mix as the robustness test's). Linear growth means
//! the 1 MB median is about 10× the 100 KB one; the robustness tests assert
//! the content, this benchmark the time (tests assert no wall-clock times).

use auxblade_grammar::compile;
use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};

#[path = "../tests/it/generated.rs"]
mod generated;
use generated::generated;

fn scaling(c: &mut Criterion) {
    let mut g = c.benchmark_group("compile");
    g.sample_size(10);
    for bytes in [100_000usize, 1_000_000] {
        let src = generated(bytes);
        g.bench_with_input(BenchmarkId::new("generated", bytes), &src, |b, src| {
            b.iter(|| black_box(compile(black_box(src)).unwrap().conditions.len()));
        });
    }
    g.finish();
}

criterion_group!(benches, scaling);
criterion_main!(benches);
