//! The columns of a run's trajectory table (`trajectory.csv`, `trajectory.mat`, the Python
//! package's arrays), each named with its unit: `t_s`, `y1_rad`, `y_d1_rad`, `u1_N_m`,
//! `r1_rad_s`, `r_tilde1_rad_s`, `theta_hat1_N_m_per_rad_s`, `sigma_hat1_N_m`, `r_max_rad_s`,
//! then the plant state `x_q1_rad`, ….
//!
//! Units come from the plant: a measured channel's unit is the unit in the name of the state it
//! reads (`q1_rad`, `s_m_s`). A position channel has r = ė + λe in that unit per second; a rate
//! channel has r in its own unit. The control u is a torque (N m) or force (N) when it enters
//! as one (`plant.input_form = "torque"`, (2.1)), and the acceleration of its channel under the
//! (3.3) reading. The estimates multiply ‖r_t‖∞ (θ̂) or add to u (σ̂) in (2.73), so σ̂ has u's
//! unit and θ̂ u's unit per r's. Where the plant names no unit (the dimensionless Chapter 4
//! systems, plants from equations whose coordinate names carry none) the unit is `au`.

use crate::run::RunRecord;
use lacs_plants::{Channel, Measurement};
use lacs_scenario::Scenario;
use lacs_sim::InputForm;
use lacs_sim::controllers::adaptive::{R_TILDE, SIGMA_HAT, THETA_HAT};

/// The unit of a value the plant gives no unit for.
pub const UNKNOWN_UNIT: &str = "au";

/// Unit suffixes recognised at the end of a state name, longest first.
const STATE_UNITS: [&str; 4] = ["rad_s", "m_s", "rad", "m"];

/// The units of a run's signals, one per channel, as column-name suffixes (`rad_s`, `N_m`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SignalUnits {
    /// Unit of each output y_i and desired output y_d,i.
    pub y: Vec<String>,
    /// Unit of each component r_i of the tracking vector (and of r̃_i).
    pub r: Vec<String>,
    /// Unit of each control input u_j (and of σ̂_j).
    pub u: Vec<String>,
    /// Unit of ‖r_t‖∞: the channels' common r unit, [`UNKNOWN_UNIT`] when they differ.
    pub r_norm: String,
}

impl SignalUnits {
    /// The units of the scenario's signals (see the module docs); [`UNKNOWN_UNIT`] throughout
    /// when the plant cannot be built.
    pub fn of(sc: &Scenario) -> Self {
        let Ok(plant) = sc.plant.build() else {
            return Self::unknown();
        };
        let names = plant.state_names();
        let unit_of = |state: usize| names.get(state).and_then(|n| state_unit(n));
        let (y, r): (Vec<String>, Vec<String>) = match plant.measurement() {
            Measurement::Direct { .. } => return Self::unknown(),
            Measurement::Lagrangian { channels } => channels
                .iter()
                .map(|c| {
                    let unit = unit_of(c.output_index());
                    match (c, unit) {
                        (_, None) => (UNKNOWN_UNIT.to_string(), UNKNOWN_UNIT.to_string()),
                        (Channel::Position { .. }, Some(u)) => (u.to_string(), format!("{u}_s")),
                        (Channel::Rate { .. }, Some(u)) => (u.to_string(), u.to_string()),
                    }
                })
                .unzip(),
        };
        let u = r
            .iter()
            .map(|r_unit| control_unit(r_unit, sc.input_form))
            .collect();
        let r_norm = match r.split_first() {
            Some((first, rest)) if rest.iter().all(|x| x == first) => first.clone(),
            _ => UNKNOWN_UNIT.to_string(),
        };
        Self { y, r, u, r_norm }
    }

    /// No known unit for any signal.
    fn unknown() -> Self {
        Self {
            y: Vec::new(),
            r: Vec::new(),
            u: Vec::new(),
            r_norm: UNKNOWN_UNIT.to_string(),
        }
    }

