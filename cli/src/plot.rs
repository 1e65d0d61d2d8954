//! Line plots (hysteresis loops, time traces, peak force vs a swept value) rendered in memory
//! as SVG or PNG with plotters, for the `tensioner` commands and for the figures of
//! `docs/validation.md` (`tools/`, through this crate's library). Text is drawn with a DejaVu
//! Sans subset compiled into the binary (`cli/assets/`), so plots look the same with or
//! without system fonts.

use anyhow::{anyhow, bail, Result};
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use std::ops::Range;
use std::path::Path;
use std::sync::Once;

/// DejaVu Sans, ASCII plus a few symbols (see `cli/assets/README.md`).
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans-subset.ttf");

/// The family name every text style here uses.
const FAMILY: &str = "sans-serif";

/// Image format, from the file name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics.
    Svg,
    /// Portable network graphics (bitmap).
    Png,
}

/// The format a plot file's extension asks for.
pub fn format_of(path: &Path) -> Result<Format> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .as_deref()
    {
        Some("svg") => Ok(Format::Svg),
        Some("png") => Ok(Format::Png),
        _ => bail!("{}: plot files must end in .svg or .png", path.display()),
    }
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Mark {
    /// A line through the points.
    #[default]
    Line,
    /// A line with a dot on each point.
    LinePoints,
    /// Dots only.
    Points,
    /// A dashed line (reference values).
    Dashed,
    /// Crosses only (reference values).
    Crosses,
}

/// One curve.
#[derive(Clone, Debug, Default)]
pub struct Series {
    /// Legend entry (none: not in the legend).
    pub label: Option<String>,
    /// Points in plot units.
    pub points: Vec<(f64, f64)>,
    /// Line, dots or both.
    pub mark: Mark,
    /// Colour; default: the next one of the palette.
    pub color: Option<RGBColor>,
}

impl Series {
    /// A labelled line in `color`.
    pub fn line(label: &str, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Series {
            label: Some(label.into()),
            points,
            mark: Mark::Line,
            color: Some(color),
        }
    }
}

/// Where a panel's legend goes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Legend {
    /// Inside a hysteresis loop's empty upper left.
    #[default]
    UpperLeft,
    /// Above the quiet middle of a cycle's time trace.
    UpperMiddle,
}

/// One set of axes.
#[derive(Clone, Debug, Default)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Fixed y range; default: the data's, padded.
    pub y_range: Option<(f64, f64)>,
    pub legend: Legend,
    /// A logarithmic x axis (for values swept with `--log`); the x values must be positive.
    pub x_log: bool,
}

/// Text sizes, margins and line patterns of a figure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Style {
    /// Panel titles (px).
    pub caption: u32,
    /// Tick labels and legend entries (px).
    pub labels: u32,
    /// Axis descriptions (px).
    pub axis: u32,
    /// Space around each panel (px).
    pub margin: u32,
    /// Height of the x axis' label area and width of the y axis' (px).
    pub label_areas: (u32, u32),
    /// Colour of the light grid lines.
    pub grid: RGBColor,
    /// Dash and gap of a dashed line, then of its legend sample (px).
    pub dashes: [(u32, u32); 2],
}

impl Style {
    /// Figures of their own (the commands' `--plot` files).
    pub const STANDALONE: Style = Style {
        caption: 20,
        labels: 14,
        axis: 16,
        margin: 14,
        label_areas: (44, 70),
        grid: RGBColor(238, 238, 238),
        dashes: [(8, 5), (6, 3)],
    };

    /// Dense multi-panel figures of the validation report, a little smaller.
    pub const REPORT: Style = Style {
        caption: 18,
        labels: 13,
        axis: 14,
        margin: 12,
        label_areas: (42, 64),
        grid: RGBColor(236, 236, 236),
        dashes: [(7, 4), (5, 3)],
    };
}

/// A figure: panels on a grid.
#[derive(Clone, Debug)]
pub struct Figure {
    /// Panels, row by row.
    pub panels: Vec<Panel>,
    /// Rows and columns of the grid.
    pub grid: (usize, usize),
    /// Pixel size of the whole figure.
    pub size: (u32, u32),
    /// Text sizes and margins.
    pub style: Style,
}

impl Figure {
    /// One panel, 900 x 600.
    pub fn single(panel: Panel) -> Self {
        Figure {
            panels: vec![panel],
            grid: (1, 1),
            size: (900, 600),
            style: Style::STANDALONE,
        }
    }

    /// Panels stacked vertically, 900 wide and 400 per panel.
    pub fn stacked(panels: Vec<Panel>) -> Self {
        let n = panels.len();
        Figure {
            panels,
            grid: (n, 1),
            size: (900, 400 * n as u32),
            style: Style::STANDALONE,
        }
    }
}

