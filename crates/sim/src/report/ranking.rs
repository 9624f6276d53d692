//! The trade-off ranking of Table IV as a multi-criteria method:
//!
//! 1. **Requirements.** A controller must meet the scenario's requirements (maximum joint
//!    error, peak torque per joint) to be ranked; each failure is kept with the measured value,
//!    the limit and the joint.
//! 2. **Pareto dominance** over the four criteria among the ranked controllers, lower is better
//!    on each: design complexity (compared lexicographically on number of controllers, LMIs
//!    solved, controller order, then tuning parameters, and entered as its rank 1, 2, …), RMS
//!    joint error, RMS torque and median `step` time. A dominates B when A is no worse on every
//!    criterion and better on at least one.
//! 3. **A weighted score.** Each criterion's cost is normalised over the ranked controllers by
//!    min–max, (v − min) / (max − min), so 0 is the best of them and 1 the worst (0 for all
//!    when they are equal); the score is Σ w_c n_c / Σ w_c with the scenario's weights, in
//!    [0, 1], lower is better. Controllers with equal scores share a rank.

use serde::Serialize;

use crate::complexity::Complexity;
use crate::metrics::{Metrics, worst_joint};
use crate::scenario::{CriterionWeights, Requirements};
use crate::study::Study;

/// The four criteria of Table IV.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Criterion {
    /// Design complexity.
    DesignComplexity,
    /// Trajectory error: RMS joint error.
    TrajectoryError,
    /// Required torque: RMS torque.
    RequiredTorque,
    /// Computational effort: median `step` time.
    ComputationalEffort,
}

/// The criteria in the order of every `[_; 4]` of this module.
pub const CRITERIA: [Criterion; 4] = [
    Criterion::DesignComplexity,
    Criterion::TrajectoryError,
    Criterion::RequiredTorque,
    Criterion::ComputationalEffort,
];

impl Criterion {
    /// The criterion's name as Table IV writes it.
    pub fn label(self) -> &'static str {
        match self {
            Self::DesignComplexity => "design complexity",
            Self::TrajectoryError => "trajectory errors",
            Self::RequiredTorque => "required torques",
            Self::ComputationalEffort => "computational effort",
        }
    }
}

/// The requirements of [`Requirements`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Requirement {
    /// Maximum joint error (`max_joint_error_rad`).
    Accuracy,
    /// Peak torque per joint (`peak_torque_nm`).
    Torque,
}

impl Requirement {
    /// What the requirement bounds, with its unit.
    pub fn label(self) -> &'static str {
        match self {
            Self::Accuracy => "accuracy (maximum joint error, rad)",
            Self::Torque => "torque (peak torque per joint, N m)",
        }
    }
}

/// A requirement a controller fails.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Failure {
    /// Which requirement.
    pub requirement: Requirement,
    /// The joint (1 or 2) with the largest value.
    pub joint: usize,
    /// The measured value on that joint.
    pub measured: f64,
    /// The scenario's limit.
    pub limit: f64,
}

/// The requirements `metrics` fails, in the order accuracy, torque. A value equal to its limit
/// meets it.
pub fn check(requirements: &Requirements, metrics: &Metrics) -> Vec<Failure> {
    let checks = [
        (
            Requirement::Accuracy,
            requirements.max_joint_error_rad,
            &metrics.max_error_per_joint_rad,
        ),
        (
            Requirement::Torque,
            requirements.peak_torque_nm,
            &metrics.peak_torque_per_joint_nm,
        ),
    ];
    checks
        .into_iter()
        .filter_map(|(requirement, limit, per_joint)| {
            let limit = limit?;
            let (joint, measured) = worst_joint(per_joint);
            // NaN fails: a run without a finite value has not shown that it meets the limit.
            let meets = measured.partial_cmp(&limit).is_some_and(|o| o.is_le());
            (!meets).then_some(Failure {
                requirement,
                joint: joint + 1,
                measured,
                limit,
            })
        })
        .collect()
}

/// Whether costs `a` dominate costs `b`: no worse on every criterion, better on one.
pub fn dominates(a: &[f64; 4], b: &[f64; 4]) -> bool {
    a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y)
}

/// For each of `costs`, the indices of the others that dominate it (empty: Pareto-optimal).
pub fn dominated_by(costs: &[[f64; 4]]) -> Vec<Vec<usize>> {
    costs
        .iter()
        .map(|b| (0..costs.len()).filter(|&i| dominates(&costs[i], b)).collect())
        .collect()
}

