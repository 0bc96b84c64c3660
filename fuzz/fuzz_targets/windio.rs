//! `cargo fuzz run windio`: the WindIO reader on arbitrary input (one yaml
//! file, its blade's 6×6 sections and its tower). Any panic is a bug; a
//! blade or tower that reads has finite properties, and an error's line is
//! inside the file.
#![no_main]

use auxblade_fuzz::{check_read, two_files};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let dir = two_files(data, "turbine.yaml");
    check_read(&dir, "turbine.yaml", &[]);
});
