//! Blade files, read and written: auxblade's TOML (docs/blade.md), BModes
//! `.bmi` files with their section-property file, OpenFAST ElastoDyn
//! main and blade `.dat` files, WindIO turbine yaml and OpenFAST BeamDyn
//! primary and blade files (6×6 sections). [`read_blade`] tells the format by content
//! ([`detect`]), so an extension is never trusted alone; [`to_toml`] writes a
//! [`Blade`] back as a commented TOML blade file (`auxblade convert`).
//!
//! The stages, one file each: `detect` (the format of a text), `tokens`
//! (the line tokenizer of the fixed-format files), `toml`, `bmodes`,
//! `elastodyn` (and `elastodyn_tower`, its tower and rotor-nacelle
//! assembly), `windio` and `beamdyn` (one reader per format), `section6`
//! (a 6×6 section reduced to the model's properties), `geometry` (the rules of stations
//! and sections every reader applies, with each format's names in the
//! messages) and `write` (the TOML writer).
//!
//! The rule for every field (docs/blade.md, "Other blade formats"): a field
//! is modelled, or it is an output or discretisation option with no
//! physics (BModes' `el_loc`, ElastoDyn's mode-shape coefficients), or it is
//! refused when nonzero with a [`BladeErrorKind::NotModelled`] error that
//! names it and its largest value. [`ReadOptions::ignore`] turns such a
//! refusal into a warning and drops the field. Axial stiffness is used
//! where the beam stretches (a tension centre off the shear centre, or a
//! tower: [`crate::model::blade::Blade::has_axial_field`]); elsewhere it
//! is read and not used, the blade being inextensional (paper Sec.
//! III.A), and a note says so once.

mod beamdyn;
mod bmodes;
mod detect;
mod elastodyn;
mod elastodyn_tower;
mod geometry;
mod note;
pub mod platform;
mod section6;
mod tokens;
mod toml;
mod windio;
mod write;

pub use detect::detect;
pub use geometry::PHYSICAL_RANGE;
pub use note::ReadNote;
pub use write::to_toml;

use crate::model::blade::{Blade, BladeError, BladeErrorKind};
use std::path::{Path, PathBuf};
use tokens::{Lines, Token};

/// How to read a blade file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReadOptions {
    /// Fields that are given but not modelled and should be dropped with a
    /// warning instead of refused (the field names the error gives, e.g.
    /// `FlStTunr`, `ixy_tip`).
    pub ignore: Vec<String>,
    /// Read a BModes tip-mass block as BModes reads it (BModes.f90, line
    /// 449: `cm_axial` is read into `cm_loc`, so the transverse offset is
    /// `cm_axial` and there is no axial one), to reproduce an old deck's
    /// numbers; by default the fields are read as labelled.
    pub bmodes_compat: bool,
    /// The component to read from a file that holds several (a WindIO
    /// yaml's `blade` or `tower`, an ElastoDyn main file's blade or tower);
    /// `None` reads the blade of those, and whatever a one-component file
    /// holds. Asking a one-component file for another is an error.
    pub component: Option<crate::model::ComponentKind>,
}

/// A blade file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BladeFormat {
    /// auxblade's TOML (docs/blade.md).
    Toml,
    /// A BModes main input file (`.bmi`) and its section-property file.
    BModes,
    /// An OpenFAST ElastoDyn main input file naming its blade file.
    ElastoDyn,
    /// An ElastoDyn blade file alone (refused: it has no length or speed).
    ElastoDynBlade,
    /// A WindIO turbine yaml (its blade's 6×6 sections).
    WindIo,
    /// An OpenFAST BeamDyn primary file and the blade file it names.
    BeamDyn,
    /// A BeamDyn blade file alone (refused: it has no length).
    BeamDynBlade,
}