    /// The unit of channel `i` of `list`, [`UNKNOWN_UNIT`] past its end.
    fn at(list: &[String], i: usize) -> &str {
        list.get(i).map_or(UNKNOWN_UNIT, String::as_str)
    }

    /// The unit of output `i` (0-based).
    pub fn y_unit(&self, i: usize) -> &str {
        Self::at(&self.y, i)
    }

    /// The unit of r_i (0-based).
    pub fn r_unit(&self, i: usize) -> &str {
        Self::at(&self.r, i)
    }

    /// The unit of control input `j` (0-based).
    pub fn u_unit(&self, j: usize) -> &str {
        Self::at(&self.u, j)
    }

    /// The unit of component `i` of the controller signal `name` (`r_tilde`, `theta_hat`,
    /// `sigma_hat`; [`UNKNOWN_UNIT`] for any other).
    pub fn signal_unit(&self, name: &str, i: usize) -> String {
        match name {
            R_TILDE => self.r_unit(i).to_string(),
            SIGMA_HAT => self.u_unit(i).to_string(),
            THETA_HAT => match (self.u_unit(i), self.r_norm.as_str()) {
                (UNKNOWN_UNIT, _) | (_, UNKNOWN_UNIT) => UNKNOWN_UNIT.to_string(),
                (u, r) => format!("{u}_per_{r}"),
            },
            _ => UNKNOWN_UNIT.to_string(),
        }
    }
}

/// The unit suffix at the end of a state name (`q1_rad` → `rad`, `s_dot_m_s` → `m_s`).
fn state_unit(name: &str) -> Option<&'static str> {
    STATE_UNITS.into_iter().find(|u| {
        name.strip_suffix(u)
            .is_some_and(|stem| stem.ends_with('_') && stem.len() > 1)
    })
}

/// The unit of u on a channel whose r has unit `r_unit`: the torque or force of (2.1), or r's
/// unit per second under (3.3).
fn control_unit(r_unit: &str, form: InputForm) -> String {
    match (form, r_unit) {
        (_, UNKNOWN_UNIT) => UNKNOWN_UNIT.to_string(),
        (InputForm::Torque, "rad_s") => "N_m".to_string(),
        (InputForm::Torque, "m_s") => "N".to_string(),
        (InputForm::Torque, _) => UNKNOWN_UNIT.to_string(),
        (InputForm::InertiaWeighted, r) => format!("{r}2"),
    }
}

/// A unit suffix as it reads on an axis: `rad_s` → `rad/s`, `rad_s2` → `rad/s²`, `N_m` → `N m`,
/// `N_m_per_rad_s` → `N m/(rad/s)`, `au` → `a.u.`.
pub fn display_unit(unit: &str) -> String {
    if let Some((num, den)) = unit.split_once("_per_") {
        let den = display_unit(den);
        let den = if den.contains('/') {
            format!("({den})")
        } else {
            den
        };
        return format!("{}/{den}", display_unit(num));
    }
    match unit {
        UNKNOWN_UNIT => "a.u.".to_string(),
        "N_m" => "N m".to_string(),
        other => {
            let squared = other.strip_suffix("_s2").map(|b| format!("{b}/s²"));
            squared.unwrap_or_else(|| other.replace("_s", "/s"))
        }
    }
}

impl RunRecord {
    /// The trajectory table in order, each column named with its unit (module docs): time,
    /// outputs, desired outputs, controls, r, the controller's signals, ‖r_t‖∞, the plant state.
    /// `sc` is the scenario that was run (its plant and input form give the units).
    pub fn trajectory_columns(&self, sc: &Scenario) -> Vec<(String, &[f64])> {
        let tr = &self.result.trajectory;
        let layout = TableLayout {
            n_y: tr.y.len(),
            n_u: tr.u.len(),
            n_r: tr.r.len(),
            signals: tr
                .controller
                .iter()
                .map(|s| (s.name, s.symbol, s.columns.len()))
                .collect(),
            state_names: self.state_names.clone(),
        };
        let mut data: Vec<&[f64]> = vec![&tr.t];
        data.extend(tr.y.iter().map(Vec::as_slice));
        data.extend(tr.y_d.iter().map(Vec::as_slice));
        data.extend(tr.u.iter().map(Vec::as_slice));
        data.extend(tr.r.iter().map(Vec::as_slice));
        for s in &tr.controller {
            data.extend(s.columns.iter().map(Vec::as_slice));
        }
        data.push(&tr.r_max);
        data.extend(tr.plant.iter().map(Vec::as_slice));
        layout.names(sc).into_iter().zip(data).collect()
    }
}

