//! [`MeshCache`]: objects' world-space meshes kept between parses of similar scenes, so
//! that an interactive editor (`illum serve`) re-tessellates only the objects whose
//! geometry or transform changed — a material, a light or the camera changing leaves
//! every mesh as it was.

use super::check::Checked;
use super::objects::Part;
use std::sync::{Arc, Mutex};

/// The most triangles the cache holds in all (the oldest entries leave beyond it).
pub const MAX_CACHED_TRIANGLES: u64 = 8_000_000;

/// Objects' parts by what they are made of (the scene file's folder and the object's
/// geometry and transform keys, as written); most recently used first.
#[derive(Default)]
pub struct MeshCache {
    entries: Mutex<Vec<(String, Arc<Vec<Part>>)>>,
}

impl MeshCache {
    /// The parts of `key`, built by `build` the first time.
    pub(crate) fn get_or(
        &self,
        key: String,
        build: impl FnOnce() -> Checked<Vec<Part>>,
    ) -> Checked<Arc<Vec<Part>>> {
        let mut entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(i) = entries.iter().position(|(k, _)| *k == key) {
            let entry = entries.remove(i);
            let parts = Arc::clone(&entry.1);
            entries.insert(0, entry);
            return Ok(parts);
        }
        drop(entries); // not held while building
        let parts = Arc::new(build()?);
        let mut entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
        entries.insert(0, (key, Arc::clone(&parts)));
        let mut total = 0;
        entries.retain(|(_, p)| {
            total += p.iter().map(|(_, m, _)| m.triangles.len() as u64).sum::<u64>();
            total <= MAX_CACHED_TRIANGLES
        });
        Ok(parts)
    }

    /// How many objects' parts it holds.
    pub fn len(&self) -> usize {
        self.entries.lock().map_or(0, |e| e.len())
    }

    /// Whether it holds none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
