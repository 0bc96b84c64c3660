//! BModes input, blades (`beam_type = 1`) and towers (`beam_type = 2`):
//! the positional `.bmi` main file and the section-property file it names
//! (`sec_props_file`).
//!
//! The facts of the format encoded here: values are read by position, each
//! on its own line with its label after it (a missing or extra line shifts
//! every later value, so a known label in the wrong place is an error);
//! the blade length is `radius − hub_rad`, the rotor speed
//! `rot_rpm · rpm_mult`; the tip-mass block gives `cm_loc` (chordwise,
//! along v) and `cm_axial` offsets and `ixx`, `iyy`, `izz` the lag, flap and
//! torsion inertias (products refused when nonzero); only isotropic
//! sections (`id_mat = 1`); every section column has a multiplier; the
//! section table is `sec_loc` (0…1 of the length) and 12 property columns;
//! `bl_thp`, the pitch setting, turns the whole section. The element
//! layout (`nselt`, `el_loc`) is BModes' mesh and has no physics here,
//! except where a tower's wires attach (`node_attach` numbers its nodes).
//!
//! A tower ([`crate::model::ComponentKind::Tower`]) reads by its labels:
//! v is fore-aft (BModes' tower element prints its lag column as f-a), w
//! side-side; `flp_stff`, `flp_iner` are fore-aft, `edge_stff`,
//! `edge_iner` side-side; the tower-top body's `cm_loc` is along the
//! fore-aft x axis, `ixx_tip` its side-side and `iyy_tip` its fore-aft
//! inertia, its products of inertia are modelled. `rot_rpm`, `precone` and
//! `bl_thp` are set to 0, as BModes sets them. `tow_support = 1`, tension
//! wires, becomes grounded springs `n_wires·wire_stfness·cos² th_wire` on v
//! and w at the attachment nodes (BModes' definition; the wires' tension
//! is not modelled, nor by BModes); BModes 3's platform block before the
//! wires (`draft` … `n_secs_k_distr`) is read and refused where it holds
//! anything, so an empty one is a plain tower; `tow_support = 2` is
//! refused. Two rows at one `sec_loc` are a step in the properties.
//!
//! [`super::ReadOptions::bmodes_compat`] reads the tip-mass offsets as
//! BModes does (`cm_axial` into `cm_loc`); the default reads them as
//! labelled.
//! Precone is modelled (docs/blade.md, "Precone"); pyBmodes ignores it.
//!
//! `hub_conn` becomes root conditions ([`BladeInput::root_conditions`],
//! the text of an `.aux` file): 1 cantilever (`v' = w' = phi = 0`), 2
//! free-free (root translation on, no condition), 3 axial and torsion only
//! (root translation on, `phi = 0`), 4 pinned-free (`phi = 0`; `v(0) = w(0) = 0`
//! by the basis), as pyBmodes' `_HUB_CONN_ROOT_LOCAL` locks them.

use super::geometry::{self, Fault, InertiaNames, Positions, Value};
use super::platform::Platform;
use super::tokens::{Lines, Token};
use super::{not_modelled, read_text, refusals, BladeFormat, BladeInput, ReadNote, ReadOptions, DEFAULT_COORDINATES};
use crate::model::blade::*;
use std::path::Path;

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

    /// The tokens of the next non-blank line, where `key` is expected.
    fn next_line(&mut self, key: &str) -> Result<Vec<Token<'a>>, BladeError> {
        while self.pos < self.lines.len() && self.lines.is_blank(self.pos) {
            self.pos += 1;
        }
        if self.pos >= self.lines.len() {
            return Err(self.lines.error(BladeErrorKind::MissingKey, key, None, format!("the file ends where `{key}` was expected")));
        }
        self.pos += 1;
        Ok(self.lines.tokens(self.pos - 1))
    }

    fn var(&mut self, key: &str) -> Result<Token<'a>, BladeError> {
        let t = self.next_line(key)?;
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

    /// The label of the next non-blank line, without moving.
    fn peek_label(&self) -> Option<&'a str> {
        (self.pos..self.lines.len())
            .find(|&i| !self.lines.is_blank(i))
            .and_then(|i| self.lines.tokens(i).get(1).map(|t| t.text.trim_end_matches(':')))
    }

    /// Moves to the next line whose text holds `word` (a header line of a
    /// matrix or block, which BModes skips by position), past it.
    fn past(&mut self, word: &str) -> Result<(), BladeError> {
        let i = (self.pos..self.lines.len())
            .find(|&i| self.lines.tokens(i).iter().any(|t| t.text.trim_matches(['(', ')', ':', ',']).eq_ignore_ascii_case(word)))
            .ok_or_else(|| self.lines.error(BladeErrorKind::MissingKey, word, None, format!("missing the `{word}` block")))?;
        self.pos = i + 1;
        Ok(())
    }

    /// Moves to the next line labelled `key`, to read it.
    fn seek(&mut self, key: &str) -> Result<(), BladeError> {
        let i = (self.pos..self.lines.len())
            .find(|&i| self.lines.tokens(i).get(1).is_some_and(|t| t.text.trim_end_matches(':') == key))
            .ok_or_else(|| self.lines.error(BladeErrorKind::MissingKey, key, None, format!("missing `{key}`")))?;
        self.pos = i;
        Ok(())
    }

    /// BModes' `ReadAry`: the first `n` numbers of the next non-blank
    /// line.
    fn array(&mut self, key: &str, n: usize) -> Result<Vec<(f64, Token<'a>)>, BladeError> {
        let t = self.next_line(key)?;
        if t.len() < n {
            return Err(self.lines.error(
                BladeErrorKind::Syntax,
                key,
                t.last(),
                format!("`{key}` needs {n} values on its line, found {}", t.len()),
            ));
        }
        t[..n].iter().map(|t| Ok((self.lines.number(key, t)?, t.clone()))).collect()
    }
}

