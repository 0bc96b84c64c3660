//! `cargo fuzz run probe`: probe text (`Q@x=X`) against a blade with an
//! outboard hinge. Any panic is a bug; a diagnostic's span lies inside the
//! text, and a probe that compiles sits on the blade and reads a finite
//! value off a finite state.
#![no_main]

use auxblade::response::{Probe, ProbeError};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let study = auxblade_fuzz::hinged();
    match Probe::new(study, &text) {
        Ok(p) => {
            assert!((0.0..=study.blade.length).contains(&p.x), "{p:?}");
            let n = study.system.n();
            let q: Vec<f64> = (0..n).map(|i| 1e-3 * (i as f64 + 1.0)).collect();
            assert!(p.value(&q, &q, &q).is_finite(), "{p:?}");
        }
        Err(ProbeError::Syntax { diagnostics, .. }) => {
            for d in &diagnostics.0 {
                assert!(d.span.start <= d.span.end && d.span.end <= text.len(), "{d:?}");
            }
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
