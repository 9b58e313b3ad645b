//! `rover` (Sec 2.6: `[plant.arm]` and the suspended platform `[plant.rover]`) and `fixed-arm`
//! (Sec 3.1: `[plant.arm]`).

use super::common::{RawSine, checked, gravity, gravity_param, link_radius, sines, sines_value};
use super::params::{Param, ParamValue};
use super::ship::LINK_RADIUS;
use super::{PlantInput, PlantModel, PlantSpec};
use crate::ctx::Ctx;
use crate::error::ScenarioError;
use lacs_plants::Plant;
use lacs_plants::error::PlantError;
use lacs_plants::fixed_arm::{FixedArm, FixedArmParams};
use lacs_plants::rover::{Rover, RoverArmParams, RoverParams, RoverPlatform};
use serde::Deserialize;
use std::any::Any;
use toml::Spanned;

/// The `[plant]` keys of `rover`.
pub(super) const ROVER_KEYS: &[&str] = &["g", "arm", "rover"];
/// The `[plant]` keys of `fixed-arm` (`g` lives in `[plant.arm]` with the geometry).
pub(super) const FIXED_ARM_KEYS: &[&str] = &["g", "arm"];

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRoverArm {
    l1: Option<Spanned<f64>>,
    l2: Option<Spanned<f64>>,
    m1: Option<Spanned<f64>>,
    m2: Option<Spanned<f64>>,
    m_e: Option<Spanned<f64>>,
    r1: Option<Spanned<f64>>,
    r2: Option<Spanned<f64>>,
}

