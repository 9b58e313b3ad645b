//! The conditions on k, (6.80) and (7.11), against a hand computation and against a
//! simulation of the reference system they bound (Theorem 6.1), and Remark 6.3's dependence
//! on A_m.

use lacs_dde::{DdeProblem, History, Options, solve, uniform_grid};
use lacs_network::Digraph;
use lacs_network::conditions::{ConditionInputs, Design};
use lacs_network::k_conditions::{EtaBounds, KEquation, KInputs, k_condition, k_conflict};
use nalgebra::DMatrix;

fn sync_inputs(a: f64, k: f64, t: f64, omega: f64, r0: Vec<f64>, eta: EtaBounds) -> KInputs {
    KInputs {
        equation: KEquation::Sync680,
        a_m: DMatrix::from_element(1, 1, -a),
        k,
        delay_s: t,
        omega_l: omega,
        omega_h: omega,
        design: Design::Standard,
        r0,
        eta,
    }
}

/// (6.80) on one robot with no neighbours: (6.42) reduces to ż = −a z + ω w + η,
/// ẇ = −k(ω w + η), so b_1 is the L1 norm of s/((s + a)(s + kω)),
/// 2(e^{−a t*} − e^{−b t*})/(b − a) with b = kω and t* = ln(b/a)/(b − a), and ρ_ic = |r_0|.
#[test]
fn sync_condition_on_a_single_robot_by_hand() {
    let g = Digraph::from_pairs("one", 1, &[], None).unwrap();
    let (a, k, w) = (3.0, 30.0, 0.6);
    let c = k_condition(
        &g,
        &sync_inputs(a, k, 0.5, w, vec![-0.8], EtaBounds::default()),
    )
    .unwrap();
    let b = k * w;
    let ts = (b / a).ln() / (b - a);
    let l1 = 2.0 * ((-a * ts).exp() - (-b * ts).exp()) / (b - a);
    assert!((c.b1 - l1).abs() < 1e-5 * l1, "{} vs {l1}", c.b1);
    assert!((c.rho_ic - 0.8).abs() < 1e-9);
    // d = ‖A_m‖∞ = a, q̄ = Z = 0: sup_ρ (ρ − ρ_ic)/((ρ + 1) a) = 1/a.
    assert!(c.holds == (l1 * a < 1.0));
}

/// The reference system (6.28)–(6.30) with ω frozen, written from its definition (not from
/// (6.42)): ṙ = A_m r + ω u + η, u = 𝓕[η + (ω − 1) u_sync] + u_sync, ṗ = −k(ω p + η +
/// (ω − 1) u_sync), u_sync = A_d r(t − T) − D r, r = r_0 before t = 0, with the nonlinearity
/// η_i = a r_i + 0.5 sin r_i + Z cos 2t, for which d_i = ‖A_m‖∞ + 0.5 and Z bound it.
struct Reference {
    g: Digraph,
    a: f64,
    omega: f64,
    k: f64,
    delay: f64,
    z: f64,
    r0: Vec<f64>,
}

impl Reference {
    fn eta(&self, t: f64, r: f64) -> f64 {
        self.a * r + 0.5 * r.sin() + self.z * (2.0 * t).cos()
    }
}

impl DdeProblem for Reference {
    fn dim(&self) -> usize {
        2 * self.g.nodes()
    }
    fn delays(&self) -> Vec<f64> {
        vec![self.delay]
    }
    fn initial_history(&self, _t: f64, out: &mut [f64]) {
        let n = self.g.nodes();
        out[..n].copy_from_slice(&self.r0);
        out[n..].fill(0.0);
    }
    fn rhs(&mut self, t: f64, x: &[f64], h: &dyn History, dx: &mut [f64]) {
        let n = self.g.nodes();
        for i in 0..n {
            let r = x[i];
            let p = x[n + i];
            let sync: f64 = self
                .g
                .in_neighbours(i)
                .iter()
                .map(|&j| h.component(t - self.delay, j) - r)
                .sum();
            let eta = self.eta(t, r);
            let u = p + sync;
            dx[i] = -self.a * r + self.omega * u + eta;
            dx[n + i] = -self.k * (self.omega * p + eta + (self.omega - 1.0) * sync);
        }
    }
}