/// A step's second row lies this fraction of the length above its first.
const STEP: f64 = 1e-9;

/// The columns of the section-property table, in order.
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

/// The inertias by their columns.
const INERTIA_NAMES: InertiaNames = InertiaNames {
    chordwise: "edge_iner",
    flapwise: "flp_iner",
    symbols: false,
    hint: "a real section has edge_iner (about the axis normal to the chord) >= flp_iner; check whether the columns are swapped",
};

/// The first axial natural frequency (Hz) of the fixed–free blade, a
/// Rayleigh quotient with sin(πx/2L) on the rows' EA and m, linear between
/// rows: ω² = ∫ EA φ′² / ∫ m φ² (upper bound, within a few per cent on a
/// tapered blade). The static axial condensation that refers the edgewise
/// stiffness to the tension centre neglects the axial inertia, which
/// matters as the modes approach this frequency.
fn first_axial_hz(rows: &[(f64, f64, f64)]) -> f64 {
    let (Some(first), Some(last)) = (rows.first(), rows.last()) else { return f64::NAN };
    let l = last.0 - first.0;
    let at = |x: f64| -> (f64, f64) {
        let i = rows.partition_point(|r| r.0 <= x).clamp(1, rows.len() - 1);
        let (a, b) = (rows[i - 1], rows[i]);
        let t = if b.0 > a.0 { (x - a.0) / (b.0 - a.0) } else { 0.0 };
        (a.1 + t * (b.1 - a.1), a.2 + t * (b.2 - a.2))
    };
    let n = 400;
    let k = std::f64::consts::FRAC_PI_2 / l;
    let (mut num, mut den) = (0.0, 0.0);
    for j in 0..n {
        let x = first.0 + (j as f64 + 0.5) * l / n as f64;
        let (ea, m) = at(x);
        let s = x - first.0;
        num += ea * (k * (k * s).cos()).powi(2);
        den += m * (k * s).sin().powi(2);
    }
    (num / den).sqrt() / (2.0 * std::f64::consts::PI)
}

/// A grounded lateral spring of a tower's wires: its height x (as a
/// fraction of the tower length) and stiffness (N/m).
type Wire = (f64, f64);

/// What holds a tower up besides its base condition.
#[derive(Default)]
struct Supports<'a> {
    wires: Vec<Wire>,
    /// BModes 3's platform block.
    platform: Option<PlatformBlock<'a>>,
}