/// Tableau 10: distinct and readable for up to ten curves.
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// The colour series `i` gets by default, for matching a reference line to its curve: Tableau
/// 10 for the first ten, then hues a golden angle apart (never a repeat).
pub fn palette(i: usize) -> RGBColor {
    if i < PALETTE.len() {
        return PALETTE[i];
    }
    let hue = ((i - PALETTE.len()) as f64 * 0.618_033_988_75 + 0.05).fract();
    let (r, g, b) = HSLColor(hue, 0.7, 0.42).rgb();
    RGBColor(r, g, b)
}

/// Black, for reference values that belong to no one curve.
pub const BLACK: RGBColor = RGBColor(0, 0, 0);

/// Grey, for reference lines that belong to no one curve.
pub const GREY: RGBColor = RGBColor(160, 160, 160);

/// Makes the bundled font the `sans-serif` family (once per process).
fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        if plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_err() {
            panic!("the bundled font is a valid TrueType file");
        }
    });
}

/// The figure as the bytes of an SVG or PNG file.
pub fn render(fig: &Figure, format: Format) -> Result<Vec<u8>> {
    register_font();
    let (w, h) = fig.size;
    match format {
        Format::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
                draw(&root, fig).map_err(|e| anyhow!("drawing the plot: {}", e))?;
            }
            Ok(svg.into_bytes())
        }
        Format::Png => {
            let mut rgb = vec![0u8; w as usize * h as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
                draw(&root, fig).map_err(|e| anyhow!("drawing the plot: {}", e))?;
            }
            encode_png(&rgb, w, h)
        }
    }
}

/// RGB pixels as a PNG file.
fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        // Plots are flat colours: the best compression keeps committed images small.
        enc.set_compression(png::Compression::Best);
        enc.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
        let mut writer = enc.write_header()?;
        writer.write_image_data(rgb)?;
    }
    Ok(out)
}

/// Axis range of `values` with 5 % room on each side.
fn padded(values: impl Iterator<Item = f64>) -> Range<f64> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.05 * span
    } else {
        0.1 * lo.abs().max(1e-12)
    };
    (lo - pad)..(hi + pad)
}

/// Draws the figure on any plotters backend.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let st = &fig.style;
    root.fill(&WHITE)?;
    for (area, panel) in root.split_evenly(fig.grid).iter().zip(&fig.panels) {
        let points = || panel.series.iter().flat_map(|s| s.points.iter());
        let x = padded(points().map(|p| p.0));
        let y = match panel.y_range {
            Some((lo, hi)) => lo..hi,
            None => padded(points().map(|p| p.1)),
        };
        let mut builder = ChartBuilder::on(area);
        builder
            .caption(&panel.title, (FAMILY, st.caption))
            .margin(st.margin)
            .x_label_area_size(st.label_areas.0)
            .y_label_area_size(st.label_areas.1);
        if panel.x_log {
            // Padded by a factor, not a difference: the axis must stay positive.
            let (lo, hi) = points()
                .map(|p| p.0)
                .filter(|&v| v > 0.0)
                .fold((f64::INFINITY, 0.0f64), |(lo, hi), v| {
                    (lo.min(v), hi.max(v))
                });
            let (lo, hi) = if lo <= hi {
                (lo / 1.15, hi * 1.15)
            } else {
                (1.0, 10.0)
            };
            let chart = builder.build_cartesian_2d((lo..hi).log_scale(), y)?;
            // Fewer labels: a decade's crowd its upper end.
            draw_panel(chart, panel, st, 5)?;
        } else {
            let chart = builder.build_cartesian_2d(x, y)?;
            draw_panel(chart, panel, st, 10)?;
        }
    }
    root.present()
}

