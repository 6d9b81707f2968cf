//! The SVG output against what a paper needs: well-formed XML, a heat map as one embedded image with
//! vector axes and text, every tick label complete and inside the canvas (by plotters' estimate of the
//! embedded font), and the frame at the data's extent.

use janus_plot::{render, render_svg, Axis, ColorMap, Figure, Layer, Marker, PlotError, Rgb};
use roxmltree::{Document, Node};

/// A `n x n` heat map over [-5, 2.5] x [-3.75, 3.75] with values from -17.2 to -1.6 and a colour bar.
fn field(n: usize) -> Figure {
    let (x0, x1, y0, y1) = (-5.0, 2.5, -3.75, 3.75);
    let xe: Vec<f64> = (0..=n)
        .map(|i| x0 + (x1 - x0) * i as f64 / n as f64)
        .collect();
    let ye: Vec<f64> = (0..=n)
        .map(|i| y0 + (y1 - y0) * i as f64 / n as f64)
        .collect();
    let mut values = Vec::with_capacity(n * n);
    for j in 0..n {
        for i in 0..n {
            let (x, y) = (0.5 * (xe[i] + xe[i + 1]), 0.5 * (ye[j] + ye[j + 1]));
            let d = ((x + 3.86f64).powi(2) + y * y).sqrt();
            values.push(if x * x + y * y < 1.0 {
                f64::NAN
            } else {
                -17.2 + 15.6 * (d / 7.0).min(1.0)
            });
        }
    }
    let mut f = Figure::new(
        "a field",
        Axis::linear("x / a"),
        Axis::linear("y / a (along phi-hat)"),
    );
    f.equal_aspect = true;
    f.push(Layer::HeatMap {
        x_edges: xe,
        y_edges: ye,
        values,
        colormap: ColorMap::Viridis,
        range: Some((-17.2, -1.6)),
        label: "(C - C_inf) / C0".into(),
    });
    f
}

fn attr(n: Node, name: &str) -> f64 {
    n.attribute(name)
        .and_then(|v| v.parse().ok())
        .unwrap_or(f64::NAN)
}

fn text_of(n: Node) -> String {
    n.text().unwrap_or_default().trim().to_string()
}

/// The horizontal extent of a `<text>` element, from plotters' layout of the embedded font at the
/// element's size (the SVG backend writes `font-size` as the pixel size / 1.24).
fn text_extent(n: Node) -> (f64, f64) {
    let px = attr(n, "font-size") * 1.24;
    let style = plotters::style::TextStyle::from(("sans-serif", px));
    let (w, h) = style.font.box_size(&text_of(n)).unwrap_or((0, 0));
    let (x, w, h) = (attr(n, "x"), f64::from(w), f64::from(h));
    if n.attribute("transform").is_some() {
        // Rotated by 270 degrees about (x, y): the text's height lies along x, its top at x.
        return (x, x + h);
    }
    match n.attribute("text-anchor") {
        Some("middle") => (x - 0.5 * w, x + 0.5 * w),
        Some("end") => (x - w, x),
        _ => (x, x + w),
    }
}

#[test]
fn a_heat_map_is_one_image_with_vector_axes() -> Result<(), PlotError> {
    let svg = render_svg(&field(200), 700, 700)?;
    let doc = Document::parse(&svg).expect("well-formed XML");
    let images: Vec<Node> = doc
        .descendants()
        .filter(|n| n.has_tag_name("image"))
        .collect();
    // The heat map and the colour bar's gradient, each one image, not one rectangle per cell.
    assert_eq!(images.len(), 2);
    let rects = doc.descendants().filter(|n| n.has_tag_name("rect")).count();
    assert!(rects < 20, "{rects} rectangles");
    assert!(svg.len() < 150_000, "{} bytes", svg.len());
    for im in &images {
        let href = im
            .attribute(("http://www.w3.org/1999/xlink", "href"))
            .expect("xlink:href");
        // base64 of the PNG signature 89 50 4E 47 0D 0A 1A 0A.
        assert!(href.starts_with("data:image/png;base64,iVBORw0KGgo"));
    }
    // The heat map fills the frame, which is the data's extent: the x tick labels sit where the
    // linear map of [-5, 2.5] onto the image's columns puts them, to a pixel.
    let heat = images[0];
    let (left, width) = (attr(heat, "x"), attr(heat, "width"));
    let (top, height) = (attr(heat, "y"), attr(heat, "height"));
    assert!(
        ((width / height) - 1.0).abs() < 2.0 / width,
        "{width} x {height}"
    );
    let mut checked = 0;
    for t in doc.descendants().filter(|n| n.has_tag_name("text")) {
        let below = attr(t, "y") > top + height && attr(t, "y") < top + height + 30.0;
        if let (true, Ok(v)) = (below, text_of(t).parse::<f64>()) {
            let expect = left + (v + 5.0) / 7.5 * (width - 1.0);
            assert!(
                (attr(t, "x") - expect).abs() <= 1.0,
                "tick {v} at {}",
                attr(t, "x")
            );
            checked += 1;
        }
    }
    assert!(checked >= 5, "{checked} x tick labels");
    Ok(())
}

