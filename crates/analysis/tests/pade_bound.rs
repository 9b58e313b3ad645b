//! Checks of the Padé lower bound of Sec 4.5 against closed forms, the exact delay and the
//! inequalities the dissertation states.

use lacs_analysis::pade_bound::{
    DelayModel, ExactOptions, PadeBound, RhoChoice, SearchOptions, Transfer, exact_l1, example,
    norm,
};
use lacs_lti::{L1Options, c64, impulse, pade_tf};

fn opts() -> L1Options {
    L1Options {
        rel_tol: 1e-4,
        ..L1Options::default()
    }
}

fn analysis(id: &str, model: DelayModel) -> PadeBound {
    let ex = example(id).unwrap();
    PadeBound::new(ex.system, ex.spec, model, opts()).unwrap()
}

/// (4.41), (4.42), (4.36): the realisations equal the transfer matrices written with the Padé
/// approximant, H(jw)(I + ω P F), H ω P F K_d and −k/(jw + k ω P), at several frequencies.
#[test]
fn realisations_match_the_transfer_matrices_4_36_4_41_4_42() {
    let ex = example("ch4-unbounded").unwrap();
    let (k, eps, order) = (20.0, 0.03, 5);
    let p = pade_tf(eps, order).unwrap();
    let kd = ex.system.k_d()[(0, 0)];
    assert!(
        (kd + 1.0).abs() < 1e-12,
        "K_d = (D A_m⁻¹ B)⁻¹ = −1 for (4.104)"
    );
    let phi = ex.system.transfer(Transfer::Phi, k, eps, order).unwrap();
    let psi = ex.system.transfer(Transfer::Psi, k, eps, order).unwrap();
    let f = ex.system.transfer(Transfer::F, k, eps, order).unwrap();
    for w in [0.1, 1.0, 7.0, 40.0, 300.0] {
        let s = c64::new(0.0, w);
        let det = s * s + 1.4 * s + 1.0;
        let h = [c64::new(1.0, 0.0) / det, s / det]; // (sI − A_m)⁻¹ B
        let pv = p.freqresp(w);
        let fv = -k / (s + k * 1.2 * pv);
        let fr = f.freqresp(w).unwrap()[(0, 0)];
        assert!((fr - fv).norm() < 1e-9 * (1.0 + fv.norm()), "F at w = {w}");
        let (phr, psr) = (phi.freqresp(w).unwrap(), psi.freqresp(w).unwrap());
        for i in 0..2 {
            let want_phi = h[i] * (1.0 + 1.2 * pv * fv);
            let want_psi = h[i] * 1.2 * pv * fv * kd;
            assert!((phr[(i, 0)] - want_phi).norm() < 1e-9 * (1.0 + want_phi.norm()));
            assert!((psr[(i, 0)] - want_psi).norm() < 1e-9 * (1.0 + want_psi.norm()));
        }
    }
}

/// At ε = 0, F = −k/(s + kω) has ‖F‖_L1 = 1/ω exactly (g(0), (4.38)), and (4.48) bounds f(0) by
/// (2/k)‖B‖((‖ω‖ + 1) g(0) + 1).
#[test]
fn g_at_zero_is_one_over_omega_and_f0_obeys_4_48() {
    let pb = analysis("ch4-unbounded", DelayModel::Pade(4));
    for k in [2.0, 10.0, 80.0] {
        let g = pb.g(k, 0.0).unwrap();
        let exact = 1.0 / 1.2;
        assert!(
            g.lower <= exact + 1e-12 && exact <= g.upper + 1e-12,
            "{g:?}"
        );
        let f0 = pb.h(k, 0.0, 1000.0).unwrap().f;
        let bound = 2.0 / k * ((1.2 + 1.0) * g.upper + 1.0);
        assert!(f0.upper <= bound, "k = {k}: f(0) = {} > {bound}", f0.upper);
    }
}

/// ρ_ic (4.50) from the certified bracket agrees with an independent sampled impulse response
/// (trapezoid on a 1e-3 s grid over 40 s: error far below 1e-4).
#[test]
fn rho_ic_bracket_contains_the_sampled_impulse_response_norm() {
    let ex = example("ch4-unbounded").unwrap();
    let pb = analysis("ch4-unbounded", DelayModel::Pade(4));
    let dt = 1e-3;
    let samples = impulse(&ex.system.resolvent().unwrap(), dt, 40_001).unwrap();
    let mut rows = [0.0f64; 2];
    for w in samples.windows(2) {
        for (i, row) in rows.iter_mut().enumerate() {
            for j in 0..2 {
                let (a, b) = (w[0][(i, j)], w[1][(i, j)]);
                *row += if a * b >= 0.0 {
                    0.5 * dt * (a.abs() + b.abs())
                } else {
                    0.5 * dt * (a * a + b * b) / (a.abs() + b.abs())
                };
            }
        }
    }
    let sampled = rows[0].max(rows[1]);
    let r = pb.rho_ic();
    assert!(r.lower <= r.upper && r.upper - r.lower < 1e-4 * r.lower);
    assert!((sampled - r.estimate).abs() < 1e-5, "{sampled} vs {r:?}");
}

