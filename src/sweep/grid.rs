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
            Spec::Lin { a, b, n } => (0..*n).map(|i| if *n == 1 { *a } else { a + (b - a) * i as f64 / (*n - 1) as f64 }).collect(),
            Spec::Log { a, b, n } => {
                let (la, lb) = (a.ln(), b.ln());
                (0..*n).map(|i| if *n == 1 { *a } else { (la + (lb - la) * i as f64 / (*n - 1) as f64).exp() }).collect()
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
    /// Per-axis indices of point `p`.
    pub fn indices(&self, mut p: usize, out: &mut [usize]) {
        for (k, a) in self.axes.iter().enumerate().rev() {
            let n = a.values.len();
            out[k] = p % n;
            p /= n;
        }
    }
    /// The neighbour a point is tracked from: the previous point on the
    /// fastest axis, or the first point of the previous line.
    pub fn predecessor(&self, p: usize) -> Option<usize> {
        if p == 0 {
            return None;
        }
        let last = self.axes.last().map(|a| a.values.len()).unwrap_or(1);
        Some(if !p.is_multiple_of(last) { p - 1 } else { p - last })
    }
}
