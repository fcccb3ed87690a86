//! The explorer's server (`illum serve`) over real HTTP on loopback: what it draws is
//! what `illum render` draws of the exported TOML, what it keeps between states, and how
//! it answers bad and hostile input (a 400 naming the key, never a panic or a hang).

use illum::serve::{Config, Running, Server};
use serde_json::{json, Value};
use std::io::{Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};

/// An answer: the status, the headers (names lower-case) and the body.
struct Reply {
    status: u16,
    headers: Vec<(String, String)>,
    body: Vec<u8>,
}

impl Reply {
    fn header(&self, name: &str) -> Option<&str> {
        self.headers.iter().find(|(n, _)| n == name).map(|(_, v)| v.as_str())
    }
    fn text(&self) -> String {
        String::from_utf8_lossy(&self.body).into_owned()
    }
    fn json(&self) -> Value {
        serde_json::from_slice(&self.body).unwrap_or_else(|e| panic!("{e}: {}", self.text()))
    }
}

/// One HTTP/1.1 request on a new connection.
fn http(server: &Running, method: &str, path: &str, body: &[u8]) -> Reply {
    let mut stream = TcpStream::connect(server.addr).unwrap();
    let head = format!(
        "{method} {path} HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Type: \
         application/json\r\nContent-Length: {}\r\n\r\n",
        body.len()
    );
    stream.write_all(head.as_bytes()).unwrap();
    // The server may answer (413) before reading a large body: a failed write is fine.
    let _ = stream.write_all(body);
    let mut raw = Vec::new();
    stream.read_to_end(&mut raw).unwrap();
    let end = raw.windows(4).position(|w| w == b"\r\n\r\n").expect("a complete answer");
    let head = String::from_utf8_lossy(&raw[..end]).into_owned();
    let mut lines = head.lines();
    let status = lines.next().unwrap().split(' ').nth(1).unwrap().parse().unwrap();
    let headers = lines
        .filter_map(|l| l.split_once(':'))
        .map(|(n, v)| (n.trim().to_ascii_lowercase(), v.trim().to_string()))
        .collect();
    Reply { status, headers, body: raw[end + 4..].to_vec() }
}

fn post(server: &Running, path: &str, body: &Value) -> Reply {
    http(server, "POST", path, body.to_string().as_bytes())
}

fn project() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn start_in(root: &Path) -> Running {
    let config = Config { root: root.to_path_buf(), port: 0, ..Config::default() };
    Server::bind(&config).unwrap().spawn().unwrap()
}

fn start() -> Running {
    start_in(&project())
}

/// The default scene's document at a small size.
fn small_default(server: &Running) -> Value {
    let mut doc = http(server, "GET", "/api/scene?origin=scenes/default.toml", b"").json();
    doc["scene"]["image"]["width"] = json!(160);
    doc["scene"]["image"]["height"] = json!(120);
    doc
}

fn render_request(doc: &Value, view: Value) -> Value {
    json!({"origin": doc["origin"], "scene": doc["scene"], "view": view})
}

#[test]
fn page_and_scenes_are_served() {
    let server = start();
    let page = http(&server, "GET", "/", b"");
    assert_eq!(page.status, 200);
    assert!(page.text().contains("<html"), "{}", page.text());
    for asset in
        ["/app.css", "/document.js", "/controls.js", "/equations.js", "/views.js", "/app.js"]
    {
        assert_eq!(http(&server, "GET", asset, b"").status, 200, "{asset}");
    }
    let scenes = http(&server, "GET", "/api/scenes", b"").json();
    assert_eq!(scenes[0]["origin"], "scenes/default.toml");
    assert!(scenes.as_array().unwrap().iter().any(|s| s["origin"] == "scenes/teapot.toml"));
    let schema = http(&server, "GET", "/api/schema", b"").json();
    assert_eq!(schema["methods"], json!(["flat", "gouraud", "phong", "fast-phong"]));
    assert_eq!(schema["limits"]["max_lights"], 16);
    let keys = schema["keys"].as_array().unwrap();
    let attenuation = keys.iter().find(|k| k["section"] == "lights" && k["name"] == "attenuation");
    assert_eq!(attenuation.unwrap()["kind"]["len"], 3);
}

