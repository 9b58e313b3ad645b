//! Claims of Chapters 6–7 beyond the figures: perfect cancellation (6.15), the Razumikhin
//! margin (6.55), the condition on k (6.80) and its conflict with (6.70) (Remark 6.3), the
//! alternate design (6.123), and the observations of Sec 7.4 on the leader–follower network
//! (robots 1–2 converge without lag; the lag vanishes when every follower hears the leader; the
//! lag grows with a faster q_d or a larger delay).
//!
//! Everything at the reduced resolution is linear algebra or a linear delay equation
//! (milliseconds to a second). The Sec 7.4 observations are checked on the ideal consensus
//! dynamics (7.36) with the biases b_i = 0 (the limit of fast adaptation and k → ∞, Sec 7.2),
//! which is what the text's explanation ("the nature of the connection") is about; `--full`
//! also checks robots 1–2 on the ship-arm run of Fig 7.4.

use crate::claim::{Claim, Criterion};
use crate::study::{Study, StudyContext, StudyOutput};
use lacs_dde::{DdeProblem, History, Options, solve, uniform_grid};
use lacs_network::conditions::{ConditionInputs, Design, krasovskii};
use lacs_network::k_conditions::{k_condition, k_conflict};
use lacs_network::linear::LinearNetwork;
use lacs_network::links::{LinkDelay, Links};
use lacs_network::metrics::best_fit_lag;
use lacs_network::{
    Digraph, NetworkScenario, condition_inputs, initial_r, k_inputs, network_conditions,
    run_network,
};
use nalgebra::DMatrix;

fn load(name: &str, sets: &[String]) -> Result<NetworkScenario, String> {
    lacs_scenario::load_network(name, sets).map_err(|e| e.to_string())
}

fn round(v: f64, digits: i32) -> f64 {
    let s = 10f64.powi(digits);
    (v * s).round() / s
}

/// The k scan of the reduced resolution (rad/s, points): enough to bracket the smallest k
/// of (6.80) on the Table 6.1 ring (about 21 rad/s) and to show where the LMI holds.
const K_SCAN: (f64, f64, usize) = (5.0, 100.0, 4);

/// Secs 6.3–6.8: perfect cancellation, the Razumikhin margin, (6.80) and Remark 6.3, and the
/// alternate design, on the Table 6.1 network of `net-sync`.
pub struct Sec6Conditions;

impl Study for Sec6Conditions {
    fn id(&self) -> &'static str {
        "sec6.3-6.8"
    }

    fn title(&self) -> &'static str {
        "Secs 6.3–6.8: perfect cancellation (6.15), the Razumikhin margin (6.55), the condition on k (6.80) against the LMI (6.70) (Remark 6.3), the alternate design (6.123)"
    }

    fn run(&self, _ctx: &StudyContext<'_>) -> StudyOutput {
        let study = self.id();
        let sc = match load("net-sync", &[]) {
            Ok(s) => s,
            Err(e) => return StudyOutput::failed(study, "sec6-setup", &e),
        };
        let mut out = StudyOutput::default();
        if let Err(e) = perfect_cancellation(study, &sc, &mut out) {
            return StudyOutput::failed(study, "sec6.3-perfect-cancellation", &e);
        }
        if let Err(e) = razumikhin_margin(study, &sc, &mut out) {
            return StudyOutput::failed(study, "sec6.5-razumikhin-margin", &e);
        }
        if let Err(e) = k_condition_claims(study, &sc, &mut out) {
            return StudyOutput::failed(study, "sec6.6-k-condition", &e);
        }
        if let Err(e) = alternate_claims(study, &sc, &mut out) {
            return StudyOutput::failed(study, "sec6.8-alternate", &e);
        }
        out.text = format!(
            "net-sync's network: the directed ring fig6-3a, T = 1 s, A_m = −diag(15, 20, 10), k = 20 rad/s, ω ∈ [{}, {}] (the scenario's [conditions]); the η constants of (6.80) at their lower bounds d_i = ‖A_m‖∞, Z = q̄ = 0, under which a failure of (6.80) holds for every plant. `lacs network conditions net-sync` prints the same numbers.",
            sc.omega_l, sc.omega_h
        );
        out
    }
}

