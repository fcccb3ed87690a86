//! The server's state: the served folder and its scenes, the uploads, the caches, the
//! newest request of each page (latest wins) and the render slots.

use super::cache::Cache;
use super::document::{inside, Document};
use super::{ApiError, Config, Limits, RENDER_SLOTS};
use crate::scene::{self, Format, Scene};
use crate::shade::environment::{self, EnvMaps};
use crate::shade::PixelPath;
use crate::shadow::ShadowMaps;
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

/// The embedded default scene's origin.
pub const DEFAULT_ORIGIN: &str = "default.toml";

/// The most uploads kept (the oldest is removed beyond it).
const MAX_UPLOADS: u64 = 32;

/// The most pages whose newest request is remembered.
const MAX_SESSIONS: usize = 4096;

/// One scene the page can open.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SceneEntry {
    /// What the page shows (`"teapot"`).
    pub name: String,
    /// Its origin (`"teapot.toml"`).
    pub origin: String,
}

/// A scene file and the folder its meshes must be inside.
struct Place {
    file: PathBuf,
    root: PathBuf,
}

/// Everything the handlers share.
pub struct App {
    /// What one request may ask.
    pub limits: Limits,
    /// The served folder (canonical): its scenes and their meshes, and no file outside it.
    root: PathBuf,
    /// The scenes the page can open, the one it opens first.
    scenes: Vec<SceneEntry>,
    /// Where uploads are kept, one numbered folder each (removed when the server stops).
    uploads: PathBuf,
    next_upload: AtomicU64,
    /// Parsed scenes and shadow maps of recent states.
    pub cache: Cache,
    sessions: Mutex<HashMap<String, u64>>,
    /// At most [`RENDER_SLOTS`] renders at a time.
    pub slots: tokio::sync::Semaphore,
}

impl App {
    /// The state for `config`: its scene checked (an invalid one, or one outside the
    /// served folder, fails here).
    pub fn new(config: &Config) -> anyhow::Result<App> {
        let root = config
            .root
            .canonicalize()
            .map_err(|e| anyhow::anyhow!("the served folder {}: {e}", config.root.display()))?;
        let first = match &config.scene {
            Some(path) => {
                scene::load(path)?;
                let real = path.canonicalize()?;
                let relative = real.strip_prefix(&root).map_err(|_| {
                    let (scene, root) = (path.display(), config.root.display());
                    anyhow::anyhow!("{scene} is not inside the served folder {root} (--root)")
                })?;
                Some(relative.to_string_lossy().replace('\\', "/"))
            }
            None => None,
        };
        let scenes = list_scenes(&root, first);
        // One folder per server (tests run several in one process).
        static SERVERS: AtomicU64 = AtomicU64::new(0);
        let n = SERVERS.fetch_add(1, Ordering::Relaxed);
        let uploads = std::env::temp_dir().join(format!("illum-serve-{}-{n}", std::process::id()));
        // An empty folder for the documents that have none (the embedded default).
        std::fs::create_dir_all(uploads.join("none"))?;
        Ok(App {
            limits: config.limits,
            root,
            scenes,
            uploads,
            next_upload: AtomicU64::new(0),
            cache: Cache::default(),
            sessions: Mutex::new(HashMap::new()),
            slots: tokio::sync::Semaphore::new(RENDER_SLOTS),
        })
    }

    /// The scenes the page can open, the first the one it opens.
    pub fn scenes(&self) -> &[SceneEntry] {
        &self.scenes
    }

    /// The document of a scene the page can open.
    pub fn open(&self, origin: &str) -> Result<Document, ApiError> {
        let Some(place) = self.locate(origin)? else {
            return Document::from_text(origin, scene::DEFAULT_SCENE, Format::Toml);
        };
        let format = Format::from_path(&place.file).unwrap_or(Format::Toml);
        let text = crate::input::read_text(&place.file, crate::input::Kind::Scene)
            .map_err(|e| ApiError::bad(format!("{origin}: {}", e.message)))?;
        Document::from_text(origin, &text, format)
    }

