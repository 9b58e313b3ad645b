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
/// `hoisted(p) -> [f64; N_HOISTED]`, `mass_bias(c, t, q, qd, m, h)`, which writes M's lower
/// triangle row by row into `m` (entry (i, j), j ≤ i, at i(i+1)/2 + j) and h into `h`, and
/// `solve(m, b) -> bool`, a Cholesky solve M x = b (b ← x) unrolled for M's zero pattern.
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
    line(
        "/// The values that depend on the parameters `p` alone (in the order of [`PARAMETERS`]).",
    );
    line(&format!(
        "pub fn hoisted(p: &[f64; {np}]) -> [f64; N_HOISTED] {{"
    ));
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
    let zero: Vec<bool> = code.outputs[..nm].iter().map(|o| o == "0.0_f64").collect();
    for l in cholesky_solve(n, &zero) {
        line(&l);
    }
    Ok(s)
}

/// Straight-line `solve(m, b) -> bool`: the Cholesky factorisation M = L Lᵀ of the packed lower
/// triangle `m` and the solve L Lᵀ x = b in place, skipping the entries of L that are zero
/// whatever q (`zero[k]`: packed entry k of M is the constant 0, and no fill-in reaches it).
/// The operations are those of a textbook column Cholesky in the order of its loops.
fn cholesky_solve(n: usize, zero: &[bool]) -> Vec<String> {
    let at = |i: usize, j: usize| i * (i + 1) / 2 + j;
    // Structural non-zeros of L.
    let mut nz = vec![vec![false; n]; n];
    for j in 0..n {
        for i in j..n {
            nz[i][j] = !zero[at(i, j)] || (0..j).any(|p| nz[i][p] && nz[j][p]);
        }
    }
    let mut out = vec![
        String::new(),
        "/// Factorises M = L Lᵀ (the packed lower triangle `m` from [`mass_bias`]) and solves".into(),
        "/// L Lᵀ x = b in place (b ← x), skipping the entries of L that are always zero; false if M"
            .into(),
        "/// is not positive definite.".into(),
        format!("pub fn solve(m: &[f64; {}], b: &mut [f64; N]) -> bool {{", n * (n + 1) / 2),
    ];
    for j in 0..n {
        let mut d = format!("m[{}]", at(j, j));
        for p in (0..j).filter(|&p| nz[j][p]) {
            d = format!("{d} - l{j}_{p} * l{j}_{p}");
        }
        out.push(format!("    let d{j} = {d};"));
        out.push(format!("    if !(d{j} > 0.0 && d{j}.is_finite()) {{"));
        out.push("        return false;".into());
        out.push("    }".into());
        out.push(format!("    let l{j}_{j} = d{j}.sqrt();"));
        for i in j + 1..n {
            if !nz[i][j] {
                continue;
            }
            let mut v = format!("m[{}]", at(i, j));
            for p in (0..j).filter(|&p| nz[i][p] && nz[j][p]) {
                v = format!("{v} - l{i}_{p} * l{j}_{p}");
            }
            out.push(format!("    let l{i}_{j} = ({v}) / l{j}_{j};"));
        }
    }
    for (i, row) in nz.iter().enumerate() {
        let mut v = format!("b[{i}]");
        for p in (0..i).filter(|&p| row[p]) {
            v = format!("{v} - l{i}_{p} * b[{p}]");
        }
        out.push(format!("    b[{i}] = ({v}) / l{i}_{i};"));
    }
    for i in (0..n).rev() {
        let mut v = format!("b[{i}]");
        for p in (i + 1..n).filter(|&p| nz[p][i]) {
            v = format!("{v} - l{p}_{i} * b[{p}]");
        }
        out.push(format!("    b[{i}] = ({v}) / l{i}_{i};"));
    }
    out.push("    true".into());
    out.push("}".into());
    out
}
