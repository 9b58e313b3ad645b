//! A plant of your own in Rust, under the adaptive controller: a flexible-joint arm, motor
//! angle q_m (actuated) driving the link angle q_l (unactuated) through a torsional spring,
//!   J_m q̈_m = u − k (q_m − q_l) − b q̇_m,
//!   J_l q̈_l = k (q_m − q_l) − m g l sin q_l,
//! with a 20 ms input delay, and its critical input delay.
//!
//! `cargo run --release -p lacs --example own_plant`

use lacs::{Channel, CriticalDelayOptions, DMatrix, Measurement, Plant, PlantSpec, Reference};

#[derive(Debug, Clone)]
struct FlexibleJoint {
    j_m: f64,
    j_l: f64,
    k: f64,
    b: f64,
    mgl: f64,
}

impl Plant for FlexibleJoint {
    fn name(&self) -> &str {
        "flexible-joint"
    }
    fn state_dim(&self) -> usize {
        4 // [q_m, q_l, q̇_m, q̇_l]
    }
    fn input_dim(&self) -> usize {
        1
    }
    fn state_names(&self) -> Vec<String> {
        ["q_m_rad", "q_l_rad", "q_m_dot_rad_s", "q_l_dot_rad_s"]
            .map(String::from)
            .to_vec()
    }
    fn measurement(&self) -> Measurement {
        Measurement::Lagrangian {
            channels: vec![Channel::Position { q: 0, qd: 2 }],
        }
    }
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let spring = self.k * (x[0] - x[1]);
        dx[0] = x[2];
        dx[1] = x[3];
        dx[2] = (u[0] - spring - self.b * x[2]) / self.j_m;
        dx[3] = (spring - self.mgl * x[1].sin()) / self.j_l;
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let horizon = std::env::args().nth(1).unwrap_or_else(|| "10".into());
    let mut sc = lacs::load("ship-step", &[format!("simulation.horizon_s={horizon}")])?;
    let arm = FlexibleJoint {
        j_m: 0.5,
        j_l: 1.0,
        k: 50.0,
        b: 0.5,
        mgl: 5.0,
    };
    sc.name = "flexible-joint".into();
    sc.plant = PlantSpec::from_plant("flexible-joint", arm);
    sc.initial_state = vec![0.0; 4];
    sc.controller.a_m = DMatrix::from_element(1, 1, -10.0);
    sc.controller.gamma = 1e5;
    sc.controller.a_sp = None; // the default −0.1 √Γ I, of the new size
    sc.controller.lambda = vec![2.0];
    (sc.controller.theta0, sc.controller.sigma0) = (vec![0.0], vec![0.0]);
    sc.reference = Reference::constant(&[1.0]);
    sc.input_delay_s = 0.02;

    let record = lacs::run(&sc)?;
    let tr = &record.result.trajectory;
    println!("{}: {}", sc.name, record.outcome());
    println!(
        "motor angle at the end {:.4} rad (target 1)",
        tr.y[0].last().unwrap()
    );
    println!(
        "link angle at the end  {:.4} rad (unactuated)",
        tr.plant[1].last().unwrap()
    );

    let opts = CriticalDelayOptions {
        d_max: 0.1,
        scan_intervals: 10,
        tol: 1e-3,
        ..Default::default()
    };
    let cd = lacs::critical_delay(&sc, &opts)?;
    println!(
        "critical input delay {:.4} s ({} simulations)",
        cd.critical_delay_s, cd.simulations
    );
    Ok(())
}
