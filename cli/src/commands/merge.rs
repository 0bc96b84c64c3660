//! `auxblade merge SHARD.csv...`: the shards of one sweep checked and put
//! together in grid order, tracks renumbered by the library's
//! [`auxblade::sweep::table::TrackOffsets`].

use crate::error::CliError;
use crate::load::user;
use crate::output::Inputs;
use crate::shard::{sidecar_path, spec_difference, Digest, Sidecar};
use std::path::{Path, PathBuf};

/// `auxblade merge SHARDS… --out FILE`: check that the shards are one
/// sweep's, all present and complete, and concatenate them in grid order
/// with track ids made unique (each shard's ids moved past the last
/// shard's largest).
pub fn run(files: &[PathBuf], out: Option<&Path>) -> Result<String, CliError> {
    if files.is_empty() {
        return Err(user("error: merge needs the shard CSV files"));
    }
    let mut shards = Vec::new();
    let mut inputs = Inputs::none();
    for f in files {
        inputs.add(f);
        let car_path = sidecar_path(f);
        let text = std::fs::read_to_string(&car_path).map_err(|e| {
            user(format!(
                "error: {}: no sidecar `{}` ({e}): not a shard of `auxblade sweep --shard`, or its run did not finish",
                f.display(),
                car_path.display()
            ))
        })?;
        let car: Sidecar = serde_json::from_str(&text)
            .map_err(|e| user(format!("error: {}:{}:{}: not a shard sidecar: {e}", car_path.display(), e.line(), e.column())))?;
        let digest = Digest::of_file(f).map_err(|e| user(format!("error: cannot read `{}`: {e}", f.display())))?;
        if digest != car.csv {
            return Err(user(format!(
                "error: {}: the file does not match its sidecar (it holds {} bytes and {} rows, the shard wrote {} bytes and {} rows{}): it was cut short or changed since; run shard {}/{} again",
                f.display(),
                digest.bytes,
                digest.rows,
                car.csv.bytes,
                car.csv.rows,
                if digest.bytes == car.csv.bytes { ", with other content" } else { "" },
                car.shard.index,
                car.shard.count
            )));
        }
        shards.push((f.clone(), car));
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
    let header = first.sweep.header.clone();
    let track_col = header.split(',').position(|c| c == "track").ok_or_else(|| CliError::Internal("no track column".into()))?;
    let mut stream = crate::output::Stream::open_atomic(out, &inputs)?;
    let mut text = String::with_capacity(1 << 16);
    text.push_str(&header);
    text.push('\n');
    let mut next_point = 0usize;
    let mut tracks = auxblade::sweep::table::TrackOffsets::default();
    let flush = |stream: &mut crate::output::Stream, text: &mut String| -> Result<(), CliError> {
        let r = stream.record(text.as_bytes());
        text.clear();
        r.map_err(|e| stream.error(e).unwrap_or_else(|| CliError::Internal("output closed".into())))
    };
    for k in by_index.into_iter().flatten() {
        use std::io::BufRead;
        let (f, car) = &shards[k];
        if car.shard.first_point != next_point {
            return Err(user(format!(
                "error: {}: shard {}/{n} starts at point {}, but the shards before it end at {next_point}",
                f.display(),
                car.shard.index,
                car.shard.first_point
            )));
        }
        next_point += car.shard.points;
        let read_err = |e: std::io::Error| user(format!("error: cannot read `{}`: {e}", f.display()));
        let mut lines = std::io::BufReader::new(std::fs::File::open(f).map_err(read_err)?).lines();
        if lines.next().transpose().map_err(read_err)?.as_deref() != Some(header.as_str()) {
            return Err(user(format!("error: {}:1: the header is not the sweep's", f.display())));
        }
        for (i, line) in lines.enumerate() {
            let line = line.map_err(read_err)?;
            for (c, field) in line.split(',').enumerate() {
                if c > 0 {
                    text.push(',');
                }
                if c == track_col && !field.is_empty() {
                    let t: usize =
                        field.parse().map_err(|_| user(format!("error: {}:{}: track `{field}` is not a number", f.display(), i + 2)))?;
                    text.push_str(itoa::Buffer::new().format(tracks.map(t)));
                } else {
                    text.push_str(field);
                }
            }
            text.push('\n');
            if text.len() > 1 << 20 {
                flush(&mut stream, &mut text)?;
            }
        }
        tracks.next_shard();
    }
    if next_point != first.shard.total_points {
        return Err(user(format!("error: merge: the shards hold {next_point} of the sweep's {} points", first.shard.total_points)));
    }
    flush(&mut stream, &mut text)?;
    stream.finish()?;
    Ok(String::new())
}
