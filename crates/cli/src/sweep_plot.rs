//! `sweep.svg`: a finished sweep's first numeric metric against its first swept parameter, one
//! series per value combination of the other parameters (the layout of Fig 2.7: critical delay
//! against Γ, one series per filter bandwidth).

use anyhow::{Context, Result};
use lacs_analysis::sweep::write_atomic;
use lacs_report::{Figure, LineStyle, Panel, Series, render_svg};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The file written next to `results.json`.
pub const SWEEP_SVG: &str = "sweep.svg";

/// Reads `results.json` in `dir` and writes [`SWEEP_SVG`] there. Returns `None` (and writes
/// nothing) when the sweep has no numeric metric to plot. The x axis is logarithmic when the
/// first parameter is positive and spans at least two decades.
pub fn write_sweep_plot(dir: &Path) -> Result<Option<PathBuf>> {
    let path = dir.join(lacs_analysis::sweep::RESULTS_JSON);
    let text = std::fs::read_to_string(&path).with_context(|| format!("{}", path.display()))?;
    let json: Value = serde_json::from_str(&text).with_context(|| format!("{}", path.display()))?;
    let Some(figure) = sweep_figure(&json) else {
        return Ok(None);
    };
    let svg = render_svg(&figure)?;
    Ok(Some(write_atomic(dir, SWEEP_SVG, svg.as_bytes())?))
}

/// The figure of a `results.json` document, or `None` without a swept parameter or a numeric
/// metric column.
fn sweep_figure(json: &Value) -> Option<Figure> {
    let params: Vec<&str> = json["spec"]["params"]
        .as_array()?
        .iter()
        .filter_map(|p| p["key"].as_str())
        .collect();
    let x_key = *params.first()?;
    let rows = json["rows"].as_array()?;
    let columns: Vec<&str> = json["columns"]
        .as_array()?
        .iter()
        .filter_map(Value::as_str)
        .collect();
    let metric = columns
        .iter()
        .copied()
        .filter(|c| *c != "index" && *c != "status" && !params.contains(c))
        .find(|c| rows.iter().any(|r| r[*c].is_f64()))?;
    // one series per combination of the later parameters, in grid order (rows come by index)
    let mut groups: Vec<(String, Points)> = Vec::new();
    for row in rows {
        let Some(x) = row[x_key].as_f64() else {
            continue;
        };
        let label = params[1..]
            .iter()
            .map(|k| format!("{} = {}", axis_label(short(k)), display(&row[*k])))
            .collect::<Vec<_>>()
            .join(", ");
        let k = match groups.iter().position(|(l, _)| *l == label) {
            Some(k) => k,
            None => {
                groups.push((label, Default::default()));
                groups.len() - 1
            }
        };
        let (xs, ys) = &mut groups[k].1;
        xs.push(x);
        ys.push(row[metric].as_f64().unwrap_or(f64::NAN));
    }
    let xs: Vec<f64> = groups
        .iter()
        .flat_map(|(_, (x, _))| x.iter().copied())
        .collect();
    let (lo, hi) = xs
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), &x| (l.min(x), h.max(x)));
    let mut panel = Panel::new(
        format!(
            "{} against {}",
            axis_label(metric),
            axis_label(short(x_key))
        ),
        axis_label(short(x_key)),
        axis_label(metric),
    );
    panel.log_x = lo > 0.0 && hi >= 100.0 * lo;
    let numeric_label = groups.len() > 1;
    panel.series = groups
        .into_iter()
        .map(|(label, (x, y))| {
            Series::new(
                if numeric_label { label } else { String::new() },
                x,
                y,
                LineStyle::Markers,
            )
        })
        .collect();
    Some(Figure {
        title: json["spec"]["scenario_name"]
            .as_str()
            .unwrap_or("sweep")
            .to_string(),
        panels: vec![panel],
    })
}

/// The (x, y) values of one series.
type Points = (Vec<f64>, Vec<f64>);

/// Unit suffixes of key and metric names and how an axis writes them.
const UNITS: [(&str, &str); 5] = [
    ("_rad_s", "rad/s"),
    ("_pct", "%"),
    ("_rad", "rad"),
    ("_s", "s"),
    ("_N_m", "N m"),
];

/// An axis label for a key or metric name: words and the unit in parentheses
/// (`critical_delay_s` → `critical delay (s)`, `bandwidth_rad_s` → `bandwidth (rad/s)`,
/// `gamma` → `Γ`); names without a unit suffix keep their words.
fn axis_label(name: &str) -> String {
    if name == "gamma" {
        return "Γ".to_string();
    }
    for (suffix, unit) in UNITS {
        if let Some(stem) = name.strip_suffix(suffix).filter(|s| !s.is_empty()) {
            return format!("{} ({unit})", stem.replace('_', " "));
        }
    }
    name.replace('_', " ")
}

