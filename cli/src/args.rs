//! The command line's arguments (clap derive): the subcommands and the
//! options shared by every command that solves a problem.

use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

#[derive(Debug, Parser)]
#[command(name = "auxblade", version, about = "Rotor-blade dynamics with auxiliary conditions imposed by Lagrange multipliers")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Check `.aux` files and print each lowered condition and load.
    #[command(after_help = "Example:\n  auxblade check examples/constraints/delta3_hinge.aux")]
    Check {
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Blade for evaluating blade symbols (default: the paper's blade).
        #[arg(long)]
        blade: Option<PathBuf>,
        /// Go on without a blade-file field that is not modelled (see `modes --ignore`).
        #[arg(long, value_name = "FIELD")]
        ignore: Vec<String>,
        /// Read a BModes file (and an ElastoDyn tower's top body) as BModes and pyBmodes do (see `modes --bmodes-compat`).
        #[arg(long)]
        bmodes_compat: bool,
        /// The component of a WindIO or ElastoDyn file (see `modes --component`).
        #[arg(long, value_enum)]
        component: Option<ComponentArg>,
    },
    /// Write a BModes, ElastoDyn, WindIO or BeamDyn blade or tower as an
    /// auxblade TOML file with comments, and the root conditions it implies
    /// as an `.aux` file.
    #[command(after_help = "Example:\n  auxblade convert tests/data/nrel5mw/01_nrel5mw_land_blade.bmi --out nrel5mw.toml")]
    Convert {
        /// The blade file (BModes `.bmi`, ElastoDyn main `.dat`, WindIO yaml,
        /// BeamDyn primary `.dat` or TOML).
        file: PathBuf,
        /// The TOML blade file to write.
        #[arg(long)]
        out: PathBuf,
        /// The `.aux` file of root conditions (default: next to --out, with
        /// the extension `.aux`).
        #[arg(long)]
        aux: Option<PathBuf>,
        /// Go on without a field that is not modelled (see `modes --ignore`).
        #[arg(long, value_name = "FIELD")]
        ignore: Vec<String>,
        /// Read a BModes file (and an ElastoDyn tower's top body) as BModes and pyBmodes do (see `modes --bmodes-compat`).
        #[arg(long)]
        bmodes_compat: bool,
        /// The component of a WindIO or ElastoDyn file (see `modes --component`).
        #[arg(long, value_enum)]
        component: Option<ComponentArg>,
    },
    /// Print the Rust code `constraint!` would emit for a file.
    #[command(after_help = "Example:\n  auxblade codegen examples/constraints/articulated.aux > articulated.rs")]
    Codegen {
        /// The `.aux` file.
        file: PathBuf,
    },
    /// Complex eigenvalues of the constrained blade, tower or rotor.
    #[command(
        after_help = "Examples:\n  auxblade modes --aux examples/constraints/delta3_hinge.aux --set d3=45\n  auxblade modes --aux examples/constraints/table1.aux --blade examples/blades/paper_0rpm.toml --set c_theta=100 --format json"
    )]
    Modes {
        #[command(flatten)]
        problem: ProblemArgs,
        /// How many modes to print (default: all; at least 1).
        #[arg(long, value_parser = at_least(1))]
        count: Option<usize>,
        /// Output format: a table for people, JSON or CSV for programs.
        #[arg(long, value_enum, default_value_t = Format::Table)]
        format: Format,
        /// Coordinates per series (lag, flap and torsion alike, 1..=120), or
        /// `auto`: grow the series until each of the first --count modes has
        /// an error estimate below --tol (needs --count: a series' top modes
        /// never converge). Default: the blade file's counts.
        #[arg(long, value_parser = parse_coordinates)]
        coordinates: Option<CoordinatesArg>,
        /// The relative error `--coordinates auto` aims for (default 1e-4).
        #[arg(long, value_parser = positive_f64)]
        tol: Option<f64>,
    },
    /// ElastoDyn's blade mode shapes: BldFl1Sh, BldFl2Sh and BldEdgSh,
    /// fitted to the first two flap modes and the first edge mode of the
    /// blade as ElastoDyn expects them (no twist, no offsets, no precone).
    #[command(
        after_help = "Examples:\n  auxblade elastodyn --blade tests/data/nrel5mw/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat\n  auxblade elastodyn --blade tests/data/nrel5mw/01_nrel5mw_land_blade.bmi --coordinates auto --format json"
    )]
    Elastodyn {
        #[command(flatten)]
        problem: ProblemArgs,
        /// Output format: the table and the ElastoDyn file's lines, or JSON.
        #[arg(long, default_value = "table", value_parser = table_or_json)]
        format: Format,
        /// Coordinates per series (1..=120), or `auto`: grow the series until
        /// the lowest modes have error estimates below --tol. Default: the
        /// blade file's counts.
        #[arg(long, value_parser = parse_coordinates)]
        coordinates: Option<CoordinatesArg>,
        /// The relative error of `--coordinates auto` (default 1e-4).
        #[arg(long, value_parser = positive_f64, requires = "coordinates")]
        tol: Option<f64>,
        /// Check an ElastoDyn blade file's shapes: for each, the RMS of its
        /// polynomial against the computed mode and the frequency it implies.
        #[arg(long, value_name = "FILE.dat")]
        check: Option<PathBuf>,
        /// Rewrite the shapes' coefficient lines of this ElastoDyn blade
        /// file with the fitted ones, every other byte kept (atomically).
        #[arg(long, value_name = "FILE.dat")]
        patch: Option<PathBuf>,
    },
    /// Solve over a grid of up to three varied parameters or the rotor
    /// speed (a Campbell diagram), with mode tracking.
    #[command(
        after_help = "Examples:\n  auxblade sweep --aux examples/constraints/delta3_hinge.aux --vary d3=lin:0:80:81 --out d3.csv --plot d3.svg\n  auxblade sweep --aux examples/constraints/delta3_hinge.aux --vary rotor_speed_rpm=lin:0:400:41 --plot campbell.svg\n  auxblade modes --blade turbine.yaml --component tower --count 4 --format json > tower.json\n  auxblade sweep --blade turbine.yaml --vary rotor_speed_rpm=lin:0:7.55:16 --plot campbell.svg --levels tower.json"
    )]
    Sweep {
        #[command(flatten)]
        problem: ProblemArgs,
        /// NAME=SPEC, SPEC = lin:A:B:N, log:A:B:N or list:a,b,c (units deg,
        /// rad, rpm); NAME a declared parameter or `rotor_speed_rpm`.
        #[arg(long, value_name = "NAME=SPEC", required = true)]
        vary: Vec<String>,
        /// Output format: `csv` or `json`.
        #[arg(long, default_value = "csv", value_parser = data_format)]
        format: Format,
        /// Write to this file instead of stdout (CSV is streamed as points
        /// are solved; JSON is written atomically at the end).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Also draw frequency (and damping) against the first varied name.
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Draw the modes of FILE, the JSON of `auxblade modes --format json`
        /// (a tower's, say), as horizontal lines on the --plot: the tower on a
        /// blade's Campbell diagram.
        #[arg(long, value_name = "FILE", requires = "plot")]
        levels: Option<PathBuf>,
        /// Skip mode tracking (eigenvalues only; the track column stays empty).
        #[arg(long)]
        no_track: bool,
        /// Worker threads (default: one per core; never more than points).
        #[arg(long, value_parser = at_least(1))]
        threads: Option<usize>,
        /// Keep the lowest N modes per point (at least 1; default 12).
        #[arg(long, value_parser = at_least(1))]
        count: Option<usize>,
        /// Solve shard I of N (I from 0): the block I of the first --vary
        /// axis split into N, all of the others. Needs --out FILE; writes
        /// FILE.json beside it for `auxblade merge` (docs/scaling.md).
        #[arg(long, value_name = "I/N", value_parser = values::parse_shard)]
        shard: Option<(usize, usize)>,
        /// Coordinates per series (1..=120), or `auto`: grow the series
        /// until the kept modes have error estimates below --tol at the
        /// grid's corners and centre. Default: the blade file's counts; the
        /// estimate at those points is reported either way.
        #[arg(long, value_parser = parse_coordinates)]
        coordinates: Option<CoordinatesArg>,
        /// The relative error of `--coordinates auto` (default 1e-4).
        #[arg(long, value_parser = positive_f64)]
        tol: Option<f64>,
    },
    /// Check and concatenate the CSV shards of `sweep --shard I/N` into one
    /// CSV in grid order, with track ids unique across shards.
    #[command(
        after_help = "Example:\n  for i in 0 1 2 3; do auxblade sweep --aux a.aux --vary k=lin:0:1e5:40 --vary d3=lin:0:60:61 --shard $i/4 --out shard$i.csv; done\n  auxblade merge shard*.csv --out all.csv"
    )]
    Merge {
        /// The shard files (each with its sidecar FILE.json).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Write to this file instead of stdout.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Reproduce the paper's Sec. IV (Table 1, Figs. 2-4, a Campbell diagram)
    /// into a directory: Markdown, CSV, SVG and PNG, and a report of the errors.
    #[command(after_help = "Example:\n  auxblade paper --out paper-report")]
    Paper {
        /// Directory to write the report into (created if missing).
        #[arg(long)]
        out: PathBuf,
    },
    /// Start a project: write a commented blade file and a cantilever `.aux`
    /// into DIR (existing files are never overwritten).
    #[command(after_help = "Example:\n  auxblade init myblade && auxblade modes --blade myblade/blade.toml --aux myblade/root.aux")]
    Init {
        /// Directory to create the files in (created if missing).
        dir: PathBuf,
    },
    /// Mode shape and moment distributions of one mode along the span.
    #[command(after_help = "Example:\n  auxblade shapes --aux examples/constraints/delta3_hinge.aux --mode 4 --plot mode4.svg")]
    Shapes {
        #[command(flatten)]
        problem: ProblemArgs,
        /// Mode index as printed by `modes` (1-based).
        #[arg(long, value_parser = at_least(1))]
        mode: usize,
        /// Stations along the span, root and tip included (2 to 100001).
        #[arg(long, default_value_t = auxblade::modal::shapes::DEFAULT_POINTS, value_parser = between(2, auxblade::modal::shapes::MAX_POINTS))]
        points: usize,
        /// Output format: `csv` or `json`.
        #[arg(long, default_value = "csv", value_parser = data_format)]
        format: Format,
        /// How each complex field is written: real and imaginary parts
        /// (`v_re_m`, `v_im_m`, …) or amplitude and phase (`v_amp_m`,
        /// `v_phase_deg`, …). The motion is Re[(re + i·im)·e^(s t)]; the
        /// eigenvector is scaled so its largest generalized coordinate is real and 1.
        #[arg(long, value_enum, default_value_t = ComplexForm::ReIm)]
        complex: ComplexForm,
        /// How the shape is scaled: the eigenvector's largest generalized
        /// coordinate 1 (`coordinate`), the dominant family's displacement at
        /// the tip 1 (`tip`), its largest along the span 1 (`max`), or the
        /// modal mass 1 (`mass`). JSON gives the modal mass as scaled.
        #[arg(long, value_enum, default_value_t = NormalizeArg::Coordinate)]
        normalize: NormalizeArg,
        /// Also draw the shapes to this SVG (or PNG) file.
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Coordinates per series (1..=120), or `auto`: grow the series until
        /// modes 1 to --mode have error estimates below --tol (as `modes
        /// --coordinates auto --count K`). Default: the blade file's counts.
        #[arg(long, value_parser = parse_coordinates)]
        coordinates: Option<CoordinatesArg>,
        /// The relative error of `--coordinates auto` (default 1e-4).
        #[arg(long, value_parser = positive_f64, requires = "coordinates")]
        tol: Option<f64>,
    },
    /// Time response from consistent initial values (index-3
    /// generalized-α): probes, coordinates and reactions per step.
    #[command(
        after_help = "Examples:\n  auxblade simulate --aux examples/constraints/pitch_input.aux --t-end 0.5 --probe phi@x=L --probe M_x@x=0 --plot pitch.svg\n  auxblade simulate --aux examples/constraints/table1.aux --blade examples/blades/paper_0rpm.toml --set c_theta=100 --t-end 0.2 --initial mode=5,amplitude=0.01 --probe phi@x=L"
    )]
    Simulate {
        #[command(flatten)]
        problem: ProblemArgs,
        /// End time (s).
        #[arg(long, value_parser = positive_f64)]
        t_end: f64,
        /// Time step (s; default 1/50 of the shortest period of the lowest
        /// six modes). Shortened so that whole steps reach --t-end.
        #[arg(long, value_parser = positive_f64)]
        dt: Option<f64>,
        /// Numerical dissipation: the scheme's spectral radius at infinite
        /// frequency, 0..=1 (1: none, energy kept; below 1 damps the
        /// unresolved high modes and the multipliers' start-up ripple).
        #[arg(long, default_value_t = 0.9, value_parser = unit_interval)]
        rho_inf: f64,
        /// The forcing frequency `omega` (rad/s) for loads written in it.
        #[arg(long, value_parser = finite_f64)]
        omega: Option<f64>,
        /// Start from a mode: mode=K,amplitude=A (K as printed by `modes`,
        /// A its largest generalized coordinate at t = 0). Default: at rest.
        #[arg(long, value_name = "mode=K,amplitude=A")]
        initial: Option<String>,
        /// Start from q(0) (N values) or q(0) then q̇(0) (2N values) in a
        /// file; projected onto the conditions, the change reported.
        #[arg(long)]
        initial_file: Option<PathBuf>,
        /// A quantity to record: Q@x=X, e.g. `phi@x=L`, `M_eta@x=0`,
        /// `dot(w)@x=0.5*L`, `jump(w')@x=0.3*L`. Repeatable.
        #[arg(long, value_name = "Q@x=X")]
        probe: Vec<String>,
        /// Keep every N-th step (t = 0 and the end are always kept).
        #[arg(long, default_value_t = 1, value_parser = at_least(1))]
        every: usize,
        /// Output format: `csv` or `json`.
        #[arg(long, default_value = "csv", value_parser = data_format)]
        format: Format,
        /// Write to this file (atomically) instead of stdout.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Draw the probes against time (SVG, or PNG by extension).
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Coordinates per series (1..=120), or `auto`: grow the series until
        /// every mode up to 1.5 times the highest frequency of the run (the
        /// forcing, the started mode, else the sixth mode) has an error
        /// estimate below --tol. Default: the blade file's counts, with a
        /// warning when that band is not resolved.
        #[arg(long, value_parser = parse_coordinates)]
        coordinates: Option<CoordinatesArg>,
        /// The relative error the band's modes must meet (default 1e-4).
        #[arg(long, value_parser = positive_f64)]
        tol: Option<f64>,
    },
    /// Steady harmonic response: frequency response functions over
    /// --omega, the static response (`--omega list:0`), or the periodic
    /// response to loads periodic in Ωt, harmonic by harmonic.
    #[command(
        after_help = "Examples:\n  auxblade respond --aux examples/constraints/tip_force.aux --blade examples/blades/paper_0rpm.toml --omega log:1:300:400 --probe w@x=L --plot frf.svg\n  auxblade respond --aux examples/constraints/tip_force.aux --omega list:0 --probe w@x=L\n  auxblade respond --aux examples/constraints/one_p_load.aux --harmonics 1..4 --probe w@x=L --probe M_eta@x=0"
    )]
    Respond {
        #[command(flatten)]
        problem: ProblemArgs,
        /// Forcing frequencies (rad/s): lin:A:B:N, log:A:B:N or list:a,b,c;
        /// `list:0` is the static response.
        #[arg(long, value_name = "SPEC", conflicts_with = "harmonics")]
        omega: Option<String>,
        /// Harmonics of the rotor speed: K1..K2 or K1,K2,… (0 = the mean).
        #[arg(long, value_name = "K1..K2")]
        harmonics: Option<String>,
        /// A quantity to report: Q@x=X (see `simulate --probe`). Repeatable.
        #[arg(long, value_name = "Q@x=X")]
        probe: Vec<String>,
        /// Output format: `csv` or `json`.
        #[arg(long, default_value = "csv", value_parser = data_format)]
        format: Format,
        /// Write to this file (atomically) instead of stdout.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Bode plot of the probes, natural frequencies marked (SVG or PNG).
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Coordinates per series (1..=120), or `auto`: grow the series until
        /// every mode up to 1.5 times the highest frequency asked has an
        /// error estimate below --tol. Default: the blade file's counts, with
        /// a warning when that band is not resolved.
        #[arg(long, value_parser = parse_coordinates)]
        coordinates: Option<CoordinatesArg>,
        /// The relative error the band's modes must meet (default 1e-4).
        #[arg(long, value_parser = positive_f64)]
        tol: Option<f64>,
    },
}

