//! `cargo fuzz run blade_toml`: the blade TOML reader on arbitrary input.
//! Any panic or stack overflow is a bug; errors must carry a span inside the
//! source.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let src = String::from_utf8_lossy(data);
    match auxblade::Blade::from_toml_str(&src) {
        Ok(b) => {
            // A blade that parses is usable: its properties are finite.
            let p = b.props_at(0.5 * b.length);
            assert!(p.mass.is_finite() && b.length.is_finite());
        }
        Err(e) => {
            let _ = e.to_string();
            if let Some(s) = &e.span {
                assert!(s.start <= s.end && s.end <= src.len(), "{e:?}");
            }
        }
    }
});
