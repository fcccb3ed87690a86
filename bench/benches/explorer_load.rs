//! A load test of the explorer on loopback: [`CLIENTS`] simulated pages for
//! `ILLUM_LOAD_SECONDS` (30 by default) of slider-like requests — each page keeps one
//! render in flight with a new state each time (n_s, the camera, the method, the display),
//! and now and then asks the inspector, sends a malformed body or a superseded request.
//! It reports every status received and the process's memory (the server runs in it):
//! the test fails if any request goes unanswered or the resident set keeps growing.
//!
//! `cargo bench -p illum-bench --bench explorer_load`

use illum::serve::{Config, Server};
use illum_bench::{default_document, post, render_body};
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Simulated pages at once.
const CLIENTS: usize = 8;

/// The resident set (`VmRSS`) and its peak (`VmHWM`) of this process, in MiB.
fn memory() -> (f64, f64) {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let kib = |key: &str| {
        status
            .lines()
            .find_map(|l| l.strip_prefix(key))
            .and_then(|v| v.split_whitespace().next()?.parse::<f64>().ok())
    };
    (kib("VmRSS:").unwrap_or(f64::NAN) / 1024.0, kib("VmHWM:").unwrap_or(f64::NAN) / 1024.0)
}

/// Request `k` of client `c`: mostly renders of a new state, some inspections, some bad.
fn request(doc: &Value, c: usize, k: u64) -> (&'static str, Vec<u8>) {
    let mut state = doc.clone();
    let s = &mut state["scene"];
    s["materials"]["porcelain"]["ns"] = json!(5 + (k * 7 + c as u64) % 150);
    s["camera"]["fov_y"] = json!(30 + (k + c as u64) % 20);
    s["render"]["shading"] =
        json!(["phong", "gouraud", "fast-phong", "flat"][(k as usize + c) % 4]);
    match k % 10 {
        7 => (
            "/api/inspect",
            json!({"origin": state["origin"], "scene": state["scene"], "x": 400, "y": 300})
                .to_string()
                .into_bytes(),
        ),
        8 => ("/api/render", b"{\"origin\": \"scenes/default.toml\", \"scene\": [1, 2".to_vec()),
        9 => ("/api/render", render_body(&state, &format!("client-{c}"), k.saturating_sub(5))),
        _ => ("/api/render", render_body(&state, &format!("client-{c}"), k)),
    }
}

fn main() {
    let seconds: u64 =
        std::env::var("ILLUM_LOAD_SECONDS").ok().and_then(|s| s.parse().ok()).unwrap_or(30);
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..").into();
    let config = Config { root, port: 0, ..Config::default() };
    let server = Server::bind(&config).expect("bind").spawn().expect("spawn");
    let addr = server.addr;
    let doc = Arc::new(default_document(addr));
    let statuses = Arc::new(Mutex::new(BTreeMap::<String, u64>::new()));
    let (before, _) = memory();
    let start = Instant::now();
    let deadline = start + Duration::from_secs(seconds);
    let samples = Arc::new(Mutex::new(Vec::new()));
    let sampler = {
        let samples = Arc::clone(&samples);
        std::thread::spawn(move || {
            while Instant::now() < deadline {
                samples.lock().unwrap().push((start.elapsed().as_secs_f64(), memory().0));
                std::thread::sleep(Duration::from_secs(1));
            }
        })
    };
    let clients: Vec<_> = (0..CLIENTS)
        .map(|c| {
            let (doc, statuses) = (Arc::clone(&doc), Arc::clone(&statuses));
            std::thread::spawn(move || {
                let mut k = 0;
                while Instant::now() < deadline {
                    let (path, body) = request(&doc, c, k);
                    let answer = match post(addr, path, &body) {
                        Ok(reply) => reply.status.to_string(),
                        Err(e) => format!("unanswered: {e}"),
                    };
                    *statuses.lock().unwrap().entry(answer).or_default() += 1;
                    k += 1;
                }
            })
        })
        .collect();
    clients.into_iter().for_each(|c| c.join().unwrap());
    sampler.join().unwrap();
    let (after, peak) = memory();
    let statuses = statuses.lock().unwrap();
    let total: u64 = statuses.values().sum();
    println!(
        "{CLIENTS} clients for {seconds} s: {total} requests ({:.1}/s)",
        total as f64 / start.elapsed().as_secs_f64()
    );
    for (status, n) in statuses.iter() {
        println!("  {status}: {n}");
    }
    let samples = samples.lock().unwrap();
    let half = samples.len() / 2;
    let first_half = samples[..half].iter().map(|s| s.1).fold(0.0, f64::max);
    let second_half = samples[half..].iter().map(|s| s.1).fold(0.0, f64::max);
    println!("resident memory: {before:.0} MiB before, peak {peak:.0} MiB, {after:.0} MiB after; largest in the first half {first_half:.0} MiB, in the second {second_half:.0} MiB");
    let unanswered: u64 =
        statuses.iter().filter(|(s, _)| s.starts_with("unanswered")).map(|(_, n)| n).sum();
    assert_eq!(unanswered, 0, "requests went unanswered");
    assert!(second_half <= first_half * 1.25 + 16.0, "memory kept growing");
    println!("every request answered; memory bounded");
}
