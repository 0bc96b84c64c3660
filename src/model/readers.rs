//! Blade inputs other than auxblade's TOML: BModes `.bmi` files with their
//! section-property file, and OpenFAST ElastoDyn main and blade `.dat`
//! files. [`read_blade`] detects the format by content ([`detect`]), so an
//! extension is never trusted alone; [`to_toml`] writes a [`Blade`] back as
//! a commented TOML blade file (`auxblade convert`).
//!
//! The rule for every field (docs/blade.md, "Other blade formats"): a field
//! is modelled, or it is an output or discretisation option with no
//! physics (BModes' `el_loc`, ElastoDyn's mode-shape coefficients), or it is
//! refused when nonzero with a [`BladeErrorKind::NotModelled`] error that
//! names it and its largest value. [`ReadOptions::ignore`] turns such a
//! refusal into a warning and drops the field. Axial stiffness is read and
//! not used, because the model is inextensional (paper Sec. III.A): a note
//! says so once.
//!
//! Precone is modelled (docs/blade.md, "Precone"); pyBmodes ignores it.
//!
//! BModes `hub_conn` becomes root conditions ([`BladeInput::root_conditions`],
//! the text of an `.aux` file): 1 cantilever (`v' = w' = phi = 0`), 2
//! free-free (root translation on, no condition), 3 axial and torsion only
//! (root translation on, `phi = 0`), 4 pinned-free (`phi = 0`; `v(0) = w(0) = 0`
//! by the basis), as pyBmodes' `_HUB_CONN_ROOT_LOCAL` locks them.

use crate::model::blade::*;
use crate::model::blade_file;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// How to read a blade file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReadOptions {
    /// Fields that are given but not modelled and should be dropped with a
    /// warning instead of refused (the field names the error gives, e.g.
    /// `BldFlDmp`, `ixy_tip`).
    pub ignore: Vec<String>,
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
}

impl BladeFormat {
    /// A short name for messages.
    pub fn name(self) -> &'static str {
        match self {
            BladeFormat::Toml => "auxblade TOML",
            BladeFormat::BModes => "BModes .bmi",
            BladeFormat::ElastoDyn => "ElastoDyn main file",
            BladeFormat::ElastoDynBlade => "ElastoDyn blade file",
        }
    }
}

/// A blade read from a file, with what the reader has to say about it.
#[derive(Debug, Clone, PartialEq)]
pub struct BladeInput {
    pub blade: Blade,
    pub format: BladeFormat,
    /// Fields dropped on request ([`ReadOptions::ignore`]): one line each.
    pub warnings: Vec<String>,
    /// Facts the user should know (axial stiffness unused, torsion invented
    /// for ElastoDyn, the pitch setting folded into the twist).
    pub notes: Vec<String>,
    /// Root conditions the file implies (BModes `hub_conn`), as `.aux` text.
    pub root_conditions: Option<String>,
    /// Every file read, the given one first.
    pub sources: Vec<PathBuf>,
}

/// The format of a blade file's text: ElastoDyn and BModes are told apart
/// by their labels, everything else is taken for TOML.
pub fn detect(src: &str) -> BladeFormat {
    let has_label = |label: &str| src.lines().any(|l| l.split_whitespace().nth(1).is_some_and(|t| t.trim_end_matches(':') == label));
    let first = src.lines().find(|l| !l.trim().is_empty()).unwrap_or("").to_ascii_uppercase();
    // Any one of a format's own labels, or its header line: a file with a
    // line missing is still told apart (and then gets that format's error).
    if ["hub_conn", "beam_type", "sec_props_file", "rot_rpm", "rpm_mult"].iter().any(|l| has_label(l)) || first.contains("MAIN INPUT FILE")
    {
        BladeFormat::BModes
    } else if has_label("NBlInpSt") || has_label("BlFract") || (first.contains("ELASTODYN") && first.contains("BLADE")) {
        BladeFormat::ElastoDynBlade
    } else if ["TipRad", "HubRad", "BldFile(1)", "BldFile1", "PreCone(1)"].iter().any(|l| has_label(l)) || first.contains("ELASTODYN") {
        BladeFormat::ElastoDyn
    } else {
        BladeFormat::Toml
    }
}

fn read_text(p: &Path) -> Result<String, BladeError> {
    let bytes = std::fs::read(p).map_err(|e| BladeError::io(p, &e))?;
    // BModes and OpenFAST files are often Latin-1: read them byte for byte.
    Ok(match String::from_utf8(bytes) {
        Ok(s) => s,
        Err(e) => e.into_bytes().iter().map(|&b| b as char).collect(),
    })
}

/// Read a blade file of any supported format.
pub fn read_blade(path: &Path, options: &ReadOptions) -> Result<BladeInput, BladeError> {
    let src = read_text(path)?;
    if src.trim().is_empty() {
        return Err(BladeError {
            kind: BladeErrorKind::Syntax,
            message: "the blade file is empty".into(),
            key: String::new(),
            line: 0,
            col: 0,
            span: None,
            hint: None,
            file: Some(Box::new(path.to_path_buf())),
        });
    }
    let format = detect(&src);
    let mut input = match format {
        BladeFormat::Toml => {
            let blade = blade_file::parse(&src)?;
            BladeInput { blade, format, warnings: Vec::new(), notes: Vec::new(), root_conditions: None, sources: vec![path.to_path_buf()] }
        }
        BladeFormat::BModes => bmodes(path, &src, options)?,
        BladeFormat::ElastoDyn => elastodyn(path, &src, options)?,
        BladeFormat::ElastoDynBlade => {
            let lines = Lines::new(&src, None);
            let (line, col, span) = lines.find("NBlInpSt").map_or((1, 1, 0..0), |t| (t.line, t.col, t.span));
            return Err(BladeError {
                kind: BladeErrorKind::MissingKey,
                message: "an ElastoDyn blade file has no blade length, hub radius or rotor speed".into(),
                key: "NBlInpSt".into(),
                line: line as u32,
                col: col as u32,
                span: Some(span),
                hint: Some("give the ElastoDyn main file (with TipRad, HubRad, RotSpeed and BldFile(1)) instead".into()),
                file: None,
            });
        }
    };
    input.format = format;
    Ok(input)
}

