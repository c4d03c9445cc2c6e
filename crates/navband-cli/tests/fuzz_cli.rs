//! Fuzz of the command line, structure-aware: argument vectors built from the flags each
//! subcommand's own `--help` lists, filled with hostile values (non-finite, huge, negative,
//! malformed pairs, devices, missing and traversing paths) and the shipped files, sometimes with
//! `--limit` settings, run against the real binary. Every case must end within 20 s with exit 0,
//! 1 or 2, never a panic; exit 2 must say why on stderr.
//!
//! CI runs `CASES`; `cargo test --release -p navband-cli --test fuzz_cli -- --ignored` runs
//! `LONG_CASES`. A failing case prints its seed and argument vector.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Cases in CI.
const CASES: u64 = 300;
/// Cases in the long run.
const LONG_CASES: u64 = 10_000;
/// A case running longer is a hang.
const HANG: Duration = Duration::from_secs(20);

/// Subcommands whose work is bounded by their arguments (the main job, the paper suite and the
/// batch commands over folders run for minutes by design and are left out).
const COMMANDS: &[&str] = &[
    "plan",
    "optimize",
    "run",
    "batch",
    "density",
    "movingai",
    "costmap",
    "track",
    "commonroad",
    "predict",
    "schema",
    "maps",
    "limits",
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A subcommand's long flags, each with whether it takes a value.
type Flags = Vec<(String, bool)>;

/// A subcommand's long flags (each with whether it takes a value) and how many positionals its
/// usage line has, read from its help.
fn grammar(cmd: &str) -> (Flags, usize) {
    let o = Command::new(env!("CARGO_BIN_EXE_navband"))
        .args([cmd, "--help"])
        .output()
        .unwrap();
    let help = String::from_utf8_lossy(&o.stdout);
    let mut flags: Vec<(String, bool)> = help
        .lines()
        .filter_map(|l| {
            let l = l.trim_start();
            let l = l
                .strip_prefix("-")
                .filter(|r| r.len() > 2 && r.as_bytes()[1] == b',')
                .map_or(l, |r| r[2..].trim_start());
            let name = l.split_whitespace().next()?;
            (name.starts_with("--") && name != "--help" && name != "--version").then(|| {
                let takes = l[name.len()..].trim_start().starts_with('<');
                (name.to_string(), takes)
            })
        })
        .collect();
    flags.sort();
    flags.dedup();
    let usage = help.lines().find(|l| l.starts_with("Usage:")).unwrap_or("");
    let positionals = usage
        .split_whitespace()
        .filter(|w| {
            w.starts_with('<')
                || w.starts_with("[<")
                || w.starts_with("[DIR")
                || w.chars()
                    .all(|c| c.is_ascii_uppercase() || c == '[' || c == ']' || c == '.')
                    && w.len() > 2
                    && !w.contains("OPTIONS")
        })
        .count();
    (flags, positionals)
}

/// The files the cases read, copied into the case folder (so that an output flag given one of
/// them overwrites a copy, never the repository's file) and put back after every case.
struct Files {
    /// Where the copies are.
    dir: PathBuf,
    /// Each copy and the bytes it must hold.
    copies: Vec<(PathBuf, Vec<u8>)>,
}

impl Files {
    fn new(dir: PathBuf) -> Self {
        let r = root();
        let shared = r.join("../shared/data");
        let mut from: Vec<(PathBuf, &str)> = [
            "scenarios/paper-static.toml",
            "scenarios/paper-constant-velocity.toml",
            "scenarios/car-like.toml",
            "scenarios/kf-horizontal.toml",
            "scenarios/maps/parking.yaml",
            "scenarios/maps/parking.pgm",
            "scenarios/params/one-thread.yaml",
        ]
        .iter()
        .map(|p| (r.join(p), *p))
        .collect();
        if shared.is_dir() {
            for p in [
                "movingai/arena.map",
                "movingai/arena.map.scen",
                "commonroad/ZAM_Tutorial-1_2_T-1.xml",
                "pedestrians/biwi_hotel.txt",
            ] {
                from.push((shared.join(p), p));
            }
        }
        let copies = from
            .iter()
            .map(|(src, rel)| (dir.join(rel), std::fs::read(src).unwrap()))
            .collect();
        let f = Files { dir, copies };
        f.restore();
        f
    }

    /// The copy of `rel`, if it is there.
    fn get(&self, rel: &str) -> Option<String> {
        let p = self.dir.join(rel);
        self.copies.iter().any(|c| c.0 == p).then(|| p.display().to_string())
    }

    /// Every copy back as it was (a case may have written over one, or made a folder of it).
    fn restore(&self) {
        for (p, bytes) in &self.copies {
            if std::fs::read(p).ok().as_ref() != Some(bytes) {
                if p.is_dir() {
                    std::fs::remove_dir_all(p).unwrap();
                }
                std::fs::create_dir_all(p.parent().unwrap()).unwrap();
                std::fs::write(p, bytes).unwrap();
            }
        }
    }
}

/// Values for flags and positionals: hostile ones and the copied files. Paths that do not exist
/// or traverse upwards stay inside `top` (the tests may run as root: `--out /` would write there).
fn values(files: &Files, top: &Path) -> Vec<String> {
    let hostile = [
        "nan",
        "inf",
        "-inf",
        "1e300",
        "-1e300",
        "1e-300",
        "0",
        "-0",
        "-1",
        "1",
        "2",
        "0.5",
        "100000",
        "99999999999999999999",
        "18446744073709551616",
        "1,1",
        "0.5,0.5",
        "1,1,0",
        "nan,1",
        "1e300,1e300",
        "1,",
        ",",
        "",
        " ",
        "-",
        "x",
        "true",
        "../../../x",
        "/dev/zero",
        "/dev/null",
        ".",
        "cv",
        "ca",
        "recorded",
        "centroids",
        "costmap",
        "patterns",
        "schoeller",
        "sgan",
        "2",
        "3",
        "\u{1b}[31m",
        "é",
        "a\nb",
    ];
    files
        .copies
        .iter()
        .map(|c| c.0.display().to_string())
        .chain(hostile.iter().map(|s| s.to_string()))
        .chain([
            top.join("nonexistent/file").display().to_string(),
            top.display().to_string(),
        ])
        .collect()
}

/// Runs one argument vector in `dir`: exit code, stderr, duration; killed past [`HANG`].
fn run(dir: &Path, args: &[String]) -> (Option<i32>, String, Duration) {
    let t0 = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_navband"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut err = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = std::io::Read::read_to_string(&mut err, &mut s);
        s
    });
    let code = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status.code();
        }
        if t0.elapsed() > HANG {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    (code, reader.join().unwrap_or_default(), t0.elapsed())
}

