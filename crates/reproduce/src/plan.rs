//! What each study computes at the two resolutions of `lacs reproduce`, what it costs, and how
//! its claims are filed in the report where the study's code does not say it itself.
//!
//! The default run uses the reduced resolution so that the README's main command finishes in
//! minutes on two cores; `--full` runs the paper's resolution. docs/reproduce.md prints this
//! table (`lacs reproduce --list` too).

use crate::claim::Claim;

/// How a claim is filed beyond its status (see [`crate::claim::Category`]).
#[derive(Debug, Clone, Copy)]
pub enum Filing {
    /// The project's own addition (a baseline, a threshold or analysis the paper never states).
    Project,
    /// The paper's value is in error; the evidence.
    PaperError(&'static str),
    /// The paper is ambiguous; the reading we chose.
    Reading(&'static str),
}

/// The plan of one study.
#[derive(Debug, Clone, Copy)]
pub struct Plan {
    /// Study id.
    pub id: &'static str,
    /// What the reduced resolution (the default) computes.
    pub reduced: &'static str,
    /// What the paper's resolution (`--full`) computes.
    pub full: &'static str,
    /// Measured wall time at the reduced resolution (s, two loaded cores).
    pub cost_reduced_s: f64,
    /// Measured wall time at the paper's resolution (s, two loaded cores).
    pub cost_full_s: f64,
    /// Id prefixes of the claims the reduced resolution changes (marked "reduced resolution";
    /// a difference there is undecided).
    pub reduced_claims: &'static [&'static str],
    /// Filings by claim-id prefix.
    pub filings: &'static [(&'static str, Filing)],
}

impl Plan {
    /// Expected wall time at a resolution (s).
    pub fn cost_s(&self, quick: bool) -> f64 {
        if quick {
            self.cost_reduced_s
        } else {
            self.cost_full_s
        }
    }

    /// Files `claim` (by the tables above) for a run at the reduced resolution or not.
    pub fn file(&self, claim: Claim, quick: bool) -> Claim {
        let mut c = claim;
        for (prefix, filing) in self.filings {
            if c.id.starts_with(prefix) {
                c = match filing {
                    Filing::Project => c.project(),
                    Filing::PaperError(e) => c.paper_error(*e),
                    Filing::Reading(r) => c.reading(*r),
                };
            }
        }
        let reduced = quick && self.reduced_claims.iter().any(|p| c.id.starts_with(p));
        c.at_resolution(reduced)
    }
}

/// The reading of Chapter 3's fixed-base arm.
const FIXED_ARM_READING: &str = "the arm's geometry is not printed: ours (crates/plants/src/fixed_arm.rs), with the torque decomposition u_T = M(q)(A_m r + u) of (3.3)";

