//! Line plots (hysteresis loops, time traces, peak force vs a swept value) rendered in memory
//! as SVG or PNG with plotters, for the `tensioner` commands and for the figures of
//! `docs/validation.md` (`tools/`, through this crate's library). Text is drawn with a DejaVu
//! Sans subset compiled into the binary (`cli/assets/`), so plots look the same with or
//! without system fonts.
//!
//! About 800 lines: the figure model, the legend placement and both back ends (SVG, PNG) with
//! their tests; each figure's content lives with its command.

use anyhow::{anyhow, bail, Result};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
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

/// Where a panel's legend goes if it hides no data there. Otherwise it takes the first free
/// one of the corners and the middles of the sides of the axes ([`legend_place`]), and where
/// none is free, a column to the right of the axes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Legend {
    /// Upper left, inside a hysteresis loop's usually empty corner.
    #[default]
    UpperLeft,
    /// Upper middle, above the quiet middle of a cycle's time trace.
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
        // Margin and caption as plotters' chart builder draws them, here so that the axes below
        // can be laid out twice (with the legend inside, or in a column beside them).
        let m = st.margin as i32;
        let below_caption = area
            .margin(m, m, m, m)
            .titled(&panel.title, (FAMILY, st.caption).into_text_style(area))?;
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
            // Fewer labels: a decade's crowd its upper end.
            draw_axes(&below_caption, panel, st, (lo..hi).log_scale(), y, 5)?;
        } else {
            draw_axes(&below_caption, panel, st, x, y, 10)?;
        }
    }
    root.present()
}

/// A panel's axes: x of any kind (linear or logarithmic), y linear.
type Axes<'a, DB, X> = ChartContext<'a, DB, Cartesian2d<X, RangedCoordf64>>;

/// A panel's axes with their label areas on `area`; plotters draws nothing yet.
fn axes<'a, DB: DrawingBackend + 'a, XS: AsRangedCoord<Value = f64>>(
    area: &DrawingArea<DB, Shift>,
    st: &Style,
    x: XS,
    y: Range<f64>,
) -> Result<Axes<'a, DB, XS::CoordDescType>, DrawingAreaErrorKind<DB::ErrorType>> {
    ChartBuilder::on(area)
        .x_label_area_size(st.label_areas.0)
        .y_label_area_size(st.label_areas.1)
        .build_cartesian_2d(x, y)
}

/// One panel below its caption: the legend inside the axes where it hides no data
/// ([`legend_place`]), else in a column to the right of them.
fn draw_axes<DB: DrawingBackend, XS>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    st: &Style,
    x: XS,
    y: Range<f64>,
    x_labels: usize,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    XS: AsRangedCoord<Value = f64> + Clone,
    XS::CoordDescType: ValueFormatter<f64>,
{
    let chart = axes(area, st, x.clone(), y.clone())?;
    let size = match legend_size(panel, st)? {
        Some(size) => size,
        None => return draw_panel(chart, panel, st, x_labels, None),
    };
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let curves: Vec<Vec<(i32, i32)>> = panel
        .series
        .iter()
        .map(|s| {
            s.points
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .map(|p| {
                    let (x, y) = chart.backend_coord(p);
                    (x - xs.start, y - ys.start)
                })
                .collect()
        })
        .collect();
    let joined: Vec<bool> = panel
        .series
        .iter()
        .map(|s| !matches!(s.mark, Mark::Points | Mark::Crosses))
        .collect();
    let area_size = (xs.end - xs.start, ys.end - ys.start);
    if let Some(corner) = legend_place(panel.legend, size, area_size, &curves, &joined) {
        return draw_panel(chart, panel, st, x_labels, Some(corner));
    }
    let (width, _) = area.dim_in_pixel();
    let (left, right) = area.split_horizontally(width as i32 - size.0 - 2 * LEGEND_INSET);
    draw_panel(axes(&left, st, x, y)?, panel, st, x_labels, None)?;
    // An empty chart as high as the axes, for plotters to draw the legend on.
    let mut column = ChartBuilder::on(&right)
        .x_label_area_size(0)
        .y_label_area_size(0)
        .build_cartesian_2d(0.0..1.0, 0.0..1.0)?;
    draw_legend(&mut column, panel, st, (LEGEND_INSET, 0))
}

/// Pixel size of `panel`'s legend box as plotters lays it out (`None`: no labelled series).
fn legend_size<E: std::error::Error + Send + Sync>(
    panel: &Panel,
    st: &Style,
) -> Result<Option<(i32, i32)>, DrawingAreaErrorKind<E>> {
    if panel.series.iter().all(|s| s.label.is_none()) {
        return Ok(None);
    }
    let font: TextStyle = (FAMILY, st.labels).into_font().into();
    let mut text = MultiLineText::<_, &str>::new((0, 0), &font);
    for label in panel.series.iter().filter_map(|s| s.label.as_deref()) {
        text.push_line(label);
    }
    // A font that cannot be measured here would fail in plotters' own legend too.
    let (w, h) = text
        .estimate_dimension()
        .map_err(|_| DrawingAreaErrorKind::LayoutError)?;
    Ok(Some((
        w + LEGEND_SAMPLE_WIDTH + 2 * LEGEND_MARGIN,
        h + 2 * LEGEND_MARGIN,
    )))
}

