//! `lacs reproduce` end to end: a run killed (SIGKILL) after its first study resumes to the
//! same summary.json as an uninterrupted run, and the report reads as words (no `inf`, no debug
//! text) and renders in a 1280 px window in headless Chromium (that part skipped with a notice
//! when Chromium is not installed).

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
#[allow(dead_code)] // `json` is for the other test files
mod common;
use common::{assert_exit, lacs};

fn finished_studies(out: &Path) -> usize {
    std::fs::read_dir(out.join("studies")).map_or(0, |d| {
        d.flatten()
            .filter(|e| e.file_name().to_string_lossy().ends_with(".json"))
            .count()
    })
}

#[test]
fn a_killed_reproduce_resumes_to_the_same_summary() {
    let dir = tempfile::tempdir().unwrap();
    let (whole, killed) = (dir.path().join("whole"), dir.path().join("killed"));
    let o = lacs(&[
        "reproduce",
        "--only",
        "fig4",
        "--out",
        whole.to_str().unwrap(),
    ]);
    assert_exit(&o, 0, "uninterrupted run");

    let mut child = Command::new(env!("CARGO_BIN_EXE_lacs"))
        .args(["reproduce", "--only", "fig4", "--out"])
        .arg(&killed)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(120);
    while finished_studies(&killed) == 0 && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let at_kill = finished_studies(&killed);
    assert!(
        (1..5).contains(&at_kill),
        "killed after {at_kill} of 5 studies (the kill must land mid-run)"
    );
    let partial: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(killed.join("summary.json")).unwrap())
            .unwrap();
    assert!(
        partial["studies"]
            .as_array()
            .unwrap()
            .iter()
            .any(|s| s["state"] == "pending")
    );

    let o = lacs(&[
        "reproduce",
        "--only",
        "fig4",
        "--out",
        killed.to_str().unwrap(),
    ]);
    assert_exit(&o, 0, "resumed run");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains(&format!("{at_kill} reused")),
        "the finished studies are reused: {stderr}"
    );
    assert_eq!(
        std::fs::read_to_string(killed.join("summary.json")).unwrap(),
        std::fs::read_to_string(whole.join("summary.json")).unwrap()
    );
    let stale: Vec<_> = std::fs::read_dir(killed.join("studies"))
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp-"))
        .collect();
    assert!(stale.is_empty(), "temporaries left: {stale:?}");
}

#[test]
fn list_prints_every_study_with_both_resolutions_and_costs() {
    let o = lacs(&["reproduce", "--list"]);
    assert_exit(&o, 0, "");
    let text = String::from_utf8_lossy(&o.stdout);
    for id in ["fig2.3", "fig4.4", "fig2.7", "sec6.9-bandwidth"] {
        assert!(
            text.lines().any(|l| l.starts_with(id)),
            "{id} missing:\n{text}"
        );
    }
    assert_eq!(text.matches("default: ").count(), 23);
    assert_eq!(text.matches("--full:  ").count(), 23);
    assert!(text.contains(" s "), "costs in seconds");
}

/// The Chromium binary, if installed.
fn chromium() -> Option<String> {
    ["chromium", "chromium-browser", "google-chrome"]
        .into_iter()
        .find(|c| {
            Command::new(c)
                .arg("--version")
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .status()
                .is_ok_and(|s| s.success())
        })
        .map(str::to_string)
}

/// A page that loads the report in a 1280 px frame and writes what it measured into its own
/// DOM: the right edge of the widest table, the page's scroll width, the figures that did not
/// render (no size, or an image that failed) and the widths of the widest and narrowest figure.
const PROBE: &str = r#"<!DOCTYPE html><html><body style="margin:0">
<iframe id="f" src="index.html" style="width:1280px;height:800px;border:0"></iframe>
<pre id="result">pending</pre>
<script>
document.getElementById('f').addEventListener('load', function () {
  var d = this.contentDocument, right = 0, broken = [];
  d.querySelectorAll('table').forEach(function (t) {
    right = Math.max(right, t.getBoundingClientRect().right);
  });
  var widths = [];
  d.querySelectorAll('figure').forEach(function (f, i) {
    var g = f.querySelector('svg, img'), r = g ? g.getBoundingClientRect() : null;
    if (!g || r.width < 100 || r.height < 50 || (g.tagName === 'IMG' && !g.naturalWidth)) broken.push(i);
    if (g) widths.push(r.width);
  });
  document.getElementById('result').textContent = JSON.stringify({
    tables: d.querySelectorAll('table').length,
    figures: d.querySelectorAll('figure').length,
    right: right,
    scrollWidth: d.documentElement.scrollWidth,
    viewport: d.documentElement.clientWidth,
    broken: broken,
    widest: Math.max.apply(null, widths),
    narrowest: Math.min.apply(null, widths)
  });
});
</script></body></html>"#;

