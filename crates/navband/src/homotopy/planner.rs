//! The homotopy-class planner: keeps up to max_number_classes candidate bands, one per class,
//! warm-starts each every cycle, adds candidates from the exploration when classes are missing,
//! optimises them all in parallel (rayon; each candidate is independent, so results do not depend
//! on the thread count), drops duplicates and hopeless detours, and selects by cost with teb's
//! hysteresis, initial-plan preference and switching block.

use super::explore::{explore, Exploration};
use super::signature::Signature;
use crate::geom::{Pose2, Vec2};
use crate::teb::{
    Budget, Candidate, LocalPlan, LocalPlanner, Plan, Request, Status, TebParamError, TebParams, TebPlanner,
};
use rayon::prelude::*;

/// One candidate band and its last plan.
#[derive(Debug)]
struct Slot {
    /// Stable id.
    id: u64,
    planner: TebPlanner,
    /// The initial path (None: the planner's own initialisation = the initial plan's class).
    path: Option<Vec<Vec2>>,
    /// Whether this is the initial plan's candidate.
    initial: bool,
    plan: Option<Plan>,
    signature: Signature,
    /// The signature of the path the exploration proposed it with.
    explored: Signature,
    cost: f64,
    /// Consecutive optimisations that ended infeasible.
    infeasible_cycles: usize,
    /// Whether the last cycle skipped this (parked) candidate: its plan is from an earlier cycle.
    stale: bool,
}

/// The planner.
#[derive(Debug)]
pub struct HomotopyPlanner {
    params: TebParams,
    /// The speed limit in force (m/s), given to every candidate's planner.
    speed_limit: Option<f64>,
    /// The parameters as configured, before a speed limit.
    configured: TebParams,
    slots: Vec<Slot>,
    next_id: u64,
    selected: Option<u64>,
    last_switch_s: f64,
    goal: Option<Pose2>,
    cycle: u64,
    /// Classes proposed by the exploration whose candidates were dropped, each blocked until
    /// the given cycle.
    blocked: Vec<(Signature, u64)>,
    /// Cycles the next exploration waits after fruitless ones, and the cycle it may run.
    explore_backoff: u64,
    next_explore: u64,
}

use crate::teb::INFEASIBLE_COST;

impl HomotopyPlanner {
    /// A planner with validated parameters.
    pub fn new(params: TebParams) -> Result<Self, TebParamError> {
        params.validate("parameters")?;
        Ok(Self {
            configured: params.clone(),
            params,
            speed_limit: None,
            slots: Vec::new(),
            next_id: 0,
            selected: None,
            last_switch_s: f64::NEG_INFINITY,
            goal: None,
            cycle: 0,
            blocked: Vec::new(),
            explore_backoff: 0,
            next_explore: 0,
        })
    }

    /// The validated parameters in force.
    pub fn params(&self) -> &TebParams {
        &self.params
    }

    /// Caps max_vel_x and max_vel_x_backwards of every candidate at `limit` (m/s), or lifts the
    /// cap (None): [`TebPlanner::set_speed_limit`].
    pub fn set_speed_limit(&mut self, limit: Option<f64>) {
        self.speed_limit = limit;
        let c = &self.configured.robot;
        crate::teb::apply_speed_limit(&mut self.params, (c.max_vel_x, c.max_vel_x_backwards), limit);
        for s in &mut self.slots {
            s.planner.set_speed_limit(limit);
        }
    }

    /// The homotopy signature of the candidate `id` as last optimised, while it lives.
    pub fn signature_of(&self, id: u64) -> Option<&Signature> {
        self.slots.iter().find(|s| s.id == id).map(|s| &s.signature)
    }

    /// Forgets every candidate.
    pub fn reset(&mut self) {
        self.slots.clear();
        self.selected = None;
        self.goal = None;
        self.blocked.clear();
        self.explore_backoff = 0;
        self.next_explore = 0;
    }