/// (6.15) on the ring with T = 1 s and 10 s from the scenario's r(0).
fn perfect_cancellation(
    study: &str,
    sc: &NetworkScenario,
    out: &mut StudyOutput,
) -> Result<(), String> {
    let n = sc.tuning.a_m.len();
    let a: Vec<f64> = sc.tuning.a_m.iter().flatten().copied().collect();
    let r0 = initial_r(sc);
    let r0_norm = r0.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut ratios = Vec::new();
    for &t in &[1.0, 10.0] {
        let links =
            Links::from_graph(&sc.graph, LinkDelay::Constant(t)).map_err(|e| e.to_string())?;
        let mut p = LinearNetwork::new(
            n,
            vec![a.clone(); sc.graph.nodes()],
            links,
            r0.clone(),
            r0.clone(),
        )
        .map_err(|e| e.to_string())?;
        let horizon = 20.0 + 10.0 * t;
        let grid = uniform_grid(0.0, horizon, 0.05);
        let opts = Options {
            rtol: 1e-9,
            atol: 1e-14,
            ..Options::default()
        };
        let sol = solve(&mut p, 0.0, horizon, &grid, &opts);
        if !sol.outcome.is_completed() {
            return Err(format!("(6.15) at T = {t} s: {}", sol.outcome));
        }
        let last = sol.state(sol.t.len() - 1);
        ratios.push(last.iter().fold(0.0f64, |m, v| m.max(v.abs())) / r0_norm);
    }
    let c = network_conditions(sc).map_err(|e| e.to_string())?;
    let worst = ratios.iter().copied().fold(0.0, f64::max);
    out.claims.push(
        Claim::qualitative(
            "sec6.3-perfect-cancellation-decays",
            study,
            "with perfect cancellation (6.11), (6.15) is uniformly asymptotically stable, independently of the delay, once A_m satisfies (6.18): r_i → r_j → 0",
            &format!(
                "(6.18) holds on the ring (a = {:.1} > {:.4}); ‖r(t_end)‖∞/‖r(0)‖∞ = {:.1e} at T = 1 s (t_end = 30 s) and {:.1e} at T = 10 s (t_end = 120 s)",
                c.razumikhin_ideal.a, c.razumikhin_ideal.threshold, ratios[0], ratios[1]
            ),
            c.razumikhin_ideal.holds && worst < 1e-6,
            "(6.15) integrated as a linear delay equation (lacs_network::linear) from net-sync's r(0) with the links' pre-history r(0); our reading of \"→ 0\": below 1e-6 of the start",
        )
        .same_at_every_resolution(),
    );
    Ok(())
}

/// (6.55) evaluated: the threshold the text never computes.
fn razumikhin_margin(
    study: &str,
    sc: &NetworkScenario,
    out: &mut StudyOutput,
) -> Result<(), String> {
    let c = network_conditions(sc).map_err(|e| e.to_string())?;
    let r = &c.razumikhin;
    let mut arms = sc.clone();
    arms.omega_l = 0.072;
    arms.omega_h = 3.4;
    let heavy = network_conditions(&arms).map_err(|e| e.to_string())?;
    out.claims.push(
        Claim::numeric(
            "sec6.5-razumikhin-margin",
            study,
            "1/s",
            Criterion::Above {
                limit: round(r.threshold, 4),
            },
            r.a,
            format!(
                "paper: A_m can be designed to satisfy the delay-independent (6.55), a > 2c_1 + 2c_2√(pκ), but it is never evaluated; ours: a = {:.1} against the threshold {:.2} (c_1 = c_2 = {:.3}, κ = {:.1}, p = 1, ω ∈ [{}, {}]), margin {:.2}: A_m would have to be {:.1}× faster. With the Table 6.1 arms' ω ∈ [0.072, 3.4] (M_a⁻¹ at the initial angles) the threshold is {:.3e}. With perfect cancellation (6.18) it is {:.4} and holds.",
                r.a,
                r.threshold,
                r.c1,
                r.kappa,
                sc.omega_l,
                sc.omega_h,
                r.margin,
                r.threshold / r.a,
                heavy.razumikhin.threshold,
                c.razumikhin_ideal.threshold
            ),
        )
        .project()
        .same_at_every_resolution(),
    );
    Ok(())
}

