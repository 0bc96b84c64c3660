//! Hostile input to the front ends: nothing panics, nothing overflows the
//! stack, deep nesting gets a clear nesting-limit error, and compile time
//! grows about linearly with the size of the input (no hang up to 1 MB).

use auxblade::Blade;
use auxblade_grammar::{compile, Code};
use proptest::prelude::*;

/// Compile on a thread with a deliberately small stack (1 MiB, half of a
/// test thread's default), so a recursion that depends on the input fails
/// here rather than only on some other machine.
fn compile_small_stack(src: String) -> Result<auxblade_grammar::Program, auxblade_grammar::Diagnostics> {
    std::thread::Builder::new()
        .stack_size(1 << 20)
        .spawn(move || compile(&src))
        .expect("spawn")
        .join()
        .expect("compile panicked or overflowed")
}

#[track_caller]
fn nesting_error(src: String) {
    let ds = compile_small_stack(src).expect_err("must be rejected");
    assert_eq!(ds.0.len(), 1, "{:?}", ds.0);
    assert_eq!(ds.0[0].code, Code::NestingLimit, "{:?}", ds.0[0]);
    assert!(ds.0[0].message.contains("nested more than 200 levels"), "{}", ds.0[0].message);
}

// ------------------------------------------------------------ deep nesting

#[test]
fn deep_parentheses_hit_the_nesting_limit() {
    nesting_error(format!("at x = 0:\n  w = {}1{}\n", "(".repeat(100_000), ")".repeat(100_000)));
    // Unbalanced: never closed.
    nesting_error(format!("at x = 0:\n  w = {}\n", "(".repeat(100_000)));
}

#[test]
fn deep_calls_hit_the_nesting_limit() {
    nesting_error(format!("param a = {}1{}\n", "sin(".repeat(50_000), ")".repeat(50_000)));
    nesting_error(format!("at x = 0:\n  w = {}w{}\n", "dot(".repeat(50_000), ")".repeat(50_000)));
}

#[test]
fn long_prefix_chains_hit_the_nesting_limit() {
    // Unary minus and unary plus recurse in the operator-precedence parser
    // (unary plus builds no node at all, so only a pre-check can catch it).
    nesting_error(format!("at x = 0:\n  w = {}1\n", "-".repeat(100_000)));
    nesting_error(format!("at x = 0:\n  w = {}1\n", "+".repeat(100_000)));
    nesting_error(format!("at x = 0:\n  w = {}1\n", "- + ".repeat(50_000)));
    nesting_error(format!("param k = 1\nat x = 0:\n  spring {}k on w'\n", "-".repeat(100_000)));
}

#[test]
fn long_power_chains_hit_the_nesting_limit() {
    // `^` is right-associative: each one nests.
    nesting_error(format!("param a = {}2\n", "2^".repeat(100_000)));
    nesting_error(format!("param a = {}2\n", "2^-".repeat(50_000)));
}

#[test]
fn long_left_associative_chains_are_limited_not_overflowed() {
    let ok = format!("at x = 0:\n  w = {}0\n", "1 + ".repeat(150));
    compile_small_stack(ok).expect("150 terms compile");
    nesting_error(format!("at x = 0:\n  w = {}0\n", "1 + ".repeat(100_000)));
    nesting_error(format!("at x = 0:\n  w = {}0\n", "w * 2 - ".repeat(50_000)));
}

#[test]
fn nesting_just_below_the_limit_compiles_on_a_small_stack() {
    // 199 parentheses and a number: 200 levels.
    compile_small_stack(format!("at x = 0:\n  w = {}1{}\n", "(".repeat(199), ")".repeat(199))).expect("199 parens");
    compile_small_stack(format!("at x = 0:\n  w = {}1\n", "-".repeat(150))).expect("150 minus signs");
    compile_small_stack(format!("param a = {}1\n", "1^".repeat(150))).expect("150 powers");
    // Parentheses and prefixes together: each `(-` is two levels.
    let src = format!("at x = 0:\n  w = {}1{}\n", "(-".repeat(99), ")".repeat(99));
    compile_small_stack(src).expect("99 × (-");
    nesting_error(format!("at x = 0:\n  w = {}1{}\n", "(-".repeat(100), ")".repeat(100)));
}

#[test]
fn deep_nesting_in_comments_is_ignored() {
    let src = format!("# {}\nat x = 0:\n  w = 0  # {}{}\n", "(".repeat(10_000), "-".repeat(10_000), "^".repeat(10_000));
    compile_small_stack(src).expect("comments are not parsed");
}

// ------------------------------------------------------- arbitrary input

