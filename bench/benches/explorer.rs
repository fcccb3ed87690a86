//! The explorer's input-to-pixels latency and frame rate during a slider drag.
//!
//! A simulated page drags one slider for [`DRAG`]: an input event every 1/60 s, each a new
//! state of the document; like the page, at most one render is in flight, and when it
//! returns the newest state is sent (latest wins, stale states are never sent). For each
//! image received, the latency is the time from the input event whose state it shows to
//! its last byte; the frame rate is images received per second of drag. The server runs
//! in this process on loopback, as `illum serve` would, at the default scene's 800×600.
//! Not counted: the browser's `putImageData` of the bytes (about a millisecond).
//!
//! `cargo bench -p illum-bench --bench explorer`

use illum::serve::{Config, Server};
use illum_bench::{default_document, post, quantile, render_body};
use serde_json::{json, Value};
use std::time::{Duration, Instant};

/// How long each slider is dragged.
const DRAG: Duration = Duration::from_secs(4);
/// Input events per second (a 60 Hz display's pointer events).
const EVENTS_PER_SECOND: f64 = 60.0;

/// The document at drag position `t` in [0, 1], from the drag's first document.
type State = Box<dyn Fn(&Value, f64) -> Value>;

/// One drag: the document at drag position `t` in [0, 1].
struct Drag {
    name: &'static str,
    state: State,
}

fn with(doc: &Value, change: impl FnOnce(&mut Value)) -> Value {
    let mut doc = doc.clone();
    change(&mut doc["scene"]);
    doc
}

/// Dragging the porcelain's `n_s` from 5 to 200 under `method`.
fn ns_under(method: &'static str) -> State {
    Box::new(move |d, t| {
        with(d, |s| {
            s["render"]["shading"] = json!(method);
            s["materials"]["porcelain"]["ns"] = json!(5.0 + 195.0 * t)
        })
    })
}

fn drags() -> Vec<Drag> {
    vec![
        Drag {
            name: "Phong, n_s 5 → 200",
            state: Box::new(|d, t| {
                with(d, |s| s["materials"]["porcelain"]["ns"] = json!(5.0 + 195.0 * t))
            }),
        },
        Drag {
            name: "Phong, camera fov_y 30° → 50°",
            state: Box::new(|d, t| with(d, |s| s["camera"]["fov_y"] = json!(30.0 + 20.0 * t))),
        },
        Drag {
            name: "Phong, display gamma 1 → 2.6",
            state: Box::new(|d, t| {
                with(d, |s| s["display"] = json!({"transfer": "gamma", "gamma": 1.0 + 1.6 * t}))
            }),
        },
        Drag { name: "Gouraud, n_s 5 → 200", state: ns_under("gouraud") },
        Drag { name: "fast Phong, n_s 5 → 200", state: ns_under("fast-phong") },
        Drag { name: "flat, n_s 5 → 200", state: ns_under("flat") },
        Drag {
            name: "Phong, light 0 x −4 → 0 (maps rebuilt)",
            state: Box::new(|d, t| {
                with(d, |s| s["lights"][0]["position"][0] = json!(-4.0 + 4.0 * t))
            }),
        },
    ]
}

/// What one drag measured.
struct Measured {
    frames: usize,
    fps: f64,
    latency: (f64, f64),
    render: f64,
}

fn drag(addr: std::net::SocketAddr, doc: &Value, d: &Drag, session: &str) -> Measured {
    let events = (DRAG.as_secs_f64() * EVENTS_PER_SECOND) as u64;
    let event_time = |k: u64| Duration::from_secs_f64(k as f64 / EVENTS_PER_SECOND);
    let (mut latencies, mut renders) = (Vec::new(), Vec::new());
    let start = Instant::now();
    let mut shown = None;
    while shown != Some(events - 1) {
        let now = start.elapsed();
        let newest = ((now.as_secs_f64() * EVENTS_PER_SECOND) as u64).min(events - 1);
        if shown == Some(newest) {
            std::thread::sleep(event_time(newest + 1).saturating_sub(now));
            continue;
        }
        let state = (d.state)(doc, newest as f64 / (events - 1) as f64);
        let reply = post(addr, "/api/render", &render_body(&state, session, newest)).unwrap();
        assert_eq!((reply.status, reply.body.len()), (200, 800 * 600 * 4), "{}", d.name);
        latencies.push((start.elapsed() - event_time(newest)).as_secs_f64() * 1e3);
        renders.extend(reply.render_ms);
        shown = Some(newest);
    }
    let seconds = start.elapsed().as_secs_f64();
    let frames = latencies.len();
    let latency = (quantile(&mut latencies, 0.5), quantile(&mut latencies, 0.95));
    Measured { frames, fps: frames as f64 / seconds, latency, render: quantile(&mut renders, 0.5) }
}

/// The median milliseconds of `f` over 11 runs after one warm-up.
fn ms<T>(mut f: impl FnMut() -> T) -> f64 {
    illum::bench::median_ms(11, &mut f)
}

/// Where one state's time goes on the server, stage by stage (the default scene).
fn stages() {
    use illum::scene::{parse, parse_with, Format, MeshCache, Options, DEFAULT_SCENE};
    use illum::serve::views;
    use illum::shadow::ShadowMaps;
    let origin = std::path::Path::new("scenes/default.toml");
    let scene = parse(DEFAULT_SCENE, origin, Format::Toml).unwrap();
    let cache = MeshCache::default();
    let cached = Options { meshes: Some(&cache), ..Options::default() };
    let maps = ShadowMaps::build(&scene);
    let none = ShadowMaps::none();
    let pixels = views::linear(&scene, &maps, None).unwrap();
    println!("| stage (default scene, 800×600) | median ms |");
    println!("|---|---|");
    let rows: [(&str, f64); 6] = [
        ("parse and tessellate", ms(|| parse(DEFAULT_SCENE, origin, Format::Toml).unwrap())),
        (
            "parse, meshes from the cache",
            ms(|| parse_with(DEFAULT_SCENE, origin, Format::Toml, &cached).unwrap()),
        ),
        ("build both shadow maps", ms(|| ShadowMaps::build(&scene))),
        ("Phong frame, maps given", ms(|| views::linear(&scene, &maps, None).unwrap())),
        ("Phong frame, no shadows", ms(|| views::linear(&scene, &none, None).unwrap())),
        ("display stage (linear)", ms(|| views::displayed(&scene, &pixels).unwrap())),
    ];
    for (stage, median) in rows {
        println!("| {stage} | {median:.1} |");
    }
    println!();
}

fn main() {
    stages();
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..").into();
    let config = Config { root, port: 0, ..Config::default() };
    let server = Server::bind(&config).expect("bind").spawn().expect("spawn");
    let doc = default_document(server.addr);
    println!("the default scene at 800×600, {} s drags at {EVENTS_PER_SECOND} events/s, {} rayon threads", DRAG.as_secs(), rayon::current_num_threads());
    println!(
        "| drag | frames | fps | latency median ms | latency p95 ms | server render median ms |"
    );
    println!("|---|---|---|---|---|---|");
    for (i, d) in drags().iter().enumerate() {
        // The first state of each drag (its scene parsed, its maps built) is not timed.
        post(server.addr, "/api/render", &render_body(&(d.state)(&doc, 0.0), "warm", i as u64))
            .unwrap();
        let m = drag(server.addr, &doc, d, &format!("drag-{i}"));
        println!(
            "| {} | {} | {:.1} | {:.1} | {:.1} | {:.1} |",
            d.name, m.frames, m.fps, m.latency.0, m.latency.1, m.render
        );
    }
}
