//! `cargo fuzz run compile`: the `.aux` front end on arbitrary input.
//! Any panic, stack overflow, or diagnostic span outside the source is a bug.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let src = String::from_utf8_lossy(data);
    match auxblade_grammar::compile(&src) {
        Ok(p) => {
            for c in &p.conditions {
                assert!(c.span.end <= src.len());
                let _ = auxblade_grammar::print::normalized(&p, c, None);
            }
        }
        Err(ds) => {
            assert!(!ds.0.is_empty());
            for d in &ds.0 {
                assert!(d.span.start <= d.span.end && d.span.end <= src.len(), "{d:?}");
                let _ = d.plain(&src);
            }
        }
    }
    // The `--set` value path.
    let _ = auxblade_grammar::parse_expr(&src);
});
