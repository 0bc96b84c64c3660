//! Property tests: printing round-trips, printing preserves meaning, and no
//! input — well-formed, token soup or random bytes — makes `compile` panic.

use auxblade_grammar::ir::{BladeSym, Program};
use auxblade_grammar::{compile, parse, Code};
use proptest::prelude::*;
use proptest::sample::select;

// ------------------------------------------------------------ generators

fn ws() -> impl Strategy<Value = &'static str> {
    select(vec!["", " ", "  ", "\t"])
}

fn number() -> impl Strategy<Value = String> {
    let mantissa = prop_oneof![
        (0u32..10_000).prop_map(|n| n.to_string()),
        (0u32..1000, 0u32..1000).prop_map(|(a, b)| format!("{a}.{b}")),
        (0u32..1000).prop_map(|b| format!(".{b}")),
        (0u32..100).prop_map(|a| format!("{a}.")),
    ];
    let exponent = prop_oneof![
        3 => Just(String::new()),
        1 => (select(vec!["e", "E"]), select(vec!["", "+", "-"]), 0u32..30).prop_map(|(e, s, n)| format!("{e}{s}{n}")),
    ];
    let unit = prop_oneof![6 => Just(""), 1 => Just(" deg"), 1 => Just("deg"), 1 => Just(" rad")];
    (mantissa, exponent, unit).prop_map(|(m, e, u)| format!("{m}{e}{u}"))
}

const PARAMS: [&str; 5] = ["a", "b", "k", "d3", "c_1"];

fn leaf() -> impl Strategy<Value = String> {
    prop_oneof![
        number(),
        select(PARAMS.to_vec()).prop_map(String::from),
        (select(vec!["v", "w", "phi"]), 0usize..4).prop_map(|(f, n)| format!("{f}{}", "'".repeat(n))),
        select(vec!["M_eta", "M_zeta", "M_x", "L", "Omega", "EI_flap", "EI_lag", "GJ", "m", "I_chord", "I_flap", "pi",])
            .prop_map(String::from),
    ]
}

fn expr() -> impl Strategy<Value = String> {
    leaf().prop_recursive(4, 48, 2, |inner| {
        prop_oneof![
            3 => (inner.clone(), ws(), select(vec!["+", "-", "*", "/", "^"]), ws(), inner.clone())
                .prop_map(|(a, s1, op, s2, b)| format!("{a}{s1}{op}{s2}{b}")),
            1 => (select(vec!["-", "- ", "+"]), inner.clone()).prop_map(|(m, a)| format!("{m}{a}")),
            1 => (ws(), inner.clone(), ws()).prop_map(|(s1, a, s2)| format!("({s1}{a}{s2})")),
            1 => (
                select(vec!["sin", "cos", "tan", "sqrt", "exp", "ln", "abs", "dot", "ddot"]),
                inner.clone()
            )
                .prop_map(|(f, a)| format!("{f}({a})")),
        ]
    })
}

fn target() -> impl Strategy<Value = String> {
    (select(vec!["v", "w", "phi", "M_x", "k"]), 0usize..4).prop_map(|(f, n)| format!("{f}{}", "'".repeat(n)))
}

fn statement() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => (expr(), expr()).prop_map(|(a, b)| format!("{a} = {b}")),
        1 => (select(vec!["spring", "damper", "mass"]), expr(), target()).prop_map(|(kw, e, t)| format!("{kw} {e} on {t}")),
        1 => (target(), expr()).prop_map(|(t, e)| format!("load on {t} = {e}")),
    ]
}

fn line() -> impl Strategy<Value = String> {
    prop_oneof![
        1 => (select(PARAMS.to_vec()), proptest::option::of(expr())).prop_map(|(n, d)| match d {
            Some(d) => format!("param {n} = {d}"),
            None => format!("param {n}"),
        }),
        1 => (expr(), proptest::option::of(statement())).prop_map(|(x, s)| match s {
            Some(s) => format!("at x = {x}: {s}"),
            None => format!("at x = {x}:"),
        }),
        3 => (ws(), statement()).prop_map(|(i, s)| format!("{i}{s}")),
    ]
}

/// A syntactically well-formed file: lines separated by newlines (with
/// optional comments) or `;`.
fn file() -> impl Strategy<Value = String> {
    proptest::collection::vec((line(), any::<bool>(), any::<bool>()), 0..8).prop_map(|lines| {
        let mut s = String::new();
        for (l, newline, comment) in lines {
            s.push_str(&l);
            if newline {
                if comment {
                    s.push_str("   # a comment (with ; and = and (((");
                }
                s.push('\n');
            } else {
                s.push_str("; ");
            }
        }
        s
    })
}

