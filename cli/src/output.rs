//! Where output goes: the one way every command writes a file or standard
//! output.
//!
//! - `-` (or no `--out`) is standard output.
//! - A symlink is followed: its target is written and the link stays.
//! - A path that exists and is not a regular file (a FIFO, a device such as
//!   `/dev/full`, `/dev/stdout`, `/dev/fd/1`) is opened and written
//!   directly; it is never replaced.
//! - A regular file with several hard links is rewritten in place, so every
//!   name sees the new content.
//! - Otherwise the bytes go to a temporary file beside the target, with the
//!   target's permissions if it exists, which is then renamed over it: a
//!   crash or a full disk never leaves a half-written file.
//!
//! A failure is [`CliError::Io`] (exit code 3): it names the path and
//! leaves no temporary file behind. A file rewritten in place is left
//! empty, never half written. A closed pipe (`| head`) is a normal end of
//! output, not an error. On SIGINT or SIGTERM the temporary files in
//! flight are removed ([`on_interrupt`]): the one process-wide state of the
//! command line, since a signal handler has no other way to reach them.

use crate::error::CliError;
use std::fs::{File, OpenOptions};
use std::io::{ErrorKind, Write};
use std::path::{Path, PathBuf};

/// Temporary files being written, removed by [`on_interrupt`].
static IN_FLIGHT: std::sync::Mutex<Vec<PathBuf>> = std::sync::Mutex::new(Vec::new());

fn in_flight(add: Option<&Path>, remove: Option<&Path>) {
    if let Ok(mut v) = IN_FLIGHT.lock() {
        if let Some(p) = remove {
            v.retain(|q| q != p);
        }
        if let Some(p) = add {
            v.push(p.to_path_buf());
        }
    }
}

/// Remove every temporary file in flight (what Ctrl-C on a sweep into
/// `--out FILE` would leave): the target keeps its old content, a file
/// streamed into directly its complete rows. Called from the signal
/// handler, which then exits with 130.
pub fn on_interrupt() {
    if let Ok(v) = IN_FLIGHT.lock() {
        for p in v.iter() {
            let _ = std::fs::remove_file(p);
        }
    }
}

/// The files a command read (blade, section-property, `.aux`, initial
/// state, shards), canonical: no output may be written over one of them.
/// The loaders return what they read; every write takes the command's
/// inputs.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Inputs {
    canonical: Vec<PathBuf>,
}

impl Inputs {
    /// No inputs (a command that reads no file).
    pub fn none() -> Inputs {
        Inputs::default()
    }

    /// The inputs `paths` (those that exist).
    pub fn of<P: AsRef<Path>>(paths: &[P]) -> Inputs {
        let mut i = Inputs::default();
        for p in paths {
            i.add(p.as_ref());
        }
        i
    }

    /// Add `path`, read by this command.
    pub fn add(&mut self, path: &Path) {
        if let Ok(p) = std::fs::canonicalize(path) {
            self.canonical.push(p);
        }
    }

    /// The files read, canonical, in read order.
    pub fn paths(&self) -> &[PathBuf] {
        &self.canonical
    }

    /// Refuse a path that is an input of this run, before anything is
    /// written (a command with several outputs checks them all first).
    pub fn check(&self, path: &Path) -> Result<(), CliError> {
        self.refuse(&Target::of(Some(path)))
    }

    /// An output that would replace an input of this run is bad input
    /// (exit 1), caught before anything is written: `convert m.bmi --out
    /// m.bmi` and `sweep --out blade.toml` would overwrite their own inputs.
    /// A read-only file (no write permission bit, or none for this user)
    /// is not replaced either, as `cp` would not (exit 3).
    fn refuse(&self, target: &Target) -> Result<(), CliError> {
        let p = match target {
            Target::Stdout => return Ok(()),
            Target::Direct(p) | Target::InPlace(p) | Target::Replace(p) => p,
        };
        if let Ok(m) = std::fs::metadata(p) {
            let denied = m.permissions().readonly()
                || (m.is_file() && OpenOptions::new().write(true).open(p).is_err_and(|e| e.kind() == ErrorKind::PermissionDenied));
            if denied {
                let source = std::io::Error::new(ErrorKind::PermissionDenied, "the file is read-only: not replaced");
                return Err(io_error(target, source));
            }
        }
        let real = std::fs::canonicalize(p).unwrap_or_else(|_| p.clone());
        if self.canonical.contains(&real) {
            return Err(CliError::User(format!(
                "error: refusing to write `{}`: it is an input of this run; choose another output path",
                p.display()
            )));
        }
        Ok(())
    }
}