/// The last segment of a scenario key (`controller.gamma` → `gamma`).
fn short(key: &str) -> &str {
    key.rsplit('.').next().unwrap_or(key)
}

/// A cell as legend text.
fn display(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Number(n) => n.as_f64().map_or_else(|| n.to_string(), four_digits),
        other => other.to_string(),
    }
}

/// A legend value to four significant digits: `316.2`, `3.162e6`, `1e8`, `10.0`.
fn four_digits(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x:?}");
    }
    let e = x.abs().log10().floor() as i32;
    if !(-3..5).contains(&e) {
        let s = format!("{x:.3e}");
        let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        return format!("{mantissa}e{exp}");
    }
    let rounded = format!("{x:.*}", (3 - e).max(0) as usize)
        .parse::<f64>()
        .unwrap_or(x);
    format!("{rounded:?}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    /// Two parameters give one series per value of the second, x from the first, y from the
    /// first numeric metric (skipping `status`), a log axis over four decades, and a NaN where
    /// the metric is missing.
    #[test]
    fn one_series_per_second_parameter_value() {
        let doc = json!({
            "spec": {"scenario_name": "ship-step",
                     "params": [{"key": "controller.gamma"}, {"key": "controller.bandwidth_rad_s"}]},
            "columns": ["index", "controller.gamma", "controller.bandwidth_rad_s", "status", "rmsd_pct"],
            "rows": [
                {"index": 0, "controller.gamma": 100.0, "controller.bandwidth_rad_s": 10.0,
                 "status": "completed", "rmsd_pct": 1.5},
                {"index": 1, "controller.gamma": 100.0, "controller.bandwidth_rad_s": 20.0,
                 "status": "diverged", "rmsd_pct": null},
                {"index": 2, "controller.gamma": 1e6, "controller.bandwidth_rad_s": 10.0,
                 "status": "completed", "rmsd_pct": 2.5},
                {"index": 3, "controller.gamma": 1e6, "controller.bandwidth_rad_s": 20.0,
                 "status": "completed", "rmsd_pct": 3.5},
            ]
        });
        let fig = sweep_figure(&doc).unwrap();
        let panel = &fig.panels[0];
        assert!(panel.log_x);
        assert_eq!(panel.y_label, "rmsd (%)");
        assert_eq!(panel.x_label, "Γ");
        assert_eq!(panel.series.len(), 2);
        assert_eq!(panel.series[0].label, "bandwidth (rad/s) = 10.0");
        assert_eq!(panel.series[0].x, vec![100.0, 1e6]);
        assert_eq!(panel.series[0].y, vec![1.5, 2.5]);
        assert!(panel.series[1].y[0].is_nan());
        assert_eq!(panel.series[1].y[1], 3.5);
    }

    /// Legend values: four significant digits, in grid order rather than sorted as text.
    #[test]
    fn legend_values_are_short_and_in_grid_order() {
        assert_eq!(four_digits(316.22776601683796), "316.2");
        assert_eq!(four_digits(3162277.6601683795), "3.162e6");
        assert_eq!(four_digits(1e8), "1e8");
        assert_eq!(four_digits(10.0), "10.0");
        assert_eq!(four_digits(5e-4), "5e-4");
        assert_eq!(four_digits(0.0125), "0.0125");
        let rows: Vec<_> = [100.0, 316.22776601683796, 1000.0]
            .iter()
            .enumerate()
            .map(|(i, g)| json!({"index": i, "k": 10.0, "controller.gamma": g, "d_s": 0.01}))
            .collect();
        let doc = json!({
            "spec": {"scenario_name": "x", "params": [{"key": "k"}, {"key": "controller.gamma"}]},
            "columns": ["index", "k", "controller.gamma", "d_s"],
            "rows": rows
        });
        let labels: Vec<String> = sweep_figure(&doc).unwrap().panels[0]
            .series
            .iter()
            .map(|s| s.label.clone())
            .collect();
        assert_eq!(labels, ["Γ = 100.0", "Γ = 316.2", "Γ = 1000.0"]);
    }

    #[test]
    fn axis_labels_carry_units_in_parentheses() {
        assert_eq!(axis_label("critical_delay_s"), "critical delay (s)");
        assert_eq!(axis_label("bandwidth_rad_s"), "bandwidth (rad/s)");
        assert_eq!(axis_label("max_overshoot_pct"), "max overshoot (%)");
        assert_eq!(axis_label("max_abs_u"), "max abs u");
    }

    /// Without a numeric metric (every run diverged) there is nothing to plot.
    #[test]
    fn no_numeric_metric_no_plot() {
        let doc = json!({
            "spec": {"scenario_name": "x", "params": [{"key": "controller.gamma"}]},
            "columns": ["index", "controller.gamma", "status", "rmsd_pct"],
            "rows": [{"index": 0, "controller.gamma": 1.0, "status": "diverged", "rmsd_pct": null}]
        });
        assert!(sweep_figure(&doc).is_none());
    }
}
