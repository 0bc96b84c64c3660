//! Plots (plotters): mode shapes and moment distributions ([`shape_plot`]),
//! frequency sweeps and Campbell diagrams ([`sweep_plot`]), and plain
//! x–y line plots ([`line_plot`]).
//!
//! Every plot is an SVG, or a PNG when the file name ends in `.png`; files
//! are written atomically (a temporary file beside the target, then a
//! rename). Text uses an embedded font so PNGs render the same everywhere.

use crate::error::CliError;
use crate::output::{write_output, Inputs};
use auxblade::modal::shapes::Shape;
use auxblade::modal::Mode;
use auxblade::response::{self, Harmonic, Probe};
use auxblade::Study;
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::ops::Range;
use std::path::Path;

type DynErr = Box<dyn std::error::Error>;

/// Plots use an embedded font (DejaVu Sans, from the `dejavu` crate), so they
/// render the same on machines without system fonts.
fn register_fonts() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
    });
}

/// Something that draws itself on any plotters backend; its data curves
/// go to `fine`, at full precision.
trait Paint {
    fn size(&self) -> (u32, u32);
    fn paint<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, fine: &Fine) -> Result<(), DynErr>
    where
        DB::ErrorType: 'static;
}

/// Data curves at full precision. plotters' SVG backend writes every
/// vertex as a whole pixel, so a nearly flat curve became a staircase of
/// one-pixel steps; these curves are written as `<polyline>`s with
/// fractional coordinates once plotters has drawn the rest (axes, ticks,
/// markers, labels), each clipped to its panel.
#[derive(Default)]
pub struct Fine(std::cell::RefCell<Vec<FineCurve>>);

struct FineCurve {
    points: Vec<(f64, f64)>,
    colour: RGBColor,
    width: u32,
    /// (dash, gap) in px; None: solid.
    dash: Option<(u32, u32)>,
    /// The panel's plotting area: x and y pixel ranges.
    clip: (Range<i32>, Range<i32>),
}

/// A panel's map from data to backend pixels, fractional: exact at the
/// corners of the plotting area (where plotters' own map is read), linear
/// (or logarithmic in x) between.
struct PixelMap {
    x: (f64, f64),
    y: (f64, f64),
    log_x: bool,
    px: (f64, f64),
    py: (f64, f64),
    clip: (Range<i32>, Range<i32>),
}

impl PixelMap {
    fn of<DB: DrawingBackend, X>(
        chart: &ChartContext<'_, DB, Cartesian2d<X, plotters::coord::types::RangedCoordf64>>,
        log_x: bool,
    ) -> PixelMap
    where
        X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    {
        let (xr, yr) = (chart.x_range(), chart.y_range());
        let (a, b) = (chart.backend_coord(&(xr.start, yr.start)), chart.backend_coord(&(xr.end, yr.end)));
        PixelMap {
            x: (xr.start, xr.end),
            y: (yr.start, yr.end),
            log_x,
            px: (a.0 as f64, b.0 as f64),
            py: (a.1 as f64, b.1 as f64),
            clip: chart.plotting_area().get_pixel_range(),
        }
    }

    fn map(&self, (x, y): (f64, f64)) -> (f64, f64) {
        let tx = if self.log_x { (x / self.x.0).ln() / (self.x.1 / self.x.0).ln() } else { (x - self.x.0) / (self.x.1 - self.x.0) };
        let ty = (y - self.y.0) / (self.y.1 - self.y.0);
        (self.px.0 + tx * (self.px.1 - self.px.0), self.py.0 + ty * (self.py.1 - self.py.0))
    }
}

impl Fine {
    /// Draw `pts` (data coordinates) through `map`.
    fn curve(&self, map: &PixelMap, pts: &[(f64, f64)], colour: RGBColor, width: u32, dash: Option<(u32, u32)>) {
        if pts.len() < 2 {
            return;
        }
        let points = pts.iter().map(|&p| map.map(p)).filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
        self.0.borrow_mut().push(FineCurve { points, colour, width, dash, clip: map.clip.clone() });
    }

    /// `svg` with the curves written before its end, each with its clip.
    fn finish(&self, svg: &mut String) {
        use std::fmt::Write as _;
        let curves = self.0.borrow();
        if curves.is_empty() {
            return;
        }
        let mut out = String::from("<defs>\n");
        for (i, c) in curves.iter().enumerate() {
            let (x, y) = &c.clip;
            let _ = writeln!(
                out,
                r#"<clipPath id="fine{i}"><rect x="{}" y="{}" width="{}" height="{}"/></clipPath>"#,
                x.start,
                y.start,
                x.end - x.start,
                y.end - y.start
            );
        }
        out.push_str("</defs>\n");
        for (i, c) in curves.iter().enumerate() {
            let RGBColor(r, g, b) = c.colour;
            let dash = c.dash.map_or(String::new(), |(d, g)| format!(r#" stroke-dasharray="{d} {g}""#));
            let _ = write!(
                out,
                r##"<polyline fill="none" stroke="#{r:02X}{g:02X}{b:02X}" stroke-width="{}"{dash} clip-path="url(#fine{i})" points=""##,
                c.width
            );
            for (k, (x, y)) in c.points.iter().enumerate() {
                let _ = write!(out, "{}{x:.2},{y:.2}", if k == 0 { "" } else { " " });
            }
            out.push_str("\"/>\n");
        }
        let end = svg.rfind("</svg>").unwrap_or(svg.len());
        svg.insert_str(end, &out);
    }
}

/// The plot formats: `.svg` and `.png`. Anything else is refused before
/// any work is done (a `.pdf` or `.jpg` would otherwise get SVG bytes).
pub fn check_path(path: &Path) -> Result<(), CliError> {
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("svg" | "png") => Ok(()),
        _ => Err(CliError::User(format!(
            "error: cannot plot to `{}`: the plot format comes from the extension, `.svg` or `.png`",
            path.display()
        ))),
    }
}

/// A failed plot as the CLI reports it: an output error keeps its exit
/// code 3; anything else is the plot's own failure.
pub fn plot_error(path: &Path, e: DynErr) -> CliError {
    match e.downcast::<CliError>() {
        Ok(e) => *e,
        Err(e) => CliError::Internal(format!("cannot draw plot `{}`: {e}", path.display())),
    }
}

/// Render `p` to `path`: PNG when the extension is `.png`, else SVG.
///
/// A PNG is the SVG rasterised by resvg (anti-aliased lines and text, the
/// same embedded DejaVu font). plotters' own bitmap backend draws lines
/// without anti-aliasing, which made every diagonal of a PNG plot jagged.
fn render<P: Paint>(path: &Path, p: &P, inputs: &Inputs) -> Result<(), DynErr> {
    register_fonts();
    let png = path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("png"));
    let mut svg = String::new();
    let fine = Fine::default();
    {
        let root = SVGBackend::with_string(&mut svg, p.size()).into_drawing_area();
        p.paint(&root, &fine)?;
        root.present()?;
    }
    fine.finish(&mut svg);
    if png {
        write_output(Some(path), &rasterise(&svg)?, inputs)?;
    } else {
        write_output(Some(path), svg.as_bytes(), inputs)?;
    }
    Ok(())
}

