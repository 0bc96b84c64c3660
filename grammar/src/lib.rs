//! # auxblade-grammar
//!
//! The auxiliary-condition language of auxblade: a pest grammar, a typed AST
//! with spans, semantic checks, and the lowering to an IR of linear forms
//! Σ coef_k(params, blade)·Quantity_k + rest(params) (paper Eqs. 2 and 16)
//! and, for conditions nonlinear in field quantities, of expression trees
//! with their exact symbolic Jacobians (module `jacobian`).
//!
//! Both front ends — `.aux` text files read at run time and the
//! `constraint!` proc-macro — go through [`compile`], so they cannot disagree.
//! This crate has no linear algebra: it never sees a basis or a matrix.

//!
//! The `parser` feature (default) holds the pest grammar, the AST, the
//! checks, the lowering and the Jacobian. Without it only the IR types
//! remain: that is all code emitted by `constraint!` needs at run time.

#[cfg(feature = "parser")]
pub mod ast;
#[cfg(feature = "codegen")]
pub mod codegen;
pub mod diag;
pub mod ir;
#[cfg(feature = "parser")]
pub mod jacobian;
#[cfg(feature = "parser")]
pub mod lower;
#[cfg(feature = "parser")]
pub mod parse;
#[cfg(feature = "parser")]
pub mod print;
pub mod span;

pub use diag::{Code, Diagnostic, Diagnostics, Severity};
pub use ir::Program;
#[cfg(feature = "parser")]
pub use lower::{compile, compile_probe, compile_probe_on, lower};
#[cfg(feature = "parser")]
pub use parse::{parse, parse_expr};
pub use span::{LineIndex, Span};