/// The tower-support block after the element layout: `tow_support` 0
/// (none) or 1 (BModes 3's platform block, if the file has one, and
/// tension wires at element nodes of `el_loc`); 2 is refused as not
/// modelled.
fn tower_supports<'a>(c: &mut Cursor<'_, 'a>, lines: &Lines<'a>) -> Result<Supports<'a>, BladeError> {
    c.com();
    c.com();
    let (nselt, nt) = c.num("nselt")?;
    if !(nselt >= 1.0 && nselt.fract() == 0.0 && nselt <= 10_000.0) {
        return Err(lines.error(
            BladeErrorKind::OutOfRange,
            "nselt",
            Some(&nt),
            format!("nselt {nselt}: expected a whole number of elements, 1 to 10000"),
        ));
    }
    let nselt = nselt as usize;
    c.com();
    let el_loc = c.array("el_loc", nselt + 1)?;
    let mut prev = f64::NEG_INFINITY;
    for (x, t) in &el_loc {
        if !(0.0..=1.0).contains(x) || *x <= prev {
            return Err(lines.error(
                BladeErrorKind::Stations,
                "el_loc",
                Some(t),
                format!("el_loc {x}: the nodes must increase within 0…1 (fractions of the tower length)"),
            ));
        }
        prev = *x;
    }
    c.com();
    c.com();
    let (support, st) = c.num("tow_support")?;
    let mut out = Supports::default();
    match support {
        0.0 => Ok(out),
        1.0 => {
            if c.peek_label() == Some("draft") {
                out.platform = Some(platform(c)?);
            }
            c.seek("n_attachments")?;
            let (n, ntok) = c.num("n_attachments")?;
            if !(0.0..=2.0).contains(&n) || n.fract() != 0.0 {
                return Err(lines.error(BladeErrorKind::OutOfRange, "n_attachments", Some(&ntok), format!("n_attachments {n}: BModes takes 0, 1 or 2 wire-attachment locations")));
            }
            let n = n as usize;
            if n == 0 {
                return Ok(out);
            }
            let wires = c.array("n_wires", n)?;
            let nodes = c.array("node_attach", n)?;
            let stiff = c.array("wire_stfness", n)?;
            let angle = c.array("th_wire", n)?;
            for i in 0..n {
                let (w, wt) = &wires[i];
                if !(*w >= 3.0 && w.fract() == 0.0) {
                    return Err(lines.error(BladeErrorKind::OutOfRange, "n_wires", Some(wt), format!("n_wires {w}: each attachment needs 3 or more wires (BModes' rule)")));
                }
                let (node, nt) = &nodes[i];
                if !(node.fract() == 0.0 && *node > 1.0 && *node < nselt as f64 + 2.0) {
                    return Err(lines.error(BladeErrorKind::OutOfRange, "node_attach", Some(nt), format!("node_attach {node}: a node number above 1 and at most nselt + 1 = {}", nselt + 1)));
                }
                let (k, kt) = &stiff[i];
                let k = geometry::positive(Value::key(*k)).map_err(|f| lines.fault("wire_stfness", Some(kt), f))?;
                let (th, tt) = &angle[i];
                if !(0.0..=90.0).contains(th) {
                    return Err(lines.error(BladeErrorKind::OutOfRange, "th_wire", Some(tt), format!("th_wire {th} deg: the wire's angle from the tower axis is 0 to 90 deg")));
                }
                out.wires.push((el_loc[*node as usize - 1].0, w * k * th.to_radians().cos().powi(2)));
            }
            Ok(out)
        }
        2.0 => Err(lines.error(
            BladeErrorKind::NotModelled,
            "tow_support",
            Some(&st),
            "tow_support 2: an offshore platform or monopile support is not modelled yet (a cantilevered tower, 0, and tension wires, 1, are)",
        )),
        _ => Err(lines.error(BladeErrorKind::OutOfRange, "tow_support", Some(&st), format!("tow_support {support}: expected 0 (none), 1 (tension wires) or 2 (platform or monopile)"))),
    }
}

/// A table along the tower: (x from the flexible base in m, value).
type Along = Vec<(f64, f64)>;

/// What BModes 3's platform block holds.
struct PlatformBlock<'a> {
    /// The rigid platform, its depths still below still water; `None` when
    /// its entries are all zero.
    platform: Option<Platform>,
    draft: f64,
    draft_token: Token<'a>,
    /// Distributed added mass (kg/m) and foundation stiffness (N/m²) along
    /// the tower, each empty when its count is 0, with the token of its
    /// last station.
    added_mass: Along,
    foundation: Along,
    tops: [Option<Token<'a>>; 2],
}

