//! A Lagrangian spec's M(q) and h(q, q̇) as straight-line Rust, for plants whose structure is
//! fixed but whose parameters are not (the built-in ship arm).
//!
//! The parameters become inputs: everything that depends on them alone is computed once, by the
//! emitted `hoisted(p)`, and the emitted `mass_bias(c, t, q, q̇, m, h)` evaluates the rest per
//! right-hand side. The spec's forces are not emitted (the plant applies its own). The code is
//! [`lacs_symbolic::codegen`]'s, wrapped in a module with its constants and signatures.

use std::fmt::Write;

use lacs_symbolic::codegen::straight_line;

use super::error::EquationError;
use super::lagrangian::{Parameters, derive};
use super::spec::LagrangianSpec;

/// The Rust source of a module evaluating the spec's M and h (see the module docs).
///
/// `header` is written first, as `//!` lines (the module's documentation). The module defines
/// `N` (coordinates), `PARAMETERS` (their names, the order of `p`), `N_HOISTED`,
/// `hoisted(p) -> [f64; N_HOISTED]` and `mass_bias(c, t, q, qd, m, h)`, which writes M's lower
/// triangle row by row into `m` (entry (i, j), j ≤ i, at i(i+1)/2 + j) and h into `h`.
///
/// # Errors
/// The spec's own errors ([`EquationError`], as for [`super::LagrangianPlant::new`]).
pub fn rust_source(spec: &LagrangianSpec, header: &str) -> Result<String, EquationError> {
    let d = derive(spec, Parameters::Variables)?;
    let n = spec.coordinates.len();
    let np = spec.parameters.len();
    let mut outputs = d.mass.clone();
    outputs.extend_from_slice(&d.bias);
    let var_name = |k: u32| {
        let k = k as usize;
        if k == 0 {
            "t".to_owned()
        } else if k <= n {
            format!("q[{}]", k - 1)
        } else if k <= 2 * n {
            format!("qd[{}]", k - 1 - n)
        } else {
            format!("p[{}]", k - 1 - 2 * n)
        }
    };
    let code = straight_line(&d.graph, &outputs, &var_name, &|k| k as usize > 2 * n);
    let nm = n * (n + 1) / 2;
    let k = code.n_hoisted;
    let mut s = String::new();
    for line in header.lines() {
        if line.is_empty() {
            s.push_str("//!\n");
        } else {
            writeln!(s, "//! {line}").expect("writing to a String");
        }
    }
    let names: Vec<String> = spec
        .parameters
        .iter()
        .map(|(p, _)| format!("\"{p}\""))
        .collect();
    let coordinates: Vec<&str> = spec.coordinates.iter().map(String::as_str).collect();
    let w = &mut s;
    let mut line = |l: &str| {
        w.push_str(l);
        w.push('\n');
    };
    line("");
    line("/// Number of coordinates (the order of `q`):");
    line(&format!("/// {}.", coordinates.join(", ")));
    line(&format!("pub const N: usize = {n};"));
    line("");
    line("/// The parameters, in the order of `p`.");
    line(&format!("pub const PARAMETERS: [&str; {np}] = ["));
    for name in &names {
        line(&format!("    {name},"));
    }
    line("];");
    line("");
    line("/// Number of values that depend on the parameters alone.");
    line(&format!("pub const N_HOISTED: usize = {k};"));
    line("");
    line("/// The values that depend on the parameters `p` alone (in the order of [`PARAMETERS`]).");
    line(&format!("pub fn hoisted(p: &[f64; {np}]) -> [f64; N_HOISTED] {{"));
    line("    let mut c = [0.0; N_HOISTED];");
    for st in &code.hoisted {
        line(&format!("    {st}"));
    }
    line("    let _ = p;");
    line("    c");
    line("}");
    line("");
    line("/// M(q) (lower triangle row by row: entry (i, j), j ≤ i, at i(i + 1)/2 + j) into `m`");
    line("/// and h(q, q̇) into `h`, from the [`hoisted`] values `c`.");
    line("pub fn mass_bias(");
    line("    c: &[f64; N_HOISTED],");
    line("    t: f64,");
    line("    q: &[f64; N],");
    line("    qd: &[f64; N],");
    line(&format!("    m: &mut [f64; {nm}],"));
    line("    h: &mut [f64; N],");
    line(") {");
    line("    let _ = (c, t, q, qd);");
    for st in &code.body {
        line(&format!("    {st}"));
    }
    for (i, o) in code.outputs.iter().enumerate() {
        if i < nm {
            line(&format!("    m[{i}] = {o};"));
        } else {
            line(&format!("    h[{}] = {o};", i - nm));
        }
    }
    line("}");
    Ok(s)
}