/// The shape of a run's trajectory table: how many columns of each signal, in the order of
/// [`RunRecord::trajectory_columns`] (t, y, y_d, u, r, the controller's signals, ‖r_t‖∞, the
/// plant state), so that a run streamed row by row writes the same table.
#[derive(Debug, Clone, PartialEq)]
pub struct TableLayout {
    /// Outputs (and desired outputs).
    pub n_y: usize,
    /// Control inputs.
    pub n_u: usize,
    /// Components of r.
    pub n_r: usize,
    /// The controller's signals: name, plot symbol, components.
    pub signals: Vec<(&'static str, &'static str, usize)>,
    /// The plant's state names.
    pub state_names: Vec<String>,
}

impl TableLayout {
    /// The layout of runs of the loop `cl`.
    pub fn of(cl: &lacs_sim::ClosedLoop) -> Self {
        Self {
            n_y: cl.output_dim(),
            n_u: cl.input_dim(),
            n_r: cl.r_dim(),
            signals: cl
                .controller()
                .signals()
                .into_iter()
                .map(|s| (s.name, s.symbol, s.len))
                .collect(),
            state_names: cl.plant().state_names(),
        }
    }

    /// Number of columns.
    pub fn len(&self) -> usize {
        1 + 2 * self.n_y
            + self.n_u
            + self.n_r
            + self.signals.iter().map(|s| s.2).sum::<usize>()
            + 1
            + self.state_names.len()
    }

    /// Whether the table has no column (never: it always has the time).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Column of output `i`.
    pub fn y(&self, i: usize) -> usize {
        1 + i
    }

    /// Column of desired output `i`.
    pub fn y_d(&self, i: usize) -> usize {
        1 + self.n_y + i
    }

    /// Column of control input `j`.
    pub fn u(&self, j: usize) -> usize {
        1 + 2 * self.n_y + j
    }

    /// First column of the controller signal `name` and its number of components, if the
    /// controller has it.
    pub fn signal(&self, name: &str) -> Option<(usize, usize)> {
        let mut col = 1 + 2 * self.n_y + self.n_u + self.n_r;
        for (n, _, len) in &self.signals {
            if *n == name {
                return Some((col, *len));
            }
            col += len;
        }
        None
    }

    /// Column of ‖r_t‖∞.
    pub fn r_max(&self) -> usize {
        1 + 2 * self.n_y + self.n_u + self.n_r + self.signals.iter().map(|s| s.2).sum::<usize>()
    }

    /// Writes one table row into `row` (cleared first) from a streamed run's row.
    pub fn fill_row(&self, r: &lacs_sim::Row<'_>, row: &mut Vec<f64>) {
        row.clear();
        row.push(r.t);
        row.extend_from_slice(&r.signals.y);
        row.extend_from_slice(&r.signals.y_d);
        row.extend_from_slice(&r.signals.u);
        row.extend_from_slice(&r.signals.r);
        row.extend_from_slice(&r.signals.controller);
        row.push(r.signals.r_max);
        row.extend_from_slice(r.plant);
    }

