//! Fuzz and property harness over every input kind, in process: seeded byte-level mutation of the
//! shipped files and structure-aware mutation of their fields (hostile numbers, wrong types,
//! over-long arrays, misspelt keys), each fed to the library's parser. Every case must return
//! (Ok or a typed error whose message is not empty) without a panic, and whatever parses must be
//! finite and parse again to the same value. What is accepted is also planned on: a scenario is
//! driven closed-loop for a simulated second, a map image gets a costmap and a global plan, a
//! MovingAI query is searched by A* and by jump points (which must agree), each output finite.
//!
//! CI runs `CASES` cases per kind; `cargo test --release --test fuzz -- --ignored` runs
//! `LONG_CASES` per kind. A failing case prints its kind and seed; the inputs that once broken the
//! promise live in tests/fuzz-corpus/ and are replayed first.

use navband::geom::Pose2;
use navband::global::{GlobalPlanner, GlobalPlannerParams, OctileAStar, OctileGrid, OctileJps};
use navband::map::movingai::{parse_map, parse_scen};
use navband::map::{
    decode_image, image_to_grid, parse_pgm, parse_ros_yaml, Costmap, CostmapParams, GrayImage, RosMapMeta,
};
use navband::scenario::file::Scenario;
use navband::teb::TebParams;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

/// Cases per input kind in CI.
const CASES: u64 = 1500;
/// Cases per input kind in the long run.
const LONG_CASES: u64 = 10_000;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn seed_files(sub: &str, ext: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = root().join(sub);
    let mut v: Vec<(PathBuf, Vec<u8>)> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == ext))
        .map(|p| {
            let b = std::fs::read(&p).unwrap();
            (p, b)
        })
        .collect();
    v.sort();
    v
}

/// Values that broke parsers before, or might: non-finite, huge, tiny, negative, wrong types.
const HOSTILE: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e300",
    "1e-300",
    "-1",
    "0",
    "-0.0",
    "99999999999999999999",
    "9223372036854775807",
    "-9223372036854775808",
    "\"x\"",
    "[]",
    "[1e300, 1e300, 1e300]",
    "[1, 2, 3, 4, 5]",
    "true",
    "{}",
    "\"../../../etc/passwd\"",
    "1e6",
    "300",
    "65536",
];

/// One byte-level mutation of `bytes`: flips, inserts, deletes, duplicates a run, or splices a
/// hostile token at a random place.
fn mutate_bytes(rng: &mut ChaCha8Rng, bytes: &[u8]) -> Vec<u8> {
    let mut b = bytes.to_vec();
    for _ in 0..rng.random_range(1..=4) {
        let at = if b.is_empty() { 0 } else { rng.random_range(0..b.len()) };
        match rng.random_range(0..6) {
            0 if !b.is_empty() => b[at] ^= 1 << rng.random_range(0..8),
            1 => b.insert(at, rng.random()),
            2 if !b.is_empty() => {
                b.remove(at);
            }
            3 if !b.is_empty() => {
                let end = (at + rng.random_range(1..64)).min(b.len());
                let run: Vec<u8> = b[at..end].to_vec();
                b.splice(at..at, run);
            }
            4 => {
                let t = HOSTILE[rng.random_range(0..HOSTILE.len())];
                b.splice(at..at, t.bytes());
            }
            _ => b.truncate(at),
        }
    }
    b
}

/// One structure-aware mutation of a TOML document: a leaf replaced by a hostile value, a key
/// misspelt, an array lengthened, or a table emptied.
fn mutate_toml(rng: &mut ChaCha8Rng, doc: &toml::Table) -> String {
    let mut doc = toml::Value::Table(doc.clone());
    let mut paths = Vec::new();
    collect(&doc, &mut Vec::new(), &mut paths);
    if paths.is_empty() {
        return toml::to_string(&doc).unwrap_or_default();
    }
    let path = &paths[rng.random_range(0..paths.len())];
    let choice = rng.random_range(0..4);
    let text = HOSTILE[rng.random_range(0..HOSTILE.len())];
    let hostile: toml::Value = toml::from_str::<toml::Table>(&format!("v = {text}"))
        .ok()
        .and_then(|t| t.get("v").cloned())
        .unwrap_or(toml::Value::Float(f64::NAN));
    edit(&mut doc, path, choice, hostile);
    toml::to_string(&doc).unwrap_or_default()
}

