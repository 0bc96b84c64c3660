//! The mode-shape lines of an ElastoDyn blade or tower file, read and
//! rewritten in place.
//!
//! ElastoDyn writes each coefficient on its own line, value first and the
//! name second: `   -3.3525490E-02   BldFl1Sh(2) - Flap mode 1, coeff of x^2`.
//! [`read`] finds the five lines `NAME(2)` … `NAME(6)` of each shape asked
//! for; [`patch`] replaces only the value token of those lines, keeping
//! every other byte of the file (its line endings, spacing and comments)
//! as it was.

use std::fmt;

/// A shape's coefficients as a file gives them, with the (1-based) line of
/// each.
#[derive(Debug, Clone, PartialEq)]
pub struct DeckShape {
    pub name: &'static str,
    pub coefficients: [f64; 5],
    pub lines: [usize; 5],
}

/// Why a file's mode-shape lines cannot be read or patched; `line` is
/// 1-based, 0 when the problem has no line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{message}", if *line > 0 { format!("line {line}: ") } else { String::new() })]
pub struct DeckError {
    pub line: usize,
    pub message: String,
}

/// `x` as ElastoDyn files write a coefficient: 8 significant digits and a
/// signed two-digit exponent (`-6.9507088E-02`).
pub fn fortran_e(x: f64) -> String {
    let t = format!("{x:.7E}");
    match t.split_once('E') {
        Some((m, e)) => {
            let e: i32 = e.parse().unwrap_or(0);
            format!("{m}E{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
        }
        None => t,
    }
}

/// The value token of a line whose second token is `NAME(k)`: (byte range
/// of the value, k), if it is one.
fn value_of(line: &str, name: &str) -> Option<(std::ops::Range<usize>, usize)> {
    let start = line.len() - line.trim_start().len();
    let rest = &line[start..];
    let end = start + rest.find(char::is_whitespace)?;
    let second = line[end..].trim_start();
    let tail = second.strip_prefix(name)?.strip_prefix('(')?;
    let close = tail.find(')')?;
    let k: usize = tail[..close].trim().parse().ok()?;
    Some((start..end, k))
}

/// The coefficients of each shape of `names` in `text` (module docs).
pub fn read(text: &str, names: &[&'static str]) -> Result<Vec<DeckShape>, DeckError> {
    names
        .iter()
        .map(|&name| {
            let mut found: [Option<(f64, usize)>; 5] = [None; 5];
            for (i, line) in text.lines().enumerate() {
                let Some((range, k)) = value_of(line, name) else { continue };
                if !(2..=6).contains(&k) {
                    return Err(DeckError {
                        line: i + 1,
                        message: format!("`{name}({k})`: ElastoDyn's shapes have the coefficients 2 to 6"),
                    });
                }
                let token = &line[range];
                let v: f64 = token
                    .parse()
                    .ok()
                    .filter(|v: &f64| v.is_finite())
                    .ok_or_else(|| DeckError { line: i + 1, message: format!("`{name}({k})`: `{token}` is not a finite number") })?;
                if let Some((_, first)) = found[k - 2] {
                    return Err(DeckError { line: i + 1, message: format!("`{name}({k})` is given twice (first on line {first})") });
                }
                found[k - 2] = Some((v, i + 1));
            }
            let mut shape = DeckShape { name, coefficients: [0.0; 5], lines: [0; 5] };
            for (k, f) in found.iter().enumerate() {
                let (v, line) =
                    f.ok_or_else(|| DeckError { line: 0, message: format!("no `{name}({})` line: the file gives no {name}", k + 2) })?;
                shape.coefficients[k] = v;
                shape.lines[k] = line;
            }
            Ok(shape)
        })
        .collect()
}

/// `text` with the coefficient lines of each `(name, c₂…c₆)` rewritten
/// (module docs); every shape must be in the file, each line once.
pub fn patch(text: &str, shapes: &[(&'static str, [f64; 5])]) -> Result<String, DeckError> {
    let names: Vec<&'static str> = shapes.iter().map(|s| s.0).collect();
    read(text, &names)?;
    let mut out = String::with_capacity(text.len() + 64);
    // `split_inclusive` keeps each line's own ending, so the bytes between
    // the value tokens are copied as they are.
    for line in text.split_inclusive('\n') {
        let body = line.trim_end_matches(['\n', '\r']);
        let hit = shapes.iter().find_map(|(name, c)| value_of(body, name).map(|(range, k)| (range, c[k - 2])));
        match hit {
            Some((range, v)) => {
                out.push_str(&line[..range.start]);
                out.push_str(&fortran_e(v));
                out.push_str(&line[range.end..]);
            }
            None => out.push_str(line),
        }
    }
    Ok(out)
}

impl fmt::Display for DeckShape {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:", self.name)?;
        for c in self.coefficients {
            write!(f, " {c}")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DECK: &str = "header\r\n     0.0622   BldFl1Sh(2) - Flap mode 1, coeff of x^2\r\n     1.7254   BldFl1Sh(3) -            , coeff of x^3\r\n    -3.2452   BldFl1Sh(4) -            , coeff of x^4\r\n     4.7131   BldFl1Sh(5) -            , coeff of x^5\r\n    -2.2555   BldFl1Sh(6) -            , coeff of x^6\r\ntail  BldFl1Sh is not a value line\r\n";

    #[test]
    fn lines_are_read_and_only_the_values_rewritten() {
        let got = read(DECK, &["BldFl1Sh"]).unwrap();
        assert_eq!(got[0].coefficients, [0.0622, 1.7254, -3.2452, 4.7131, -2.2555]);
        assert_eq!(got[0].lines, [2, 3, 4, 5, 6]);
        let c = [0.1, 0.2, 0.3, 0.4, 0.0];
        let p = patch(DECK, &[("BldFl1Sh", c)]).unwrap();
        assert_eq!(read(&p, &["BldFl1Sh"]).unwrap()[0].coefficients, c);
        // Every byte but the five values is kept (CRLF endings included).
        let strip = |s: &str| -> String { s.split_inclusive('\n').map(|l| l.split_once("BldFl1Sh(").map_or(l, |(_, b)| b)).collect() };
        assert_eq!(strip(&p), strip(DECK));
        assert!(p.starts_with("header\r\n     1.0000000E-01   BldFl1Sh(2) - Flap mode 1"), "{p}");
        assert!(p.ends_with("tail  BldFl1Sh is not a value line\r\n"));
        assert_eq!(fortran_e(-0.069507088), "-6.9507088E-02");
        assert_eq!(fortran_e(29.7347), "2.9734700E+01");
    }

    #[test]
    fn broken_lines_are_located() {
        let e = read(&DECK.replace("-3.2452", "x3.2452"), &["BldFl1Sh"]).unwrap_err();
        assert_eq!(e.line, 4, "{e}");
        let e = read(&DECK.replace("BldFl1Sh(6)", "BldFl1Sh(5)"), &["BldFl1Sh"]).unwrap_err();
        assert!(e.line == 6 && e.message.contains("given twice (first on line 5)"), "{e}");
        let e = read(DECK, &["BldEdgSh"]).unwrap_err();
        assert!(e.message.contains("no `BldEdgSh(2)` line"), "{e}");
        let e = patch(&DECK.replace("BldFl1Sh(6)", "BldFl1Sh(7)"), &[("BldFl1Sh", [0.0; 5])]).unwrap_err();
        assert_eq!(e.line, 6, "{e}");
    }
}