/// The mesh, the series and the legend of one panel on its axes (linear or logarithmic x).
fn draw_panel<'a, DB: DrawingBackend + 'a, X>(
    mut chart: ChartContext<'a, DB, Cartesian2d<X, RangedCoordf64>>,
    panel: &Panel,
    st: &Style,
    x_labels: usize,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .x_labels(x_labels)
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .label_style((FAMILY, st.labels))
        .axis_desc_style((FAMILY, st.axis))
        .max_light_lines(4)
        .light_line_style(st.grid)
        .draw()?;
    for (i, s) in panel.series.iter().enumerate() {
        let color = s.color.unwrap_or_else(|| palette(i));
        let label = s.label.as_deref();
        match s.mark {
            Mark::Points => {
                let drawn = chart
                    .draw_series(s.points.iter().map(|&p| Circle::new(p, 4, color.filled())))?;
                if let Some(label) = label {
                    drawn
                        .label(label)
                        .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
                }
            }
            Mark::Crosses => {
                let drawn = chart.draw_series(
                    s.points
                        .iter()
                        .map(|&p| Cross::new(p, 6, color.stroke_width(2))),
                )?;
                if let Some(label) = label {
                    drawn
                        .label(label)
                        .legend(move |(x, y)| Cross::new((x + 10, y), 6, color.stroke_width(2)));
                }
            }
            Mark::Dashed => {
                let [(dash, gap), (legend_dash, legend_gap)] = st.dashes;
                let drawn = chart.draw_series(DashedLineSeries::new(
                    s.points.iter().copied(),
                    dash,
                    gap,
                    color.stroke_width(2),
                ))?;
                if let Some(label) = label {
                    drawn.label(label).legend(move |(x, y)| {
                        DashedPathElement::new(
                            vec![(x, y), (x + 20, y)],
                            legend_dash,
                            legend_gap,
                            color.stroke_width(2),
                        )
                    });
                }
            }
            Mark::Line | Mark::LinePoints => {
                let drawn = chart.draw_series(LineSeries::new(
                    s.points.iter().copied(),
                    color.stroke_width(2),
                ))?;
                if let Some(label) = label {
                    drawn.label(label).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                    });
                }
                if s.mark == Mark::LinePoints {
                    chart
                        .draw_series(s.points.iter().map(|&p| Circle::new(p, 3, color.filled())))?;
                }
            }
        }
    }
    if panel.series.iter().any(|s| s.label.is_some()) {
        chart
            .configure_series_labels()
            .position(match panel.legend {
                Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
                Legend::UpperMiddle => SeriesLabelPosition::UpperMiddle,
            })
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .label_font((FAMILY, st.labels))
            .draw()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figure() -> Figure {
        Figure::single(Panel {
            title: "test".into(),
            x_label: "stroke [mm]".into(),
            y_label: "force [N]".into(),
            series: vec![Series {
                label: Some("0.2 mm, 100 °C".into()),
                points: (0..50)
                    .map(|i| {
                        let t = i as f64 / 49.0 * std::f64::consts::TAU;
                        (t.sin(), (t - 0.5).sin())
                    })
                    .collect(),
                mark: Mark::LinePoints,
                color: None,
            }],
            y_range: None,
            legend: Legend::UpperLeft,
            x_log: false,
        })
    }

    #[test]
    fn renders_svg_and_png() {
        let svg = String::from_utf8(render(&figure(), Format::Svg).unwrap()).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("stroke [mm]"),
            "{}",
            &svg[..200]
        );
        let png = render(&figure(), Format::Png).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        assert!(png.len() > 10_000);
    }

    #[test]
    fn report_figure_with_crosses_and_a_fixed_range() {
        let fig = Figure {
            panels: vec![Panel {
                title: "t".into(),
                x_label: "x".into(),
                y_label: "y".into(),
                series: vec![
                    Series::line("a", vec![(0.0, 0.0), (1.0, 1.0)], palette(0)),
                    Series {
                        label: None,
                        points: vec![(0.5, 0.2)],
                        mark: Mark::Crosses,
                        color: Some(BLACK),
                    },
                    Series {
                        label: Some("b".into()),
                        points: vec![(0.0, 0.5), (1.0, 0.5)],
                        mark: Mark::Dashed,
                        color: Some(GREY),
                    },
                ],
                y_range: Some((-1.0, 2.0)),
                legend: Legend::UpperMiddle,
                x_log: false,
            }],
            grid: (1, 1),
            size: (400, 300),
            style: Style::REPORT,
        };
        let s = String::from_utf8(render(&fig, Format::Svg).unwrap()).unwrap();
        assert!(s.starts_with("<svg") && s.contains("<text") && s.contains("<polyline"));
    }

    #[test]
    fn format_from_extension() {
        assert_eq!(format_of(Path::new("a/b.SVG")).unwrap(), Format::Svg);
        assert_eq!(format_of(Path::new("b.png")).unwrap(), Format::Png);
        assert!(format_of(Path::new("b.pdf")).is_err());
        assert!(format_of(Path::new("b")).is_err());
    }

    #[test]
    fn ranges_are_padded_and_never_empty() {
        let r = padded([1.0, 3.0].into_iter());
        assert!((r.start - 0.9).abs() < 1e-12 && (r.end - 3.1).abs() < 1e-12);
        let r = padded([2.0].into_iter());
        assert!(r.start < 2.0 && r.end > 2.0);
        assert_eq!(padded(std::iter::empty()), 0.0..1.0);
    }

    #[test]
    fn forty_series_get_forty_colours() {
        let colours: Vec<RGBColor> = (0..40).map(palette).collect();
        for (i, a) in colours.iter().enumerate() {
            assert!(colours[..i].iter().all(|b| b != a), "colour {} repeats", i);
        }
    }

    #[test]
    fn a_log_axis_spans_the_decades_of_its_values() {
        let panel = Panel {
            title: "log".into(),
            series: vec![Series::line(
                "peak",
                vec![(10.0, 1.0), (100.0, 2.0), (400.0, 3.0)],
                palette(0),
            )],
            x_log: true,
            ..Panel::default()
        };
        let svg = String::from_utf8(render(&Figure::single(panel), Format::Svg).unwrap()).unwrap();
        // Decade labels (each text element's content on a line of its own), and no 0.
        let labels: Vec<&str> = svg.lines().map(str::trim).collect();
        assert!(labels.contains(&"10.0") && labels.contains(&"100.0"));
        assert!(!labels.contains(&"0.0"));
    }
}
