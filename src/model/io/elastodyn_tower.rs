//! An OpenFAST ElastoDyn tower ([`ReadOptions::component`] = tower): the
//! main file's `TowerHt`, `TowerBsHt` and `TwrFile`, the tower file's
//! `NTwInpSt` stations of `HtFract TMassDen TwFAStif TwSSStif` with
//! `AdjTwMa`, `AdjFASt`, `AdjSSSt`, its structural damping `TwrFADmp(1..2)`
//! and `TwrSSDmp(1..2)` (percent of critical, the modes ElastoDyn damps:
//! modal damping of the tower's own cantilever modes), and the
//! rotor-nacelle assembly of the main file as the tower's top body.
//!
//! The top body is the rigid assembly ElastoDyn describes, in the tower-top
//! frame (x downwind = fore-aft v, y lateral = side-side w, z up): the
//! nacelle (`NacMass` at `NacCMxn`, `NacCMyn`, `NacCMzn`, `NacYIner` about
//! the yaw axis, no roll or tilt inertia: ElastoDyn has none), the yaw
//! bearing (`YawBrMass` at the tower top), the hub (`HubMass` at `HubCM`
//! along the shaft from the apex, `HubIner` about the shaft) and the
//! rotor's `NumBl` blades (their mass `BMassDen·AdjBlMs` and `TipMass`
//! along blades coned by `PreCone(1)` from `HubRad` to `TipRad`, parked:
//! a rigid rotor with its inertia about the shaft and its diameters). The
//! apex is at `OverHang` along the shaft, tilted by `ShftTilt`, above the
//! tower top by `Twr2Shft`. Their mass, centre of mass and inertia tensor
//! J about it (parallel axes) become the body: J_yy turns with the
//! fore-aft slope v′, J_xx with w′, J_zz with φ, and the products enter as
//! the cross terms of ½ωᵀJω with ω = (−ẇ′, v̇′, φ̇). A rotor of two blades
//! is taken with blade 1 up.
//!
//! ElastoDyn's tower does not twist and has no rotary inertia or axial
//! motion: GJ = 100·max(EI) (stiff, as pyBmodes makes an ElastoDyn blade's
//! and tower's, so torsion stays far above the bending modes ElastoDyn
//! uses) and the rotary inertias a steel tube's with the station's EI,
//! ρI = EI·ρ/E (ρ = 8500 kg/m³, the reference towers' effective density,
//! E = 210 GPa; pyBmodes' material identity), unless the old `TwGJStif`,
//! `TwFAIner`, `TwSSIner` columns give them, with a note; no axial
//! stiffness. (Placeholder rotary inertias of 1e-5 m² put the torsion
//! modes near 1e5 rad/s, and a damped tower's full pencil then cannot
//! resolve its first bending modes beside them.) Stiffness tuners other than 1 are
//! refused, like the blade's. The base is clamped, as ElastoDyn's tower
//! mode shapes are (a platform is not part of them).

// Index loops read as the 3×3 tensor algebra they implement.
#![allow(clippy::needless_range_loop)]

use super::elastodyn::{damping_ratios, tuners, value};
use super::geometry::{self, Positions, Value};
use super::tokens::{Lines, Token};
use super::{clamped_base, named_file, refusals, tower, BladeFormat, BladeInput, ReadNote, ReadOptions};
use crate::model::blade::*;
use std::path::Path;

/// The steel of [`read`]'s invented rotary inertia: ρ (kg/m³, the
/// reference towers' effective density), E (Pa).
const STEEL: (f64, f64) = (8500.0, 210e9);

type V3 = [f64; 3];
type M3 = [[f64; 3]; 3];

fn add(a: &mut M3, b: &M3, s: f64) {
    for i in 0..3 {
        for j in 0..3 {
            a[i][j] += s * b[i][j];
        }
    }
}

/// The inertia tensor of a point mass m at d about the origin:
/// m(|d|²E − d dᵀ).
fn point(m: f64, d: V3) -> M3 {
    let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    let mut j = [[0.0; 3]; 3];
    for i in 0..3 {
        for k in 0..3 {
            j[i][k] = m * (if i == k { r2 } else { 0.0 } - d[i] * d[k]);
        }
    }
    j
}

/// s sᵀ.
fn outer(s: V3) -> M3 {
    let mut j = [[0.0; 3]; 3];
    for i in 0..3 {
        for k in 0..3 {
            j[i][k] = s[i] * s[k];
        }
    }
    j
}