/// How a path is to be written (see the module docs).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// Standard output (`-`).
    Stdout,
    /// Not a regular file: open and write, never replace.
    Direct(PathBuf),
    /// A regular file with several hard links: truncate and rewrite.
    InPlace(PathBuf),
    /// A new file, or a regular file with one name: temporary file beside
    /// it, then rename. The path is the symlink-resolved one.
    Replace(PathBuf),
}

impl Target {
    /// Classify `path` (`None` or `-` is standard output).
    pub fn of(path: Option<&Path>) -> Target {
        let Some(path) = path.filter(|p| p.as_os_str() != "-") else {
            return Target::Stdout;
        };
        match std::fs::metadata(path) {
            Ok(m) if !m.is_file() => Target::Direct(path.to_path_buf()),
            Ok(m) => {
                let real = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
                if nlink(&m) > 1 {
                    Target::InPlace(real)
                } else {
                    Target::Replace(real)
                }
            }
            // A new file, possibly through a dangling symlink.
            Err(_) => Target::Replace(resolve_links(path)),
        }
    }

    /// The path as it names itself in messages.
    pub fn name(&self) -> String {
        match self {
            Target::Stdout => "standard output".into(),
            Target::Direct(p) | Target::InPlace(p) | Target::Replace(p) => p.display().to_string(),
        }
    }
}

#[cfg(unix)]
fn nlink(m: &std::fs::Metadata) -> u64 {
    std::os::unix::fs::MetadataExt::nlink(m)
}

#[cfg(not(unix))]
fn nlink(_: &std::fs::Metadata) -> u64 {
    1
}

/// Follow a chain of symlinks that ends at a path that does not exist yet.
fn resolve_links(path: &Path) -> PathBuf {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => match std::fs::read_link(&p) {
                Ok(t) if t.is_absolute() => p = t,
                Ok(t) => p = p.parent().map(|d| d.join(&t)).unwrap_or(t),
                Err(_) => break,
            },
            _ => break,
        }
    }
    p
}

fn io_error(target: &Target, e: std::io::Error) -> CliError {
    CliError::Io { path: target.name(), source: e }
}

/// Write all of `bytes` to `path` (see the module docs), never over one
/// of `inputs`.
pub fn write_output(path: Option<&Path>, bytes: &[u8], inputs: &Inputs) -> Result<(), CliError> {
    write_with(&Target::of(path), inputs, |w| w.write_all(bytes))
}

