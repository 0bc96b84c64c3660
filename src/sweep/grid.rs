//! The grid of a sweep: axis specifications (`lin:A:B:N`, `log:A:B:N`,
//! `list:a,b,c`) with their units, what each axis varies (a parameter or
//! the rotor speed), and the row-major point order with each point's
//! tracking predecessor.

/// A grid axis specification: `lin:A:B:N`, `log:A:B:N` or `list:a,b,c`.
#[derive(Debug, Clone, PartialEq)]
pub enum Spec {
    Lin { a: f64, b: f64, n: usize },
    Log { a: f64, b: f64, n: usize },
    List(Vec<f64>),
}

impl Spec {
    pub fn values(&self) -> Vec<f64> {
        match self {
            // The ends are the values given, bit for bit (a log grid's last
            // point read 999.9999999999998 for `log:1:1000:4`).
            Spec::Lin { a, b, n } => (0..*n)
                .map(|i| match i {
                    0 => *a,
                    _ if i + 1 == *n => *b,
                    _ => a + (b - a) * i as f64 / (*n - 1) as f64,
                })
                .collect(),
            Spec::Log { a, b, n } => {
                let (la, lb) = (a.ln(), b.ln());
                (0..*n)
                    .map(|i| match i {
                        0 => *a,
                        _ if i + 1 == *n => *b,
                        _ => (la + (lb - la) * i as f64 / (*n - 1) as f64).exp(),
                    })
                    .collect()
            }
            Spec::List(v) => v.clone(),
        }
    }
    pub fn is_log(&self) -> bool {
        matches!(self, Spec::Log { .. })
    }
}

/// Errors in sweep specifications.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpecError {
    #[error("`{0}`: expected NAME=SPEC with SPEC lin:A:B:N, log:A:B:N or list:a,b,c")]
    Form(String),
    #[error("`{spec}`: `{value}` is not a number (units: deg, rad, rpm)")]
    Number { spec: String, value: String },
    #[error("`{0}`: the point count N must be a whole number of at least 1")]
    Count(String),
    #[error("`{spec}`: more than {max} points on one axis")]
    TooMany { spec: String, max: usize },
    #[error("`{0}`: log bounds must be positive")]
    LogBounds(String),
    #[error("`{0}`: values must be finite")]
    NonFinite(String),
}

/// A number with an optional unit: `45deg`, `1e5`, `300rpm`, `0.5rad`.
/// Degrees become radians; `rpm` is accepted on rotor speeds (no change).
pub fn parse_value(s: &str) -> Option<f64> {
    let s = s.trim();
    let (num, factor) = if let Some(n) = s.strip_suffix("deg") {
        (n, std::f64::consts::PI / 180.0)
    } else if let Some(n) = s.strip_suffix("rad") {
        (n, 1.0)
    } else if let Some(n) = s.strip_suffix("rpm") {
        (n, 1.0)
    } else {
        (s, 1.0)
    };
    num.trim().parse::<f64>().ok().map(|v| v * factor)
}

/// The most points one axis takes (its values are held in memory).
pub const MAX_AXIS: usize = 10_000_000;

/// A point count: a whole number ≥ 1, written as an integer (`81`) or in
/// exponent form with an integer value (`1e3`).
fn parse_count(s: &str) -> Option<usize> {
    let s = s.trim();
    if let Ok(n) = s.parse::<u64>() {
        return (n >= 1).then(|| usize::try_from(n).unwrap_or(usize::MAX));
    }
    let v = s.parse::<f64>().ok()?;
    (v.is_finite() && v >= 1.0 && v.fract() == 0.0).then_some(if v >= usize::MAX as f64 { usize::MAX } else { v as usize })
}