/// `[plant.rover]`: the platform, its suspension and wheels.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawPlatform {
    mass: Option<Spanned<f64>>,
    inertia: Option<Spanned<Vec<f64>>>,
    l_ba: Option<Spanned<f64>>,
    k_p: Option<Spanned<f64>>,
    c_p: Option<Spanned<f64>>,
    pitch_disturbance: Option<Spanned<Vec<Spanned<RawSine>>>>,
    wheel_radius: Option<Spanned<f64>>,
    width: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRover {
    g: Option<Spanned<f64>>,
    arm: Option<Spanned<RawRoverArm>>,
    rover: Option<Spanned<RawPlatform>>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFixedArmTable {
    l1: Option<Spanned<f64>>,
    l2: Option<Spanned<f64>>,
    l3: Option<Spanned<f64>>,
    m1: Option<Spanned<f64>>,
    m2: Option<Spanned<f64>>,
    m3: Option<Spanned<f64>>,
    m_e: Option<Spanned<f64>>,
    r1: Option<Spanned<f64>>,
    r2: Option<Spanned<f64>>,
    r3: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFixedArm {
    g: Option<Spanned<f64>>,
    arm: Option<Spanned<RawFixedArmTable>>,
}

/// `[plant.rover]` over the default platform.
pub(crate) fn platform(
    cx: &Ctx,
    raw: Option<&Spanned<RawPlatform>>,
    d: RoverPlatform,
) -> Result<RoverPlatform, ScenarioError> {
    let Some(raw) = raw else { return Ok(d) };
    let r = raw.get_ref();
    let k = |f: &str| format!("plant.rover.{f}");
    let inertia = match &r.inertia {
        None => d.inertia,
        Some(v) => {
            let v = cx.vector(v, &k("inertia"), 3)?;
            [v[0], v[1], v[2]]
        }
    };
    let pitch_disturbance = sines(
        cx,
        &r.pitch_disturbance,
        &k("pitch_disturbance"),
        &d.pitch_disturbance,
    )?;
    Ok(RoverPlatform {
        mass: cx.opt(&r.mass, &k("mass"), d.mass, Ctx::non_negative)?,
        inertia,
        l_ba: cx.opt(&r.l_ba, &k("l_ba"), d.l_ba, Ctx::finite)?,
        k_p: cx.opt(&r.k_p, &k("k_p"), d.k_p, Ctx::non_negative)?,
        c_p: cx.opt(&r.c_p, &k("c_p"), d.c_p, Ctx::non_negative)?,
        pitch_disturbance,
        wheel_radius: cx.opt(
            &r.wheel_radius,
            &k("wheel_radius"),
            d.wheel_radius,
            Ctx::positive,
        )?,
        width: cx.opt(&r.width, &k("width"), d.width, Ctx::positive)?,
    })
}

/// The parameters of a rover platform under `rover`.
pub(crate) fn platform_params(p: &RoverPlatform) -> Vec<Param> {
    let dist = sines_value(&p.pitch_disturbance);
    vec![
        Param::number("rover.mass", p.mass, "kg", "platform mass m_p"),
        Param::new(
            "rover.inertia",
            ParamValue::Numbers(p.inertia.to_vec()),
            "kg m²",
            "platform moments of inertia about a1, a2, a3",
        ),
        Param::number(
            "rover.l_ba",
            p.l_ba,
            "m",
            "joint A offset L_BA from the platform's centre of mass along a1",
        ),
        Param::number(
            "rover.k_p",
            p.k_p,
            "N m/rad",
            "pitch suspension stiffness K_p",
        ),
        Param::number(
            "rover.c_p",
            p.c_p,
            "N m s/rad",
            "pitch suspension damping C_p",
        ),
        Param::new(
            "rover.pitch_disturbance",
            dist,
            "N m",
            "terrain pitch torque D_uu(t) = Σ a sin(ω t + φ)",
        ),
        Param::number(
            "rover.wheel_radius",
            p.wheel_radius,
            "m",
            "driving-wheel radius r_w (2.96)",
        ),
        Param::number(
            "rover.width",
            p.width,
            "m",
            "platform width b between the driving wheels (2.96)",
        ),
    ]
}

/// `rover` with its parameters.
#[derive(Debug, Clone)]
pub struct RoverModel(pub RoverParams);

impl PlantModel for RoverModel {
    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(Rover::new(self.0.clone())?))
    }
    fn parameters(&self) -> Vec<Param> {
        let a = &self.0.arm;
        let mut p = vec![
            gravity_param(self.0.g),
            Param::number("arm.l1", a.l1, "m", "link 1 length L1"),
            Param::number("arm.l2", a.l2, "m", "link 2 length L2"),
            Param::number("arm.r1", a.r1, "m", LINK_RADIUS),
            Param::number("arm.r2", a.r2, "m", "link 2 radius (default L2/5)"),
            Param::number("arm.m1", a.m1, "kg", "link 1 mass m1"),
            Param::number("arm.m2", a.m2, "kg", "link 2 mass m2"),
            Param::number("arm.m_e", a.m_e, "kg", "payload mass m_e"),
        ];
        p.extend(platform_params(&self.0.platform));
        p
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// `fixed-arm` with its parameters.
#[derive(Debug, Clone)]
pub struct FixedArmModel(pub FixedArmParams);

impl PlantModel for FixedArmModel {
    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(FixedArm::new(self.0)?))
    }
    fn parameters(&self) -> Vec<Param> {
        let a = &self.0;
        vec![
            gravity_param(a.g),
            Param::number("arm.l1", a.l1, "m", "link 1 (shoulder to elbow) length L1"),
            Param::number("arm.l2", a.l2, "m", "link 2 (elbow to wrist) length L2"),
            Param::number("arm.l3", a.l3, "m", "link 3 (wrist/tool) length L3"),
            Param::number("arm.m1", a.m1, "kg", "link 1 mass m1"),
            Param::number("arm.m2", a.m2, "kg", "link 2 mass m2"),
            Param::number("arm.m3", a.m3, "kg", "link 3 mass m3"),
            Param::number("arm.m_e", a.m_e, "kg", "payload mass m_e"),
            Param::number("arm.r1", a.radii[0], "m", LINK_RADIUS),
            Param::number("arm.r2", a.radii[1], "m", "link 2 radius (default L2/5)"),
            Param::number("arm.r3", a.radii[2], "m", "link 3 radius (default L3/5)"),
        ]
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

pub(super) fn read_rover(input: &PlantInput) -> Result<PlantSpec, ScenarioError> {
    let raw: RawRover = input.typed()?;
    let cx = input.cx;
    let d = RoverParams::sec_2_6();
    let arm = match &raw.arm {
        None => d.arm,
        Some(a) => {
            let r = a.get_ref();
            let k = |f: &str| format!("plant.arm.{f}");
            let l1 = cx.opt(&r.l1, &k("l1"), d.arm.l1, Ctx::positive)?;
            let l2 = cx.opt(&r.l2, &k("l2"), d.arm.l2, Ctx::positive)?;
            RoverArmParams {
                l1,
                l2,
                m1: cx.opt(&r.m1, &k("m1"), d.arm.m1, Ctx::non_negative)?,
                m2: cx.opt(&r.m2, &k("m2"), d.arm.m2, Ctx::non_negative)?,
                m_e: cx.opt(&r.m_e, &k("m_e"), d.arm.m_e, Ctx::non_negative)?,
                r1: link_radius(cx, &r.r1, &k("r1"), (l1, d.arm.l1, d.arm.r1))?,
                r2: link_radius(cx, &r.r2, &k("r2"), (l2, d.arm.l2, d.arm.r2))?,
            }
        }
    };
    let params = RoverParams {
        arm,
        platform: platform(cx, raw.rover.as_ref(), d.platform)?,
        g: gravity(cx, &raw.g)?,
    };
    checked(input, RoverModel(params))
}

pub(super) fn read_fixed_arm(input: &PlantInput) -> Result<PlantSpec, ScenarioError> {
    let raw: RawFixedArm = input.typed()?;
    let cx = input.cx;
    let d = FixedArmParams::sec_3_1();
    let mut p = FixedArmParams {
        g: gravity(cx, &raw.g)?,
        ..d
    };
    if let Some(a) = &raw.arm {
        let r = a.get_ref();
        let k = |f: &str| format!("plant.arm.{f}");
        p.l1 = cx.opt(&r.l1, &k("l1"), d.l1, Ctx::positive)?;
        p.l2 = cx.opt(&r.l2, &k("l2"), d.l2, Ctx::positive)?;
        p.l3 = cx.opt(&r.l3, &k("l3"), d.l3, Ctx::positive)?;
        p.m1 = cx.opt(&r.m1, &k("m1"), d.m1, Ctx::non_negative)?;
        p.m2 = cx.opt(&r.m2, &k("m2"), d.m2, Ctx::non_negative)?;
        p.m3 = cx.opt(&r.m3, &k("m3"), d.m3, Ctx::non_negative)?;
        p.m_e = cx.opt(&r.m_e, &k("m_e"), d.m_e, Ctx::non_negative)?;
        let radius = |v, key: &str, i: usize, l: f64, l0: f64| {
            link_radius(cx, v, &k(key), (l, l0, d.radii[i]))
        };
        p.radii = [
            radius(&r.r1, "r1", 0, p.l1, d.l1)?,
            radius(&r.r2, "r2", 1, p.l2, d.l2)?,
            radius(&r.r3, "r3", 2, p.l3, d.l3)?,
        ];
    }
    checked(input, FixedArmModel(p))
}