impl BladeFormat {
    /// A short name for messages.
    pub fn name(self) -> &'static str {
        match self {
            BladeFormat::Toml => "auxblade TOML",
            BladeFormat::BModes => "BModes .bmi",
            BladeFormat::ElastoDyn => "ElastoDyn main file",
            BladeFormat::ElastoDynBlade => "ElastoDyn blade file",
            BladeFormat::WindIo => "WindIO yaml",
            BladeFormat::BeamDyn => "BeamDyn primary file",
            BladeFormat::BeamDynBlade => "BeamDyn blade file",
        }
    }

    /// The stable code of this format's diagnostics (docs/blade.md): an
    /// ElastoDyn main file and its blade file share one.
    pub fn code(self) -> &'static str {
        match self {
            BladeFormat::Toml => "blade::file",
            BladeFormat::BModes => "blade::bmodes",
            BladeFormat::ElastoDyn | BladeFormat::ElastoDynBlade => "blade::elastodyn",
            BladeFormat::WindIo => "blade::windio",
            BladeFormat::BeamDyn | BladeFormat::BeamDynBlade => "blade::beamdyn",
        }
    }
}

/// A blade read from a file, with what the reader has to say about it.
#[derive(Debug, Clone, PartialEq)]
pub struct BladeInput {
    pub blade: Blade,
    pub format: BladeFormat,
    /// What the reader says of the file, in the order it read it: fields
    /// dropped on request ([`ReadOptions::ignore`]; warnings) and facts the
    /// user should know (axial stiffness unused, torsion invented for
    /// ElastoDyn, the pitch setting folded into the twist; notes).
    pub notes: Vec<ReadNote>,
    /// Root conditions the file implies (BModes `hub_conn`), as `.aux` text.
    pub root_conditions: Option<String>,
    /// Every file read, the given one first.
    pub sources: Vec<PathBuf>,
}

/// Coordinates per series for blades read from BModes or ElastoDyn files,
/// which carry no count: real blades are tapered and stiff at the root, and
/// 5 per series is 1e-2 off on them (docs/blade.md, "How many digits to
/// trust").
pub const DEFAULT_COORDINATES: usize = 20;

/// Parses auxblade's TOML blade format ([`Blade::from_toml_str`]).
pub(crate) fn parse_toml(src: &str) -> Result<Blade, BladeError> {
    toml::parse(src)
}

/// The text of a file; BModes and OpenFAST files are often Latin-1, so
/// bytes that are not UTF-8 are read one character each.
fn read_text(p: &Path) -> Result<String, BladeError> {
    let bytes = std::fs::read(p).map_err(|e| BladeError::io(p, &e))?;
    Ok(match String::from_utf8(bytes) {
        Ok(s) => s,
        Err(e) => e.into_bytes().iter().map(|&b| b as char).collect(),
    })
}

/// A tower read from a file: `height` above its base at `base`, its
/// stations, top body and structural damping, with the file format's
/// default coordinates; a tower does not rotate and has no precone.
fn tower(
    height: f64,
    base: f64,
    stations: Vec<crate::model::blade::Station>,
    top: crate::model::blade::TipMass,
    damping: crate::model::blade::StructuralDamping,
) -> Blade {
    use crate::model::blade::{Coordinates, Sections};
    Blade {
        length: height,
        rotor_speed_rpm: 0.0,
        hub_radius: base,
        sections: Sections::Tabulated(stations),
        coordinates: Coordinates::uniform(DEFAULT_COORDINATES),
        tip_mass: top,
        precone: 0.0,
        structural_damping: damping,
        kind: crate::model::ComponentKind::Tower,
        bmodes_linear: false,
        inertia_per_mass: false,
    }
}

/// The root conditions of a tower clamped at its base (`what` names it in
/// the comment line).
fn clamped_base(what: &str) -> String {
    format!("# {what}, clamped at its base\nat x = 0:\n  v' = 0; w' = 0; phi = 0\n")
}