/// Parse `NAME=SPEC`.
pub fn parse_vary(arg: &str) -> Result<(String, Spec), SpecError> {
    let (name, spec) = arg.split_once('=').ok_or_else(|| SpecError::Form(arg.into()))?;
    let (kind, rest) = spec.split_once(':').ok_or_else(|| SpecError::Form(arg.into()))?;
    let num = |v: &str| parse_value(v).ok_or_else(|| SpecError::Number { spec: arg.into(), value: v.into() });
    let spec = match kind {
        "lin" | "log" => {
            let parts: Vec<&str> = rest.split(':').collect();
            if parts.len() != 3 {
                return Err(SpecError::Form(arg.into()));
            }
            let (a, b) = (num(parts[0])?, num(parts[1])?);
            let n = parse_count(parts[2]).ok_or_else(|| SpecError::Count(arg.into()))?;
            if n > MAX_AXIS {
                return Err(SpecError::TooMany { spec: arg.into(), max: MAX_AXIS });
            }
            if !a.is_finite() || !b.is_finite() {
                return Err(SpecError::NonFinite(arg.into()));
            }
            if kind == "log" {
                if a <= 0.0 || b <= 0.0 {
                    return Err(SpecError::LogBounds(arg.into()));
                }
                Spec::Log { a, b, n }
            } else {
                Spec::Lin { a, b, n }
            }
        }
        "list" => {
            let v = rest.split(',').map(num).collect::<Result<Vec<_>, _>>()?;
            if v.is_empty() {
                return Err(SpecError::Count(arg.into()));
            }
            if v.iter().any(|x| !x.is_finite()) {
                return Err(SpecError::NonFinite(arg.into()));
            }
            Spec::List(v)
        }
        _ => return Err(SpecError::Form(arg.into())),
    };
    Ok((name.trim().to_string(), spec))
}

/// What an axis varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// A declared parameter, by index.
    Param(usize),
    /// The rotor speed in rpm (a Campbell diagram).
    RotorSpeedRpm,
}

/// The unit an axis was given in and is shown in. Values are always held
/// in SI (radians for angles, rpm for rotor speeds).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AxisUnit {
    /// No unit written: SI as the parameter is declared.
    #[default]
    Si,
    /// Degrees (`45deg`): shown in degrees, held in radians.
    Degrees,
    /// Revolutions per minute (the rotor speed).
    Rpm,
}

impl AxisUnit {
    /// The unit of `spec` (the text after `NAME=`) for `target`: rpm for a
    /// rotor speed, degrees when any of its values is written in `deg`.
    pub fn of(spec: &str, target: Target) -> AxisUnit {
        if target == Target::RotorSpeedRpm {
            AxisUnit::Rpm
        } else if spec.split([':', ',']).any(|v| v.trim().ends_with("deg")) {
            AxisUnit::Degrees
        } else {
            AxisUnit::Si
        }
    }

    /// A held (SI) value in this unit. Degrees are rounded to 12 significant
    /// digits, which undoes the radian round trip (`30deg` shows as 30, not
    /// 29.999999999999996) and is far below any angle a user gives.
    pub fn show(self, v: f64) -> f64 {
        match self {
            AxisUnit::Degrees => {
                let d = v.to_degrees();
                if d == 0.0 || !d.is_finite() {
                    return d;
                }
                let scale = 10f64.powi(11 - d.abs().log10().floor() as i32);
                let r = (d * scale).round() / scale;
                if r.is_finite() {
                    r
                } else {
                    d
                }
            }
            AxisUnit::Si | AxisUnit::Rpm => v,
        }
    }

    /// The unit's symbol, `None` for [`AxisUnit::Si`].
    pub fn symbol(self) -> Option<&'static str> {
        match self {
            AxisUnit::Si => None,
            AxisUnit::Degrees => Some("deg"),
            AxisUnit::Rpm => Some("rpm"),
        }
    }
}

/// One axis of the grid.
#[derive(Debug, Clone)]
pub struct Axis {
    pub name: String,
    pub target: Target,
    pub spec: Spec,
    /// The grid values, in SI.
    pub values: Vec<f64>,
    /// The unit the axis was given in, for labels.
    pub unit: AxisUnit,
}

/// A grid of up to three axes; point index = row-major, last axis fastest.
#[derive(Debug, Clone)]
pub struct Grid {
    pub axes: Vec<Axis>,
}

