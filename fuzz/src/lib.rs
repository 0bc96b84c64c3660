//! What the fuzz targets share: the files of a two-file blade format, the
//! read check, and a fixed study.

use auxblade::Study;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// A file of the workspace's `examples/`.
pub fn example(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples").join(rel)
}

/// Write `data` as `main` and, after its first NUL byte, `side.dat`, in a
/// directory of this process under the system's temporary directory.
pub fn two_files(data: &[u8], main: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("auxblade-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (a, b) = match data.iter().position(|&b| b == 0) {
        Some(i) => (&data[..i], &data[i + 1..]),
        None => (data, &[][..]),
    };
    std::fs::write(dir.join(main), a).unwrap();
    std::fs::write(dir.join("side.dat"), b).unwrap();
    dir
}

/// Read `dir/main` as a blade file, dropping the fields of `ignore` with a
/// warning, in both readings of a BModes tip mass and as its blade and its
/// tower (WindIO, ElastoDyn): no panic; a blade that reads has finite
/// properties along its length; an error is located in a file the reader
/// was given, within its lines.
pub fn check_read(dir: &Path, main: &str, ignore: &[&str]) {
    use auxblade::model::ComponentKind;
    for bmodes_compat in [false, true] {
        for component in [None, Some(ComponentKind::Tower)] {
            check_read_with(dir, main, ignore, bmodes_compat, component);
        }
    }
}

/// [`check_read`] with one reading of a BModes tip mass and one component.
fn check_read_with(dir: &Path, main: &str, ignore: &[&str], bmodes_compat: bool, component: Option<auxblade::model::ComponentKind>) {
    let path = dir.join(main);
    let options = auxblade::model::io::ReadOptions { ignore: ignore.iter().map(|s| s.to_string()).collect(), bmodes_compat, component };
    match auxblade::model::io::read_blade(&path, &options) {
        Ok(input) => {
            let b = &input.blade;
            assert!(b.length.is_finite() && b.length > 0.0, "length {}", b.length);
            for i in 0..=10 {
                let p = b.props_at(b.length * i as f64 / 10.0);
                assert!(p.mass.is_finite() && p.flap_stiffness.is_finite() && p.lag_stiffness.is_finite(), "{p:?}");
            }
        }
        Err(e) => {
            let _ = e.to_string();
            if e.line > 0 {
                let file = e.file.as_deref().cloned().unwrap_or(path);
                let text = std::fs::read(&file).unwrap_or_default();
                let lines = text.split(|&b| b == b'\n').count();
                assert!(e.line as usize <= lines + 1, "{e:?}: line {} of {lines}", e.line);
            }
        }
    }
}

/// The paper's blade with the outboard-hinge example: probes meet a joint.
pub fn hinged() -> &'static Study {
    static STUDY: OnceLock<Study> = OnceLock::new();
    STUDY.get_or_init(|| {
        let p = auxblade::front::Problem {
            conditions: auxblade::front::Conditions::File(example("constraints/outboard_hinge.aux")),
            ..auxblade::front::Problem::default()
        };
        p.load().expect("the outboard-hinge example loads").study
    })
}