/// Theorem 6.1: where (6.80) holds for some ρ_ref, the reference system stays below the
/// smallest such ρ_ref. Checked on the directed ring of three robots with T = 0.7 s, at two
/// bandwidths, against a 30 s simulation; the bound is not vacuous (within a factor 20 of the
/// simulated peak).
#[test]
fn sync_condition_bounds_a_simulated_reference_system() {
    let g = Digraph::from_pairs("ring3", 3, &[[1, 2], [2, 3], [3, 1]], None).unwrap();
    let r0 = vec![0.6, -0.9, 0.3];
    let (a, omega, t, z) = (2.0, 0.5, 0.7, 0.4);
    let eta = EtaBounds {
        d0: 0.5,
        z,
        ..EtaBounds::default()
    };
    for &k in &[40.0, 120.0] {
        let c = k_condition(&g, &sync_inputs(a, k, t, omega, r0.clone(), eta)).unwrap();
        assert!(c.holds, "k = {k}: {c:?}");
        let bound = c.rho_ref_min.unwrap();
        let mut sys = Reference {
            g: g.clone(),
            a,
            omega,
            k,
            delay: t,
            z,
            r0: r0.clone(),
        };
        let opts = Options {
            rtol: 1e-8,
            atol: 1e-10,
            ..Options::default()
        };
        let grid = uniform_grid(0.0, 30.0, 0.005);
        let sol = solve(&mut sys, 0.0, 30.0, &grid, &opts);
        assert!(sol.outcome.is_completed());
        let peak = (0..sol.t.len())
            .flat_map(|s| sol.state(s)[..3].to_vec())
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(peak < bound, "k = {k}: simulated {peak} ≥ bound {bound}");
        assert!(bound < 20.0 * peak, "k = {k}: bound {bound} vs peak {peak}");
    }
}

/// Remark 6.3: a larger ‖A_m‖∞ needs a larger k for (6.80) (the A_m part of d_i); the
/// alternate design (6.122) has no A_m in η, so its smallest k does not grow that way; and
/// the LMI (6.67) with (6.64)'s P and Q holds at no k of the scan on the Table 6.1 ring, so
/// (6.80) and (6.70) conflict there.
#[test]
fn remark_6_3_k_grows_with_a_m_and_conflicts_with_the_lmi() {
    let ring = Digraph::preset("fig6-3a").unwrap();
    let r0 = vec![0.5; 12];
    let base = |s: f64| -> (KInputs, ConditionInputs) {
        let a_m = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
            -15.0 * s,
            -20.0 * s,
            -10.0 * s,
        ]));
        (
            KInputs {
                equation: KEquation::Sync680,
                a_m: a_m.clone(),
                k: 20.0,
                delay_s: 1.0,
                omega_l: 1.0,
                omega_h: 1.0,
                design: Design::Standard,
                r0: r0.clone(),
                eta: EtaBounds::default(),
            },
            ConditionInputs {
                a_m,
                k: 20.0,
                delay_s: 1.0,
                omega_l: 1.0,
                omega_h: 1.0,
                p: 1.0,
                design: Design::Standard,
            },
        )
    };
    let (k1, l1) = base(1.0);
    let (k2, l2) = base(2.0);
    let c1 = k_conflict(&ring, &k1, &l1, 1.0, 300.0, 6).unwrap();
    let c2 = k_conflict(&ring, &k2, &l2, 1.0, 300.0, 6).unwrap();
    let (m1, m2) = (c1.k_min.unwrap(), c2.k_min.unwrap());
    assert!(m2 > 1.5 * m1, "k_min {m1} at A_m, {m2} at 2 A_m");
    assert!(c1.conflict && c2.conflict);
    assert!(c1.lmi_holds.iter().all(|h| !h));
    // b_1 falls with k over the scan (b_1 = O(1/k), (6.79)).
    assert!(c1.b1.windows(2).all(|w| w[1] < w[0]), "{:?}", c1.b1);
    let mut alt = k1.clone();
    alt.design = Design::Alternate;
    let ca = k_condition(&ring, &alt).unwrap();
    assert_eq!(ca.d_from_a_m, 0.0);
    assert!(ca.holds);
}
