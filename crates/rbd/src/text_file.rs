//! Reading an input text file (a URDF, a gait spec) safely: only regular files, and only up
//! to a size cap, so that `/dev/urandom`, a FIFO or a folder given by mistake is a clear
//! error instead of a read that never ends or exhausts memory.

use std::io::Read;
use std::path::{Path, PathBuf};

/// The largest input text file accepted by default: 64 MiB. Real URDFs are at most a few
/// MiB (Talos' full model: 0.4 MiB) and gait specs a few KiB.
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// Why an input file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum TextFileError {
    /// The operating system refused (missing file, permissions).
    #[error("{}: cannot read: {source}", .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// The path names something other than a regular file.
    #[error("{}: is {kind}, not a regular file; give the path of a text file", .path.display())]
    NotARegularFile {
        /// The path.
        path: PathBuf,
        /// What it is instead (`"a folder"`, `"a FIFO"`, `"a device"`, ...).
        kind: &'static str,
    },
    /// The file is larger than the cap.
    #[error("{}: is {size} bytes, more than the {cap} bytes accepted for an input file", .path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size (at least; a file growing while read is cut at `cap + 1`).
        size: u64,
        /// The cap.
        cap: u64,
    },
    /// The file is not UTF-8 text.
    #[error("{}: is not UTF-8 text (invalid byte at offset {offset})", .path.display())]
    NotText {
        /// The file.
        path: PathBuf,
        /// Offset of the first invalid byte.
        offset: usize,
    },
}

/// Reads the regular file at `path` as UTF-8 text, refusing anything that is not a regular
/// file (after following symbolic links) or is larger than `cap` bytes.
///
/// ```
/// use egait_rbd::text_file::{TextFileError, read_text_file, MAX_INPUT_BYTES};
///
/// let folder = std::env::temp_dir();
/// let err = read_text_file(&folder, MAX_INPUT_BYTES).unwrap_err();
/// assert!(matches!(err, TextFileError::NotARegularFile { kind: "a folder", .. }));
/// ```
pub fn read_text_file(path: &Path, cap: u64) -> Result<String, TextFileError> {
    let io = |source| TextFileError::Io { path: path.to_owned(), source };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(TextFileError::NotARegularFile { path: path.to_owned(), kind: kind_of(&meta) });
    }
    if meta.len() > cap {
        return Err(TextFileError::TooLarge { path: path.to_owned(), size: meta.len(), cap });
    }
    // The file may have changed between the check and the open: the opened file is checked
    // again, and read to at most one byte more than the cap, so a file that grew is still
    // refused, and so is one swapped for a FIFO or a device.
    let (file, opened) = open_regular_file(path)?;
    let mut bytes = Vec::with_capacity(opened.len().min(cap) as usize);
    file.take(cap + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > cap {
        return Err(TextFileError::TooLarge { path: path.to_owned(), size: bytes.len() as u64, cap });
    }
    String::from_utf8(bytes)
        .map_err(|e| TextFileError::NotText { path: path.to_owned(), offset: e.utf8_error().valid_up_to() })
}

/// Opens `path` for reading without blocking and checks that the opened file is a regular
/// file. A plain open of a FIFO waits for a writer (forever, if none comes), before any check
/// could run; `O_NONBLOCK` makes it return at once, and has no effect on reading a regular
/// file (POSIX: it only changes FIFOs, sockets and devices). Elsewhere than on unix, a plain
/// open: there, such files are not met at ordinary paths.
fn open_regular_file(path: &Path) -> Result<(std::fs::File, std::fs::Metadata), TextFileError> {
    let io = |source| TextFileError::Io { path: path.to_owned(), source };
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    let file = options.open(path).map_err(io)?;
    let opened = file.metadata().map_err(io)?;
    if !opened.is_file() {
        return Err(TextFileError::NotARegularFile { path: path.to_owned(), kind: kind_of(&opened) });
    }
    Ok((file, opened))
}

fn kind_of(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_dir() {
        return "a folder";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A character device that never ends (`/dev/zero`) is refused before any read.
    #[cfg(unix)]
    #[test]
    fn endless_devices_are_refused_without_reading() {
        let err = read_text_file(Path::new("/dev/zero"), MAX_INPUT_BYTES).unwrap_err();
        assert!(matches!(err, TextFileError::NotARegularFile { kind: "a device", .. }), "{err}");
    }

    /// A FIFO with no writer is refused at once by the open-and-check step (the one that
    /// guards against a file swapped for a FIFO after the path check): a plain open would
    /// block forever waiting for a writer. Run on a thread, so a regression fails the test
    /// (after a generous 20 s) instead of hanging it.
    #[cfg(unix)]
    #[test]
    fn a_fifo_without_writer_is_refused_without_blocking() {
        let dir = std::env::temp_dir().join(format!("egait-text-file-fifo-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fifo = dir.join("robot.urdf");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status().unwrap();
        assert!(made.success(), "mkfifo failed");
        let (send, receive) = std::sync::mpsc::channel();
        let path = fifo.clone();
        std::thread::spawn(move || {
            let result = open_regular_file(&path).map(|_| ());
            let _ = send.send(result);
        });
        let result = receive.recv_timeout(std::time::Duration::from_secs(20));
        std::fs::remove_dir_all(&dir).unwrap();
        match result {
            Ok(Err(TextFileError::NotARegularFile { kind, .. })) => assert_eq!(kind, "a FIFO (named pipe)"),
            Ok(other) => panic!("a FIFO was not refused: {other:?}"),
            Err(_) => panic!("opening a FIFO without a writer blocked"),
        }
    }

    /// A file over the cap is refused with its size; one at the cap is read whole.
    #[test]
    fn the_cap_is_exact() {
        let dir = std::env::temp_dir().join(format!("egait-text-file-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("ten.txt");
        std::fs::write(&path, "0123456789").unwrap();
        assert_eq!(read_text_file(&path, 10).unwrap(), "0123456789");
        let err = read_text_file(&path, 9).unwrap_err();
        assert!(matches!(err, TextFileError::TooLarge { size: 10, cap: 9, .. }), "{err}");
        std::fs::write(&path, [b'a', 0xff, b'b']).unwrap();
        let err = read_text_file(&path, 10).unwrap_err();
        assert!(matches!(err, TextFileError::NotText { offset: 1, .. }), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