#[test]
fn every_label_is_complete_and_inside_the_canvas() -> Result<(), PlotError> {
    for (w, h) in [(700, 700), (900, 900), (500, 420), (1200, 500)] {
        let pic = render(&field(60), w, h)?;
        let doc = Document::parse(&pic.svg).expect("well-formed XML");
        let texts: Vec<Node> = doc
            .descendants()
            .filter(|n| n.has_tag_name("text"))
            .collect();
        for t in &texts {
            let (a, b) = text_extent(*t);
            assert!(
                a >= 0.0 && b <= f64::from(w),
                "{w} x {h}: `{}` spans [{a}, {b}]",
                text_of(*t)
            );
        }
        // The colour bar's labels: right of the heat map, left-aligned, whole integers (steps of 1, 2
        // or 5 in [-17.2, -1.6]: "-16", never a cut "-1"), every multiple of the step in the range.
        let heat = doc
            .descendants()
            .find(|n| n.has_tag_name("image"))
            .expect("heat map");
        let right = attr(heat, "x") + attr(heat, "width");
        let bar: Vec<String> = texts
            .iter()
            .filter(|t| attr(**t, "x") > right && t.attribute("transform").is_none())
            .map(|t| text_of(*t))
            .collect();
        let v: Vec<i64> = bar.iter().filter_map(|t| t.parse().ok()).collect();
        assert!(v.len() >= 3 && v.len() == bar.len(), "{w} x {h}: {bar:?}");
        let step = (v[1] - v[0]).abs();
        assert!([1, 2, 5].contains(&step), "{w} x {h}: {bar:?}");
        let expect: Vec<String> = (-17..=-2)
            .filter(|k: &i64| k % step == 0)
            .map(|k| k.to_string())
            .collect();
        assert_eq!(bar, expect, "{w} x {h}");
        // Nothing is drawn into the PNG's last columns (a label running off the canvas would be).
        let decoder = png::Decoder::new(pic.png.as_slice());
        let mut reader = decoder.read_info().expect("PNG header");
        let mut rgb = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut rgb).expect("PNG data");
        let stride = info.line_size;
        for row in rgb.chunks(stride) {
            assert!(row[stride - 9..].iter().all(|&b| b == 255), "{w} x {h}");
        }
    }
    Ok(())
}

#[test]
fn the_frame_is_the_data_extent() -> Result<(), PlotError> {
    // A portrait-like figure: markers at two opposite corners of the data; the mesh lines span the
    // frame, whose corners must be those markers.
    let mut f = Figure::new(
        "portrait",
        Axis::linear("Theta / pi"),
        Axis::linear("R / a"),
    );
    f.push(Layer::Line {
        points: vec![(-1.0, 1.0), (0.3, 7.0), (1.0, 12.0)],
        color: Rgb::BLUE,
        width: 2,
        label: None,
    });
    f.push(Layer::Markers {
        points: vec![(-1.0, 1.0), (1.0, 12.0)],
        marker: Marker::Square,
        color: Rgb::RED,
        size: 3,
        filled: true,
        label: None,
    });
    let svg = render_svg(&f, 900, 700)?;
    let doc = Document::parse(&svg).expect("well-formed XML");
    let lines: Vec<Node> = doc
        .descendants()
        .filter(|n| n.has_tag_name("line") && n.attribute("stroke") == Some("#EBEBEB"))
        .collect();
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for l in &lines {
        for (x, y) in [("x1", "y1"), ("x2", "y2")] {
            x0 = x0.min(attr(*l, x));
            x1 = x1.max(attr(*l, x));
            y0 = y0.min(attr(*l, y));
            y1 = y1.max(attr(*l, y));
        }
    }
    let centres: Vec<(f64, f64)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("polygon") && n.attribute("fill") == Some("#D62728"))
        .map(|p| {
            let pts: Vec<f64> = p
                .attribute("points")
                .unwrap_or_default()
                .split([' ', ','])
                .filter_map(|v| v.parse().ok())
                .collect();
            let n = (pts.len() / 2) as f64;
            let sx: f64 = pts.iter().step_by(2).sum();
            let sy: f64 = pts.iter().skip(1).step_by(2).sum();
            (sx / n, sy / n)
        })
        .collect();
    assert_eq!(centres.len(), 2, "{centres:?}");
    // (-1, 1) is the bottom-left corner, (1, 12) the top-right one, to a pixel (the square's
    // closing vertex shifts the mean by a third of a pixel).
    let near = |a: f64, b: f64| (a - b).abs() <= 1.5;
    assert!(
        near(centres[0].0, x0) && near(centres[0].1, y1),
        "{centres:?} vs x {x0}..{x1}, y {y0}..{y1}"
    );
    assert!(
        near(centres[1].0, x1) && near(centres[1].1, y0),
        "{centres:?} vs x {x0}..{x1}, y {y0}..{y1}"
    );
    Ok(())
}
