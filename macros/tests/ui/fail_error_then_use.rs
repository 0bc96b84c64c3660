// An error inside `constraint!` is the only diagnostic: the expansion does
// not diverge, so the statements after the call draw no "unreachable
// statement" warning and using the set draws no type error.
#![deny(warnings)]

fn main() {
    let set = auxblade_macros::constraint!(
        r#"at x = 0:
  dot(w * phi) = 0"#
    );
    let n = set.conditions.len();
    println!("{n}");
}
