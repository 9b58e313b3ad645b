//! What a run leaves behind: the trajectory table and the standard figure of a run.

use lacs_report::csv_out::write_columns;
use lacs_report::{Figure, LineStyle, Panel, ReportError, Series};
use lacs_scenario::Scenario;
use lacs_sim::SimResult;
use lacs_sim::controllers::adaptive::{R_TILDE, SIGMA_HAT, THETA_HAT};

/// `trajectory.csv`: time, outputs and their desired values, controls, r, the controller's
/// signals (r̃ and the estimates θ̂, σ̂ of the adaptive controller), the running maximum and the
/// plant state, one row per output sample. Units: seconds for time; the
/// plant's own units for its states (in their names).
pub fn trajectory_csv(result: &SimResult, plant_names: &[String]) -> Result<String, ReportError> {
    let tr = &result.trajectory;
    let mut header = vec!["t_s".to_string()];
    let mut cols = vec![tr.t.clone()];
    let mut add = |prefix: &str, data: &[Vec<f64>]| {
        for (i, c) in data.iter().enumerate() {
            header.push(format!("{prefix}{}", i + 1));
            cols.push(c.clone());
        }
    };
    add("y", &tr.y);
    add("y_d", &tr.y_d);
    add("u", &tr.u);
    add("r", &tr.r);
    for s in &tr.controller {
        add(s.name, &s.columns);
    }
    header.push("r_max".to_string());
    cols.push(tr.r_max.clone());
    for (name, c) in plant_names.iter().zip(&tr.plant) {
        header.push(format!("x_{name}"));
        cols.push(c.clone());
    }
    write_columns(&header, &cols)
}

fn series(label: String, t: &[f64], y: &[f64], style: LineStyle) -> Series {
    Series {
        label,
        x: t.to_vec(),
        y: y.to_vec(),
        style,
    }
}

fn panel(title: &str, y_label: &str, series: Vec<Series>) -> Panel {
    Panel {
        title: title.to_string(),
        x_label: "t (s)".to_string(),
        y_label: y_label.to_string(),
        series,
        log_x: false,
        log_y: false,
    }
}

/// Outputs against their desired values.
pub fn outputs_panel(result: &SimResult) -> Panel {
    let tr = &result.trajectory;
    let mut s = Vec::new();
    for i in 0..tr.y.len() {
        s.push(series(
            format!("y{}", i + 1),
            &tr.t,
            &tr.y[i],
            LineStyle::Solid,
        ));
        s.push(series(
            format!("y_d{}", i + 1),
            &tr.t,
            &tr.y_d[i],
            LineStyle::Dashed,
        ));
    }
    panel("Outputs and desired outputs", "y", s)
}

/// Control inputs.
pub fn controls_panel(result: &SimResult) -> Panel {
    let tr = &result.trajectory;
    let s = (0..tr.u.len())
        .map(|i| series(format!("u{}", i + 1), &tr.t, &tr.u[i], LineStyle::Solid))
        .collect();
    panel("Control inputs", "u", s)
}

/// Prediction error r̃.
pub fn prediction_error_panel(result: &SimResult) -> Panel {
    let tr = &result.trajectory;
    let s =
        tr.controller_signal(R_TILDE)
            .into_iter()
            .flat_map(|r| {
                r.columns.iter().enumerate().map(|(i, c)| {
                    series(format!("{}{}", r.symbol, i + 1), &tr.t, c, LineStyle::Solid)
                })
            })
            .collect();
    panel("Prediction error", "r̃", s)
}

/// Adaptive estimates θ̂ and σ̂.
pub fn estimates_panel(result: &SimResult) -> Panel {
    let tr = &result.trajectory;
    let mut s = Vec::new();
    if let (Some(theta), Some(sigma)) = (
        tr.controller_signal(THETA_HAT),
        tr.controller_signal(SIGMA_HAT),
    ) {
        for (i, (th, si)) in theta.columns.iter().zip(&sigma.columns).enumerate() {
            s.push(series(
                format!("{}{}", theta.symbol, i + 1),
                &tr.t,
                th,
                LineStyle::Solid,
            ));
            s.push(series(
                format!("{}{}", sigma.symbol, i + 1),
                &tr.t,
                si,
                LineStyle::Dashed,
            ));
        }
    }
    panel("Adaptive estimates", "estimate", s)
}

/// Title line of a run: scenario, delay, outcome.
pub fn run_title(scenario: &Scenario, result: &SimResult) -> String {
    format!(
        "{} — input delay {} s — {}",
        scenario.name,
        scenario.input_delay_s,
        result.outcome.brief()
    )
}

/// The four standard figures of a run: `(file name, figure)`.
pub fn run_figures(scenario: &Scenario, result: &SimResult) -> Vec<(String, Figure)> {
    let title = run_title(scenario, result);
    let one = |name: &str, p: Panel| {
        (
            name.to_string(),
            Figure {
                title: title.clone(),
                panels: vec![p],
            },
        )
    };
    vec![
        one("outputs.svg", outputs_panel(result)),
        one("controls.svg", controls_panel(result)),
        one("prediction_error.svg", prediction_error_panel(result)),
        one("estimates.svg", estimates_panel(result)),
    ]
}

/// Peak-to-peak of the largest channel's tracking error y − y_d on the window [t0, t1) (0 when
/// the window holds no sample): a residual oscillation amplitude.
pub fn tracking_error_peak_to_peak(result: &SimResult, t0: f64, t1: f64) -> f64 {
    let tr = &result.trajectory;
    (0..tr.y.len())
        .map(|i| {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for (t, (y, yd)) in tr.t.iter().zip(tr.y[i].iter().zip(&tr.y_d[i])) {
                if *t >= t0 && *t < t1 {
                    lo = lo.min(y - yd);
                    hi = hi.max(y - yd);
                }
            }
            if hi >= lo { hi - lo } else { 0.0 }
        })
        .fold(0.0, f64::max)
}
