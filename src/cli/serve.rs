//! `illum serve`: the explorer in a browser ([`illum::serve`]).

use super::BadInput;
use anyhow::Result;
use illum::serve::{Config, Server};
use std::io::Write;
use std::net::IpAddr;
use std::path::PathBuf;

/// Options of `illum serve`.
#[derive(clap::Args, Debug, Clone)]
pub struct ServeArgs {
    /// The scene the page opens (inside the served folder); `scenes/default.toml`, or
    /// the embedded default scene, when omitted.
    pub scene: Option<PathBuf>,
    /// The port (0: any free one; the URL printed says which).
    #[arg(long, default_value_t = 8080)]
    pub port: u16,
    /// The address to listen on. Loopback by default: another address opens the explorer
    /// to the network.
    #[arg(long, default_value = "127.0.0.1")]
    pub host: IpAddr,
    /// The served folder: the scenes the page lists are its own and its `scenes/`'s, and
    /// no file outside it is read.
    #[arg(long, default_value = ".")]
    pub root: PathBuf,
}

/// Binds, prints the URL (the first line on stdout) and serves until stopped.
pub fn run(args: &ServeArgs) -> Result<()> {
    let config = Config {
        root: args.root.clone(),
        scene: args.scene.clone(),
        host: args.host,
        port: args.port,
        ..Config::default()
    };
    let server =
        Server::bind(&config).map_err(|e| match e.downcast::<illum::scene::SceneError>() {
            Ok(scene_error) => anyhow::Error::new(scene_error),
            Err(e) => anyhow::Error::new(BadInput(format!("{e:#}"))),
        })?;
    let addr = server.local_addr()?;
    println!("http://{addr}/");
    std::io::stdout().flush()?;
    if !args.host.is_loopback() {
        eprintln!(
            "illum: warning: listening on {addr}: anyone who can reach it can use the explorer"
        );
    }
    eprintln!("illum: serving the explorer; stop with Ctrl-C");
    server.run()
}