/// What `illum render` does with a scene file: the renderer, then the display stage.
fn render_file(path: &Path) -> illum::output::Image8 {
    let scene = illum::scene::load(path).unwrap();
    let maps = illum::shadow::ShadowMaps::build(&scene);
    let pixels = illum::serve::views::linear(&scene, &maps, None).unwrap();
    illum::serve::views::displayed(&scene, &pixels).unwrap()
}

#[test]
fn the_exported_toml_renders_the_page_image_exactly() {
    let server = start();
    let mut doc = small_default(&server);
    doc["scene"]["materials"]["porcelain"]["ns"] = json!(7.5);
    doc["scene"]["display"] = json!({"transfer": "gamma", "gamma": 2.2});
    let image = post(&server, "/api/render", &render_request(&doc, json!({"kind": "image"})));
    assert_eq!(image.status, 200, "{}", image.text());
    assert_eq!((image.header("x-width"), image.header("x-height")), (Some("160"), Some("120")));
    let toml = post(&server, "/api/export", &doc);
    assert_eq!(toml.status, 200, "{}", toml.text());
    // The exported file sits where the scene came from, so relative paths still resolve.
    let path = project().join("scenes").join(format!("exported-{}.toml", std::process::id()));
    std::fs::write(&path, toml.text()).unwrap();
    let file = render_file(&path);
    std::fs::remove_file(&path).unwrap();
    let rgb: Vec<u8> = image.body.chunks(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
    assert_eq!(file.data.len(), rgb.len());
    let differ = file.data.iter().zip(&rgb).filter(|(a, b)| a != b).count();
    assert_eq!(differ, 0, "{differ} bytes differ between the page and the exported file");
}

#[test]
fn a_material_or_camera_change_keeps_the_shadow_maps() {
    let server = start();
    let mut doc = small_default(&server);
    let view = json!({"kind": "image"});
    assert_eq!(post(&server, "/api/render", &render_request(&doc, view.clone())).status, 200);
    let first = server.app.cache.counts();
    for ns in [5, 20, 100] {
        doc["scene"]["materials"]["porcelain"]["ns"] = json!(ns);
        doc["scene"]["camera"]["fov_y"] = json!(30 + ns / 10);
        assert_eq!(post(&server, "/api/render", &render_request(&doc, view.clone())).status, 200);
    }
    let after = server.app.cache.counts();
    assert_eq!(after.maps_built, first.maps_built, "the maps were rebuilt");
    assert_eq!(after.scenes_built, first.scenes_built + 3);
    // Moving a light rebuilds them.
    doc["scene"]["lights"][0]["position"] = json!([-3.0, 5.0, 4.0]);
    assert_eq!(post(&server, "/api/render", &render_request(&doc, view)).status, 200);
    assert_eq!(server.app.cache.counts().maps_built, first.maps_built + 1);
}

/// A mirror's environment maps do not depend on the camera: a camera drag reuses them,
/// and the image equals a fresh server's (which builds them); a material change rebuilds
/// them (the mirror shows the other objects' shading).
#[test]
fn a_camera_change_keeps_the_environment_maps() {
    let server = start();
    let mut doc = http(&server, "GET", "/api/scene?origin=scenes/mirror.toml", b"").json();
    assert_eq!(doc["scene"]["render"].get("renderer"), None, "the rasterizer draws the mirror");
    doc["scene"]["image"] = json!({"width": 120, "height": 90});
    let view = json!({"kind": "image"});
    assert_eq!(post(&server, "/api/render", &render_request(&doc, view.clone())).status, 200);
    let first = server.app.cache.counts();
    assert_eq!(first.envs_built, 1, "one set of maps for the mirror");
    doc["scene"]["camera"]["fov_y"] = json!(35);
    let moved = post(&server, "/api/render", &render_request(&doc, view.clone()));
    assert_eq!(moved.status, 200);
    assert_eq!(server.app.cache.counts().envs_built, 1, "the maps were rebuilt");
    let fresh = start();
    let again = post(&fresh, "/api/render", &render_request(&doc, view.clone()));
    assert_eq!(moved.body, again.body, "kept maps give the image fresh ones give");
    let first_material = doc["scene"]["materials"].as_object().unwrap().keys().next().cloned();
    doc["scene"]["materials"][first_material.unwrap()]["kd"] = json!(0.33);
    assert_eq!(post(&server, "/api/render", &render_request(&doc, view)).status, 200);
    assert_eq!(server.app.cache.counts().envs_built, 2);
}

#[test]
fn methods_side_by_side_and_their_difference() {
    let server = start();
    let doc = small_default(&server);
    let row = post(&server, "/api/render", &render_request(&doc, json!({"kind": "methods"})));
    assert_eq!(row.status, 200, "{}", row.text());
    let width = 4 * 160 + 3 * illum::serve::views::GAP;
    assert_eq!(row.header("x-width"), Some(width.to_string().as_str()));
    let view = json!({"kind": "diff", "a": "phong", "b": "gouraud", "gain": 8});
    let diff = post(&server, "/api/render", &render_request(&doc, view));
    assert_eq!(diff.status, 200, "{}", diff.text());
    let max: f32 = diff.header("x-diff-max").unwrap().parse().unwrap();
    let mean: f32 = diff.header("x-diff-mean").unwrap().parse().unwrap();
    // Gouraud loses highlights the Phong image has: a visible difference somewhere.
    assert!(max >= 10.0 && mean > 0.0 && mean < max, "max {max}, mean {mean}");
    let same = json!({"kind": "diff", "a": "phong", "b": "phong"});
    let none = post(&server, "/api/render", &render_request(&doc, same));
    assert_eq!(none.header("x-diff-max"), Some("0"));
}

#[test]
fn the_inspector_answers_with_the_rendered_pixel() {
    let server = start();
    let doc = small_default(&server);
    let request = json!({"origin": doc["origin"], "scene": doc["scene"], "x": 80, "y": 60});
    let probe = post(&server, "/api/inspect", &request);
    assert_eq!(probe.status, 200, "{}", probe.text());
    let p = probe.json();
    assert_eq!(p["hit"], true);
    assert_eq!(p["object"], "teapot");
    assert_eq!(p["lights"].as_array().unwrap().len(), 2);
    for c in 0..3 {
        let (sum, rendered) = (p["sum"][c].as_f64().unwrap(), p["rendered"][c].as_f64().unwrap());
        assert!((sum - rendered).abs() <= 1.0 / 255.0, "channel {c}: {sum} against {rendered}");
        let displayed = p["displayed"][c].as_f64().unwrap();
        assert_eq!(displayed, (rendered.clamp(0.0, 1.0) * 255.0).round(), "channel {c}");
    }
    assert!(p["screen"]["lights"][0]["L"].is_array());
    let miss = json!({"origin": doc["origin"], "scene": doc["scene"], "x": 80, "y": 2});
    assert_eq!(post(&server, "/api/inspect", &miss).json()["hit"], false);
}

/// The inspector and the image share the kept frame of a state: a click renders it once
/// and keeps it, the image of the same state and later clicks render nothing again, and
/// the answer is a fresh server's.
#[test]
fn the_inspector_shares_the_kept_frame() {
    let server = start();
    let doc = small_default(&server);
    let at =
        |x: u32, y: u32| json!({"origin": doc["origin"], "scene": doc["scene"], "x": x, "y": y});
    let first = server.app.cache.counts().frames_built;
    let kept = post(&server, "/api/inspect", &at(80, 60));
    assert_eq!(kept.status, 200, "{}", kept.text());
    assert_eq!(server.app.cache.counts().frames_built, first + 1, "the frame is kept");
    assert_eq!(kept.json(), post(&start(), "/api/inspect", &at(80, 60)).json());
    let image = post(&server, "/api/render", &render_request(&doc, json!({"kind": "image"})));
    assert_eq!(image.status, 200);
    assert_eq!(post(&server, "/api/inspect", &at(40, 70)).status, 200);
    assert_eq!(server.app.cache.counts().frames_built, first + 1, "rendered again");
}

#[test]
fn the_profile_gives_both_methods_on_the_row() {
    let server = start();
    let doc = small_default(&server);
    let request = json!({"origin": doc["origin"], "scene": doc["scene"], "row": 60});
    let p = post(&server, "/api/profile", &request).json();
    assert_eq!(p["width"], 160);
    let (g, ph) = (p["gouraud"].as_array().unwrap(), p["phong"].as_array().unwrap());
    assert_eq!((g.len(), ph.len()), (160, 160));
    assert_ne!(g, ph);
}

#[test]
fn a_superseded_request_is_not_rendered() {
    let server = start();
    let doc = small_default(&server);
    let mut newer = render_request(&doc, json!({"kind": "image"}));
    newer["session"] = json!("page-1");
    newer["seq"] = json!(5);
    assert_eq!(post(&server, "/api/render", &newer).status, 200);
    let mut older = newer.clone();
    older["seq"] = json!(3);
    assert_eq!(post(&server, "/api/render", &older).status, 204);
    older["session"] = json!("page-2");
    assert_eq!(post(&server, "/api/render", &older).status, 200);
}

/// The status and message of a render of `doc` with `change` applied to its scene.
fn render_changed(server: &Running, change: impl FnOnce(&mut Value)) -> (u16, String) {
    let mut doc = small_default(server);
    change(&mut doc["scene"]);
    let reply = post(server, "/api/render", &render_request(&doc, json!({"kind": "image"})));
    (reply.status, reply.text())
}

/// A change to a document's scene.
type Change = Box<dyn FnOnce(&mut Value)>;

#[test]
fn bad_documents_get_a_400_naming_the_key() {
    let server = start();
    let cases: Vec<(Change, &str)> = vec![
        (Box::new(|s| s["lights"][1]["cone"] = json!(190)), "lights[1].cone"),
        (Box::new(|s| s["materials"]["gold"]["colr"] = json!(1)), "materials.gold.colr"),
        (Box::new(|s| s["image"] = json!({"width": 4000, "height": 2000})), "width × height"),
        (
            Box::new(|s| {
                s["lights"] =
                    json!(vec![json!({"type": "directional", "direction": [0, -1, 0]}); 17])
            }),
            "lights",
        ),
        (Box::new(|s| s["trace"] = json!({"samples": 9})), "trace.samples"),
        (Box::new(|s| s["objects"][0]["subdivisions"] = json!(4096)), "triangles"),
        (
            Box::new(|s| {
                s["image"] = json!({"width": 1000, "height": 800});
                s["display"] = json!({"method": "halftone", "pattern": 8});
            }),
            "output pixels",
        ),
    ];
    for (change, key) in cases {
        let (status, message) = render_changed(&server, change);
        let message: String = message.chars().take(300).collect();
        assert_eq!(status, 400, "{key}: {message}");
        assert!(message.contains(key), "{key}: {message}");
        assert!(
            message.starts_with("scenes/default.toml") || !message.contains(".rs"),
            "{message}"
        );
    }
    // Malformed requests.
    for body in [&b"{not json"[..], b"{}", b"{\"origin\": 1}"] {
        let reply = http(&server, "POST", "/api/render", body);
        assert_eq!(reply.status, 400, "{}", reply.text());
        assert!(reply.text().starts_with("request: "), "{}", reply.text());
    }
    let unknown = json!({"origin": "../etc/passwd", "scene": {}, "view": {"kind": "image"}});
    assert_eq!(post(&server, "/api/render", &unknown).status, 404);
    let scale = render_request(&small_default(&server), json!({"kind": "image", "scale": 3}));
    assert_eq!(post(&server, "/api/render", &scale).status, 400);
    let huge = vec![b' '; (33 << 20) as usize];
    assert_eq!(http(&server, "POST", "/api/render", &huge).status, 413);
}

#[test]
fn no_mesh_outside_the_served_folder_is_read() {
    let dir = std::env::temp_dir().join(format!("illum-serve-test-{}", std::process::id()));
    let served = dir.join("served");
    std::fs::create_dir_all(served.join("scenes")).unwrap();
    let outside = dir.join("outside.obj");
    std::fs::write(&outside, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    std::fs::write(served.join("scenes/inside.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
        .unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(&outside, served.join("scenes/link.obj")).unwrap();
    std::fs::write(served.join("scenes/a.toml"), "[[objects]]\nmesh = \"inside.obj\"\n").unwrap();
    let server = start_in(&served);
    let doc = http(&server, "GET", "/api/scene?origin=scenes/a.toml", b"").json();
    let with_mesh = |mesh: &str| {
        let mut doc = doc.clone();
        doc["scene"]["objects"][0]["mesh"] = json!(mesh);
        post(&server, "/api/render", &render_request(&doc, json!({"kind": "image"})))
    };
    assert_eq!(with_mesh("inside.obj").status, 200, "{}", with_mesh("inside.obj").text());
    let absolute = outside.display().to_string();
    let mut escapes = vec!["../../outside.obj", absolute.as_str()];
    if cfg!(unix) {
        escapes.push("link.obj");
    }
    for mesh in escapes {
        let reply = with_mesh(mesh);
        assert_eq!(reply.status, 400, "{mesh}: {}", reply.text());
        assert!(reply.text().contains("objects[0].mesh"), "{mesh}: {}", reply.text());
        assert!(reply.text().contains("inside the served folder"), "{}", reply.text());
    }
    drop(server);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_upload_renders_with_its_own_mesh() {
    let server = start();
    let scene =
        "[image]\nwidth = 64\nheight = 48\n[[lights]]\ntype = \"point\"\nposition = [0, 0, 5]\n\
                 [[objects]]\nmesh = \"tri.obj\"\n[camera]\neye = [0, 0, 3]\n";
    let obj = "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n";
    let files = json!({"files": {"tri.toml": scene, "tri.obj": obj}});
    let up = post(&server, "/api/upload", &files);
    assert_eq!(up.status, 200, "{}", up.text());
    let doc = up.json();
    assert!(doc["origin"].as_str().unwrap().starts_with("upload/"));
    let image = post(&server, "/api/render", &render_request(&doc, json!({"kind": "image"})));
    assert_eq!(image.status, 200, "{}", image.text());
    // The triangle covers the centre: it is lit, not the black background.
    let centre = ((24 * 64 + 32) * 4) as usize;
    assert!(image.body[centre] > 20, "{:?}", &image.body[centre..centre + 4]);
    for bad in [json!({"files": {"../x.toml": scene}}), json!({"files": {"a.obj": obj}})] {
        assert_eq!(post(&server, "/api/upload", &bad).status, 400);
    }
}

/// A display-stage change (gamma, levels, halftone) applies the stage again to the kept
/// linear image: nothing is rendered, and the page shows what a fresh render of the same
/// state shows.
#[test]
fn a_display_change_renders_nothing_again() {
    let server = start();
    let mut doc = small_default(&server);
    let view = json!({"kind": "image"});
    assert_eq!(post(&server, "/api/render", &render_request(&doc, view.clone())).status, 200);
    let first = server.app.cache.counts();
    let displays = [
        json!({"transfer": "gamma", "gamma": 2.2}),
        json!({"transfer": "srgb", "method": "halftone", "pattern": 2}),
    ];
    for display in displays {
        doc["scene"]["display"] = display;
        let cached = post(&server, "/api/render", &render_request(&doc, view.clone()));
        assert_eq!(cached.status, 200, "{}", cached.text());
        assert_eq!(server.app.cache.counts().frames_built, first.frames_built, "rendered again");
        let fresh = post(&start(), "/api/render", &render_request(&doc, view.clone()));
        assert_eq!(cached.body, fresh.body, "the kept image's display differs from a fresh one");
    }
    // A material change renders again.
    doc["scene"]["materials"]["porcelain"]["ns"] = json!(7);
    assert_eq!(post(&server, "/api/render", &render_request(&doc, view)).status, 200);
    assert_eq!(server.app.cache.counts().frames_built, first.frames_built + 1);
}

/// An area light counts as its samples² point lights, each with a shadow map: over the
/// explorer's limit of 64 the request is refused naming the limit.
#[test]
fn area_light_samples_count_against_the_explorers_light_limit() {
    let server = start();
    let mut doc = small_default(&server);
    let area = |samples: u32| {
        json!({"type": "area", "position": [0, 3, 0], "direction": [0, -1, 0],
               "size": [1, 1], "samples": samples})
    };
    doc["scene"]["lights"] = json!([area(8)]);
    let ok = post(&server, "/api/render", &render_request(&doc, json!({"kind": "image"})));
    assert_eq!(ok.status, 200, "{}", ok.text());
    doc["scene"]["lights"] = json!([area(8), area(1)]);
    let over = post(&server, "/api/render", &render_request(&doc, json!({"kind": "image"})));
    assert_eq!(over.status, 400);
    assert!(over.text().contains("65 is more than the explorer's limit of 64"), "{}", over.text());
}