    /// Where an origin's file is (`None` for the embedded default).
    fn locate(&self, origin: &str) -> Result<Option<Place>, ApiError> {
        let unknown = || ApiError::not_found(format!("unknown scene origin `{origin}`"));
        if let Some(rest) = origin.strip_prefix("upload/") {
            let (n, name) = rest.split_once('/').ok_or_else(unknown)?;
            let n: u64 = n.parse().map_err(|_| unknown())?;
            let root = self.uploads.join(n.to_string());
            let file = inside(&root, &root, Path::new(name)).map_err(|_| unknown())?;
            return Ok(Some(Place { file, root }));
        }
        if !self.scenes.iter().any(|s| s.origin == origin) {
            return Err(unknown());
        }
        if origin == DEFAULT_ORIGIN && !self.root.join(origin).is_file() {
            return Ok(None);
        }
        let file = inside(&self.root, &self.root, Path::new(origin)).map_err(|_| unknown())?;
        Ok(Some(Place { file, root: self.root.clone() }))
    }

    /// The scene of `doc`, parsed once per distinct document.
    pub fn scene(&self, doc: &Document) -> Result<Arc<Scene>, ApiError> {
        let (folder, root) = match self.locate(&doc.origin)? {
            Some(place) => (place.file.parent().unwrap_or(&place.root).to_path_buf(), place.root),
            None => (self.uploads.join("none"), self.uploads.join("none")),
        };
        let meshes = self.cache.meshes();
        self.cache.scene(doc, || doc.to_scene((&folder, &root), &self.limits, meshes))
    }

    /// `doc`'s image at `1/scale` of its size, its linear intensities rendered once while
    /// every key but the display stage's stays ([`super::cache::Cache::linear`]).
    pub fn image(
        &self,
        doc: &Document,
        scene: &Scene,
        maps: &ShadowMaps,
        scale: u32,
    ) -> Result<super::views::Rgba, ApiError> {
        super::views::image_from(scene, scale, |s| self.linear(doc, s, maps, scale))
    }

    /// The linear intensities of `scene`, `doc`'s scene at `1/scale` of its size, rendered
    /// once while every key but the display stage's stays: the image's and the pixel
    /// inspector's (at `scale` 1) are the same.
    pub fn linear(
        &self,
        doc: &Document,
        scene: &Scene,
        maps: &ShadowMaps,
        scale: u32,
    ) -> Result<Arc<Vec<crate::lighting::Rgb>>, ApiError> {
        let pixels = scene.image.width as u64 * scene.image.height as u64;
        self.cache.linear(doc, (scale, pixels), || {
            let envs = self.envs(doc, scene, maps)?;
            super::views::linear(scene, maps, envs.as_deref())
        })
    }

    /// The environment maps of `scene`'s mirrors, built once while everything but `doc`'s
    /// camera and display stage stays; `None` without mirrors or for the ray tracer.
    fn envs(
        &self,
        doc: &Document,
        scene: &Scene,
        maps: &ShadowMaps,
    ) -> Result<Option<Arc<EnvMaps>>, ApiError> {
        let raster = scene.render.renderer == crate::scene::Renderer::Raster;
        if !raster || environment::mirror_count(scene) == 0 {
            return Ok(None);
        }
        let build = || {
            crate::shade::render::environment_maps(scene, maps, PixelPath::Wide)
                .map_err(|e| ApiError::bad(e.to_string()))
        };
        self.cache.envs(doc, build).map(Some)
    }

    /// The shadow maps of `scene`, built once while `doc`'s lights and objects stay.
    pub fn maps(&self, doc: &Document, scene: &Scene) -> Arc<ShadowMaps> {
        self.cache.maps(doc, || ShadowMaps::build(scene))
    }

