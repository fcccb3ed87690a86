//! `illum serve`: the explorer, a local web app in which every parameter of a scene can
//! be changed and the image follows (the page: `src/serve/page/`, embedded; the HTTP API:
//! `docs/explorer-api.md`).
//!
//! - [`document`]: the state the page edits (the scene file's keys as JSON) and the
//!   folder its meshes may be read from;
//! - [`limits`]: what one request may ask;
//! - [`cache`]: what does not change between two states is not rebuilt — the parsed
//!   scene of an unchanged document, and the shadow maps while neither the lights nor
//!   the objects change (a material, camera or display change keeps them);
//! - [`views`]: the images — the scene as it is, the four methods side by side, the
//!   difference of two, a scanline's profile;
//! - [`probe`]: the pixel inspector's numbers ([`crate::shade::inspect`]) as JSON;
//! - `routes`: the HTTP endpoints (axum on a one-thread tokio runtime for the I/O; every
//!   render runs on the rayon pool, at most [`RENDER_SLOTS`] at a time, latest state wins).

pub mod cache;
pub mod document;
pub mod limits;
pub mod probe;
mod routes;
mod state;
pub mod views;

pub use document::Document;
pub use limits::Limits;
pub use state::App;

use std::net::{IpAddr, Ipv4Addr, SocketAddr, TcpListener};
use std::path::PathBuf;
use std::sync::Arc;

/// Renders run at the same time at most (each already uses every core).
pub const RENDER_SLOTS: usize = 2;

/// How the server is started.
#[derive(Clone, Debug)]
pub struct Config {
    /// The served folder: the scenes listed are its own and its `scenes/`'s, and no file
    /// outside it is ever read.
    pub root: PathBuf,
    /// The scene the page opens (inside `root`), or `None` for `scenes/default.toml`
    /// (the embedded default scene where there is none).
    pub scene: Option<PathBuf>,
    /// The address to bind; loopback unless the user asks for another.
    pub host: IpAddr,
    /// The port (0: any free port).
    pub port: u16,
    /// What one request may ask.
    pub limits: Limits,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            root: PathBuf::from("."),
            scene: None,
            host: IpAddr::V4(Ipv4Addr::LOCALHOST),
            port: 8080,
            limits: Limits::default(),
        }
    }
}

/// A failed request: its HTTP status and what to tell the user.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct ApiError {
    /// 400 for bad input, 404 for an unknown origin, 500 for an internal failure.
    pub status: u16,
    /// The message, as the command line would print it.
    pub message: String,
}

impl ApiError {
    /// Bad input (400).
    pub fn bad(message: impl Into<String>) -> Self {
        ApiError { status: 400, message: message.into() }
    }

    /// Something unknown asked for (404).
    pub fn not_found(message: impl Into<String>) -> Self {
        ApiError { status: 404, message: message.into() }
    }

    /// An internal failure (500).
    pub fn internal(message: impl Into<String>) -> Self {
        ApiError { status: 500, message: message.into() }
    }
}

/// A bound server, not yet answering.
pub struct Server {
    listener: TcpListener,
    app: Arc<App>,
}

impl Server {
    /// Loads the scene (if any), binds the address and prepares the state; an invalid
    /// scene or a taken port fails here, before anything is served.
    pub fn bind(config: &Config) -> anyhow::Result<Server> {
        let app = Arc::new(App::new(config)?);
        let addr = SocketAddr::new(config.host, config.port);
        let listener =
            TcpListener::bind(addr).map_err(|e| anyhow::anyhow!("cannot listen on {addr}: {e}"))?;
        listener.set_nonblocking(true)?;
        Ok(Server { listener, app })
    }

    /// The address it listens on (with the port the system chose for port 0).
    pub fn local_addr(&self) -> std::io::Result<SocketAddr> {
        self.listener.local_addr()
    }

    /// The shared state (its caches' counts, for tests and benchmarks).
    pub fn app(&self) -> Arc<App> {
        Arc::clone(&self.app)
    }

    /// Answers requests until the process ends.
    pub fn run(self) -> anyhow::Result<()> {
        self.run_until(std::future::pending())
    }

    /// Answers requests until `stop` completes (tests stop their servers so).
    pub fn run_until(
        self,
        stop: impl std::future::Future<Output = ()> + Send + 'static,
    ) -> anyhow::Result<()> {
        let runtime = tokio::runtime::Builder::new_current_thread().enable_all().build()?;
        runtime.block_on(async move {
            let listener = tokio::net::TcpListener::from_std(self.listener)?;
            let router = routes::router(self.app);
            axum::serve(listener, router).with_graceful_shutdown(stop).await?;
            Ok(())
        })
    }

    /// Answers requests on a thread of its own until the [`Running`] handle is dropped
    /// (tests and benchmarks run their servers so).
    pub fn spawn(self) -> std::io::Result<Running> {
        let addr = self.local_addr()?;
        let app = self.app();
        let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
        let thread = std::thread::Builder::new().name("illum-serve".into()).spawn(move || {
            if let Err(e) = self.run_until(async move { stopped.await.unwrap_or(()) }) {
                eprintln!("illum serve: {e:#}");
            }
        })?;
        Ok(Running { addr, app, stop: Some(stop), thread: Some(thread) })
    }
}

/// A server answering on its own thread; dropping it stops the server and waits for it.
pub struct Running {
    /// Where it listens.
    pub addr: SocketAddr,
    /// Its state.
    pub app: Arc<App>,
    stop: Option<tokio::sync::oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Drop for Running {
    fn drop(&mut self) {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}
