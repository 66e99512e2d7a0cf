//! The plotting module end to end: every kind of chart renders to valid SVG and PNG, the text
//! a reader needs is in the picture, and clipped curves stay inside the plotting area.
//!
//! Set `ASCENT_PLOT_GALLERY=DIR` to also write the pictures there, to look at them.

use ascent_cli::plot::{
    AxisRange, Chart, Disc, Figure, LegendPosition, Marker, Rgb, Series, Shape, Side, histogram,
    to_png, to_svg,
};

fn circle(r: f64, n: usize) -> Vec<(f64, f64)> {
    (0..=n)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / n as f64;
            (r * a.cos(), r * a.sin())
        })
        .collect()
}

/// One figure of each kind the commands use.
fn gallery() -> Vec<(&'static str, Figure)> {
    let t: Vec<f64> = (0..=600).map(f64::from).collect();
    let lines = Chart::new("Time (s)", "Altitude (km)")
        .series(Series::line(
            "stage 1",
            Rgb::BLUE,
            t.iter().map(|&t| (t, 2e-3 * t * t)).collect(),
        ))
        .series(Series::dashed(
            "target",
            Rgb::BLACK,
            vec![(0.0, 200.0), (600.0, 200.0)],
        ))
        .marker(Marker::new("MECO", (332.7, 221.4), Rgb::RED).callout("MECO 332.7 s", Side::Left))
        .marker(
            Marker::new("SECO", (546.2, 596.6), Rgb::PURPLE)
                .shape(Shape::Diamond)
                .callout("SECO", Side::Below),
        )
        .legend(Some(LegendPosition::UpperLeft))
        .y_range(AxisRange::FromZero);

    let orbit = Chart::new("x (km)", "y (km)")
        .disc(Disc {
            label: "Mars".into(),
            centre: (0.0, 0.0),
            radius: 3396.19,
            fill: Rgb(232, 160, 130),
            edge: Rgb(170, 70, 40),
        })
        .series(Series::dashed("orbit", Rgb::GREY, circle(3596.19, 720)))
        .marker(Marker::new("pad", (0.0, 3396.19), Rgb::RED).shape(Shape::Triangle))
        .equal_aspect();

    let zoom = orbit
        .clone()
        .x_range(AxisRange::Fixed(-200.0, 1200.0))
        .y_range(AxisRange::Fixed(3100.0, 3700.0));

    // Deterministic "dispersions": a Lissajous cloud.
    let cloud: Vec<(f64, f64)> = (0..400)
        .map(|i| {
            let s = f64::from(i);
            (
                196.0 + 4.0 * (0.37 * s).sin(),
                203.0 + 3.0 * (0.53 * s).cos(),
            )
        })
        .collect();
    let failed: Vec<(f64, f64)> = vec![(190.0, 199.0), (191.0, 201.0)];
    let scatter = Chart::new("Periapsis altitude (km)", "Apoapsis altitude (km)")
        .series(Series::scatter("orbit", Rgb::BLUE, cloud.clone()))
        .series(Series::scatter("failed", Rgb::RED, failed).shape(Shape::Cross));
    let periapses: Vec<f64> = cloud.iter().map(|p| p.0).collect();
    let apoapses: Vec<f64> = cloud.iter().map(|p| p.1).collect();
    let hist = |label: &str, v: &[f64], c: Rgb| {
        Chart::new(format!("{label} (km)"), "Runs")
            .title(label.to_string())
            .series(Series::bars("", c, histogram(v, 20)))
            .y_range(AxisRange::FromZero)
            .legend(None)
    };

    vec![
        ("lines", Figure::single("Lines, dashes, markers", lines)),
        ("orbit", Figure::single("Equal aspect with a disc", orbit)),
        (
            "zoom",
            Figure::single("Zoomed: clipped disc and orbit", zoom),
        ),
        ("scatter", Figure::single("Scatter", scatter)),
        (
            "histograms",
            Figure::grid(
                "Histograms in panels",
                vec![
                    hist("Periapsis altitude", &periapses, Rgb::BLUE),
                    hist("Apoapsis altitude", &apoapses, Rgb::GREEN),
                ],
                2,
            ),
        ),
    ]
}

/// All `<text>` contents of an SVG document.
fn svg_texts(doc: &roxmltree::Document) -> Vec<String> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or_default().trim().to_string())
        .collect()
}

