//! Files the Python API writes, always ones the caller named.

use std::io::Write;
use std::path::Path;

/// Replace `path` with `bytes` whole: written to a hidden file beside it
/// (`.NAME.tmpPID`, removed on failure), given its permissions, then
/// renamed over it, so `path` is never left half written. A read-only
/// `path` is refused, not replaced (the command line's `--patch` does the
/// same).
pub(crate) fn replace(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let perms = std::fs::metadata(path)?.permissions();
    if perms.readonly() {
        return Err(std::io::Error::new(std::io::ErrorKind::PermissionDenied, "the file is read-only"));
    }
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("out");
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    let res = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_data()?;
        std::fs::set_permissions(&tmp, perms)?;
        drop(f);
        std::fs::rename(&tmp, path)
    })();
    if res.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    res
}