/// The words of the page outside its inline SVG figures and its tags.
fn page_words(html: &str) -> Vec<String> {
    let mut text = String::new();
    let mut rest = html;
    while let Some(start) = rest.find("<svg") {
        text.push_str(&rest[..start]);
        rest = rest[start..]
            .find("</svg>")
            .map_or("", |end| &rest[start + end + 6..]);
    }
    text.push_str(rest);
    let mut plain = String::new();
    let mut in_tag = false;
    for c in text.chars() {
        match c {
            '<' => in_tag = true,
            '>' => {
                in_tag = false;
                plain.push(' ');
            }
            c if !in_tag => plain.push(c),
            _ => {}
        }
    }
    plain
        .split(|c: char| !(c.is_alphanumeric() || c == '(' || c == ':'))
        .filter(|w| !w.is_empty())
        .map(str::to_string)
        .collect()
}

#[test]
fn the_report_fits_a_1280_px_window_in_headless_chromium() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rep");
    // Fig 2.4 has runs that never settle: they read as words, never as `inf` or debug text.
    let o = lacs(&[
        "reproduce",
        "--only",
        "fig2.4",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_exit(&o, 0, "reproduce");
    // Sec 3.1 has three figures, so one sits alone in its row.
    let o = lacs(&[
        "reproduce",
        "--only",
        "sec3.1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_exit(&o, 0, "reproduce");
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(html.contains("id=\"fig2.4\"") && html.contains("id=\"sec3.1\""));
    assert!(html.contains("never"), "the unsettled runs are in the page");
    let words = page_words(&html);
    assert!(words.len() > 500, "{} words", words.len());
    for bad in ["inf", "NaN", "None", "Some(", "Ok(", "Err("] {
        assert!(
            !words
                .iter()
                .any(|w| w == bad || w.starts_with(bad) && bad.ends_with('(')),
            "`{bad}` in the report's text"
        );
    }
    let Some(browser) = chromium() else {
        eprintln!("notice: Chromium is not installed; the browser test of the report is skipped");
        return;
    };
    std::fs::write(out.join("probe.html"), PROBE).unwrap();
    let dom = Command::new(&browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--allow-file-access-from-files",
            "--window-size=1280,800",
            "--virtual-time-budget=10000",
            "--dump-dom",
        ])
        .arg(format!("file://{}", out.join("probe.html").display()))
        .output()
        .unwrap();
    let dom = String::from_utf8_lossy(&dom.stdout);
    let start = dom.find("<pre id=\"result\">").expect("probe page dumped") + 17;
    let end = start + dom[start..].find("</pre>").unwrap();
    let m: serde_json::Value = serde_json::from_str(&dom[start..end].replace("&quot;", "\""))
        .unwrap_or_else(|e| panic!("probe result {:?}: {e}", &dom[start..end]));
    assert!(m["tables"].as_u64().unwrap() >= 1, "{m}");
    assert!(m["figures"].as_u64().unwrap() >= 1, "{m}");
    let viewport = m["viewport"].as_f64().unwrap();
    assert!(viewport > 1200.0 && viewport <= 1280.0, "{m}");
    assert!(
        m["right"].as_f64().unwrap() <= viewport,
        "table wider than the window: {m}"
    );
    assert!(
        m["scrollWidth"].as_f64().unwrap() <= viewport,
        "page scrolls sideways: {m}"
    );
    assert_eq!(
        m["broken"],
        serde_json::json!([]),
        "figures that did not render: {m}"
    );
    let (widest, narrowest) = (
        m["widest"].as_f64().unwrap(),
        m["narrowest"].as_f64().unwrap(),
    );
    assert!(
        widest - narrowest <= 2.0 && widest <= 0.55 * viewport,
        "figures two to a row, all at one scale: {m}"
    );
}