/// Valid command lines, one or more per subcommand, that the mutated cases start from (the
/// shared data's only when ../shared is there).
fn bases(files: &Files) -> Vec<Vec<String>> {
    let f = |p: &str| files.get(p).unwrap();
    let mut v: Vec<Vec<String>> = [
        vec![
            "plan",
            "--map",
            &f("scenarios/maps/parking.yaml"),
            "--start",
            "2,2",
            "--goal",
            "8,6",
            "--json",
        ],
        vec!["optimize", &f("scenarios/paper-static.toml"), "--cycles", "3", "--json"],
        vec!["run", &f("scenarios/car-like.toml"), "--out", "out/run", "--json"],
        vec!["batch", "--random", "3", "--seed", "1", "--out", "out/batch"],
        vec!["density", &f("scenarios/paper-static.toml")],
        vec![
            "costmap",
            "--map",
            &f("scenarios/maps/parking.yaml"),
            "--out",
            "out/c.png",
        ],
        vec!["track", &f("scenarios/kf-horizontal.toml")],
        vec!["maps", "--out", "out/maps"],
        vec!["limits", "--json"],
    ]
    .iter()
    .map(|a| a.iter().map(|s| s.to_string()).collect())
    .collect();
    for (cmd, rel, rest) in [
        ("movingai", "movingai/arena.map.scen", &["--json"][..]),
        ("commonroad", "commonroad/ZAM_Tutorial-1_2_T-1.xml", &["--json"]),
        ("predict", "pedestrians/biwi_hotel.txt", &["--model", "cvm"]),
    ] {
        if let Some(p) = files.get(rel) {
            v.push(
                [cmd.to_string(), p]
                    .into_iter()
                    .chain(rest.iter().map(|s| s.to_string()))
                    .collect(),
            );
        }
    }
    v
}

