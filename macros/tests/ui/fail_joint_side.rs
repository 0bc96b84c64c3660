// A quantity that jumps at a joint, written without a side: the span points
// at `w'` inside the literal.
fn main() {
    let _ = auxblade_macros::constraint!(
        r#"at x = 0: v' = 0; w' = 0; phi = 0
at x = 0.3*L:
  flap hinge, spring 1e3
  w' = 0"#
    );
}