/// Write to `target` with `fill`, which may fail part-way (tests inject
/// faults through it).
pub fn write_with(target: &Target, inputs: &Inputs, fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<(), CliError> {
    inputs.refuse(target)?;
    match target {
        Target::Stdout => {
            let mut out = std::io::stdout().lock();
            match fill(&mut out).and_then(|()| out.flush()) {
                Err(e) if e.kind() == ErrorKind::BrokenPipe => Ok(()),
                r => r.map_err(|e| io_error(target, e)),
            }
        }
        Target::Direct(p) => {
            let mut f = OpenOptions::new().write(true).open(p).map_err(|e| io_error(target, e))?;
            match fill(&mut f).and_then(|()| f.flush()) {
                Err(e) if e.kind() == ErrorKind::BrokenPipe => Ok(()),
                r => r.map_err(|e| io_error(target, e)),
            }
        }
        Target::InPlace(p) => {
            let mut f = OpenOptions::new().write(true).truncate(true).open(p).map_err(|e| io_error(target, e))?;
            fill(&mut f).and_then(|()| f.sync_data()).map_err(|e| {
                let _ = f.set_len(0);
                io_error(target, e)
            })
        }
        Target::Replace(p) => {
            let dir = p.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
            let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("out");
            let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
            let perms = std::fs::metadata(p).ok().map(|m| m.permissions());
            in_flight(Some(&tmp), None);
            let res = (|| {
                let mut f = File::create(&tmp)?;
                fill(&mut f)?;
                f.flush()?;
                if let Some(perms) = perms {
                    std::fs::set_permissions(&tmp, perms)?;
                }
                drop(f);
                std::fs::rename(&tmp, p)
            })();
            in_flight(None, Some(&tmp));
            res.map_err(|e| {
                let _ = std::fs::remove_file(&tmp);
                io_error(target, e)
            })
        }
    }
}

/// A file or standard output written a whole record at a time (sweep CSV
/// rows): records are buffered and reach the target in whole-record
/// writes, so a killed sweep ends on a complete row. On a write error a
/// regular file is cut back to its last complete record: never a half row.
pub struct Stream {
    target: Target,
    out: Box<dyn Write + Send>,
    file: Option<File>,
    buf: Vec<u8>,
    committed: u64,
    /// For [`Stream::open_atomic`]: the temporary file and the path it is
    /// renamed to by [`Stream::finish`].
    rename: Option<(PathBuf, PathBuf)>,
}

const STREAM_BUFFER: usize = 256 * 1024;

impl Drop for Stream {
    /// An unfinished atomic stream leaves no temporary file.
    fn drop(&mut self) {
        if let Some((tmp, _)) = self.rename.take() {
            let _ = std::fs::remove_file(&tmp);
            in_flight(None, Some(&tmp));
        }
    }
}

impl Stream {
    /// Open `path` (`None` or `-`: standard output) for streaming. A
    /// regular file with one name is replaced by a new file with its
    /// permissions (rather than truncated: ext4 flushes a truncated and
    /// rewritten file on close, which cost a serial 50 ms at the end of a
    /// 37 MB sweep); the others are written as [`write_output`] does.
    pub fn open(path: Option<&Path>, inputs: &Inputs) -> Result<Stream, CliError> {
        let target = Target::of(path);
        inputs.refuse(&target)?;
        let (out, file): (Box<dyn Write + Send>, Option<File>) = match &target {
            Target::Stdout => (Box::new(std::io::stdout()), None),
            Target::Direct(p) => (Box::new(OpenOptions::new().write(true).open(p).map_err(|e| io_error(&target, e))?), None),
            Target::InPlace(p) => {
                let f = OpenOptions::new().write(true).truncate(true).open(p).map_err(|e| io_error(&target, e))?;
                (Box::new(f.try_clone().map_err(|e| io_error(&target, e))?), Some(f))
            }
            Target::Replace(p) => {
                let perms = std::fs::metadata(p).ok().map(|m| m.permissions());
                if perms.is_some() {
                    let _ = std::fs::remove_file(p);
                }
                let f = File::create(p).map_err(|e| io_error(&target, e))?;
                if let Some(perms) = perms {
                    f.set_permissions(perms).map_err(|e| io_error(&target, e))?;
                }
                (Box::new(f.try_clone().map_err(|e| io_error(&target, e))?), Some(f))
            }
        };
        Ok(Stream { target, out, file, buf: Vec::with_capacity(STREAM_BUFFER), committed: 0, rename: None })
    }

    /// Open `path` for a document that is only valid whole (JSON): a new or
    /// single-name regular file is streamed into a temporary file beside it
    /// (with its permissions), renamed over it by [`Stream::finish`] and
    /// removed if the stream is dropped unfinished; the other targets are
    /// streamed as [`Stream::open`] does.
    pub fn open_atomic(path: Option<&Path>, inputs: &Inputs) -> Result<Stream, CliError> {
        let target = Target::of(path);
        inputs.refuse(&target)?;
        let Target::Replace(p) = &target else {
            return Stream::open(path, inputs);
        };
        let dir = p.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("out");
        let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
        let perms = std::fs::metadata(p).ok().map(|m| m.permissions());
        let f = File::create(&tmp).map_err(|e| io_error(&target, e))?;
        in_flight(Some(&tmp), None);
        let fail = |e| {
            in_flight(None, Some(&tmp));
            let _ = std::fs::remove_file(&tmp);
            io_error(&target, e)
        };
        if let Some(perms) = perms {
            f.set_permissions(perms).map_err(fail)?;
        }
        let out = Box::new(f.try_clone().map_err(fail)?);
        let rename = Some((tmp.clone(), p.clone()));
        Ok(Stream { target, out, file: Some(f), buf: Vec::with_capacity(STREAM_BUFFER), committed: 0, rename })
    }

    /// Write what is buffered and, for [`Stream::open_atomic`], rename the
    /// temporary file over the target.
    pub fn finish(mut self) -> Result<(), CliError> {
        if let Err(e) = self.flush_records() {
            return self.error(e).map_or(Ok(()), Err);
        }
        if let Some((tmp, to)) = self.rename.take() {
            let renamed = std::fs::rename(&tmp, &to);
            in_flight(None, Some(&tmp));
            if let Err(e) = renamed {
                let _ = std::fs::remove_file(&tmp);
                return Err(io_error(&self.target, e));
            }
        }
        Ok(())
    }

    /// A stream over any writer (tests inject faults through it).
    pub fn over(out: Box<dyn Write + Send>, name: &str) -> Stream {
        Stream { target: Target::Direct(name.into()), out, file: None, buf: Vec::new(), committed: 0, rename: None }
    }

    /// Append one whole record.
    pub fn record(&mut self, bytes: &[u8]) -> std::io::Result<()> {
        if !self.buf.is_empty() && self.buf.len() + bytes.len() > STREAM_BUFFER {
            self.flush_records()?;
        }
        self.buf.extend_from_slice(bytes);
        Ok(())
    }

    /// Write the buffered records; on failure cut a regular file back to
    /// the last complete record.
    pub fn flush_records(&mut self) -> std::io::Result<()> {
        if self.buf.is_empty() {
            return Ok(());
        }
        match self.out.write_all(&self.buf).and_then(|()| self.out.flush()) {
            Ok(()) => {
                self.committed += self.buf.len() as u64;
                self.buf.clear();
                Ok(())
            }
            Err(e) => {
                if let Some(f) = &self.file {
                    let _ = f.set_len(self.committed);
                }
                self.buf.clear();
                Err(e)
            }
        }
    }

    /// Bytes known to be written.
    pub fn committed(&self) -> u64 {
        self.committed
    }

    /// The error of a failed write, naming the path (`None` for a closed
    /// pipe, a normal end of output).
    pub fn error(&self, e: std::io::Error) -> Option<CliError> {
        (e.kind() != ErrorKind::BrokenPipe).then(|| io_error(&self.target, e))
    }
}

/// `--out` and `--plot` naming one file would write one over the other.
pub fn distinct(out: Option<&Path>, plot: Option<&Path>) -> Result<(), CliError> {
    if let (Some(o), Some(p)) = (out, plot) {
        let canon = |x: &Path| std::fs::canonicalize(x).unwrap_or_else(|_| x.to_path_buf());
        if o == p || canon(o) == canon(p) {
            return Err(CliError::User(format!("error: --out and --plot are the same file `{}`: give the plot its own name", o.display())));
        }
    }
    Ok(())
}

/// `body` to `out`, or returned for standard output.
pub fn emit(out: Option<&Path>, body: String, inputs: &Inputs) -> Result<String, CliError> {
    match out {
        Some(path) => {
            write_output(Some(path), body.as_bytes(), inputs)?;
            Ok(String::new())
        }
        None => Ok(body),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A writer that accepts `room` bytes and then fails as a full disk.
    struct Full {
        room: usize,
        got: std::sync::Arc<std::sync::Mutex<Vec<u8>>>,
    }

    impl Write for Full {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            if self.room == 0 {
                return Err(std::io::Error::from_raw_os_error(28));
            }
            let n = b.len().min(self.room);
            self.room -= n;
            self.got.lock().unwrap().extend_from_slice(&b[..n]);
            Ok(n)
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    /// A scratch directory, removed with what is in it when the test ends.
    struct Scratch(PathBuf);

    impl Drop for Scratch {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    impl std::ops::Deref for Scratch {
        type Target = Path;
        fn deref(&self) -> &Path {
            &self.0
        }
    }

    impl AsRef<Path> for Scratch {
        fn as_ref(&self) -> &Path {
            &self.0
        }
    }

    fn dir(name: &str) -> Scratch {
        let d = std::env::temp_dir().join(format!("auxblade-output-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        Scratch(d)
    }

    #[test]
    fn a_failed_replace_leaves_the_old_file_and_no_temporary() {
        let d = dir("replace");
        let p = d.join("out.json");
        std::fs::write(&p, "old\n").unwrap();
        let t = Target::of(Some(&p));
        assert!(matches!(t, Target::Replace(_)));
        let e = write_with(&t, &Inputs::none(), |w| {
            w.write_all(b"half")?;
            Err(std::io::Error::from_raw_os_error(28))
        })
        .unwrap_err();
        assert_eq!(e.exit_code(), 3);
        assert!(e.to_string().contains("out.json"), "{e}");
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "old\n");
        let left: Vec<_> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(left.len(), 1, "left behind: {left:?}");
    }

    #[cfg(unix)]
    #[test]
    fn symlinks_hard_links_and_permissions_survive_a_write() {
        use std::os::unix::fs::{symlink, PermissionsExt};
        let d = dir("links");
        let target = d.join("target.csv");
        std::fs::write(&target, "old\n").unwrap();
        std::fs::set_permissions(&target, std::fs::Permissions::from_mode(0o600)).unwrap();
        let link = d.join("link.csv");
        symlink(&target, &link).unwrap();
        write_output(Some(&link), b"new\n", &Inputs::none()).unwrap();
        assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new\n");
        assert_eq!(std::fs::metadata(&target).unwrap().permissions().mode() & 0o777, 0o600);
        // A dangling link creates its target.
        let dangling = d.join("dangling.csv");
        symlink(d.join("made.csv"), &dangling).unwrap();
        write_output(Some(&dangling), b"x\n", &Inputs::none()).unwrap();
        assert_eq!(std::fs::read_to_string(d.join("made.csv")).unwrap(), "x\n");
        // A hard-linked file is rewritten in place: both names see it.
        let other = d.join("other.csv");
        std::fs::hard_link(&target, &other).unwrap();
        assert!(matches!(Target::of(Some(&target)), Target::InPlace(_)));
        write_output(Some(&target), b"both\n", &Inputs::none()).unwrap();
        assert_eq!(std::fs::read_to_string(&other).unwrap(), "both\n");
    }

    #[test]
    fn a_device_is_written_not_replaced_and_a_full_one_is_an_io_error() {
        if !Path::new("/dev/full").exists() {
            return;
        }
        assert_eq!(Target::of(Some(Path::new("/dev/full"))), Target::Direct("/dev/full".into()));
        let e = write_output(Some(Path::new("/dev/full")), b"data", &Inputs::none()).unwrap_err();
        assert_eq!(e.exit_code(), 3);
        assert!(e.to_string().contains("/dev/full"), "{e}");
        assert!(!std::fs::metadata("/dev/full").unwrap().file_type().is_file());
    }

    #[test]
    fn a_stream_on_a_full_disk_ends_on_a_whole_record() {
        let got = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
        let mut s = Stream::over(Box::new(Full { room: 10, got: got.clone() }), "disk");
        s.record(b"abc\n").unwrap();
        s.record(b"defgh\n").unwrap();
        s.flush_records().unwrap();
        assert_eq!(s.committed(), 10);
        s.record(b"ijk\n").unwrap();
        let e = s.flush_records().unwrap_err();
        assert!(s.error(e).is_some_and(|e| e.exit_code() == 3));
        assert_eq!(s.committed(), 10);
        assert_eq!(got.lock().unwrap().as_slice(), b"abc\ndefgh\n");
    }

    #[cfg(unix)]
    #[test]
    fn a_stream_to_a_regular_file_is_cut_back_to_its_last_whole_record() {
        // A real file behind a writer that fails part-way through a record.
        let d = dir("stream");
        let p = d.join("s.csv");
        let mut s = Stream::open(Some(&p), &Inputs::none()).unwrap();
        s.record(b"a,1\n").unwrap();
        s.flush_records().unwrap();
        let f = s.file.as_ref().unwrap().try_clone().unwrap();
        struct Half(File);
        impl Write for Half {
            fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
                if b.len() > 2 {
                    self.0.write(&b[..2])
                } else {
                    Err(std::io::Error::from_raw_os_error(28))
                }
            }
            fn flush(&mut self) -> std::io::Result<()> {
                Ok(())
            }
        }
        s.out = Box::new(Half(f));
        s.record(b"b,2\n").unwrap();
        assert!(s.flush_records().is_err());
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "a,1\n");
    }
}
