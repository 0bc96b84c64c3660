//! The `.aux` files the `paper` command compiles in (`cli/src/paper/cases/`,
//! inside the crate so that it packages on its own) are byte for byte the
//! files of the same names in `examples/constraints/`, which users read and
//! run.

use std::path::Path;

#[test]
fn paper_cases_are_the_examples_byte_for_byte() {
    let cases = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/paper/cases");
    let examples = crate::root().join("examples/constraints");
    let mut names: Vec<_> = std::fs::read_dir(&cases)
        .unwrap_or_else(|e| panic!("{}: {e}", cases.display()))
        .map(|entry| entry.expect("directory entry").file_name().into_string().expect("UTF-8 file name"))
        .collect();
    names.sort();
    assert_eq!(names, ["articulated.aux", "delta3_hinge.aux", "delta3_sincos.aux", "outboard_hinge.aux", "table1.aux"]);
    for name in &names {
        let case = std::fs::read(cases.join(name)).unwrap_or_else(|e| panic!("cli/src/paper/cases/{name}: {e}"));
        let example = std::fs::read(examples.join(name)).unwrap_or_else(|e| panic!("examples/constraints/{name}: {e}"));
        assert!(
            case == example,
            "cli/src/paper/cases/{name} and examples/constraints/{name} differ: the paper's copy is canonical; \
             change both (cp cli/src/paper/cases/{name} examples/constraints/)"
        );
    }
}