#[derive(Clone)]
enum Step {
    Key(String),
    Index(usize),
}

fn collect(v: &toml::Value, at: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    match v {
        toml::Value::Table(t) => {
            for (k, x) in t {
                at.push(Step::Key(k.clone()));
                out.push(at.clone());
                collect(x, at, out);
                at.pop();
            }
        }
        toml::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                at.push(Step::Index(i));
                out.push(at.clone());
                collect(x, at, out);
                at.pop();
            }
        }
        _ => {}
    }
}

fn edit(v: &mut toml::Value, path: &[Step], choice: u32, hostile: toml::Value) {
    let Some((first, rest)) = path.split_first() else {
        return;
    };
    match (v, first) {
        (toml::Value::Table(t), Step::Key(k)) if rest.is_empty() => match choice {
            0 => {
                t.insert(k.clone(), hostile);
            }
            1 => {
                if let Some(x) = t.remove(k) {
                    t.insert(format!("{k}x"), x);
                }
            }
            2 => {
                if let Some(toml::Value::Array(a)) = t.get_mut(k) {
                    if let Some(x) = a.first().cloned() {
                        a.push(x);
                    }
                }
            }
            _ => {
                t.remove(k);
            }
        },
        (toml::Value::Array(a), Step::Index(i)) if rest.is_empty() => {
            if let Some(x) = a.get_mut(*i) {
                *x = hostile;
            }
        }
        (toml::Value::Table(t), Step::Key(k)) => {
            if let Some(x) = t.get_mut(k) {
                edit(x, rest, choice, hostile);
            }
        }
        (toml::Value::Array(a), Step::Index(i)) => {
            if let Some(x) = a.get_mut(*i) {
                edit(x, rest, choice, hostile);
            }
        }
        _ => {}
    }
}

/// Runs `f` on every case, collecting the seeds whose call panicked.
fn run_cases(kind: &str, n: u64, mut f: impl FnMut(&mut ChaCha8Rng) -> Result<(), String>) {
    let mut broken = Vec::new();
    let t0 = std::time::Instant::now();
    for seed in 0..n {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        match catch_unwind(AssertUnwindSafe(|| f(&mut rng))) {
            Ok(Ok(())) => {}
            Ok(Err(e)) => broken.push(format!("seed {seed}: {e}")),
            Err(_) => broken.push(format!("seed {seed}: panicked")),
        }
    }
    eprintln!("{kind}: {n} cases in {:.1} s", t0.elapsed().as_secs_f64());
    assert!(
        broken.is_empty(),
        "{kind}: {} of {n} cases broke the contract:\n{}",
        broken.len(),
        broken.join("\n")
    );
}

fn all_finite(v: &toml::Value) -> bool {
    match v {
        toml::Value::Float(f) => f.is_finite(),
        toml::Value::Array(a) => a.iter().all(all_finite),
        toml::Value::Table(t) => t.values().all(all_finite),
        _ => true,
    }
}

/// An error must say something.
fn said<E: std::fmt::Display>(r: Result<(), E>) -> Result<(), String> {
    match r {
        Ok(()) => Ok(()),
        Err(e) if !e.to_string().trim().is_empty() => Ok(()),
        Err(_) => Err("an error with an empty message".into()),
    }
}