/// (6.80) at the scenario's k, the k scan against the LMI, and k_min at A_m and 2 A_m.
fn k_condition_claims(
    study: &str,
    sc: &NetworkScenario,
    out: &mut StudyOutput,
) -> Result<(), String> {
    let kin = k_inputs(sc);
    let c = k_condition(&sc.graph, &kin).map_err(|e| e.to_string())?;
    let (lo, hi, points) = K_SCAN;
    let lmi = condition_inputs(sc);
    let conf = k_conflict(&sc.graph, &kin, &lmi, lo, hi, points).map_err(|e| e.to_string())?;
    let k_min = conf.k_min.unwrap_or(f64::NAN);
    out.claims.push(
        Claim::numeric(
            "sec6.6-k-condition-6.80",
            study,
            "",
            Criterion::Below {
                limit: round(c.bound, 6),
            },
            c.b1,
            format!(
                "the text proves that (6.80), b_1 < (ρ_ref − ρ_ic)/(ρ_ref L + Z), holds for k > K but never evaluates it; ours at k = {} rad/s: b_1 = ‖𝓗_q∘(𝓓_q + 𝓘)‖_L1 = {:.5} (impulse responses of (6.42) with ω frozen at {:?}), ρ_ic = {:.3}, the bound's supremum 1/‖A_m‖∞ = {:.4} with the η constants at their lower bounds (d_i = ‖A_m‖∞ = {}, Z = q̄ = 0): it fails by {:.2e}, so it fails for every plant at this k; it holds from k = {:.2} rad/s",
                c.k,
                c.b1,
                c.omega,
                c.rho_ic,
                c.bound,
                c.d_from_a_m,
                -c.margin,
                k_min
            ),
        )
        .project()
        .same_at_every_resolution(),
    );
    let lmi_anywhere = conf.lmi_holds.iter().any(|h| *h);
    let worst_lmi = conf
        .lmi_max_eigenvalue
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    out.claims.push(
        Claim::qualitative(
            "sec6.6-remark6.3-conflict",
            study,
            "for a given A_m all k large enough for (6.80) may fail (6.70); Sec 6.8: (6.70) and (6.80) are mutually exclusive",
            &format!(
                "k = {:?} rad/s: (6.80) holds at {:?}, from k = {:.2}; the LMI (6.67) holds at {:?} (its smallest largest-eigenvalue over the scan {:.3e}): no k satisfies both",
                conf.k_grid.iter().map(|k| round(*k, 2)).collect::<Vec<_>>(),
                conf.k_condition_holds,
                k_min,
                conf.lmi_holds,
                worst_lmi
            ),
            conf.conflict && conf.k_min.is_some(),
            format!(
                "the conflict is there, but for a stronger reason than the remark's: on this network the LMI with (6.64)'s P and Q holds at no k at all (it fails at T = 0 too), since the decay rate a of (6.65) also sits in Q = diag(e^{{aT}}k² I, I); the LMI needs k below about √(a e^{{−aT}}) for (6.70) and k above about (1 + a)/(2ω) for (6.69). {}",
                if lmi_anywhere {
                    "Here it holds at some k of the scan."
                } else {
                    ""
                }
            ),
        )
        .same_at_every_resolution(),
    );
    // Remark 6.3: larger ‖A_m‖∞ → larger L → larger k. Bisect k_min at 2 A_m.
    let mut double = kin.clone();
    double.a_m = &kin.a_m * 2.0;
    let conf2 = k_conflict(&sc.graph, &double, &lmi, lo, hi, points).map_err(|e| e.to_string())?;
    let k_min2 = conf2.k_min.unwrap_or(f64::NAN);
    out.claims.push(
        Claim::qualitative(
            "sec6.6-remark6.3-k-grows-with-am",
            study,
            "in (6.80) a larger ‖A_m‖∞ leads to a larger L, which requires a larger k",
            &format!(
                "smallest k of (6.80): {k_min:.2} rad/s at A_m, {k_min2:.2} rad/s at 2 A_m"
            ),
            k_min2 > k_min,
            "bisected to 1e-3 relative inside the scan; d_i = ‖A_m‖∞ is the part of L that A_m sets (η_i = η_i⁽⁰⁾ − A_m,i r_i, (6.7))",
        )
        .same_at_every_resolution(),
    );
    Ok(())
}

