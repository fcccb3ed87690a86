//! What the explorer's benchmarks share: a minimal HTTP/1.1 client on loopback and the
//! default scene's document.

use serde_json::{json, Value};
use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};

/// An answer: its status, the `x-render-ms` header and the body's length.
pub struct Reply {
    /// The HTTP status.
    pub status: u16,
    /// The server's own render time, if it said.
    pub render_ms: Option<f64>,
    /// The body.
    pub body: Vec<u8>,
}

/// One request on a new connection (as cheap as keep-alive on loopback, and simpler).
pub fn post(addr: SocketAddr, path: &str, body: &[u8]) -> std::io::Result<Reply> {
    let mut stream = TcpStream::connect(addr)?;
    let head = format!(
        "POST {path} HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n",
        body.len()
    );
    stream.write_all(head.as_bytes())?;
    stream.write_all(body)?;
    let mut raw = Vec::new();
    stream.read_to_end(&mut raw)?;
    let end = raw.windows(4).position(|w| w == b"\r\n\r\n").ok_or_else(|| {
        std::io::Error::new(std::io::ErrorKind::UnexpectedEof, "an incomplete answer")
    })?;
    let head = String::from_utf8_lossy(&raw[..end]).to_ascii_lowercase();
    let status = head.split(' ').nth(1).and_then(|s| s.parse().ok()).unwrap_or(0);
    let render_ms = head
        .lines()
        .find_map(|l| l.strip_prefix("x-render-ms:"))
        .and_then(|v| v.trim().parse().ok());
    Ok(Reply { status, render_ms, body: raw[end + 4..].to_vec() })
}

/// A GET request's body.
pub fn get(addr: SocketAddr, path: &str) -> std::io::Result<Vec<u8>> {
    let mut stream = TcpStream::connect(addr)?;
    write!(stream, "GET {path} HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")?;
    let mut raw = Vec::new();
    stream.read_to_end(&mut raw)?;
    let end = raw.windows(4).position(|w| w == b"\r\n\r\n").unwrap_or(0);
    Ok(raw[end + 4..].to_vec())
}

/// The document of the shipped default scene, as the page loads it.
pub fn default_document(addr: SocketAddr) -> Value {
    let body = get(addr, "/api/scene?origin=scenes/default.toml").expect("the server answers");
    serde_json::from_slice(&body).expect("a document")
}

/// A render request of `doc` from page `session`, its `seq`-th.
pub fn render_body(doc: &Value, session: &str, seq: u64) -> Vec<u8> {
    let request = json!({"origin": doc["origin"], "scene": doc["scene"],
                         "view": {"kind": "image"}, "session": session, "seq": seq});
    request.to_string().into_bytes()
}

/// The `p`-quantile (0..=1) of `samples`, sorted in place (nearest rank).
pub fn quantile(samples: &mut [f64], p: f64) -> f64 {
    samples.sort_by(f64::total_cmp);
    if samples.is_empty() {
        return f64::NAN;
    }
    let rank = ((p * samples.len() as f64).ceil() as usize).clamp(1, samples.len());
    samples[rank - 1]
}