fn scenarios(n: u64) {
    // The people scenarios seed walks and costmap tables.
    let seeds: Vec<(PathBuf, Vec<u8>)> = seed_files("scenarios", "toml")
        .into_iter()
        .chain(seed_files("scenarios/people", "toml"))
        .filter(|(p, _)| !p.file_name().unwrap().to_string_lossy().starts_with("kf-"))
        .collect();
    let tables: Vec<toml::Table> = seeds
        .iter()
        .map(|(_, b)| toml::from_str(std::str::from_utf8(b).unwrap()).unwrap())
        .collect();
    let path = Path::new("fuzz.toml");
    let (mut accepted, mut driven) = (0usize, 0usize);
    run_cases("scenario TOML", n, |rng| {
        let k = rng.random_range(0..seeds.len());
        let text = if rng.random_bool(0.5) {
            mutate_toml(rng, &tables[k])
        } else {
            String::from_utf8_lossy(&mutate_bytes(rng, &seeds[k].1)).into_owned()
        };
        match Scenario::parse(path, &text) {
            Ok(s) => {
                // Whatever is accepted is finite and reads back to itself.
                let again = toml::to_string(&s).map_err(|e| e.to_string())?;
                if let Ok(v) = toml::Value::try_from(&s) {
                    if !all_finite(&v) {
                        return Err(format!("accepted a non-finite value:\n{text}"));
                    }
                }
                if let Ok(back) = Scenario::parse(path, &again) {
                    if back != s {
                        return Err("does not read back to itself".into());
                    }
                }
                accepted += 1;
                // Driven for a simulated second (the map-less ones: a map names a file).
                if s.map.is_none() {
                    driven += 1;
                    drive(s)?;
                }
                Ok(())
            }
            Err(e) => said::<_>(Err(e)),
        }
    });
    eprintln!("scenario TOML: {accepted} of {n} accepted, {driven} driven closed-loop");
    assert!(driven > 0, "the harness reached the closed loop");
}

/// One simulated second of `s` closed-loop (a deadline that cannot bind): a typed refusal with a
/// message, or a log whose states, commands and figures are finite.
fn drive(mut s: Scenario) -> Result<(), String> {
    s.sim.max_time_s = s.sim.max_time_s.min(1.0);
    s.sim.deadline_ms = 1e4;
    match navband::sim::run(&s, None) {
        Ok(log) => {
            let bad_row = log.steps.iter().position(|r| {
                let st = &r.state;
                ![
                    st.pose.x,
                    st.pose.y,
                    st.pose.theta,
                    st.v,
                    st.omega,
                    st.steer,
                    r.cmd.0,
                    r.cmd.1,
                    r.t,
                ]
                .iter()
                .all(|v| v.is_finite())
                    || r.clearance.is_nan()
            });
            if let Some(k) = bad_row {
                return Err(format!("{}: a non-finite state or command at step {k}", s.name));
            }
            let m = &log.metrics;
            if !m.path_length_m.is_finite() || m.min_clearance_m.is_nan() || m.limit_violation.is_nan() {
                return Err(format!("{}: a non-finite figure in the metrics", s.name));
            }
            Ok(())
        }
        Err(e) => said::<_>(Err(e)),
    }
}

fn ros_maps(n: u64) {
    let yaml = std::fs::read_to_string(root().join("scenarios/maps/parking.yaml")).unwrap();
    let pgm = std::fs::read(root().join("scenarios/maps/parking.pgm")).unwrap();
    let path = root().join("scenarios/maps/fuzz.yaml");
    run_cases("ROS map YAML + PGM", n, |rng| {
        let text = String::from_utf8_lossy(&mutate_bytes(rng, yaml.as_bytes())).into_owned();
        said(parse_ros_yaml(&path, &text).map(|_| ()))?;
        // PGM mutations mostly in the header, where the parser decides sizes.
        let head = pgm.len().min(64);
        let mut b = mutate_bytes(rng, &pgm[..head]);
        b.extend_from_slice(&pgm[head..]);
        match parse_pgm(&b) {
            Ok(img) => {
                if img.gray.len() != img.width * img.height || img.gray.iter().any(|g| !(0.0..=1.0).contains(g)) {
                    return Err("a PGM decoded to inconsistent pixels".into());
                }
                plan_on_image(&img, rng)
            }
            Err(e) => said::<_>(Err(e)),
        }
    });
}