/// The alternate design: (6.80) without A_m in η, and the LMI over a grid of a and k.
fn alternate_claims(
    study: &str,
    sc: &NetworkScenario,
    out: &mut StudyOutput,
) -> Result<(), String> {
    let mut alt = k_inputs(sc);
    alt.design = Design::Alternate;
    let standard = k_condition(&sc.graph, &k_inputs(sc)).map_err(|e| e.to_string())?;
    let c = k_condition(&sc.graph, &alt).map_err(|e| e.to_string())?;
    out.claims.push(
        Claim::qualitative(
            "sec6.8-alternate-removes-a-m-from-l",
            study,
            "the alternate design (6.123) removes the dependence of η, and hence L, on A_m",
            &format!(
                "at k = {} rad/s (6.80) with the alternate design: d from A_m = {}, b_1 = {:.4} (𝓗 with ω A_m), holds: {}; the standard design: d from A_m = {}, b_1 = {:.4}, holds: {}",
                c.k, c.d_from_a_m, c.b1, c.holds, standard.d_from_a_m, standard.b1, standard.holds
            ),
            c.d_from_a_m == 0.0 && c.holds,
            "with the η constants at their lower bounds (Z = d_0 = 0) the alternate design's (6.80) is vacuous (its bound is infinite); it holds for any finite b_1",
        )
        .same_at_every_resolution(),
    );
    // (6.70) for the alternate design with A_m = −a I: does a more negative a satisfy it?
    let alphas = [1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1000.0];
    let ks = [0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1000.0];
    let n = sc.tuning.a_m.len();
    let mut found = Vec::new();
    let mut best = f64::INFINITY;
    for &t in &[sc.delay.upper_bound(), 0.0] {
        let mut count = 0;
        for &a in &alphas {
            for &k in &ks {
                let inp = ConditionInputs {
                    a_m: DMatrix::identity(n, n) * (-a),
                    k,
                    delay_s: t,
                    design: Design::Alternate,
                    ..condition_inputs(sc)
                };
                let kr = krasovskii(&sc.graph, &inp).map_err(|e| e.to_string())?;
                best = best.min(kr.lmi_max_eigenvalue);
                if kr.holds {
                    count += 1;
                }
            }
        }
        found.push((t, count));
    }
    let none = found.iter().all(|(_, c)| *c == 0);
    out.claims.push(
        Claim::qualitative(
            "sec6.8-alternate-lmi-satisfiable",
            study,
            "with A_m = diag[a_i ⊗ I], designing a_i more negative eventually satisfies (6.70): no conflict in this design",
            &format!(
                "LMI (6.67) with P = I for A_m = −a I, a ∈ {alphas:?}, k ∈ {ks:?} rad/s, ω ∈ [{}, {}]: holds at {} of {} points at T = {} s and {} at T = 0 (smallest largest-eigenvalue {:.3e})",
                sc.omega_l,
                sc.omega_h,
                found[0].1,
                alphas.len() * ks.len(),
                found[0].0,
                found[1].1,
                best
            ),
            !none,
            "",
        )
        .paper_error(
            "in (6.66) the decay rate a of V̇ + aV < 0 is the a of A_m, and it also enters Q = diag(e^{aT}k² I, I) (6.64) and the aI term (P = I, so the printed and our forms of (6.67) coincide); the (1,1) block of (6.67) carries A_ωᵀ + A_ω + (e^{aT}k² + a) I + … = (e^{aT}k² + a − 2aω_0) I + … for uniform ω_0, while (6.69) needs k > (1 + a + …)/(2ω_0): at that k the block grows like e^{aT}a²/(4ω_0²), faster than the (2ω_0 − 1)a that a more negative A_m gains, so a larger a does not satisfy (6.70); the argument of Sec 6.8 that only A_ω depends on a drops these terms",
        )
        .same_at_every_resolution(),
    );
    Ok(())
}

/// The ideal leader–follower consensus (7.36) with b_i = 0 for one joint:
/// q̇_i = Σ_{j∈S_i} (q_j(t − T) − q_i) (+ c (q_d − q_N) for the leader), q_d = sin(w t),
/// pre-history q0.
struct IdealLeader {
    graph: Digraph,
    leader: usize,
    gain: f64,
    freq: f64,
    delay: f64,
    q0: Vec<f64>,
}

