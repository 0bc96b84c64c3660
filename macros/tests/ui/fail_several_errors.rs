fn main() {
    // Every error is reported, each at its own place in the literal.
    let _set = auxblade_macros::constraint!(
        r#"param k = 1
param k = 2
at x = 0:
  dot(w*v) = 0
  spring k on M_x
"#
    );
}
