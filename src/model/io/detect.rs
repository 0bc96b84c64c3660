//! Which format a blade file is, from its text alone (an extension is never
//! trusted), by structure and never by words in comments: text that parses
//! as a TOML table is auxblade's TOML (a converted file names its source
//! format in its comments); BModes and ElastoDyn files are told apart by
//! the labels beside their values (the second token of a line) and by
//! their header lines, BeamDyn by its labels and header, WindIO by its
//! top-level `components` mapping; any other text is taken for TOML, whose reader then
//! says what is wrong.

use super::BladeFormat;

/// BModes main-file labels: any one of them makes a file BModes.
const BMODES_LABELS: [&str; 5] = ["hub_conn", "beam_type", "sec_props_file", "rot_rpm", "rpm_mult"];

/// ElastoDyn main-file labels: any one of them makes a file an ElastoDyn
/// main file.
const ELASTODYN_LABELS: [&str; 5] = ["TipRad", "HubRad", "BldFile(1)", "BldFile1", "PreCone(1)"];

/// ElastoDyn blade-file labels: the station count and the table's first
/// column.
const ELASTODYN_BLADE_LABELS: [&str; 2] = ["NBlInpSt", "BlFract"];

/// BeamDyn primary-file labels.
const BEAMDYN_LABELS: [&str; 3] = ["kp_total", "member_total", "BldFile"];

/// BeamDyn blade-file labels.
const BEAMDYN_BLADE_LABELS: [&str; 2] = ["station_total", "damp_type"];

/// A WindIO turbine yaml: a top-level `components:` mapping (a line that
/// is exactly that key at no indentation).
fn is_windio(src: &str) -> bool {
    src.lines().any(|l| l.trim_end() == "components:")
}

/// The format of a blade file's text: ElastoDyn, BeamDyn and BModes are
/// told apart by their labels, WindIO by its top-level `components`
/// mapping, everything else is taken for TOML.
pub fn detect(src: &str) -> BladeFormat {
    if src.parse::<toml::Table>().is_ok_and(|t| !t.is_empty()) {
        return BladeFormat::Toml;
    }
    let has_label = |label: &str| src.lines().any(|l| l.split_whitespace().nth(1).is_some_and(|t| t.trim_end_matches(':') == label));
    let first = src.lines().find(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#')).unwrap_or("").to_ascii_uppercase();
    // Any one of a format's own labels, or its header line: a file with a
    // line missing is still told apart (and then gets that format's error).
    if BMODES_LABELS.iter().any(|l| has_label(l)) || first.contains("MAIN INPUT FILE") {
        BladeFormat::BModes
    } else if BEAMDYN_BLADE_LABELS.iter().any(|l| has_label(l)) || (first.contains("BEAMDYN") && first.contains("BLADE")) {
        BladeFormat::BeamDynBlade
    } else if BEAMDYN_LABELS.iter().any(|l| has_label(l)) || first.contains("BEAMDYN") {
        BladeFormat::BeamDyn
    } else if ELASTODYN_BLADE_LABELS.iter().any(|l| has_label(l)) || (first.contains("ELASTODYN") && first.contains("BLADE")) {
        BladeFormat::ElastoDynBlade
    } else if ELASTODYN_LABELS.iter().any(|l| has_label(l)) || first.contains("ELASTODYN") {
        BladeFormat::ElastoDyn
    } else if is_windio(src) {
        BladeFormat::WindIo
    } else {
        BladeFormat::Toml
    }
}
