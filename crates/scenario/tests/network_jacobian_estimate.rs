//! The network loop's Jacobian estimate (the stiff blocks a Rosenbrock–W step treats
//! implicitly): for every arm, ∂θ̂_i'/∂θ̂_i = Γ ∂Proj(θ̂_i, y_θ,i)/∂θ̂_i and ∂σ̂_i'/∂σ̂_i of the laws
//! (6.22)–(6.23) with the projection (2.33), checked against central differences of the network
//! right-hand side restricted to the estimates of all arms, inside and outside the projection
//! band, in the synchronisation, consensus and leader modes.

use lacs_dde::{DdeProblem, History};

mod common;
use common::Constant;
use lacs_network::build_network_loop;
use lacs_network::network_loop::NetworkLoop;
use lacs_scenario::load_network;

/// Which estimate blocks of an arm the state puts in the band with an outward update.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Block {
    /// Outside the band (or never updated outwards): ∂/∂ = 0.
    Zero,
    /// In the band, update pointing outwards: the projection is active.
    Active,
}

/// State indices of arm i's θ̂ and σ̂ (controller layout [r̂ | θ̂ | σ̂ | filters], m = n).
fn estimate_indices(lp: &NetworkLoop, i: usize) -> (Vec<usize>, Vec<usize>) {
    let n = lp.joints();
    let start = lp.controller_range(i).start;
    (
        (start + n..start + 2 * n).collect(),
        (start + 2 * n..start + 3 * n).collect(),
    )
}

/// Sets the initial state of the loop up so that (with B = I and P = p I, y = −p r̃ · r_max):
/// arm 1 has θ̂ in its band pushed outwards and σ̂ = 0; arm 2 has σ̂ in its band pushed outwards
/// and θ̂ in its band pushed inwards; arm 3 has both in their bands pushed outwards; arm 4 keeps
/// its initial state (θ̂ = σ̂ = 0). r̂_i = −1000 u_i dominates r̃ = r̂ − r, so y_i points along u_i.
fn banded_state(lp: &NetworkLoop) -> (Vec<f64>, [[Block; 2]; 4]) {
    let mut x = vec![0.0; lp.dim()];
    lp.initial_state(0.0, &mut x);
    let n = lp.joints();
    let u = [[0.6, -0.48, 0.64], [-0.36, 0.8, 0.48], [0.0, 0.6, -0.8]];
    let mut expected = [[Block::Zero; 2]; 4];
    for (i, dir) in u.iter().enumerate() {
        let c = &lp.controllers()[i];
        let p = c.params();
        let start = lp.controller_range(i).start;
        let (th, si) = estimate_indices(lp, i);
        // Halfway into the band: ‖x‖ = x_b − ε/2.
        let theta_norm = p.theta_b - 0.5 * p.eps;
        let sigma_norm = p.sigma_b - 0.5 * p.eps;
        for k in 0..n {
            x[start + k] = -1000.0 * dir[k];
            match i {
                0 => x[th[k]] = theta_norm * dir[k],
                1 => {
                    x[th[k]] = -theta_norm * dir[k];
                    x[si[k]] = sigma_norm * dir[k];
                }
                _ => {
                    x[th[k]] = theta_norm * dir[k];
                    x[si[k]] = sigma_norm * dir[k];
                }
            }
        }
        expected[i] = match i {
            0 => [Block::Active, Block::Zero],
            1 => [Block::Zero, Block::Active],
            _ => [Block::Active, Block::Active],
        };
    }
    (x, expected)
}

/// The loop's block estimate scattered into a dense row-major dim × dim matrix.
fn dense_estimate(lp: &mut NetworkLoop, t: f64, x: &[f64], history: &dyn History) -> Vec<f64> {
    let dim = lp.dim();
    let blocks = lp.stiff_blocks();
    let mut buf = vec![0.0; blocks.iter().map(|b| b.len() * b.len()).sum()];
    lp.jacobian_estimate(t, x, history, &mut buf);
    let mut jac = vec![0.0; dim * dim];
    let mut at = 0;
    for b in &blocks {
        for i in b.clone() {
            for j in b.clone() {
                jac[i * dim + j] = buf[at];
                at += 1;
            }
        }
    }
    jac
}

/// Largest |J − J_fd| over rows and columns of the estimates of every arm, the largest |J| there,
/// and the largest |J| anywhere else (which must be 0).
fn compare(lp: &mut NetworkLoop, x: &[f64], t: f64) -> (f64, f64, f64, Vec<f64>) {
    let dim = lp.dim();
    let history = Constant(x.to_vec());
    let jac = dense_estimate(lp, t, x, &history);
    let est: Vec<usize> = (0..lp.robots())
        .flat_map(|i| {
            let (a, b) = estimate_indices(lp, i);
            a.into_iter().chain(b)
        })
        .collect();
    let mut in_set = vec![false; dim];
    for &k in &est {
        in_set[k] = true;
    }
    let outside = (0..dim * dim)
        .filter(|&e| !(in_set[e / dim] && in_set[e % dim]))
        .fold(0.0_f64, |m, e| m.max(jac[e].abs()));
    let (mut plus, mut minus) = (vec![0.0; dim], vec![0.0; dim]);
    let mut worst = 0.0_f64;
    let mut largest = 0.0_f64;
    for &j in &est {
        let h = 1e-6 * x[j].abs().max(1.0);
        let mut xp = x.to_vec();
        xp[j] += h;
        lp.rhs(t, &xp, &history, &mut plus);
        xp[j] = x[j] - h;
        lp.rhs(t, &xp, &history, &mut minus);
        for &i in &est {
            let fd = (plus[i] - minus[i]) / (2.0 * h);
            worst = worst.max((fd - jac[i * dim + j]).abs());
            largest = largest.max(jac[i * dim + j].abs());
        }
    }
    (worst, largest, outside, jac)
}