/// One body of the assembly: its mass, centre of mass and inertia tensor
/// about that centre.
struct Body {
    mass: f64,
    at: V3,
    inertia: M3,
}

/// The ElastoDyn tower of main file `path`, its blade read as `blade`.
pub(super) fn read(path: &Path, src: &str, options: &ReadOptions, blade: &Blade) -> Result<BladeInput, BladeError> {
    let lines = Lines::new(src, None);
    let get = |key: &str| -> Result<(f64, Token), BladeError> {
        let t = lines
            .find(key)
            .ok_or_else(|| lines.error(BladeErrorKind::MissingKey, key, None, format!("missing `{key}` in the ElastoDyn main file")))?;
        Ok((lines.number(key, &t)?, t))
    };
    let (tower_ht, tt) = get("TowerHt")?;
    let (base, bt) = get("TowerBsHt")?;
    let height = geometry::positive(Value::derived("the tower's height TowerHt − TowerBsHt", tower_ht - base))
        .map_err(|f| lines.fault("TowerHt", Some(&tt), f))?;
    let base = geometry::not_negative(Value::key(base)).map_err(|f| lines.fault("TowerBsHt", Some(&bt), f))?;
    let mass = |key: &str| -> Result<f64, BladeError> {
        let (x, t) = get(key)?;
        geometry::magnitude(Value::key(x)).map_err(|f| lines.fault(key, Some(&t), f))
    };
    let (nac, yaw_br, hub, hub_iner, nac_yiner) =
        (mass("NacMass")?, mass("YawBrMass")?, mass("HubMass")?, mass("HubIner")?, mass("NacYIner")?);
    let num = |key: &str| get(key).map(|(x, _)| x);
    let nac_cm = [num("NacCMxn")?, num("NacCMyn")?, num("NacCMzn")?];
    let (overhang, tilt, twr2shft, hub_cm) = (num("OverHang")?, num("ShftTilt")?.to_radians(), num("Twr2Shft")?, num("HubCM")?);
    let (nb, nbt) = get("NumBl")?;
    if !(1.0..=3.0).contains(&nb) || nb.fract() != 0.0 {
        return Err(lines.error(BladeErrorKind::OutOfRange, "NumBl", Some(&nbt), format!("NumBl = {nb}: ElastoDyn takes 1 to 3 blades")));
    }
    let mut notes = Vec::new();
    // The assembly (see the module docs).
    let shaft = [tilt.cos(), 0.0, tilt.sin()];
    let apex = [overhang * tilt.cos(), 0.0, twr2shft + overhang * tilt.sin()];
    let along = |p: V3, s: f64| [p[0] + s * shaft[0], p[1] + s * shaft[1], p[2] + s * shaft[2]];
    let r2 = nac_cm[0] * nac_cm[0] + nac_cm[1] * nac_cm[1];
    let nac_own = nac_yiner - nac * r2;
    if nac_own < -1e-9 * nac_yiner.max(1.0) {
        let t = lines.find("NacYIner");
        return Err(lines.error(
            BladeErrorKind::OutOfRange,
            "NacYIner",
            t.as_ref(),
            format!("NacYIner = {nac_yiner} kg m² is below NacMass·(NacCMxn² + NacCMyn²) = {:e}, the nacelle's own inertia about the yaw axis would be negative", nac * r2),
        ));
    }
    let mut bodies = vec![
        Body {
            mass: nac,
            at: nac_cm,
            inertia: {
                let mut j = [[0.0; 3]; 3];
                j[2][2] = nac_own.max(0.0);
                j
            },
        },
        Body { mass: yaw_br, at: [0.0; 3], inertia: [[0.0; 3]; 3] },
        Body {
            mass: hub,
            at: along(apex, hub_cm),
            inertia: {
                let mut j = [[0.0; 3]; 3];
                add(&mut j, &outer(shaft), hub_iner);
                j
            },
        },
    ];
    // The rotor: N blades from HubRad, coned by β towards the shaft's +x.
    let (m_b, s1, s2) = blade_moments(blade);
    let n = nb as usize;
    let beta = blade.precone;
    let (cb, sb) = (beta.cos(), beta.sin());
    let m_rot = n as f64 * m_b;
    if m_rot > 0.0 {
        // Second moments about the apex: P = Σ∫ m p pᵀ, p = r(cos β ρ̂ + sin β ŝ).
        let up = [-tilt.sin(), 0.0, tilt.cos()];
        let lateral = [0.0, 1.0, 0.0];
        let mut p = [[0.0; 3]; 3];
        let radial = if n >= 3 {
            let mut q = outer(up);
            add(&mut q, &outer(lateral), 1.0);
            add(&mut p, &q, 0.5 * n as f64 * s2 * cb * cb);
            None
        } else {
            // Blade 1 up; blade 2 down.
            add(&mut p, &outer(up), n as f64 * s2 * cb * cb);
            Some(up)
        };
        add(&mut p, &outer(shaft), n as f64 * s2 * sb * sb);
        let mut cross = [[0.0; 3]; 3];
        if let (Some(u), 1) = (radial, n) {
            // One blade: its centre is off the shaft, and its p has ρ̂ŝ terms.
            for i in 0..3 {
                for k in 0..3 {
                    cross[i][k] = s2 * cb * sb * (u[i] * shaft[k] + shaft[i] * u[k]);
                }
            }
        }
        add(&mut p, &cross, 1.0);
        let trace = p[0][0] + p[1][1] + p[2][2];
        let mut j_apex = [[0.0; 3]; 3];
        for i in 0..3 {
            for k in 0..3 {
                j_apex[i][k] = if i == k { trace } else { 0.0 } - p[i][k];
            }
        }
        // Its centre, and its tensor moved there from the apex.
        let mut d = [s1 * sb / m_b * shaft[0], s1 * sb / m_b * shaft[1], s1 * sb / m_b * shaft[2]];
        if let (Some(u), 1) = (radial, n) {
            for i in 0..3 {
                d[i] += s1 * cb / m_b * u[i];
            }
        }
        add(&mut j_apex, &point(m_rot, d), -1.0);
        bodies.push(Body { mass: m_rot, at: [apex[0] + d[0], apex[1] + d[1], apex[2] + d[2]], inertia: j_apex });
    }
    let total: f64 = bodies.iter().map(|b| b.mass).sum();
    let mut cm = [0.0; 3];
    for b in &bodies {
        for i in 0..3 {
            cm[i] += b.mass * b.at[i] / total.max(f64::MIN_POSITIVE);
        }
    }
    let mut j = [[0.0; 3]; 3];
    for b in &bodies {
        add(&mut j, &b.inertia, 1.0);
        add(&mut j, &point(b.mass, [b.at[0] - cm[0], b.at[1] - cm[1], b.at[2] - cm[2]]), 1.0);
    }
    let top = TipMass {
        mass: total,
        cm_offset: cm[0],
        cm_flap_offset: cm[1],
        cm_axial: cm[2],
        pitch_inertia: j[2][2],
        flap_inertia: j[0][0],
        lag_inertia: j[1][1],
        // The entries (v′, w′), (v′, φ), (w′, φ) of ½ωᵀJω, ω = (−ẇ′, v̇′, φ̇).
        products: [-j[0][1], j[1][2], -j[0][2]],
        inertia_only: false,
    };
    if options.bmodes_compat {
        notes.push(ReadNote::TipInertiaOnly { tower: true });
    }
    let top = if options.bmodes_compat {
        pybmodes_top(nac, nac_cm, nac_yiner, hub, along(apex, hub_cm), hub_iner, n as f64 * (m_b - blade.tip_mass.mass), apex, &mut notes)
    } else {
        top
    };
    if !options.bmodes_compat {
        notes.push(ReadNote::Assumed(format!(
        "the tower's top body is the rotor-nacelle assembly of the main file, parked and rigid: {total:.6e} kg (nacelle {nac:e}, yaw bearing {yaw_br:e}, hub {hub:e}, {n} blades {m_rot:.6e}) with its centre at {:.4} m fore-aft, {:.4} m side-side, {:.4} m above the tower top; inertias about it {:.4e} (fore-aft tilt), {:.4e} (side-side roll), {:.4e} (yaw) kg m²; the nacelle and hub have no roll or tilt inertia of their own (ElastoDyn gives none)",
        cm[0], cm[1], cm[2], j[1][1], j[0][0], j[2][2]
    )));
    }
    // The tower file.
    let tt = lines
        .find("TwrFile")
        .ok_or_else(|| lines.error(BladeErrorKind::MissingKey, "TwrFile", None, "missing `TwrFile` in the ElastoDyn main file"))?;
    let (tpath, tsrc) = named_file(&lines, path, "TwrFile", &tt)?;
    let b = Lines::new(&tsrc, Some(tpath.clone()));
    let bget = |key: &str, default: Option<f64>| value(&b, key, default, "tower");
    let (nst, nt) = bget("NTwInpSt", None)?;
    let nt = nt.expect("found");
    let positions = Positions::Fraction { length: height, column: "HtFract", row: "station", root: "", tip: "" };
    let nst = positions.count(nst).map_err(|f| b.fault("NTwInpSt", Some(&nt), f))?;
    let mut damping = StructuralDamping::default();
    damping_ratios(&b, "tower", [("TwrFADmp", &mut damping.edge), ("TwrSSDmp", &mut damping.flap)])?;
    if !damping.is_none() {
        notes.push(ReadNote::StructuralDamping { flap: damping.flap.clone(), edge: damping.edge.clone(), tower: true });
    }
    let mut refused = Vec::new();
    tuners(&b, "tower", &["FAStTunr(1)", "FAStTunr(2)", "SSStTunr(1)", "SSStTunr(2)"], options, &mut notes, &mut refused)?;
    let adj = |key: &str| -> Result<f64, BladeError> {
        let (x, t) = bget(key, None)?;
        geometry::factor(Value::field(key, x)).map_err(|f| b.fault(key, t.as_ref(), f))
    };
    let (adj_ma, adj_fa, adj_ss) = (adj("AdjTwMa")?, adj("AdjFASt")?, adj("AdjSSSt")?);
    const KNOWN: [&str; 10] =
        ["HtFract", "TMassDen", "TwFAStif", "TwSSStif", "TwGJStif", "TwEAStif", "TwFAIner", "TwSSIner", "TwFAcgOf", "TwSScgOf"];
    let table = b.table("HtFract", &["HtFract", "TMassDen", "TwFAStif", "TwSSStif"], &KNOWN, nst, "NTwInpSt", &nt)?;
    let col = |name: &str| table.col(name);
    let mut stations: Vec<Station> = Vec::with_capacity(nst);
    let mut prev = None;
    for (v, t) in &table.rows {
        let val = |name: &str| col(name).map(|j| (v[j], &t[j]));
        let (frac, ft) = val("HtFract").expect("checked");
        let x = positions.station(stations.len(), nst, frac, prev).map_err(|f| b.fault("HtFract", Some(ft), f))?;
        prev = Some(frac);
        let positive = |name: &str, adj: f64| -> Result<f64, BladeError> {
            let (x, tok) = val(name).expect("checked");
            geometry::positive(Value::field(name, x).times(adj)).map_err(|f| b.fault(name, Some(tok), f))
        };
        let (m, fa, ss) = (positive("TMassDen", adj_ma)?, positive("TwFAStif", adj_fa)?, positive("TwSSStif", adj_ss)?);
        for name in ["TwFAcgOf", "TwSScgOf"] {
            if let Some((x, tok)) = val(name) {
                super::not_modelled(&b, options, &mut notes, &mut refused, name, x, tok, "a tower's cg offsets are not modelled");
            }
        }
        let gj = val("TwGJStif").map(|(x, _)| x).filter(|&x| x > 0.0).unwrap_or(100.0 * fa.max(ss));
        stations.push(Station {
            x,
            props: SectionProps {
                mass: m,
                lag_stiffness: fa,
                flap_stiffness: ss,
                torsion_stiffness: gj,
                chordwise_inertia: val("TwFAIner").map(|(x, _)| x).filter(|&x| x > 0.0).unwrap_or(fa * STEEL.0 / STEEL.1),
                flapwise_inertia: val("TwSSIner").map(|(x, _)| x).filter(|&x| x > 0.0).unwrap_or(ss * STEEL.0 / STEEL.1),
                ..SectionProps::default()
            },
        });
    }
    if col("TwGJStif").is_none() || col("TwFAIner").is_none() {
        notes.push(ReadNote::Assumed(format!(
            "ElastoDyn towers do not twist and have no rotary inertia: GJ = 100·max(TwFAStif, TwSSStif), so torsion modes are placeholders, and the rotary inertias a steel tube's with each station's EI, ρI = EI·ρ/E (ρ = {} kg/m³, E = {:e} Pa)",
            STEEL.0, STEEL.1
        )));
    }
    refusals(refused)?;
    Ok(BladeInput {
        blade: tower(height, base, stations, top, damping),
        format: BladeFormat::ElastoDyn,
        notes,
        root_conditions: Some(clamped_base("an ElastoDyn tower")),
        sources: vec![path.to_path_buf(), tpath],
    })
}