/// Every study's plan, in registry order.
pub const PLANS: &[Plan] = &[
    Plan {
        id: "fig2.3",
        reduced: "20 s sinusoid run with the computed-torque controller (the 1e5 kg hull hardly feels the arm)",
        full: "20 s sinusoid run with the adaptive controller",
        cost_reduced_s: 0.2,
        cost_full_s: 2.8,
        reduced_claims: &["fig2.3-"],
        filings: &[],
    },
    Plan {
        id: "fig2.4",
        reduced: "step α = 1 only, 10 s; the k-units check not run",
        full: "steps α ∈ [1, 2], 10 s; k-units check at k = 2π·10 rad/s (1.6 M steps)",
        cost_reduced_s: 0.4,
        cost_full_s: 8.5,
        reduced_claims: &[
            "fig2.4-max-",
            "fig2.4-overshoot-objective-adaptive",
            "fig2.4-settling-objective-adaptive",
        ],
        filings: &[],
    },
    Plan {
        id: "fig2.5",
        reduced: "the (3.3) loop over 20 s; the torque-reading and baseline loops over 5 s (their RMSD% not judged)",
        full: "every loop over the paper's 20 s",
        cost_reduced_s: 0.7,
        cost_full_s: 3.5,
        reduced_claims: &[],
        filings: &[],
    },
    Plan {
        id: "fig2.6",
        reduced: "3 s within 5e4 explicit steps per loop (bounded = reaching 3 s); RMSD% rows not run",
        full: "the paper's 20 s within 5e5 steps, a Rodas4 rerun of a stalled run, RMSD% over 20 s",
        cost_reduced_s: 0.8,
        cost_full_s: 10.0,
        reduced_claims: &["fig2.6-bounded-"],
        filings: &[],
    },
    Plan {
        id: "fig2.9",
        reduced: "3 s within 5e4 explicit steps per loop (bounded = reaching 3 s); RMSD% rows not run",
        full: "the paper's 20 s within 5e5 steps, a Rodas4 rerun of a stalled run, RMSD% over 20 s",
        cost_reduced_s: 1.5,
        cost_full_s: 9.5,
        reduced_claims: &["fig2.9-bounded-"],
        filings: &[],
    },
    Plan {
        id: "fig4.1",
        reduced: "input delay 0.04 s only",
        full: "input delays 0, 0.02 and 0.04 s",
        cost_reduced_s: 0.05,
        cost_full_s: 0.1,
        reduced_claims: &["fig4.1-"],
        filings: &[],
    },
    Plan {
        id: "fig4.2",
        reduced: "runs at 0.065 and 0.08 s; critical delay by a 10-interval scan and bisection to 1e-3 s",
        full: "also the decaying runs at 0.047 and 0.05 s; 20-interval scan, bisection to 5e-4 s",
        cost_reduced_s: 0.4,
        cost_full_s: 0.9,
        reduced_claims: &["ch4.3d-critical-delay"],
        filings: &[],
    },
    Plan {
        id: "fig4.3",
        reduced: "h(ε, ρ) curves at k = 10, 40 with 12 points each",
        full: "curves at k = 5, 10, 20, 40, 70, 110 with 40 points each",
        cost_reduced_s: 1.9,
        cost_full_s: 10.3,
        reduced_claims: &[],
        filings: &[],
    },
    Plan {
        id: "fig4.4",
        reduced: "ε_l at k = 5, 20, 60; one simulated margin (unit step, k = 20, design reading, 16-interval scan); Padé orders 2 and 4 at k = 20",
        full: "ε_l at k = 5 … 110 (22 values); simulated margins at every k for two references and both readings (40-interval scans); Padé orders 2 … 8 at k = 10, 50, 110",
        cost_reduced_s: 3.4,
        cost_full_s: 210.0,
        reduced_claims: &["fig4.4-"],
        filings: &[],
    },
    Plan {
        id: "fig4.5",
        reduced: "ε_l at k = 5, 20, 60; one simulated margin (y_d = 5, k = 20, design reading)",
        full: "ε_l at k = 5 … 110; the h_l − h(0, ρ) grid over ρ; simulated margins at every k for two references and both readings",
        cost_reduced_s: 3.2,
        cost_full_s: 202.0,
        reduced_claims: &["fig4.5-eps-l", "fig4.5-tight"],
        filings: &[(
            "fig4.5-best-rho",
            Filing::Reading(
                "ρ_ic b_ic is the L1 norm (4.50) as printed, a bound over every ‖r0‖∞ ≤ b_ic: c = ρ_ic b_ic + ρ_d(0) b_d = 10.9 and ρ = 29.3; the peak of the one free response from r0, as (2.65) uses it, gives the paper's ρ ≈ 22 (fig4.5-peak-best-rho)",
            ),
        )],
    },
    Plan {
        id: "sec3.1",
        reduced: "the 20 s runs of Figs 3.1–3.3; critical delays by simulation not run (the exact linear margins are in the notes)",
        full: "also the critical delays by scan and bisection (about 70 runs of 20 s for the predictor variant)",
        cost_reduced_s: 0.8,
        cost_full_s: 37.0,
        reduced_claims: &[],
        filings: &[
            ("fig3.", Filing::Reading(FIXED_ARM_READING)),
            ("sec3.1-", Filing::Reading(FIXED_ARM_READING)),
        ],
    },
    Plan {
        id: "fig3.5",
        reduced: "the LTI margins at every bandwidth; the simulated critical delays not run",
        full: "also a simulated critical delay per bandwidth (7 bisections)",
        cost_reduced_s: 0.1,
        cost_full_s: 146.0,
        reduced_claims: &[],
        filings: &[("fig3.5-", Filing::Reading(FIXED_ARM_READING))],
    },
    Plan {
        id: "fig2.7",
        reduced: "not run (the 20-search ship-arm sweep)",
        full: "critical delay at Γ = 1e2 … 1e8 for k = 10 … 40 rad/s (each row continued along Γ from its first point) and the model-reference loop (20 searches)",
        cost_reduced_s: 0.05,
        cost_full_s: 960.0,
        reduced_claims: &[],
        filings: &[],
    },
    Plan {
        id: "fig3.6",
        reduced: "the same as the paper's resolution (milliseconds)",
        full: "roots of (3.28), Hopf crossing, a growth-rate simulation",
        cost_reduced_s: 0.1,
        cost_full_s: 0.1,
        reduced_claims: &[],
        filings: &[(
            "fig3.6-rightmost-",
            Filing::PaperError(
                "at ω = 5 the same point (Γ = 800, τ = 0.4) gives 1.653 ± 3.839i, the paper's values: the printed figure matches ω = 5, not the stated ω = 10",
            ),
        )],
    },
    Plan {
        id: "fig3.7",
        reduced: "the same as the paper's resolution",
        full: "Hopf continuation in (Γ, τ) for ω = 5, 10, 15",
        cost_reduced_s: 1.8,
        cost_full_s: 1.8,
        reduced_claims: &[],
        filings: &[],
    },
    Plan {
        id: "fig3.8",
        reduced: "the same as the paper's resolution",
        full: "cuts along Γ = 800, spectra at interval midpoints, four 60 s runs",
        cost_reduced_s: 0.7,
        cost_full_s: 0.7,
        reduced_claims: &[],
        filings: &[],
    },
    Plan {
        id: "fig6.4",
        reduced: "the 20 s network run at k = 20 rad/s; the k = 2π·20 rad/s run not run",
        full: "also the k = 2π·20 rad/s run",
        cost_reduced_s: 1.1,
        cost_full_s: 15.0,
        reduced_claims: &[],
        filings: &[
            ("fig6.4-sync-error", Filing::Project),
            ("fig6.4-smooth-control", Filing::Project),
            ("fig6.4-rmsd", Filing::Project),
        ],
    },
    Plan {
        id: "fig7.2",
        reduced: "the left null vector, the predicted consensus and the reference-loop eigenvalues; the consensus runs not run",
        full: "also the 20 s consensus runs",
        cost_reduced_s: 0.05,
        cost_full_s: 25.0,
        reduced_claims: &[],
        filings: &[("fig7.2-reference-loop", Filing::Project)],
    },
    Plan {
        id: "fig7.3",
        reduced: "not run (the 20 s leader–follower runs)",
        full: "the leader–follower runs with constant q_d",
        cost_reduced_s: 0.05,
        cost_full_s: 25.0,
        reduced_claims: &[],
        filings: &[],
    },
    Plan {
        id: "fig7.4",
        reduced: "not run (the 20 s leader–follower runs)",
        full: "the leader–follower runs with sinusoidal q_d",
        cost_reduced_s: 0.05,
        cost_full_s: 25.0,
        reduced_claims: &[],
        filings: &[],
    },
    Plan {
        id: "sec6.9-bandwidth",
        reduced: "the (6.67) LMI trend only; the runs per bandwidth not run",
        full: "also one 20 s run and one delay scan per bandwidth",
        cost_reduced_s: 0.05,
        cost_full_s: 120.0,
        reduced_claims: &[],
        filings: &[],
    },
    Plan {
        id: "sec6.3-6.8",
        reduced: "the same as the paper's resolution: (6.15) integrated at T = 1 and 10 s, (6.55), (6.80) by impulse responses of (6.42) over a 4-point k scan with bisection, the (6.67) LMI over grids of a and k",
        full: "the same",
        cost_reduced_s: 1.6,
        cost_full_s: 1.6,
        reduced_claims: &[],
        filings: &[],
    },
    Plan {
        id: "sec7.4-observations",
        reduced: "the ideal leader–follower dynamics (7.36) with b_i = 0: eight 80 s linear delay runs",
        full: "also robots 1–2 on the 40 s ship-arm run of Fig 7.4 (net-leader-sine)",
        cost_reduced_s: 0.1,
        cost_full_s: 50.0,
        reduced_claims: &[],
        filings: &[],
    },
];

/// The plan of study `id`.
pub fn plan_of(id: &str) -> Option<&'static Plan> {
    PLANS.iter().find(|p| p.id == id)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_registered_study_has_exactly_one_plan_in_registry_order() {
        let ids: Vec<&str> = crate::registry().iter().map(|s| s.id()).collect();
        let planned: Vec<&str> = PLANS.iter().map(|p| p.id).collect();
        assert_eq!(ids, planned);
    }
}
