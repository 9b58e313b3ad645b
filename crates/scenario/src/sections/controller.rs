//! `[controller]`: the adaptive tuning both file kinds share (Γ, A_m, the filter, λ, θ_b, σ_b,
//! ε — [`common`]), then what only single-robot files take (the variant, A_sp, the K_d y_d term,
//! initial estimates and the controller chosen by `kind` from [`crate::controllers`] —
//! [`robot`]); network files refuse
//! those keys ([`network`]).

use super::refuse;
use crate::Kind;
use crate::controllers::{self, ControllerInput};
use crate::ctx::Ctx;
use crate::error::ScenarioError;
use crate::scenario::{ControllerKind, ControllerSpec, FilterSpec};
use crate::schema::RawController;
use lacs_control::adaptive::Variant;
use lacs_control::filter::LowPassFilter;
use lacs_control::lyapunov::is_hurwitz;
use lacs_network::Tuning;
use lacs_plants::Measurement;
use nalgebra::DMatrix;
use std::ops::Range;
use toml::Spanned;
use toml::de::DeValue;

/// The adaptive tuning common to both kinds, validated.
pub(crate) struct Common {
    /// Γ.
    pub gamma: f64,
    /// A_m (Hurwitz).
    pub a_m: DMatrix<f64>,
    /// θ_b.
    pub theta_b: f64,
    /// σ_b.
    pub sigma_b: f64,
    /// ε, below θ_b and σ_b.
    pub eps: f64,
    /// The filter of every channel.
    pub filter: FilterSpec,
    /// λ per channel (> 0).
    pub lambda: Vec<f64>,
}

/// What the common part defaults to in a file of one kind.
pub(crate) struct Defaults<'a> {
    /// The plant model (for the message when A_m has no default).
    pub model: &'a str,
    /// A_m when the file gives none (`None`: the file must give it).
    pub a_m: Option<DMatrix<f64>>,
    /// k (rad/s) of the first-order filter when the file gives neither it nor `filter`.
    pub bandwidth_rad_s: f64,
    /// λ of every channel when the file gives none.
    pub lambda: f64,
}

/// Validates the keys both kinds share, for `n` channels.
pub(crate) fn common(
    cx: &Ctx,
    c: &RawController,
    c_span: &Range<usize>,
    n: usize,
    d: Defaults,
) -> Result<Common, ScenarioError> {
    let gamma = cx.opt(&c.gamma, "controller.gamma", 1e5, Ctx::positive)?;
    let a_m = match (&c.a_m, d.a_m) {
        (Some(a), _) => cx.matrix(a, "controller.a_m", n)?,
        (None, Some(a_m)) => a_m,
        (None, None) => {
            return Err(cx.err(
                c_span.clone(),
                "controller.a_m",
                format!("model `{}` has no default A_m: give `a_m`", d.model),
            ));
        }
    };
    if !is_hurwitz(&a_m) {
        let span = c.a_m.as_ref().map_or(c_span.clone(), |a| a.span());
        return Err(cx.err(
            span,
            "controller.a_m",
            "A_m must be Hurwitz (all eigenvalues in the open left half-plane)",
        ));
    }
    let theta_b = cx.opt(&c.theta_b, "controller.theta_b", 100.0, Ctx::positive)?;
    let sigma_b = cx.opt(&c.sigma_b, "controller.sigma_b", 100.0, Ctx::positive)?;
    let eps = cx.opt(&c.eps, "controller.eps", 0.1, Ctx::positive)?;
    if eps >= theta_b.min(sigma_b) {
        return Err(eps_conflict(cx, c, c_span, [eps, theta_b, sigma_b]));
    }
    let filter = match &c.filter {
        Some(f) => {
            let fr = f.get_ref();
            let num = cx.vector(&fr.num, "controller.filter.num", fr.num.get_ref().len())?;
            let den = cx.vector(&fr.den, "controller.filter.den", fr.den.get_ref().len())?;
            if let Err(e) = LowPassFilter::from_transfer_function(&num, &den) {
                return Err(cx.err(f.span(), "controller.filter", e.to_string()));
            }
            FilterSpec::TransferFunction { num, den }
        }
        None => FilterSpec::FirstOrder {
            bandwidth: cx.opt(
                &c.bandwidth_rad_s,
                "controller.bandwidth_rad_s",
                d.bandwidth_rad_s,
                Ctx::positive,
            )?,
        },
    };
    let lambda = match &c.lambda {
        None => vec![d.lambda; n],
        Some(v) => {
            let vals = cx.per_channel(v, "controller.lambda", n)?;
            if let Some(bad) = vals.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
                return Err(cx.err(
                    v.span(),
                    "controller.lambda",
                    format!("entries must be finite and > 0, got {bad}"),
                ));
            }
            vals
        }
    };
    Ok(Common {
        gamma,
        a_m,
        theta_b,
        sigma_b,
        eps,
        filter,
        lambda,
    })
}