fn unit_interval(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if (0.0..=1.0).contains(&v) => Ok(v),
        _ => Err(format!("`{s}`: give a number from 0 to 1")),
    }
}

fn finite_f64(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("`{s}`: give a finite number")),
    }
}

/// `--coordinates N` or `--coordinates auto`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CoordinatesArg {
    PerSeries(usize),
    Auto,
}

fn parse_coordinates(s: &str) -> Result<CoordinatesArg, String> {
    if s == "auto" {
        return Ok(CoordinatesArg::Auto);
    }
    let max = auxblade::model::blade::Coordinates::MAX_PER_SERIES;
    match s.parse::<usize>() {
        Ok(n) if (1..=max).contains(&n) => Ok(CoordinatesArg::PerSeries(n)),
        _ => Err(format!("`{s}`: give a count per series from 1 to {max}, or `auto`")),
    }
}

fn positive_f64(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("`{s}`: give a positive number, e.g. 1e-4")),
    }
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum NormalizeArg {
    Coordinate,
    Tip,
    Max,
    Mass,
}

impl From<NormalizeArg> for auxblade::modal::shapes::Normalize {
    fn from(n: NormalizeArg) -> Self {
        match n {
            NormalizeArg::Coordinate => Self::Coordinate,
            NormalizeArg::Tip => Self::Tip,
            NormalizeArg::Max => Self::Max,
            NormalizeArg::Mass => Self::Mass,
        }
    }
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ComplexForm {
    /// Real and imaginary parts.
    ReIm,
    /// Amplitude and phase (degrees).
    AmpPhase,
}

impl From<ComplexForm> for auxblade::modal::shapes::ShapeForm {
    fn from(c: ComplexForm) -> Self {
        match c {
            ComplexForm::ReIm => Self::ReIm,
            ComplexForm::AmpPhase => Self::AmpPhase,
        }
    }
}

#[derive(Debug, clap::Args)]
pub struct ProblemArgs {
    /// Blade file: auxblade TOML, BModes `.bmi`, ElastoDyn main `.dat`,
    /// WindIO yaml or BeamDyn primary `.dat`, told apart by content
    /// (default: the paper's sample blade).
    #[arg(long)]
    pub blade: Option<PathBuf>,
    /// Auxiliary conditions (`.aux`). May be left out when the blade file
    /// implies root conditions (BModes `hub_conn`, ElastoDyn's cantilever).
    #[arg(long)]
    pub aux: Option<PathBuf>,
    /// Go on without a blade-file field that is given but not modelled
    /// (e.g. `precone`, `FlStTunr`), with a warning. Repeatable.
    #[arg(long, value_name = "FIELD")]
    pub ignore: Vec<String>,
    /// Read and model a BModes file as BModes itself does, to reproduce an
    /// old deck's numbers: its tip mass with `cm_axial` as the transverse
    /// offset, `cm_loc` ignored, in the mass matrix only; a blade with a
    /// tension centre off its shear centre as BModes' linear beam (no T·e_A
    /// coupling); the rotary inertias interpolated as m·(I/m) between
    /// stations. An ElastoDyn tower's top body is then built as pyBmodes
    /// builds it (for its validator's figures). By default the fields are
    /// read as labelled and modelled in full.
    #[arg(long)]
    pub bmodes_compat: bool,
    /// The component to read from a file that holds several: a WindIO
    /// yaml's or an ElastoDyn main file's blade (the default) or tower.
    #[arg(long, value_enum)]
    pub component: Option<ComponentArg>,
    /// Bind a parameter: NAME=VALUE with an optional unit (`d3=45deg`).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Eigen method.
    #[arg(long, value_enum, default_value_t = MethodArg::Auto)]
    pub method: MethodArg,
    /// Replace conditions and loads that are nonlinear in field quantities
    /// by their linearization about the undeformed state (Q = 0). `modes`,
    /// `sweep`, `shapes` and `respond` need it for a nonlinear file;
    /// `simulate` solves nonlinear files as written without it.
    #[arg(long)]
    pub linearize: bool,
    /// Also list the roots that damped natural conditions add to Eq. (28)
    /// (kind `artefact`, not blade modes: docs/verification.md), and keep
    /// them in mode numbers, counts, tracks and plots.
    #[arg(long)]
    pub show_artefacts: bool,
}

/// The one data format of every command's output: `modes` writes all
/// three; the commands that write data files (`shapes`, `sweep`,
/// `simulate`, `respond`) take CSV or JSON.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Table,
    Json,
    Csv,
}