    fn add_slot(&mut self, path: Option<Vec<Vec2>>, initial: bool, signature: Signature) {
        let mut planner = TebPlanner::new(self.configured.clone()).expect("validated in new");
        planner.set_speed_limit(self.speed_limit);
        self.slots.push(Slot {
            id: self.next_id,
            planner,
            path,
            initial,
            plan: None,
            explored: signature.clone(),
            signature,
            cost: f64::INFINITY,
            infeasible_cycles: 0,
            stale: false,
        });
        self.next_id += 1;
    }

    /// Plans a cycle for `req` at time `now_s` (s) (for switching_blocking_period).
    pub fn plan(&mut self, req: &Request, now_s: f64) -> LocalPlan {
        let p = self.params.clone();
        if self.goal.is_some_and(|g| g.pos().dist(req.goal.pos()) > 1e-9) {
            self.reset();
        }
        self.goal = Some(req.goal);
        self.cycle += 1;
        if !self.slots.iter().any(|s| s.initial) {
            self.add_slot(req.initial_path.map(<[Vec2]>::to_vec), true, Signature::default());
        }
        if self.slots.len() < p.homotopy.max_number_classes && self.cycle >= self.next_explore {
            self.explore_new(req, &p);
        }
        // A detour that stayed infeasible park_infeasible_after_cycles cycles is parked: it keeps
        // its class (so exploration does not find it again) but is re-optimised only every
        // parked_replan_period cycles; meanwhile it is neither reported nor selectable.
        let cycle = self.cycle;
        let selected = self.selected;
        for s in &mut self.slots {
            let parked = p.navband.park_infeasible_after_cycles > 0
                && !s.initial
                && Some(s.id) != selected
                && s.infeasible_cycles >= p.navband.park_infeasible_after_cycles;
            s.stale = parked && cycle.wrapping_add(s.id) % p.navband.parked_replan_period as u64 != 0;
        }
        // Optimise every candidate (in parallel when enabled); each is independent. The selected
        // candidate (before the first selection: the initial plan's), and a new one in its first
        // cycle, get teb's whole budget; the other alternatives alternative_outer_iterations ×
        // alternative_inner_iterations, warm-started every cycle (0: the whole budget).
        let full = |s: &Slot| Some(s.id) == selected || (selected.is_none() && s.initial) || s.plan.is_none();
        let share = |want: usize, all: usize| if want == 0 { all } else { want.min(all) };
        let run = |s: &mut Slot| {
            if s.stale {
                return;
            }
            let all = Budget::of(&p);
            let budget = if full(s) {
                all
            } else {
                Budget {
                    outer: share(p.navband.alternative_outer_iterations, all.outer),
                    inner: share(p.navband.alternative_inner_iterations, all.inner),
                }
            };
            let r = req.clone().with_initial_path(s.path.as_deref().or(req.initial_path));
            let plan = s.planner.plan_with_budget(&r, budget);
            s.signature = Signature::of_band(&plan.band, req.obstacles);
            s.cost = selection_cost(&plan, &p)
                * if s.initial {
                    p.homotopy.selection_prefer_initial_plan
                } else {
                    1.0
                };
            s.infeasible_cycles = if plan.status == Status::Ok {
                0
            } else {
                s.infeasible_cycles + 1
            };
            s.plan = Some(plan);
        };
        if p.homotopy.enable_multithreading {
            self.slots.par_iter_mut().for_each(run);
        } else {
            self.slots.iter_mut().for_each(run);
        }
        self.prune(&p);
        let best = self.select(&p, now_s);
        let parked = self.slots.iter().filter(|s| s.stale).count();
        let selected = self.slots[..best].iter().filter(|s| !s.stale).count();
        let candidates: Vec<Candidate> = self
            .slots
            .iter()
            .filter(|s| !s.stale)
            .map(|s| Candidate {
                id: s.id,
                plan: s.plan.clone().expect("planned above"),
                cost: s.cost,
                initial: s.initial,
            })
            .collect();
        LocalPlan {
            selected,
            candidates,
            parked,
        }
    }