/// SVG text → PNG bytes, anti-aliased, with `sans-serif` as DejaVu Sans.
pub fn rasterise(svg: &str) -> Result<Vec<u8>, DynErr> {
    use resvg::{tiny_skia, usvg};
    let mut opt = usvg::Options::default();
    {
        let db = opt.fontdb_mut();
        db.load_font_data(dejavu::sans::regular().to_vec());
        db.load_font_data(dejavu::sans::bold().to_vec());
        db.set_sans_serif_family("DejaVu Sans");
    }
    opt.font_family = "DejaVu Sans".into();
    let tree = usvg::Tree::from_str(svg, &opt)?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).ok_or("the plot has no area")?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    Ok(pixmap.encode_png()?)
}

fn range(vals: &[&[f64]]) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.iter().flat_map(|s| s.iter()) {
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    if !(lo.is_finite() && hi.is_finite()) || hi - lo < 1e-300 {
        return (lo.min(0.0) - 1.0, hi.max(0.0) + 1.0);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

struct ShapePaint<'a> {
    s: &'a Shape,
    k: usize,
    m: &'a Mode,
    form: auxblade::modal::shapes::ShapeForm,
    /// A rotor mode: every blade's shape (`s` is the first), each drawn
    /// in its dominant family's field and moment.
    rotor: Option<&'a auxblade::rotor::RotorShape>,
}

/// One curve of a shape panel: its name, solid and (for a damped mode's
/// imaginary part) dashed values, colour.
type ShapeCurve = (String, Vec<f64>, Option<Vec<f64>>, RGBColor);

impl ShapePaint<'_> {
    /// The panels: (y description, curves). Re and Im (dashed, when the
    /// mode is complex) of the displacements and of the moments; or their
    /// amplitudes, and the phases of the displacements in a third panel.
    fn panels(&self) -> Vec<(&'static str, Vec<ShapeCurve>)> {
        use auxblade::modal::shapes::ShapeForm;
        if let Some(r) = self.rotor {
            return rotor_panels(r, self.form);
        }
        let f = &self.s.fields;
        let complex = self.s.imaginary_share() > 1e-6;
        let fields: [(&'static str, &[faer::c64], RGBColor, bool); 6] = [
            ("v (lag)", &f.v, PALETTE[0], true),
            ("w (flap)", &f.w, PALETTE[1], true),
            ("phi (torsion)", &f.phi, PALETTE[2], true),
            ("M_zeta (lag)", &f.m_zeta, PALETTE[0], false),
            ("M_eta (flap)", &f.m_eta, PALETTE[1], false),
            ("M_x (torsion)", &f.m_x, PALETTE[2], false),
        ];
        let re_im = |disp: bool| -> Vec<ShapeCurve> {
            fields
                .iter()
                .filter(|c| c.3 == disp)
                .map(|&(n, v, col, _)| {
                    (n.to_string(), v.iter().map(|z| z.re).collect(), complex.then(|| v.iter().map(|z| z.im).collect()), col)
                })
                .collect()
        };
        let amp = |disp: bool| -> Vec<ShapeCurve> {
            fields
                .iter()
                .filter(|c| c.3 == disp)
                .map(|&(n, v, col, _)| (n.to_string(), v.iter().map(|z| z.norm()).collect(), None, col))
                .collect()
        };
        match self.form {
            ShapeForm::ReIm => vec![("displacement (m), twist (rad)", re_im(true)), ("moment (N m)", re_im(false))],
            ShapeForm::AmpPhase => {
                // The phase where the field has one: 0 below 1e-12 of its largest.
                let phase: Vec<ShapeCurve> = fields
                    .iter()
                    .filter(|c| c.3)
                    .map(|&(n, v, col, _)| {
                        let big = v.iter().fold(0.0f64, |m, z| m.max(z.norm()));
                        (
                            n.to_string(),
                            v.iter().map(|z| if z.norm() <= 1e-12 * big { 0.0 } else { z.im.atan2(z.re).to_degrees() }).collect(),
                            None,
                            col,
                        )
                    })
                    .collect();
                vec![("amplitude (m, rad)", amp(true)), ("moment amplitude (N m)", amp(false)), ("phase (deg)", phase)]
            }
        }
    }
}

impl Paint for ShapePaint<'_> {
    fn size(&self) -> (u32, u32) {
        (900, 400 * self.panels().len() as u32)
    }
    fn paint<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, fine: &Fine) -> Result<(), DynErr>
    where
        DB::ErrorType: 'static,
    {
        let (s, k, m) = (self.s, self.k, self.m);
        root.fill(&WHITE)?;
        let panels = self.panels();
        let areas = root.split_evenly((panels.len(), 1));
        let l = *s.x.last().unwrap_or(&1.0);
        // A joint is sampled on both sides: its station appears twice.
        let joints: Vec<f64> = s.x.windows(2).filter(|w| w[0] == w[1]).map(|w| w[0]).collect();
        let zeta = if m.damping_ratio != 0.0 { format!(", ζ = {:.4}", m.damping_ratio) } else { String::new() };
        let title = match self.rotor {
            Some(r) => format!(
                "Mode {k}: {:.3} rad/s ({:.3} Hz){zeta}, {} of {} blades",
                m.frequency_rad_s,
                m.frequency_hz,
                r.family.name(),
                r.blades.len()
            ),
            None => format!("Mode {k}: {:.3} rad/s ({:.3} Hz){zeta}, {}", m.frequency_rad_s, m.frequency_hz, m.dominant.name()),
        };
        for (pi, (area, (y_desc, curves))) in areas.iter().zip(&panels).enumerate() {
            let all: Vec<&[f64]> = curves.iter().flat_map(|(_, a, b, _)| std::iter::once(&a[..]).chain(b.as_deref())).collect();
            let big = all.iter().flat_map(|v| v.iter()).fold(0.0f64, |m, v| m.max(v.abs()));
            // A curve that is zero all along (lag of an uncoupled flap mode)
            // is named in the legend, not drawn over the axis.
            let zero = |c: &ShapeCurve| std::iter::once(&c.1).chain(c.2.as_ref()).all(|v| v.iter().all(|x| x.abs() <= 1e-12 * big));
            let drawn: Vec<&[f64]> =
                curves.iter().filter(|c| !zero(c)).flat_map(|(_, a, b, _)| std::iter::once(&a[..]).chain(b.as_deref())).collect();
            let (lo, hi) = range(if drawn.is_empty() { &all } else { &drawn });
            let mut b = ChartBuilder::on(area);
            if pi == 0 {
                b.caption(title.as_str(), ("sans-serif", 20));
            }
            let mut c = b.margin(10).x_label_area_size(40).y_label_area_size(70).build_cartesian_2d(0.0..l, lo..hi)?;
            let map = PixelMap::of(&c, false);
            let xfmt = |v: &f64| tick_in(*v, l);
            let yfmt = |v: &f64| tick_in(*v, hi - lo);
            c.configure_mesh().x_desc("x (m)").y_desc(*y_desc).x_label_formatter(&xfmt).y_label_formatter(&yfmt).draw()?;
            for &x in &joints {
                let grey = RGBColor(120, 120, 120);
                c.draw_series(DashedLineSeries::new([(x, lo), (x, hi)], 6, 4, grey.stroke_width(1)))?;
            }
            if let Some(&x) = joints.first() {
                // One legend entry for the joints.
                let grey = RGBColor(120, 120, 120);
                c.draw_series(std::iter::once(PathElement::new(vec![(x, lo), (x, lo)], grey.stroke_width(1))))?
                    .label(if joints.len() == 1 { "joint" } else { "joints" })
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey.stroke_width(1)));
            }
            for curve in curves {
                let (name, re, im, col) = curve;
                let col = *col;
                if zero(curve) {
                    c.draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
                        .label(format!("{name} ≡ 0"))
                        .legend(move |(x, y)| EmptyElement::at((x, y)));
                    continue;
                }
                let label = if im.is_some() { format!("{name}, Re") } else { name.clone() };
                fine.curve(&map, &s.x.iter().copied().zip(re.iter().copied()).collect::<Vec<_>>(), col, 2, None);
                c.draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
                    .label(label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
                if let Some(im) = im {
                    fine.curve(&map, &s.x.iter().copied().zip(im.iter().copied()).collect::<Vec<_>>(), col, 2, Some((6, 4)));
                    c.draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
                        .label(format!("{name}, Im"))
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 8, y)], col.stroke_width(2)));
                }
            }
            c.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
        }
        Ok(())
    }
}

