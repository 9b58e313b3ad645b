//! `ship-arm` (Sec 2.5.1) and `ship-4arms` (Sec 6.9, Table 6.1): the `[plant.ship]` table of the
//! hull and the sea, shared by both (and by URDF arms on the ship), and the `[plant.arm]` /
//! `[[plant.arms]]` tables of the 3-DOF arms.

use super::common::{RawSine, checked, gravity, gravity_param, link_radius, sines, sines_value};
use super::params::{Param, ParamValue};
use super::{PlantInput, PlantModel, PlantSpec};
use crate::ctx::Ctx;
use crate::error::ScenarioError;
use lacs_plants::Plant;
use lacs_plants::error::PlantError;
use lacs_plants::ship_arm::{ArmParams, ShipArm, ShipArmParams, ShipParams};
use lacs_plants::ship_arms::{ShipArms, ShipArmsParams};
use serde::Deserialize;
use std::any::Any;
use toml::Spanned;

/// The `[plant]` keys of `ship-arm`.
pub(super) const SHIP_ARM_KEYS: &[&str] = &["g", "arm", "ship"];
/// The `[plant]` keys of `ship-4arms`.
pub(super) const SHIP_ARMS_KEYS: &[&str] = &["g", "arms", "ship"];

/// `[plant.ship]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawShip {
    mass: Option<Spanned<f64>>,
    roll_inertia: Option<Spanned<f64>>,
    k_phi: Option<Spanned<f64>>,
    k_x: Option<Spanned<f64>>,
    k_z: Option<Spanned<f64>>,
    c_phi: Option<Spanned<f64>>,
    c_x: Option<Spanned<f64>>,
    c_z: Option<Spanned<f64>>,
    sea_roll: Option<Spanned<Vec<Spanned<RawSine>>>>,
    sea_surge: Option<Spanned<Vec<Spanned<RawSine>>>>,
    sea_heave: Option<Spanned<Vec<Spanned<RawSine>>>>,
    buoyancy: Option<Spanned<bool>>,
}