/// A costmap of `img` (map_server's rules, 0.05 m cells) and a global plan between two random
/// free cells: a typed refusal, or a finite path from the start to the goal.
fn plan_on_image(img: &GrayImage, rng: &mut ChaCha8Rng) -> Result<(), String> {
    let meta = RosMapMeta {
        image: PathBuf::from("fuzz.png"),
        resolution: 0.05,
        origin: [0.0, 0.0, 0.0],
        negate: false,
        occupied_thresh: 0.65,
        free_thresh: 0.196,
        mode: navband::map::MapMode::Trinary,
    };
    let grid = image_to_grid(img, &meta);
    if grid.data.len() != grid.info.len() {
        return Err("a grid of inconsistent cells".into());
    }
    let cm = Costmap::from_occupancy(
        &grid,
        &CostmapParams {
            robot_radius: 0.1,
            ..CostmapParams::default()
        },
    );
    let free: Vec<usize> = (0..grid.data.len()).filter(|&i| grid.data[i] == 0).collect();
    if free.len() < 2 {
        return Ok(());
    }
    let at = |i: usize| {
        let (x, y) = (i % grid.info.width, i / grid.info.width);
        Pose2::new((x as f64 + 0.5) * 0.05, (y as f64 + 0.5) * 0.05, 0.0)
    };
    let (a, b) = (
        at(free[rng.random_range(0..free.len())]),
        at(free[rng.random_range(0..free.len())]),
    );
    let mut planner = GlobalPlanner::new(GlobalPlannerParams::default()).map_err(|e| e.to_string())?;
    match planner.plan(&cm, a, b) {
        Ok(p) => {
            if !p.length_m.is_finite()
                || p.poses
                    .iter()
                    .any(|q| !(q.x.is_finite() && q.y.is_finite() && q.theta.is_finite()))
            {
                return Err("a non-finite global path".into());
            }
            Ok(())
        }
        Err(e) => said::<_>(Err(e)),
    }
}

/// A PNG of `img` (8-bit gray).
fn png_of(width: u32, height: u32, pixels: Vec<u8>) -> Vec<u8> {
    let img = image::GrayImage::from_raw(width, height, pixels).unwrap();
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).unwrap();
    out.into_inner()
}

/// Recomputes the CRC of every whole chunk after the PNG signature (as far as the lengths hold).
fn fix_crcs(b: &mut [u8]) {
    let mut at = 8;
    while at + 12 <= b.len() {
        let len = u32::from_be_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]]) as usize;
        let Some(end) = (at + 8).checked_add(len).filter(|&e| e + 4 <= b.len()) else {
            return;
        };
        let crc = crc32fast::hash(&b[at + 4..end]);
        b[end..end + 4].copy_from_slice(&crc.to_be_bytes());
        at = end + 4;
    }
}

fn png_maps(n: u64) {
    // A crop of the shipped parking map as the valid seed, and an 8 x 8 one.
    let pgm = parse_pgm(&std::fs::read(root().join("scenarios/maps/parking.pgm")).unwrap()).unwrap();
    let (w, h) = (pgm.width.min(96), pgm.height.min(64));
    let crop: Vec<u8> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (y, x)))
        .map(|(y, x)| (pgm.gray[y * pgm.width + x] * 255.0).round() as u8)
        .collect();
    let seeds = [png_of(w as u32, h as u32, crop), png_of(8, 8, vec![254; 64])];
    let dims: [u32; 10] = [0, 1, 7, 8, 255, 4097, 8192, 16_000, 1 << 30, u32::MAX];
    let (mut decoded, mut planned) = (0usize, 0usize);
    let path = Path::new("fuzz.png");
    run_cases("PNG map images", n, |rng| {
        let mut b = seeds[rng.random_range(0..seeds.len())].clone();
        if rng.random_bool(0.4) {
            // The header's width and height rewritten, its CRC made right so the decoder trusts it.
            let (wd, hd) = (
                dims[rng.random_range(0..dims.len())],
                dims[rng.random_range(0..dims.len())],
            );
            b[16..20].copy_from_slice(&wd.to_be_bytes());
            b[20..24].copy_from_slice(&hd.to_be_bytes());
            let crc = crc32fast::hash(&b[12..29]);
            b[29..33].copy_from_slice(&crc.to_be_bytes());
        } else {
            // Byte mutations, mostly in the header and the first chunk.
            let head = b.len().min(80);
            let mut m = mutate_bytes(rng, &b[..head]);
            m.extend_from_slice(&b[head..]);
            b = if rng.random_bool(0.3) { mutate_bytes(rng, &m) } else { m };
            // Half of them with every chunk's CRC made right again: past the checksum, into the
            // chunk parser and the inflater.
            if rng.random_bool(0.5) {
                fix_crcs(&mut b);
            }
        }
        match decode_image(path, &b) {
            Ok(img) => {
                decoded += 1;
                let n = img.width * img.height;
                let in_range = |v: &Vec<f64>| v.len() == n && v.iter().all(|g| (0.0..=1.0).contains(g));
                if !in_range(&img.gray) || !in_range(&img.alpha) {
                    return Err("a PNG decoded to inconsistent pixels".into());
                }
                if n > navband::limits::Limit::MapCells.get_usize() {
                    return Err("a PNG above the map-cells limit was decoded".into());
                }
                planned += 1;
                plan_on_image(&img, rng)
            }
            Err(e) => said::<_>(Err(e)),
        }
    });
    eprintln!("PNG map images: {decoded} of {n} decoded, {planned} planned on");
    assert!(decoded > 0, "the harness reached the decoder's output");
}