/// Draw shape and moments of mode `k` to `path` (SVG, or PNG by
/// extension): Re and Im, or amplitude and phase (`form`); joints dashed;
/// a field that is zero all along named, not drawn.
pub fn shape_plot(
    path: &Path,
    s: &Shape,
    k: usize,
    m: &Mode,
    form: auxblade::modal::shapes::ShapeForm,
    inputs: &Inputs,
) -> Result<(), DynErr> {
    render(path, &ShapePaint { s, k, m, form, rotor: None }, inputs)
}

/// Draw rotor mode `k`'s shapes to `path`: each blade's dominant field and
/// its moment, one colour per blade, as [`shape_plot`] draws a blade's.
pub fn rotor_shape_plot(
    path: &Path,
    r: &auxblade::rotor::RotorShape,
    k: usize,
    m: &Mode,
    form: auxblade::modal::shapes::ShapeForm,
    inputs: &Inputs,
) -> Result<(), DynErr> {
    let s = r.blades.first().ok_or("a rotor of no blades")?;
    render(path, &ShapePaint { s, k, m, form, rotor: Some(r) }, inputs)
}

/// A rotor mode's panels: the dominant family's field of every blade, and
/// its moment, Re and Im or amplitude and phase.
fn rotor_panels(r: &auxblade::rotor::RotorShape, form: auxblade::modal::shapes::ShapeForm) -> Vec<(&'static str, Vec<ShapeCurve>)> {
    use auxblade::modal::shapes::ShapeForm;
    use auxblade::modal::Family;
    type Get = fn(&Shape) -> &[faer::c64];
    let (field, moment): (Get, Get) = match r.family {
        Family::Lag => (|s| &s.fields.v, |s| &s.fields.m_zeta),
        Family::Flap => (|s| &s.fields.w, |s| &s.fields.m_eta),
        _ => (|s| &s.fields.phi, |s| &s.fields.m_x),
    };
    let (fname, mname, unit) = match r.family {
        Family::Lag => ("v", "M_zeta", "displacement v (m)"),
        Family::Flap => ("w", "M_eta", "displacement w (m)"),
        _ => ("phi", "M_x", "twist phi (rad)"),
    };
    let complex = r.blades.iter().any(|s| s.imaginary_share() > 1e-6);
    let curves = |get: Get, name: &str, amp: bool| -> Vec<ShapeCurve> {
        r.blades
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let v = get(s);
                let col = PALETTE[k % PALETTE.len()];
                let label = format!("{name}, blade {}", k + 1);
                if amp {
                    (label, v.iter().map(|z| z.norm()).collect(), None, col)
                } else {
                    (label, v.iter().map(|z| z.re).collect(), complex.then(|| v.iter().map(|z| z.im).collect()), col)
                }
            })
            .collect()
    };
    match form {
        ShapeForm::ReIm => vec![(unit, curves(field, fname, false)), ("moment (N m)", curves(moment, mname, false))],
        ShapeForm::AmpPhase => vec![(unit, curves(field, fname, true)), ("moment amplitude (N m)", curves(moment, mname, true))],
    }
}

// ---------------------------------------------------------------------------
// Sweeps and Campbell diagrams

/// A frequency sweep (or Campbell diagram) to draw with [`sweep_plot`].
#[derive(Debug, Clone, Default)]
pub struct SweepPlot {
    /// x-axis label with its unit, e.g. `"k_beta (N m/rad)"`, `"delta3 (deg)"`,
    /// `"rotor speed (rpm)"`.
    pub x_label: String,
    /// Logarithmic x axis (nonpositive x values are then not drawn).
    pub log_x: bool,
    /// x is the rotor speed in rpm: draw the per-rev lines 1P..6P
    /// (n·rpm/60 Hz, or n·Ω rad/s).
    pub campbell_rpm: bool,
    /// Frequencies are in Hz (else rad/s).
    pub unit_hz: bool,
    pub tracks: Vec<PlotTrack>,
    /// Reference points (e.g. FE), drawn as markers.
    pub overlay: Vec<OverlaySeries>,
    /// Frequencies that do not move along x (the modes of a tower on a
    /// blade's Campbell diagram), drawn as horizontal lines with labels.
    pub levels: Vec<Level>,
    /// The legend entry of the levels (their source).
    pub levels_label: String,
    /// Curve families (e.g. `k_zeta = 1e4`, one per value of a second
    /// varied parameter): track `style` `i` is drawn with dash pattern `i`
    /// and the legend names each. Empty: one family, solid lines.
    pub families: Vec<String>,
    /// Ranges of x where a mode is unstable, shaded in both panels (the
    /// sweep's notice names them).
    pub unstable: Vec<(f64, f64)>,
}

/// The shade of an unstable range.
const UNSTABLE_SHADE: RGBColor = RGBColor(250, 215, 215);

/// A frequency drawn across the whole x range.
#[derive(Debug, Clone, Default)]
pub struct Level {
    /// Its label on the plot (`tower fore-aft 1`).
    pub label: String,
    /// In the plot's frequency unit.
    pub value: f64,
}

/// The colour of [`SweepPlot::levels`].
const LEVEL_COLOUR: RGBColor = RGBColor(90, 60, 30);

/// One mode followed across the sweep.
#[derive(Debug, Clone, Default)]
pub struct PlotTrack {
    pub id: usize,
    /// Family name for the legend, e.g. `"flap"`.
    pub family: String,
    /// Curve family (index into [`SweepPlot::families`]; 0 when there is one).
    pub style: usize,
    /// (x, frequency, damping ratio).
    pub points: Vec<(f64, f64, f64)>,
}

/// Reference points (x, frequency), drawn as markers.
#[derive(Debug, Clone, Default)]
pub struct OverlaySeries {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

/// Twenty distinguishable colours: the "tab10" palette, then ten darker
/// ones, so a Campbell diagram of the paper blade's 12–15 tracks repeats
/// none (grey is left to the per-rev lines).
const PALETTE: [RGBColor; 20] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
    RGBColor(188, 189, 34),
    RGBColor(127, 127, 127),
    RGBColor(0, 0, 128),
    RGBColor(128, 0, 0),
    RGBColor(0, 100, 0),
    RGBColor(184, 134, 11),
    RGBColor(75, 0, 130),
    RGBColor(0, 128, 128),
    RGBColor(199, 21, 133),
    RGBColor(85, 107, 47),
    RGBColor(255, 0, 255),
    RGBColor(0, 0, 0),
];

fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Dash pattern (dash, gap) in px of curve family `i`; (0, 0) is solid.
const FAMILY_DASHES: [(u32, u32); 6] = [(0, 0), (10, 5), (3, 4), (18, 6), (6, 3), (1, 6)];

/// The colour of each track: by its id, so a track keeps its colour across
/// curve families.
fn track_colours(p: &SweepPlot) -> Vec<RGBColor> {
    let mut ids: Vec<usize> = p.tracks.iter().map(|t| t.id).collect();
    ids.sort_unstable();
    ids.dedup();
    p.tracks.iter().map(|t| colour(ids.binary_search(&t.id).unwrap_or(0))).collect()
}

const PER_REV_GREY: RGBColor = RGBColor(150, 150, 150);
const LABEL_FONT: u32 = 16;
const DESC_FONT: u32 = 18;
const LEGEND_WIDTH: u32 = 250;
/// Least distance (px) between the centres of two per-rev labels.
const PER_REV_LABEL_GAP: i32 = 16;

/// Tick label: short, no float noise (`0.30000000000000004`).
fn tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e6).contains(&a) {
        let e = a.log10().floor() as i32;
        let m = v / 10f64.powi(e);
        // One form for every tick: the mantissa to two decimals, trailing
        // zeros dropped (`1.2e7` beside `1e7`, never `1.20e7`).
        let m = format!("{m:.2}");
        let m = m.trim_end_matches('0').trim_end_matches('.');
        return format!("{m}e{e}");
    }
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

/// [`tick`] on an axis spanning `span`: values within 1e-9 of the span of
/// zero are float noise of the tick positions (`-5.6e-17`, which plotters'
/// default printed as `-0.0`) and print as `0`.
fn tick_in(v: f64, span: f64) -> String {
    if v.abs() <= 1e-9 * span.abs() {
        "0".into()
    } else {
        tick(v)
    }
}

/// Tick label of a log axis: powers of ten as `1`, `10`, `100`, `1e3`, ….
fn log_tick(v: f64) -> String {
    if v > 0.0 {
        let e = v.log10();
        if (e - e.round()).abs() < 1e-9 {
            let e = e.round() as i32;
            return match e {
                -2..=2 => tick(10f64.powi(e)),
                _ => format!("1e{e}"),
            };
        }
    }
    tick(v)
}

/// What the legend column shows for one entry.
enum LegendMark {
    Line(RGBColor),
    /// A filled dot (values at discrete abscissae).
    Dot(RGBColor),
    /// A curve family's dash pattern, in black.
    Pattern((u32, u32)),
    Dashed(RGBColor),
    Marker(usize),
    /// A filled box (a shaded range).
    Shade(RGBColor),
}

/// Draw a marker of overlay style `i` centred at pixel `c`.
fn marker<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, i: usize, c: (i32, i32)) -> Result<(), DynErr>
where
    DB::ErrorType: 'static,
{
    let col = overlay_colour(i);
    match i % 3 {
        0 => area.draw(&Circle::new(c, 5, col.stroke_width(2)))?,
        1 => area.draw(&TriangleMarker::new(c, 6, col.stroke_width(2)))?,
        _ => area.draw(&Cross::new(c, 5, col.stroke_width(2)))?,
    }
    Ok(())
}

/// Reference points: circles, triangles, crosses in turn (overlay `i`).
fn draw_markers<DB: DrawingBackend, CT: CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'_, DB, CT>,
    pts: &[(f64, f64)],
    i: usize,
    col: RGBColor,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    match i % 3 {
        0 => chart.draw_series(pts.iter().map(|&c| Circle::new(c, 5, col.stroke_width(2)))).map(|_| ()),
        1 => chart.draw_series(pts.iter().map(|&c| TriangleMarker::new(c, 6, col.stroke_width(2)))).map(|_| ()),
        _ => chart.draw_series(pts.iter().map(|&c| Cross::new(c, 5, col.stroke_width(2)))).map(|_| ()),
    }
}

fn overlay_colour(i: usize) -> RGBColor {
    [BLACK, RGBColor(90, 90, 90), RGBColor(120, 60, 0)][i % 3]
}

/// The legend column: entries top to bottom, beside the plot so it never
/// covers data.
fn legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, entries: &[(String, LegendMark)], top: i32) -> Result<(), DynErr>
where
    DB::ErrorType: 'static,
{
    let style = ("sans-serif", LABEL_FONT).into_font().color(&BLACK);
    let row = 24;
    for (i, (label, mark)) in entries.iter().enumerate() {
        let y = top + row * i as i32;
        match mark {
            LegendMark::Line(c) => area.draw(&PathElement::new(vec![(8, y), (40, y)], c.stroke_width(3)))?,
            LegendMark::Dot(c) => area.draw(&Circle::new((24, y), 4, c.filled()))?,
            LegendMark::Dashed(c) => area.draw(&PathElement::new(vec![(8, y), (18, y)], c.stroke_width(2)))?,
            LegendMark::Marker(k) => marker(area, *k, (24, y))?,
            LegendMark::Shade(c) => area.draw(&Rectangle::new([(8, y - 7), (40, y + 7)], c.filled()))?,
            LegendMark::Pattern((0, _)) => area.draw(&PathElement::new(vec![(8, y), (40, y)], BLACK.stroke_width(2)))?,
            LegendMark::Pattern((dash, gap)) => {
                let mut x = 8;
                while x < 40 {
                    let end = (x + *dash as i32).min(40);
                    area.draw(&PathElement::new(vec![(x, y), (end, y)], BLACK.stroke_width(2)))?;
                    x = end + *gap as i32;
                }
            }
        }
        if let LegendMark::Dashed(c) = mark {
            area.draw(&PathElement::new(vec![(26, y), (40, y)], c.stroke_width(2)))?;
        }
        area.draw_text(label, &style.pos(Pos::new(HPos::Left, VPos::Center)), (48, y))?;
    }
    Ok(())
}

#[derive(Clone, Copy, PartialEq)]
enum Panel {
    Frequency,
    Damping,
}

fn finite_x(p: &SweepPlot, x: f64) -> bool {
    x.is_finite() && (!p.log_x || x > 0.0)
}

fn track_points(p: &SweepPlot, t: &PlotTrack, panel: Panel) -> Vec<(f64, f64)> {
    t.points
        .iter()
        .filter(|(x, f, d)| finite_x(p, *x) && f.is_finite() && (panel == Panel::Frequency || d.is_finite()))
        .map(|&(x, f, d)| (x, if panel == Panel::Frequency { f } else { d }))
        .collect()
}

fn overlay_points(p: &SweepPlot, o: &OverlaySeries) -> Vec<(f64, f64)> {
    o.points.iter().copied().filter(|(x, f)| finite_x(p, *x) && f.is_finite()).collect()
}

/// A tick label formatter.
type TickFormat<'f> = &'f dyn Fn(&f64) -> String;

/// The mesh, ticks and axis labels of a sweep or line panel: 12 ticks on a
/// log x axis (every decade), 10 on a linear one, `y_labels` on y.
fn draw_mesh<DB, X>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, plotters::coord::types::RangedCoordf64>>,
    (x_desc, y_desc): (&str, &str),
    log_x: bool,
    y_labels: usize,
    (xfmt, yfmt): (TickFormat<'_>, TickFormat<'_>),
) -> Result<(), DynErr>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_labels(if log_x { 12 } else { 10 })
        .y_labels(y_labels)
        .x_label_formatter(xfmt)
        .y_label_formatter(yfmt)
        .label_style(("sans-serif", LABEL_FONT))
        .axis_desc_style(("sans-serif", DESC_FONT))
        .light_line_style(RGBColor(246, 246, 246))
        .bold_line_style(RGBColor(220, 220, 220))
        .draw()?;
    Ok(())
}

