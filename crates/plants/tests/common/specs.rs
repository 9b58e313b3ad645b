//! The equation-plant specs of `tests/data/*.toml`, read into the plain spec structs (the
//! scenario reader does the same with file positions; here a malformed file is a test bug).

use lacs_plants::equations::{LagrangianSpec, StateSpaceSpec};
use toml::{Table, Value};

fn read(file: &str) -> Table {
    let path = format!("{}/tests/data/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("test data file");
    text.parse().expect("valid TOML")
}

fn string(t: &Table, key: &str) -> String {
    t[key].as_str().expect("a string").to_owned()
}

fn strings(t: &Table, key: &str) -> Vec<String> {
    t.get(key)
        .and_then(Value::as_array)
        .map(|a| {
            a.iter()
                .map(|v| v.as_str().expect("a string").to_owned())
                .collect()
        })
        .unwrap_or_default()
}

fn table<T>(t: &Table, key: &str, f: impl Fn(&Value) -> T) -> Vec<(String, T)> {
    t.get(key)
        .and_then(Value::as_table)
        .map(|tab| tab.iter().map(|(k, v)| (k.clone(), f(v))).collect())
        .unwrap_or_default()
}

fn number(v: &Value) -> f64 {
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .expect("a number")
}

fn text(v: &Value) -> String {
    v.as_str().expect("a string").to_owned()
}

/// A Lagrangian spec from a TOML file of `tests/data`.
pub fn lagrangian(file: &str) -> LagrangianSpec {
    let t = read(file);
    LagrangianSpec {
        name: string(&t, "name"),
        coordinates: strings(&t, "coordinates"),
        actuated: strings(&t, "actuated"),
        parameters: table(&t, "parameters", number),
        definitions: table(&t, "definitions", text),
        kinetic: string(&t, "kinetic"),
        potential: string(&t, "potential"),
        forces: table(&t, "forces", text),
    }
}

/// A state-space spec from a TOML file of `tests/data`.
pub fn state_space(file: &str) -> StateSpaceSpec {
    let t = read(file);
    StateSpaceSpec {
        name: string(&t, "name"),
        states: strings(&t, "states"),
        inputs: strings(&t, "inputs"),
        parameters: table(&t, "parameters", number),
        definitions: table(&t, "definitions", text),
        dynamics: strings(&t, "dynamics"),
        outputs: strings(&t, "outputs"),
    }
}