/// `--format` of a command that prints a table or JSON.
fn table_or_json(s: &str) -> Result<Format, String> {
    match s {
        "table" => Ok(Format::Table),
        "json" => Ok(Format::Json),
        _ => Err(format!("`{s}`: expected `table` or `json`")),
    }
}

/// `--format` of a command that writes a data file: `csv` or `json`.
fn data_format(s: &str) -> Result<Format, String> {
    match s {
        "csv" => Ok(Format::Csv),
        "json" => Ok(Format::Json),
        _ => Err(format!("`{s}`: a data file is `csv` or `json`")),
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ComponentArg {
    Blade,
    Tower,
}

impl From<ComponentArg> for auxblade::model::ComponentKind {
    fn from(c: ComponentArg) -> Self {
        match c {
            ComponentArg::Blade => auxblade::model::ComponentKind::Blade,
            ComponentArg::Tower => auxblade::model::ComponentKind::Tower,
        }
    }
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum MethodArg {
    /// Undamped: null space; damped: the reduction, else the pencil.
    Auto,
    /// The full pencil of Eq. (28) by QZ.
    Pencil,
    /// Null-space reduction (R2 = 0 only).
    NullSpace,
    /// Damped reduction to a standard problem of order 2(N − N_g).
    Reduced,
}

/// A whole-number option with a lower bound (`--count 0` is an error, not
/// an empty result).
fn at_least(min: usize) -> impl Fn(&str) -> Result<usize, String> + Clone + Send + Sync + 'static {
    move |s: &str| match s.trim().parse::<usize>() {
        Ok(n) if n >= min => Ok(n),
        Ok(n) => Err(format!("{n} is less than {min}")),
        Err(_) => Err(format!("`{s}` is not a whole number")),
    }
}

/// A whole number in `min..=max` (`--points 100000000` would exhaust
/// memory).
fn between(min: usize, max: usize) -> impl Fn(&str) -> Result<usize, String> + Clone + Send + Sync + 'static {
    move |s: &str| match at_least(min)(s)? {
        n if n <= max => Ok(n),
        n => Err(format!("{n} is more than {max}")),
    }
}

/// Value parsers whose errors name the option as the user wrote it.
///
/// `--initial mode=K,amplitude=A`, `--harmonics K1..K2`, `--shard I/N`,
/// `--vary NAME=SPEC`.
pub mod values {
    use crate::error::CliError;
    use crate::load::user;

    /// `--initial mode=K,amplitude=A`.
    pub fn parse_initial_mode(s: &str) -> Result<(usize, f64), CliError> {
        let bad = || {
            user(format!(
                "error: --initial {s}: expected mode=K,amplitude=A (K as printed by `modes`, A the largest generalized coordinate at t = 0)"
            ))
        };
        let mut k = None;
        let mut a = None;
        for part in s.split(',') {
            let (name, v) = part.split_once('=').ok_or_else(bad)?;
            match name.trim() {
                "mode" => k = Some(v.trim().parse::<usize>().map_err(|_| bad())?),
                "amplitude" => a = Some(v.trim().parse::<f64>().map_err(|_| bad())?),
                _ => return Err(bad()),
            }
        }
        match (k, a) {
            (Some(k), Some(a)) if k >= 1 && a.is_finite() => Ok((k, a)),
            (Some(k), None) if k >= 1 => Ok((k, auxblade::front::response::DEFAULT_AMPLITUDE)),
            _ => Err(bad()),
        }
    }

    /// Parse `A..B` or a list `a,b,c` of harmonic numbers.
    pub fn parse_harmonics(s: &str) -> Result<Vec<usize>, CliError> {
        let bad = || user(format!("error: --harmonics {s}: expected K1..K2 or a list K1,K2,… of whole numbers ≥ 0 (at most 256)"));
        let ks: Vec<usize> = if let Some((a, b)) = s.split_once("..") {
            let (a, b) = (a.trim().parse::<usize>().map_err(|_| bad())?, b.trim().parse::<usize>().map_err(|_| bad())?);
            if b < a {
                return Err(bad());
            }
            (a..=b).collect()
        } else {
            s.split(',').map(|k| k.trim().parse::<usize>().map_err(|_| bad())).collect::<Result<_, _>>()?
        };
        if ks.is_empty() || ks.iter().any(|&k| k > 256) {
            return Err(bad());
        }
        Ok(ks)
    }

    /// `--omega SPEC`: lin:A:B:N, log:A:B:N or list:a,b,c, in rad/s, each ≥ 0.
    pub fn parse_omega(text: &str) -> Result<Vec<f64>, CliError> {
        let form = || user(format!("error: --omega {text}: expected lin:A:B:N, log:A:B:N or list:a,b,c, in rad/s"));
        if ["deg", "rad", "rpm"].iter().any(|u| text.contains(u)) {
            return Err(user(format!("error: --omega {text}: forcing frequencies are in rad/s, written without a unit")));
        }
        if !text.contains(':') {
            return Err(form());
        }
        let (_, spec) = auxblade::sweep::grid::parse_vary(&format!("omega={text}")).map_err(|_| form())?;
        let omegas = spec.values();
        if omegas.iter().any(|&w| w < 0.0) {
            return Err(user(format!("error: --omega {text}: forcing frequencies must be ≥ 0 rad/s")));
        }
        Ok(omegas)
    }

    /// `--shard I/N`, I counted from 0.
    pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
        let (i, n) = s.split_once('/').ok_or_else(|| format!("`{s}`: expected I/N, e.g. 0/4 (I from 0 to N − 1)"))?;
        let i: usize = i.trim().parse().map_err(|_| format!("`{s}`: `{i}` is not a shard index (0 to N − 1)"))?;
        let n: usize = n.trim().parse().map_err(|_| format!("`{s}`: `{n}` is not a shard count"))?;
        if n == 0 || i >= n {
            return Err(format!("`{s}`: the index runs from 0 to N − 1 = {}", n.saturating_sub(1)));
        }
        Ok((i, n))
    }

    /// The axes of `--vary` arguments, as the library's requests: each parsed
    /// here (the command line's syntax), and resolved against the conditions
    /// by the library ([`auxblade::front::SweepRequest::prepare`]). A bare
    /// value is in the parameter's declared unit; the units written are
    /// recorded for the library's checks.
    pub fn parse_axes(vary: &[String]) -> Result<Vec<auxblade::front::AxisRequest>, CliError> {
        vary.iter()
            .map(|v| {
                let (name, spec) = auxblade::sweep::parse_vary(v).map_err(|e| user(format!("error: --vary {e}")))?;
                let text = v.split_once('=').map_or("", |(_, s)| s);
                let values_text: Vec<&str> = text.split_once(':').map_or("", |(_, r)| r).split([':', ',']).map(str::trim).collect();
                let has = |u: &str| values_text.iter().any(|x| x.ends_with(u));
                let written = auxblade::sweep::Written { angle: has("deg") || has("rad"), degrees: has("deg"), rpm: has("rpm") };
                Ok(auxblade::front::AxisRequest { name, spec, written, text: v.clone() })
            })
            .collect()
    }
}