/// The file a line of `lines` names (`BldFile(1)`, `TwrFile`, BeamDyn's
/// `BldFile`), beside `path`, and its text; a failure to read it is an
/// error at that line.
fn named_file(lines: &Lines, path: &Path, key: &str, at: &Token) -> Result<(PathBuf, String), BladeError> {
    let name = at.text.trim_matches(['\'', '"']).replace('\\', "/");
    let p = path.parent().unwrap_or(Path::new(".")).join(&name);
    let text = read_text(&p).map_err(|mut e| {
        e.message = format!("{key} `{name}`: {}", e.message).into();
        (e.line, e.col, e.span, e.key, e.file) =
            (at.line as u32, at.col as u32, Some(at.span.clone()), key.into(), lines.file.clone().map(Box::new));
        e
    })?;
    Ok((p, text))
}

/// Read a blade file of any supported format.
pub fn read_blade(path: &Path, options: &ReadOptions) -> Result<BladeInput, BladeError> {
    let src = read_text(path)?;
    if src.trim().is_empty() {
        return Err(BladeError::new(BladeErrorKind::Syntax, "", "the blade file is empty").in_file(Some(path.to_path_buf())));
    }
    let format = detect(&src);
    let mut input = match format {
        BladeFormat::Toml => {
            let blade = toml::parse(&src)?;
            BladeInput { blade, format, notes: Vec::new(), root_conditions: None, sources: vec![path.to_path_buf()] }
        }
        BladeFormat::BModes => bmodes::read(path, &src, options)?,
        BladeFormat::ElastoDyn => elastodyn::read(path, &src, options)?,
        BladeFormat::ElastoDynBlade => return Err(elastodyn::blade_file_alone(&src)),
        BladeFormat::WindIo => windio::read(path, &src, options)?,
        BladeFormat::BeamDyn => beamdyn::read(path, &src, options)?,
        BladeFormat::BeamDynBlade => return Err(beamdyn::blade_file_alone(&src)),
    };
    input.format = format;
    if let Some(kind) = options.component.filter(|k| *k != input.blade.kind) {
        return Err(BladeError::new(
            BladeErrorKind::MissingKey,
            "component",
            format!("asked for the {}, but this {} holds a {} only", kind.name(), format.name(), input.blade.kind.name()),
        )
        .in_file(Some(path.to_path_buf())));
    }
    Ok(input)
}

/// A field given but not modelled: nothing when it is 0, a warning when it
/// is ignored ([`ReadOptions::ignore`]), else a refusal kept in `refused`
/// (every one is reported at once, by [`refusals`]).
#[allow(clippy::too_many_arguments)]
fn not_modelled(
    lines: &Lines,
    options: &ReadOptions,
    notes: &mut Vec<ReadNote>,
    refused: &mut Vec<BladeError>,
    key: &str,
    value: f64,
    at: &Token,
    why: &'static str,
) {
    if value == 0.0 {
        return;
    }
    if options.ignore.iter().any(|g| g == key) {
        let at = lines.file.as_ref().map_or(format!("line {}", at.line), |f| format!("{}:{}", f.display(), at.line));
        notes.push(ReadNote::Ignored { key: key.into(), group: key.into(), value, at, why });
        return;
    }
    let mut e = lines.error(BladeErrorKind::NotModelled, key, Some(at), format!("{value}: {why}"));
    e.hint = Some("give 0".into());
    e.ignore = Some(Box::new(vec![key.to_string()]));
    refused.push(e);
}

/// The first refusal, its hint naming every refused field, and every
/// field to ignore to let them all through.
fn refusals(mut refused: Vec<BladeError>) -> Result<(), BladeError> {
    if refused.is_empty() {
        return Ok(());
    }
    let all: Vec<String> = refused.iter().map(|e| e.key.clone()).collect();
    let mut first = refused.remove(0);
    if !refused.is_empty() {
        let others: Vec<String> = refused.iter().map(|e| format!("`{}` (line {})", e.key, e.line)).collect();
        first.hint = Some(format!("give 0; also refused: {}", others.join(", ")));
    }
    first.ignore = Some(Box::new(all));
    Err(first)
}