/// Frequency per unit rotor speed in rpm, in the plot's unit.
fn per_rev_slope(p: &SweepPlot) -> f64 {
    if p.unit_hz {
        1.0 / 60.0
    } else {
        std::f64::consts::PI / 30.0
    }
}

fn has_damping(p: &SweepPlot) -> bool {
    p.tracks.iter().flat_map(|t| t.points.iter()).any(|&(x, _, d)| finite_x(p, x) && d.is_finite() && d.abs() > 1e-9)
}

/// One panel (frequency or damping) of a sweep plot on x coordinate `xc`.
#[allow(clippy::too_many_arguments)]
fn sweep_panel<DB, X>(
    area: &DrawingArea<DB, Shift>,
    xc: X,
    xr: Range<f64>,
    yr: Range<f64>,
    p: &SweepPlot,
    panel: Panel,
    y_desc: &str,
    fine: &Fine,
) -> Result<(), DynErr>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    // With a damping panel below, the x label is drawn once, under it.
    let x_desc = if panel == Panel::Frequency && has_damping(p) { "" } else { p.x_label.as_str() };
    // Room outside the plot for the per-rev labels (right and top).
    let (mt, mr) = if p.campbell_rpm && panel == Panel::Frequency { (24, 50) } else { (12, 18) };
    let mut chart = ChartBuilder::on(area)
        .margin_top(mt)
        .margin_left(8)
        .margin_right(mr)
        .margin_bottom(6)
        .x_label_area_size(if x_desc.is_empty() { 32 } else { 52 })
        .y_label_area_size(78)
        .build_cartesian_2d(xc, yr.clone())?;
    let xfmt = |v: &f64| if p.log_x { log_tick(*v) } else { tick(*v) };
    let yfmt = |v: &f64| tick_in(*v, yr.end - yr.start);
    draw_mesh(&mut chart, (x_desc, y_desc), p.log_x, 8, (&xfmt, &yfmt))?;
    for &(a, b) in &p.unstable {
        chart.draw_series(std::iter::once(Rectangle::new([(a, yr.start), (b, yr.end)], UNSTABLE_SHADE.filled())))?;
    }
    if panel == Panel::Frequency && p.campbell_rpm {
        let k = per_rev_slope(p);
        let label_style = ("sans-serif", LABEL_FONT).into_font().color(&RGBColor(110, 110, 110));
        // Labels go outside the plotting area, where there is no data: beside
        // the right edge for a line that ends there, above the top edge for one
        // that leaves through it; then pushed apart so none overlaps another.
        // (x px, y px, n) of each label; beside the right edge also the y
        // px where its line ends, for a leader when the label is pushed off it.
        let mut right: Vec<(i32, i32, usize, i32)> = Vec::new();
        let mut top: Vec<(i32, i32, usize)> = Vec::new();
        let (px_range, py_range) = chart.plotting_area().get_pixel_range();
        let base = area.get_base_pixel();
        for n in 1..=6 {
            let slope = k * n as f64;
            let x0 = xr.start;
            let x1 = xr.end.min(yr.end / slope);
            if x1 <= x0 || slope * x0 >= yr.end {
                continue;
            }
            let m = 64;
            let pts: Vec<(f64, f64)> = (0..=m)
                .map(|i| {
                    let t = i as f64 / m as f64;
                    let x = if p.log_x { x0 * (x1 / x0).powf(t) } else { x0 + (x1 - x0) * t };
                    (x, slope * x)
                })
                .collect();
            chart.draw_series(DashedLineSeries::new(pts, 8, 5, PER_REV_GREY.stroke_width(1)))?;
            let (px, py) = chart.backend_coord(&(x1, slope * x1));
            if x1 < xr.end {
                top.push((px - base.0, py_range.start - base.1 - 3, n));
            } else {
                right.push((px_range.end - base.0 + 4, py - base.1, n, py - base.1));
            }
        }
        right.sort_by_key(|l| l.1);
        for i in 1..right.len() {
            right[i].1 = right[i].1.max(right[i - 1].1 + PER_REV_LABEL_GAP);
        }
        // Pushed below the plot's bottom edge (lines crowded at a low rotor
        // speed): stack them upwards from the bottom instead.
        let bottom = py_range.end - base.1 - PER_REV_LABEL_GAP / 2;
        if let Some(last) = right.last_mut() {
            last.1 = last.1.min(bottom);
        }
        for i in (0..right.len().saturating_sub(1)).rev() {
            right[i].1 = right[i].1.min(right[i + 1].1 - PER_REV_LABEL_GAP);
        }
        top.sort_by_key(|l| l.0);
        for i in 1..top.len() {
            top[i].0 = top[i].0.max(top[i - 1].0 + 2 * PER_REV_LABEL_GAP);
        }
        for (x, y, n, end) in right {
            // Crowded lines (a low top speed) push labels apart: a leader
            // joins each to its line's end.
            let x = if (y - end).abs() > 3 {
                area.draw(&PathElement::new(vec![(x - 4, end), (x + 8, y)], PER_REV_GREY.stroke_width(1)))?;
                x + 10
            } else {
                x
            };
            area.draw_text(&format!("{n}P"), &label_style.pos(Pos::new(HPos::Left, VPos::Center)), (x, y))?;
        }
        for (x, y, n) in top {
            area.draw_text(&format!("{n}P"), &label_style.pos(Pos::new(HPos::Center, VPos::Bottom)), (x, y))?;
        }
    }
    let colours = track_colours(p);
    let map = PixelMap::of(&chart, p.log_x);
    for (t, &col) in p.tracks.iter().zip(&colours) {
        let pts = track_points(p, t, panel);
        let dash = match FAMILY_DASHES[t.style % FAMILY_DASHES.len()] {
            (0, _) => None,
            d => Some(d),
        };
        fine.curve(&map, &pts, col, 2, dash);
        if pts.len() <= 80 && p.families.len() <= 1 {
            chart.draw_series(pts.iter().map(|&c| Circle::new(c, 2, col.filled())))?;
        }
    }
    if panel == Panel::Frequency {
        for (i, o) in p.overlay.iter().enumerate() {
            let pts = overlay_points(p, o);
            let col = overlay_colour(i);
            draw_markers(&mut chart, &pts, i, col)?;
        }
        let label_style = ("sans-serif", LABEL_FONT).into_font().color(&LEVEL_COLOUR);
        for l in p.levels.iter().filter(|l| l.value.is_finite() && yr.contains(&l.value)) {
            chart.draw_series(DashedLineSeries::new([(xr.start, l.value), (xr.end, l.value)], 12, 4, LEVEL_COLOUR.stroke_width(1)))?;
            if !l.label.is_empty() {
                let (px, py) = chart.backend_coord(&(xr.start, l.value));
                let base = area.get_base_pixel();
                area.draw_text(&l.label, &label_style.pos(Pos::new(HPos::Left, VPos::Bottom)), (px - base.0 + 4, py - base.1 - 2))?;
            }
        }
    }
    Ok(())
}

struct SweepPaint<'a> {
    p: &'a SweepPlot,
    title: Option<&'a str>,
}

