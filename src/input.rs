//! Reading input files within bounds: every file the program reads (a scene, an OBJ, an
//! MTL, a PNG for `illum plot scanline`) goes through [`read`], which reads only a regular
//! file (after following symlinks: a FIFO, a device such as `/dev/zero`, a directory or a
//! socket is refused without blocking) of at most its kind's documented size
//! ([`Kind::limit`], listed in `docs/scene-format.md`). The size is checked on the opened
//! file before reading, and the read itself stops one byte past the limit, so a file
//! growing while it is read cannot exceed it either.

use std::fmt;
use std::fs::File;
use std::io::Read;
use std::path::{Path, PathBuf};

/// The largest scene file (TOML or JSON) read, in bytes.
pub const MAX_SCENE_BYTES: u64 = 16 << 20;
/// The largest OBJ file read, in bytes.
pub const MAX_OBJ_BYTES: u64 = 512 << 20;
/// The largest MTL file read, in bytes.
pub const MAX_MTL_BYTES: u64 = 16 << 20;
/// The largest PNG image read (`illum plot scanline`), in bytes.
pub const MAX_IMAGE_BYTES: u64 = 256 << 20;

/// What kind of file is read: each has its own size limit and name in messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A scene file, TOML or JSON.
    Scene,
    /// An OBJ mesh file.
    Obj,
    /// An MTL material library.
    Mtl,
    /// A PNG image read as data.
    Image,
}

impl Kind {
    /// The most bytes a file of this kind may hold.
    pub const fn limit(self) -> u64 {
        match self {
            Kind::Scene => MAX_SCENE_BYTES,
            Kind::Obj => MAX_OBJ_BYTES,
            Kind::Mtl => MAX_MTL_BYTES,
            Kind::Image => MAX_IMAGE_BYTES,
        }
    }

    /// The kind's name in messages.
    pub const fn name(self) -> &'static str {
        match self {
            Kind::Scene => "scene file",
            Kind::Obj => "OBJ file",
            Kind::Mtl => "MTL file",
            Kind::Image => "image",
        }
    }
}

/// A file that cannot be read: which, where in it (for text that is not UTF-8), and why.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{}{}: {message}", file.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct ReadError {
    /// The file, as given.
    pub file: PathBuf,
    /// The 1-based line, for text that is not UTF-8.
    pub line: Option<usize>,
    /// What is wrong, without the file's name.
    pub message: String,
    /// Whether the file does not exist (an optional file, such as an MTL, may be absent).
    pub not_found: bool,
}

impl ReadError {
    fn new(file: &Path, message: impl fmt::Display) -> Self {
        ReadError { file: file.into(), line: None, message: message.to_string(), not_found: false }
    }
}

/// The bytes of the regular file at `path`, at most `kind`'s [`Kind::limit`].
pub fn read(path: &Path, kind: Kind) -> Result<Vec<u8>, ReadError> {
    let file = open(path).map_err(|e| ReadError {
        not_found: e.kind() == std::io::ErrorKind::NotFound,
        ..ReadError::new(path, format_args!("cannot read the {}: {e}", kind.name()))
    })?;
    let meta = file.metadata().map_err(|e| ReadError::new(path, e))?;
    if !meta.is_file() {
        let what = file_type(&meta.file_type());
        let message = format!("cannot read the {}: {what}, not a regular file", kind.name());
        return Err(ReadError::new(path, message));
    }
    let limit = kind.limit();
    let too_large = |size: u64| {
        let message =
            format!("the {} is {size} bytes, more than the limit of {limit} bytes", kind.name());
        ReadError::new(path, message)
    };
    if meta.len() > limit {
        return Err(too_large(meta.len()));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(limit + 1).read_to_end(&mut bytes).map_err(|e| ReadError::new(path, e))?;
    if bytes.len() as u64 > limit {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

/// The text of the regular file at `path` as [`read`] reads it, which must be UTF-8 (a
/// byte-order mark is dropped); the error of other bytes names their line and byte offset.
pub fn read_text(path: &Path, kind: Kind) -> Result<String, ReadError> {
    let bytes = read(path, kind)?;
    let bytes = bytes.strip_prefix(b"\xef\xbb\xbf").map(<[u8]>::to_vec).unwrap_or(bytes);
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let line = 1 + bytes[..at].iter().filter(|&&b| b == b'\n').count();
        let message =
            format!("not UTF-8 text: invalid byte 0x{:02x} at byte offset {at}", bytes[at]);
        ReadError { line: Some(line), ..ReadError::new(path, message) }
    })
}

/// Opens `path` for reading without blocking on a FIFO with no writer (the type is
/// checked on the opened file, so it cannot change between the check and the read).
fn open(path: &Path) -> std::io::Result<File> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    std::os::unix::fs::OpenOptionsExt::custom_flags(&mut options, libc::O_NONBLOCK);
    options.open(path)
}

/// What a file that is not a regular file is, in words.
fn file_type(t: &std::fs::FileType) -> &'static str {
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
    if t.is_dir() {
        "a directory"
    } else {
        "not a file"
    }
}
