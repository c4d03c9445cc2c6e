//! Octile shortest paths against MovingAI's published optima: every query of arena and
//! 16room_004, a seeded sample of the two 512x512 maps, with both plain A* and jump point search.

mod common;

use navband::eval::movingai::{evaluate, OctileSearch};
use navband::map::movingai::{load_scen, Query};
use rand::seq::SliceRandom;
use rand::SeedableRng;

fn queries(name: &str, sample: Option<usize>) -> Option<Vec<Query>> {
    let dir = common::shared_data("movingai")?;
    let mut q = load_scen(&dir.join(format!("{name}.map.scen"))).expect("scenario file");
    if let Some(n) = sample {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2026);
        q.shuffle(&mut rng);
        q.truncate(n);
    }
    Some(q)
}

fn all_optimal(name: &str, sample: Option<usize>) {
    let Some(q) = queries(name, sample) else { return };
    for search in [OctileSearch::Jps, OctileSearch::AStar] {
        let r = evaluate(&q, search).unwrap();
        assert_eq!(r.queries, q.len());
        assert_eq!(r.solved, q.len(), "{name} {search:?}: unsolved {:?}", r.failures);
        assert_eq!(r.optimal, q.len(), "{name} {search:?}: not optimal {:?}", r.failures);
    }
}

#[test]
fn arena_every_query_optimal() {
    all_optimal("arena", None);
}

#[test]
fn room_every_query_optimal() {
    all_optimal("16room_004", None);
}

#[test]
fn random512_sample_optimal() {
    all_optimal("random512-10-1", Some(300));
}

#[test]
fn maze512_sample_optimal() {
    all_optimal("maze512-8-6", Some(150));
}
