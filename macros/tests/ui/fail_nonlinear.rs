fn main() {
    let _set = auxblade_macros::constraint!(
        r#"at x = 0:
  dot(w' * phi) = 0
"#
    );
}