impl Grid {
    pub fn len(&self) -> usize {
        // Saturating: three huge axes must not wrap around to a small count.
        self.axes.iter().fold(1usize, |n, a| n.saturating_mul(a.values.len()))
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// `point 3 (d3 = 90 deg, k = 1e4)`: point `p` (numbered as the
    /// table's `point` column) and its axis values, in the units the axes
    /// were given in, to 12 significant digits (90 deg, not
    /// 90.00000000000001).
    pub fn point_label(&self, p: usize) -> String {
        let mut idx = vec![0usize; self.axes.len()];
        self.indices(p, &mut idx);
        let values: Vec<String> = self
            .axes
            .iter()
            .zip(&idx)
            .map(|(a, &i)| {
                let v: f64 = format!("{:.11e}", a.unit.show(a.values[i])).parse().unwrap_or(f64::NAN);
                match a.unit {
                    AxisUnit::Degrees => format!("{} = {v} deg", a.name),
                    AxisUnit::Rpm => format!("{} = {v} rpm", a.name),
                    AxisUnit::Si => format!("{} = {v}", a.name),
                }
            })
            .collect();
        format!("point {p} ({})", values.join(", "))
    }

    /// Per-axis indices of point `p`.
    pub fn indices(&self, mut p: usize, out: &mut [usize]) {
        for (k, a) in self.axes.iter().enumerate().rev() {
            let n = a.values.len();
            out[k] = p % n;
            p /= n;
        }
    }
    /// Points per value of the first axis: the step back from a point to
    /// the previous value of the first axis at the same values of the
    /// others (1 for one axis).
    pub fn first_axis_stride(&self) -> usize {
        self.axes.iter().skip(1).map(|a| a.values.len().max(1)).product()
    }

    /// The neighbour a point is tracked from, `stride` the step back along
    /// the first axis ([`Self::first_axis_stride`]; 1 tracks in point
    /// order): the point `stride` back, at the same values of the other
    /// axes, so that a mode is followed along the first axis within each
    /// value of the others; on the first axis's first value, the previous
    /// point, so that a mode keeps one id across the others' values.
    pub fn predecessor(&self, p: usize, stride: usize) -> Option<usize> {
        match p {
            0 => None,
            p if p >= stride => Some(p - stride),
            p => Some(p - 1),
        }
    }
}

/// The largest grid one run takes (the values of every axis are held in
/// memory, and the point index must fit); larger grids are sharded.
pub const MAX_POINTS: usize = 1_000_000_000;

/// Modes kept per point when a sweep is not given a count (the paper
/// blade's 5-per-series problem has exactly 12): a real blade's 57 modes
/// at 20 per series reach its placeholder torsion at 1e6 Hz, and a plot of
/// them all showed the modes of interest flat at the bottom.
pub const DEFAULT_COUNT: usize = 12;

/// The most axes one grid takes (its point order, tracking and shards work
/// for any count; the limit keeps a typo from asking for a 10-D grid).
pub const MAX_AXES: usize = 6;

/// Why an axis could not be set up against a condition set.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AxisError {
    /// The name is neither a parameter of the set nor `rotor_speed_rpm`.
    #[error("`{name}` is neither a parameter of {set} nor `rotor_speed_rpm`{}", suggestion.as_ref().map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default())]
    Unknown { name: String, set: String, suggestion: Option<String> },
    /// A rotor speed below 0 rpm.
    #[error("rotor speeds must be ≥ 0 rpm")]
    NegativeRpm,
    /// `rpm` written on a parameter.
    #[error("`{0}` takes no rpm (only `rotor_speed_rpm` does)")]
    RpmOnParam(String),
    /// An angle unit written on the rotor speed or on a parameter declared
    /// without a unit.
    #[error("{}, so its values take no angle unit", if *rotor { "the rotor speed takes rpm".to_string() } else { format!("`{name}` is declared without a unit") })]
    AngleOnUnitless { name: String, rotor: bool },
    /// An axis with no values, or a value that is not finite.
    #[error("`{0}`: an axis needs at least one value, all finite")]
    Values(String),
}

/// How the values of an axis were written: bare (in the parameter's
/// declared unit), or with a unit on at least one value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Written {
    /// Some value carries `deg` or `rad` (already converted to radians).
    pub angle: bool,
    /// Some value carries `deg`: the axis is shown in degrees.
    pub degrees: bool,
    /// Some value carries `rpm`.
    pub rpm: bool,
}

