//! `auxblade merge SHARD.csv...`: the shards of one sweep checked
//! ([`crate::shard::Shards`]) and put together in grid order, tracks
//! renumbered by the library's [`auxblade::sweep::table::TrackOffsets`].

use crate::error::CliError;
use crate::load::user;
use crate::output::{Inputs, Stream};
use crate::shard::Shards;
use std::io::BufRead;
use std::path::{Path, PathBuf};

/// `auxblade merge SHARDS… --out FILE`: the shards' rows concatenated in
/// grid order with track ids made unique (each shard's ids moved past the
/// last shard's largest).
pub fn run(files: &[PathBuf], out: Option<&Path>) -> Result<String, CliError> {
    let mut inputs = Inputs::none();
    let shards = Shards::open(files, &mut inputs)?;
    let header = shards.header();
    let track_col = header.split(',').position(|c| c == "track").ok_or_else(|| CliError::Internal("no track column".into()))?;
    let mut stream = Stream::open_atomic(out, &inputs)?;
    let mut text = String::with_capacity(1 << 16);
    text.push_str(header);
    text.push('\n');
    let mut tracks = auxblade::sweep::table::TrackOffsets::default();
    let flush = |stream: &mut Stream, text: &mut String| -> Result<(), CliError> {
        let r = stream.record(text.as_bytes());
        text.clear();
        r.map_err(|e| stream.error(e).unwrap_or_else(|| CliError::Internal("output closed".into())))
    };
    for (f, _) in &shards.files {
        let read_err = |e: std::io::Error| user(format!("error: cannot read `{}`: {e}", f.display()));
        let mut lines = std::io::BufReader::new(std::fs::File::open(f).map_err(read_err)?).lines();
        if lines.next().transpose().map_err(read_err)?.as_deref() != Some(header) {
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
    flush(&mut stream, &mut text)?;
    stream.finish()?;
    Ok(String::new())
}
