//! `model = "urdf"`: an arm read from a URDF file (relative to the scenario file), mounted on a
//! fixed base, the Sec 2.5.1 ship (`[plant.ship]`, mount offset `d_a`) or the Sec 2.6 rover
//! platform (`[plant.rover]`).

use super::common::{checked, gravity, gravity_param};
use super::params::{Param, ParamValue};
use super::robots::{RawPlatform, platform, platform_params};
use super::ship::{RawShip, ship, ship_params};
use super::{PlantInput, PlantModel, PlantSpec};
use crate::ctx::Ctx;
use crate::error::ScenarioError;
use lacs_plants::Plant;
use lacs_plants::error::PlantError;
use lacs_plants::rover::RoverPlatform;
use lacs_plants::ship_arm::ShipParams;
use lacs_plants::urdf_arm::{Platform, UrdfArm};
use serde::Deserialize;
use std::any::Any;
use std::path::PathBuf;
use toml::Spanned;

/// The `[plant]` keys of `urdf`.
pub(super) const KEYS: &[&str] = &["urdf", "platform", "g", "d_a", "ship", "rover"];

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawUrdf {
    urdf: Option<Spanned<String>>,
    platform: Option<Spanned<String>>,
    g: Option<Spanned<f64>>,
    d_a: Option<Spanned<f64>>,
    ship: Option<Spanned<RawShip>>,
    rover: Option<Spanned<RawPlatform>>,
}

/// A URDF arm on its platform.
#[derive(Debug, Clone)]
pub struct UrdfModel {
    /// The URDF file.
    pub path: PathBuf,
    /// The platform with its parameters.
    pub platform: Platform,
    /// Gravity g (m/s²).
    pub g: f64,
}

impl PlantModel for UrdfModel {
    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(UrdfArm::from_file(
            &self.path,
            &self.platform,
            self.g,
        )?))
    }
    fn parameters(&self) -> Vec<Param> {
        let text = |key: &str, v: String, doc| Param::new(key, ParamValue::Text(v), "", doc);
        let mut p = vec![
            text("urdf", self.path.display().to_string(), "the URDF file"),
            gravity_param(self.g),
        ];
        match &self.platform {
            Platform::Fixed => p.push(text(
                "platform",
                "fixed".into(),
                "`fixed`, `ship` or `rover`",
            )),
            Platform::Ship { ship, d_a } => {
                p.push(text(
                    "platform",
                    "ship".into(),
                    "`fixed`, `ship` or `rover`",
                ));
                p.push(Param::number(
                    "d_a",
                    *d_a,
                    "m",
                    "mount offset d_A from the ship's centre of mass along b1",
                ));
                p.extend(ship_params(ship));
            }
            Platform::Rover(r) => {
                p.push(text(
                    "platform",
                    "rover".into(),
                    "`fixed`, `ship` or `rover`",
                ));
                p.extend(platform_params(r));
            }
        }
        p
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

pub(super) fn read(input: &PlantInput) -> Result<PlantSpec, ScenarioError> {
    let raw: RawUrdf = input.typed()?;
    let cx: &Ctx = input.cx;
    let path = raw.urdf.as_ref().ok_or_else(|| {
        cx.err(
            input.model_span.clone(),
            "plant.urdf",
            "`model = \"urdf\"` needs `urdf = \"path/to/arm.urdf\"`",
        )
    })?;
    // relative to the scenario file
    let base = std::path::Path::new(cx.source)
        .parent()
        .unwrap_or(std::path::Path::new(""));
    let resolved = base.join(path.get_ref());
    let name = raw
        .platform
        .as_ref()
        .map_or("fixed".to_string(), |s| s.get_ref().clone());
    let refuse = |key: &str, span: std::ops::Range<usize>| {
        Err(cx.err(
            span,
            key,
            format!(
                "applies to `platform = \"{}\"` only, not `{name}`",
                key.rsplit('.').next().unwrap_or(key)
            ),
        ))
    };
    if let (Some(s), false) = (&raw.ship, name == "ship") {
        return refuse("plant.ship", s.span());
    }
    if let (Some(s), false) = (&raw.d_a, name == "ship") {
        return Err(cx.err(
            s.span(),
            "plant.d_a",
            format!("applies to `platform = \"ship\"` only, not `{name}`"),
        ));
    }
    if let (Some(s), false) = (&raw.rover, name == "rover") {
        return refuse("plant.rover", s.span());
    }
    let platform = match name.as_str() {
        "fixed" => Platform::Fixed,
        "ship" => Platform::Ship {
            ship: ship(cx, raw.ship.as_ref(), ShipParams::sec_2_5())?,
            d_a: cx.opt(&raw.d_a, "plant.d_a", 3.0, Ctx::finite)?,
        },
        "rover" => Platform::Rover(platform(cx, raw.rover.as_ref(), RoverPlatform::sec_2_6())?),
        other => {
            let span = raw
                .platform
                .as_ref()
                .map_or(input.model_span.clone(), |s| s.span());
            return Err(cx.err(
                span,
                "plant.platform",
                format!("must be `fixed`, `ship` or `rover`, got `{other}`"),
            ));
        }
    };
    let model = UrdfModel {
        path: resolved,
        platform,
        g: gravity(cx, &raw.g)?,
    };
    if let Err(e) = model.build() {
        return Err(cx.err(path.span(), "plant.urdf", e.to_string()));
    }
    checked(input, model)
}