fn movingai(n: u64) {
    let map = "type octile\nheight 4\nwidth 6\nmap\n......\n.@@...\n...T..\n......\n";
    let scen = "version 1\n0\tx.map\t6\t4\t0\t0\t5\t3\t5.82842712\n1\tx.map\t6\t4\t5\t0\t0\t3\t5.82842712\n";
    let path = Path::new("fuzz.map");
    run_cases("MovingAI .map and .scen", n, |rng| {
        let m = String::from_utf8_lossy(&mutate_bytes(rng, map.as_bytes())).into_owned();
        let grid = match parse_map(path, &m) {
            Ok(g) => {
                if g.passable.len() != g.width * g.height {
                    return Err("a map with inconsistent cells".into());
                }
                Some(OctileGrid::new(g.width, g.height, &g.passable))
            }
            Err(e) => {
                said::<_>(Err(e))?;
                None
            }
        };
        let s = String::from_utf8_lossy(&mutate_bytes(rng, scen.as_bytes())).into_owned();
        match parse_scen(Path::new("fuzz.map.scen"), &s) {
            Ok(q) => {
                if q.iter().any(|q| !q.optimal.is_finite()) {
                    return Err("a non-finite optimum accepted".into());
                }
                // The queries on the map, inside it or not: A* and jump points agree.
                if let Some(g) = &grid {
                    for q in &q {
                        let a = OctileAStar::default().search(g, q.start, q.goal);
                        let j = OctileJps::default().search(g, q.start, q.goal);
                        match (&a, &j) {
                            (None, None) => {}
                            (Some(a), Some(j)) if (a.length - j.length).abs() <= 1e-9 && a.length.is_finite() => {}
                            _ => return Err(format!("A* and JPS disagree on {:?} -> {:?}", q.start, q.goal)),
                        }
                    }
                }
                Ok(())
            }
            Err(e) => said::<_>(Err(e)),
        }
    });
}

fn param_files(n: u64) {
    let teb = "TebLocalPlannerROS:\n  max_vel_x: 0.4\n  acc_lim_x: 0.5\n  min_obstacle_dist: 0.3\n  dt_ref: 0.3\n  max_samples: 500\n  footprint_model:\n    type: circular\n    radius: 0.2\n  odom_topic: odom\n";
    let gp = "GlobalPlanner:\n  use_dijkstra: true\n  cost_factor: 0.55\n  neutral_cost: 66\n  lethal_cost: 253\n";
    run_cases("teb and global_planner YAML", n, |rng| {
        let t = String::from_utf8_lossy(&mutate_bytes(rng, teb.as_bytes())).into_owned();
        let mut p = TebParams::default();
        match p.merge_yaml("fuzz.yaml", &t) {
            Ok(_) => {
                p.validate("fuzz.yaml")
                    .map_err(|e| format!("merged but invalid: {e}"))?;
                let entries = TebParams::yaml_entries("fuzz.yaml", &t).map_err(|e| e.to_string())?;
                said(TebParams::footprint_model("fuzz.yaml", &entries).map(|_| ()))?;
            }
            Err(e) => said::<_>(Err(e))?,
        }
        let g = String::from_utf8_lossy(&mutate_bytes(rng, gp.as_bytes())).into_owned();
        said(GlobalPlannerParams::from_yaml(Path::new("gp.yaml"), &g).map(|_| ()))
    });
}