/// The mesh and the series of one panel on its axes (linear or logarithmic x), and its legend
/// with its top left corner at `legend` (pixels in the axes) if given.
fn draw_panel<'a, DB: DrawingBackend + 'a, X>(
    mut chart: Axes<'a, DB, X>,
    panel: &Panel,
    st: &Style,
    x_labels: usize,
    legend: Option<(i32, i32)>,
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
        match s.mark {
            Mark::Points => {
                chart.draw_series(s.points.iter().map(|&p| Circle::new(p, 4, color.filled())))?;
            }
            Mark::Crosses => {
                chart.draw_series(
                    s.points
                        .iter()
                        .map(|&p| Cross::new(p, 6, color.stroke_width(2))),
                )?;
            }
            Mark::Dashed => {
                let (dash, gap) = st.dashes[0];
                chart.draw_series(DashedLineSeries::new(
                    s.points.iter().copied(),
                    dash,
                    gap,
                    color.stroke_width(2),
                ))?;
            }
            Mark::Line | Mark::LinePoints => {
                chart.draw_series(LineSeries::new(
                    s.points.iter().copied(),
                    color.stroke_width(2),
                ))?;
                if s.mark == Mark::LinePoints {
                    chart
                        .draw_series(s.points.iter().map(|&p| Circle::new(p, 3, color.filled())))?;
                }
            }
        }
    }
    match legend {
        Some(corner) => draw_legend(&mut chart, panel, st, corner),
        None => Ok(()),
    }
}

/// `panel`'s legend on `chart`, its top left corner at `corner` (pixels in the axes): an entry
/// for every labelled series, in their order, with the series' colour and mark.
fn draw_legend<'a, DB: DrawingBackend + 'a, X: Ranged<ValueType = f64>>(
    chart: &mut Axes<'a, DB, X>,
    panel: &Panel,
    st: &Style,
    corner: (i32, i32),
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (dash, gap) = st.dashes[1];
    for (i, s) in panel.series.iter().enumerate() {
        let label = match &s.label {
            Some(label) => label,
            None => continue,
        };
        let color = s.color.unwrap_or_else(|| palette(i));
        let mark = s.mark;
        // Only the entry: the series itself is drawn already.
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
            .label(label)
            .legend(move |(x, y)| match mark {
                Mark::Points => Circle::new((x + 10, y), 4, color.filled()).into_dyn(),
                Mark::Crosses => Cross::new((x + 10, y), 6, color.stroke_width(2)).into_dyn(),
                Mark::Dashed => DashedPathElement::new(
                    vec![(x, y), (x + 20, y)],
                    dash,
                    gap,
                    color.stroke_width(2),
                )
                .into_dyn(),
                Mark::Line | Mark::LinePoints => {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)).into_dyn()
                }
            });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::Coordinate(corner.0, corner.1))
        .legend_area_size(LEGEND_SAMPLE_WIDTH as u32)
        .margin(LEGEND_MARGIN as u32)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(180, 180, 180))
        .label_font((FAMILY, st.labels))
        .draw()
}

/// Width of a legend entry's sample (line, dot, cross) before its text (px; plotters' default).
const LEGEND_SAMPLE_WIDTH: i32 = 30;
/// Space inside the legend's frame around its entries (px; plotters' default).
const LEGEND_MARGIN: i32 = 10;
/// Distance of a legend from the edges of the axes (px).
const LEGEND_INSET: i32 = 5;
/// Room kept free around a legend box: half a line's width and a marker's radius (px).
const LEGEND_CLEARANCE: i32 = 6;

/// The top left corner (pixels in the axes) of a legend of `size` in axes of `area` where it
/// covers none of the curves: `preferred` if it is free, else the first free one of the four
/// corners and the middles of the four sides; `None` when every one of them would hide data.
/// `curves` are the series' points in pixels in the axes; `joined[i]` says whether curve `i`
/// is drawn as a line (its segments count too) or as markers (only its points count).
pub fn legend_place(
    preferred: Legend,
    size: (i32, i32),
    area: (i32, i32),
    curves: &[Vec<(i32, i32)>],
    joined: &[bool],
) -> Option<(i32, i32)> {
    let left = LEGEND_INSET;
    let right = area.0 - size.0 - LEGEND_INSET;
    let centre = (area.0 - size.0) / 2;
    let top = LEGEND_INSET;
    let bottom = area.1 - size.1 - LEGEND_INSET;
    let middle = (area.1 - size.1) / 2;
    if right < left || bottom < top {
        return None;
    }
    let first = match preferred {
        Legend::UpperLeft => (left, top),
        Legend::UpperMiddle => (centre, top),
    };
    [
        first,
        (left, top),
        (right, top),
        (left, bottom),
        (right, bottom),
        (centre, top),
        (centre, bottom),
        (left, middle),
        (right, middle),
    ]
    .into_iter()
    .find(|&corner| is_free(corner, size, curves, joined))
}

