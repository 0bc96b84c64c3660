//! Sharded sweeps: `auxblade sweep … --shard I/N` and `auxblade merge`.
//!
//! A shard is the block of the grid's outermost axis that
//! [`auxblade::sweep::Grid::shard`] gives (the Python `auxblade.shard`
//! splits the same way), so every shard holds whole lines of the inner axes
//! and its tracking along them is complete. Its CSV keeps the global point
//! numbers. Beside it, `FILE.json` (the sidecar, written last and
//! atomically) records the sweep's spec, the shard's place in the grid and a
//! digest of the CSV, so that `merge` can check that its inputs are shards of
//! one sweep, all present, each complete and unmodified, before it
//! concatenates them in grid order and renumbers the tracks so that their
//! ids are unique across shards.
//!
//! The digest is FNV-1a (64 bit) over the CSV's bytes: a check against
//! truncation and accidental edits, not against tampering, for which it
//! needs no cryptographic hash (and CI no extra crate).

use crate::args::ProblemArgs;
use crate::error::CliError;
use crate::load::user;
use crate::output::Inputs;
use auxblade::sweep::Grid;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// FNV-1a, 64 bit: the offset basis and prime of the published algorithm.
fn fnv1a(mut h: u64, bytes: &[u8]) -> u64 {
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

const FNV_BASIS: u64 = 0xcbf2_9ce4_8422_2325;

/// The digest of a CSV as it is written: bytes, data rows and FNV-1a.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Digest {
    pub bytes: u64,
    pub rows: u64,
    pub fnv1a64: u64,
}

impl Default for Digest {
    fn default() -> Digest {
        Digest { bytes: 0, rows: 0, fnv1a64: FNV_BASIS }
    }
}

impl Digest {
    /// Add `bytes` holding `rows` data rows.
    pub fn add(&mut self, bytes: &[u8], rows: usize) {
        self.bytes += bytes.len() as u64;
        self.rows += rows as u64;
        self.fnv1a64 = fnv1a(self.fnv1a64, bytes);
    }

    /// The digest of a whole file, read in blocks (a shard of a large sweep
    /// need not fit in memory).
    pub fn of_file(path: &Path) -> std::io::Result<Digest> {
        use std::io::Read;
        let mut f = std::fs::File::open(path)?;
        let mut buf = vec![0u8; 1 << 16];
        let mut d = Digest::default();
        let mut lines = 0usize;
        loop {
            let k = f.read(&mut buf)?;
            if k == 0 {
                break;
            }
            lines += buf[..k].iter().filter(|&&b| b == b'\n').count();
            d.add(&buf[..k], 0);
        }
        d.rows = lines.saturating_sub(1) as u64;
        Ok(d)
    }
}

/// What makes two shards parts of one sweep: every input and option that
/// changes the rows. Inputs are recorded by content (FNV-1a of each file
/// read: the blade file, its section-property or ElastoDyn blade file, the
/// `.aux`), so shards run from different directories still match.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Spec {
    pub program: String,
    /// `fnv1a64:…` of every file read, in read order (none for the
    /// built-in blade and root conditions implied by the blade file).
    pub inputs: Vec<String>,
    pub set: Vec<String>,
    pub vary: Vec<String>,
    pub ignore: Vec<String>,
    /// The BModes reading of a tip mass (only written when asked).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub bmodes_compat: bool,
    /// The component read from the blade file (only written when asked).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub component: Option<String>,
    pub method: String,
    pub linearize: bool,
    pub show_artefacts: bool,
    pub track: bool,
    /// Coordinates per series the shard ran at (after `--coordinates auto`
    /// grew them); 0 in sidecars written before it was recorded.
    #[serde(default)]
    pub coordinates: usize,
    pub count: Option<usize>,
    pub header: String,
}