/// What the single-robot controller needs to know of its plant.
pub(crate) struct RobotPlant<'a> {
    /// The model's name.
    pub model: &'a str,
    /// Its default A_m, if it has one.
    pub default_a_m: Option<DMatrix<f64>>,
    /// How it is measured (its channels).
    pub measurement: &'a Measurement,
    /// Number of control inputs.
    pub inputs: usize,
}

/// `[controller]` of a single-robot file.
pub(crate) fn robot<'t>(
    cx: &Ctx<'t>,
    raw: Option<&Spanned<RawController>>,
    plant: &RobotPlant,
    tables: Vec<(String, Range<usize>, Spanned<DeValue<'t>>)>,
) -> Result<ControllerSpec, ScenarioError> {
    let default_ctrl = RawController::default();
    let (c, c_span) = match raw {
        Some(c) => (c.get_ref(), c.span()),
        None => (&default_ctrl, 0..0),
    };
    let n = plant.measurement.r_dim();
    let m = plant.inputs;
    let lagrangian = matches!(plant.measurement, Measurement::Lagrangian { .. });
    let variant = match &c.variant {
        None => Variant::Filtered,
        Some(s) => match s.get_ref().as_str() {
            "filtered" => Variant::Filtered,
            "model-reference" => Variant::ModelReference,
            other => {
                return Err(cx.err(
                    s.span(),
                    "controller.variant",
                    format!("must be `filtered` or `model-reference`, got `{other}`"),
                ));
            }
        },
    };
    let Common {
        gamma,
        a_m,
        theta_b,
        sigma_b,
        eps,
        filter,
        lambda,
    } = common(
        cx,
        c,
        &c_span,
        n,
        Defaults {
            model: plant.model,
            a_m: plant.default_a_m.clone(),
            bandwidth_rad_s: 10.0,
            lambda: 2.0,
        },
    )?;
    let a_sp = match &c.a_sp {
        Some(a) => {
            let mat = cx.matrix(a, "controller.a_sp", n)?;
            if !is_hurwitz(&mat) {
                return Err(cx.err(
                    a.span(),
                    "controller.a_sp",
                    "A_sp must be Hurwitz (all eigenvalues in the open left half-plane)",
                ));
            }
            Some(mat)
        }
        None => None,
    };
    let reference_gain = match &c.reference_gain {
        Some(b) if *b.get_ref() && lagrangian => {
            return Err(cx.err(
                b.span(),
                "controller.reference_gain",
                "the K_d y_d term applies to Chapter 4 plants only",
            ));
        }
        Some(b) => *b.get_ref(),
        None => !lagrangian,
    };
    if let (Some(l), false) = (&c.lambda, lagrangian) {
        return Err(cx.err(
            l.span(),
            "controller.lambda",
            "λ applies to Lagrangian plants only",
        ));
    }
    let theta0 = match &c.theta0 {
        Some(v) => cx.vector(v, "controller.theta0", m)?,
        None => vec![0.0; m],
    };
    let sigma0 = match &c.sigma0 {
        Some(v) => cx.vector(v, "controller.sigma0", m)?,
        None => vec![0.0; m],
    };
    for (v, b, key, raw_v) in [
        (&theta0, theta_b, "controller.theta0", &c.theta0),
        (&sigma0, sigma_b, "controller.sigma0", &c.sigma0),
    ] {
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm > b {
            let span = raw_v.as_ref().map_or(c_span.clone(), |s| s.span());
            return Err(cx.err(
                span,
                key,
                format!("initial estimate has norm {norm}, above its bound {b}"),
            ));
        }
    }
    let kind = controller_kind(cx, c, &c_span, tables, plant.measurement, &a_m, &lambda)?;
    Ok(ControllerSpec {
        kind,
        variant,
        gamma,
        a_m,
        a_sp,
        theta_b,
        sigma_b,
        eps,
        filter,
        lambda,
        reference_gain,
        theta0,
        sigma0,
    })
}