/// Token soup: language tokens in random order.
fn soup() -> impl Strategy<Value = String> {
    let tok = select(vec![
        "at", "x", "=", ":", "param", "spring", "damper", "mass", "load", "on", "v", "w", "phi", "'", "''", "'''", "(", ")", "+", "-", "*",
        "/", "^", ",", ";", "\n", "#", "1", "2.5", ".5", "1e-3", "1e999", "deg", "rad", "dot", "ddot", "sin", "tan", "M_x", "M_eta", "L",
        "GJ", "pi", "k", "d3", " ", "\t", "\r", "φ", "@",
    ]);
    proptest::collection::vec(tok, 0..1500).prop_map(|v| {
        let mut s = String::new();
        for t in v {
            if s.len() + t.len() > 4096 {
                break;
            }
            s.push_str(t);
        }
        s
    })
}

// -------------------------------------------------------------- checks

const BLADE: [f64; BladeSym::COUNT] = [10.0, 40.0, 1.1e5, 2.2e5, 3.3e4, 14.0, 0.05, 0.07, 0.0, 0.0, 0.0, 0.0];

/// Every diagnostic is well-formed: spans inside the text on char
/// boundaries, and `plain` renders.
fn check_diagnostics(src: &str) -> Result<(), TestCaseError> {
    if let Err(ds) = compile(src) {
        prop_assert!(!ds.0.is_empty());
        for d in &ds.0 {
            prop_assert!(d.span.start <= d.span.end && d.span.end <= src.len(), "{:?} in {} bytes", d.span, src.len());
            prop_assert!(src.is_char_boundary(d.span.start) && src.is_char_boundary(d.span.end));
            let p = d.plain(src);
            prop_assert!(p.contains(": "), "{p}");
        }
    }
    Ok(())
}

fn same_value(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

/// Numeric summary of a program: per condition its kind, station and terms
/// evaluated at fixed parameter values.
type Summary = Vec<(String, f64, Vec<(String, f64)>, f64)>;

fn evaluate(p: &Program) -> Summary {
    let vals: Vec<f64> = p.params.iter().map(|q| q.default.unwrap_or(1.3)).collect();
    p.conditions
        .iter()
        .map(|c| {
            let terms = c.terms().iter().map(|t| (t.quantity.to_string(), t.coef.eval(&vals, &BLADE))).collect();
            (format!("{:?}", c.kind), c.station.eval(&vals, &BLADE), terms, c.rest().eval(&vals, &BLADE))
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// print(parse(print(parse(s)))) == print(parse(s)).
    #[test]
    fn print_parse_round_trips(src in file()) {
        let once = parse(&src).map_err(|ds| TestCaseError::fail(format!("generated text does not parse: {}\n{src}", ds.0[0].plain(&src))))?.to_string();
        let again = parse(&once).map_err(|ds| TestCaseError::fail(format!("printed text does not parse: {}\n{once}", ds.0[0].plain(&once))))?.to_string();
        prop_assert_eq!(&once, &again, "source:\n{}", src);
    }

    /// The printed text means the same: same error codes, or the same
    /// conditions with the same coefficient values.
    #[test]
    fn printing_preserves_meaning(src in file()) {
        let printed = parse(&src).map_err(|ds| TestCaseError::fail(ds.0[0].plain(&src)))?.to_string();
        match (compile(&src), compile(&printed)) {
            (Ok(a), Ok(b)) => {
                let (ea, eb) = (evaluate(&a), evaluate(&b));
                prop_assert_eq!(ea.len(), eb.len());
                for (x, y) in ea.iter().zip(&eb) {
                    prop_assert_eq!(&x.0, &y.0);
                    prop_assert!(same_value(x.1, y.1), "station {} vs {}", x.1, y.1);
                    prop_assert_eq!(x.2.len(), y.2.len());
                    for (s, t) in x.2.iter().zip(&y.2) {
                        prop_assert_eq!(&s.0, &t.0);
                        prop_assert!(same_value(s.1, t.1), "{}: {} vs {}\n{}\n{}", s.0, s.1, t.1, src, printed);
                    }
                    prop_assert!(same_value(x.3, y.3), "rest {} vs {}", x.3, y.3);
                }
            }
            (Err(a), Err(b)) => {
                let ca: Vec<Code> = a.0.iter().map(|d| d.code).collect();
                let cb: Vec<Code> = b.0.iter().map(|d| d.code).collect();
                prop_assert_eq!(ca, cb, "\n{}\n{}", src, printed);
            }
            (a, b) => prop_assert!(false, "outcome differs: {:?} vs {:?}\n{}\n{}", a.is_ok(), b.is_ok(), src, printed),
        }
        check_diagnostics(&src)?;
    }

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..4096)) {
        let src = String::from_utf8_lossy(&bytes);
        check_diagnostics(&src)?;
    }

    #[test]
    fn random_ascii_never_panics(chars in proptest::collection::vec(select(b" \t\n;:=#()+-*/^',.0123456789eEaxtvwphidegr_MLs".to_vec()), 0..4096)) {
        let src: String = chars.into_iter().map(char::from).collect();
        check_diagnostics(&src)?;
    }

    #[test]
    fn token_soup_never_panics(src in soup()) {
        check_diagnostics(&src)?;
    }
}