/// Min–max normalisation of each criterion over `costs`: (v − min) / (max − min), 0 for every
/// controller when the criterion does not separate them.
pub fn normalise(costs: &[[f64; 4]]) -> Vec<[f64; 4]> {
    let column = |c: usize| costs.iter().map(move |v| v[c]);
    let lo: [f64; 4] = std::array::from_fn(|c| column(c).fold(f64::INFINITY, f64::min));
    let hi: [f64; 4] = std::array::from_fn(|c| column(c).fold(f64::NEG_INFINITY, f64::max));
    costs
        .iter()
        .map(|v| {
            std::array::from_fn(|c| {
                let span = hi[c] - lo[c];
                if span > 0.0 { (v[c] - lo[c]) / span } else { 0.0 }
            })
        })
        .collect()
}

/// The weighted score Σ w_c n_c / Σ w_c of normalised costs `n` (lower is better).
pub fn score(n: &[f64; 4], weights: &CriterionWeights) -> f64 {
    let w = weights.as_array();
    let total: f64 = w.iter().sum();
    n.iter().zip(&w).map(|(x, w)| x * w).sum::<f64>() / total
}

/// Ranks (1 = best) of `values`, lower is better; equal values share a rank.
pub fn ranks(values: &[f64]) -> Vec<usize> {
    values
        .iter()
        .map(|v| 1 + values.iter().filter(|w| *w < v).count())
        .collect()
}

/// The design-complexity numbers in the order they are compared: controllers, LMIs solved,
/// controller order, tuning parameters.
fn complexity_key(c: &Complexity) -> [usize; 4] {
    [
        c.controllers,
        c.lmis_solved,
        c.controller_order,
        c.tuning_parameters,
    ]
}

/// Ranks (1 = least complex) of `complexities`, compared lexicographically; equal ones share a
/// rank.
pub fn complexity_ranks(complexities: &[Complexity]) -> Vec<usize> {
    let keys: Vec<[usize; 4]> = complexities.iter().map(complexity_key).collect();
    keys.iter()
        .map(|k| 1 + keys.iter().filter(|other| *other < k).count())
        .collect()
}

/// What the ranking needs of one controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate<'a> {
    /// Its name.
    pub name: &'a str,
    /// Its design complexity.
    pub complexity: Complexity,
    /// Its metrics on the scenario's run.
    pub metrics: &'a Metrics,
}

/// One controller's place in the ranking.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Ranked {
    /// The controller's name.
    pub name: String,
    /// The requirements it fails (empty: it is ranked).
    pub failures: Vec<Failure>,
    /// The four costs, lower is better: complexity rank among the ranked controllers, RMS
    /// error (rad), RMS torque (N m), median `step` time (µs). `None` when not ranked.
    pub costs: Option<[f64; 4]>,
    /// The costs normalised to [0, 1] over the ranked controllers.
    pub normalised: Option<[f64; 4]>,
    /// The names of the ranked controllers that dominate it (empty: Pareto-optimal).
    pub dominated_by: Vec<String>,
    /// The weighted score, lower is better.
    pub score: Option<f64>,
    /// Its rank by score (1 = best); equal scores share a rank.
    pub rank: Option<usize>,
}

impl Ranked {
    /// Whether it meets every requirement and so is ranked.
    pub fn is_ranked(&self) -> bool {
        self.failures.is_empty()
    }
}