/// One whitespace-separated token with its location.
#[derive(Debug, Clone)]
struct Token<'a> {
    text: &'a str,
    line: usize,
    col: usize,
    span: Range<usize>,
}

/// The lines of a fixed-format file, with `!` comments stripped (as BModes
/// and OpenFAST do), and the file name errors should carry.
struct Lines<'a> {
    src: &'a str,
    /// (byte offset of the line start, the line without its comment).
    lines: Vec<(usize, &'a str)>,
    file: Option<PathBuf>,
}

impl<'a> Lines<'a> {
    fn new(src: &'a str, file: Option<PathBuf>) -> Lines<'a> {
        let mut lines = Vec::new();
        let mut start = 0;
        for raw in src.split_inclusive('\n') {
            let l = raw.trim_end_matches(['\n', '\r']);
            let l = match l.find('!') {
                Some(i) if !l[..i].contains(['\'', '"']) || l[..i].matches(['\'', '"']).count() % 2 == 0 => &l[..i],
                _ => l,
            };
            lines.push((start, l));
            start += raw.len();
        }
        Lines { src, lines, file }
    }

    /// The whitespace-separated tokens of line `i`; a token that starts
    /// with a quote runs to the matching quote (file names with spaces).
    fn tokens(&self, i: usize) -> Vec<Token<'a>> {
        let (start, l) = self.lines[i];
        let mut out = Vec::new();
        let mut pos = 0;
        while let Some(off) = l[pos..].find(|c: char| !c.is_whitespace()) {
            let at = pos + off;
            let rest = &l[at..];
            let q = rest.chars().next().filter(|c| *c == '\'' || *c == '"');
            let len = match q.and_then(|q| rest[1..].find(q)) {
                Some(close) => close + 2,
                None => rest.find(char::is_whitespace).unwrap_or(rest.len()),
            };
            let t = &l[at..at + len];
            pos = at + len;
            out.push(Token { text: t, line: i + 1, col: l[..at].chars().count() + 1, span: start + at..start + at + t.len() });
        }
        out
    }

    /// The value token of the line whose second token is `label`.
    fn find(&self, label: &str) -> Option<Token<'a>> {
        (0..self.lines.len()).find_map(|i| {
            let t = self.tokens(i);
            (t.len() >= 2 && t[1].text.trim_end_matches(':') == label).then(|| t[0].clone())
        })
    }

    fn error(&self, kind: BladeErrorKind, key: &str, at: Option<&Token>, message: impl Into<String>) -> BladeError {
        let (line, col, span) = match at {
            Some(t) => (t.line, t.col, t.span.clone()),
            None => (self.lines.len().max(1), 1, self.src.len()..self.src.len()),
        };
        BladeError {
            kind,
            message: message.into(),
            key: key.into(),
            line: line as u32,
            col: col as u32,
            span: Some(span),
            hint: None,
            file: self.file.clone().map(Box::new),
        }
    }

    fn number(&self, key: &str, t: &Token) -> Result<f64, BladeError> {
        let s = t.text.trim_matches(['\'', '"']).replace(['d', 'D'], "e");
        match s.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(x) => Err(self.error(BladeErrorKind::NonFinite, key, Some(t), format!("value must be finite, found {x}"))),
            Err(_) => {
                Err(self.error(BladeErrorKind::WrongType, key, Some(t), format!("expected a number for `{key}`, found `{}`", t.text)))
            }
        }
    }
}

/// The labels of a BModes blade main file, in order.
const BMODES_LABELS: [&str; 45] = [
    "Echo",
    "beam_type",
    "rot_rpm",
    "rpm_mult",
    "radius",
    "hub_rad",
    "precone",
    "bl_thp",
    "hub_conn",
    "modepr",
    "TabDelim",
    "mid_node_tw",
    "tip_mass",
    "cm_loc",
    "cm_axial",
    "ixx_tip",
    "iyy_tip",
    "izz_tip",
    "ixy_tip",
    "izx_tip",
    "iyz_tip",
    "id_mat",
    "sec_props_file",
    "sec_mass_mult",
    "flp_iner_mult",
    "lag_iner_mult",
    "flp_stff_mult",
    "edge_stff_mult",
    "tor_stff_mult",
    "axial_stff_mult",
    "cg_offst_mult",
    "sc_offst_mult",
    "tc_offst_mult",
    "nselt",
    "tow_support",
    "wire_stiff",
    "th_wire",
    "n_attach",
    "mass_den",
    "flp_stff",
    "edge_stff",
    "tor_stff",
    "axial_stff",
    "cg_offst",
    "tc_offst",
];

/// Reads BModes' positional layout as BModes does: `com` skips a line as it
/// is (blank or not), `var` takes the first token of the next non-blank
/// line.
struct Cursor<'l, 'a> {
    lines: &'l Lines<'a>,
    pos: usize,
}

