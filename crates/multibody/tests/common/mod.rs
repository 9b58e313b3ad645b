//! Models, random states and finite-difference helpers shared by the integration tests.
#![allow(dead_code)] // each test binary uses a different subset of these helpers

use lacs_multibody::{BodyId, BodyInertia, Model, ModelBuilder, Se3, WORLD};
use nalgebra::{Matrix3, Vector3};

/// SplitMix64: a tiny seeded generator, enough for reproducible random states.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    pub fn vec(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(lo, hi)).collect()
    }
    pub fn vector3(&mut self, lo: f64, hi: f64) -> Vector3<f64> {
        Vector3::new(
            self.uniform(lo, hi),
            self.uniform(lo, hi),
            self.uniform(lo, hi),
        )
    }
    /// A random physically valid inertia (principal moments obeying the triangle inequality).
    pub fn inertia(&mut self) -> BodyInertia {
        let mass = self.uniform(0.5, 3.0);
        let com = self.vector3(-0.3, 0.3);
        let a = self.uniform(0.01, 0.1);
        let b = self.uniform(0.01, 0.1);
        let c = self.uniform((a - b).abs() + 0.005, a + b);
        let r = Se3::rotation(
            &nalgebra::Unit::new_normalize(self.vector3(-1.0, 1.0)),
            self.uniform(-3.0, 3.0),
        )
        .rot;
        let i = r * Matrix3::from_diagonal(&Vector3::new(a, b, c)) * r.transpose();
        BodyInertia::new(mass, com, 0.5 * (i + i.transpose()))
    }
}

/// Two-link planar arm in the x–y plane, joints about z, gravity along −y.
pub struct TwoLink {
    pub m1: f64,
    pub m2: f64,
    pub l1: f64,
    pub lc1: f64,
    pub lc2: f64,
    pub i1: f64,
    pub i2: f64,
    pub g: f64,
}

pub const TWO_LINK: TwoLink = TwoLink {
    m1: 1.3,
    m2: 0.9,
    l1: 0.7,
    lc1: 0.35,
    lc2: 0.28,
    i1: 0.051,
    i2: 0.023,
    g: 9.81,
};

pub fn two_link_model(p: &TwoLink) -> Model {
    let mut b = ModelBuilder::new().gravity(Vector3::new(0.0, -p.g, 0.0));
    // The in-plane moments about x and y do not enter planar motion; non-zero on purpose.
    let l1 = b
        .add_revolute(
            "q1",
            WORLD,
            Se3::identity(),
            Vector3::z(),
            BodyInertia::new(
                p.m1,
                Vector3::new(p.lc1, 0.0, 0.0),
                Matrix3::from_diagonal(&Vector3::new(0.01, 0.04, p.i1)),
            ),
        )
        .unwrap();
    b.add_revolute(
        "q2",
        l1,
        Se3::translation(Vector3::new(p.l1, 0.0, 0.0)),
        Vector3::z(),
        BodyInertia::new(
            p.m2,
            Vector3::new(p.lc2, 0.0, 0.0),
            Matrix3::from_diagonal(&Vector3::new(0.02, 0.03, p.i2)),
        ),
    )
    .unwrap();
    b.build()
}

/// Geometry and masses of the SPEC 2.1 ship-mounted arm (Sec 2.5.1).
pub struct ShipArm {
    pub l1: f64,
    pub l2: f64,
    pub m1: f64,
    pub m2: f64,
    pub me: f64,
    pub d_a: f64,
    pub m_ship: f64,
    pub j_ship: f64,
}

pub const SHIP_ARM: ShipArm = ShipArm {
    l1: 0.25,
    l2: 0.2,
    m1: 6.0,
    m2: 4.0,
    me: 5.0,
    d_a: 3.0,
    m_ship: 1e5,
    j_ship: 1.25e5,
};

