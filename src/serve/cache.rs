//! What the explorer keeps between two states, so that a change rebuilds only what it
//! touches: the parsed scene of each recent document (an inspector click after a render
//! parses nothing), each object's world-space mesh while its geometry and transform keys
//! stay ([`MeshCache`]: a material edit re-tessellates nothing), the shadow maps, keyed
//! by what they are made of — the lights and the objects — so a material, camera, method
//! or display change reuses them, the mirrors' environment maps, keyed by everything but
//! the camera and the display stage (a camera drag around a mirror reuses them), and the
//! image's linear intensities, keyed by everything but the display stage, so a display
//! change (gamma, levels, halftone, dither) only applies the stage again.

use super::document::Document;
use super::ApiError;
use crate::lighting::Rgb;
use crate::scene::{MeshCache, Scene};
use crate::shade::environment::EnvMaps;
use crate::shadow::ShadowMaps;
use serde_json::Value;
use std::sync::{Arc, Mutex};

/// Parsed scenes kept (the page's newest states).
const SCENES: usize = 4;
/// Shadow-map sets kept.
const MAPS: usize = 2;
/// Linear images kept.
const FRAMES: usize = 2;
/// Environment-map sets kept.
const ENVS: usize = 2;
/// The largest linear image kept, in pixels (12 bytes each): larger ones are rendered
/// for every state.
pub const KEPT_LINEAR_PIXELS: u64 = 1 << 21;

/// The caches, each a short most-recent-first list (a state is one of a few recent ones).
#[derive(Default)]
pub struct Cache {
    meshes: MeshCache,
    scenes: Recent<Arc<Scene>>,
    maps: Recent<Arc<ShadowMaps>>,
    envs: Recent<Arc<EnvMaps>>,
    frames: Recent<Arc<Vec<Rgb>>>,
}

/// How often each cache answered without building, for tests and the benchmark.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Scenes parsed.
    pub scenes_built: u64,
    /// Shadow-map sets built.
    pub maps_built: u64,
    /// Environment-map sets built.
    pub envs_built: u64,
    /// Linear images rendered (into the cache).
    pub frames_built: u64,
}

impl Cache {
    /// The scene of `doc`, from `build` the first time.
    pub fn scene(
        &self,
        doc: &Document,
        build: impl FnOnce() -> Result<Scene, ApiError>,
    ) -> Result<Arc<Scene>, ApiError> {
        let key = format!("{}\n{}", doc.origin, doc.scene);
        self.scenes.get_or(key, SCENES, || build().map(Arc::new))
    }

    /// The shadow maps of `doc`'s lights and objects, from `build` the first time.
    pub fn maps(&self, doc: &Document, build: impl FnOnce() -> ShadowMaps) -> Arc<ShadowMaps> {
        let part = |key: &str| doc.scene.get(key).cloned().unwrap_or(Value::Null);
        let key = format!("{}\n{}\n{}", doc.origin, part("lights"), part("objects"));
        let built = self.maps.get_or(key, MAPS, || Ok::<_, ApiError>(Arc::new(build())));
        built.unwrap_or_default()
    }

    /// The environment maps of `doc`'s mirrors, from `build` the first time: every key but
    /// the `[camera]` and `[display]` tables' is part of what they are made of (the image
    /// size is not, but its background is; a size change rebuilds them, which is rare).
    pub fn envs(
        &self,
        doc: &Document,
        build: impl FnOnce() -> Result<EnvMaps, ApiError>,
    ) -> Result<Arc<EnvMaps>, ApiError> {
        let mut scene = doc.scene.clone();
        if let Some(table) = scene.as_object_mut() {
            table.remove("camera");
            table.remove("display");
        }
        let key = format!("{}\n{scene}", doc.origin);
        self.envs.get_or(key, ENVS, || build().map(Arc::new))
    }

    /// The linear image of `doc` at `1/scale` of its size (`pixels` pixels), from `build`
    /// the first time: every key but the `[display]` table's is part of what it is made of.
    pub fn linear(
        &self,
        doc: &Document,
        (scale, pixels): (u32, u64),
        build: impl FnOnce() -> Result<Vec<Rgb>, ApiError>,
    ) -> Result<Arc<Vec<Rgb>>, ApiError> {
        if pixels > KEPT_LINEAR_PIXELS {
            return build().map(Arc::new);
        }
        let mut scene = doc.scene.clone();
        if let Some(table) = scene.as_object_mut() {
            table.remove("display");
        }
        let key = format!("{}\n{scene}\n{scale}", doc.origin);
        self.frames.get_or(key, FRAMES, || build().map(Arc::new))
    }

    /// Objects' world-space meshes, kept while their geometry keys stay.
    pub fn meshes(&self) -> &MeshCache {
        &self.meshes
    }

    /// How many times each cache has built.
    pub fn counts(&self) -> Counts {
        Counts {
            scenes_built: self.scenes.built(),
            maps_built: self.maps.built(),
            envs_built: self.envs.built(),
            frames_built: self.frames.built(),
        }
    }
}

/// A most-recent-first list of `(key, value)`.
struct Recent<T> {
    entries: Mutex<Vec<(String, T)>>,
    built: std::sync::atomic::AtomicU64,
}

impl<T> Default for Recent<T> {
    fn default() -> Self {
        Recent { entries: Mutex::new(Vec::new()), built: Default::default() }
    }
}

impl<T: Clone> Recent<T> {
    /// The value of `key`, or `build`'s (kept, the oldest of `capacity` dropped). The
    /// lock is not held while building: two requests for one new state may both build.
    fn get_or<E>(
        &self,
        key: String,
        capacity: usize,
        build: impl FnOnce() -> Result<T, E>,
    ) -> Result<T, E> {
        if let Some(value) = self.find(&key) {
            return Ok(value);
        }
        let value = build()?;
        self.built.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let mut entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
        entries.insert(0, (key, value.clone()));
        entries.truncate(capacity);
        Ok(value)
    }

    fn find(&self, key: &str) -> Option<T> {
        let mut entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
        let i = entries.iter().position(|(k, _)| k == key)?;
        let entry = entries.remove(i);
        let value = entry.1.clone();
        entries.insert(0, entry);
        Some(value)
    }

    fn built(&self) -> u64 {
        self.built.load(std::sync::atomic::Ordering::Relaxed)
    }
}
