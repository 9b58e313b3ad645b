//! Every differentiation rule against central finite differences, through the public path a
//! plant uses (parse, lower, differentiate, compile, evaluate); and the lowering errors.

use lacs_symbolic::{ErrorKind, Graph, Scope, Span, Tape, TimeDerivative, lower, parse};

/// A graph with variables x (0) and y (1) declared.
fn xy() -> (Graph, Scope) {
    let mut g = Graph::new();
    let mut s = Scope::new();
    for (k, name) in ["x", "y"].iter().enumerate() {
        let v = g.var(k as u32);
        s.declare(name, v);
    }
    (g, s)
}

fn eval(tape: &Tape, at: [f64; 2], k: usize) -> f64 {
    let mut ws = tape.workspace();
    ws[..2].copy_from_slice(&at);
    tape.eval(&mut ws);
    tape.output(&ws, k)
}

#[test]
fn every_rule_matches_finite_differences() {
    let cases = [
        "x^3 - 2*x*y + y^-2",
        "x / (1 + y^2)",
        "x^y",
        "sin(x*y) + cos(x - y) + tan(0.3*x)",
        "exp(-x*y) + ln(x + 3) + log(y + 3)",
        "sqrt(x^2 + y^2 + 1) + abs(x - 2*y)",
        "tanh(x*y) + atan2(y, x + 2)",
        "min(x, y^2) + max(x*y, 0.1) - sign(x)",
        "-(x - y)^2 * pi",
        "x ** 2.5 * y",
    ];
    let at = [0.7, -0.45];
    let h = 1e-6;
    for src in cases {
        let (mut g, s) = xy();
        let e = lower(&mut g, &parse(src).unwrap(), &s).unwrap();
        let dx = g.derivative(e, 0);
        let dy = g.derivative(e, 1);
        let tape = Tape::compile(&g, &[e, dx, dy], 2);
        for (k, d) in [(0, 1), (1, 2)] {
            let (mut p, mut m) = (at, at);
            p[k] += h;
            m[k] -= h;
            let fd = (eval(&tape, p, 0) - eval(&tape, m, 0)) / (2.0 * h);
            let exact = eval(&tape, at, d);
            assert!(
                (exact - fd).abs() < 1e-7 * exact.abs().max(1.0),
                "{src}: d/d{} = {exact}, finite difference {fd}",
                ["x", "y"][k]
            );
        }
    }
}

#[test]
fn dt_is_the_total_time_derivative() {
    // Variables: t (0), q (1), q_dot (2); dt(e) = ∂e/∂q q_dot + ∂e/∂t.
    let mut g = Graph::new();
    let mut s = Scope::new();
    for (k, name) in ["t", "q", "q_dot"].iter().enumerate() {
        let v = g.var(k as u32);
        s.declare(name, v);
    }
    let one = g.constant(1.0);
    let qd = g.var(2);
    s.set_time_derivative(TimeDerivative {
        seeds: vec![(0, one), (1, qd)],
        rates: vec![(2, "q_dot".into())],
    });
    let e = lower(&mut g, &parse("dt(sin(q) * t)").unwrap(), &s).unwrap();
    let expected = lower(&mut g, &parse("cos(q)*q_dot*t + sin(q)").unwrap(), &s).unwrap();
    let tape = Tape::compile(&g, &[e, expected], 3);
    let mut ws = tape.workspace();
    ws[..3].copy_from_slice(&[1.3, 0.4, -2.0]);
    tape.eval(&mut ws);
    assert!((tape.output(&ws, 0) - tape.output(&ws, 1)).abs() < 1e-15);
    let err = lower(&mut g, &parse("1 + dt(q_dot)").unwrap(), &s).unwrap_err();
    assert_eq!(
        (err.kind, err.span),
        (ErrorKind::TimeDerivative, Span::new(4, 2))
    );
}

#[test]
fn lowering_errors_are_located() {
    let (mut g, s) = xy();
    let e = lower(&mut g, &parse("x + sinh(y)").unwrap(), &s).unwrap_err();
    assert_eq!(e.kind, ErrorKind::UnknownFunction("sinh".into()));
    assert_eq!(e.span, Span::new(4, 4));
    let e = lower(&mut g, &parse("atan2(x)").unwrap(), &s).unwrap_err();
    assert_eq!((e.kind, e.span), (ErrorKind::Arity, Span::new(0, 5)));
    let e = lower(&mut g, &parse("dt(x)").unwrap(), &s).unwrap_err();
    assert_eq!(e.kind, ErrorKind::TimeDerivative);
    let e = lower(&mut g, &parse("2*x + zeta").unwrap(), &s).unwrap_err();
    assert_eq!(
        e.kind,
        ErrorKind::UnknownSymbol {
            name: "zeta".into(),
            declared: vec!["x".into(), "y".into()]
        }
    );
    assert_eq!(e.span, Span::new(6, 4));
    assert!(e.message.contains("declared: x, y"), "{}", e.message);
}

#[test]
fn shared_subexpressions_are_compiled_once() {
    // The same subexpression written twice costs nothing extra.
    let (mut g, s) = xy();
    let once = lower(&mut g, &parse("sin(x*y)^2").unwrap(), &s).unwrap();
    let n = Tape::compile(&g, &[once], 2).len();
    let twice = lower(&mut g, &parse("sin(x*y)^2 + sin(y*x)^2").unwrap(), &s).unwrap();
    assert_eq!(Tape::compile(&g, &[twice], 2).len(), n + 1);
}
