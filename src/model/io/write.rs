//! The TOML writer: a [`Blade`] as a commented auxblade TOML blade file
//! (docs/blade.md), what `auxblade convert` writes. Every number is written
//! as the shortest text that reads back as exactly that number, so reading
//! the file gives the same blade.

use crate::model::blade::*;

/// Shortest text that reads back as exactly `x`.
fn num(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains('e') || s.contains('.') {
        s
    } else {
        format!("{s}.0")
    }
}

/// `key = value   # what` for each entry that is nonzero (and `mass`
/// always): a body's fields.
fn write_entries(o: &mut String, entries: &[(&str, f64, &str)]) {
    use std::fmt::Write;
    for (k, v, what) in entries {
        if *v != 0.0 || *k == "mass" {
            let _ = writeln!(o, "{k} = {}   # {what}", num(*v));
        }
    }
}

/// `[structural_damping]` with its `(key, ratios, what)` lists, unless
/// there is none.
fn write_damping(o: &mut String, d: &StructuralDamping, header: &str, lists: [(&str, &[f64], &str); 2]) {
    use std::fmt::Write;
    if d.is_none() {
        return;
    }
    let _ = writeln!(o, "\n[structural_damping]   # {header}");
    for (k, z, what) in lists {
        let _ = writeln!(o, "{k} = [{}]{what}", z.iter().map(|&z| num(z)).collect::<Vec<_>>().join(", "));
    }
}

/// `[section]` or each `[[station]]`, its properties by `props`.
fn write_sections(o: &mut String, sections: &Sections, props: impl Fn(&mut String, &SectionProps)) {
    use std::fmt::Write;
    match sections {
        Sections::Uniform(p) => {
            let _ = writeln!(o, "\n[section]");
            props(o, p);
        }
        Sections::Tabulated(st) => {
            for s in st {
                let _ = writeln!(o, "\n[[station]]\nx = {}   # m", num(s.x));
                props(o, &s.props);
            }
        }
    }
}

/// The blade as a commented auxblade TOML file (what `auxblade convert`
/// writes); `source` names where it came from. Reading it back gives the
/// same [`Blade`] (tested).
pub fn to_toml(blade: &Blade, source: &str) -> String {
    if blade.kind == crate::model::ComponentKind::Tower {
        return tower_toml(blade, source);
    }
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
    if blade.bmodes_linear {
        let _ = writeln!(o, "bmodes_linear = true   # as BModes: no T·e_A coupling of the tension centre (docs/blade.md)");
    }
    if blade.inertia_per_mass {
        let _ =
            writeln!(o, "inertia_per_mass = true   # as BModes: rotary inertias interpolated as m·(I/m) between stations (docs/blade.md)");
    }
    let c = &blade.coordinates;
    let _ = writeln!(o, "\n[coordinates]   # per series; each mode's error estimate says whether they are enough");
    let _ = writeln!(o, "lag = {}\nflap = {}\ntorsion = {}\nroot_translation = {}", c.lag, c.flap, c.torsion, c.root_translation);
    let t = &blade.tip_mass;
    if t.mass != 0.0 || !t.is_point() {
        let _ = writeln!(o, "\n[tip_mass]   # the tip body at x = L (docs/blade.md, \"Point masses in rotation\")");
        write_entries(
            &mut o,
            &[
                ("mass", t.mass, "kg"),
                ("cm_offset", t.cm_offset, "m, its centre of mass ahead of the elastic axis along v (chordwise)"),
                ("cm_flap_offset", t.cm_flap_offset, "m, along w (flapwise)"),
                ("cm_axial", t.cm_axial, "m, beyond the tip along the blade axis"),
                ("pitch_inertia", t.pitch_inertia, "kg m^2 about x through its centre of mass"),
                ("flap_inertia", t.flap_inertia, "kg m^2 about v (turns with the flap slope)"),
                ("lag_inertia", t.lag_inertia, "kg m^2 about w (turns with the lag slope)"),
            ],
        );
        if t.inertia_only {
            let _ = writeln!(o, "inertia_only = true   # as BModes: in the mass matrix only, no centrifugal terms");
        }
    }
    let d = &blade.structural_damping;
    write_damping(
        &mut o,
        d,
        "ratios of critical of the blade's own cantilever modes (docs/blade.md, \"Structural damping\")",
        [("flap", &d.flap, "   # flap modes 1, 2, …"), ("edge", &d.edge, "   # edge modes 1, …")],
    );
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
            ("axial_stiffness", p.axial_stiffness, "N, EA at the tension centre: the blade stretches"),
        ] {
            if v != 0.0 {
                let _ = writeln!(o, "{k} = {}   # {unit}", num(v));
            }
        }
    };
    write_sections(&mut o, &blade.sections, write_props);
    o
}