    /// New candidates from the exploration for the classes still missing; fruitless explorations
    /// back off exponentially.
    fn explore_new(&mut self, req: &Request, p: &TebParams) {
        // Along a route (a map's global path), the exploration looks max_global_plan_lookahead_dist
        // along it; its paths go on along the rest of the route.
        let (goal, tail) = req.initial_path.map_or((req.goal.pos(), &[][..]), |route| {
            route_split(route, p.trajectory.max_global_plan_lookahead_dist).unwrap_or((req.goal.pos(), &[][..]))
        });
        let e = Exploration {
            start: req.start.pos(),
            goal,
            tail,
            obstacles: req.obstacles,
            field: req.field,
            radius: req.footprint.bounding_radius(),
            speed: 0.9 * p.robot.max_vel_x,
            seed: p.navband.roadmap_seed.wrapping_add(self.cycle),
            // Exploring may take at most half the optimiser's budget.
            deadline: req.deadline.map(|d| {
                let now = std::time::Instant::now();
                now + d.saturating_duration_since(now) / 2
            }),
        };
        let cycle = self.cycle;
        self.blocked.retain(|(_, until)| *until > cycle);
        let known: Vec<Signature> = self
            .slots
            .iter()
            .filter(|s| s.plan.is_some())
            .map(|s| s.signature.clone())
            .chain(self.blocked.iter().map(|(sig, _)| sig.clone()))
            .collect();
        let want = p.homotopy.max_number_classes - self.slots.len();
        let found = explore(&e, p, &known, want);
        // Fruitless explorations back off exponentially; a new class resets the wait.
        self.explore_backoff = if found.is_empty() {
            (2 * self.explore_backoff).clamp(1, p.navband.max_exploration_backoff_cycles.max(1) as u64)
        } else {
            0
        };
        if p.navband.max_exploration_backoff_cycles == 0 {
            self.explore_backoff = 0;
        }
        self.next_explore = self.cycle + self.explore_backoff;
        for (path, sig) in found {
            self.add_slot(Some(path), false, sig);
        }
    }

    /// Drops candidates that fell into another's class (the costlier one; the initial plan's
    /// candidate stays) and detours slower than max_ratio_detours_duration_best_duration × best.
    fn prune(&mut self, p: &TebParams) {
        let mut keep = vec![true; self.slots.len()];
        for i in 0..self.slots.len() {
            for j in i + 1..self.slots.len() {
                if keep[i] && keep[j] && self.slots[i].signature.same_class(&self.slots[j].signature) {
                    let drop_j = if self.slots[i].initial {
                        true
                    } else if self.slots[j].initial {
                        false
                    } else {
                        self.slots[j].cost >= self.slots[i].cost
                    };
                    keep[if drop_j { j } else { i }] = false;
                }
            }
        }
        let best = self
            .slots
            .iter()
            .filter(|s| s.plan.as_ref().is_some_and(|pl| pl.status == Status::Ok))
            .map(|s| s.plan.as_ref().map_or(f64::INFINITY, |pl| pl.band.duration()))
            .fold(f64::INFINITY, f64::min);
        for (i, s) in self.slots.iter().enumerate() {
            let d = s.plan.as_ref().map_or(f64::INFINITY, |pl| pl.band.duration());
            if !s.initial && best.is_finite() && d > p.homotopy.max_ratio_detours_duration_best_duration * best {
                keep[i] = false;
            }
        }
        // A dropped detour's class is not proposed again for a while: the exploration would
        // find the same path, and its band would merge or lose the same way.
        let until = self.cycle + p.navband.dropped_class_block_cycles as u64;
        for (s, _) in self.slots.iter().zip(&keep).filter(|(s, k)| !**k && !s.initial) {
            self.blocked.push((s.explored.clone(), until));
        }
        let mut i = 0;
        self.slots.retain(|_| {
            i += 1;
            keep[i - 1]
        });
    }