/// Whether the legend box at `corner` of `size`, widened by [`LEGEND_CLEARANCE`], holds no
/// point of the curves (lines sampled every pixel).
fn is_free(
    corner: (i32, i32),
    size: (i32, i32),
    curves: &[Vec<(i32, i32)>],
    joined: &[bool],
) -> bool {
    let (x0, y0) = (
        f64::from(corner.0 - LEGEND_CLEARANCE),
        f64::from(corner.1 - LEGEND_CLEARANCE),
    );
    let (x1, y1) = (
        f64::from(corner.0 + size.0 + LEGEND_CLEARANCE),
        f64::from(corner.1 + size.1 + LEGEND_CLEARANCE),
    );
    let inside = |x: f64, y: f64| x >= x0 && x <= x1 && y >= y0 && y <= y1;
    curves.iter().zip(joined).all(|(points, &line)| {
        let pixel = |p: &(i32, i32)| (f64::from(p.0), f64::from(p.1));
        if !line || points.len() < 2 {
            return !points.iter().map(pixel).any(|(x, y)| inside(x, y));
        }
        !points.windows(2).any(|w| {
            let ((ax, ay), (bx, by)) = (pixel(&w[0]), pixel(&w[1]));
            let steps = (bx - ax).abs().max((by - ay).abs()).ceil().max(1.0) as usize;
            (0..=steps).any(|k| {
                let f = k as f64 / steps as f64;
                inside(ax + f * (bx - ax), ay + f * (by - ay))
            })
        })
    })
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
    fn a_legend_goes_where_it_hides_nothing() {
        let size = (100, 40);
        let area = (400, 300);
        // A diagonal from the upper left to the lower right, drawn as a line: the preferred
        // upper left is taken, so is the lower right; the upper right is free.
        let diagonal = vec![vec![(0, 0), (400, 300)]];
        let place = legend_place(Legend::UpperLeft, size, area, &diagonal, &[true]);
        assert_eq!(place, Some((area.0 - size.0 - LEGEND_INSET, LEGEND_INSET)));
        // A line across the top, its ends outside the axes: the lower left is the first free
        // place. Drawn as markers only its ends count, and the upper left stays free.
        let across = vec![vec![(-50, 25), (450, 25)]];
        let place = legend_place(Legend::UpperLeft, size, area, &across, &[true]);
        assert_eq!(place, Some((LEGEND_INSET, area.1 - size.1 - LEGEND_INSET)));
        let place = legend_place(Legend::UpperLeft, size, area, &across, &[false]);
        assert_eq!(place, Some((LEGEND_INSET, LEGEND_INSET)));
        // Nothing drawn: the preferred place.
        let place = legend_place(Legend::UpperMiddle, size, area, &[], &[]);
        assert_eq!(place, Some(((area.0 - size.0) / 2, LEGEND_INSET)));
        // Horizontal lines at the top, the middle and the bottom leave no place free.
        let rows: Vec<Vec<(i32, i32)>> = [10, 150, 290]
            .iter()
            .map(|&y| vec![(0, y), (400, y)])
            .collect();
        assert_eq!(
            legend_place(Legend::UpperLeft, size, area, &rows, &[true; 3]),
            None
        );
        // A legend larger than the axes has no place inside them.
        assert_eq!(
            legend_place(Legend::UpperLeft, (500, 40), area, &[], &[]),
            None
        );
    }

    #[test]
    fn a_legend_with_no_free_place_goes_beside_the_axes() {
        let rows: Vec<Series> = (0..6)
            .map(|i| {
                let y = i as f64;
                Series::line(&format!("row {}", i), vec![(0.0, y), (1.0, y)], palette(i))
            })
            .collect();
        let panel = Panel {
            title: "rows".into(),
            series: rows,
            ..Panel::default()
        };
        let svg = String::from_utf8(render(&Figure::single(panel), Format::Svg).unwrap()).unwrap();
        // Every entry is drawn, to the right of the axes (900 px wide, the legend about 110).
        let lines: Vec<&str> = svg.lines().collect();
        let text_x: Vec<f64> = lines
            .windows(2)
            .filter(|w| w[0].starts_with("<text") && w[1].trim().starts_with("row "))
            .filter_map(|w| w[0].split("x=\"").nth(1)?.split('"').next()?.parse().ok())
            .collect();
        assert_eq!(text_x.len(), 6, "{}", svg);
        assert!(text_x.iter().all(|&x| x > 750.0), "{:?}", text_x);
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
