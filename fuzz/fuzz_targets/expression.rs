//! The expression language of the equation plants: parse, lower into the expression graph with
//! every name the text uses declared as an input (as a plant declares its coordinates and
//! parameters), differentiate, compile to a tape and evaluate. Errors are fine; a panic or an
//! abort is a finding.
#![no_main]

use lacs_symbolic::{FUNCTIONS, Graph, Scope, Tape, lower, parse};
use libfuzzer_sys::fuzz_target;

/// At most this many names are declared.
const MAX_NAMES: usize = 64;

fuzz_target!(|data: &[u8]| {
    let Ok(src) = std::str::from_utf8(data) else {
        return;
    };
    let ast = match parse(src) {
        Ok(ast) => ast,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    let mut graph = Graph::new();
    let mut scope = Scope::new();
    let mut inputs = 0u32;
    for name in src
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .filter(|w| w.starts_with(|c: char| c.is_ascii_alphabetic()))
        .filter(|w| !FUNCTIONS.contains(w))
    {
        if inputs as usize == MAX_NAMES {
            break;
        }
        let id = graph.var(inputs);
        if scope.declare(name, id) {
            inputs += 1;
        }
    }
    let e = match lower(&mut graph, &ast, &scope) {
        Ok(e) => e,
        Err(err) => {
            let _ = err.to_string();
            return;
        }
    };
    let mut outputs = vec![e];
    for k in 0..inputs.min(4) {
        outputs.push(graph.derivative(e, k));
    }
    let tape = Tape::compile(&graph, &outputs, inputs as usize);
    let mut ws = tape.workspace();
    for (k, w) in ws.iter_mut().take(inputs as usize).enumerate() {
        *w = 0.25 + k as f64;
    }
    tape.eval(&mut ws);
});
