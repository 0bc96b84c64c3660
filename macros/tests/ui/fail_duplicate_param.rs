fn main() {
    let _set = auxblade_macros::constraint!(
        r#"param k = 1e4
param k = 2e4
at x = 0:
  spring k on w'
"#
    );
}