impl<'a> Cursor<'_, 'a> {
    fn com(&mut self) {
        self.pos += 1;
    }

    fn var(&mut self, key: &str) -> Result<Token<'a>, BladeError> {
        while self.pos < self.lines.lines.len() && self.lines.lines[self.pos].1.trim().is_empty() {
            self.pos += 1;
        }
        if self.pos >= self.lines.lines.len() {
            return Err(self.lines.error(BladeErrorKind::MissingKey, key, None, format!("the file ends where `{key}` was expected")));
        }
        let t = self.lines.tokens(self.pos);
        self.pos += 1;
        // BModes reads by position, so a missing or extra line shifts every
        // value after it: the label beside the value must be the expected
        // one (when the file gives one).
        if let Some(label) = t.get(1).map(|l| l.text.trim_end_matches(':')) {
            let known = BMODES_LABELS.iter().any(|k| k.eq_ignore_ascii_case(label));
            if known && !label.eq_ignore_ascii_case(key) {
                return Err(self.lines.error(
                    BladeErrorKind::Syntax,
                    key,
                    Some(&t[1]),
                    format!("expected the line of `{key}` here, found `{label}`: a line is missing or out of order"),
                ));
            }
        }
        Ok(t[0].clone())
    }

    fn num(&mut self, key: &str) -> Result<(f64, Token<'a>), BladeError> {
        let t = self.var(key)?;
        Ok((self.lines.number(key, &t)?, t))
    }
}

/// A field given but not modelled: refused when nonzero unless ignored.
/// A field given but not modelled: a warning when ignored, else a refusal
/// kept in `refused` (every one is reported at once, by [`refusals`]).
#[allow(clippy::too_many_arguments)]
fn not_modelled(
    lines: &Lines,
    options: &ReadOptions,
    warnings: &mut Vec<String>,
    refused: &mut Vec<BladeError>,
    key: &str,
    value: f64,
    at: &Token,
    why: &str,
) {
    if value == 0.0 {
        return;
    }
    if options.ignore.iter().any(|g| g == key) {
        let at = lines.file.as_ref().map_or(format!("line {}", at.line), |f| format!("{}:{}", f.display(), at.line));
        warnings.push(format!("`{key}` = {value} ({at}) is ignored (--ignore {key}): {why}"));
        return;
    }
    let mut e = lines.error(BladeErrorKind::NotModelled, key, Some(at), format!("{value}: {why}"));
    e.hint = Some(format!("give 0, or run with `--ignore {key}` to go on without it (with a warning)"));
    refused.push(e);
}

/// The first refusal, its hint naming every refused field and the one
/// `--ignore` list that passes them all (a file used to need one run per
/// field).
fn refusals(mut refused: Vec<BladeError>) -> Result<(), BladeError> {
    if refused.is_empty() {
        return Ok(());
    }
    let all: Vec<String> = refused.iter().map(|e| e.key.clone()).collect();
    let mut first = refused.remove(0);
    if !refused.is_empty() {
        let others: Vec<String> = refused.iter().map(|e| format!("`{}` (line {})", e.key, e.line)).collect();
        let flags: Vec<String> = all.iter().map(|k| format!("--ignore {k}")).collect();
        first.hint =
            Some(format!("give 0; also refused: {}; `{}` goes on without all of them (with warnings)", others.join(", "), flags.join(" ")));
    }
    Err(first)
}

/// A precone in degrees, as radians: |β| < 90°.
fn precone_rad(lines: &Lines, key: &str, at: &Token, deg: f64) -> Result<f64, BladeError> {
    if deg.abs() >= 90.0 {
        return Err(lines.error(
            BladeErrorKind::OutOfRange,
            key,
            Some(at),
            format!("the precone must be between -90 and 90 deg, found {deg}"),
        ));
    }
    Ok(deg.to_radians())
}

const AXIAL_NOTE: &str = "axial stiffness is read and not used: the model is inextensional (paper Sec. III.A)";

