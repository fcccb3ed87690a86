//! Mesh-file errors (OBJ and MTL), naming the file and the line.

use std::path::{Path, PathBuf};

/// A mesh-file error, naming the file and, where known, the line.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}{}: {message}", file.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct MeshError {
    /// The file.
    pub file: PathBuf,
    /// The 1-based line, where known.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

/// The most ignored-statement warnings given for one file; the rest are counted.
pub const MAX_IGNORED_WARNINGS: usize = 8;

/// Warnings (`FILE:LINE: …`) about statements of `file` that are not read, the first
/// [`MAX_IGNORED_WARNINGS`] of them and a count of the rest (a file that is not an OBJ or
/// MTL at all, each of whose lines is a different statement, gives a few lines).
pub(crate) fn ignored_statements(
    file: &Path,
    what: &str,
    ignored: &[(usize, &str)],
) -> Vec<String> {
    let shown = ignored.iter().take(MAX_IGNORED_WARNINGS).map(|(line, key)| {
        format!(
            "{}:{line}: {what} statement `{key}` is not read and is ignored (first use)",
            file.display()
        )
    });
    let mut warnings: Vec<String> = shown.collect();
    if ignored.len() > MAX_IGNORED_WARNINGS {
        let more = ignored.len() - MAX_IGNORED_WARNINGS;
        warnings.push(format!(
            "{}: {more} more kinds of {what} statement are not read (is it an {what} file?)",
            file.display()
        ));
    }
    warnings
}