/// The ranking of the candidates, in their order.
pub fn rank(
    candidates: &[Candidate<'_>],
    requirements: &Requirements,
    weights: &CriterionWeights,
) -> Vec<Ranked> {
    let failures: Vec<Vec<Failure>> = candidates
        .iter()
        .map(|c| check(requirements, c.metrics))
        .collect();
    let eligible: Vec<usize> = (0..candidates.len())
        .filter(|&i| failures[i].is_empty())
        .collect();
    let complexity = complexity_ranks(
        &eligible
            .iter()
            .map(|&i| candidates[i].complexity)
            .collect::<Vec<_>>(),
    );
    let costs: Vec<[f64; 4]> = eligible
        .iter()
        .zip(&complexity)
        .map(|(&i, &rank)| {
            let m = candidates[i].metrics;
            [
                rank as f64,
                m.rms_error_rad,
                m.rms_torque_nm,
                m.step_time_median_us,
            ]
        })
        .collect();
    let normalised = normalise(&costs);
    let dominated = dominated_by(&costs);
    let scores: Vec<f64> = normalised.iter().map(|n| score(n, weights)).collect();
    let by_score = ranks(&scores);
    let mut out: Vec<Ranked> = candidates
        .iter()
        .zip(failures)
        .map(|(c, failures)| Ranked {
            name: c.name.to_string(),
            failures,
            costs: None,
            normalised: None,
            dominated_by: Vec::new(),
            score: None,
            rank: None,
        })
        .collect();
    for (k, &i) in eligible.iter().enumerate() {
        let entry = &mut out[i];
        entry.costs = Some(costs[k]);
        entry.normalised = Some(normalised[k]);
        entry.dominated_by = dominated[k]
            .iter()
            .map(|&j| candidates[eligible[j]].name.to_string())
            .collect();
        entry.score = Some(scores[k]);
        entry.rank = Some(by_score[k]);
    }
    out
}

/// The ranking of a study's controllers under its scenario's requirements and weights.
pub fn of_study(study: &Study) -> Vec<Ranked> {
    let candidates: Vec<Candidate<'_>> = study
        .outcomes
        .iter()
        .map(|o| Candidate {
            name: &o.controller.name,
            complexity: o.controller.complexity,
            metrics: &o.metrics,
        })
        .collect();
    let f = &study.setup.scenario.file;
    rank(&candidates, &f.requirements, &f.criterion_weights)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn metrics(max_error: [f64; 2], peak: [f64; 2], rms_error: f64, rms_torque: f64, step: f64) -> Metrics {
        Metrics {
            rms_error_per_joint_rad: vec![rms_error; 2],
            max_error_per_joint_rad: max_error.to_vec(),
            rms_error_rad: rms_error,
            max_error_rad: max_error[0].max(max_error[1]),
            rms_torque_per_joint_nm: vec![rms_torque; 2],
            rms_torque_nm: rms_torque,
            peak_torque_per_joint_nm: peak.to_vec(),
            peak_torque_nm: peak[0].max(peak[1]),
            roughness_per_joint_nm: vec![0.0; 2],
            roughness_nm: 0.0,
            step_time_median_us: step,
            step_time_p99_us: step,
        }
    }

    fn complexity(controllers: usize, lmis: usize, order: usize, tuning: usize) -> Complexity {
        Complexity {
            tuning_parameters: tuning,
            lmis_solved: lmis,
            controller_order: order,
            controllers,
        }
    }

    const LIMITS: Requirements = Requirements {
        max_joint_error_rad: Some(1e-2),
        peak_torque_nm: Some(10.0),
    };

    #[test]
    fn requirement_check_names_joint_value_and_limit() {
        let ok = metrics([1e-2, 5e-3], [10.0, 3.0], 1e-3, 1.0, 1.0);
        assert!(
            check(&LIMITS, &ok).is_empty(),
            "values equal to their limit meet it"
        );
        let bad = metrics([2e-3, 0.3], [4.0, 12.5], 1e-3, 1.0, 1.0);
        assert_eq!(
            check(&LIMITS, &bad),
            [
                Failure {
                    requirement: Requirement::Accuracy,
                    joint: 2,
                    measured: 0.3,
                    limit: 1e-2
                },
                Failure {
                    requirement: Requirement::Torque,
                    joint: 2,
                    measured: 12.5,
                    limit: 10.0
                },
            ]
        );
        let nan = metrics([f64::NAN, 0.0], [1.0, 1.0], 1e-3, 1.0, 1.0);
        assert_eq!(check(&LIMITS, &nan).len(), 1, "a NaN error fails");
        assert!(
            check(&Requirements::default(), &bad).is_empty(),
            "no limits, no failures"
        );
    }

    #[test]
    fn dominance_and_front_on_hand_made_costs() {
        let a = [1.0, 1.0, 1.0, 1.0];
        let b = [1.0, 2.0, 1.0, 1.0];
        let c = [2.0, 0.5, 1.0, 1.0];
        assert!(dominates(&a, &b) && !dominates(&b, &a));
        assert!(!dominates(&a, &a), "equal costs do not dominate");
        assert!(
            !dominates(&a, &c) && !dominates(&c, &a),
            "a trade-off: neither dominates"
        );
        assert_eq!(dominated_by(&[a, b, c]), [vec![], vec![0], vec![]]);
    }

    #[test]
    fn normalisation_and_score_analytic() {
        let costs = [[1.0, 0.1, 2.0, 5.0], [2.0, 0.3, 2.0, 1.0], [3.0, 0.2, 2.0, 3.0]];
        let n = normalise(&costs);
        let expected = [[0.0, 0.0, 0.0, 1.0], [0.5, 1.0, 0.0, 0.0], [1.0, 0.5, 0.0, 0.5]];
        for (row, want) in n.iter().zip(&expected) {
            for (x, w) in row.iter().zip(want) {
                assert!((x - w).abs() < 1e-15, "{n:?}");
            }
        }
        let close = |x: f64, y: f64| assert!((x - y).abs() < 1e-15, "{x} vs {y}");
        let equal = CriterionWeights::default();
        close(score(&n[0], &equal), 0.25);
        close(score(&n[1], &equal), 0.375);
        close(score(&n[2], &equal), 0.5);
        let errors_only = CriterionWeights {
            design_complexity: 0.0,
            trajectory_error: 3.0,
            required_torque: 0.0,
            computational_effort: 0.0,
        };
        close(score(&n[1], &errors_only), 1.0);
        close(score(&n[2], &errors_only), 0.5);
        assert_eq!(ranks(&[0.5, 0.25, 0.5]), [2, 1, 2]);
    }

    #[test]
    fn complexity_is_lexicographic() {
        let c = [
            complexity(16, 33, 8, 6),
            complexity(1, 0, 14, 12),
            complexity(1, 0, 0, 2),
        ];
        assert_eq!(complexity_ranks(&c), [3, 2, 1]);
        assert_eq!(complexity_ranks(&[c[1], c[1]]), [1, 1]);
    }

    /// The paper's situation: an accurate controller, a cheap inaccurate one and an accurate
    /// but complex one. The inaccurate one is not ranked; the accurate simple one dominates.
    #[test]
    fn failing_controllers_are_not_ranked() {
        let pd = metrics([0.1, 0.33], [1.1, 0.5], 0.13, 0.52, 0.25);
        let hinf = metrics([4e-4, 9e-4], [1.5, 0.6], 3.6e-4, 0.55, 0.63);
        let lpv = metrics([4e-3, 3.9e-3], [5.3, 2.0], 2.1e-3, 0.71, 3.9);
        let candidates = [
            Candidate {
                name: "pd",
                complexity: complexity(1, 0, 0, 2),
                metrics: &pd,
            },
            Candidate {
                name: "hinf",
                complexity: complexity(1, 0, 14, 12),
                metrics: &hinf,
            },
            Candidate {
                name: "lpv",
                complexity: complexity(16, 33, 8, 6),
                metrics: &lpv,
            },
        ];
        let r = rank(&candidates, &LIMITS, &CriterionWeights::default());
        assert!(!r[0].is_ranked() && r[0].rank.is_none() && r[0].score.is_none());
        assert_eq!(r[0].failures[0].requirement, Requirement::Accuracy);
        assert_eq!((r[1].rank, r[1].score), (Some(1), Some(0.0)));
        assert!(r[1].dominated_by.is_empty());
        assert_eq!((r[2].rank, r[2].score), (Some(2), Some(1.0)));
        assert_eq!(r[2].dominated_by, ["hinf"]);
        assert_eq!(
            r[1].costs.map(|c| c[0]),
            Some(1.0),
            "complexity rank among the ranked"
        );
        // Without requirements all three are ranked: pd (0, 1, 0, 0), hinf (0.5, 0,
        // 0.03/0.19, 0.38/3.65), lpv (1, (2.1e-3 - 3.6e-4)/(0.13 - 3.6e-4), 1, 1).
        let all = rank(
            &candidates,
            &Requirements::default(),
            &CriterionWeights::default(),
        );
        let s: Vec<f64> = all.iter().map(|x| x.score.unwrap()).collect();
        let expect = [
            0.25,
            (0.5 + 0.03 / 0.19 + 0.38 / 3.65) / 4.0,
            (1.0 + (2.1e-3 - 3.6e-4) / (0.13 - 3.6e-4) + 2.0) / 4.0,
        ];
        for (x, e) in s.iter().zip(expect) {
            assert!((x - e).abs() < 1e-12, "{s:?} vs {expect:?}");
        }
        assert_eq!(all.iter().map(|x| x.rank.unwrap()).collect::<Vec<_>>(), [2, 1, 3]);
    }
}