/// A file's content hash as the spec records it.
fn content(path: &Path) -> String {
    match std::fs::read(path) {
        Ok(b) => format!("fnv1a64:{:016x}", fnv1a(FNV_BASIS, &b)),
        Err(_) => format!("unreadable:{}", path.display()),
    }
}

impl Spec {
    /// The spec of the sweep `a` with `vary` describes.
    pub fn of(
        a: &ProblemArgs,
        vary: &[String],
        (track, coordinates, count): (bool, usize, Option<usize>),
        header: &str,
        inputs: &Inputs,
    ) -> Spec {
        Spec {
            program: format!("auxblade {}", env!("CARGO_PKG_VERSION")),
            inputs: inputs.paths().iter().map(|p| content(p)).collect(),
            set: a.set.clone(),
            vary: vary.to_vec(),
            ignore: a.ignore.clone(),
            bmodes_compat: a.bmodes_compat,
            component: a.component.map(|c| auxblade::model::ComponentKind::from(c).name().to_string()),
            method: format!("{:?}", a.method),
            linearize: a.linearize,
            show_artefacts: a.show_artefacts,
            track,
            coordinates,
            count,
            header: header.trim_end().to_string(),
        }
    }
}

/// A shard's place in the grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Place {
    pub index: usize,
    pub count: usize,
    /// The global index of its first point, and its point count.
    pub first_point: usize,
    pub points: usize,
    /// The points of the whole grid.
    pub total_points: usize,
    /// The block `[start, end)` of the outermost axis's values.
    pub outer: [usize; 2],
}

/// The sidecar `FILE.json` of a shard's `FILE`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sidecar {
    pub sweep: Spec,
    pub shard: Place,
    pub csv: Digest,
}

/// The sidecar's path: the CSV's with `.json` appended.
pub fn sidecar_path(csv: &Path) -> PathBuf {
    let mut s = csv.as_os_str().to_owned();
    s.push(".json");
    PathBuf::from(s)
}

/// Write the sidecar of the shard just written to `out` (atomically, after
/// the CSV is complete: a killed shard has none, and `merge` refuses it).
#[allow(clippy::too_many_arguments)]
pub fn write_sidecar(
    out: &Path,
    spec: &Spec,
    full: &Grid,
    shard: &Grid,
    index: usize,
    count: usize,
    first_point: usize,
    digest: &Digest,
    inputs: &Inputs,
) -> Result<(), CliError> {
    let outer = auxblade::sweep::shard_range(full.axes[0].values.len(), index, count);
    let car = Sidecar {
        sweep: spec.clone(),
        shard: Place { index, count, first_point, points: shard.len(), total_points: full.len(), outer: [outer.start, outer.end] },
        csv: *digest,
    };
    let text = serde_json::to_string_pretty(&car).map_err(|e| CliError::Internal(e.to_string()))? + "\n";
    crate::output::write_output(Some(&sidecar_path(out)), text.as_bytes(), inputs)
}

/// The first field in which two specs differ, for the message.
pub fn spec_difference(a: &Spec, b: &Spec) -> Option<String> {
    let (ja, jb) = (serde_json::to_value(a).ok()?, serde_json::to_value(b).ok()?);
    let (oa, ob) = (ja.as_object()?, jb.as_object()?);
    oa.iter().find(|(k, v)| ob.get(*k) != Some(v)).map(|(k, v)| format!("`{k}`: {v} against {}", ob.get(k).cloned().unwrap_or_default()))
}

/// The shards of one sweep, checked and in grid order: each file with its
/// sidecar, complete and unmodified (its digest), all of one spec, every
/// index present once, their points contiguous.
pub struct Shards {
    /// Each file and its sidecar, by shard index.
    pub files: Vec<(PathBuf, Sidecar)>,
}

