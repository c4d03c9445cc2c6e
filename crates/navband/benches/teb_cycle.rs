//! Warm TEB cycles on the four Table 2 / test_optim scenarios (single band, obstacles frozen), and
//! the band's normal-equation solve against nalgebra's dense Cholesky on the same matrix (the
//! peer measured in the same run; the ratio is printed).
//! Run: `cargo bench -p navband --bench teb_cycle`.

use criterion::{criterion_group, criterion_main, Criterion};
use navband::scenario::file::Scenario;
use navband::teb::solver::{BandMatrix, BANDWIDTH};
use navband::teb::TebPlanner;
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

const SCENARIOS: [&str; 4] = ["paper-static", "paper-constant-velocity", "test-optim", "paper-all"];

fn warm_cycles(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut group = c.benchmark_group("teb_warm_cycle");
    for name in SCENARIOS {
        let sc = Scenario::load(&dir.join(format!("{name}.toml"))).expect("shipped scenario");
        let obstacles = sc.frozen_obstacles();
        let vias = sc.via_point_list();
        let req = sc.request(&obstacles, None, &vias);
        let mut planner = TebPlanner::new(sc.planner.clone()).expect("valid parameters");
        for _ in 0..10 {
            planner.plan(&req);
        }
        group.bench_function(name, |b| b.iter(|| black_box(planner.plan(&req).band.len())));
    }
    group.finish();
}

/// A random diagonally dominant band matrix of dimension `n`.
fn band_matrix(n: usize) -> (BandMatrix, nalgebra::DMatrix<f64>) {
    let mut m = BandMatrix::default();
    m.reset(n);
    let mut dense = nalgebra::DMatrix::<f64>::zeros(n, n);
    let mut state = 12345u64;
    for i in 0..n {
        for j in i.saturating_sub(BANDWIDTH)..=i {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let r = ((state >> 33) as f64 / (1u64 << 31) as f64) - 0.5;
            let v = if i == j { 30.0 + r } else { r };
            m.add(i, j, v);
            dense[(i, j)] = v;
            dense[(j, i)] = v;
        }
    }
    (m, dense)
}

fn solve_vs_dense(c: &mut Criterion) {
    // A 90-pose band: 4 · 90 − 1 variables.
    let n = 359;
    let (m, dense) = band_matrix(n);
    let rhs = vec![1.0; n];
    let mut group = c.benchmark_group("normal_equations_359");
    group.bench_function("navband_banded_cholesky", |b| {
        b.iter(|| {
            let mut f = m.clone();
            f.cholesky();
            let mut x = rhs.clone();
            f.solve(&mut x);
            black_box(x[0])
        })
    });
    group.bench_function("nalgebra_dense_cholesky", |b| {
        b.iter(|| {
            let f = dense.clone().cholesky().expect("positive definite");
            black_box(f.solve(&nalgebra::DVector::from_element(n, 1.0))[0])
        })
    });
    group.finish();
    // The ratio from a plain timing of both in this run.
    let time = |f: &dyn Fn()| {
        let t = Instant::now();
        for _ in 0..50 {
            f();
        }
        t.elapsed().as_secs_f64() / 50.0
    };
    let ours = time(&|| {
        let mut f = m.clone();
        f.cholesky();
        let mut x = rhs.clone();
        f.solve(&mut x);
        black_box(x[0]);
    });
    let peer = time(&|| {
        let f = dense.clone().cholesky().expect("positive definite");
        black_box(f.solve(&nalgebra::DVector::from_element(n, 1.0))[0]);
    });
    println!(
        "normal equations, n = {n}: banded {:.1} us, nalgebra dense {:.1} us, ratio {:.1}x",
        ours * 1e6,
        peer * 1e6,
        peer / ours
    );
}

criterion_group!(benches, warm_cycles, solve_vs_dense);
criterion_main!(benches);