/// Fragments that exercise the grammar: keywords, names, operators,
/// numbers with units, separators, comments and some junk.
fn fragment() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("param ".to_string()),
        Just("at x = ".to_string()),
        Just(":".to_string()),
        Just("\n".to_string()),
        Just(";".to_string()),
        Just("spring ".to_string()),
        Just("damper ".to_string()),
        Just("mass ".to_string()),
        Just("load on ".to_string()),
        Just(" on ".to_string()),
        Just("=".to_string()),
        Just("(".to_string()),
        Just(")".to_string()),
        Just(",".to_string()),
        prop::sample::select(vec!["+", "-", "*", "/", "^", "'", "''", "'''"]).prop_map(str::to_string),
        prop::sample::select(vec!["v", "w", "phi", "M_eta", "M_zeta", "M_x", "L", "Omega", "EI_flap", "GJ", "m", "pi", "x", "k", "d3"])
            .prop_map(str::to_string),
        prop::sample::select(vec!["sin(", "cos(", "tan(", "sqrt(", "ln(", "exp(", "abs(", "dot(", "ddot(", "foo("])
            .prop_map(str::to_string),
        (any::<f64>(), prop::sample::select(vec!["", " deg", "rad", "e400", "e-400", "."])).prop_map(|(v, u)| format!("{}{u}", v.abs())),
        "[0-9]{1,3}(\\.[0-9]{0,3})?".prop_map(|s| s),
        "# [^\n]{0,20}\n".prop_map(|s| s),
        any::<char>().prop_map(|c| c.to_string()),
        Just(" ".to_string()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn token_soup_never_panics(parts in prop::collection::vec(fragment(), 0..60)) {
        let src: String = parts.concat();
        // Either a program or diagnostics; each diagnostic's span lies in the source.
        match compile(&src) {
            Ok(p) => {
                for c in &p.conditions {
                    prop_assert!(c.span.end <= src.len());
                }
            }
            Err(ds) => {
                prop_assert!(!ds.0.is_empty());
                for d in &ds.0 {
                    prop_assert!(d.span.start <= d.span.end && d.span.end <= src.len(), "{:?} in {:?}", d, src);
                    prop_assert!(!d.message.is_empty());
                    let _ = d.plain(&src);
                }
            }
        }
    }

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let src = String::from_utf8_lossy(&bytes);
        let _ = compile(&src);
        let _ = auxblade_grammar::parse_expr(&src);
        let _ = Blade::from_toml_str(&src);
    }

    #[test]
    fn valid_programs_survive_mutation(cut in 0usize..400, insert in fragment()) {
        let base = std::fs::read_to_string("examples/constraints/articulated.aux").unwrap();
        let mut cut = cut.min(base.len());
        while !base.is_char_boundary(cut) {
            cut -= 1;
        }
        let src = format!("{}{insert}{}", &base[..cut], &base[cut..]);
        let _ = compile(&src);
    }

    #[test]
    fn blade_toml_soup_never_panics(parts in prop::collection::vec(prop_oneof![
        Just("length = ".to_string()),
        Just("rpm = ".to_string()),
        Just("[section]\n".to_string()),
        Just("[[station]]\n".to_string()),
        Just("[coordinates]\n".to_string()),
        Just("x = ".to_string()),
        Just("mass = ".to_string()),
        Just("flap_stiffness = ".to_string()),
        Just("lag = ".to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("-1".to_string()),
        Just("0".to_string()),
        Just("1e308".to_string()),
        Just("9223372036854775807".to_string()),
        Just("\"text\"".to_string()),
        Just("[".to_string()),
        Just("]".to_string()),
        Just("{".to_string()),
        Just("}".to_string()),
        Just("\n".to_string()),
        any::<f64>().prop_map(|v| format!("{v:?}")),
    ], 0..40)) {
        let src: String = parts.concat();
        if let Err(e) = Blade::from_toml_str(&src) {
            let _ = e.to_string();
            if let Some(s) = &e.span {
                prop_assert!(s.start <= s.end && s.end <= src.len());
            }
        }
    }
}

#[test]
fn deeply_nested_toml_is_an_error_not_a_crash() {
    for open in ["[", "{a="] {
        let src = format!("length = {}", open.repeat(100_000));
        let r = std::thread::Builder::new()
            .stack_size(1 << 20)
            .spawn(move || Blade::from_toml_str(&src).map(|_| ()))
            .unwrap()
            .join()
            .expect("TOML parse panicked or overflowed");
        let e = r.expect_err("nested TOML is not a blade");
        assert!(e.line >= 1, "{e}");
    }
}

// ----------------------------------------------------- size and linearity

#[test]
fn one_megabyte_single_line_and_single_token_inputs() {
    // One line of 1 MB of `;`-separated statements (columns are counted in
    // characters from the line start: must not be quadratic).
    let line = format!("at x = 0: {}\n", "w' = 0; ".repeat(130_000));
    let p = compile(&line).expect("one long line");
    assert_eq!(p.conditions.len(), 130_000);
    let last = p.conditions.last().unwrap();
    assert_eq!((last.line, last.col), (1, 11 + 8 * 129_999));

    // A 1 MB identifier, a 1 MB number, a 1 MB comment.
    let ds = compile(&format!("at x = 0:\n  {} = 0\n", "a".repeat(1 << 20))).expect_err("unknown name");
    assert_eq!(ds.0[0].code, Code::UnknownName);
    let p = compile(&format!("param a = {}\n", "9".repeat(1 << 20)));
    assert_eq!(p.expect_err("overflow").0[0].code, Code::NonFinite);
    let p = compile(&format!("param a = 0.{}1\n", "0".repeat(1 << 20))).expect("tiny number");
    assert!(p.params[0].default.unwrap() >= 0.0);
    compile(&format!("#{}\n", "x".repeat(1 << 20))).expect("comment");
}

#[test]
fn many_errors_are_collected_without_quadratic_blow_up() {
    // 20 000 unknown names next to 5 000 parameters: "did you mean" must not
    // turn this into minutes.
    let mut s = String::new();
    for i in 0..5_000 {
        s.push_str(&format!("param alpha{i} = 1\n"));
    }
    s.push_str("at x = 0:\n");
    for i in 0..20_000 {
        s.push_str(&format!("  w' * beta{i} = 0\n"));
    }
    let ds = compile(&s).expect_err("unknown names");
    assert!(ds.0.iter().all(|d| d.code == Code::UnknownName));
    assert!(!ds.0.is_empty());
}
