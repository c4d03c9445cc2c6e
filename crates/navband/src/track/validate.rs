//! Domains of the tracker's settings, checked where settings enter from outside (the Python
//! package's keyword arguments): a filter with a zero or negative noise, a gate of NaN or a birth
//! window wider than the 32-update hit mask would give NaN tracks or none, so it is refused.

use super::TrackerParams;

impl TrackerParams {
    /// The first setting out of its domain, as (field, expected), nested fields as `acv.x` and
    /// `imm.x`; None when every setting is usable.
    pub fn invalid(&self) -> Option<(String, &'static str)> {
        let positive = |v: f64| v > 0.0 && v.is_finite();
        let nonneg = |v: f64| v >= 0.0 && v.is_finite();
        for (name, v) in [
            ("sigma_a", self.sigma_a),
            ("measurement_std", self.measurement_std),
            ("gate", self.gate),
            ("moving_significance", self.moving_significance),
            ("classifier_sigma_a", self.classifier_sigma_a),
            ("initial_velocity_std", self.initial_velocity_std),
            ("initial_acceleration_std", self.initial_acceleration_std),
            ("history_period_s", self.history_period_s),
            ("imm.quiet_sigma_a", self.imm.quiet_sigma_a),
            ("imm.manoeuvre_sigma_a", self.imm.manoeuvre_sigma_a),
            ("imm.quiet_sojourn_s", self.imm.quiet_sojourn_s),
            ("imm.manoeuvre_sojourn_s", self.imm.manoeuvre_sojourn_s),
        ] {
            if !positive(v) {
                return Some((name.into(), "a finite number above 0"));
            }
        }
        for (name, v) in [
            ("min_moving_speed", self.min_moving_speed),
            ("prediction_margin_max_m", self.prediction_margin_max_m),
        ] {
            if !nonneg(v) {
                return Some((name.into(), "a finite number >= 0"));
            }
        }
        if !(0.0..=10.0).contains(&self.prediction_margin_sigmas) {
            return Some(("prediction_margin_sigmas".into(), "a number from 0 to 10"));
        }
        if !(1..=32).contains(&self.birth_window) {
            return Some(("birth_window".into(), "a whole number from 1 to 32 (updates)"));
        }
        if !(1..=self.birth_window).contains(&self.birth_hits) {
            return Some(("birth_hits".into(), "a whole number from 1 to birth_window"));
        }
        if self.death_misses == 0 {
            return Some(("death_misses".into(), "a whole number above 0 (updates)"));
        }
        if let Some((k, e)) = self.acv.invalid() {
            return Some((format!("acv.{k}"), e));
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_are_valid_and_each_bad_setting_is_named() {
        assert_eq!(TrackerParams::default().invalid(), None);
        type Spoil = fn(&mut TrackerParams);
        let cases: [(Spoil, &str); 7] = [
            (|p| p.measurement_std = 0.0, "measurement_std"),
            (|p| p.gate = f64::NAN, "gate"),
            (|p| p.birth_window = 33, "birth_window"),
            (|p| p.birth_hits = 6, "birth_hits"),
            (|p| p.imm.quiet_sojourn_s = -1.0, "imm.quiet_sojourn_s"),
            (|p| p.acv.smoothing_window = 0, "acv.smoothing_window"),
            (
                |p| p.prediction_margin_sigmas = f64::INFINITY,
                "prediction_margin_sigmas",
            ),
        ];
        for (spoil, field) in cases {
            let mut p = TrackerParams::default();
            spoil(&mut p);
            assert_eq!(p.invalid().map(|e| e.0), Some(field.to_string()));
        }
    }
}