    /// Keeps uploaded files in a folder of their own; the document of the scene among
    /// them (exactly one `.toml` or `.json`), checked to load.
    pub fn upload(&self, files: &BTreeMap<String, String>) -> Result<Document, ApiError> {
        let scenes: Vec<&String> =
            files.keys().filter(|n| Format::from_path(Path::new(n)).is_some()).collect();
        let [scene_name] = scenes[..] else {
            return Err(ApiError::bad("an upload needs exactly one scene file (.toml or .json)"));
        };
        for name in files.keys() {
            check_upload_name(name)?;
        }
        let n = self.next_upload.fetch_add(1, Ordering::Relaxed);
        if n >= MAX_UPLOADS {
            let _ = std::fs::remove_dir_all(self.uploads.join((n - MAX_UPLOADS).to_string()));
        }
        let folder = self.uploads.join(n.to_string());
        std::fs::create_dir_all(&folder).map_err(|e| ApiError::internal(e.to_string()))?;
        for (name, text) in files {
            std::fs::write(folder.join(name), text)
                .map_err(|e| ApiError::internal(format!("cannot keep {name}: {e}")))?;
        }
        let doc = self.open(&format!("upload/{n}/{scene_name}"))?;
        self.scene(&doc)?;
        Ok(doc)
    }

    /// Notes request `seq` of page `session`; whether a newer one was already seen.
    pub fn is_superseded(&self, session: &str, seq: u64) -> bool {
        let mut sessions = self.sessions.lock().unwrap_or_else(|e| e.into_inner());
        if sessions.len() >= MAX_SESSIONS && !sessions.contains_key(session) {
            sessions.clear();
        }
        let newest = sessions.entry(session.to_string()).or_insert(seq);
        *newest = (*newest).max(seq);
        seq < *newest
    }
}

impl Drop for App {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.uploads);
    }
}

/// An uploaded file's name: a plain file name of a scene, mesh or material library.
fn check_upload_name(name: &str) -> Result<(), ApiError> {
    let plain = !name.is_empty()
        && !name.starts_with('.')
        && name.chars().all(|c| c.is_ascii_alphanumeric() || "-_. ".contains(c));
    let ext = Path::new(name).extension().and_then(|e| e.to_str()).unwrap_or("");
    let known = ["toml", "json", "obj", "mtl"].contains(&ext.to_ascii_lowercase().as_str());
    if plain && known {
        return Ok(());
    }
    Err(ApiError::bad(format!(
        "{name:?}: an uploaded file needs a plain name (letters, digits, `-_. `) ending in \
         .toml, .json, .obj or .mtl"
    )))
}

/// The scene files of the served folder and of its `scenes/` (the embedded default when
/// neither has a `default.toml`), `first` first.
fn list_scenes(root: &Path, first: Option<String>) -> Vec<SceneEntry> {
    let files = |dir: &str| {
        let entries = std::fs::read_dir(root.join(dir)).into_iter().flatten().flatten();
        let names = entries
            .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
            .filter_map(|e| e.file_name().into_string().ok())
            .filter(|n| Format::from_path(Path::new(n)).is_some());
        let prefix = if dir.is_empty() { String::new() } else { format!("{dir}/") };
        names.map(move |n| format!("{prefix}{n}")).collect::<Vec<_>>()
    };
    // The scenes of `scenes/` when there is one (the project's own layout), else the
    // folder's own: a TOML file of the folder itself is more often something else.
    let mut origins = match root.join("scenes").is_dir() {
        true => files("scenes"),
        false => files(""),
    };
    origins.sort();
    let default = ["scenes/default.toml", DEFAULT_ORIGIN]
        .into_iter()
        .find(|d| origins.iter().any(|o| o == d));
    if default.is_none() {
        origins.push(DEFAULT_ORIGIN.to_string());
    }
    let first = first.unwrap_or_else(|| default.unwrap_or(DEFAULT_ORIGIN).to_string());
    if !origins.contains(&first) {
        origins.push(first.clone());
    }
    origins.sort_by_key(|o| *o != first);
    let name = |o: &str| {
        let file = o.rsplit('/').next().unwrap_or(o);
        file.rsplit_once('.').map_or(file, |(stem, _)| stem).to_string()
    };
    origins.into_iter().map(|origin| SceneEntry { name: name(&origin), origin }).collect()
}
