//! The ETH/UCY pedestrian prediction benchmark on the shared recordings: the published
//! constant-velocity figures reproduced, and navband's predictor beating them on every scene
//! under both window rules. Skips when ../shared/data/pedestrians is absent.

mod common;

use navband::eval::prediction::{evaluate, leave_one_out, Protocol};
use navband::obstacle::recorded::Recording;
use navband::track::predict::Predictor;

/// Schöller et al. 2020, Table I (constant velocity, Schöller rule): ADE, FDE (m).
const PUBLISHED: [(&str, f64, f64); 3] = [
    ("biwi_eth", 0.58, 1.15),
    ("biwi_hotel", 0.27, 0.51),
    ("crowds_zara01", 0.34, 0.76),
];

fn recordings() -> Option<Vec<(&'static str, Recording)>> {
    let dir = common::shared_data("pedestrians")?;
    Some(
        PUBLISHED
            .iter()
            .map(|(s, _, _)| (*s, Recording::load(&dir.join(format!("{s}.txt"))).expect("recording")))
            .collect(),
    )
}

#[test]
fn the_constant_velocity_baseline_reproduces_the_published_table() {
    let Some(recs) = recordings() else { return };
    for ((scene, rec), (_, ade, fde)) in recs.iter().zip(PUBLISHED) {
        let s = evaluate(std::slice::from_ref(rec), Protocol::Schoeller, &[Predictor::Cvm]);
        let e = &s.models[0].errors;
        assert!(
            (e.ade - ade).abs() < 0.01 && (e.fde - fde).abs() < 0.01,
            "{scene}: cvm {:.4}/{:.4}, published {ade}/{fde}",
            e.ade,
            e.fde
        );
    }
}

#[test]
fn acv_beats_the_baseline_on_every_scene_under_both_rules_and_the_ca_filter_does_not() {
    let Some(recs) = recordings() else { return };
    let models = [
        Predictor::Cvm,
        Predictor::named("acv").unwrap(),
        Predictor::named("kf-ca").unwrap(),
    ];
    for (scene, rec) in &recs {
        for p in Protocol::ALL {
            let s = evaluate(std::slice::from_ref(rec), p, &models);
            assert!(s.windows > 100, "{scene} {p:?}: {} windows", s.windows);
            let [cvm, acv, ca] = [0, 1, 2].map(|i| &s.models[i].errors);
            assert!(
                acv.ade < cvm.ade && acv.fde < cvm.fde,
                "{scene} {p:?}: acv {:.4}/{:.4} vs cvm {:.4}/{:.4}",
                acv.ade,
                acv.fde,
                cvm.ade,
                cvm.fde
            );
            // The paper's model extrapolating its acceleration over 4.8 s predicts people worse.
            assert!(ca.fde > cvm.fde, "{scene} {p:?}");
            let cal = acv.calibration.as_ref().expect("acv has a covariance");
            for (a, b) in cal.within_1sigma.iter().zip(&cal.within_2sigma) {
                assert!(0.0 < *a && a <= b && *b <= 1.0, "{scene} {p:?}: {a} {b}");
            }
        }
    }
}

#[test]
fn leave_one_out_tunes_on_each_scene_and_scores_all() {
    let Some(recs) = recordings() else { return };
    let recs: Vec<Recording> = recs.into_iter().map(|(_, r)| r).collect();
    let table = leave_one_out(&recs);
    assert_eq!(table.len(), 3);
    for t in &table {
        assert_eq!(t.scores.len(), 6);
        assert_eq!(t.scores.iter().filter(|s| s.tuning_scene).count(), 2);
        assert!(t.params.invalid().is_none());
        // Tuned on a scene, acv is at least as good there as the defaults are.
        let tuned = t
            .scores
            .iter()
            .find(|s| s.tuning_scene && s.protocol == Protocol::Schoeller)
            .unwrap();
        let rec = recs
            .iter()
            .find(|r| r.path.display().to_string() == t.tuned_on)
            .unwrap();
        let d = evaluate(
            std::slice::from_ref(rec),
            Protocol::Schoeller,
            &[Predictor::named("acv").unwrap()],
        );
        let d = &d.models[0].errors;
        assert!(tuned.acv.0 + tuned.acv.1 <= d.ade + d.fde + 1e-12);
    }
}