/// `[plant.arm]` of a ship arm, one of `[[plant.arms]]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawArm {
    l1: Option<Spanned<f64>>,
    l2: Option<Spanned<f64>>,
    m1: Option<Spanned<f64>>,
    m2: Option<Spanned<f64>>,
    m_e: Option<Spanned<f64>>,
    d_a: Option<Spanned<f64>>,
    r1: Option<Spanned<f64>>,
    r2: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawShipArm {
    g: Option<Spanned<f64>>,
    arm: Option<Spanned<RawArm>>,
    ship: Option<Spanned<RawShip>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawShipArms {
    g: Option<Spanned<f64>>,
    arms: Option<Spanned<Vec<Spanned<RawArm>>>>,
    ship: Option<Spanned<RawShip>>,
}

/// `[plant.ship]` over the given default ship.
pub(crate) fn ship(
    cx: &Ctx,
    raw: Option<&Spanned<RawShip>>,
    default: ShipParams,
) -> Result<ShipParams, ScenarioError> {
    let Some(raw) = raw else { return Ok(default) };
    let r = raw.get_ref();
    let k = |f: &str| format!("plant.ship.{f}");
    Ok(ShipParams {
        mass: cx.opt(&r.mass, &k("mass"), default.mass, Ctx::positive)?,
        roll_inertia: cx.opt(
            &r.roll_inertia,
            &k("roll_inertia"),
            default.roll_inertia,
            Ctx::positive,
        )?,
        k_phi: cx.opt(&r.k_phi, &k("k_phi"), default.k_phi, Ctx::non_negative)?,
        k_x: cx.opt(&r.k_x, &k("k_x"), default.k_x, Ctx::non_negative)?,
        k_z: cx.opt(&r.k_z, &k("k_z"), default.k_z, Ctx::non_negative)?,
        c_phi: cx.opt(&r.c_phi, &k("c_phi"), default.c_phi, Ctx::non_negative)?,
        c_x: cx.opt(&r.c_x, &k("c_x"), default.c_x, Ctx::non_negative)?,
        c_z: cx.opt(&r.c_z, &k("c_z"), default.c_z, Ctx::non_negative)?,
        sea: [
            sines(cx, &r.sea_roll, &k("sea_roll"), &default.sea[0])?,
            sines(cx, &r.sea_surge, &k("sea_surge"), &default.sea[1])?,
            sines(cx, &r.sea_heave, &k("sea_heave"), &default.sea[2])?,
        ],
        buoyancy: r
            .buoyancy
            .as_ref()
            .map_or(default.buoyancy, |b| *b.get_ref()),
    })
}

/// One arm table over the given default arm; `key` is its dotted key.
fn arm(
    cx: &Ctx,
    raw: Option<&RawArm>,
    default: ArmParams,
    key: &str,
) -> Result<ArmParams, ScenarioError> {
    let Some(r) = raw else { return Ok(default) };
    let k = |f: &str| format!("{key}.{f}");
    let l1 = cx.opt(&r.l1, &k("l1"), default.l1, Ctx::positive)?;
    let l2 = cx.opt(&r.l2, &k("l2"), default.l2, Ctx::positive)?;
    Ok(ArmParams {
        r1: link_radius(cx, &r.r1, &k("r1"), (l1, default.l1, default.r1))?,
        r2: link_radius(cx, &r.r2, &k("r2"), (l2, default.l2, default.r2))?,
        l1,
        l2,
        m1: cx.opt(&r.m1, &k("m1"), default.m1, Ctx::non_negative)?,
        m2: cx.opt(&r.m2, &k("m2"), default.m2, Ctx::non_negative)?,
        m_e: cx.opt(&r.m_e, &k("m_e"), default.m_e, Ctx::non_negative)?,
        d_a: cx.opt(&r.d_a, &k("d_a"), default.d_a, Ctx::finite)?,
    })
}

/// The parameters of a ship under `prefix` (`ship`).
pub(crate) fn ship_params(s: &ShipParams) -> Vec<Param> {
    let sea = sines_value;
    vec![
        Param::number("ship.mass", s.mass, "kg", "hull mass m_ship"),
        Param::number(
            "ship.roll_inertia",
            s.roll_inertia,
            "kg m²",
            "hull roll inertia J_ship about w2",
        ),
        Param::number("ship.k_phi", s.k_phi, "N m/rad", "roll stiffness K_φ"),
        Param::number("ship.k_x", s.k_x, "N/m", "surge stiffness K_x"),
        Param::number("ship.k_z", s.k_z, "N/m", "heave stiffness K_z"),
        Param::number("ship.c_phi", s.c_phi, "N m s/rad", "roll damping C_φ"),
        Param::number("ship.c_x", s.c_x, "N s/m", "surge damping C_x"),
        Param::number("ship.c_z", s.c_z, "N s/m", "heave damping C_z"),
        Param::new(
            "ship.sea_roll",
            sea(&s.sea[0]),
            "N m",
            "sea roll moment D_uu,1(t) = Σ a sin(ω t + φ) (2.93)",
        ),
        Param::new(
            "ship.sea_surge",
            sea(&s.sea[1]),
            "N",
            "sea surge force D_uu,2(t)",
        ),
        Param::new(
            "ship.sea_heave",
            sea(&s.sea[2]),
            "N",
            "sea heave force D_uu,3(t) (φ = π/2: a cosine)",
        ),
        Param::new(
            "ship.buoyancy",
            ParamValue::Bool(s.buoyancy),
            "",
            "buoyancy carries the total weight (springs act about the floating equilibrium)",
        ),
    ]
}

/// The meaning of a link radius, shared by the arms of every plant.
pub(crate) const LINK_RADIUS: &str = "link 1 radius: links are homogeneous solid cylinders (default L1/5, the paper's); a changed length scales it unless given";

/// The parameters of an arm under `prefix` (`arm`, `arms[1]`).
fn arm_params(prefix: &str, a: &ArmParams) -> Vec<Param> {
    let k = |f: &str| format!("{prefix}.{f}");
    vec![
        Param::number(k("l1"), a.l1, "m", "link 1 length L1"),
        Param::number(k("l2"), a.l2, "m", "link 2 length L2"),
        Param::number(k("r1"), a.r1, "m", LINK_RADIUS),
        Param::number(k("r2"), a.r2, "m", "link 2 radius (default L2/5)"),
        Param::number(k("m1"), a.m1, "kg", "link 1 mass m1"),
        Param::number(k("m2"), a.m2, "kg", "link 2 mass m2"),
        Param::number(k("m_e"), a.m_e, "kg", "payload mass m_e at the tip"),
        Param::number(
            k("d_a"),
            a.d_a,
            "m",
            "joint A offset d_A from the ship's centre of mass along b1",
        ),
    ]
}

/// `ship-arm` with its parameters.
#[derive(Debug, Clone)]
pub struct ShipArmModel(pub ShipArmParams);

impl PlantModel for ShipArmModel {
    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(ShipArm::new(self.0.clone())?))
    }
    fn parameters(&self) -> Vec<Param> {
        let mut p = vec![gravity_param(self.0.g)];
        p.extend(arm_params("arm", &self.0.arm));
        p.extend(ship_params(&self.0.ship));
        p
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// `ship-4arms` with its parameters.
#[derive(Debug, Clone)]
pub struct ShipArmsModel(pub ShipArmsParams);

impl PlantModel for ShipArmsModel {
    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(ShipArms::new(self.0.clone())?))
    }
    fn parameters(&self) -> Vec<Param> {
        let mut p = vec![gravity_param(self.0.g)];
        for (i, a) in self.0.arms.iter().enumerate() {
            p.extend(arm_params(&format!("arms[{i}]"), a));
        }
        p.extend(ship_params(&self.0.ship));
        p
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

pub(super) fn read_ship_arm(input: &PlantInput) -> Result<PlantSpec, ScenarioError> {
    let raw: RawShipArm = input.typed()?;
    let cx = input.cx;
    let d = ShipArmParams::sec_2_5();
    let params = ShipArmParams {
        arm: arm(
            cx,
            raw.arm.as_ref().map(|a| a.get_ref()),
            d.arm,
            "plant.arm",
        )?,
        ship: ship(cx, raw.ship.as_ref(), d.ship)?,
        g: gravity(cx, &raw.g)?,
    };
    checked(input, ShipArmModel(params))
}

pub(super) fn read_ship_arms(input: &PlantInput) -> Result<PlantSpec, ScenarioError> {
    let raw: RawShipArms = input.typed()?;
    let cx = input.cx;
    let d = ShipArmsParams::table_6_1();
    let arms = match &raw.arms {
        None => d.arms.clone(),
        Some(list) => {
            if list.get_ref().len() != d.arms.len() {
                return Err(cx.err(
                    list.span(),
                    "plant.arms",
                    format!(
                        "give all {} arms of Table 6.1 (each table may leave out values), got {}",
                        d.arms.len(),
                        list.get_ref().len()
                    ),
                ));
            }
            list.get_ref()
                .iter()
                .zip(&d.arms)
                .enumerate()
                .map(|(i, (a, def))| arm(cx, Some(a.get_ref()), *def, &format!("plant.arms[{i}]")))
                .collect::<Result<Vec<_>, _>>()?
        }
    };
    let params = ShipArmsParams {
        arms,
        q0: d.q0,
        ship: ship(cx, raw.ship.as_ref(), d.ship)?,
        g: gravity(cx, &raw.g)?,
    };
    checked(input, ShipArmsModel(params))
}
