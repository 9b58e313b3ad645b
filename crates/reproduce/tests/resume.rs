//! The report as a resumable build: a run stopped after its first study leaves a readable
//! partial report with the rest pending, and resuming it gives the same summary.json as an
//! uninterrupted run, recomputing only what was missing.

use std::ops::ControlFlow;
use std::sync::Mutex;

use lacs_reproduce::{Event, Options, StudyState, reproduce};

fn read(dir: &std::path::Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap()
}

#[test]
fn a_run_stopped_after_one_study_resumes_to_the_uninterrupted_summary() {
    let root = tempfile::tempdir().unwrap();
    let (whole, parts) = (root.path().join("whole"), root.path().join("parts"));
    let opts = Options {
        only: Some("fig3"),
        ..Options::default()
    };
    let (uninterrupted, _) = reproduce(&whole, &opts, &|_| ControlFlow::Continue(())).unwrap();
    assert!(
        uninterrupted
            .studies
            .iter()
            .all(|s| s.id.starts_with("fig3") == (s.state == StudyState::Done))
    );

    let (partial, _) = reproduce(&parts, &opts, &|e| match e {
        Event::Finished { .. } => ControlFlow::Break(()),
        _ => ControlFlow::Continue(()),
    })
    .unwrap();
    assert_eq!(partial.count_studies(StudyState::Done), 1);
    assert_eq!(partial.count_studies(StudyState::Pending), 3);
    let page = read(&parts, "index.html");
    assert!(
        page.contains(">pending</span>"),
        "pending studies are shown"
    );
    assert_eq!(
        serde_json::from_str::<lacs_reproduce::Summary>(&read(&parts, "summary.json")).unwrap(),
        partial
    );

    let reused = Mutex::new(None);
    let computed = Mutex::new(Vec::new());
    let (resumed, _) = reproduce(&parts, &opts, &|e| {
        match e {
            Event::Planned { reused: r, .. } => *reused.lock().unwrap() = Some(r),
            Event::Started { study, .. } => computed.lock().unwrap().push(study.id()),
            _ => {}
        }
        ControlFlow::Continue(())
    })
    .unwrap();
    assert_eq!(*reused.lock().unwrap(), Some(1));
    assert_eq!(computed.lock().unwrap().len(), 3);
    assert_eq!(resumed, uninterrupted);
    assert_eq!(read(&parts, "summary.json"), read(&whole, "summary.json"));

    // Nothing changed: a rerun computes nothing; --force recomputes the selection.
    let started = Mutex::new(0);
    let count = |e: Event<'_>| {
        if let Event::Started { .. } = e {
            *started.lock().unwrap() += 1;
        }
        ControlFlow::Continue(())
    };
    reproduce(&parts, &opts, &count).unwrap();
    assert_eq!(*started.lock().unwrap(), 0);
    let forced = Options {
        only: Some("fig3.6"),
        force: true,
        ..opts
    };
    let (again, _) = reproduce(&parts, &forced, &count).unwrap();
    assert_eq!(*started.lock().unwrap(), 1);
    assert_eq!(again, uninterrupted, "the other studies stay in the report");
}