impl SweepPaint<'_> {
    fn x_range(&self) -> Range<f64> {
        let p = self.p;
        let xs = p
            .tracks
            .iter()
            .flat_map(|t| t.points.iter().map(|q| q.0))
            .chain(p.overlay.iter().flat_map(|o| o.points.iter().map(|q| q.0)))
            .filter(|&x| finite_x(p, x));
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for x in xs {
            lo = lo.min(x);
            hi = hi.max(x);
        }
        if !(lo.is_finite() && hi.is_finite()) {
            return if p.log_x { 1.0..10.0 } else { 0.0..1.0 };
        }
        if hi <= lo {
            return if p.log_x { lo / 10.0..hi * 10.0 } else { lo - 1.0..hi + 1.0 };
        }
        lo..hi
    }

    fn y_range(&self, panel: Panel) -> Range<f64> {
        let p = self.p;
        let mut vals: Vec<f64> = p.tracks.iter().flat_map(|t| track_points(p, t, panel)).map(|q| q.1).collect();
        if panel == Panel::Frequency {
            vals.extend(p.overlay.iter().flat_map(|o| overlay_points(p, o)).map(|q| q.1));
            vals.extend(p.levels.iter().map(|l| l.value).filter(|v| v.is_finite()));
            let hi = vals.iter().copied().fold(0.0f64, f64::max);
            let lo = vals.iter().copied().fold(0.0f64, f64::min);
            let hi = if hi > lo { hi } else { lo + 1.0 };
            lo..hi + 0.06 * (hi - lo)
        } else {
            let lo = vals.iter().copied().fold(0.0f64, f64::min);
            let hi = vals.iter().copied().fold(0.0f64, f64::max);
            let span = hi - lo;
            if span <= 0.0 {
                return -0.01..0.01;
            }
            let pad = 0.06 * span;
            (if lo < 0.0 { lo - pad } else { 0.0 })..(if hi > 0.0 { hi + pad } else { 0.0 })
        }
    }

    fn legend_entries(&self) -> Vec<(String, LegendMark)> {
        let p = self.p;
        // One entry per track id (the first family's), then one per family.
        let mut seen = std::collections::BTreeSet::new();
        let mut e: Vec<(String, LegendMark)> = p
            .tracks
            .iter()
            .zip(track_colours(p))
            .filter(|(t, _)| seen.insert(t.id))
            .map(|(t, col)| {
                let label = if t.family.is_empty() { format!("track {}", t.id) } else { format!("track {} ({})", t.id, t.family) };
                (label, LegendMark::Line(col))
            })
            .collect();
        if p.families.len() > 1 {
            e.extend(p.families.iter().enumerate().map(|(i, f)| (f.clone(), LegendMark::Pattern(FAMILY_DASHES[i % FAMILY_DASHES.len()]))));
        }
        e.extend(p.overlay.iter().enumerate().map(|(i, o)| (o.label.clone(), LegendMark::Marker(i))));
        if !p.levels.is_empty() {
            e.push((p.levels_label.clone(), LegendMark::Dashed(LEVEL_COLOUR)));
        }
        if p.campbell_rpm {
            e.push(("per-rev 1P..6P".into(), LegendMark::Dashed(PER_REV_GREY)));
        }
        if !p.unstable.is_empty() {
            e.push(("unstable (Re s > 0)".into(), LegendMark::Shade(UNSTABLE_SHADE)));
        }
        e
    }
}

impl Paint for SweepPaint<'_> {
    fn size(&self) -> (u32, u32) {
        let rows = self.legend_entries().len() as u32;
        let base = if has_damping(self.p) { 900 } else { 600 };
        (1050, base.max(80 + 24 * rows))
    }

    fn paint<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, fine: &Fine) -> Result<(), DynErr>
    where
        DB::ErrorType: 'static,
    {
        let p = self.p;
        root.fill(&WHITE)?;
        let root = match self.title {
            Some(t) => root.titled(t, ("sans-serif", 22))?,
            None => root.clone(),
        };
        let (w, h) = root.dim_in_pixel();
        let entries = self.legend_entries();
        let (plots, side) = root.split_horizontally(w.saturating_sub(legend_width(entries.iter().map(|e| e.0.as_str()))));
        let unit = if p.unit_hz { "Hz" } else { "rad/s" };
        let freq_desc = format!("frequency ({unit})");
        let damping = has_damping(p);
        let panels: Vec<(DrawingArea<DB, Shift>, Panel)> = if damping {
            let (a, b) = plots.split_vertically((h as f64 * 0.6) as u32);
            vec![(a, Panel::Frequency), (b, Panel::Damping)]
        } else {
            vec![(plots, Panel::Frequency)]
        };
        let xr = self.x_range();
        for (area, panel) in &panels {
            let yr = self.y_range(*panel);
            let desc = if *panel == Panel::Frequency { freq_desc.as_str() } else { "damping ratio" };
            if p.log_x {
                // 1 % of a decade beyond both ends: a decade at the very end of
                // the range (1e9 of `log:1:1e9:N`) lost its tick to rounding.
                let pad = 10f64.powf(0.01);
                let xc: LogCoord<f64> = (xr.start / pad..xr.end * pad).log_scale().into();
                sweep_panel(area, xc, xr.clone(), yr, p, *panel, desc, fine)?;
            } else {
                let xc: plotters::coord::types::RangedCoordf64 = xr.clone().into();
                sweep_panel(area, xc, xr.clone(), yr, p, *panel, desc, fine)?;
            }
        }
        legend(&side, &entries, 24)?;
        Ok(())
    }
}

/// Draw a frequency sweep or Campbell diagram to `path` (SVG, or PNG when the
/// extension is `.png`): one colour per track, reference points as markers,
/// a log x axis when `p.log_x`, the per-rev lines 1P..6P when
/// `p.campbell_rpm`, and a second panel "damping ratio" when any track has
/// |damping| > 1e-9.
pub fn sweep_plot(path: &Path, p: &SweepPlot, inputs: &Inputs) -> Result<(), Box<dyn std::error::Error>> {
    sweep_plot_titled(path, p, None, inputs)
}

/// [`sweep_plot`] with a title above the plot.
pub fn sweep_plot_titled(path: &Path, p: &SweepPlot, title: Option<&str>, inputs: &Inputs) -> Result<(), Box<dyn std::error::Error>> {
    render(path, &SweepPaint { p, title }, inputs)
}

// ---------------------------------------------------------------------------
// Line plots

/// How a [`NamedSeries`] is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SeriesStyle {
    #[default]
    Line,
    Dashed,
    /// Markers only (reference points).
    Markers,
    /// Filled dots in the series' colour, not joined: values at discrete
    /// abscissae (the harmonics of a periodic response).
    Points,
    /// A dashed grey vertical line at each point's x (its y is ignored),
    /// labelled with [`NamedSeries::marks`]: natural frequencies on a Bode
    /// plot, joints on a mode shape.
    Vertical,
}

/// One named x–y series of a [`LinePlot`].
#[derive(Debug, Clone, Default)]
pub struct NamedSeries {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: SeriesStyle,
    /// A label per point, drawn above the plot at its x (a
    /// [`SeriesStyle::Vertical`] line's mode number); empty: none.
    pub marks: Vec<String>,
    /// The palette index of its colour, so that a probe keeps its colour
    /// across stacked panels; None: the next in turn.
    pub colour: Option<usize>,
}

