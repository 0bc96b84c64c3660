fn main() {
    // A non-raw literal: the error points at the whole literal.
    let _set = auxblade_macros::constraint!("at x = 0:\n  dot(sin(phi)) = 0");
}
