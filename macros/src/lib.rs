//! # auxblade-macros
//!
//! `constraint!(r#"..."#)` compiles auxiliary conditions at build time, with
//! the same grammar and lowering as `.aux` files (crate `auxblade-grammar`).
//! Use it through `auxblade::constraint!`. The expansion lives in
//! the private module `expand` so it can be unit-tested without a compiler.

extern crate proc_macro;

mod expand;

/// Compile auxiliary conditions written in the auxblade language into a
/// `auxblade::constraints::ConstraintSet`. Errors point into the literal.
#[proc_macro]
pub fn constraint(input: proc_macro::TokenStream) -> proc_macro::TokenStream {
    expand::expand(input.into()).into()
}

/// Like `constraint!`, but reads the text from a file relative to the crate's
/// `CARGO_MANIFEST_DIR`; the build re-runs when the file changes.
#[proc_macro]
pub fn include_constraints(input: proc_macro::TokenStream) -> proc_macro::TokenStream {
    expand::expand_include(input.into()).into()
}
