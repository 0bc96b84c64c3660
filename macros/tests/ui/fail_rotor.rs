fn main() {
    let _set = auxblade_macros::constraint!(
        r#"rotor: 2 blades
hub coordinate teeter
at x = 0:
  w'[1] - teeter = 0
"#
    );
}