/// The 3-DOF arm of SPEC 2.1 hanging from `parent` at `placement`: q3 about the mount's third
/// axis, q1 about the first axis of that triad, q2 about the first axis of link 1 at L1 along its
/// third axis; homogeneous cylinders with radius = length / 5, tip mass m_e at L2 on link 2.
/// Names and inertias match `tests/data/arm3.urdf`.
pub fn add_arm(b: &mut ModelBuilder, parent: BodyId, placement: Se3, p: &ShipArm) -> BodyId {
    let a = b
        .add_revolute("q3", parent, placement, Vector3::z(), BodyInertia::zero())
        .unwrap();
    let link1 = b
        .add_revolute(
            "q1",
            a,
            Se3::identity(),
            Vector3::x(),
            BodyInertia::solid_cylinder_z(p.m1, p.l1 / 5.0, p.l1),
        )
        .unwrap();
    let link2 = b
        .add_revolute(
            "q2",
            link1,
            Se3::translation(Vector3::new(0.0, 0.0, p.l1)),
            Vector3::x(),
            BodyInertia::solid_cylinder_z(p.m2, p.l2 / 5.0, p.l2),
        )
        .unwrap();
    b.add_fixed(
        "tip",
        link2,
        Se3::translation(Vector3::new(0.0, 0.0, p.l2)),
        BodyInertia::point_mass(p.me, Vector3::zeros()),
    )
    .unwrap()
}

/// Fixed-base version of the arm (mounted at the world origin).
pub fn arm_model(p: &ShipArm) -> Model {
    let mut b = ModelBuilder::new();
    add_arm(&mut b, WORLD, Se3::identity(), p);
    b.build()
}

/// Adds the ship: surge x along w1, heave z along w3, roll about w2 (the ship body, mass and
/// moment J_ship about w2; J about the other axes set to J_ship as well). Returns the ship body.
pub fn add_ship(b: &mut ModelBuilder, p: &ShipArm) -> BodyId {
    let x = b
        .add_prismatic(
            "x_b",
            WORLD,
            Se3::identity(),
            Vector3::x(),
            BodyInertia::zero(),
        )
        .unwrap();
    let z = b
        .add_prismatic("z_b", x, Se3::identity(), Vector3::z(), BodyInertia::zero())
        .unwrap();
    b.add_revolute(
        "phi_b",
        z,
        Se3::identity(),
        Vector3::y(),
        BodyInertia::new(
            p.m_ship,
            Vector3::zeros(),
            Matrix3::from_diagonal(&Vector3::new(p.j_ship, p.j_ship, p.j_ship)),
        ),
    )
    .unwrap()
}

/// The 6-DOF ship + arm model: coordinates [x_b, z_b, φ_b, q3, q1, q2].
pub fn ship_arm_model(p: &ShipArm) -> Model {
    let mut b = ModelBuilder::new();
    let ship = add_ship(&mut b, p);
    add_arm(
        &mut b,
        ship,
        Se3::translation(Vector3::new(p.d_a, 0.0, 0.0)),
        p,
    );
    b.build()
}

/// A branched tree with random axes, placements and inertias: a trunk joint, two branches
/// (revolute and prismatic joints), a fixed body with mass, gravity in a random direction.
pub fn branched_tree(seed: u64) -> Model {
    let mut r = Rng::new(seed);
    let g = r.vector3(-1.0, 1.0).normalize() * 9.81;
    let mut b = ModelBuilder::new().gravity(g);
    let place = |r: &mut Rng| {
        Se3::from_xyz_rpy(
            [
                r.uniform(-0.5, 0.5),
                r.uniform(-0.5, 0.5),
                r.uniform(-0.5, 0.5),
            ],
            [
                r.uniform(-3.0, 3.0),
                r.uniform(-1.5, 1.5),
                r.uniform(-3.0, 3.0),
            ],
        )
    };
    let p0 = place(&mut r);
    let (a0, i0) = (r.vector3(-1.0, 1.0), r.inertia());
    let trunk = b.add_revolute("trunk", WORLD, p0, a0, i0).unwrap();
    let mut parent = trunk;
    for k in 0..3 {
        let (p, a, i) = (place(&mut r), r.vector3(-1.0, 1.0), r.inertia());
        parent = if k == 1 {
            b.add_prismatic(&format!("left{k}"), parent, p, a, i)
                .unwrap()
        } else {
            b.add_revolute(&format!("left{k}"), parent, p, a, i)
                .unwrap()
        };
    }
    let (p, i) = (place(&mut r), r.inertia());
    let fixed = b.add_fixed("left_tool", parent, p, i).unwrap();
    let (p, a, i) = (place(&mut r), r.vector3(-1.0, 1.0), r.inertia());
    b.add_revolute("left_after_fixed", fixed, p, a, i).unwrap();
    parent = trunk;
    for k in 0..2 {
        let (p, a, i) = (place(&mut r), r.vector3(-1.0, 1.0), r.inertia());
        parent = if k == 0 {
            b.add_prismatic(&format!("right{k}"), parent, p, a, i)
                .unwrap()
        } else {
            b.add_revolute(&format!("right{k}"), parent, p, a, i)
                .unwrap()
        };
    }
    b.build()
}