    /// The column names, each with its unit (module docs); `sc` is the scenario run.
    pub fn names(&self, sc: &Scenario) -> Vec<String> {
        let units = SignalUnits::of(sc);
        let mut out = vec!["t_s".to_string()];
        push_channels(&mut out, "y", self.n_y, |i| units.y_unit(i).to_string());
        push_channels(&mut out, "y_d", self.n_y, |i| units.y_unit(i).to_string());
        push_channels(&mut out, "u", self.n_u, |j| units.u_unit(j).to_string());
        push_channels(&mut out, "r", self.n_r, |i| units.r_unit(i).to_string());
        for (name, _, len) in &self.signals {
            push_channels(&mut out, name, *len, |i| units.signal_unit(name, i));
        }
        out.push(format!("r_max_{}", units.r_norm));
        for name in &self.state_names {
            out.push(if state_unit(name).is_some() {
                format!("x_{name}")
            } else {
                format!("x_{name}_{UNKNOWN_UNIT}")
            });
        }
        out
    }
}

/// Appends `prefix1_unit`, `prefix2_unit`, … for `n` columns, `unit(i)` each.
fn push_channels(out: &mut Vec<String>, prefix: &str, n: usize, unit: impl Fn(usize) -> String) {
    for i in 0..n {
        out.push(format!("{prefix}{}_{}", i + 1, unit(i)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn state_units_are_read_from_the_end_of_the_name() {
        assert_eq!(state_unit("q1_rad"), Some("rad"));
        assert_eq!(state_unit("q1_dot_rad_s"), Some("rad_s"));
        assert_eq!(state_unit("s_m_s"), Some("m_s"));
        assert_eq!(state_unit("s_m"), Some("m"));
        assert_eq!(state_unit("r1"), None);
        assert_eq!(state_unit("rad"), None);
        assert_eq!(state_unit("th"), None);
    }

    #[test]
    fn units_read_on_axes() {
        assert_eq!(display_unit("rad_s"), "rad/s");
        assert_eq!(display_unit("rad_s2"), "rad/s²");
        assert_eq!(display_unit("N_m"), "N m");
        assert_eq!(display_unit("N_m_per_rad_s"), "N m/(rad/s)");
        assert_eq!(display_unit("N_per_m_s"), "N/(m/s)");
        assert_eq!(display_unit("au"), "a.u.");
    }

    #[test]
    fn control_units_follow_the_input_form() {
        assert_eq!(control_unit("rad_s", InputForm::Torque), "N_m");
        assert_eq!(control_unit("m_s", InputForm::Torque), "N");
        assert_eq!(control_unit("rad_s", InputForm::InertiaWeighted), "rad_s2");
        assert_eq!(control_unit("au", InputForm::InertiaWeighted), "au");
    }

    /// The ship arm's columns: joint angles in rad, torques in N m, r in rad/s, and every
    /// column with a unit; the Chapter 4 system's in `au`.
    #[test]
    fn every_column_of_a_run_carries_its_unit() {
        let sc = lacs_scenario::load("ship-sine", &["simulation.horizon_s=0.05".into()]).unwrap();
        let record = crate::run(&sc).unwrap();
        let names: Vec<String> = record
            .trajectory_columns(&sc)
            .into_iter()
            .map(|(n, _)| n)
            .collect();
        for want in [
            "t_s",
            "y1_rad",
            "y_d3_rad",
            "u2_N_m",
            "r1_rad_s",
            "r_tilde1_rad_s",
            "theta_hat1_N_m_per_rad_s",
            "sigma_hat3_N_m",
            "r_max_rad_s",
            "x_q1_rad",
        ] {
            assert!(names.iter().any(|n| n == want), "{want} not in {names:?}");
        }
        let sc = lacs_scenario::load("ch4-3d", &["simulation.horizon_s=0.05".into()]).unwrap();
        let record = crate::run(&sc).unwrap();
        let columns = record.trajectory_columns(&sc);
        assert!(
            columns.iter().skip(1).all(|(n, _)| n.ends_with("_au")),
            "{columns:?}"
        );
        assert_eq!(columns[1].1, &record.result.trajectory.y[0][..]);
    }
}