/// Largest |entry| of the block rows × cols of a row-major dim × dim matrix.
fn block_max(jac: &[f64], dim: usize, rows: &[usize], cols: &[usize]) -> f64 {
    rows.iter()
        .flat_map(|&i| cols.iter().map(move |&j| jac[i * dim + j].abs()))
        .fold(0.0, f64::max)
}

fn scenario_loop(preset: &str) -> NetworkLoop {
    let sc = load_network(preset, &["plant.model=\"test-arms\"".into()]).unwrap();
    build_network_loop(&sc).unwrap()
}

/// Out of the band (the initial state, θ̂ = σ̂ = 0) the estimate is identically zero, and so
/// are the central differences of θ̂', σ̂' with respect to every arm's estimates.
#[test]
fn estimate_vanishes_outside_the_projection_band() {
    for preset in ["net-sync", "net-consensus", "net-leader-const"] {
        let mut lp = scenario_loop(preset);
        let mut x = vec![0.0; lp.dim()];
        lp.initial_state(0.0, &mut x);
        let (worst, largest, outside, _) = compare(&mut lp, &x, 0.5);
        assert_eq!(largest, 0.0, "{preset}");
        assert_eq!(outside, 0.0, "{preset}");
        assert!(worst < 1e-6, "{preset}: central differences {worst:e}");
    }
}

/// In the band with an outward update the blocks are Γ ∂Proj/∂x (eigenvalue about
/// −2Γ yᵀx/(2εx_b − ε²), here ~1e8 1/s): they match central differences of the network
/// right-hand side to 1e-8 of their size, every other entry of the estimate is 0, and a block
/// is nonzero exactly where its estimate is in the band with an outward update (an inward update
/// in the band, or an estimate inside the ball, gives 0 — Proj (2.33) is then the identity).
#[test]
fn estimate_matches_central_differences_in_the_band() {
    for preset in [
        "net-sync",
        "net-consensus",
        "net-leader-const",
        "net-leader-sine",
    ] {
        let mut lp = scenario_loop(preset);
        let (x, expected) = banded_state(&lp);
        let dim = lp.dim();
        let (worst, largest, outside, jac) = compare(&mut lp, &x, 0.5);
        assert!(largest > 1e7, "{preset}: largest entry {largest:e}");
        assert!(
            worst <= 1e-8 * largest,
            "{preset}: |J − J_fd| = {worst:e} against |J| = {largest:e}"
        );
        assert_eq!(outside, 0.0, "{preset}");
        for (i, exp) in expected.iter().enumerate() {
            let (th, si) = estimate_indices(&lp, i);
            for (what, idx, e) in [("θ̂", &th, exp[0]), ("σ̂", &si, exp[1])] {
                let size = block_max(&jac, dim, idx, idx);
                match e {
                    Block::Active => {
                        assert!(size > 1e7, "{preset}: arm {} {what}: {size:e}", i + 1)
                    }
                    Block::Zero => assert_eq!(size, 0.0, "{preset}: arm {} {what}", i + 1),
                }
            }
            // No coupling between θ̂ and σ̂ (y_θ, y_σ do not depend on the estimates).
            assert_eq!(block_max(&jac, dim, &th, &si), 0.0, "{preset}");
            assert_eq!(block_max(&jac, dim, &si, &th), 0.0, "{preset}");
        }
    }
}

/// The estimate reads the delayed neighbour angles but does not keep them: the consensus
/// running maximum raised after a step still comes from the right-hand-side call at that time.
#[test]
fn estimate_does_not_disturb_the_consensus_running_max() {
    let mut lp = scenario_loop("net-consensus");
    let dim = lp.dim();
    let mut x0 = vec![0.0; dim];
    lp.initial_state(0.0, &mut x0);
    let m1 = lp.running_max_index(0);
    let history = Constant(x0.clone());
    let mut dx = vec![0.0; dim];
    lp.rhs(1.5, &x0, &history, &mut dx);
    // A different history for the estimate: neighbours' angles 5 rad away.
    let mut far = x0.clone();
    for map in lp.robot_maps() {
        for &k in &map.q {
            far[k] += 5.0;
        }
    }
    dense_estimate(&mut lp, 1.5, &x0, &Constant(far));
    let mut accepted = x0.clone();
    lp.after_step(1.5, &mut accepted);
    assert_eq!(accepted[m1], x0[m1], "m_1 must keep r_1(0)'s norm");
}