/// BModes `.bmi` (blade, `beam_type = 1`) and its section-property file.
fn bmodes(path: &Path, src: &str, options: &ReadOptions) -> Result<BladeInput, BladeError> {
    let lines = Lines::new(src, None);
    let mut c = Cursor { lines: &lines, pos: 0 };
    let mut warnings = Vec::new();
    let mut refused = Vec::new();
    let mut notes = Vec::new();
    c.com();
    c.com(); // title
    c.com();
    c.com();
    let _echo = c.var("Echo")?;
    let (beam_type, bt) = c.num("beam_type")?;
    if beam_type != 1.0 {
        return Err(lines.error(
            BladeErrorKind::NotModelled,
            "beam_type",
            Some(&bt),
            format!("beam_type {beam_type}: only blades (beam_type 1) are modelled (2 is a tower)"),
        ));
    }
    let (rpm, rpm_t) = c.num("rot_rpm")?;
    let (mult, _) = c.num("rpm_mult")?;
    let (radius, radius_t) = c.num("radius")?;
    let (hub_rad, hub_t) = c.num("hub_rad")?;
    let (precone, pc) = c.num("precone")?;
    let (pitch, _) = c.num("bl_thp")?;
    let (hub_conn, hc) = c.num("hub_conn")?;
    let _ = (c.var("modepr")?, c.var("TabDelim")?, c.var("mid_node_tw")?);
    if rpm * mult < 0.0 {
        return Err(lines.error(
            BladeErrorKind::OutOfRange,
            "rot_rpm",
            Some(&rpm_t),
            format!("rotor speed rot_rpm·rpm_mult = {} must not be negative", rpm * mult),
        ));
    }
    if hub_rad < 0.0 {
        return Err(lines.error(BladeErrorKind::OutOfRange, "hub_rad", Some(&hub_t), format!("must not be negative, found {hub_rad}")));
    }
    let length = radius - hub_rad;
    if length.is_nan() || length <= 0.0 {
        return Err(lines.error(
            BladeErrorKind::OutOfRange,
            "radius",
            Some(&radius_t),
            format!("the blade length radius − hub_rad = {length} must be positive"),
        ));
    }
    let precone = precone_rad(&lines, "precone", &pc, precone)?;
    if pitch != 0.0 {
        notes.push(format!(
            "the pitch setting bl_thp = {pitch} deg is added to the structural and inertial twist (the section turns as a whole)"
        ));
    }
    let root_conditions = match hub_conn {
        1.0 => "# BModes hub_conn = 1: cantilever\nat x = 0:\n  v' = 0; w' = 0; phi = 0\n",
        2.0 => "# BModes hub_conn = 2: free-free (the blade file turns root translation on)\n",
        3.0 => "# BModes hub_conn = 3: axial and torsion locked, bending free (root translation on)\nat x = 0:\n  phi = 0\n",
        4.0 => "# BModes hub_conn = 4: pinned-free (translations and twist locked, slopes free)\nat x = 0:\n  phi = 0\n",
        _ => {
            return Err(lines.error(
                BladeErrorKind::OutOfRange,
                "hub_conn",
                Some(&hc),
                format!("hub_conn {hub_conn}: expected 1 (cantilever), 2 (free-free), 3 (axial and torsion only) or 4 (pinned-free)"),
            ))
        }
    };
    c.com();
    c.com();
    // The tip-mass block, by its labels: cm_loc the transverse (chordwise,
    // along v) offset, cm_axial the axial one; ixx, iyy, izz the lag, flap
    // and torsion inertias (the file's own comments).
    let mut tip = TipMass::default();
    for key in ["tip_mass", "cm_loc", "cm_axial", "ixx_tip", "iyy_tip", "izz_tip", "ixy_tip", "izx_tip", "iyz_tip"] {
        let (x, t) = c.num(key)?;
        let slot = match key {
            "tip_mass" => &mut tip.mass,
            "cm_loc" => &mut tip.cm_offset,
            "cm_axial" => &mut tip.cm_axial,
            "ixx_tip" => &mut tip.lag_inertia,
            "iyy_tip" => &mut tip.flap_inertia,
            "izz_tip" => &mut tip.pitch_inertia,
            _ => {
                not_modelled(&lines, options, &mut warnings, &mut refused, key, x, &t, "products of tip inertia are not modelled");
                continue;
            }
        };
        if key != "cm_loc" && key != "cm_axial" && x < 0.0 {
            return Err(lines.error(BladeErrorKind::OutOfRange, key, Some(&t), format!("must not be negative, found {x}")));
        }
        *slot = x;
    }
    if tip.cm_offset != 0.0 || tip.cm_axial != 0.0 {
        warnings.push(format!(
            "tip-mass offsets read as labelled (cm_loc = {} m transverse, cm_axial = {} m axial); BModes, as ported by pyBmodes 1.19.1, takes a blade's cm_axial as the transverse offset and ignores cm_loc",
            tip.cm_offset, tip.cm_axial
        ));
    }
    c.com();
    c.com();
    let (id_mat, idt) = c.num("id_mat")?;
    if id_mat != 1.0 {
        return Err(lines.error(
            BladeErrorKind::NotModelled,
            "id_mat",
            Some(&idt),
            format!("id_mat {id_mat}: only isotropic sections (1) are modelled"),
        ));
    }
    let sp_tok = c.var("sec_props_file")?;
    let sp_name = sp_tok.text.trim_matches(['\'', '"']).replace('\\', "/");
    c.com();
    c.com();
    let mut m = [0.0; 10];
    let keys = [
        "sec_mass_mult",
        "flp_iner_mult",
        "lag_iner_mult",
        "flp_stff_mult",
        "edge_stff_mult",
        "tor_stff_mult",
        "axial_stff_mult",
        "cg_offst_mult",
        "sc_offst_mult",
        "tc_offst_mult",
    ];
    for (slot, k) in m.iter_mut().zip(keys) {
        *slot = c.num(k)?.0;
    }
    // The element layout (nselt, el_loc) is BModes' mesh: auxblade's basis
    // is global, so it has no physics here and is not read.

    let sp_path = path.parent().unwrap_or(Path::new(".")).join(&sp_name);
    let sp_src = read_text(&sp_path).map_err(|mut e| {
        let t = &sp_tok;
        e.message = format!("sec_props_file `{sp_name}`: {}", e.message);
        (e.line, e.col, e.span, e.key, e.file) = (t.line as u32, t.col as u32, Some(t.span.clone()), "sec_props_file".into(), None);
        e
    })?;
    let sp = Lines::new(&sp_src, Some(sp_path.clone()));
    let rows: Vec<usize> = (0..sp.lines.len()).filter(|&i| !sp.lines[i].1.trim().is_empty()).collect();
    if rows.len() < 4 {
        return Err(sp.error(
            BladeErrorKind::Syntax,
            "n_secs",
            None,
            "the section-property file needs a title, n_secs, a header, a units line and the rows",
        ));
    }
    let n_tok = sp.tokens(rows[1])[0].clone();
    let n_secs = sp.number("n_secs", &n_tok)?;
    if !(n_secs >= 2.0 && n_secs.fract() == 0.0) {
        return Err(sp.error(
            BladeErrorKind::Stations,
            "n_secs",
            Some(&n_tok),
            format!("need a whole number of at least 2 sections, found {n_secs}"),
        ));
    }
    let n_secs = n_secs as usize;
    const COLS: [&str; 13] = [
        "sec_loc",
        "str_tw",
        "tw_iner",
        "mass_den",
        "flp_iner",
        "edge_iner",
        "flp_stff",
        "edge_stff",
        "tor_stff",
        "axial_stff",
        "cg_offst",
        "sc_offst",
        "tc_offst",
    ];
    let mut table: Vec<([f64; 13], Vec<Token>)> = Vec::with_capacity(n_secs);
    for k in 0..n_secs {
        let Some(&i) = rows.get(4 + k) else {
            return Err(sp.error(
                BladeErrorKind::Stations,
                "n_secs",
                Some(&n_tok),
                format!("n_secs = {n_secs}, but the file has only {k} rows"),
            ));
        };
        let t = sp.tokens(i);
        if t.len() != 13 {
            return Err(sp.error(
                BladeErrorKind::Syntax,
                COLS[t.len().min(12)],
                t.get(13).or(t.last()),
                format!("row {} has {} columns, expected 13 ({})", k + 1, t.len(), COLS.join(" ")),
            ));
        }
        let mut v = [0.0; 13];
        for (j, slot) in v.iter_mut().enumerate() {
            *slot = sp.number(COLS[j], &t[j])?;
        }
        table.push((v, t));
    }
    if let Some(&i) = rows.get(4 + n_secs) {
        let t = sp.tokens(i);
        if t.len() == 13 && t.iter().all(|x| sp.number("", x).is_ok()) {
            return Err(sp.error(
                BladeErrorKind::Stations,
                "n_secs",
                Some(&n_tok),
                format!("n_secs = {n_secs}, but the table has more rows (line {} is one)", i + 1),
            ));
        }
    }
    let mut stations = Vec::with_capacity(n_secs);
    let mut axial = false;
    for (k, (v, t)) in table.iter().enumerate() {
        let at = |j: usize| &t[j];
        let x = v[0] * length;
        if k == 0 && v[0].abs() > 1e-9 {
            return Err(sp.error(
                BladeErrorKind::Stations,
                "sec_loc",
                Some(at(0)),
                format!("the first section must be at sec_loc = 0 (the blade root), found {}", v[0]),
            ));
        }
        if k == n_secs - 1 && (v[0] - 1.0).abs() > 1e-9 {
            return Err(sp.error(
                BladeErrorKind::Stations,
                "sec_loc",
                Some(at(0)),
                format!("the last section must be at sec_loc = 1 (the tip), found {}", v[0]),
            ));
        }
        if k > 0 && v[0] <= table[k - 1].0[0] {
            return Err(sp.error(
                BladeErrorKind::Stations,
                "sec_loc",
                Some(at(0)),
                format!("sec_loc must increase: {} after {}", v[0], table[k - 1].0[0]),
            ));
        }
        let scaled = |j: usize, mult: f64| v[j] * mult;
        for (j, mult) in [(3, m[0]), (4, m[1]), (5, m[2]), (6, m[3]), (7, m[4]), (8, m[5])] {
            if scaled(j, mult).is_nan() || scaled(j, mult) <= 0.0 {
                return Err(sp.error(
                    BladeErrorKind::OutOfRange,
                    COLS[j],
                    Some(at(j)),
                    format!("{} must be positive, found {} (× multiplier {mult})", COLS[j], v[j]),
                ));
            }
        }
        axial |= v[9] != 0.0;
        let props = SectionProps {
            mass: scaled(3, m[0]),
            flapwise_inertia: scaled(4, m[1]),
            chordwise_inertia: scaled(5, m[2]),
            flap_stiffness: scaled(6, m[3]),
            lag_stiffness: scaled(7, m[4]),
            torsion_stiffness: scaled(8, m[5]),
            structural_twist: (v[1] + pitch).to_radians(),
            inertial_twist: (v[2] + pitch).to_radians(),
            cg_offset: scaled(10, m[7]),
            shear_centre_offset: scaled(11, m[8]),
            tension_centre_offset: scaled(12, m[9]),
        };
        if props.chordwise_inertia < props.flapwise_inertia {
            let mut e = sp.error(
                BladeErrorKind::InertiaOrder,
                "edge_iner",
                Some(at(5)),
                format!("edge_iner ({}) is smaller than flp_iner ({})", props.chordwise_inertia, props.flapwise_inertia),
            );
            e.hint = Some(
                "a real section has edge_iner (about the axis normal to the chord) >= flp_iner; check whether the columns are swapped"
                    .into(),
            );
            return Err(e);
        }
        stations.push(Station { x: if k == n_secs - 1 { length } else { x }, props });
    }
    if axial {
        notes.push(AXIAL_NOTE.into());
    }
    let blade = Blade {
        length,
        rotor_speed_rpm: rpm * mult,
        hub_radius: hub_rad,
        sections: Sections::Tabulated(stations),
        coordinates: Coordinates { root_translation: matches!(hub_conn as i64, 2 | 3), ..Coordinates::uniform(DEFAULT_COORDINATES) },
        tip_mass: tip,
        precone,
    };
    if let Some(m) = blade_file::precone_with_offset(&blade) {
        return Err(lines.error(BladeErrorKind::NotModelled, "precone", Some(&pc), m));
    }
    refusals(refused)?;
    Ok(BladeInput {
        blade,
        format: BladeFormat::BModes,
        warnings,
        notes,
        root_conditions: Some(root_conditions.to_string()),
        sources: vec![path.to_path_buf(), sp_path],
    })
}