/// The top body as pyBmodes 1.19.1 builds it from an ElastoDyn deck for
/// its tower ([`ReadOptions::bmodes_compat`]; docs/elastodyn.md,
/// "pyBmodes' reading"). The lumping: the nacelle with ½NacYIner,
/// ½NacYIner, NacYIner about its centre (NacYIner taken as its own), the
/// hub with HubIner about the tower-top x axis and ½HubIner about y and z,
/// the blades as one point mass at the apex (their `BMassDen·AdjBlMs`, no
/// inertia, no tip masses), no yaw bearing; its mass m, the height d of its
/// centre, and its inertia tensor I about the tower top, Σ (I_body +
/// m_i(|r_i|² E − r_i r_iᵀ)). The terms pyBmodes' tower element then takes
/// (measured on the NREL 5MW deck) are those of a rigid body with its
/// centre d off the axis side-side, I_xx turning with the fore-aft slope,
/// I_yy with the side-side slope (to which the offset adds m d² again),
/// I_zz with the twist, I_zx coupling the fore-aft slope with the twist
/// (the sign with which the modes are pyBmodes' converged tower's to 5e-7;
/// the other sign moves FA2 by 5.7e-5), in the mass matrix only.
#[allow(clippy::too_many_arguments)]
fn pybmodes_top(
    nac: f64,
    nac_cm: V3,
    nac_yiner: f64,
    hub: f64,
    hub_at: V3,
    hub_iner: f64,
    blades: f64,
    apex: V3,
    notes: &mut Vec<ReadNote>,
) -> TipMass {
    let diag = |a: f64, b: f64, c: f64| [[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]];
    let parts = [
        (nac, nac_cm, diag(0.5 * nac_yiner, 0.5 * nac_yiner, nac_yiner)),
        (hub, hub_at, diag(hub_iner, 0.5 * hub_iner, 0.5 * hub_iner)),
        (blades, apex, [[0.0; 3]; 3]),
    ];
    let m: f64 = parts.iter().map(|p| p.0).sum();
    let d = parts.iter().map(|p| p.0 * p.1[2]).sum::<f64>() / m.max(f64::MIN_POSITIVE);
    let mut j = [[0.0; 3]; 3];
    for (mi, r, own) in &parts {
        add(&mut j, own, 1.0);
        add(&mut j, &point(*mi, *r), 1.0);
    }
    let (ixx, iyy, izz, izx) = (j[0][0], j[1][1], j[2][2], j[2][0]);
    notes.push(ReadNote::Assumed(format!(
        "the tower's top body as pyBmodes builds it from the deck (as asked): {m:.6e} kg (nacelle {nac:e}, hub {hub:e}, blades {blades:.6e} as a point at the apex; no yaw bearing, tip masses or rotor inertia), its centre's height {d:.6} m above the tower top taken as a side-side offset, inertias about the tower top {ixx:.6e} (x, turning with the fore-aft slope), {iyy:.6e} (y, with the side-side slope), {izz:.6e} (yaw), product {izx:.6e} kg m², in the mass matrix only"
    )));
    TipMass {
        mass: m,
        cm_offset: 0.0,
        cm_flap_offset: d,
        cm_axial: 0.0,
        pitch_inertia: izz,
        flap_inertia: iyy,
        lag_inertia: ixx,
        products: [0.0, izx, 0.0],
        inertia_only: true,
    }
}