    /// Index of the selected slot.
    fn select(&mut self, p: &TebParams, now_s: f64) -> usize {
        let cheapest = (0..self.slots.len())
            .filter(|&i| !self.slots[i].stale)
            .min_by(|&a, &b| self.slots[a].cost.total_cmp(&self.slots[b].cost))
            .expect("the initial candidate always exists");
        let previous = self
            .selected
            .and_then(|id| self.slots.iter().position(|s| s.id == id && !s.stale));
        let pick = match previous {
            Some(prev) if prev != cheapest => {
                let blocked = now_s - self.last_switch_s < p.homotopy.switching_blocking_period;
                let better = self.slots[cheapest].cost < p.homotopy.selection_cost_hysteresis * self.slots[prev].cost;
                let prev_ok = self.slots[prev].cost < INFEASIBLE_COST;
                if prev_ok && (blocked || !better) {
                    prev
                } else {
                    cheapest
                }
            }
            _ => cheapest,
        };
        if previous != Some(pick) {
            self.last_switch_s = now_s;
        }
        self.selected = Some(self.slots[pick].id);
        pick
    }
}

impl LocalPlanner for HomotopyPlanner {
    fn plan_cycle(&mut self, req: &Request, now_s: f64) -> LocalPlan {
        self.plan(req, now_s)
    }

    fn reset(&mut self) {
        HomotopyPlanner::reset(self);
    }

    fn params(&self) -> &TebParams {
        HomotopyPlanner::params(self)
    }

    fn set_speed_limit(&mut self, limit: Option<f64>) {
        HomotopyPlanner::set_speed_limit(self, limit);
    }
}

/// Selection cost of a plan: its duration (s) plus selection_obst_cost_scale × the squared
/// clearance shortfall below min_obstacle_dist (m²), plus a large constant when infeasible.
pub fn selection_cost(plan: &Plan, p: &TebParams) -> f64 {
    let f = &plan.figures;
    let c = f.min_clearance_m.min(f.min_predicted_clearance_m);
    let short = (p.obstacles.min_obstacle_dist - c).max(0.0);
    let infeasible = if plan.status == Status::Ok {
        0.0
    } else {
        INFEASIBLE_COST
    };
    plan.band.duration() + p.homotopy.selection_obst_cost_scale * short * short + infeasible
}

/// The point `lookahead` (m) along `route` and the route's points beyond it; None when the route
/// is no longer than that (the exploration then goes to the goal itself).
fn route_split(route: &[Vec2], lookahead: f64) -> Option<(Vec2, &[Vec2])> {
    let mut left = lookahead;
    for (k, w) in route.windows(2).enumerate() {
        let l = w[0].dist(w[1]);
        if l >= left && l > 0.0 {
            let at = w[0] + (w[1] - w[0]) * (left / l);
            // The next route point is kept unless it is within a few centimetres.
            let rest = if at.dist(w[1]) < 0.05 {
                &route[k + 2..]
            } else {
                &route[k + 1..]
            };
            return (!rest.is_empty()).then_some((at, rest));
        }
        left -= l;
    }
    None
}

#[cfg(test)]
mod route_tests {
    use super::*;

    #[test]
    fn the_exploration_goal_lies_the_lookahead_along_the_route_and_the_rest_follows() {
        let route = [
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 4.0),
            Vec2::new(5.0, 4.0),
        ];
        let (at, rest) = route_split(&route, 3.0).unwrap();
        assert!((at - Vec2::new(2.0, 1.0)).norm() < 1e-12, "{at:?}");
        assert_eq!(rest, &route[2..]);
        // On a route point the point is not repeated; a route no longer than the lookahead
        // leaves the exploration to the goal itself.
        let (at, rest) = route_split(&route, 2.0).unwrap();
        assert!((at - route[1]).norm() < 1e-12 && rest == &route[2..], "{at:?} {rest:?}");
        assert!(route_split(&route, 9.0).is_none() && route_split(&route, 20.0).is_none());
    }
}