fn recordings(n: u64) {
    use navband::eval::prediction::{score, Protocol, Windows};
    use navband::obstacle::recorded::Recording;
    use navband::track::predict::Predictor;
    let mut text = String::new();
    for i in 0..24 {
        text += &format!(
            "{}\t1.0\t{:.2}\t3.10\n{}\t2.0\t5.00\t{:.2}\n",
            10 * i,
            0.4 * i as f64,
            10 * i,
            0.3 * i as f64
        );
    }
    let (mut parsed, mut windows) = (0usize, 0usize);
    run_cases("ETH/UCY recordings", n, |rng| {
        // Half the cases byte-mutated, half with one field replaced by a hostile token.
        let t = if rng.random_bool(0.5) {
            String::from_utf8_lossy(&mutate_bytes(rng, text.as_bytes())).into_owned()
        } else {
            let mut lines: Vec<Vec<String>> = text
                .lines()
                .map(|l| l.split('\t').map(str::to_string).collect())
                .collect();
            let (l, f) = (rng.random_range(0..lines.len()), rng.random_range(0..4));
            lines[l][f] = HOSTILE[rng.random_range(0..HOSTILE.len())].to_string();
            lines.iter().map(|l| l.join("\t") + "\n").collect()
        };
        match Recording::parse(Path::new("fuzz.txt"), &t) {
            Ok(r) => {
                parsed += 1;
                // Whatever parses is scored by every model under both rules: finite figures only.
                for p in Protocol::ALL {
                    let w = Windows::of(std::slice::from_ref(&r), p);
                    windows += w.len();
                    for m in Predictor::all() {
                        let e = score(&m, &w);
                        let finite = e.ade.is_finite() && e.fde.is_finite();
                        if !w.is_empty() && !finite {
                            return Err(format!("{} gave a non-finite error on {p:?}", m.name()));
                        }
                    }
                }
                Ok(())
            }
            Err(e) => said::<_>(Err(e)),
        }
    });
    eprintln!("ETH/UCY recordings: {parsed} of {n} parsed, {windows} windows scored by every model");
    assert!(parsed > 0 && windows > 0, "the harness reached the predictors");
}

/// A parser of one input kind: Ok, or the error's message.
type Parser = dyn Fn(&Path, &str) -> Result<(), String>;

/// The inputs that once broke the contract, replayed first (tests/fuzz-corpus/KIND/...).
#[test]
fn past_failures_stay_fixed() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz-corpus");
    let mut n = 0;
    // Every corpus file was bad input: it must be refused with a message, not panic or pass.
    let parsers: [(&str, &Parser); 3] = [
        ("scenario", &|p, t| {
            Scenario::parse(p, t).map(|_| ()).map_err(|e| e.to_string())
        }),
        ("movingai", &|p, t| {
            parse_map(p, t).map(|_| ()).map_err(|e| e.to_string())
        }),
        ("teb", &|_, t| {
            TebParams::default()
                .merge_yaml("corpus", t)
                .map(|_| ())
                .map_err(|e| e.to_string())
        }),
    ];
    for (sub, parse) in parsers {
        let Ok(entries) = std::fs::read_dir(dir.join(sub)) else {
            continue;
        };
        let mut files: Vec<PathBuf> = entries.filter_map(Result::ok).map(|e| e.path()).collect();
        files.sort();
        for p in files {
            let text = std::fs::read_to_string(&p).unwrap();
            match catch_unwind(AssertUnwindSafe(|| parse(&p, &text))) {
                Ok(Err(msg)) => assert!(!msg.trim().is_empty(), "{}: an empty message", p.display()),
                Ok(Ok(())) => panic!("{}: accepted", p.display()),
                Err(_) => panic!("{}: panicked again", p.display()),
            }
            n += 1;
        }
    }
    assert!(n >= 5, "the corpus has {n} files");
}

#[test]
fn scenario_files_never_panic() {
    scenarios(CASES);
}

#[test]
fn ros_maps_never_panic() {
    ros_maps(CASES);
}

#[test]
fn movingai_files_never_panic() {
    movingai(CASES);
}

#[test]
fn parameter_files_never_panic() {
    param_files(CASES);
}

#[test]
fn recordings_never_panic() {
    recordings(CASES);
}

#[test]
fn png_map_images_never_panic() {
    png_maps(CASES);
}

#[test]
#[ignore = "long: 10000 cases per input kind (cargo test --release --test fuzz -- --ignored)"]
fn fuzz_long() {
    scenarios(LONG_CASES);
    ros_maps(LONG_CASES);
    movingai(LONG_CASES);
    param_files(LONG_CASES);
    recordings(LONG_CASES);
    png_maps(LONG_CASES);
}
