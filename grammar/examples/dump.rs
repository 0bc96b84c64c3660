fn main() {
    let p = std::env::args().nth(1).unwrap();
    let src = std::fs::read_to_string(p).unwrap();
    match auxblade_grammar::compile(&src) {
        Ok(prog) => {
            for c in &prog.conditions {
                print!("{}", auxblade_grammar::print::normalized(&prog, c, None));
            }
        }
        Err(ds) => {
            for d in ds.0 {
                println!("{}", d.plain(&src));
            }
        }
    }
}