/// The exact-delay route: with ε = 0.08 at k = 10 the Padé norms converge to the exact-delay
/// norm as n grows (n = 6 within 1e-4 relative), and n = 1 is visibly worse than n = 6.
#[test]
fn pade_norms_converge_to_the_exact_delay_norm() {
    let ex = example("ch4-unbounded").unwrap();
    let (k, eps) = (10.0, 0.08);
    let exact = exact_l1(&ex.system, Transfer::Phi, k, eps, &ExactOptions::default()).unwrap();
    let err = |n: usize| {
        let b = norm(
            &ex.system,
            Transfer::Phi,
            k,
            eps,
            DelayModel::Pade(n),
            &opts(),
        )
        .unwrap();
        (b.estimate - exact).abs() / exact
    };
    let (e1, e6) = (err(1), err(6));
    assert!(e6 < 1e-4, "order 6 relative error {e6}");
    assert!(e1 > 10.0 * e6, "order 1 {e1} vs order 6 {e6}");
    // the trapezoidal exact route converges at second order: halving h changes it little
    let fine = exact_l1(
        &ex.system,
        Transfer::Phi,
        k,
        eps,
        &ExactOptions {
            steps_per_scale: 80.0,
            ..ExactOptions::default()
        },
    )
    .unwrap();
    assert!((fine - exact).abs() < 2e-5 * exact, "{fine} vs {exact}");
}

/// (4.59): the Padé model's F loses stability next to ε_us = π/(2kλ_max) (order 6: within 1 %).
#[test]
fn f_loses_stability_at_eps_us_4_59() {
    let ex = example("ch4-unbounded").unwrap();
    for k in [5.0, 40.0] {
        let eus = ex.system.eps_us(k);
        assert!((eus - std::f64::consts::PI / (2.0 * k * 1.2)).abs() < 1e-15);
        let abscissa = |eps: f64| {
            ex.system
                .transfer(Transfer::F, k, eps, 6)
                .unwrap()
                .a
                .spectral_abscissa()
                .unwrap()
        };
        assert!(abscissa(0.99 * eus) < 0.0, "k = {k}");
        assert!(abscissa(1.01 * eus) > 0.0, "k = {k}");
    }
}

/// Sec 4.5.1: with ρ = 1000, b_d = 10, b_ic = 5 the condition holds at ε = 0 for k above
/// ≈ 2.25 (paper). Ours, from the certified bounds, must be a bracket around the estimate and
/// land near the paper's value.
#[test]
fn critical_k_at_eps_zero_sec_4_5_1() {
    let pb = analysis("ch4-unbounded", DelayModel::Pade(4));
    let [safe, est, opt] = pb
        .critical_k(RhoChoice::Fixed(1000.0), 0.1, 100.0, 1e-6)
        .unwrap();
    let (safe, est, opt) = (safe.unwrap(), est.unwrap(), opt.unwrap());
    assert!(opt <= est && est <= safe, "{opt} {est} {safe}");
    assert!((est - 2.25).abs() < 0.1, "critical k {est}");
}

/// Lemma 4.6 and Sec 4.2.3: 0 < ε_l < ε_us, the safe reading below the optimistic one, and ε_l
/// and ε_us both fall with k.
#[test]
fn eps_l_lies_below_eps_us_and_decreases_with_k() {
    let pb = analysis("ch4-unbounded", DelayModel::Pade(4));
    let rows = pb
        .table(
            &[5.0, 20.0, 80.0],
            RhoChoice::Fixed(1000.0),
            &SearchOptions::default(),
        )
        .unwrap();
    let mut prev = f64::INFINITY;
    for r in &rows {
        let (s, o) = (r.eps_l.safe.unwrap(), r.eps_l.optimistic.unwrap());
        assert!(0.0 < s && s <= o && o < r.eps_us, "{r:?}");
        assert!(s < prev);
        prev = s;
    }
}

