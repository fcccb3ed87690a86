//! The HTTP endpoints (`docs/explorer-api.md`). Bodies are read as bytes and parsed here,
//! so a malformed one gets a 400 with a message in the user's words; every render runs on
//! the rayon pool (never on the I/O thread), behind [`App::slots`], and a request that a
//! newer one of the same page has superseded is answered 204 without rendering.

use super::document::Document;
use super::views::{self, Rgba};
use super::{probe, ApiError, App};
use crate::scene::{Renderer, Scene, Shading};
use crate::shadow::ShadowMaps;
use axum::body::{Body, Bytes};
use axum::extract::{DefaultBodyLimit, Query, State};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::Router;
use serde::Deserialize;
use serde_json::json;
use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Instant;

type Shared = State<Arc<App>>;

/// The page's files, embedded in the binary: its HTML, its style and its five scripts
/// (classic scripts sharing one scope, loaded in this order).
const INDEX_HTML: &str = include_str!("page/index.html");
const APP_CSS: &str = include_str!("page/app.css");
const SCRIPTS: [(&str, &str); 5] = [
    ("/document.js", include_str!("page/document.js")),
    ("/controls.js", include_str!("page/controls.js")),
    ("/equations.js", include_str!("page/equations.js")),
    ("/views.js", include_str!("page/views.js")),
    ("/app.js", include_str!("page/app.js")),
];

/// Every endpoint.
pub fn router(app: Arc<App>) -> Router {
    let limit = app.limits.max_body_bytes;
    let mut router = Router::new()
        .route("/", get(|| async { page("text/html; charset=utf-8", INDEX_HTML) }))
        .route("/app.css", get(|| async { page("text/css; charset=utf-8", APP_CSS) }));
    for (path, script) in SCRIPTS {
        router = router.route(
            path,
            get(move || async move { page("text/javascript; charset=utf-8", script) }),
        );
    }
    router
        .route("/api/schema", get(schema))
        .route("/api/scenes", get(scenes))
        .route("/api/scene", get(scene))
        .route("/api/upload", post(upload))
        .route("/api/render", post(render))
        .route("/api/inspect", post(inspect))
        .route("/api/profile", post(profile))
        .route("/api/export", post(export))
        .layer(DefaultBodyLimit::max(limit))
        .with_state(app)
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let status = StatusCode::from_u16(self.status).unwrap_or(StatusCode::INTERNAL_SERVER_ERROR);
        (status, [(header::CONTENT_TYPE, "text/plain; charset=utf-8")], self.message)
            .into_response()
    }
}

type Answer = Result<Response, ApiError>;

fn page(content_type: &'static str, text: &'static str) -> Response {
    ([(header::CONTENT_TYPE, content_type), (header::CACHE_CONTROL, "no-cache")], text)
        .into_response()
}

fn json_answer(value: &impl serde::Serialize) -> Answer {
    let body = serde_json::to_vec(value).map_err(|e| ApiError::internal(e.to_string()))?;
    Ok(([(header::CONTENT_TYPE, "application/json")], body).into_response())
}

/// A request body as `T`, or a 400 saying what is wrong with it.
fn parse<'a, T: Deserialize<'a>>(body: &'a [u8]) -> Result<T, ApiError> {
    serde_json::from_slice(body).map_err(|e| ApiError::bad(format!("request: {e}")))
}

/// Runs `work` on the rayon pool once a render slot is free, unless `stale()` says by
/// then that a newer request has superseded it (`Ok(None)`).
async fn on_pool<T: Send + 'static>(
    app: &App,
    stale: impl FnOnce() -> bool,
    work: impl FnOnce() -> Result<T, ApiError> + Send + 'static,
) -> Result<Option<T>, ApiError> {
    let _slot = app.slots.acquire().await.map_err(|_| ApiError::internal("shutting down"))?;
    if stale() {
        return Ok(None);
    }
    let (tx, rx) = tokio::sync::oneshot::channel();
    rayon::spawn(move || {
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(work));
        let _ = tx.send(result.unwrap_or_else(|_| Err(ApiError::internal("the render failed"))));
    });
    let result = rx.await.unwrap_or_else(|_| Err(ApiError::internal("the render was lost")));
    result.map(Some)
}

async fn schema(State(app): Shared) -> Answer {
    let methods: Vec<&str> = Shading::ALL.iter().map(|m| m.name()).collect();
    let keys = crate::scene::keys::schema_json()["keys"].take();
    json_answer(&json!({"keys": keys, "methods": methods, "limits": app.limits}))
}

async fn scenes(State(app): Shared) -> Answer {
    json_answer(&app.scenes())
}

#[derive(Deserialize)]
struct OriginQuery {
    origin: String,
}