/// Coordinates per series for blades read from BModes or ElastoDyn files,
/// which carry no count: real blades are tapered and stiff at the root, and
/// 5 per series is 1e-2 off on them (docs/blade.md, "How many digits to
/// trust").
pub const DEFAULT_COORDINATES: usize = 20;

/// ElastoDyn main file (TipRad, HubRad, PreCone(1), RotSpeed, TipMass(1),
/// BlPitch(1), BldFile(1)) and the blade file it names.
fn elastodyn(path: &Path, src: &str, options: &ReadOptions) -> Result<BladeInput, BladeError> {
    let lines = Lines::new(src, None);
    let mut warnings = Vec::new();
    let mut refused = Vec::new();
    let mut notes = Vec::new();
    let get = |key: &str| -> Result<(f64, Token), BladeError> {
        let t = lines
            .find(key)
            .ok_or_else(|| lines.error(BladeErrorKind::MissingKey, key, None, format!("missing `{key}` in the ElastoDyn main file")))?;
        Ok((lines.number(key, &t)?, t))
    };
    let (tip_rad, tt) = get("TipRad")?;
    let (hub_rad, ht) = get("HubRad")?;
    let (rpm, rt) = get("RotSpeed")?;
    let (precone, pc) = get("PreCone(1)")?;
    let (tip, _) = get("TipMass(1)")?;
    let (pitch, _) = get("BlPitch(1)")?;
    if rpm < 0.0 {
        return Err(lines.error(BladeErrorKind::OutOfRange, "RotSpeed", Some(&rt), format!("must not be negative, found {rpm}")));
    }
    if hub_rad < 0.0 {
        return Err(lines.error(BladeErrorKind::OutOfRange, "HubRad", Some(&ht), format!("must not be negative, found {hub_rad}")));
    }
    if tip < 0.0 {
        return Err(lines.error(
            BladeErrorKind::OutOfRange,
            "TipMass(1)",
            lines.find("TipMass(1)").as_ref(),
            format!("must not be negative, found {tip}"),
        ));
    }
    let length = tip_rad - hub_rad;
    if length.is_nan() || length <= 0.0 {
        return Err(lines.error(
            BladeErrorKind::OutOfRange,
            "TipRad",
            Some(&tt),
            format!("the blade length TipRad − HubRad = {length} must be positive"),
        ));
    }
    let precone = precone_rad(&lines, "PreCone(1)", &pc, precone)?;
    if pitch != 0.0 {
        notes.push(format!("the initial pitch BlPitch(1) = {pitch} deg is added to the structural twist (the section turns as a whole)"));
    }
    let bt = lines
        .find("BldFile(1)")
        .or_else(|| lines.find("BldFile1"))
        .ok_or_else(|| lines.error(BladeErrorKind::MissingKey, "BldFile(1)", None, "missing `BldFile(1)`"))?;
    let name = bt.text.trim_matches(['\'', '"']).replace('\\', "/");
    let bpath = path.parent().unwrap_or(Path::new(".")).join(&name);
    let bsrc = read_text(&bpath).map_err(|mut e| {
        e.message = format!("BldFile(1) `{name}`: {}", e.message);
        (e.line, e.col, e.span, e.key, e.file) = (bt.line as u32, bt.col as u32, Some(bt.span.clone()), "BldFile(1)".into(), None);
        e
    })?;
    let b = Lines::new(&bsrc, Some(bpath.clone()));
    let bget = |key: &str, default: Option<f64>| -> Result<(f64, Option<Token>), BladeError> {
        match b.find(key) {
            Some(t) => Ok((b.number(key, &t)?, Some(t))),
            None => default
                .map(|d| (d, None))
                .ok_or_else(|| b.error(BladeErrorKind::MissingKey, key, None, format!("missing `{key}` in the ElastoDyn blade file"))),
        }
    };
    let (n, nt) = bget("NBlInpSt", None)?;
    let nt = nt.expect("found");
    if !(n >= 2.0 && n.fract() == 0.0) {
        return Err(b.error(
            BladeErrorKind::Stations,
            "NBlInpSt",
            Some(&nt),
            format!("need a whole number of at least 2 stations, found {n}"),
        ));
    }
    for base in ["BldFlDmp", "BldEdDmp"] {
        // One refusal (or warning) per field, for its largest value.
        let mut worst: Option<(f64, Token)> = None;
        for key in [format!("{base}(1)"), format!("{base}(2)")] {
            if let (x, Some(t)) = bget(&key, Some(0.0))? {
                if worst.as_ref().is_none_or(|(w, _)| x.abs() > w.abs()) {
                    worst = Some((x, t));
                }
            }
        }
        if let Some((x, t)) = worst {
            let why = "structural damping is not modelled (the blade is undamped; damping enters through conditions)";
            not_modelled(&b, options, &mut warnings, &mut refused, base, x, &t, why);
        }
    }
    for key in ["FlStTunr(1)", "FlStTunr(2)"] {
        if let (x, Some(t)) = bget(key, Some(1.0))? {
            if x == 1.0 {
                continue;
            }
            let why =
                "modal stiffness tuners other than 1 are not modelled (they scale ElastoDyn's assumed modes, which auxblade does not use)";
            if options.ignore.iter().any(|g| g == "FlStTunr") {
                warnings.push(format!("`{key}` = {x} (line {}) is ignored (--ignore FlStTunr): {why}", t.line));
            } else {
                let mut e = b.error(BladeErrorKind::NotModelled, "FlStTunr", Some(&t), format!("{key} = {x}: {why}"));
                e.hint = Some("give 1, or run with `--ignore FlStTunr` to go on without it (with a warning)".into());
                refused.push(e);
            }
        }
    }
    // Required by ElastoDyn, and never defaulted here: a missing line would
    // change the blade without a word.
    let adj = |key: &str| -> Result<f64, BladeError> {
        let (x, t) = bget(key, None)?;
        if x > 0.0 {
            Ok(x)
        } else {
            Err(b.error(BladeErrorKind::OutOfRange, key, t.as_ref(), format!("{key} must be positive, found {x}")))
        }
    };
    let (adj_ms, adj_fl, adj_ed) = (adj("AdjBlMs")?, adj("AdjFlSt")?, adj("AdjEdSt")?);
    // The table: the header line holding BlFract, a units line, n rows.
    let head = (0..b.lines.len()).find(|&i| b.tokens(i).iter().any(|t| t.text == "BlFract")).ok_or_else(|| {
        b.error(BladeErrorKind::MissingKey, "BlFract", None, "missing the distributed-properties table (a header line with BlFract)")
    })?;
    let cols: Vec<String> = b.tokens(head).iter().map(|t| t.text.to_string()).collect();
    let col = |name: &str| cols.iter().position(|c| c == name);
    for need in ["BlFract", "StrcTwst", "BMassDen", "FlpStff", "EdgStff"] {
        if col(need).is_none() {
            let t = b.tokens(head);
            return Err(b.error(
                BladeErrorKind::MissingKey,
                need,
                t.first(),
                format!("the distributed-properties table has no `{need}` column"),
            ));
        }
    }
    const KNOWN: [&str; 17] = [
        "BlFract",
        "PitchAxis",
        "AeroCent",
        "StrcTwst",
        "BMassDen",
        "FlpStff",
        "EdgStff",
        "GJStff",
        "EAStff",
        "Alpha",
        "FlpIner",
        "EdgIner",
        "PrecrvRef",
        "PreswpRef",
        "FlpcgOf",
        "EdgcgOf",
        "FlpEAOf",
    ];
    for (j, c) in cols.iter().enumerate() {
        if !KNOWN.contains(&c.as_str()) && c != "EdgEAOf" {
            let t = &b.tokens(head)[j];
            return Err(b.error(
                BladeErrorKind::UnknownKey,
                c,
                Some(t),
                format!("unknown column `{c}` in the distributed-properties table"),
            ));
        }
    }
    let n = n as usize;
    let mut rows = Vec::with_capacity(n);
    let mut i = head + 2;
    while rows.len() < n {
        if i >= b.lines.len() {
            return Err(b.error(
                BladeErrorKind::Stations,
                "NBlInpSt",
                Some(&nt),
                format!("NBlInpSt = {n}, but the table has only {} rows", rows.len()),
            ));
        }
        let t = b.tokens(i);
        i += 1;
        if t.is_empty() {
            continue;
        }
        if t.len() != cols.len() {
            return Err(b.error(
                BladeErrorKind::Syntax,
                &cols[t.len().min(cols.len() - 1)],
                t.get(cols.len()).or(t.last()),
                format!("this row has {} columns, the header {}", t.len(), cols.len()),
            ));
        }
        let v = cols.iter().zip(&t).map(|(c, tok)| b.number(c, tok)).collect::<Result<Vec<f64>, _>>()?;
        rows.push((v, t));
    }
    while i < b.lines.len() && b.lines[i].1.trim().is_empty() {
        i += 1;
    }
    if i < b.lines.len() {
        let t = b.tokens(i);
        if t.len() == cols.len() && t.iter().all(|x| b.number("", x).is_ok()) {
            return Err(b.error(
                BladeErrorKind::Stations,
                "NBlInpSt",
                Some(&nt),
                format!("NBlInpSt = {n}, but the table has more rows (line {} is one)", i + 1),
            ));
        }
    }
    let mut axial = false;
    let mut stations = Vec::with_capacity(n);
    for (k, (v, t)) in rows.iter().enumerate() {
        let val = |name: &str| col(name).map(|j| (v[j], &t[j]));
        let (frac, ft) = val("BlFract").expect("checked");
        if k == 0 && frac.abs() > 1e-9 {
            return Err(b.error(
                BladeErrorKind::Stations,
                "BlFract",
                Some(ft),
                format!("the first station must be at BlFract = 0, found {frac}"),
            ));
        }
        if k == n - 1 && (frac - 1.0).abs() > 1e-9 {
            return Err(b.error(
                BladeErrorKind::Stations,
                "BlFract",
                Some(ft),
                format!("the last station must be at BlFract = 1, found {frac}"),
            ));
        }
        if k > 0 && frac <= rows[k - 1].0[0] {
            return Err(b.error(
                BladeErrorKind::Stations,
                "BlFract",
                Some(ft),
                format!("BlFract must increase: {frac} after {}", rows[k - 1].0[0]),
            ));
        }
        let positive = |name: &str, adj: f64| -> Result<f64, BladeError> {
            let (x, tok) = val(name).expect("checked");
            if x * adj > 0.0 {
                Ok(x * adj)
            } else {
                Err(b.error(BladeErrorKind::OutOfRange, name, Some(tok), format!("{name} must be positive, found {x}")))
            }
        };
        let mass = positive("BMassDen", adj_ms)?;
        let flap = positive("FlpStff", adj_fl)?;
        let edge = positive("EdgStff", adj_ed)?;
        for name in ["PrecrvRef", "PreswpRef", "FlpcgOf", "FlpEAOf", "EdgEAOf", "Alpha"] {
            if let Some((x, tok)) = val(name) {
                let why = match name {
                    "PrecrvRef" | "PreswpRef" => "prebend and sweep are not modelled (the blade is straight)",
                    "Alpha" => "bend–twist coupling is not modelled",
                    _ => "flapwise cg and elastic-axis offsets are not modelled (only the chordwise cg offset is)",
                };
                not_modelled(&b, options, &mut warnings, &mut refused, name, x, tok, why);
            }
        }
        axial |= val("EAStff").is_some_and(|(x, _)| x != 0.0);
        let twist = val("StrcTwst").expect("checked").0 + pitch;
        // ElastoDyn has no torsion: pyBmodes' convention (GJ = 100·max EI,
        // rotary inertias 1e-6·(4 m)²·m) unless the old columns give them.
        let gj = val("GJStff").map(|(x, _)| x).filter(|&x| x > 0.0).unwrap_or(100.0 * flap.max(edge));
        let floor = 1.6e-5 * mass;
        let i_flap = val("FlpIner").map(|(x, _)| x).filter(|&x| x > 0.0).unwrap_or(floor);
        let i_edge = val("EdgIner").map(|(x, _)| x).filter(|&x| x > 0.0).unwrap_or(floor).max(i_flap);
        stations.push(Station {
            x: if k == n - 1 { length } else { frac * length },
            props: SectionProps {
                mass,
                flap_stiffness: flap,
                lag_stiffness: edge,
                torsion_stiffness: gj,
                chordwise_inertia: i_edge,
                flapwise_inertia: i_flap,
                structural_twist: twist.to_radians(),
                inertial_twist: twist.to_radians(),
                cg_offset: val("EdgcgOf").map_or(0.0, |(x, _)| x),
                ..SectionProps::default()
            },
        });
    }
    if col("GJStff").is_none() {
        notes.push(
            "ElastoDyn blades have no torsion: GJ = 100·max(FlpStff, EdgStff) and rotary inertias 1.6e-5·m, as pyBmodes builds them, so torsion modes are placeholders"
                .into(),
        );
    }
    if axial {
        notes.push(AXIAL_NOTE.into());
    }
    let blade = Blade {
        length,
        rotor_speed_rpm: rpm,
        hub_radius: hub_rad,
        sections: Sections::Tabulated(stations),
        coordinates: Coordinates::uniform(DEFAULT_COORDINATES),
        tip_mass: TipMass { mass: tip, ..TipMass::default() },
        precone,
    };
    if let Some(m) = blade_file::precone_with_offset(&blade) {
        return Err(lines.error(BladeErrorKind::NotModelled, "PreCone(1)", Some(&pc), m));
    }
    refusals(refused)?;
    Ok(BladeInput {
        blade,
        format: BladeFormat::ElastoDyn,
        warnings,
        notes,
        root_conditions: Some("# ElastoDyn blades are cantilevered at the root\nat x = 0:\n  v' = 0; w' = 0; phi = 0\n".into()),
        sources: vec![path.to_path_buf(), bpath],
    })
}

