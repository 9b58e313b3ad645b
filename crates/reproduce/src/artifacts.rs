//! What a run leaves behind: the trajectory table and the standard figure of a run.

use lacs_analysis::RunRecord;
use lacs_analysis::columns::{SignalUnits, display_unit};
use lacs_report::csv_out::write_columns;
use lacs_report::mat::write_mat;
use lacs_report::{Figure, LineStyle, Panel, ReportError, Series};
use lacs_scenario::Scenario;
use lacs_sim::SimResult;
use lacs_sim::controllers::adaptive::{R_TILDE, SIGMA_HAT, THETA_HAT};

/// `trajectory.csv`: the run's trajectory table, every column named with its unit
/// ([`RunRecord::trajectory_columns`]), one row per output sample.
pub fn trajectory_csv(record: &RunRecord, scenario: &Scenario) -> Result<String, ReportError> {
    let (header, cols) = trajectory_table(record, scenario);
    write_columns(&header, &cols)
}

/// `trajectory.mat`: the same table as [`trajectory_csv`], one n×1 double variable per column,
/// named as the CSV header names it (MATLAB `.mat` Level 5).
pub fn trajectory_mat(record: &RunRecord, scenario: &Scenario) -> Result<Vec<u8>, ReportError> {
    let (header, cols) = trajectory_table(record, scenario);
    write_mat(&header, &cols)
}

/// The trajectory table as names and owned columns.
fn trajectory_table(record: &RunRecord, scenario: &Scenario) -> (Vec<String>, Vec<Vec<f64>>) {
    record
        .trajectory_columns(scenario)
        .into_iter()
        .map(|(name, c)| (name, c.to_vec()))
        .unzip()
}

fn series(label: String, t: &[f64], y: &[f64], style: LineStyle) -> Series {
    Series {
        label,
        x: t.to_vec(),
        y: y.to_vec(),
        style,
    }
}

fn panel(title: &str, y_label: String, series: Vec<Series>) -> Panel {
    Panel {
        title: title.to_string(),
        x_label: "t (s)".to_string(),
        y_label,
        series,
        log_x: false,
        log_y: false,
    }
}

/// An axis label: `symbol (unit)` when every channel shares the unit, else the symbol alone
/// (the legend then gives each channel's unit, see [`legend`]).
fn axis_label(symbol: &str, units: &[String]) -> String {
    match common_unit(units) {
        Some(u) => format!("{symbol} ({})", display_unit(u)),
        None => symbol.to_string(),
    }
}

/// The legend entry of channel `label` with unit `unit`: the unit is added only when the
/// channels' units differ (otherwise the axis label carries it).
fn legend(label: String, unit: &str, units: &[String]) -> String {
    if common_unit(units).is_some() {
        label
    } else {
        format!("{label} ({})", display_unit(unit))
    }
}

/// The one unit of all `units`, if they agree (and there is at least one).
fn common_unit(units: &[String]) -> Option<&str> {
    let (first, rest) = units.split_first()?;
    rest.iter().all(|u| u == first).then_some(first.as_str())
}

/// The per-channel units of `n` channels, `unit(i)` each.
fn channel_units(n: usize, unit: impl Fn(usize) -> String) -> Vec<String> {
    (0..n).map(unit).collect()
}

/// Outputs against their desired values, in the outputs' units.
pub fn outputs_panel(result: &SimResult, units: &SignalUnits) -> Panel {
    let tr = &result.trajectory;
    let ys = channel_units(tr.y.len(), |i| units.y_unit(i).to_string());
    let mut s = Vec::new();
    for i in 0..tr.y.len() {
        s.push(series(
            legend(format!("y{}", i + 1), &ys[i], &ys),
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
    panel("Outputs and desired outputs", axis_label("y", &ys), s)
}

/// Control inputs, in their units.
pub fn controls_panel(result: &SimResult, units: &SignalUnits) -> Panel {
    let tr = &result.trajectory;
    let us = channel_units(tr.u.len(), |j| units.u_unit(j).to_string());
    let s = (0..tr.u.len())
        .map(|i| {
            series(
                legend(format!("u{}", i + 1), &us[i], &us),
                &tr.t,
                &tr.u[i],
                LineStyle::Solid,
            )
        })
        .collect();
    panel("Control inputs", axis_label("u", &us), s)
}

/// Prediction error r̃, in r's units.
pub fn prediction_error_panel(result: &SimResult, units: &SignalUnits) -> Panel {
    signal_panel(result, units, R_TILDE, "Prediction error")
        .unwrap_or_else(|| panel("Prediction error", "r̃".to_string(), Vec::new()))
}

/// One panel of the controller signal `name`, one series per component, in its units; `None`
/// when the controller has no such signal.
fn signal_panel(result: &SimResult, units: &SignalUnits, name: &str, title: &str) -> Option<Panel> {
    let tr = &result.trajectory;
    let signal = tr.controller_signal(name)?;
    let us = channel_units(signal.columns.len(), |i| units.signal_unit(name, i));
    let s = signal
        .columns
        .iter()
        .enumerate()
        .map(|(i, c)| {
            series(
                legend(format!("{}{}", signal.symbol, i + 1), &us[i], &us),
                &tr.t,
                c,
                LineStyle::Solid,
            )
        })
        .collect();
    Some(panel(title, axis_label(signal.symbol, &us), s))
}

/// The adaptive estimates, one panel per estimate and channel (θ̂1, θ̂2, …, then σ̂1, …):
/// their units and magnitudes differ, and an estimate chattering across its projection ball
/// would otherwise cover the others. None for a controller without them.
pub fn estimates_panels(result: &SimResult, units: &SignalUnits) -> Vec<Panel> {
    let tr = &result.trajectory;
    let mut panels = Vec::new();
    for (name, what) in [
        (THETA_HAT, "Adaptive estimate {} (gain on ‖r_t‖∞)"),
        (SIGMA_HAT, "Adaptive estimate {}"),
    ] {
        let Some(signal) = tr.controller_signal(name) else {
            continue;
        };
        for (i, c) in signal.columns.iter().enumerate() {
            let symbol = format!("{}{}", signal.symbol, i + 1);
            let unit = [units.signal_unit(name, i)];
            panels.push(panel(
                &what.replace("{}", &symbol),
                axis_label(&symbol, &unit),
                vec![series(String::new(), &tr.t, c, LineStyle::Solid)],
            ));
        }
    }
    panels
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

/// The standard figures of a run: `(file name, figure)`: `outputs.svg`, `controls.svg`, and
/// for a controller with a predictor and estimates `prediction_error.svg` and `estimates.svg`
/// (one panel per estimate and channel); a baseline without them gets no empty figure.
pub fn run_figures(scenario: &Scenario, result: &SimResult) -> Vec<(String, Figure)> {
    let title = run_title(scenario, result);
    let units = SignalUnits::of(scenario);
    let figure = |name: &str, panels: Vec<Panel>| {
        (
            name.to_string(),
            Figure {
                title: title.clone(),
                panels,
            },
        )
    };
    let mut figures = vec![
        figure("outputs.svg", vec![outputs_panel(result, &units)]),
        figure("controls.svg", vec![controls_panel(result, &units)]),
    ];
    if result.trajectory.controller_signal(R_TILDE).is_some() {
        figures.push(figure(
            "prediction_error.svg",
            vec![prediction_error_panel(result, &units)],
        ));
    }
    let estimates = estimates_panels(result, &units);
    if !estimates.is_empty() {
        figures.push(figure("estimates.svg", estimates));
    }
    figures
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