async fn scene(State(app): Shared, Query(q): Query<OriginQuery>) -> Answer {
    json_answer(&app.open(&q.origin)?)
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Upload {
    files: BTreeMap<String, String>,
}

async fn upload(State(app): Shared, body: Bytes) -> Answer {
    let upload: Upload = parse(&body)?;
    let task = Arc::clone(&app);
    let doc = on_pool(&app, || false, move || task.upload(&upload.files)).await?;
    json_answer(&doc)
}

/// What `/api/render` draws.
#[derive(Deserialize, Clone, Copy, Debug, PartialEq)]
#[serde(rename_all = "lowercase")]
enum ViewKind {
    Image,
    Methods,
    Diff,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct View {
    kind: ViewKind,
    a: Option<Shading>,
    b: Option<Shading>,
    gain: Option<f32>,
    scale: Option<u32>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RenderRequest {
    origin: String,
    scene: serde_json::Value,
    view: View,
    #[serde(default)]
    session: String,
    #[serde(default)]
    seq: u64,
}

/// A rendered view and its headers.
struct Drawn {
    image: Rgba,
    ms: f64,
    diff: Option<(f32, f32)>,
}

async fn render(State(app): Shared, body: Bytes) -> Answer {
    let r: RenderRequest = parse(&body)?;
    let view = check_view(&r.view)?;
    if r.session.len() > 64 {
        return Err(ApiError::bad("session: at most 64 characters"));
    }
    let doc = Document { origin: r.origin, scene: r.scene };
    let (session, seq) = (r.session, r.seq);
    // Noted on arrival, checked again once a slot is free (a newer one may have come).
    let stale = || !session.is_empty() && app.is_superseded(&session, seq);
    stale();
    let task = Arc::clone(&app);
    match on_pool(&app, stale, move || draw(&task, &doc, view)).await? {
        None => Ok(StatusCode::NO_CONTENT.into_response()),
        Some(drawn) => Ok(raw(drawn)),
    }
}

/// A checked view: the kind, the two methods and gain of a difference, the scale.
type CheckedView = (ViewKind, (Shading, Shading), f32, u32);

fn check_view(v: &View) -> Result<CheckedView, ApiError> {
    let scale = v.scale.unwrap_or(1);
    if ![1, 2, 4, 8].contains(&scale) {
        return Err(ApiError::bad(format!("view.scale: must be 1, 2, 4 or 8, got {scale}")));
    }
    let gain = v.gain.unwrap_or(8.0);
    if !(gain > 0.0 && gain <= 1000.0) {
        return Err(ApiError::bad(format!("view.gain: must be in (0, 1000], got {gain}")));
    }
    let pair = (v.a.unwrap_or(Shading::Phong), v.b.unwrap_or(Shading::Gouraud));
    Ok((v.kind, pair, gain, scale))
}

fn draw(
    app: &App,
    doc: &Document,
    (kind, pair, gain, scale): CheckedView,
) -> Result<Drawn, ApiError> {
    let scene = app.scene(doc)?;
    let start = Instant::now();
    let raster = kind != ViewKind::Image || scene.render.renderer == Renderer::Raster;
    let maps = match raster {
        true => app.maps(doc, &scene),
        false => Default::default(),
    };
    let (image, diff) = match kind {
        ViewKind::Image => (app.image(doc, &scene, &maps, scale)?, None),
        ViewKind::Methods => (views::methods(&scene, &maps)?, None),
        ViewKind::Diff => {
            let (image, max, mean) = views::diff(&scene, &maps, pair, gain)?;
            (image, Some((max, mean)))
        }
    };
    Ok(Drawn { image, ms: start.elapsed().as_secs_f64() * 1e3, diff })
}

fn raw(drawn: Drawn) -> Response {
    let mut response = Response::builder()
        .header(header::CONTENT_TYPE, "application/octet-stream")
        .header("x-width", drawn.image.width)
        .header("x-height", drawn.image.height)
        .header("x-render-ms", format!("{:.2}", drawn.ms));
    if let Some((max, mean)) = drawn.diff {
        response = response
            .header("x-diff-max", format!("{max}"))
            .header("x-diff-mean", format!("{mean:.4}"));
    }
    response
        .body(Body::from(drawn.image.data))
        .unwrap_or_else(|e| ApiError::internal(e.to_string()).into_response())
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PixelRequest {
    origin: String,
    scene: serde_json::Value,
    x: u32,
    y: u32,
}

async fn inspect(State(app): Shared, body: Bytes) -> Answer {
    let r: PixelRequest = parse(&body)?;
    let doc = Document { origin: r.origin, scene: r.scene };
    let task = Arc::clone(&app);
    let work = move || {
        let scene = task.scene(&doc)?;
        let maps = task.maps(&doc, &scene);
        // The frame the image request rendered, if the state is the same.
        let pixels = task.linear(&doc, &scene, &maps, 1)?;
        probe::inspect(&scene, &maps, &pixels, r.x, r.y)
    };
    json_answer(&on_pool(&app, || false, work).await?)
}

/// `answer(scene, maps)` of `doc`'s scene and shadow maps, on the pool, as JSON.
async fn json_of_scene<T: serde::Serialize + Send + 'static>(
    app: &Arc<App>,
    doc: Document,
    answer: impl FnOnce(&Scene, &ShadowMaps) -> Result<T, ApiError> + Send + 'static,
) -> Answer {
    let task = Arc::clone(app);
    let work = move || {
        let scene = task.scene(&doc)?;
        answer(&scene, &task.maps(&doc, &scene))
    };
    json_answer(&on_pool(app, || false, work).await?)
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RowRequest {
    origin: String,
    scene: serde_json::Value,
    row: u32,
}

async fn profile(State(app): Shared, body: Bytes) -> Answer {
    let r: RowRequest = parse(&body)?;
    let doc = Document { origin: r.origin, scene: r.scene };
    json_of_scene(&app, doc, move |scene, maps| views::profile(scene, maps, r.row)).await
}

async fn export(State(app): Shared, body: Bytes) -> Answer {
    let doc: Document = parse(&body)?;
    let task = Arc::clone(&app);
    // Only a document that loads is exported: the file must render.
    let toml = on_pool(&app, || false, move || task.scene(&doc).and_then(|_| doc.to_toml()));
    let toml = toml.await?.unwrap_or_default();
    let headers = [
        (header::CONTENT_TYPE, "text/plain; charset=utf-8"),
        (header::CONTENT_DISPOSITION, "attachment; filename=\"scene.toml\""),
    ];
    Ok((headers, toml).into_response())
}
