//! The cross-implementation check: `navband-ros2` and the Eclipse Cyclone DDS peer
//! (`tests/reference/ros2_peer.py`, PyPI `cyclonedds`) on loopback. The peer plays the robot and
//! its world for a scenario file and reports the legs it drove (reached, collision, clearance),
//! the messages it received and the round trip from odometry out to the command back, as JSON.

use std::io::Read;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How the node under check runs.
#[derive(Debug, Clone)]
pub enum NodeUnderCheck {
    /// The `navband-ros2` binary at this path, with these parameter files.
    Binary(PathBuf, Vec<PathBuf>),
    /// In a thread of this process, with this configuration.
    InProcess(Box<crate::params::Config>),
}

/// One check: the node, the peer, the scenario, on which domain.
#[derive(Debug, Clone)]
pub struct WireCheck {
    /// The node.
    pub node: NodeUnderCheck,
    /// A Python with `cyclonedds`.
    pub python: PathBuf,
    /// The peer script.
    pub peer: PathBuf,
    /// The scenario (TOML) the peer plays.
    pub scenario: PathBuf,
    /// The DDS domain both use.
    pub domain_id: u16,
    /// More arguments for the peer (`--min-cycles 1000`, `--scan-radius 0.2`, `--hostile`).
    pub peer_args: Vec<String>,
    /// How long the node runs at most (s); the peer gets 10 s less.
    pub limit_s: f64,
}

/// Why a check could not run.
#[derive(Debug, thiserror::Error)]
pub enum CheckError {
    /// A process could not be started.
    #[error("cannot start {what}: {source}")]
    Spawn {
        /// Which.
        what: String,
        /// Why.
        source: std::io::Error,
    },
    /// The peer ended without its JSON report.
    #[error(
        "the peer gave no report (exit {code:?}); its stderr ends:\n{stderr}\nthe node's stderr ends:\n{node_stderr}"
    )]
    NoReport {
        /// Its exit code.
        code: Option<i32>,
        /// The end of its stderr.
        stderr: String,
        /// The end of the node's stderr.
        node_stderr: String,
    },
}

/// The running node; stopped however the check ends.
enum Running {
    Process(Child),
    Thread(Arc<AtomicBool>, Option<std::thread::JoinHandle<String>>),
}

impl Running {
    /// Stops the node and returns the end of what it said (stderr, or its error).
    fn stop(&mut self) -> String {
        match self {
            Self::Process(child) => {
                let _ = child.kill();
                let _ = child.wait();
                let mut s = String::new();
                if let Some(mut e) = child.stderr.take() {
                    let _ = e.read_to_string(&mut s);
                }
                s
            }
            Self::Thread(stop, handle) => {
                stop.store(true, Ordering::Relaxed);
                handle.take().and_then(|h| h.join().ok()).unwrap_or_default()
            }
        }
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        self.stop();
    }
}

fn start(c: &WireCheck) -> Result<Running, CheckError> {
    match &c.node {
        NodeUnderCheck::Binary(bin, params) => {
            let mut node = Command::new(bin);
            node.args([
                "--loopback",
                "--domain-id",
                &c.domain_id.to_string(),
                "--run-for",
                &c.limit_s.to_string(),
            ]);
            for p in params {
                node.arg("--params-file").arg(p);
            }
            let child = node
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .map_err(|source| CheckError::Spawn {
                    what: bin.display().to_string(),
                    source,
                })?;
            Ok(Running::Process(child))
        }
        NodeUnderCheck::InProcess(cfg) => {
            let bridge = crate::bridge::Bridge::new((**cfg).clone()).map_err(|e| CheckError::Spawn {
                what: "the node".into(),
                source: std::io::Error::other(e.to_string()),
            })?;
            let stop = Arc::new(AtomicBool::new(false));
            let opts = crate::node::WireOptions {
                domain_id: c.domain_id,
                loopback: true,
                node_name: "navband_ros2".into(),
                run_for_s: Some(c.limit_s),
                stop: Some(stop.clone()),
            };
            let handle = std::thread::spawn(move || match crate::node::run(bridge, &opts) {
                Ok(()) => String::new(),
                Err(e) => e.to_string(),
            });
            Ok(Running::Thread(stop, Some(handle)))
        }
    }
}

fn tail(s: &str) -> String {
    let lines: Vec<&str> = s.lines().collect();
    lines[lines.len().saturating_sub(15)..].join("\n")
}

/// Runs the node, then the peer against it, and returns the peer's report.
pub fn run(c: &WireCheck) -> Result<serde_json::Value, CheckError> {
    let mut node = start(c)?;
    let mut peer = Command::new(&c.python);
    peer.arg(&c.peer)
        .arg(&c.scenario)
        .args(["--domain", &c.domain_id.to_string()])
        .args(["--leg-timeout", &(c.limit_s - 10.0).max(5.0).to_string()])
        .args(&c.peer_args);
    let mut peer = peer
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|source| CheckError::Spawn {
            what: format!("{} {}", c.python.display(), c.peer.display()),
            source,
        })?;
    let deadline = Instant::now() + Duration::from_secs_f64(c.limit_s + 30.0);
    let status = loop {
        match peer.try_wait() {
            Ok(Some(s)) => break Some(s),
            Ok(None) if Instant::now() < deadline => std::thread::sleep(Duration::from_millis(50)),
            _ => {
                let _ = peer.kill();
                break peer.wait().ok();
            }
        }
    };
    let (mut out, mut err) = (String::new(), String::new());
    if let Some(mut s) = peer.stdout.take() {
        let _ = s.read_to_string(&mut out);
    }
    if let Some(mut s) = peer.stderr.take() {
        let _ = s.read_to_string(&mut err);
    }
    let node_err = node.stop();
    let report = out
        .lines()
        .last()
        .and_then(|l| serde_json::from_str::<serde_json::Value>(l).ok());
    match report {
        Some(r) if r.get("error").is_none() => Ok(r),
        _ => Err(CheckError::NoReport {
            code: status.and_then(|s| s.code()),
            stderr: tail(&format!("{err}{out}")),
            node_stderr: tail(&node_err),
        }),
    }
}
