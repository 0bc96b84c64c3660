fn main() {
    let _set = auxblade_macros::constraint!(
        r#"at x = 0:
  EI_flapp * w'' = M_eta
"#
    );
}
