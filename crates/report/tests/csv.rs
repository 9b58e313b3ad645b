//! CSV output: header, number format, byte-identical output, shape errors.

use lacs_report::ReportError;
use lacs_report::csv_out::{format_f64, write_columns};

fn names(names: &[&str]) -> Vec<String> {
    names.iter().map(|s| (*s).to_owned()).collect()
}

#[test]
fn writes_header_and_rows_in_a_fixed_format() {
    let header = names(&["t_s", "q1_rad", "u_N_m"]);
    let columns = vec![
        vec![0.0, 0.1, 0.2],
        vec![1.0, -2.5e-7, f64::NAN],
        vec![f64::INFINITY, f64::NEG_INFINITY, 1e300],
    ];
    let csv = write_columns(&header, &columns).unwrap();
    assert_eq!(
        csv,
        "t_s,q1_rad,u_N_m\n0,1,inf\n0.1,-2.5e-7,-inf\n0.2,NaN,1e300\n"
    );
}

#[test]
fn identical_input_gives_identical_bytes_and_values_round_trip() {
    let t: Vec<f64> = (0..1000).map(|i| f64::from(i) * 0.001).collect();
    let y: Vec<f64> = t.iter().map(|t| (7.0 * t).sin() * 1e-6).collect();
    let header = names(&["t_s", "y_m"]);
    let a = write_columns(&header, &[t.clone(), y.clone()]).unwrap();
    let b = write_columns(&header, &[t.clone(), y.clone()]).unwrap();
    assert_eq!(a.as_bytes(), b.as_bytes());
    for (line, (ti, yi)) in a.lines().skip(1).zip(t.iter().zip(&y)) {
        let (ts, ys) = line.split_once(',').unwrap();
        assert_eq!(ts.parse::<f64>().unwrap().to_bits(), ti.to_bits());
        assert_eq!(ys.parse::<f64>().unwrap().to_bits(), yi.to_bits());
    }
    assert_eq!(a.lines().count(), 1001);
}

#[test]
fn names_with_separators_are_quoted() {
    let csv = write_columns(&names(&["a,b", "say \"hi\""]), &[vec![1.0], vec![2.0]]).unwrap();
    assert_eq!(csv, "\"a,b\",\"say \"\"hi\"\"\"\n1,2\n");
}

#[test]
fn shape_errors_are_reported() {
    assert!(matches!(
        write_columns(&names(&["a", "b"]), &[vec![1.0]]),
        Err(ReportError::ColumnCount {
            names: 2,
            columns: 1
        })
    ));
    let err = write_columns(&names(&["t_s", "q_rad"]), &[vec![1.0, 2.0], vec![1.0]]).unwrap_err();
    assert!(matches!(
        err,
        ReportError::ColumnLength {
            expected: 2,
            found: 1,
            ..
        }
    ));
    assert!(err.to_string().contains("q_rad"));
    assert!(matches!(
        write_columns(&[], &[]),
        Err(ReportError::Header { .. })
    ));
    assert!(matches!(
        write_columns(&names(&["t", "t"]), &[vec![], vec![]]),
        Err(ReportError::Header { .. })
    ));
    assert!(matches!(
        write_columns(&names(&[""]), &[vec![]]),
        Err(ReportError::Header { .. })
    ));
}

#[test]
fn zero_rows_give_just_the_header() {
    assert_eq!(write_columns(&names(&["t_s"]), &[vec![]]).unwrap(), "t_s\n");
    assert_eq!(format_f64(-0.0), "-0");
}
