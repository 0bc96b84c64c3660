//! `constraint!` diagnostics as the compiler shows them (trybuild). Each
//! failing case must point into the literal and carry `line:col:` of the
//! condition text. Regenerate the `.stderr` files with
//! `TRYBUILD=overwrite cargo test -p auxblade-macros --test ui` and review
//! them. The cases live in the macro crate so that trybuild builds only the
//! macro and the grammar, not the numerical runtime: a failing expansion is
//! `compile_error!` alone. Macro-built sets that compile are exercised by the
//! root crate's tests (`tests/macro_vs_text.rs`, examples).

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/fail_*.rs");
}
