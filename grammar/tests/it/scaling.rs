//! Large generated inputs compile (their time is measured by
//! `benches/compile.rs`, not asserted).

use crate::generated::generated;
use auxblade_grammar::compile;

#[test]
fn one_megabyte_of_generated_conditions_compiles() {
    // Compile time against size (linear; 1 MB in ≈ 0.1 s) is measured by
    // `cargo bench -p auxblade-grammar --bench compile`, not asserted here:
    // tests assert no wall-clock times.
    let small = generated(100_000);
    let large = generated(1_000_000);
    assert!(small.len() >= 100_000 && large.len() >= 1_000_000);
    let ns = compile(&small).unwrap_or_else(|ds| panic!("generated file does not compile: {}", ds.0[0].plain(&small))).conditions.len();
    let nl = compile(&large).unwrap_or_else(|ds| panic!("generated file does not compile: {}", ds.0[0].plain(&large))).conditions.len();
    assert!(nl > 9 * ns, "the large file should have ~10× the conditions: {nl} vs {ns}");
}