impl Shards {
    /// Read and check the sidecars of `files`; `inputs` records every file
    /// read (no output may overwrite one).
    pub fn open(files: &[PathBuf], inputs: &mut Inputs) -> Result<Shards, CliError> {
        if files.is_empty() {
            return Err(user("error: merge needs the shard CSV files"));
        }
        let mut shards = Vec::new();
        for f in files {
            inputs.add(f);
            shards.push((f.clone(), Sidecar::of(f)?));
        }
        let (f0, first) = &shards[0];
        for (f, car) in &shards[1..] {
            if car.sweep != first.sweep || car.shard.count != first.shard.count || car.shard.total_points != first.shard.total_points {
                let what = spec_difference(&first.sweep, &car.sweep).unwrap_or_else(|| {
                    format!(
                        "{} shards of {} points against {} of {}",
                        first.shard.count, first.shard.total_points, car.shard.count, car.shard.total_points
                    )
                });
                return Err(user(format!("error: {} and {} are shards of different sweeps ({what})", f0.display(), f.display())));
            }
        }
        let n = first.shard.count;
        let mut by_index: Vec<Option<usize>> = vec![None; n];
        for (k, (f, car)) in shards.iter().enumerate() {
            if let Some(j) = by_index[car.shard.index] {
                return Err(user(format!("error: {} and {} are both shard {}/{n}", shards[j].0.display(), f.display(), car.shard.index)));
            }
            by_index[car.shard.index] = Some(k);
        }
        let missing: Vec<String> = by_index.iter().enumerate().filter(|(_, k)| k.is_none()).map(|(i, _)| format!("{i}/{n}")).collect();
        if !missing.is_empty() {
            return Err(user(format!("error: merge: shard(s) {} of this sweep are missing", missing.join(", "))));
        }
        let mut slots: Vec<Option<(PathBuf, Sidecar)>> = shards.into_iter().map(Some).collect();
        let files: Vec<(PathBuf, Sidecar)> = by_index.into_iter().flatten().filter_map(|k| slots[k].take()).collect();
        let mut next_point = 0usize;
        for (f, car) in &files {
            if car.shard.first_point != next_point {
                return Err(user(format!(
                    "error: {}: shard {}/{n} starts at point {}, but the shards before it end at {next_point}",
                    f.display(),
                    car.shard.index,
                    car.shard.first_point
                )));
            }
            next_point += car.shard.points;
        }
        if next_point != files[0].1.shard.total_points {
            return Err(user(format!(
                "error: merge: the shards hold {next_point} of the sweep's {} points",
                files[0].1.shard.total_points
            )));
        }
        Ok(Shards { files })
    }

    /// The sweep's CSV header.
    pub fn header(&self) -> &str {
        &self.files[0].1.sweep.header
    }
}

impl Sidecar {
    /// The sidecar of the shard `csv`, checked against the file's digest.
    pub fn of(csv: &Path) -> Result<Sidecar, CliError> {
        let car_path = sidecar_path(csv);
        let text = std::fs::read_to_string(&car_path).map_err(|e| {
            user(format!(
                "error: {}: no sidecar `{}` ({e}): not a shard of `auxblade sweep --shard`, or its run did not finish",
                csv.display(),
                car_path.display()
            ))
        })?;
        let car: Sidecar = serde_json::from_str(&text)
            .map_err(|e| user(format!("error: {}:{}:{}: not a shard sidecar: {e}", car_path.display(), e.line(), e.column())))?;
        let digest = Digest::of_file(csv).map_err(|e| user(format!("error: cannot read `{}`: {e}", csv.display())))?;
        if digest != car.csv {
            return Err(user(format!(
                "error: {}: the file does not match its sidecar (it holds {} bytes and {} rows, the shard wrote {} bytes and {} rows{}): it was cut short or changed since; run shard {}/{} again",
                csv.display(),
                digest.bytes,
                digest.rows,
                car.csv.bytes,
                car.csv.rows,
                if digest.bytes == car.csv.bytes { ", with other content" } else { "" },
                car.shard.index,
                car.shard.count
            )));
        }
        Ok(car)
    }
}