/// x against several named series, e.g. a moment distribution along the span.
#[derive(Debug, Clone, Default)]
pub struct LinePlot {
    pub title: Option<String>,
    /// Axis labels with units.
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<NamedSeries>,
    /// A logarithmic x axis (points at x ≤ 0 are not drawn).
    pub log_x: bool,
    /// The x range (None: the points'), so that stacked panels share it.
    pub x_range: Option<(f64, f64)>,
}

/// The width of a legend column for `labels`: room for the longest at
/// the label font (about 0.55 em a character), within 120–250 px.
fn legend_width<'l>(labels: impl Iterator<Item = &'l str>) -> u32 {
    let chars = labels.map(|l| l.chars().count()).max().unwrap_or(0) as u32;
    (56 + chars * LABEL_FONT * 55 / 100).clamp(120, LEGEND_WIDTH)
}

/// The panel of a [`LinePlot`] on x coordinate `xc`; the legend's entries.
fn line_panel<DB, X>(
    plot: &DrawingArea<DB, Shift>,
    xc: X,
    (xlo, xhi): (f64, f64),
    p: &LinePlot,
    pts: &[Vec<(f64, f64)>],
    fine: &Fine,
) -> Result<Vec<(String, LegendMark)>, DynErr>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let ys: Vec<f64> =
        p.series.iter().zip(pts).filter(|(s, _)| s.style != SeriesStyle::Vertical).flat_map(|(_, p)| p.iter().map(|q| q.1)).collect();
    let (ylo, yhi) = range(&[&ys]);
    let marked = p.series.iter().any(|s| !s.marks.is_empty());
    let mut chart = ChartBuilder::on(plot)
        .margin_top(if marked { 26 } else { 12 })
        .margin_left(8)
        .margin_right(18)
        .margin_bottom(6)
        .x_label_area_size(52)
        .y_label_area_size(78)
        .build_cartesian_2d(xc, ylo..yhi)?;
    let xfmt = |v: &f64| if p.log_x { log_tick(*v) } else { tick_in(*v, xhi - xlo) };
    let yfmt = |v: &f64| tick_in(*v, yhi - ylo);
    draw_mesh(&mut chart, (&p.x_label, &p.y_label), p.log_x, 10, (&xfmt, &yfmt))?;
    let mut entries = Vec::new();
    let (mut line_i, mut marker_i) = (0, 0);
    let map = PixelMap::of(&chart, p.log_x);
    for (s, pts) in p.series.iter().zip(pts) {
        match s.style {
            SeriesStyle::Line | SeriesStyle::Dashed | SeriesStyle::Points => {
                let col = colour(s.colour.unwrap_or(line_i));
                line_i += 1;
                match s.style {
                    SeriesStyle::Line => {
                        fine.curve(&map, pts, col, 2, None);
                        entries.push((s.label.clone(), LegendMark::Line(col)));
                    }
                    SeriesStyle::Dashed => {
                        fine.curve(&map, pts, col, 2, Some((8, 5)));
                        entries.push((s.label.clone(), LegendMark::Dashed(col)));
                    }
                    _ => {
                        chart.draw_series(pts.iter().map(|&c| Circle::new(c, 4, col.filled())))?;
                        entries.push((s.label.clone(), LegendMark::Dot(col)));
                    }
                }
            }
            SeriesStyle::Vertical => {
                let grey = RGBColor(150, 150, 150);
                let style = ("sans-serif", LABEL_FONT - 2).into_font().color(&RGBColor(90, 90, 90));
                let mut last_px: Option<i32> = None;
                for (i, &(x, _)) in pts.iter().enumerate() {
                    if !(xlo..=xhi).contains(&x) {
                        continue;
                    }
                    chart.draw_series(DashedLineSeries::new([(x, ylo), (x, yhi)], 6, 4, grey.stroke_width(1)))?;
                    // A label where it does not crowd the last one drawn.
                    if let Some(m) = s.marks.get(i) {
                        let (px, py) = chart.backend_coord(&(x, yhi));
                        let base = plot.get_base_pixel();
                        if last_px.is_none_or(|l| px - l >= 9 * m.chars().count() as i32 + 6) {
                            plot.draw_text(m, &style.pos(Pos::new(HPos::Center, VPos::Bottom)), (px - base.0, py - base.1 - 3))?;
                            last_px = Some(px);
                        }
                    }
                }
                if !pts.is_empty() {
                    entries.push((s.label.clone(), LegendMark::Dashed(grey)));
                }
            }
            SeriesStyle::Markers => {
                let i = marker_i;
                marker_i += 1;
                let col = overlay_colour(i);
                draw_markers(&mut chart, pts, i, col)?;
                entries.push((s.label.clone(), LegendMark::Marker(i)));
            }
        }
    }
    Ok(entries)
}

struct LinePaint<'a>(&'a LinePlot);

impl Paint for LinePaint<'_> {
    fn size(&self) -> (u32, u32) {
        (1050, 600)
    }

    fn paint<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, fine: &Fine) -> Result<(), DynErr>
    where
        DB::ErrorType: 'static,
    {
        let p = self.0;
        root.fill(&WHITE)?;
        let root = match &p.title {
            Some(t) => root.titled(t, ("sans-serif", 22))?,
            None => root.clone(),
        };
        let (w, _) = root.dim_in_pixel();
        let (plot, side) = root.split_horizontally(w.saturating_sub(legend_width(p.series.iter().map(|s| s.label.as_str()))));
        let pts: Vec<Vec<(f64, f64)>> = p
            .series
            .iter()
            .map(|s| s.points.iter().copied().filter(|(x, y)| x.is_finite() && y.is_finite() && (!p.log_x || *x > 0.0)).collect())
            .collect();
        let xs: Vec<f64> = pts.iter().flatten().map(|q| q.0).collect();
        let (xlo, xhi) = {
            let (lo, hi) = match p.x_range {
                Some(r) => r,
                None => (xs.iter().copied().fold(f64::INFINITY, f64::min), xs.iter().copied().fold(f64::NEG_INFINITY, f64::max)),
            };
            match (lo.is_finite() && hi > lo, p.log_x) {
                (true, _) => (lo, hi),
                (false, true) if lo.is_finite() => (lo / 10.0, lo * 10.0),
                (false, true) => (1.0, 10.0),
                (false, false) => range(&[&xs]),
            }
        };
        let entries = if p.log_x {
            let pad = 10f64.powf(0.01);
            let xc: LogCoord<f64> = (xlo / pad..xhi * pad).log_scale().into();
            line_panel(&plot, xc, (xlo, xhi), p, &pts, fine)?
        } else {
            let xc: plotters::coord::types::RangedCoordf64 = (xlo..xhi).into();
            line_panel(&plot, xc, (xlo, xhi), p, &pts, fine)?
        };
        legend(&side, &entries, 24)?;
        Ok(())
    }
}

/// Draw x against several named series to `path` (SVG, or PNG by extension),
/// legend beside the plot.
pub fn line_plot(path: &Path, p: &LinePlot, inputs: &Inputs) -> Result<(), Box<dyn std::error::Error>> {
    render(path, &LinePaint(p), inputs)
}

/// [`LinePlot`]s stacked top to bottom (a Bode plot: amplitude above,
/// phase below; one panel per unit).
struct StackPaint<'a>(&'a [LinePlot]);

