//! Plots (plotters): mode shapes and moment distributions.

use crate::eigen::Mode;
use crate::shapes::Shape;
use plotters::prelude::*;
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

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, plotters::coord::Shift>, s: &Shape, k: usize, m: &Mode) -> Result<(), DynErr>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (top, bottom) = root.split_vertically(root.dim_in_pixel().1 / 2);
    let l = *s.x.last().unwrap_or(&1.0);
    let title = format!("Mode {k}: {:.3} rad/s ({:.3} Hz), {}", m.frequency_rad_s, m.frequency_hz, m.dominant.name());
    let (lo, hi) = range(&[&s.v, &s.w, &s.phi]);
    let mut c = ChartBuilder::on(&top)
        .caption(title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..l, lo..hi)?;
    c.configure_mesh().x_desc("x (m)").y_desc("displacement (m), twist (rad)").draw()?;
    for (name, ys, col) in [("v (lag)", &s.v, BLUE), ("w (flap)", &s.w, RED), ("phi (torsion)", &s.phi, GREEN)] {
        c.draw_series(LineSeries::new(s.x.iter().copied().zip(ys.iter().copied()), col.stroke_width(2)))?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
    }
    c.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
    let (lo, hi) = range(&[&s.m_eta, &s.m_zeta, &s.m_x]);
    let mut c = ChartBuilder::on(&bottom)
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..l, lo..hi)?;
    c.configure_mesh().x_desc("x (m)").y_desc("moment (N m)").draw()?;
    for (name, ys, col) in [("M_zeta (lag)", &s.m_zeta, BLUE), ("M_eta (flap)", &s.m_eta, RED), ("M_x (torsion)", &s.m_x, GREEN)] {
        c.draw_series(LineSeries::new(s.x.iter().copied().zip(ys.iter().copied()), col.stroke_width(2)))?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
    }
    c.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
    root.present()?;
    Ok(())
}

/// Draw shape and moments of mode `k` to `path` (SVG, or PNG by extension).
pub fn shape_plot(path: &Path, s: &Shape, k: usize, m: &Mode) -> Result<(), DynErr> {
    register_fonts();
    let png = path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if png {
        // plotters' bitmap encoder writes the PNG; write beside and rename.
        let tmp = path.with_extension(format!("tmp{}.png", std::process::id()));
        {
            let root = BitMapBackend::new(&tmp, (900, 800)).into_drawing_area();
            draw(root, s, k, m)?;
        }
        std::fs::rename(&tmp, path)?;
    } else {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (900, 800)).into_drawing_area();
            draw(root, s, k, m)?;
        }
        crate::output::write_atomic(path, svg.as_bytes())?;
    }
    Ok(())
}