impl DdeProblem for IdealLeader {
    fn dim(&self) -> usize {
        self.q0.len()
    }
    fn delays(&self) -> Vec<f64> {
        vec![self.delay]
    }
    fn initial_history(&self, _t: f64, out: &mut [f64]) {
        out.copy_from_slice(&self.q0);
    }
    fn rhs(&mut self, t: f64, x: &[f64], h: &dyn History, dx: &mut [f64]) {
        for (i, d) in dx.iter_mut().enumerate() {
            let mut v: f64 = self
                .graph
                .in_neighbours(i)
                .iter()
                .map(|&j| h.component(t - self.delay, j) - x[i])
                .sum();
            if i == self.leader {
                v += self.gain * ((self.freq * t).sin() - x[i]);
            }
            *d = v;
        }
    }
}

/// Horizon of the ideal leader–follower runs (s) and the start of the window judged.
const IDEAL_HORIZON_S: f64 = 80.0;
const IDEAL_WINDOW_S: f64 = 40.0;
/// Sampling of the ideal runs (s).
const IDEAL_DT_S: f64 = 0.01;

/// What one ideal run gives: per follower the best-fit lag behind the leader over the window,
/// the largest |q_1 − q_2| and the largest spread among the followers over the window.
struct IdealRun {
    lags: Vec<f64>,
    diff12: f64,
    spread: f64,
}

fn ideal_run(graph: &Digraph, freq: f64, delay: f64, q0: &[f64]) -> Result<IdealRun, String> {
    let leader = graph
        .leader()
        .ok_or_else(|| format!("graph {} has no leader", graph.name()))?;
    let mut p = IdealLeader {
        graph: graph.clone(),
        leader,
        gain: 1.0,
        freq,
        delay,
        q0: q0.to_vec(),
    };
    let grid = uniform_grid(0.0, IDEAL_HORIZON_S, IDEAL_DT_S);
    let opts = Options {
        rtol: 1e-9,
        atol: 1e-12,
        ..Options::default()
    };
    let sol = solve(&mut p, 0.0, IDEAL_HORIZON_S, &grid, &opts);
    if !sol.outcome.is_completed() {
        return Err(format!("ideal leader run: {}", sol.outcome));
    }
    let start = sol.t.iter().position(|&t| t >= IDEAL_WINDOW_S).unwrap_or(0);
    let t: Vec<f64> = sol.t[start..].to_vec();
    let series = |i: usize| -> Vec<f64> { (start..sol.t.len()).map(|s| sol.state(s)[i]).collect() };
    let lead = series(leader);
    let followers: Vec<usize> = (0..q0.len()).filter(|&i| i != leader).collect();
    let mut lags = Vec::new();
    for &i in &followers {
        // Lags up to half a period of q_d: beyond it a shift is ambiguous.
        let half_period = std::f64::consts::PI / freq;
        lags.push(best_fit_lag(&t, &series(i), &lead, half_period.min(10.0)).unwrap_or(f64::NAN));
    }
    let (s1, s2) = (series(0), series(1));
    let diff12 = s1
        .iter()
        .zip(&s2)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    let mut spread: f64 = 0.0;
    for k in 0..t.len() {
        let vals: Vec<f64> = followers.iter().map(|&i| sol.state(start + k)[i]).collect();
        let hi = vals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let lo = vals.iter().copied().fold(f64::INFINITY, f64::min);
        spread = spread.max(hi - lo);
    }
    Ok(IdealRun {
        lags,
        diff12,
        spread,
    })
}

/// A small difference in words: below 1e-12 it is at the level of the integration.
fn tiny(v: f64) -> String {
    if v < 1e-12 {
        "below 1e-12".into()
    } else {
        format!("{v:.1e}")
    }
}

/// Our reading of "without any lag and tracking error" / "converge to each other" in the
/// ideal model: the largest difference over the window below 1e-4 rad (q_d has amplitude 1).
const IDEAL_MATCH_RAD: f64 = 1e-4;

/// Sec 7.4: the leader–follower observations, on the ideal dynamics (7.36) (and, at the
/// paper's resolution, robots 1–2 on the Fig 7.4 ship-arm run).
pub struct Sec7Observations;