/// Largest absolute entry difference, relative to max(1, largest |entry| of `b`).
pub fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// Central difference with one Richardson step: (4 D(h/2) − D(h)) / 3, error O(h⁴).
pub fn richardson(f: &mut dyn FnMut(f64) -> f64, h: f64) -> f64 {
    let d = |f: &mut dyn FnMut(f64) -> f64, h: f64| (f(h) - f(-h)) / (2.0 * h);
    let dh = d(f, h);
    let dh2 = d(f, h / 2.0);
    (4.0 * dh2 - dh) / 3.0
}

/// One classical fixed-step RK4 step of x' = f(x) (autonomous or with t captured in f).
pub fn rk4_step(f: &mut impl FnMut(f64, &[f64], &mut [f64]), t: f64, x: &mut [f64], h: f64) {
    let n = x.len();
    let (mut k1, mut k2, mut k3, mut k4) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut y = vec![0.0; n];
    f(t, x, &mut k1);
    for i in 0..n {
        y[i] = x[i] + 0.5 * h * k1[i];
    }
    f(t + 0.5 * h, &y, &mut k2);
    for i in 0..n {
        y[i] = x[i] + 0.5 * h * k2[i];
    }
    f(t + 0.5 * h, &y, &mut k3);
    for i in 0..n {
        y[i] = x[i] + h * k3[i];
    }
    f(t + h, &y, &mut k4);
    for i in 0..n {
        x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

/// A rover-like platform with an arm (the structure of SPEC 2.2): x_v, y_v (prismatic along
/// w1, w2), heading φ_h about w3, pitch φ_p about the heading frame's second axis (the platform
/// body), then q1 about a2 at L_BA along a1 and q2 about link 1's second axis at L1.
/// Coordinates [x_v, y_v, phi_h, phi_p, q1, q2].
pub fn rover_model() -> Model {
    let mut b = ModelBuilder::new();
    let x = b
        .add_prismatic(
            "x_v",
            WORLD,
            Se3::identity(),
            Vector3::x(),
            BodyInertia::zero(),
        )
        .unwrap();
    let y = b
        .add_prismatic("y_v", x, Se3::identity(), Vector3::y(), BodyInertia::zero())
        .unwrap();
    let h = b
        .add_revolute(
            "phi_h",
            y,
            Se3::identity(),
            Vector3::z(),
            BodyInertia::zero(),
        )
        .unwrap();
    let platform = b
        .add_revolute(
            "phi_p",
            h,
            Se3::identity(),
            Vector3::y(),
            BodyInertia::new(
                20.0,
                Vector3::zeros(),
                Matrix3::from_diagonal(&Vector3::new(0.75, 1.75, 2.5)),
            ),
        )
        .unwrap();
    let l1 = b
        .add_revolute(
            "q1",
            platform,
            Se3::translation(Vector3::new(0.1, 0.0, 0.0)),
            Vector3::y(),
            BodyInertia::solid_cylinder_z(6.0, 0.05, 0.25),
        )
        .unwrap();
    b.add_revolute(
        "q2",
        l1,
        Se3::translation(Vector3::new(0.0, 0.0, 0.25)),
        Vector3::y(),
        BodyInertia::solid_cylinder_z(5.0, 0.04, 0.2)
            .combined(&BodyInertia::point_mass(5.0, Vector3::new(0.0, 0.0, 0.2))),
    )
    .unwrap();
    b.build()
}

/// No side slip of the rover: ẋ_v = s cos φ_h, ẏ_v = s sin φ_h; v = [s, φ̇_h, φ̇_p, q̇1, q̇2]
/// ((2.98) with the remaining coordinates passed through).
pub struct NoSideSlip;

impl lacs_multibody::VelocityMap for NoSideSlip {
    fn num_velocities(&self) -> usize {
        5
    }
    fn s_matrix(&self, q: &[f64], s: &mut nalgebra::DMatrix<f64>) {
        s.fill(0.0);
        s[(0, 0)] = q[2].cos();
        s[(1, 0)] = q[2].sin();
        for k in 1..5 {
            s[(k + 1, k)] = 1.0;
        }
    }
    fn s_dot_v(&self, q: &[f64], v: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        // d/dt (cos φ_h) s = −sin φ_h φ̇_h s, d/dt (sin φ_h) s = cos φ_h φ̇_h s.
        out[0] = -q[2].sin() * v[1] * v[0];
        out[1] = q[2].cos() * v[1] * v[0];
    }
}
