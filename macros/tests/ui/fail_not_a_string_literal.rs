const SRC: &str = "at x = 0: w' = 0";

fn main() {
    let _a = auxblade_macros::constraint!(42);
    let _b = auxblade_macros::constraint!(SRC);
}