/// A blade's mass, and its first and second moments about the rotor apex
/// (radius r = hub radius + x), its tip mass at the tip included: the
/// stations' mass exactly as the model interpolates it (linear).
fn blade_moments(blade: &Blade) -> (f64, f64, f64) {
    let e = blade.hub_radius;
    let (mut m, mut s1, mut s2) = (0.0, 0.0, 0.0);
    if let Sections::Tabulated(st) = &blade.sections {
        for w in st.windows(2) {
            let (x0, x1, m0, m1) = (w[0].x, w[1].x, w[0].props.mass, w[1].props.mass);
            // ∫ (m0 + (m1 − m0) t) r^k dx over the interval, Gauss–Legendre
            // (3 points: exact for the cubic integrands).
            for (g, wt) in [(-0.774_596_669_241_483_4, 5.0 / 9.0), (0.0, 8.0 / 9.0), (0.774_596_669_241_483_4, 5.0 / 9.0)] {
                let t = 0.5 * (1.0 + g);
                let (mass, r, dx) = (m0 + (m1 - m0) * t, e + x0 + (x1 - x0) * t, 0.5 * (x1 - x0) * wt);
                m += mass * dx;
                s1 += mass * r * dx;
                s2 += mass * r * r * dx;
            }
        }
    }
    let (tm, r) = (blade.tip_mass.mass, e + blade.length);
    (m + tm, s1 + tm * r, s2 + tm * r * r)
}