#[test]
fn every_kind_of_chart_renders_to_valid_svg_and_png() {
    let out = std::env::var_os("ASCENT_PLOT_GALLERY").map(std::path::PathBuf::from);
    for (name, figure) in gallery() {
        let svg = to_svg(&figure).unwrap();
        let png = to_png(&figure).unwrap();
        if let Some(dir) = &out {
            std::fs::create_dir_all(dir).unwrap();
            std::fs::write(dir.join(format!("{name}.svg")), &svg).unwrap();
            std::fs::write(dir.join(format!("{name}.png")), &png).unwrap();
        }
        let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{name}: {e}"));
        let root = doc.root_element();
        assert_eq!(root.attribute("width"), Some("1200"), "{name}");
        assert_eq!(root.attribute("height"), Some("800"), "{name}");
        let texts = svg_texts(&doc);
        assert!(texts.contains(&figure.title), "{name}: title missing");
        for chart in &figure.charts {
            assert!(texts.contains(&chart.x.label), "{name}: x label missing");
            assert!(texts.contains(&chart.y.label), "{name}: y label missing");
            let labelled = chart.series.iter().map(|s| &s.label);
            for label in labelled.chain(chart.markers.iter().map(|m| &m.label)) {
                if !label.is_empty() && chart.legend.is_some() {
                    assert!(
                        texts.contains(label),
                        "{name}: legend entry {label} missing"
                    );
                }
            }
            for m in &chart.markers {
                if let Some(c) = &m.callout {
                    assert!(
                        texts.contains(&c.text),
                        "{name}: callout {} missing",
                        c.text
                    );
                }
            }
        }

        let decoder = png::Decoder::new(std::io::Cursor::new(&png));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (1200, 800), "{name}");
        // The first series' colour is drawn somewhere.
        let c = figure.charts[0]
            .series
            .first()
            .map(|s| s.colour)
            .unwrap_or(Rgb::BLACK);
        let drawn = buf[..info.buffer_size()]
            .chunks(3)
            .filter(|p| p[0] == c.0 && p[1] == c.1 && p[2] == c.2)
            .count();
        assert!(
            drawn > 50,
            "{name}: {drawn} pixels of the first series' colour"
        );
    }
}

#[test]
fn curves_outside_a_fixed_range_are_clipped_to_the_plotting_area() {
    // The zoomed orbit: the disc and the circle of radius 3596 km run far outside the window.
    // Every vertex of every coloured polyline and polygon must lie inside the plotting area,
    // the extent of the grid lines (axes and tick marks are black and sit on or outside it).
    let (_, figure) = gallery().into_iter().find(|(n, _)| *n == "zoom").unwrap();
    let svg = to_svg(&figure).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let num = |n: &roxmltree::Node, a: &str| n.attribute(a).and_then(|v| v.parse::<f64>().ok());
    let grid: Vec<(f64, f64)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("line") && n.attribute("stroke") == Some("#C8C8C8"))
        .flat_map(|n| {
            let p = |x, y| (num(&n, x).unwrap(), num(&n, y).unwrap());
            [p("x1", "y1"), p("x2", "y2")]
        })
        .collect();
    let extent = |f: fn(&(f64, f64)) -> f64| {
        grid.iter()
            .map(f)
            .fold((f64::MAX, f64::MIN), |a, v| (a.0.min(v), a.1.max(v)))
    };
    let ((x0, x1), (y0, y1)) = (extent(|p| p.0), extent(|p| p.1));
    assert!(x1 - x0 > 900.0 && y1 - y0 > 550.0, "{x0} {x1} {y0} {y1}");
    let mut checked = 0;
    for n in doc.descendants().filter(|n| {
        (n.has_tag_name("polyline") || n.has_tag_name("polygon"))
            && n.attribute("stroke").or(n.attribute("fill")) != Some("#000000")
    }) {
        for p in n.attribute("points").unwrap_or_default().split_whitespace() {
            let (x, y) = p.split_once(',').unwrap();
            let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
            assert!(
                x >= x0 - 1.0 && x <= x1 + 1.0 && y >= y0 - 1.0 && y <= y1 + 1.0,
                "({x}, {y})"
            );
            checked += 1;
        }
    }
    assert!(checked > 200, "{checked}");
}