/// A tower as the `[tower]` form of the TOML blade file (docs/blade.md,
/// "Towers"): v is fore-aft, w side-side.
fn tower_toml(t: &Blade, source: &str) -> String {
    use std::fmt::Write;
    let mut o = String::new();
    let _ = writeln!(o, "# auxblade tower file (SI units), converted from {source}");
    let _ = writeln!(o, "# Format: docs/blade.md, \"Towers\". x is measured from the flexible base; v is fore-aft, w side-side.");
    let _ = writeln!(o, "[tower]\nheight = {}         # the flexible length (m)", num(t.length));
    let _ = writeln!(o, "base_height = {}    # the rigid base below it (m)", num(t.hub_radius));
    if t.inertia_per_mass {
        let _ =
            writeln!(o, "inertia_per_mass = true   # as BModes: rotary inertias interpolated as m·(I/m) between stations (docs/blade.md)");
    }
    let c = &t.coordinates;
    let _ = writeln!(o, "\n[coordinates]   # per series; each mode's error estimate says whether they are enough");
    let _ = writeln!(o, "fore_aft = {}\nside_side = {}\ntorsion = {}\nbase_translation = {}", c.lag, c.flap, c.torsion, c.root_translation);
    let b = &t.tip_mass;
    if b.mass != 0.0 || !b.is_point() {
        let _ = writeln!(o, "\n[top_mass]   # the tower-top body at x = height (the rotor-nacelle assembly)");
        write_entries(
            &mut o,
            &[
                ("mass", b.mass, "kg"),
                ("cm_fore_aft", b.cm_offset, "m, its centre of mass fore-aft of the tower axis (along v)"),
                ("cm_side_side", b.cm_flap_offset, "m, side-side (along w)"),
                ("cm_axial", b.cm_axial, "m, above the tower top"),
                ("fore_aft_inertia", b.lag_inertia, "kg m^2, turning with the fore-aft slope v′"),
                ("side_side_inertia", b.flap_inertia, "kg m^2, turning with the side-side slope w′"),
                ("yaw_inertia", b.pitch_inertia, "kg m^2 about the tower axis"),
                ("fore_aft_side_side_product", b.products[0], "kg m^2, the cross term of v̇′ ẇ′ in the kinetic energy"),
                ("fore_aft_yaw_product", b.products[1], "kg m^2, of v̇′ φ̇"),
                ("side_side_yaw_product", b.products[2], "kg m^2, of ẇ′ φ̇"),
            ],
        );
        if b.inertia_only {
            let _ = writeln!(o, "inertia_only = true   # as BModes: in the mass matrix only");
        }
    }
    let d = &t.structural_damping;
    write_damping(
        &mut o,
        d,
        "ratios of critical of the tower's own cantilever modes",
        [("fore_aft", &d.edge, "   # fore-aft modes 1, 2, …"), ("side_side", &d.flap, "   # side-side modes 1, …")],
    );
    let write_props = |o: &mut String, p: &SectionProps| {
        let _ = writeln!(o, "fore_aft_stiffness = {}    # EI fore-aft, v'' (N m^2)", num(p.lag_stiffness));
        let _ = writeln!(o, "side_side_stiffness = {}   # EI side-side, w'' (N m^2)", num(p.flap_stiffness));
        let _ = writeln!(o, "torsion_stiffness = {}     # GJ (N m^2)", num(p.torsion_stiffness));
        let _ = writeln!(o, "mass = {}                  # kg/m", num(p.mass));
        let _ = writeln!(o, "fore_aft_inertia = {}      # rotary inertia turning with v' (kg m)", num(p.chordwise_inertia));
        let _ = writeln!(o, "side_side_inertia = {}     # rotary inertia turning with w' (kg m)", num(p.flapwise_inertia));
        if p.axial_stiffness != 0.0 {
            let _ = writeln!(o, "axial_stiffness = {}       # EA (N): the tower stretches", num(p.axial_stiffness));
        }
    };
    write_sections(&mut o, &t.sections, write_props);
    o
}