impl Study for Sec7Observations {
    fn id(&self) -> &'static str {
        "sec7.4-observations"
    }

    fn title(&self) -> &'static str {
        "Sec 7.4: leader–follower observations — robots 1–2 without lag, the lag vanishing when every follower hears the leader, the lag growing with faster q_d or a larger delay"
    }

    fn run(&self, ctx: &StudyContext<'_>) -> StudyOutput {
        let study = self.id();
        let mut out = StudyOutput::default();
        let g = match Digraph::preset("fig7-1b") {
            Some(g) => g,
            None => return StudyOutput::failed(study, "sec7.4-setup", "no graph fig7-1b"),
        };
        let all_hear = match Digraph::from_pairs(
            "fig7-1b with 4 → 3",
            4,
            &[[2, 1], [4, 1], [1, 2], [4, 2], [2, 3], [3, 4], [4, 3]],
            Some(4),
        ) {
            Ok(g) => g,
            Err(e) => return StudyOutput::failed(study, "sec7.4-setup", &e.to_string()),
        };
        // Joint 1 of the Table 6.1 angles; Fig 7.4's q_d = sin 0.2t, T = 0.5 s.
        let q0: Vec<f64> = lacs_network::scenario::TABLE_6_1_Q0
            .iter()
            .map(|q| q[0])
            .collect();
        let runs = (|| -> Result<_, String> {
            let base = ideal_run(&g, 0.2, 0.5, &q0)?;
            let heard = ideal_run(&all_hear, 0.2, 0.5, &q0)?;
            let faster: Vec<IdealRun> = [0.2, 0.4, 0.8]
                .iter()
                .map(|&w| ideal_run(&g, w, 0.5, &q0))
                .collect::<Result<_, _>>()?;
            let longer: Vec<IdealRun> = [0.25, 0.5, 1.0]
                .iter()
                .map(|&t| ideal_run(&g, 0.2, t, &q0))
                .collect::<Result<_, _>>()?;
            Ok((base, heard, faster, longer))
        })();
        let (base, heard, faster, longer) = match runs {
            Ok(r) => r,
            Err(e) => return StudyOutput::failed(study, "sec7.4-ideal", &e),
        };
        let model = "the ideal consensus dynamics (7.36) with b_i = 0 on fig7-1b (S_1 = {2, 4}, S_2 = {1, 4}, S_3 = {2}, S_4 = {3}, arm 4 leads with c = 1), joint 1 of Table 6.1's q0, pre-history q0, judged over t ∈ [40, 80] s";
        let lag_text = |r: &IdealRun| -> String {
            format!(
                "{:?}",
                r.lags.iter().map(|v| round(*v, 3)).collect::<Vec<_>>()
            )
        };
        out.claims.push(
            Claim::qualitative(
                "sec7.4-robots12-no-lag",
                study,
                "robots 1 and 2 converge without any lag and tracking error between them despite the initial mismatch",
                &format!(
                    "q_d = sin 0.2t, T = 0.5 s: largest |q_1 − q_2| {} rad; lags of followers 1, 2, 3 behind the leader {} s",
                    tiny(base.diff12),
                    lag_text(&base)
                ),
                base.diff12 < IDEAL_MATCH_RAD,
                format!(
                    "{model}; q_1 − q_2 obeys ė = −2e − e(t − T), stable for every T, so it decays to zero whatever the delay; \"no lag\" read as a difference below {IDEAL_MATCH_RAD} rad"
                ),
            )
            .same_at_every_resolution(),
        );
        out.claims.push(
            Claim::qualitative(
                "sec7.4-lag-vanishes-all-hear-leader",
                study,
                "when all the followers receive the leader's motion data, the lag among the followers' motions vanishes and they converge to each other",
                &format!(
                    "largest spread among the followers {} rad with the edge 4 → 3 added (lags {} s), {:.3} rad without it (lags {} s)",
                    tiny(heard.spread),
                    lag_text(&heard),
                    base.spread,
                    lag_text(&base)
                ),
                heard.spread < IDEAL_MATCH_RAD && base.spread > 100.0 * IDEAL_MATCH_RAD,
                format!(
                    "{model}; with 4 → 3 every follower has S_i = {{a follower, 4}}, the same equation, so their differences decay"
                ),
            )
            .same_at_every_resolution(),
        );
        let mean_lag = |r: &IdealRun| r.lags.iter().sum::<f64>() / r.lags.len() as f64;
        let lags_w: Vec<f64> = faster.iter().map(mean_lag).collect();
        let lags_t: Vec<f64> = longer.iter().map(mean_lag).collect();
        out.claims.push(
            Claim::qualitative(
                "sec7.4-lag-grows-with-faster-qd",
                study,
                "when the desired trajectory varies faster, the phase lag gets larger",
                &format!(
                    "mean follower lag {:?} s at q_d = sin(w t), w = [0.2, 0.4, 0.8] rad/s, T = 0.5 s; as phase w·lag {:?} rad",
                    lags_w.iter().map(|v| round(*v, 3)).collect::<Vec<_>>(),
                    lags_w
                        .iter()
                        .zip([0.2, 0.4, 0.8])
                        .map(|(l, w)| round(l * w, 3))
                        .collect::<Vec<_>>()
                ),
                lags_w
                    .iter()
                    .zip([0.2, 0.4, 0.8])
                    .map(|(l, w)| l * w)
                    .collect::<Vec<_>>()
                    .windows(2)
                    .all(|p| p[1] > p[0]),
                format!(
                    "{model}; the phase lag (w times the time lag) is compared, as the text speaks of a phase lag"
                ),
            )
            .same_at_every_resolution(),
        );
        out.claims.push(
            Claim::qualitative(
                "sec7.4-lag-grows-with-delay",
                study,
                "when the delay is increased, the phase lag gets larger",
                &format!(
                    "mean follower lag {:?} s at T = [0.25, 0.5, 1.0] s, q_d = sin 0.2t",
                    lags_t.iter().map(|v| round(*v, 3)).collect::<Vec<_>>()
                ),
                lags_t.windows(2).all(|p| p[1] > p[0]),
                model,
            )
            .same_at_every_resolution(),
        );
        if ctx.quick {
            out.claims.push(Claim::not_run(
                "sec7.4-robots12-no-lag-ship",
                study,
                serde_json::json!(
                    "robots 1 and 2 converge without any lag and tracking error between them"
                ),
                "rad",
                "paper's resolution only (--full): the Fig 7.4 ship-arm run takes about 45 s",
            ));
        } else {
            let ship = load("net-leader-sine", &[])
                .and_then(|s| run_network(&s).map_err(|e| e.to_string()));
            match ship {
                Ok(res) => {
                    let run = &res.run;
                    let start = run.t.iter().position(|&t| t >= 30.0).unwrap_or(0);
                    let mut d12: f64 = 0.0;
                    let mut d13: f64 = 0.0;
                    for k in 0..3 {
                        for s in start..run.t.len() {
                            d12 = d12.max((run.q[0][k][s] - run.q[1][k][s]).abs());
                            d13 = d13.max((run.q[0][k][s] - run.q[2][k][s]).abs());
                        }
                    }
                    // Best-fit shifts of robot 1 behind robot 2 and back, joint 1, t ≥ 30 s.
                    let t = &run.t[start..];
                    let (a1, a2) = (&run.q[0][0][start..], &run.q[1][0][start..]);
                    let lag12 = best_fit_lag(t, a1, a2, 3.0).unwrap_or(f64::NAN);
                    let lag21 = best_fit_lag(t, a2, a1, 3.0).unwrap_or(f64::NAN);
                    out.claims.push(Claim::qualitative(
                        "sec7.4-robots12-no-lag-ship",
                        study,
                        "robots 1 and 2 converge without any lag and tracking error between them",
                        &format!(
                            "net-leader-sine (Fig 7.4, k = 2π·20 rad/s) over t ≥ 30 s: largest |q_1 − q_2| {d12:.4} rad against |q_1 − q_3| {d13:.4} rad; {}",
                            if res.completed { "completed" } else { "stopped early" }
                        ),
                        res.completed && d12 < 0.1 * d13,
                        format!(
                            "our reading: robots 1–2 at least ten times closer to each other than robot 1 to robot 3 (the ship arms differ, so their angles need not coincide exactly); best-fit shift of joint 1 of robot 1 behind robot 2 {lag12:.3} s, of robot 2 behind robot 1 {lag21:.3} s (the ideal dynamics (7.36) give no lag and no offset; an offset that remains with no lag would be the biases b_i of the unequal arms, Sec 7.2)"
                        ),
                    ));
                }
                Err(e) => {
                    return StudyOutput::failed(study, "sec7.4-robots12-no-lag-ship", &e);
                }
            }
        }
        out.text = format!(
            "Ideal dynamics (7.36), b_i = 0: {model}. Mean follower lags {:?} s against the frequency of q_d and {:?} s against the delay.",
            lags_w.iter().map(|v| round(*v, 3)).collect::<Vec<_>>(),
            lags_t.iter().map(|v| round(*v, 3)).collect::<Vec<_>>()
        );
        out
    }
}
