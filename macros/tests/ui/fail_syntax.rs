fn main() {
    let _set = auxblade_macros::constraint!(
        r#"param d3 = 30 deg
at x = 0:
  w' * tan(d3) - phi =
"#
    );
}