impl Paint for StackPaint<'_> {
    fn size(&self) -> (u32, u32) {
        (1050, (450 * self.0.len() as u32).max(600))
    }

    fn paint<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, fine: &Fine) -> Result<(), DynErr>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE)?;
        let n = self.0.len().max(1);
        for (area, p) in root.split_evenly((n, 1)).iter().zip(self.0) {
            LinePaint(p).paint(area, fine)?;
        }
        Ok(())
    }
}

/// Draw `plots` one above the other to `path` (SVG, or PNG by extension).
pub fn stacked_plot(path: &Path, plots: &[LinePlot], inputs: &Inputs) -> Result<(), Box<dyn std::error::Error>> {
    render(path, &StackPaint(plots), inputs)
}

/// The probes grouped by unit, in order of first appearance: one panel
/// each, so that φ (rad) and M_x (N m) never share an axis.
fn by_unit(probes: &[Probe]) -> Vec<(String, Vec<usize>)> {
    let mut groups: Vec<(String, Vec<usize>)> = Vec::new();
    for (i, p) in probes.iter().enumerate() {
        let u = p.unit.clone();
        match groups.iter_mut().find(|(g, _)| *g == u) {
            Some((_, v)) => v.push(i),
            None => groups.push((u, vec![i])),
        }
    }
    groups
}

/// Every probe of a time response against t, one panel per unit.
pub fn history(aux: &str, probes: &[Probe], hist: &response::TimeHistory, path: &Path, inputs: &Inputs) -> Result<(), CliError> {
    if probes.is_empty() {
        eprintln!("note: --plot draws the probes; none were given (--probe Q@x=X)");
    }
    let groups = by_unit(probes);
    let plots: Vec<LinePlot> = groups
        .iter()
        .enumerate()
        .map(|(g, (unit, members))| LinePlot {
            title: (g == 0).then(|| format!("{aux}: time response")),
            x_label: "t (s)".into(),
            y_label: format!("probe ({unit})"),
            series: members
                .iter()
                .map(|&i| NamedSeries {
                    label: probes[i].name.clone(),
                    points: hist.t.iter().copied().zip(hist.probes[i].iter().copied()).collect(),
                    colour: Some(i),
                    ..NamedSeries::default()
                })
                .collect(),
            x_range: hist.t.first().zip(hist.t.last()).map(|(a, b)| (*a, *b)),
            log_x: false,
        })
        .collect();
    let plots = if plots.is_empty() {
        let title = Some(format!("{aux}: time response"));
        vec![LinePlot {
            title,
            x_label: "t (s)".into(),
            x_range: hist.t.first().zip(hist.t.last()).map(|(a, b)| (*a, *b)),
            ..LinePlot::default()
        }]
    } else {
        plots
    };
    stacked_plot(path, &plots, inputs).map_err(|e| plot_error(path, e))
}

/// The Bode plot of a harmonic response: the amplitude of every probe in
/// dB re 1 of its unit (one panel per unit), then the phase, against ω on
/// a log axis when the frequencies span more than a decade from above 0.
/// Blade modes that the loads drive and the probes see are marked at |s|
/// with their number as `modes` lists them. Harmonics of a periodic
/// response are dots, not a curve: only those frequencies exist.
pub fn bode(study: &Study, probes: &[Probe], results: &[Harmonic], path: &Path, inputs: &Inputs) -> Result<(), CliError> {
    if probes.is_empty() {
        eprintln!("note: --plot draws the probes; none were given (--probe Q@x=X)");
    }
    let sol = crate::load::solve(study)?;
    let (lo, hi) = results.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), h| (a.min(h.omega), b.max(h.omega)));
    let harmonics = results.first().is_some_and(|h| h.k.is_some());
    let log_x = !harmonics && lo > 0.0 && hi > 10.0 * lo;
    let seen = response::harmonic::excited_modes(study, probes, &sol.modes);
    let listed = sol.modes.iter().zip(&seen).filter(|(m, _)| auxblade::front::modes::is_listed(m, false));
    let (mut natural, mut marks) = (Vec::new(), Vec::new());
    for (k, (m, &seen)) in listed.enumerate() {
        let w = m.eigenvalue[0].hypot(m.eigenvalue[1]);
        if m.eigenvalue[1] > 0.0 && seen && (lo..=hi).contains(&w) {
            natural.push((w, 0.0));
            marks.push((k + 1).to_string());
        }
    }
    let style = if harmonics { SeriesStyle::Points } else { SeriesStyle::Line };
    let x_label = if harmonics { "ω = kΩ (rad/s)" } else { "ω (rad/s)" };
    let modes =
        NamedSeries { label: "natural frequency (mode)".into(), points: natural, style: SeriesStyle::Vertical, marks, colour: None };
    let amplitudes: Vec<Vec<faer::c64>> =
        probes.iter().map(|p| response::harmonic::clean(&results.iter().map(|h| p.amplitude(&h.q, h.omega)).collect::<Vec<_>>())).collect();
    let mut plots: Vec<LinePlot> = by_unit(probes)
        .into_iter()
        .map(|(unit, members)| {
            let mut series: Vec<NamedSeries> = members
                .iter()
                .map(|&i| NamedSeries {
                    label: probes[i].name.clone(),
                    points: results.iter().zip(&amplitudes[i]).map(|(h, z)| (h.omega, 20.0 * z.norm().log10())).collect(),
                    style,
                    marks: Vec::new(),
                    colour: Some(i),
                })
                .collect();
            series.push(modes.clone());
            let y_label = format!("amplitude (dB re 1 {unit})");
            LinePlot { title: None, x_label: x_label.into(), y_label, series, log_x, x_range: Some((lo, hi)) }
        })
        .collect();
    // A zero amplitude (a harmonic the loads do not hold) has no phase.
    let mut phase: Vec<NamedSeries> = probes
        .iter()
        .zip(&amplitudes)
        .enumerate()
        .map(|(i, (p, zs))| NamedSeries {
            label: p.name.clone(),
            points: results.iter().zip(zs).filter(|(_, z)| z.norm() > 0.0).map(|(h, z)| (h.omega, z.im.atan2(z.re).to_degrees())).collect(),
            style,
            marks: Vec::new(),
            colour: Some(i),
        })
        .collect();
    phase.push(NamedSeries { marks: Vec::new(), ..modes });
    let x_range = Some((lo, hi));
    plots.push(LinePlot { title: None, x_label: x_label.into(), y_label: "phase (deg)".into(), series: phase, log_x, x_range });
    plots[0].title = Some(format!("{}: response to the loads as written", study.set.name));
    stacked_plot(path, &plots, inputs).map_err(|e| plot_error(path, e))
}

#[cfg(test)]
mod tests {
    use super::{log_tick, tick, tick_in};

    #[test]
    fn ticks_have_one_form_and_no_float_noise() {
        // One mantissa form: `1.2e7` beside `1e7`, never `1.20e7`.
        assert_eq!([tick(1.2e7), tick(1e7), tick(2.5e-5), tick(-3e8)], ["1.2e7", "1e7", "2.5e-5", "-3e8"]);
        assert_eq!([tick(0.1 + 0.2), tick(150.0), tick(0.0)], ["0.3", "150", "0"]);
        // A tick at −1.73e-18 on an axis spanning 0.07 is zero.
        assert_eq!(tick_in(-1.73e-18, 0.07), "0");
        assert_eq!([log_tick(1000.0), log_tick(10.0), log_tick(1e-3)], ["1e3", "10", "1e-3"]);
    }
}