fn fuzz(n: u64) {
    // Three levels down, so that the traversing path `../../../x` stays inside the folder.
    let top =
        std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("navband-fuzz-cli-{}", std::process::id()));
    let dir = top.join("a/b/c");
    std::fs::create_dir_all(&dir).unwrap();
    let files = Files::new(top.join("files"));
    let grammars: Vec<(&str, Flags, usize)> = COMMANDS
        .iter()
        .map(|c| {
            let (f, p) = grammar(c);
            (*c, f, p)
        })
        .collect();
    assert!(
        grammars.iter().all(|g| !g.1.is_empty() || g.0 == "limits"),
        "flags read from --help"
    );
    let limits: Vec<&str> = navband::limits::Limit::ALL.iter().map(|l| l.name()).collect();
    let vals = values(&files, &top);
    let bases = bases(&files);
    let pick = |rng: &mut ChaCha8Rng| vals[rng.random_range(0..vals.len())].clone();
    let (mut codes, mut broken, mut slowest) = ([0usize; 3], Vec::new(), Duration::ZERO);
    let t0 = Instant::now();
    for seed in 0..n {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut args: Vec<String> = Vec::new();
        if rng.random_bool(0.1) {
            let l = limits[rng.random_range(0..limits.len())];
            let v = ["1", "2", "100", "1e3", "64Ki", "0", "-1", "nan", "1e300", "x"][rng.random_range(0..10)];
            args.extend(["--limit".to_string(), format!("{l}={v}")]);
        }
        // Runs stay short: a batch of at most 8 runs.
        args.extend(["--limit".to_string(), "runs=8".to_string()]);
        if rng.random_bool(0.75) {
            // A valid command line with one to three values replaced, flags added or dropped.
            let mut line = bases[rng.random_range(0..bases.len())].clone();
            let flags = &grammars.iter().find(|g| g.0 == line[0]).unwrap().1;
            for _ in 0..rng.random_range(1..=3) {
                let values: Vec<usize> = (1..line.len()).filter(|&i| !line[i].starts_with("--")).collect();
                let named: Vec<usize> = (1..line.len()).filter(|&i| line[i].starts_with("--")).collect();
                match rng.random_range(0..10) {
                    0..=4 if !values.is_empty() => {
                        let i = values[rng.random_range(0..values.len())];
                        line[i] = pick(&mut rng);
                    }
                    5..=7 if !flags.is_empty() => {
                        let (f, takes) = flags[rng.random_range(0..flags.len())].clone();
                        line.push(f);
                        if takes {
                            line.push(pick(&mut rng));
                        }
                    }
                    8 if !named.is_empty() => {
                        let i = named[rng.random_range(0..named.len())];
                        let takes = line.get(i + 1).is_some_and(|v| !v.starts_with("--"));
                        line.drain(i..if takes { i + 2 } else { i + 1 });
                    }
                    _ => {
                        let at = rng.random_range(1..=line.len());
                        line.insert(at, pick(&mut rng));
                    }
                }
            }
            args.extend(line);
        } else {
            // A command with its own flags in any order, values drawn from the pool.
            let (cmd, flags, positionals) = &grammars[rng.random_range(0..grammars.len())];
            args.push(cmd.to_string());
            for _ in 0..*positionals {
                if rng.random_bool(0.9) {
                    args.push(pick(&mut rng));
                }
            }
            for _ in 0..rng.random_range(0..5) {
                if flags.is_empty() {
                    break;
                }
                let (f, takes) = flags[rng.random_range(0..flags.len())].clone();
                args.push(f);
                if takes {
                    args.push(pick(&mut rng));
                }
            }
        }
        if rng.random_bool(0.05) {
            // A stray token where a flag should be.
            args.push(format!("--{}", pick(&mut rng)));
        }
        let (code, err, took) = run(&dir, &args);
        files.restore();
        slowest = slowest.max(took);
        if took > Duration::from_secs(5) {
            eprintln!(
                "slow ({:.1} s): seed {seed}: navband {}",
                took.as_secs_f64(),
                args.join(" ")
            );
        }
        let problem = match code {
            None => Some(format!("no exit within {HANG:?} (a hang) or killed by a signal")),
            Some(_) if err.contains("panicked") => Some("panicked".to_string()),
            Some(2) if err.trim().is_empty() => Some("exit 2 without a message".to_string()),
            Some(c @ 0..=2) => {
                codes[c as usize] += 1;
                None
            }
            Some(c) => Some(format!("exit {c}")),
        };
        if let Some(p) = problem {
            broken.push(format!("seed {seed}: {p}: navband {}\n{}", args.join(" "), err.trim()));
        }
    }
    eprintln!(
        "CLI arguments: {n} cases in {:.1} s (exit 0: {}, 1: {}, 2: {}), slowest {:.1} s",
        t0.elapsed().as_secs_f64(),
        codes[0],
        codes[1],
        codes[2],
        slowest.as_secs_f64()
    );
    let _ = std::fs::remove_dir_all(&top);
    assert!(
        broken.is_empty(),
        "{} of {n} cases broke the contract:\n{}",
        broken.len(),
        broken.join("\n\n")
    );
    assert!(codes[0] > 0 && codes[2] > 0, "the cases reached both work and refusals");
}

#[test]
fn command_lines_never_panic_or_hang() {
    fuzz(CASES);
}

#[test]
#[ignore = "long: 10000 command lines (cargo test --release -p navband-cli --test fuzz_cli -- --ignored)"]
fn fuzz_cli_long() {
    fuzz(LONG_CASES);
}