/// Shortest text that reads back as exactly `x`.
fn num(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains('e') || s.contains('.') {
        s
    } else {
        format!("{s}.0")
    }
}

/// The blade as a commented auxblade TOML file (what `auxblade convert`
/// writes); `source` names where it came from. Reading it back gives the
/// same [`Blade`] (tested).
pub fn to_toml(blade: &Blade, source: &str) -> String {
    use std::fmt::Write;
    let mut o = String::new();
    let _ = writeln!(o, "# auxblade blade file (SI units), converted from {source}");
    let _ = writeln!(o, "# Format: docs/blade.md. x is measured from the blade root; hub_radius is its radius from the shaft.");
    let _ = writeln!(o, "length = {}                # L (m)", num(blade.length));
    let _ = writeln!(o, "rotor_speed_rpm = {}", num(blade.rotor_speed_rpm));
    let _ = writeln!(o, "hub_radius = {}            # e (m)", num(blade.hub_radius));
    if blade.precone != 0.0 {
        let _ = writeln!(o, "precone_deg = {}       # the blade axis leans out of the rotor plane", num(blade.precone.to_degrees()));
    }
    let c = &blade.coordinates;
    let _ = writeln!(o, "\n[coordinates]   # per series; `--coordinates auto` grows them until the modes meet a tolerance");
    let _ = writeln!(o, "lag = {}\nflap = {}\ntorsion = {}\nroot_translation = {}", c.lag, c.flap, c.torsion, c.root_translation);
    let t = &blade.tip_mass;
    if t.mass != 0.0 || !t.is_point() {
        let _ = writeln!(o, "\n[tip_mass]   # the tip body at x = L (docs/blade.md, \"Point masses in rotation\")");
        for (k, v, what) in [
            ("mass", t.mass, "kg"),
            ("cm_offset", t.cm_offset, "m, its centre of mass ahead of the elastic axis along v (chordwise)"),
            ("cm_flap_offset", t.cm_flap_offset, "m, along w (flapwise)"),
            ("cm_axial", t.cm_axial, "m, beyond the tip along the blade axis"),
            ("pitch_inertia", t.pitch_inertia, "kg m^2 about x through its centre of mass"),
            ("flap_inertia", t.flap_inertia, "kg m^2 about v (turns with the flap slope)"),
            ("lag_inertia", t.lag_inertia, "kg m^2 about w (turns with the lag slope)"),
        ] {
            if v != 0.0 || k == "mass" {
                let _ = writeln!(o, "{k} = {}   # {what}", num(v));
            }
        }
    }
    let write_props = |o: &mut String, p: &SectionProps| {
        let _ = writeln!(o, "flap_stiffness = {}      # EI flap (N m^2)", num(p.flap_stiffness));
        let _ = writeln!(o, "lag_stiffness = {}       # EI lead-lag (N m^2)", num(p.lag_stiffness));
        let _ = writeln!(o, "torsion_stiffness = {}   # GJ (N m^2)", num(p.torsion_stiffness));
        let _ = writeln!(o, "mass = {}                # kg/m", num(p.mass));
        let _ = writeln!(o, "chordwise_inertia = {}   # MI_yy about the elastic axis (kg m)", num(p.chordwise_inertia));
        let _ = writeln!(o, "flapwise_inertia = {}    # MI_zz about the elastic axis (kg m)", num(p.flapwise_inertia));
        for (k, v, unit) in [
            ("structural_twist_deg", p.structural_twist.to_degrees(), "deg"),
            ("inertial_twist_deg", p.inertial_twist.to_degrees(), "deg"),
            ("cg_offset", p.cg_offset, "m"),
            ("tension_centre_offset", p.tension_centre_offset, "m, e_t"),
            ("shear_centre_offset", p.shear_centre_offset, "m, e_s (the coupling takes e_t − e_s)"),
        ] {
            if v != 0.0 {
                let _ = writeln!(o, "{k} = {}   # {unit}", num(v));
            }
        }
    };
    match &blade.sections {
        Sections::Uniform(p) => {
            let _ = writeln!(o, "\n[section]");
            write_props(&mut o, p);
        }
        Sections::Tabulated(st) => {
            for s in st {
                let _ = writeln!(o, "\n[[station]]\nx = {}   # m", num(s.x));
                write_props(&mut o, &s.props);
            }
        }
    }
    o
}
