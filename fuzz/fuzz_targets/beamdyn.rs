//! `cargo fuzz run beamdyn`: the BeamDyn reader on arbitrary input. The
//! input is a primary file and, after the first NUL byte, the blade file it
//! names as `side.dat`. Any panic is a bug; a blade that reads has finite
//! properties, and an error's line is inside the file it names. Its
//! stiffness-proportional damping is dropped as `--ignore mu` drops it.
#![no_main]

use auxblade_fuzz::{check_read, two_files};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let dir = two_files(data, "main.dat");
    check_read(&dir, "main.dat", &["mu"]);
});
