//! `constraint!` expansion: text → grammar IR → Rust code.
//!
//! The same [`auxblade_grammar::compile`] that reads `.aux` files at run time
//! runs here at compile time; every coefficient becomes a plain Rust `fn`, so
//! the expanded code has no parser and no expression interpreter.

use auxblade_grammar::codegen::emit;
use proc_macro2::{Span, TokenStream};
use quote::quote;

/// Expand `constraint!(r#"..."#)`.
pub(crate) fn expand(input: TokenStream) -> TokenStream {
    match syn::parse2::<syn::LitStr>(input) {
        Ok(lit) => expand_text(&lit.value(), &lit, "constraint!", None),
        Err(e) => e.to_compile_error(),
    }
}

/// Expand `include_constraints!("path/relative/to/CARGO_MANIFEST_DIR.aux")`.
pub(crate) fn expand_include(input: TokenStream) -> TokenStream {
    let lit = match syn::parse2::<syn::LitStr>(input) {
        Ok(l) => l,
        Err(e) => return e.to_compile_error(),
    };
    let rel = lit.value();
    let base = std::env::var("CARGO_MANIFEST_DIR").unwrap_or_else(|_| ".".into());
    let path = std::path::Path::new(&base).join(&rel);
    match std::fs::read_to_string(&path) {
        Ok(src) => {
            let abs = path.display().to_string();
            expand_text(&src, &lit, &rel, Some(abs))
        }
        Err(e) => syn::Error::new(lit.span(), format!("cannot read `{}`: {e}", path.display())).to_compile_error(),
    }
}

fn expand_text(src: &str, lit: &syn::LitStr, name: &str, track: Option<String>) -> TokenStream {
    let program = match auxblade_grammar::compile(src) {
        Ok(p) if p.rotor.is_some() => {
            let span = p.rotor.as_ref().map_or(Span::call_site(), |r| sub_span(lit, src, r.span.start, r.span.end, track.is_some()));
            let msg = auxblade_grammar::codegen::ROTOR_TEXT_ONLY;
            return quote::quote_spanned!(span=> ::core::compile_error!(#msg));
        }
        Ok(p) => p,
        Err(ds) => {
            // Every error but the last as a statement, the last as the block's
            // value: a `compile_error!` in expression position has rustc's error
            // type, which stands in for the `ConstraintSet` without diverging.
            // (A diverging placeholder such as `unreachable!()` made rustc also
            // warn "unreachable statement" at the call site.)
            let errs: Vec<TokenStream> =
                ds.0.iter()
                    .map(|d| {
                        let span = sub_span(lit, src, d.span.start, d.span.end, track.is_some());
                        let msg = match track {
                            Some(_) => format!("{name}:{}", d.plain(src)),
                            None => d.plain(src),
                        };
                        quote::quote_spanned!(span=> ::core::compile_error!(#msg))
                    })
                    .collect();
            return match errs.split_last() {
                Some((last, rest)) => quote!({ #(#rest;)* #last }),
                None => quote!(::core::compile_error!("the conditions did not compile")),
            };
        }
    };
    let tracked = track.map(|p| {
        quote!(
            const _: &str = ::core::include_str!(#p);
        )
    });
    let body = emit(&program, src, name);
    quote!({ #tracked #body })
}

/// A span inside the string literal where the toolchain allows it (raw string
/// literals on a compiler that supports `Literal::subspan`), else the literal.
fn sub_span(lit: &syn::LitStr, src: &str, start: usize, end: usize, external: bool) -> Span {
    if external {
        return lit.span();
    }
    let tok = lit.token();
    let repr = tok.to_string();
    if let Some(rest) = repr.strip_prefix('r') {
        let hashes = rest.chars().take_while(|&c| c == '#').count();
        let open = 1 + hashes + 1;
        let end = end.max(start + 1).min(src.len());
        if let Some(s) = tok.subspan(open + start..open + end) {
            return s;
        }
    }
    lit.span()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn emits_native_functions_not_text_to_parse() {
        let out = expand(quote!(
            r#"param d3 = 30 deg
at x = 0: w' * tan(d3) - phi = 0"#
        ))
        .to_string();
        assert!(out.contains("fn __aux_coef_"), "{out}");
        assert!(out.contains("checked_tan (p [0usize])"), "{out}");
        assert!(!out.contains("compile ("), "no run-time compile call: {out}");
    }

    #[test]
    fn errors_become_compile_error_with_line_col() {
        let out = expand(quote!(
            r#"at x = 0:
  dot(w * phi) = 0"#
        ))
        .to_string();
        assert!(out.contains("compile_error"), "{out}");
        assert!(out.contains("2:7: non-linear use of a field quantity"), "{out}");
    }

    #[test]
    fn non_string_input_is_an_error_not_a_panic() {
        let out = expand(quote!(42)).to_string();
        assert!(out.contains("compile_error"), "{out}");
    }
}