/// `[controller]` of a network file: the common tuning of every robot's adaptive controller
/// (n joints each, A_m default −diag(15, 20, 10), k default 20 rad/s, one λ default 1).
pub(crate) fn network(
    cx: &Ctx,
    raw: Option<&Spanned<RawController>>,
    n: usize,
) -> Result<Tuning, ScenarioError> {
    let default_ctrl = RawController::default();
    let (c, c_span) = match raw {
        Some(c) => (c.get_ref(), c.span()),
        None => (&default_ctrl, 0..0),
    };
    refuse(
        cx,
        Kind::Network,
        &[
            (c.kind.as_ref().map(Spanned::span), "controller.kind"),
            (c.variant.as_ref().map(Spanned::span), "controller.variant"),
            (c.a_sp.as_ref().map(Spanned::span), "controller.a_sp"),
            (c.filter.as_ref().map(Spanned::span), "controller.filter"),
            (
                c.reference_gain.as_ref().map(Spanned::span),
                "controller.reference_gain",
            ),
            (c.theta0.as_ref().map(Spanned::span), "controller.theta0"),
            (c.sigma0.as_ref().map(Spanned::span), "controller.sigma0"),
        ],
    )?;
    let default_a_m = [-15.0, -20.0, -10.0];
    let common = common(
        cx,
        c,
        &c_span,
        n,
        Defaults {
            model: "",
            a_m: (n == default_a_m.len()).then(|| {
                DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&default_a_m))
            }),
            bandwidth_rad_s: 20.0,
            lambda: 1.0,
        },
    )?;
    let lambda = common.lambda[0];
    if let Some(l) = &c.lambda
        && common.lambda.iter().any(|&x| x != lambda)
    {
        return Err(cx.err(
            l.span(),
            "controller.lambda",
            "network controllers use one λ for every joint",
        ));
    }
    let FilterSpec::FirstOrder { bandwidth } = common.filter else {
        unreachable!("network files refuse `controller.filter`")
    };
    Ok(Tuning {
        gamma: common.gamma,
        a_m: (0..n)
            .map(|i| (0..n).map(|j| common.a_m[(i, j)]).collect())
            .collect(),
        bandwidth_rad_s: bandwidth,
        lambda,
        theta_b: common.theta_b,
        sigma_b: common.sigma_b,
        eps: common.eps,
    })
}

/// `[controller] kind`: the catalog's controller of that name, reading its own table; a table
/// of another controller is refused.
fn controller_kind<'t>(
    cx: &Ctx<'t>,
    c: &RawController,
    c_span: &Range<usize>,
    tables: Vec<(String, Range<usize>, Spanned<DeValue<'t>>)>,
    measurement: &Measurement,
    a_m: &DMatrix<f64>,
    lambda: &[f64],
) -> Result<ControllerKind, ScenarioError> {
    let name = c.kind.as_ref().map_or("adaptive", |s| s.get_ref().as_str());
    let kind_span = c.kind.as_ref().map_or(c_span.clone(), |s| s.span());
    let Some(entry) = controllers::find(name) else {
        let known: Vec<&str> = controllers::CONTROLLERS.iter().map(|e| e.kind).collect();
        return Err(cx.err(
            kind_span,
            "controller.kind",
            format!("unknown controller `{name}`; known: {}", known.join(", ")),
        ));
    };
    let mut own = None;
    for (table, span, value) in tables {
        if table == entry.kind {
            own = Some(value);
        } else {
            return Err(cx.err(
                span,
                &format!("controller.{table}"),
                format!("applies to `kind = \"{table}\"` only, not `{name}`"),
            ));
        }
    }
    (entry.read)(&ControllerInput {
        cx,
        kind: entry.kind,
        kind_span,
        table: own,
        measurement,
        a_m,
        lambda,
    })
}

/// The error for ε ≥ min(θ_b, σ_b) (the projection band must lie inside the bound), at the
/// key that is most likely wrong: of those the file writes, the one farthest (in decades) from
/// its default ε = 0.1, θ_b = σ_b = 100.
fn eps_conflict(
    cx: &Ctx,
    c: &RawController,
    c_span: &Range<usize>,
    [eps, theta_b, sigma_b]: [f64; 3],
) -> ScenarioError {
    let (bound_key, bound_name, bound, bound_raw) = if theta_b <= sigma_b {
        ("controller.theta_b", "θ_b", theta_b, &c.theta_b)
    } else {
        ("controller.sigma_b", "σ_b", sigma_b, &c.sigma_b)
    };
    let decades = |x: f64, default: f64| (x / default).log10().abs();
    let blame_bound = match (&c.eps, bound_raw) {
        (_, None) => false,
        (None, Some(_)) => true,
        (Some(_), Some(_)) => decades(bound, 100.0) > decades(eps, 0.1),
    };
    if blame_bound {
        let span = bound_raw.as_ref().map_or(c_span.clone(), |s| s.span());
        cx.err(
            span,
            bound_key,
            format!(
                "{bound_name} = {bound:?} must exceed the projection tolerance ε = {eps:?} (`controller.eps`)"
            ),
        )
    } else {
        let span = c.eps.as_ref().map_or(c_span.clone(), |s| s.span());
        cx.err(
            span,
            "controller.eps",
            format!("ε = {eps:?} must be smaller than {bound_name} = {bound:?} (`{bound_key}`)"),
        )
    }
}