/// Sec 4.5.2: the maximiser of h_l(ρ) − h(0, ρ) from the golden-section search equals the
/// closed form ρ* = c + √(c² + (c(2s + o) + s + o)/s) for d_η(δ) = o + sδ, Z = 0,
/// c = ρ_ic b_ic + ρ_d(0) b_d.
#[test]
fn best_rho_matches_its_closed_form() {
    let pb = analysis("ch4-finite", DelayModel::Pade(4));
    let k = 10.0;
    let (rho, _) = pb.best_rho(k, 11.0, 1e6).unwrap();
    let p = pb.h(k, 0.0, 1.0).unwrap();
    let c = pb.rho_ic().estimate * 2.0 + p.rho_d.estimate * 5.0;
    let (s, o) = (0.03, 0.5);
    let closed = c + (c * c + (c * (2.0 * s + o) + s + o) / s).sqrt();
    assert!((rho - closed).abs() < 1e-6 * closed, "{rho} vs {closed}");
}

/// Bad input is an error value, never a panic.
#[test]
fn bad_parameters_are_errors() {
    let pb = analysis("ch4-unbounded", DelayModel::Pade(4));
    assert!(pb.h(-1.0, 0.0, 1000.0).is_err());
    assert!(pb.h(10.0, -0.1, 1000.0).is_err());
    assert!(pb.eps_l(10.0, 0.0, &SearchOptions::default()).is_err());
    assert!(example("nope").is_err());
    let ex = example("ch4-unbounded").unwrap();
    assert!(PadeBound::new(ex.system, ex.spec, DelayModel::Pade(0), opts()).is_err());
}

/// The second reading of ρ_ic b_ic in Sec 4.5.2: the peak of e^{A_m t} r0 (as (2.65) uses it)
/// lies below the L1 bound (4.50) times b_ic, equals the largest of the exactly propagated
/// response at sampled times to within its bracket, and moves the maximiser ρ* of
/// h_l(ρ) − h(0, ρ) from ≈ 29.3 to the paper's ≈ 22 (closed form as above) while ε_l can only grow.
#[test]
fn the_free_response_peak_reading_gives_the_papers_rho() {
    let ex = example("ch4-finite").unwrap();
    let l1 = analysis("ch4-finite", DelayModel::Pade(4));
    let peak = l1.with_free_response_peak(&ex.r0).unwrap();
    let p = peak.rho_ic();
    let (lo, hi) = (p.lower * ex.spec.b_ic, p.upper * ex.spec.b_ic);
    assert!(
        hi <= l1.rho_ic().lower * ex.spec.b_ic,
        "{p:?} vs {:?}",
        l1.rho_ic()
    );
    // direct evaluation: e^{A_m t} r0 at t = 0, 0.01, …, 20 s
    let r0 = lacs_lti::Matrix::from_rows(&[[ex.r0[0]], [ex.r0[1]]]).unwrap();
    let sampled = (0..=2000)
        .map(|i| {
            let phi = lacs_lti::expm(&ex.system.a_m().scale(i as f64 * 0.01)).unwrap();
            let x = phi.matmul(&r0).unwrap();
            (0..2).fold(0.0f64, |m, r| m.max(x[(r, 0)].abs()))
        })
        .fold(0.0f64, f64::max);
    assert!(
        sampled <= hi && lo <= sampled * (1.0 + 1e-3),
        "{sampled} vs [{lo}, {hi}]"
    );
    let k = 10.0;
    let (rho_l1, _) = l1.best_rho(k, 11.0, 1e6).unwrap();
    let (rho_peak, _) = peak.best_rho(k, 1.0, 1e6).unwrap();
    let h = peak.h(k, 0.0, 1.0).unwrap();
    let c = p.estimate * ex.spec.b_ic + h.rho_d.estimate * 5.0;
    let (s, o) = (0.03, 0.5);
    let closed = c + (c * c + (c * (2.0 * s + o) + s + o) / s).sqrt();
    assert!(
        (rho_peak - closed).abs() < 1e-6 * closed,
        "{rho_peak} vs {closed}"
    );
    assert!((rho_peak - 22.0).abs() < 0.2, "ρ* = {rho_peak}, paper ≈ 22");
    assert!(rho_l1 > 29.0, "ρ* (L1 reading) = {rho_l1}");
    let e_l1 = l1.eps_l(k, rho_l1, &SearchOptions::default()).unwrap();
    let e_peak = peak.eps_l(k, rho_peak, &SearchOptions::default()).unwrap();
    assert!(
        e_peak.safe.unwrap() >= e_l1.safe.unwrap(),
        "{e_peak:?} vs {e_l1:?}"
    );
}
