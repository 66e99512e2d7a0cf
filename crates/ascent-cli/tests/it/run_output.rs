//! `ascent run --out DIR` on the seed case: every figure as valid SVG and PNG, and a
//! self-contained `report.html` with the summary's numbers, the timeline and all figures.

use std::path::Path;

use assert_cmd::Command;

use ascent_cli::figures::FIGURE_NAMES as FIGURES;

fn run_seed(dir: &Path) -> std::process::Output {
    Command::cargo_bin("ascent")
        .unwrap()
        .args(["run", "--out"])
        .arg(dir)
        .assert()
        .success()
        .get_output()
        .clone()
}

#[test]
fn every_figure_is_written_as_parseable_svg_and_decodable_png() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let output = run_seed(&dir);
    // stderr is not a terminal here: no progress bar, nothing at all.
    assert!(
        output.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    for name in FIGURES {
        let svg = std::fs::read_to_string(dir.join(format!("{name}.svg"))).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{name}.svg: {e}"));
        assert_eq!(doc.root_element().tag_name().name(), "svg", "{name}");
        assert!(
            doc.descendants().filter(|n| n.has_tag_name("text")).count() > 10,
            "{name}"
        );

        let png = std::fs::File::open(dir.join(format!("{name}.png"))).unwrap();
        let mut reader = png::Decoder::new(std::io::BufReader::new(png))
            .read_info()
            .unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (1200, 800), "{name}.png");
        // Not blank: a good share of the pixels is not the white background.
        let inked = buf[..info.buffer_size()]
            .chunks(3)
            .filter(|p| p != &[255, 255, 255])
            .count();
        assert!(inked > 10_000, "{name}.png has {inked} drawn pixels");
    }
    // No temporary files are left behind.
    for entry in std::fs::read_dir(&dir).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        assert!(!name.starts_with('.'), "left over: {name}");
    }
}

/// The text of the `<td>` cells of the row whose first cell is `<code>key</code>`.
fn summary_cell<'a>(html: &'a str, key: &str) -> &'a str {
    let row = format!("<tr><td><code>{key}</code></td><td");
    let start = html
        .find(&row)
        .unwrap_or_else(|| panic!("no row for {key}"));
    let rest = &html[start + row.len()..];
    let open = rest.find('>').unwrap() + 1;
    let close = rest.find("</td>").unwrap();
    &rest[open..close]
}

/// HTML escaping of the five markup characters, to compare text with the page.
fn report_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&#39;")
}

#[test]
fn report_is_one_offline_page_with_the_summary_timeline_scenario_and_figures() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    run_seed(&dir);
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.trim_end().ends_with("</html>"));

    // Self-contained: no scripts, no external resources; the only URL is the SVG namespace.
    assert!(!html.contains("<script"), "no JavaScript");
    for attr in ["src=", "<link", "@import", "url("] {
        assert!(!html.contains(attr), "external resource: {attr}");
    }
    let urls: Vec<&str> = html.matches("http").collect();
    let namespaces = html.matches("xmlns=\"http://www.w3.org/2000/svg\"").count();
    assert_eq!(urls.len(), namespaces, "only SVG namespaces may name a URL");

    // Every figure inlined once, each a well-formed SVG document.
    assert_eq!(namespaces, FIGURES.len());
    for name in FIGURES {
        let start = html.find(&format!("<figure id=\"{name}\">")).unwrap();
        let svg_start = start + html[start..].find("<svg").unwrap();
        let svg_end = svg_start + html[svg_start..].find("</svg>").unwrap() + "</svg>".len();
        roxmltree::Document::parse(&html[svg_start..svg_end])
            .unwrap_or_else(|e| panic!("inlined {name}: {e}"));
    }

    // The summary table holds summary.json's values with the same text: compared with the
    // file's own lines (`  "key": value,`), since parsing a float back may round it.
    let summary = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    let mut keys = 0;
    for line in summary.lines().filter(|l| l.starts_with("  \"")) {
        let (key, value) = line.trim().split_once(": ").unwrap();
        let key: String = serde_json::from_str(key).unwrap();
        let value = value.trim_end_matches(',');
        let expected = match serde_json::from_str::<String>(value) {
            Ok(text) => text,
            Err(_) => value.to_string(),
        };
        assert_eq!(summary_cell(&html, &key), report_escape(&expected), "{key}");
        keys += 1;
    }
    assert!(keys > 30, "{keys}");
    assert!(html.contains("546.175"), "SECO time in the timeline");

    // The timeline: one row per line of events.csv, with its time and mass to 3 decimals.
    let events = std::fs::read_to_string(dir.join("events.csv")).unwrap();
    let timeline_start = html.find("<table id=\"timeline\">").unwrap();
    let timeline =
        &html[timeline_start..timeline_start + html[timeline_start..].find("</table>").unwrap()];
    let mut rows = 0;
    for line in events.lines().skip(1) {
        let fields: Vec<&str> = line.split(',').collect();
        let time: f64 = fields[0].parse().unwrap();
        let mass: f64 = fields[7].parse().unwrap();
        assert!(timeline.contains(&format!("{time:.3}")), "{line}");
        assert!(timeline.contains(&format!("{mass:.3}")), "{line}");
        rows += 1;
    }
    assert_eq!(timeline.matches("<tr>").count(), rows + 1);

    // The scenario as flown, escaped as text.
    let scenario = std::fs::read_to_string(dir.join("scenario.toml")).unwrap();
    let first_line = scenario.lines().find(|l| l.contains('=')).unwrap();
    assert!(html.contains(&report_escape(first_line)), "{first_line}");
    // The outcome in words.
    assert!(html.contains("orbit reached"));
}

#[test]
fn quiet_and_json_still_write_every_file() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    Command::cargo_bin("ascent")
        .unwrap()
        .args(["run", "--quiet", "--json", "--out"])
        .arg(&dir)
        .assert()
        .success()
        .stderr("");
    let count = std::fs::read_dir(&dir).unwrap().count();
    assert_eq!(count, 4 + 2 * FIGURES.len() + 1);
}