/// BModes 3's platform block of `tow_support = 1` (its `draft`,
/// `cm_pform`, `mass_pform`, `i_matrix_pform`, `ref_msl`, `hydro_M`,
/// `hydro_K`, `mooring_K`, and the distributed added mass and stiffness
/// along the tower): the platform ([`super::platform`]) and the two
/// tables.
fn platform<'a>(c: &mut Cursor<'_, 'a>) -> Result<PlatformBlock<'a>, BladeError> {
    let mut any = false;
    let (draft, dt) = c.num("draft")?;
    let (cm, _) = c.num("cm_pform")?;
    // pyBmodes' extension of the cm_pform line: `cm_pform x y`, the centre
    // of mass's horizontal offset from the tower axis (fore-aft, side-side).
    let line = c.lines.tokens(c.pos - 1);
    let mut cm_offset = [0.0; 2];
    if line.len() >= 3 && line[1].text.parse::<f64>().is_ok() && line[2].text.parse::<f64>().is_ok() {
        cm_offset = [c.lines.number("cm_pform", &line[1])?, c.lines.number("cm_pform", &line[2])?];
    }
    let (mass, _) = c.num("mass_pform")?;
    any |= mass != 0.0 || cm != 0.0 || cm_offset != [0.0; 2];
    let mut inertia = [[0.0; 6]; 6];
    for (i, row) in inertia.iter_mut().enumerate().take(3) {
        row[i] = mass;
    }
    let mut ref_msl = 0.0;
    let mut added_mass = [[0.0; 6]; 6];
    let mut stiffness = [[0.0; 6]; 6];
    for (block, n) in [("i_matrix_pform", 3), ("hydro_M", 6), ("hydro_K", 6), ("mooring_K", 6)] {
        c.past(block)?;
        for i in 0..n {
            for (j, (x, _)) in c.array(block, n)?.into_iter().enumerate() {
                any |= x != 0.0;
                match block {
                    "i_matrix_pform" => inertia[3 + i][3 + j] = x,
                    "hydro_M" => added_mass[i][j] = x,
                    _ => stiffness[i][j] += x,
                }
            }
        }
        if block == "i_matrix_pform" {
            ref_msl = c.num("ref_msl")?.0;
        }
    }
    let mut tables: [Along; 2] = [Vec::new(), Vec::new()];
    let mut tops = [None, None];
    for ((slot, top), (count, z, value)) in
        tables.iter_mut().zip(&mut tops).zip([("n_secs_m_distr", "z_distr_m", "distr_m"), ("n_secs_k_distr", "z_distr_k", "distr_k")])
    {
        c.seek(count)?;
        let (n, nt) = c.num(count)?;
        if n == 0.0 {
            continue;
        }
        if !(n >= 2.0 && n.fract() == 0.0 && n <= 10_000.0) {
            return Err(c.lines.error(
                BladeErrorKind::OutOfRange,
                count,
                Some(&nt),
                format!("{count} {n}: 0 (none), or 2 or more stations (a table linear between them)"),
            ));
        }
        let n = n as usize;
        let zs = c.array(z, n)?;
        let vs = c.array(value, n)?;
        for (k, ((x, xt), (v, vt))) in zs.into_iter().zip(vs).enumerate() {
            if slot.last().is_some_and(|&(p, _)| x <= p) || x < 0.0 {
                return Err(c.lines.error(
                    BladeErrorKind::Stations,
                    z,
                    Some(&xt),
                    format!("{z} {x} m (station {}): the stations increase from 0 (m above the tower's flexible base)", k + 1),
                ));
            }
            let v = geometry::not_negative(Value::key(v)).map_err(|f| c.lines.fault(value, Some(&vt), f))?;
            slot.push((x, v));
            *top = Some(xt);
        }
    }
    let [distributed_mass, foundation] = tables;
    Ok(PlatformBlock {
        platform: any.then_some(Platform { cm_depth: cm, cm_offset, inertia, ref_depth: ref_msl, added_mass, stiffness }),
        draft,
        draft_token: dt,
        added_mass: distributed_mass,
        foundation,
        tops,
    })
}

/// The distributed added mass and foundation stiffness as `.aux` loads
/// along the span, on v and on w (the lateral motions; BModes' soil and
/// hydrodynamic mass act sideways): `load on v = -table(x, …)*v` and
/// `-table(x, …)*ddot(v)`.
fn distributed_supports(b: &PlatformBlock, length: f64, lines: &Lines) -> Result<String, BladeError> {
    use std::fmt::Write;
    let mut o = String::new();
    let tables = [
        (&b.foundation, &b.tops[1], "z_distr_k", "", "foundation stiffness (N/m²)"),
        (&b.added_mass, &b.tops[0], "z_distr_m", "ddot", "added mass (kg/m)"),
    ];
    for (table, top, key, rate, what) in tables {
        let Some(&(x, _)) = table.last() else { continue };
        if x > length * (1.0 + 1e-12) {
            return Err(lines.error(
                BladeErrorKind::Stations,
                key,
                top.as_ref(),
                format!("{key} {x} m is above the tower top ({length} m from its flexible base)"),
            ));
        }
        let pts: Vec<String> = table.iter().map(|(x, v)| format!("{x:?}, {v:?}")).collect();
        let coef = format!("table(x, {})", pts.join(", "));
        let _ = write!(
            o,
            "# BModes distributed {what} along the tower, linear between its stations and 0 outside them
along span:
"
        );
        for f in ["v", "w"] {
            let q = if rate.is_empty() { f.to_string() } else { format!("{rate}({f})") };
            let _ = writeln!(o, "  load on {f} = -{coef}*{q}");
        }
    }
    Ok(o)
}