impl Axis {
    /// The axis `name` of `set` over `spec`, resolved once for every front
    /// end (the command line's `--vary`, the Python `sweep`). A bare value
    /// is in the parameter's declared unit: degrees for `param d3 = 30
    /// deg`, converted here to the radians the grid holds; rpm for
    /// `rotor_speed_rpm`.
    pub fn resolve(set: &crate::ConstraintSet, name: &str, spec: Spec, written: Written) -> Result<Axis, AxisError> {
        let target = if name == "rotor_speed_rpm" {
            Target::RotorSpeedRpm
        } else {
            match set.param_index(name) {
                Some(i) => Target::Param(i),
                None => {
                    let names = set.params.iter().map(|q| q.name.as_str()).chain(["rotor_speed_rpm"]);
                    return Err(AxisError::Unknown {
                        name: name.into(),
                        set: set.name.clone(),
                        suggestion: auxblade_grammar::diag::did_you_mean(name, names).map(String::from),
                    });
                }
            }
        };
        let declared = match target {
            Target::Param(i) => set.params[i].unit,
            Target::RotorSpeedRpm => None,
        };
        if target != Target::RotorSpeedRpm && written.rpm {
            return Err(AxisError::RpmOnParam(name.into()));
        }
        if declared.is_none() && written.angle {
            return Err(AxisError::AngleOnUnitless { name: name.into(), rotor: target == Target::RotorSpeedRpm });
        }
        let mut spec = spec;
        let mut unit = match target {
            Target::RotorSpeedRpm => AxisUnit::Rpm,
            Target::Param(_) if written.degrees => AxisUnit::Degrees,
            Target::Param(_) => AxisUnit::Si,
        };
        if declared == Some(crate::constraints::Unit::Deg) && !written.angle {
            spec = match spec {
                Spec::Lin { a, b, n } => Spec::Lin { a: a.to_radians(), b: b.to_radians(), n },
                Spec::Log { a, b, n } => Spec::Log { a: a.to_radians(), b: b.to_radians(), n },
                Spec::List(v) => Spec::List(v.into_iter().map(f64::to_radians).collect()),
            };
            unit = AxisUnit::Degrees;
        }
        let values = spec.values();
        if values.is_empty() || values.iter().any(|v| !v.is_finite()) {
            return Err(AxisError::Values(name.into()));
        }
        if target == Target::RotorSpeedRpm && values.iter().any(|&x| x < 0.0) {
            return Err(AxisError::NegativeRpm);
        }
        Ok(Axis { name: name.into(), target, spec, values, unit })
    }

    /// The column (and JSON key) of this axis: its name, with `_deg` for an
    /// angle shown in degrees, whose values are then written in degrees
    /// (the rotor speed's name already carries its unit).
    pub fn column(&self) -> String {
        match self.unit {
            AxisUnit::Degrees => format!("{}_deg", self.name),
            AxisUnit::Si | AxisUnit::Rpm => self.name.clone(),
        }
    }
}

/// One shard of a grid ([`Grid::shard`]).
#[derive(Debug, Clone)]
pub struct Shard {
    /// The sub-grid: the outermost axis cut to this shard's block of
    /// values, the other axes whole.
    pub grid: Grid,
    /// The global index of the shard's first point: its local point p is
    /// point `first_point + p` of the whole grid.
    pub first_point: usize,
    /// The block of the outermost axis's values this shard holds.
    pub outer: std::ops::Range<usize>,
}

/// Why a grid cannot be split as asked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShardError {
    #[error("shard {index}/{count}: the index must be below the count, and the count at least 1")]
    Index { index: usize, count: usize },
    #[error("{count} shards of an outermost axis (`{axis}`) of {len} values: at most {len} shards, one value each")]
    TooMany { count: usize, axis: String, len: usize },
    #[error("a grid with no axes cannot be split")]
    NoAxes,
}

/// The block of `len` outer values that shard `index` of `count` holds:
/// contiguous, in order, sizes differing by at most one (the first
/// `len % count` shards one longer).
pub fn shard_range(len: usize, index: usize, count: usize) -> std::ops::Range<usize> {
    let (q, r) = (len / count, len % count);
    let start = index * q + index.min(r);
    start..start + q + usize::from(index < r)
}

/// [`shard_range`] after checking that `count` shards of an outermost axis
/// `axis` of `len` values exist: the one check behind `Grid::shard` and the
/// Python `auxblade.shard`.
pub fn checked_shard_range(len: usize, index: usize, count: usize, axis: &str) -> Result<std::ops::Range<usize>, ShardError> {
    if count == 0 || index >= count {
        return Err(ShardError::Index { index, count });
    }
    if count > len {
        return Err(ShardError::TooMany { count, axis: axis.into(), len });
    }
    Ok(shard_range(len, index, count))
}

impl Grid {
    /// Shard `index` of `count` (from 0): the grid split on its outermost
    /// (first, slowest) axis, so that every shard holds whole lines of the
    /// inner axes and its tracking along them is complete. Only the track
    /// links between the last line of one shard and the first of the next
    /// are cut; merging gives the later shard's tracks new ids.
    pub fn shard(&self, index: usize, count: usize) -> Result<Shard, ShardError> {
        let outer = self.axes.first().ok_or(ShardError::NoAxes)?;
        let range = checked_shard_range(outer.values.len(), index, count, &outer.name)?;
        let inner: usize = self.axes[1..].iter().map(|a| a.values.len()).product();
        let mut axes = self.axes.clone();
        axes[0].values = outer.values[range.clone()].to_vec();
        axes[0].spec = Spec::List(axes[0].values.clone());
        Ok(Shard { grid: Grid { axes }, first_point: range.start * inner, outer: range })
    }
}