/// The wires as `.aux` text: a grounded spring on v and on w at each
/// attachment (a note says so).
fn wire_conditions(wires: &[Wire], notes: &mut Vec<ReadNote>) -> String {
    use std::fmt::Write;
    let mut o = String::new();
    for (x, k) in wires {
        let _ = write!(
            o,
            "# BModes tension wires: n_wires·wire_stfness·cos²(th_wire)\nat x = {x:?}:\n  spring {k:?} on v\n  spring {k:?} on w\n"
        );
    }
    if !wires.is_empty() {
        notes.push(ReadNote::TowerWires { at: wires.to_vec() });
    }
    o
}

/// BModes `.bmi` (blade, `beam_type = 1`) and its section-property file.
pub(super) fn read(path: &Path, src: &str, options: &ReadOptions) -> Result<BladeInput, BladeError> {
    let lines = Lines::new(src, None);
    let mut c = Cursor { lines: &lines, pos: 0 };
    let mut refused = Vec::new();
    let mut notes = Vec::new();
    c.com();
    c.com(); // title
    c.com();
    c.com();
    let _echo = c.var("Echo")?;
    let (beam_type, bt) = c.num("beam_type")?;
    let tower = match beam_type {
        1.0 => false,
        2.0 => true,
        _ => {
            return Err(lines.error(
                BladeErrorKind::OutOfRange,
                "beam_type",
                Some(&bt),
                format!("beam_type {beam_type}: expected 1 (blade) or 2 (tower)"),
            ))
        }
    };
    let (mut rpm, rpm_t) = c.num("rot_rpm")?;
    let (mult, _) = c.num("rpm_mult")?;
    let (radius, radius_t) = c.num("radius")?;
    let (hub_rad, hub_t) = c.num("hub_rad")?;
    let (mut precone, pc) = c.num("precone")?;
    let (mut pitch, _) = c.num("bl_thp")?;
    // A tower does not rotate, lean or pitch: BModes sets these to 0.
    let mut zeroed = Vec::new();
    if tower {
        for (k, v) in [("rot_rpm", &mut rpm), ("precone", &mut precone), ("bl_thp", &mut pitch)] {
            if *v != 0.0 {
                zeroed.push((k, *v));
                *v = 0.0;
            }
        }
        notes.push(ReadNote::Tower { zeroed });
    }
    let (hub_conn, hc) = c.num("hub_conn")?;
    let _ = (c.var("modepr")?, c.var("TabDelim")?, c.var("mid_node_tw")?);
    let rpm = geometry::not_negative(Value::derived("rotor speed rot_rpm·rpm_mult", rpm * mult))
        .map_err(|f| lines.fault("rot_rpm", Some(&rpm_t), f))?;
    let hub_rad = geometry::magnitude(Value::key(hub_rad)).map_err(|f| lines.fault("hub_rad", Some(&hub_t), f))?;
    let length = geometry::positive(Value::derived("the blade length radius − hub_rad", radius - hub_rad))
        .map_err(|f| lines.fault("radius", Some(&radius_t), f))?;
    let precone = geometry::precone(precone).map_err(|f| lines.fault("precone", Some(&pc), f))?;
    if pitch != 0.0 {
        notes.push(ReadNote::PitchInTwist { key: "bl_thp", degrees: pitch, inertial: true });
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
    //
    // A tower's top body (the file's labels, and BModes' tower element):
    // x is fore-aft (our v), y side-side (our w), z the tower axis; cm_loc
    // is along x, ixx the side-side inertia (about x, turning with w′),
    // iyy the fore-aft one (about y, turning with v′), izz yaw; its
    // products enter as the cross terms of BModes' tower element
    // (v′w′: −ixy, v′φ: +iyz, w′φ: −izx).
    let mut tip = TipMass::default();
    for key in ["tip_mass", "cm_loc", "cm_axial", "ixx_tip", "iyy_tip", "izz_tip", "ixy_tip", "izx_tip", "iyz_tip"] {
        let (x, t) = c.num(key)?;
        let slot = match (key, tower) {
            ("tip_mass", _) => &mut tip.mass,
            ("cm_loc", _) => &mut tip.cm_offset,
            ("cm_axial", _) => &mut tip.cm_axial,
            ("ixx_tip", false) | ("iyy_tip", true) => &mut tip.lag_inertia,
            ("iyy_tip", false) | ("ixx_tip", true) => &mut tip.flap_inertia,
            ("izz_tip", _) => &mut tip.pitch_inertia,
            ("ixy_tip", true) => {
                tip.products[0] = -x;
                continue;
            }
            ("iyz_tip", true) => {
                tip.products[1] = x;
                continue;
            }
            ("izx_tip", true) => {
                tip.products[2] = -x;
                continue;
            }
            _ => {
                not_modelled(&lines, options, &mut notes, &mut refused, key, x, &t, "products of a blade's tip inertia are not modelled");
                continue;
            }
        };
        *slot = if key == "cm_loc" || key == "cm_axial" {
            x
        } else {
            geometry::magnitude(Value::key(x)).map_err(|f| lines.fault(key, Some(&t), f))?
        };
    }
    if options.bmodes_compat && tip.mass != 0.0 {
        // BModes' element: the tip mass in the mass matrix only.
        tip.inertia_only = true;
        notes.push(ReadNote::TipInertiaOnly { tower });
    }
    if tip.cm_offset != 0.0 || tip.cm_axial != 0.0 {
        if options.bmodes_compat {
            (tip.cm_offset, tip.cm_axial) = (tip.cm_axial, 0.0);
        }
        notes.push(ReadNote::TipOffsets { transverse: tip.cm_offset, axial: tip.cm_axial, bmodes: options.bmodes_compat });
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
    // is global, so it has no physics here, except that a tower's wires
    // attach at its nodes.
    let supports = if tower { tower_supports(&mut c, &lines)? } else { Supports::default() };
    // A platform block puts the tower base `draft` below still water, and
    // `radius` is the height above it: the tower is radius + draft − hub_rad
    // long (pyBmodes' reading, `fem/nondim.py`).
    let mut length = length;
    let mut platform = None;
    if let Some(PlatformBlock { platform: p, draft, draft_token: dt, .. }) = &supports.platform {
        if *draft != 0.0 {
            length = geometry::positive(Value::derived("the tower length radius + draft − hub_rad", radius + draft - hub_rad))
                .map_err(|f| lines.fault("draft", Some(dt), f))?;
        }
        if let Some(p) = p {
            if hub_conn != 2.0 && hub_conn != 3.0 {
                return Err(lines.error(
                    BladeErrorKind::OutOfRange,
                    "hub_conn",
                    Some(&hc),
                    format!("hub_conn {hub_conn} with a platform (mass_pform, hydro_M, hydro_K or mooring_K nonzero): the platform moves the tower base, so the base must be free, hub_conn 2 (or 3, axial and torsion locked)"),
                ));
            }
            platform = Some(Platform { cm_depth: p.cm_depth - draft + hub_rad, ref_depth: p.ref_depth - draft + hub_rad, ..p.clone() });
        }
    }

    let sp_path = path.parent().unwrap_or(Path::new(".")).join(&sp_name);
    let sp_src = read_text(&sp_path).map_err(|mut e| {
        let t = &sp_tok;
        e.message = format!("sec_props_file `{sp_name}`: {}", e.message).into();
        (e.line, e.col, e.span, e.key, e.file) = (t.line as u32, t.col as u32, Some(t.span.clone()), "sec_props_file".into(), None);
        e
    })?;
    let sp = Lines::new(&sp_src, Some(sp_path.clone()));
    let rows: Vec<usize> = (0..sp.len()).filter(|&i| !sp.is_blank(i)).collect();
    if rows.len() < 4 {
        return Err(sp.error(
            BladeErrorKind::Syntax,
            "n_secs",
            None,
            "the section-property file needs a title, n_secs, a header, a units line and the rows",
        ));
    }
    let positions = Positions::Fraction { length, column: "sec_loc", row: "section", root: " (the blade root)", tip: " (the tip)" };
    let n_tok = sp.tokens(rows[1])[0].clone();
    let n_secs = sp.number("n_secs", &n_tok)?;
    let n_secs = positions.count(n_secs).map_err(|f| sp.fault("n_secs", Some(&n_tok), f))?;
    // No more rows than lines, whatever n_secs says.
    let mut table: Vec<([f64; 13], Vec<Token>)> = Vec::with_capacity(n_secs.min(rows.len()));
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
        if sp.is_number_row(i, 13) {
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
    // Rows whose tension centre is off the shear centre: their edgewise
    // stiffness is referred to the tension centre (docs/blade.md,
    // "Offsets as BModes defines them").
    let mut referred = 0usize;
    // (x, EA, m) of every row, for the first axial frequency.
    let mut axial_rows: Vec<(f64, f64, f64)> = Vec::with_capacity(n_secs);
    let mut steps = 0usize;
    for (k, (v, t)) in table.iter().enumerate() {
        let prev = k.checked_sub(1).map(|p| table[p].0[0]);
        // Two rows at one sec_loc are a step in the properties, as BModes
        // interpolates them: the second row is put a hair (1e-9 of the
        // length) above the first. (Not at the tip, which is one row.)
        let step = prev.is_some_and(|p| v[0] == p && k + 1 < n_secs);
        let x = if step {
            steps += 1;
            positions.station(k, n_secs, v[0] + STEP, prev).map_err(|f| sp.fault("sec_loc", Some(&t[0]), f))?
        } else {
            positions.station(k, n_secs, v[0], prev).map_err(|f| sp.fault("sec_loc", Some(&t[0]), f))?
        };
        // Column j times its multiplier, checked by `rule` at its token.
        let scaled = |j: usize, mult: f64, rule: fn(Value) -> Result<f64, Fault>| {
            rule(Value::field(COLS[j], v[j]).times_multiplier(mult)).map_err(|f| sp.fault(COLS[j], Some(&t[j]), f))
        };
        let mass = scaled(3, m[0], geometry::positive)?;
        let mut flapwise_inertia = scaled(4, m[1], geometry::positive)?;
        let mut chordwise_inertia = scaled(5, m[2], geometry::positive)?;
        let mut flap_stiffness = scaled(6, m[3], geometry::positive)?;
        let mut edge_stiffness = scaled(7, m[4], geometry::positive)?;
        if tower {
            // A tower's flp_ columns are fore-aft (our v, the lag slot) and
            // its edge_ columns side-side (our w, the flap slot); its twists
            // and offsets BModes sets to 0.
            std::mem::swap(&mut flapwise_inertia, &mut chordwise_inertia);
            std::mem::swap(&mut flap_stiffness, &mut edge_stiffness);
            for j in [1, 2, 10, 11, 12] {
                if v[j] != 0.0 {
                    return Err(sp.error(
                        BladeErrorKind::NotModelled,
                        COLS[j],
                        Some(&t[j]),
                        format!("{} = {} on a tower: BModes sets a tower's twists and offsets to 0; give 0", COLS[j], v[j]),
                    ));
                }
            }
        }
        let torsion_stiffness = scaled(8, m[5], geometry::positive)?;
        axial |= v[9] != 0.0;
        let shear_centre_offset = scaled(11, m[8], geometry::finite)?;
        let tension_centre_offset = scaled(12, m[9], geometry::finite)?;
        // BModes' edge_stff is about its beam line, the shear centre; its
        // axial stiffness acts at the tension centre, d = tc − sc along the
        // chord, and the free axial motion leaves the section bending about
        // the tension centre: EI_edge − EA d² (parallel axes).
        let d = tension_centre_offset - shear_centre_offset;
        let axial_stiffness = scaled(9, m[6], geometry::finite)?;
        let lag_stiffness = if d == 0.0 {
            edge_stiffness
        } else {
            referred += 1;
            let about = edge_stiffness - axial_stiffness * d * d;
            if !(axial_stiffness > 0.0 && about > 0.0) {
                let why = if axial_stiffness > 0.0 {
                    format!("edge_stff − axial_stff·(tc_offst − sc_offst)² = {about:e} N m² is not positive: the edgewise stiffness about the tension centre must be")
                } else {
                    "tc_offst differs from sc_offst, so the edgewise stiffness about the tension centre, edge_stff − axial_stff·(tc_offst − sc_offst)², needs a positive axial_stff".to_string()
                };
                return Err(sp.error(BladeErrorKind::OutOfRange, "axial_stff", Some(&t[9]), why));
            }
            about
        };
        axial_rows.push((x, v[9] * m[6], mass));
        let props = SectionProps {
            mass,
            flapwise_inertia,
            chordwise_inertia,
            flap_stiffness,
            lag_stiffness,
            torsion_stiffness,
            structural_twist: geometry::twist(v[1], pitch),
            inertial_twist: geometry::twist(v[2], pitch),
            cg_offset: scaled(10, m[7], geometry::finite)?,
            shear_centre_offset,
            tension_centre_offset,
            axial_stiffness,
        };
        if !tower {
            geometry::inertia_order(props.chordwise_inertia, props.flapwise_inertia, &INERTIA_NAMES)
                .map_err(|f| sp.fault("edge_iner", Some(&t[5]), f))?;
        }
        stations.push(Station { x, props });
    }
    let keeps_axial = tower && stations.iter().all(|s| s.props.axial_stiffness > 0.0);
    if keeps_axial {
        // A tower keeps its EA: its axial motion has modes of its own and
        // couples with bending through the top body's offset.
    } else if referred > 0 {
        // The blade stretches: its axial field needs EA on the whole span.
        if let Some(k) = stations.iter().position(|s| s.props.axial_stiffness <= 0.0) {
            let why = "some row has tc_offst ≠ sc_offst, so the blade stretches (an axial field coupled through the offset) and needs a positive axial_stff on every row";
            return Err(sp.error(BladeErrorKind::OutOfRange, "axial_stff", Some(&table[k].1[9]), why.to_string()));
        }
        notes.push(ReadNote::EdgeAboutTensionCentre { rows: referred, axial_hz: first_axial_hz(&axial_rows) });
    } else {
        for s in &mut stations {
            s.props.axial_stiffness = 0.0;
        }
        if axial {
            notes.push(ReadNote::AxialUnused);
        }
    }
    if steps > 0 {
        notes.push(ReadNote::Assumed(format!(
            "{steps} pair(s) of rows at one sec_loc: a step in the properties there (the second row {STEP:e} of the length above the first)"
        )));
    }
    let blade = Blade {
        length,
        rotor_speed_rpm: rpm,
        hub_radius: hub_rad,
        sections: Sections::Tabulated(stations),
        coordinates: Coordinates { root_translation: matches!(hub_conn as i64, 2 | 3), ..Coordinates::uniform(DEFAULT_COORDINATES) },
        tip_mass: tip,
        precone,
        structural_damping: StructuralDamping::default(),
        kind: if tower { crate::model::ComponentKind::Tower } else { crate::model::ComponentKind::Blade },
        bmodes_linear: false,
        inertia_per_mass: false,
    };
    geometry::precone_with_offset(&blade).map_err(|f| lines.fault("precone", Some(&pc), f))?;
    let mut blade = blade;
    if options.bmodes_compat && !tower && blade.has_tension_centre_offset() {
        // BModes' linear beam: no T·e_A coupling (docs/blade.md).
        blade.bmodes_linear = true;
        notes.push(ReadNote::BModesLinear);
    }
    if options.bmodes_compat && inertia_per_mass_differs(&blade) {
        // BModes interpolates sq_km = I/m and m, each linearly (docs/blade.md).
        blade.inertia_per_mass = true;
        notes.push(ReadNote::InertiaPerMass);
    }
    refusals(refused)?;
    let wires: Vec<Wire> = supports.wires.iter().map(|&(x, k)| (x * length, k)).collect();
    let mut root_conditions = root_conditions.to_string() + &wire_conditions(&wires, &mut notes);
    // The tower's axial field, when it keeps one: hub_conn 3 locks its root
    // translation; a platform's heave moves it.
    if hub_conn == 3.0 && keeps_axial {
        root_conditions += "at x = 0:\n  u = 0\n";
    }
    if let Some(p) = &platform {
        let free = [keeps_axial && hub_conn == 2.0, true, true, true, true, hub_conn == 2.0];
        if !free[0] && !p.heave_decoupled() {
            return Err(lines.error(
                BladeErrorKind::NotModelled,
                "axial_stff",
                None,
                "the platform's heave couples with its other motions, and the tower has no axial field to carry it (it needs a positive axial_stff on every row)",
            ));
        }
        root_conditions += &p.aux(free);
        notes.push(ReadNote::Platform { cm_depth: p.cm_depth, ref_depth: p.ref_depth, heave: free[0] });
    }
    if let Some(b) = &supports.platform {
        root_conditions += &distributed_supports(b, length, &lines)?;
        if !b.added_mass.is_empty() || !b.foundation.is_empty() {
            let what = match (b.added_mass.is_empty(), b.foundation.is_empty()) {
                (false, false) => "added mass (distr_m) and foundation stiffness (distr_k) act",
                (false, true) => "added mass (distr_m) acts",
                _ => "foundation stiffness (distr_k) acts",
            };
            let pyb = if b.added_mass.is_empty() { "" } else { "; pyBmodes 1.19.1 reads distr_m and leaves it out" };
            notes.push(ReadNote::Assumed(format!(
                "the tower's distributed {what} on v and w (fore-aft and side-side), linear between its stations and 0 outside them{pyb}"
            )));
        }
    }
    Ok(BladeInput {
        blade,
        format: BladeFormat::BModes,
        notes,
        root_conditions: Some(root_conditions),
        sources: vec![path.to_path_buf(), sp_path],
    })
}

/// True when interpolating the rotary inertias per unit mass
/// ([`Blade::inertia_per_mass`]) gives another blade than interpolating them:
/// some station interval where I/m changes.
fn inertia_per_mass_differs(blade: &Blade) -> bool {
    let Sections::Tabulated(st) = &blade.sections else { return false };
    let changes = |a: f64, b: f64| (a - b).abs() > 1e-12 * a.abs().max(b.abs());
    st.windows(2).any(|w| {
        let (a, b) = (&w[0].props, &w[1].props);
        a.mass > 0.0
            && b.mass > 0.0
            && (changes(a.chordwise_inertia / a.mass, b.chordwise_inertia / b.mass)
                || changes(a.flapwise_inertia / a.mass, b.flapwise_inertia / b.mass))
    })
}
