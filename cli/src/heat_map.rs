//! Heat maps as SVG, written directly like the line charts ([`crate::plot`]), for
//! `exo gait --region`: how many steps the biped walks from starting states perturbed over a
//! grid of two quantities (the torso's angle and its rate, say), one coloured cell per start,
//! so that the region it walks from is seen at a glance. (plotters draws text through system
//! fonts, which a CI machine need not have; a grid of rectangles needs none of its machinery.)
//!
//! The colours run along viridis, a perceptual sequential scale: equal steps in value look like
//! equal steps in colour, and it still reads in grey and to most colour vision. A cell without
//! a value is hatched grey, which viridis never is. Every number written into the SVG is finite
//! whatever the input: a row or column whose coordinate is not finite (or beyond ±1e300) is
//! left out, a missing or non-finite value is drawn as no value, and a range that is not a
//! finite, increasing span gives a scale of one colour. Numbers are written with a fixed number
//! of decimals, so that the same grid always gives the same file.

use crate::svg::escape;
use std::fmt::Write;

/// A grid of values over two axes: `values[row][column]` at (x = columns[column], y = rows[row]); `None` where there is no value.
pub struct Grid<'a> {
    pub x_label: &'a str,
    pub y_label: &'a str,
    /// The x of each column, increasing.
    pub columns: &'a [f64],
    /// The y of each row, increasing (row 0 drawn at the bottom).
    pub rows: &'a [f64],
    pub values: &'a [Vec<Option<f64>>],
    /// What the colour means, for the legend ("steps walked").
    pub value_label: &'a str,
    /// The colour scale's ends: values at or below `range[0]` get the first colour, at or above `range[1]` the last.
    pub range: [f64; 2],
}

const LEFT: f64 = 80.0;
const TOP: f64 = 40.0;
/// The plot is a square of this side, whatever the grid's shape.
const PLOT_SIZE: f64 = 480.0;
const BOTTOM: f64 = 50.0;
/// From the plot's right edge to the colour bar's left edge.
const LEGEND_GAP: f64 = 24.0;
const BAR_WIDTH: f64 = 18.0;
const BAR_HEIGHT: f64 = 300.0;
/// An upper bound on the width of one character of the 12 px sans-serif legend text.
const LEGEND_CHARACTER_WIDTH: f64 = 7.0;
const FRAME_GREY: &str = "#444";
const NO_VALUE: &str = "no value";
/// The ids of the hatching and of the colour bar's gradient: fixed, as the document defines
/// each once.
const NO_VALUE_ID: &str = "heat-map-no-value";
const SCALE_ID: &str = "heat-map-scale";
/// Viridis at ten evenly spaced points (matplotlib's), from its dark end to its light end.
const VIRIDIS: [[u8; 3]; 10] = [
    [0x44, 0x01, 0x54],
    [0x48, 0x28, 0x78],
    [0x3e, 0x49, 0x89],
    [0x31, 0x68, 0x8e],
    [0x26, 0x82, 0x8e],
    [0x1f, 0x9e, 0x89],
    [0x35, 0xb7, 0x79],
    [0x6e, 0xce, 0x58],
    [0xb5, 0xde, 0x2b],
    [0xfd, 0xe7, 0x25],
];
/// At most this many labelled ticks on an axis, so that the labels do not run into each other.
const MAX_TICKS: usize = 8;
/// A stride that labels both ends (and the middle) is not taken if it leaves fewer ticks.
const MIN_TICKS: usize = 3;
/// Labels get at most this many decimals; values that need more get scientific notation.
const MAX_DECIMALS: i32 = 6;
/// Tick labels longer than this switch to scientific notation, to fit the left margin.
const LONGEST_PLAIN_LABEL: usize = 8;
/// Coordinates beyond this are left out like non-finite ones: the cell edges and the axis's
/// span, computed from them, must not overflow to infinity.
const LARGEST_PLOTTED: f64 = 1e300;
/// A lone row or column reaches at least this far either side of its value.
const NOMINAL_HALF_WIDTH: f64 = 0.5;

/// The grid as an SVG document titled `title` (escaped with `crate::svg::escape`): one cell per value, coloured on a perceptual sequential scale (viridis, a handful of stops interpolated linearly is enough), a cell without a value drawn hatched or grey and named in the legend ("no value"), axes with ticks at the grid's x and y (at most ~8 labelled ticks per axis, evenly chosen among the grid's values, labels with a sensible fixed number of decimals chosen from the spacing), a colour bar with the range's ends and a midpoint labelled, and `value_label` beside it. Also a `marker: Option<[f64; 2]>` argument: a point drawn as a small white-ringed black cross (the unperturbed start, usually (0, 0)).
///
/// A row or column whose coordinate is not finite, or repeats an earlier one, is left out;
/// a value missing from a short row of `values` is drawn as no value, and one past the
/// columns is left out. A range that is not a finite, increasing span gives every value the
/// first colour, and its colour bar is that colour, labelled with `range[0]` if that is finite.
/// The marker is left out when it is not finite or falls outside the plot.
pub fn heat_map(title: &str, grid: &Grid<'_>, marker: Option<[f64; 2]>) -> String {
    let columns = Axis::new(grid.columns);
    let rows = Axis::new(grid.rows);
    let x_pixel = |x: f64| LEFT + columns.fraction(x) * PLOT_SIZE;
    let y_pixel = |y: f64| TOP + PLOT_SIZE - rows.fraction(y) * PLOT_SIZE;
    let scale = Scale::new(grid.range);
    let (cells, without_value) = draw_cells(grid, &columns, &rows, &scale);

    let bar_labels = scale.labels();
    let widest_label = bar_labels
        .iter()
        .map(|(_, label)| label.chars().count())
        .chain((without_value > 0).then_some(NO_VALUE.len()))
        .max()
        .unwrap_or(0);
    let bar_x = LEFT + PLOT_SIZE + LEGEND_GAP;
    let label_x = bar_x + BAR_WIDTH + 6.0;
    // The value label runs up beside the colour bar's labels; rotated, its glyphs reach
    // about a line's height left of its baseline.
    let value_label_x = label_x + LEGEND_CHARACTER_WIDTH * widest_label as f64 + 16.0;
    let width = value_label_x + 10.0;
    let height = TOP + PLOT_SIZE + BOTTOM;

    let mut svg = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.1}" height="{height:.1}" viewBox="0 0 {width:.1} {height:.1}" font-family="sans-serif" font-size="12">"#
    );
    svg.push('\n');
    let _ = writeln!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#);
    if without_value > 0 || scale.is_graded() {
        svg.push_str("<defs>");
        if without_value > 0 {
            let _ = write!(
                svg,
                r##"<pattern id="{NO_VALUE_ID}" width="6" height="6" patternUnits="userSpaceOnUse" patternTransform="rotate(45)"><rect width="6" height="6" fill="#e0e0e0"/><line x1="0" y1="0" x2="0" y2="6" stroke="#a0a0a0" stroke-width="2"/></pattern>"##
            );
        }
        if scale.is_graded() {
            // Bottom to top, as the bar is read; SVG interpolates between the stops linearly,
            // as the cells' colours are, so the bar shows exactly the colours of the cells.
            let _ = write!(svg, r#"<linearGradient id="{SCALE_ID}" x1="0" y1="1" x2="0" y2="0">"#);
            for (index, stop) in VIRIDIS.iter().enumerate() {
                let _ = write!(
                    svg,
                    r#"<stop offset="{:.3}" stop-color="{}"/>"#,
                    index as f64 / (VIRIDIS.len() - 1) as f64,
                    hex(*stop)
                );
            }
            svg.push_str("</linearGradient>");
        }
        svg.push_str("</defs>\n");
    }
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="22" font-size="15" text-anchor="middle">{}</text>"#,
        LEFT + PLOT_SIZE / 2.0,
        escape(title)
    );
    // Crisp edges, so that neighbouring cells meet without a faint seam of background.
    let _ = writeln!(svg, r#"<g shape-rendering="crispEdges">"#);
    svg.push_str(&cells);
    svg.push_str("</g>\n");

    let bottom = TOP + PLOT_SIZE;
    for (x, label) in columns.ticks() {
        let _ = writeln!(
            svg,
            r#"<line x1="{0:.2}" y1="{bottom:.1}" x2="{0:.2}" y2="{1:.1}" stroke="{FRAME_GREY}"/><text x="{0:.2}" y="{2:.1}" text-anchor="middle">{label}</text>"#,
            x_pixel(x),
            bottom + 5.0,
            bottom + 18.0
        );
    }
    for (y, label) in rows.ticks() {
        let _ = writeln!(
            svg,
            r#"<line x1="{0:.1}" y1="{1:.2}" x2="{LEFT:.1}" y2="{1:.2}" stroke="{FRAME_GREY}"/><text x="{2:.1}" y="{3:.2}" text-anchor="end">{label}</text>"#,
            LEFT - 5.0,
            y_pixel(y),
            LEFT - 8.0,
            y_pixel(y) + 4.0
        );
    }
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
        LEFT + PLOT_SIZE / 2.0,
        height - 12.0,
        escape(grid.x_label)
    );
    let _ = writeln!(
        svg,
        r#"<text x="18" y="{0:.1}" text-anchor="middle" transform="rotate(-90 18 {0:.1})">{1}</text>"#,
        TOP + PLOT_SIZE / 2.0,
        escape(grid.y_label)
    );
    // The frame after the cells, so that the outer cells do not cover it.
    let _ = writeln!(
        svg,
        r#"<rect x="{LEFT:.1}" y="{TOP:.1}" width="{PLOT_SIZE:.1}" height="{PLOT_SIZE:.1}" fill="none" stroke="{FRAME_GREY}"/>"#
    );
    if let Some([x, y]) = marker.filter(|&[x, y]| columns.covers(x) && rows.covers(y)) {
        draw_marker(&mut svg, x_pixel(x), y_pixel(y));
    }

    let bar_fill = if scale.is_graded() { format!("url(#{SCALE_ID})") } else { viridis(0.0) };
    let _ = writeln!(
        svg,
        r#"<rect x="{bar_x:.1}" y="{TOP:.1}" width="{BAR_WIDTH:.1}" height="{BAR_HEIGHT:.1}" fill="{bar_fill}" stroke="{FRAME_GREY}"/>"#
    );
    for (fraction, label) in bar_labels {
        let y = TOP + BAR_HEIGHT - fraction * BAR_HEIGHT;
        let _ = writeln!(
            svg,
            r#"<line x1="{:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{FRAME_GREY}"/><text x="{label_x:.1}" y="{:.1}">{label}</text>"#,
            bar_x + BAR_WIDTH,
            bar_x + BAR_WIDTH + 3.0,
            y + 4.0
        );
    }
    let _ = writeln!(
        svg,
        r#"<text x="{0:.1}" y="{1:.1}" text-anchor="middle" transform="rotate(-90 {0:.1} {1:.1})">{2}</text>"#,
        value_label_x,
        TOP + BAR_HEIGHT / 2.0,
        escape(grid.value_label)
    );
    if without_value > 0 {
        let swatch_y = TOP + BAR_HEIGHT + 24.0;
        let _ = writeln!(
            svg,
            r#"<rect x="{bar_x:.1}" y="{swatch_y:.1}" width="{BAR_WIDTH:.1}" height="{BAR_WIDTH:.1}" fill="url(#{NO_VALUE_ID})" stroke="{FRAME_GREY}"/><text x="{label_x:.1}" y="{:.1}">{NO_VALUE}</text>"#,
            swatch_y + 13.0
        );
    }
    svg.push_str("</svg>\n");
    svg
}

/// The cells' rectangles, and how many of them have no value.
fn draw_cells(grid: &Grid<'_>, columns: &Axis, rows: &Axis, scale: &Scale) -> (String, usize) {
    // Edges rounded to the hundredth of a pixel written, and widths taken between rounded
    // edges, so that each cell starts exactly where its neighbour ends.
    let column_edges: Vec<f64> =
        columns.edges.iter().map(|&x| hundredths(LEFT + columns.fraction(x) * PLOT_SIZE)).collect();
    let row_edges: Vec<f64> = rows
        .edges
        .iter()
        .map(|&y| hundredths(TOP + PLOT_SIZE - rows.fraction(y) * PLOT_SIZE))
        .collect();
    let mut cells = String::new();
    let mut without_value = 0;
    for (&(row, _), row_span) in rows.placed.iter().zip(row_edges.windows(2)) {
        // Row edges grow upwards, pixels downwards: a row's top is its upper edge.
        let (top, height) = (row_span[1], row_span[0] - row_span[1]);
        for (&(column, _), column_span) in columns.placed.iter().zip(column_edges.windows(2)) {
            let (left, width) = (column_span[0], column_span[1] - column_span[0]);
            let value = grid
                .values
                .get(row)
                .and_then(|values| values.get(column))
                .copied()
                .flatten()
                .filter(|value| value.is_finite());
            let (class, fill) = match value {
                Some(value) => ("cell", viridis(scale.fraction(value))),
                None => {
                    without_value += 1;
                    ("no-value", format!("url(#{NO_VALUE_ID})"))
                }
            };
            let _ = writeln!(
                cells,
                r#"<rect class="{class}" x="{left:.2}" y="{top:.2}" width="{width:.2}" height="{height:.2}" fill="{fill}"/>"#
            );
        }
    }
    (cells, without_value)
}

/// A cross, black on a white ring so that it shows on the dark and the light end of the scale.
fn draw_marker(svg: &mut String, x: f64, y: f64) {
    let arm = 6.0;
    let path = format!(
        "M {:.2} {y:.2} H {:.2} M {x:.2} {:.2} V {:.2}",
        x - arm,
        x + arm,
        y - arm,
        y + arm
    );
    let _ = writeln!(
        svg,
        r#"<g class="marker" fill="none" stroke-linecap="round"><path d="{path}" stroke="white" stroke-width="5"/><path d="{path}" stroke="black" stroke-width="2"/></g>"#
    );
}

/// One axis of the grid: the rows or columns that can be placed on it, in increasing order,
/// and the edges of their cells.
struct Axis {
    /// The index into the grid's rows or columns, and the coordinate there.
    placed: Vec<(usize, f64)>,
    /// One more than the placed coordinates, increasing: cell k reaches from edge k to k + 1.
    edges: Vec<f64>,
    /// The first edge and the last, a nominal span about 0 for an axis with no cells.
    low: f64,
    high: f64,
}

impl Axis {
    fn new(coordinates: &[f64]) -> Axis {
        let mut placed: Vec<(usize, f64)> = coordinates
            .iter()
            .copied()
            .enumerate()
            .filter(|&(_, value)| value.is_finite() && value.abs() <= LARGEST_PLOTTED)
            .collect();
        // Increasing coordinates are asked for; sorting keeps cells from overlapping when they
        // are not, and of a coordinate given twice the first is kept (the sort is stable), as
        // two cells cannot share one place.
        placed.sort_by(|a, b| a.1.total_cmp(&b.1));
        placed.dedup_by(|later, earlier| later.1 == earlier.1);
        let coordinates: Vec<f64> = placed.iter().map(|&(_, value)| value).collect();
        let edges = cell_edges(&coordinates);
        let (low, high) = match (edges.first(), edges.last()) {
            (Some(&low), Some(&high)) => (low, high),
            _ => (-NOMINAL_HALF_WIDTH, NOMINAL_HALF_WIDTH),
        };
        Axis { placed, edges, low, high }
    }

    /// Where `value` falls along the axis, 0 at its first edge and 1 at its last. The first
    /// and last edges are distinct and within ±2e300, so the span divided by is finite and
    /// not zero.
    fn fraction(&self, value: f64) -> f64 {
        (value - self.low) / (self.high - self.low)
    }

    fn covers(&self, value: f64) -> bool {
        (self.low..=self.high).contains(&value)
    }

    /// The labelled ticks: their coordinates and labels.
    fn ticks(&self) -> Vec<(f64, String)> {
        let values: Vec<f64> = tick_indices(self.placed.len())
            .into_iter()
            .filter_map(|index| self.placed.get(index).map(|&(_, value)| value))
            .collect();
        values.iter().copied().zip(labels(&values)).collect()
    }
}

/// The edges of the cells around `coordinates` (finite, increasing, distinct): halfway between
/// neighbours, and the outer cells reaching as far past their coordinate as towards their
/// neighbour. A lone coordinate has no neighbour to measure by and gets a nominal width, wider
/// for a large coordinate so that its edges stay distinct numbers.
fn cell_edges(coordinates: &[f64]) -> Vec<f64> {
    let (Some(&first), Some(&last)) = (coordinates.first(), coordinates.last()) else {
        return Vec::new();
    };
    // a + (b - a) / 2 rather than (a + b) / 2, which overflows for coordinates near ±1e308.
    let halfway: Vec<f64> =
        coordinates.windows(2).map(|pair| pair[0] + (pair[1] - pair[0]) / 2.0).collect();
    let (low, high) = match (halfway.first(), halfway.last()) {
        (Some(&inner_low), Some(&inner_high)) => {
            (first - (inner_low - first), last + (last - inner_high))
        }
        _ => {
            let half_width = NOMINAL_HALF_WIDTH.max(0.1 * first.abs());
            (first - half_width, first + half_width)
        }
    };
    std::iter::once(low).chain(halfway).chain(std::iter::once(high)).collect()
}

/// Which of `count` coordinates get a labelled tick: all of them up to [`MAX_TICKS`], else every
/// stride-th from the first. The stride is the shortest that keeps to [`MAX_TICKS`], lengthened
/// (while [`MIN_TICKS`] remain) until the ticks land on the last coordinate and, for an odd
/// count, the middle one: the unperturbed start, on a grid symmetric about it.
fn tick_indices(count: usize) -> Vec<usize> {
    if count <= MAX_TICKS {
        return (0..count).collect();
    }
    let last = count - 1;
    let anchor = if last.is_multiple_of(2) { last / 2 } else { last };
    let shortest = last.div_ceil(MAX_TICKS - 1);
    let stride = (shortest..=anchor)
        .take_while(|stride| last / stride + 1 >= MIN_TICKS)
        .find(|stride| anchor.is_multiple_of(*stride))
        .unwrap_or(shortest);
    (0..=last).step_by(stride).collect()
}

/// Labels for `values` (finite, increasing), all with the same decimals so that they line up:
/// the fewest that show every value to within a hundredth of their spacing, or scientific
/// notation where that takes more than [`MAX_DECIMALS`] or the labels would not fit the margin.
fn labels(values: &[f64]) -> Vec<String> {
    let smallest_gap = values
        .windows(2)
        .map(|pair| pair[1] - pair[0])
        .filter(|gap| *gap > 0.0)
        .fold(f64::INFINITY, f64::min);
    // A lone value is measured against itself.
    let spacing = if smallest_gap.is_finite() {
        smallest_gap
    } else {
        values.first().map(|value| value.abs()).filter(|size| *size > 0.0).unwrap_or(1.0)
    };
    let rounded = |value: f64, decimals: i32| {
        let scale = 10f64.powi(decimals);
        (value * scale).round() / scale
    };
    let decimals = (0..=MAX_DECIMALS).find(|&decimals| {
        values.iter().all(|&value| (rounded(value, decimals) - value).abs() <= spacing / 100.0)
    });
    if let Some(decimals) = decimals {
        let places = decimals as usize;
        // A value that rounds to zero is written without a sign: never "-0.0".
        let plain: Vec<String> = values
            .iter()
            .map(|&value| {
                let shown = if rounded(value, decimals) == 0.0 { 0.0 } else { value };
                format!("{shown:.places$}")
            })
            .collect();
        if plain.iter().all(|label| label.len() <= LONGEST_PLAIN_LABEL) {
            return plain;
        }
    }
    values.iter().map(|&value| format!("{:.2e}", if value == 0.0 { 0.0 } else { value })).collect()
}

/// The colour scale: where the range starts and, for a range that is a finite, increasing
/// span, how far it reaches; any other range gives every value the first colour.
struct Scale {
    start: f64,
    span: Option<f64>,
}

impl Scale {
    fn new([start, end]: [f64; 2]) -> Scale {
        let span = end - start;
        Scale { start, span: (start.is_finite() && span.is_finite() && span > 0.0).then_some(span) }
    }

    /// Whether the scale runs through viridis, rather than being one colour.
    fn is_graded(&self) -> bool {
        self.span.is_some()
    }

    /// Where the finite `value` falls on the scale, from 0 to 1. The difference from the
    /// range's start may overflow to an infinity, which the clamp takes to an end.
    fn fraction(&self, value: f64) -> f64 {
        match self.span {
            Some(span) => ((value - self.start) / span).clamp(0.0, 1.0),
            None => 0.0,
        }
    }

    /// The colour bar's labels and where they go on it (0 at its foot): the range's ends and
    /// midpoint, or for a scale of one colour its start at the middle, if that is finite.
    fn labels(&self) -> Vec<(f64, String)> {
        match self.span {
            Some(span) => {
                let values = [self.start, self.start + span / 2.0, self.start + span];
                [0.0, 0.5, 1.0].into_iter().zip(labels(&values)).collect()
            }
            None if self.start.is_finite() => vec![(0.5, labels(&[self.start]).concat())],
            None => Vec::new(),
        }
    }
}

/// The colour at `fraction` (0 to 1) along viridis, interpolated linearly between its stops.
fn viridis(fraction: f64) -> String {
    let last_stop = VIRIDIS.len() - 1;
    let position = fraction.clamp(0.0, 1.0) * last_stop as f64;
    let below = (position.floor() as usize).min(last_stop - 1);
    let within = position - below as f64;
    let channel = |c: usize| {
        let (from, to) = (f64::from(VIRIDIS[below][c]), f64::from(VIRIDIS[below + 1][c]));
        (from + (to - from) * within).round() as u8
    };
    hex([channel(0), channel(1), channel(2)])
}

fn hex([red, green, blue]: [u8; 3]) -> String {
    format!("#{red:02x}{green:02x}{blue:02x}")
}

fn hundredths(pixel: f64) -> f64 {
    (pixel * 100.0).round() / 100.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::svg::assert_all_numbers_finite;

    /// A grid's `values`, rows of cells.
    type Values = Vec<Vec<Option<f64>>>;

    fn grid<'a>(
        columns: &'a [f64],
        rows: &'a [f64],
        values: &'a [Vec<Option<f64>>],
        range: [f64; 2],
    ) -> Grid<'a> {
        Grid {
            x_label: "torso angle, rad",
            y_label: "torso rate, rad/s",
            columns,
            rows,
            values,
            value_label: "steps walked",
            range,
        }
    }

    /// Every value given, row after row.
    fn full(rows: usize, columns: usize) -> Values {
        (0..rows).map(|r| (0..columns).map(|c| Some((r * columns + c) as f64)).collect()).collect()
    }

    /// The fill of each cell with a value, in the order drawn.
    fn cell_fills(svg: &str) -> Vec<&str> {
        svg.split(r#"<rect class="cell""#)
            .skip(1)
            .filter_map(|rest| rest.split(r#"fill=""#).nth(1)?.split('"').next())
            .collect()
    }

    /// The number after `key` in `text`, up to the closing quote.
    fn number_after(text: &str, key: &str) -> f64 {
        let start = text.find(key).expect(key) + key.len();
        text[start..].split('"').next().unwrap().parse().unwrap()
    }

    #[test]
    fn one_rect_per_cell_with_a_value_and_three_fixed_ones() {
        let values = full(3, 4);
        let svg = heat_map(
            "t",
            &grid(&[0.0, 1.0, 2.0, 3.0], &[0.0, 1.0, 2.0], &values, [0.0, 11.0]),
            None,
        );
        assert_eq!(svg.matches(r#"class="cell""#).count(), 12, "{svg}");
        // The background, the plot's frame and the colour bar.
        assert_eq!(svg.matches("<rect").count(), 12 + 3, "{svg}");
        assert!(!svg.contains(NO_VALUE) && !svg.contains("no-value"), "{svg}");
        assert!(svg.contains(">steps walked</text>") && svg.contains(">torso rate, rad/s</text>"));
    }

    #[test]
    fn a_missing_or_non_finite_value_is_hatched_and_named_in_the_legend() {
        let values = vec![vec![Some(1.0), None], vec![Some(f64::NAN), Some(2.0)]];
        let svg = heat_map("t", &grid(&[0.0, 1.0], &[0.0, 1.0], &values, [0.0, 2.0]), None);
        assert_eq!(svg.matches(r#"class="cell""#).count(), 2, "{svg}");
        assert_eq!(svg.matches(r#"<rect class="no-value" "#).count(), 2, "{svg}");
        assert_eq!(svg.matches(&format!(r#"fill="url(#{NO_VALUE_ID})""#)).count(), 2 + 1, "{svg}");
        assert!(svg.contains(&format!(r#"<pattern id="{NO_VALUE_ID}""#)), "{svg}");
        assert!(svg.contains(">no value</text>"), "{svg}");
        // Four cells, the three fixed rects, the hatching's tile and the legend's swatch.
        assert_eq!(svg.matches("<rect").count(), 4 + 3 + 2, "{svg}");
    }

    #[test]
    fn the_range_ends_get_viridis_first_and_last_stops() {
        let values = vec![vec![Some(-5.0), Some(0.0), Some(10.0), Some(20.0), Some(30.0)]];
        let svg =
            heat_map("t", &grid(&[0.0, 1.0, 2.0, 3.0, 4.0], &[0.0], &values, [0.0, 20.0]), None);
        let middle = viridis(0.5);
        assert_eq!(cell_fills(&svg), ["#440154", "#440154", middle.as_str(), "#fde725", "#fde725"]);
        assert_eq!(viridis(0.0), "#440154");
        assert_eq!(viridis(1.0), "#fde725");
        // Halfway along viridis lies between its fifth and sixth stops.
        assert_eq!(middle, "#23908c");
    }

    #[test]
    fn the_colour_bar_labels_the_ends_and_the_midpoint() {
        let values = full(2, 2);
        let svg = heat_map("t", &grid(&[0.0, 1.0], &[0.0, 1.0], &values, [0.0, 20.0]), None);
        for label in [">0</text>", ">10</text>", ">20</text>"] {
            assert!(svg.contains(label), "{label} in {svg}");
        }
        assert!(svg.contains(&format!(r#"fill="url(#{SCALE_ID})""#)), "{svg}");
        assert_eq!(svg.matches("<stop ").count(), VIRIDIS.len(), "{svg}");
    }

    #[test]
    fn a_degenerate_range_renders_in_one_colour() {
        let values = full(2, 3);
        for range in
            [[3.0, 3.0], [5.0, 1.0], [f64::NAN, 1.0], [0.0, f64::INFINITY], [-f64::MAX, f64::MAX]]
        {
            let svg = heat_map("t", &grid(&[0.0, 1.0, 2.0], &[0.0, 1.0], &values, range), None);
            assert_all_numbers_finite(&svg);
            assert_eq!(cell_fills(&svg), ["#440154"; 6], "{range:?}: {svg}");
            assert!(!svg.contains("<linearGradient"), "{svg}");
            assert!(
                svg.contains(r##"height="300.0" fill="#440154""##),
                "the bar in one colour: {svg}"
            );
        }
        let svg = heat_map("t", &grid(&[0.0], &[0.0], &full(1, 1), [3.0, 3.0]), None);
        assert!(svg.contains(">3</text>"), "the range's start on the bar: {svg}");
    }

    #[test]
    fn nothing_non_finite_reaches_the_svg_whatever_the_input() {
        let awkward = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, f64::MAX, -f64::MAX, 1e300];
        let coordinates = [-1.0, f64::NAN, 0.0, f64::INFINITY, 1.0, -f64::MAX, 1e300];
        let mixed: Values = (0..8)
            .map(|r| (0..r).map(|c| Some(awkward[(r + c) % awkward.len()])).collect())
            .collect();
        // Columns, rows and values.
        let cases: [(&[f64], &[f64], Values); 9] = [
            (&[], &[], vec![]),
            (&[], &[0.0, 1.0], full(2, 3)),
            (&[0.0], &[0.0], full(1, 1)),
            (&[1e300], &[-1e300], full(1, 1)),
            (&[5e-324], &[0.0, 5e-324], full(2, 1)),
            (&[0.0, 1.0, 2.0], &[7.0], full(1, 3)),
            (&[f64::NAN; 3], &[f64::INFINITY; 2], full(2, 3)),
            (&coordinates, &coordinates, mixed),
            (&[-1e300, 1e300], &[-1e300, 1e300], full(2, 2)),
        ];
        let ranges =
            [[0.0, 10.0], [f64::NAN, f64::NAN], [-f64::MAX, f64::MAX], [f64::MAX, f64::MAX]];
        let markers =
            [None, Some([0.0, 0.0]), Some([f64::NAN, 0.0]), Some([f64::INFINITY, f64::MAX])];
        for (columns, rows, values) in &cases {
            for range in ranges {
                for marker in markers {
                    let svg =
                        heat_map("a <\"title\">", &grid(columns, rows, values, range), marker);
                    assert_all_numbers_finite(&svg);
                }
            }
        }
    }

    #[test]
    fn ragged_rows_draw_missing_cells_as_no_value_and_ignore_extra_ones() {
        let values = vec![vec![Some(1.0)], vec![Some(1.0), Some(2.0), Some(3.0), Some(4.0)]];
        let svg =
            heat_map("t", &grid(&[0.0, 1.0, 2.0], &[0.0, 1.0, 2.0], &values, [0.0, 4.0]), None);
        assert_eq!(svg.matches(r#"class="cell""#).count(), 1 + 3, "{svg}");
        assert_eq!(svg.matches(r#"class="no-value""#).count(), 2 + 3, "{svg}");
    }

    #[test]
    fn cell_edges_lie_halfway_between_neighbours() {
        assert_eq!(cell_edges(&[0.0, 1.0, 3.0]), [-0.5, 0.5, 2.0, 4.0]);
        assert_eq!(cell_edges(&[-2.0, -1.0]), [-2.5, -1.5, -0.5]);
        assert_eq!(cell_edges(&[]), [] as [f64; 0]);
        let values = full(1, 3);
        let svg = heat_map("t", &grid(&[0.0, 1.0, 3.0], &[0.0], &values, [0.0, 2.0]), None);
        let widths: Vec<f64> = svg
            .split(r#"<rect class="cell""#)
            .skip(1)
            .map(|rest| number_after(rest, r#"width=""#))
            .collect();
        // 4.5 units across 480 px.
        assert_eq!(widths, [106.67, 160.0, 213.33]);
    }

    #[test]
    fn a_single_row_or_column_gets_a_nominal_width() {
        assert_eq!(cell_edges(&[0.0]), [-0.5, 0.5]);
        assert_eq!(cell_edges(&[20.0]), [18.0, 22.0]);
        let svg = heat_map("t", &grid(&[0.3], &[0.0], &full(1, 1), [0.0, 1.0]), None);
        let cell = &svg[svg.find(r#"<rect class="cell""#).unwrap()..];
        assert_eq!(number_after(cell, r#"width=""#), PLOT_SIZE);
        assert_eq!(number_after(cell, r#"height=""#), PLOT_SIZE);
    }

    #[test]
    fn rows_are_drawn_from_the_bottom_up() {
        let values = full(2, 1);
        let svg = heat_map("t", &grid(&[0.0], &[0.0, 1.0], &values, [0.0, 1.0]), None);
        let cells: Vec<&str> = svg.split(r#"<rect class="cell""#).skip(1).collect();
        assert_eq!(number_after(cells[0], r#"y=""#), TOP + PLOT_SIZE / 2.0, "row 0 below");
        assert_eq!(number_after(cells[1], r#"y=""#), TOP, "row 1 above");
    }

    #[test]
    fn at_most_eight_ticks_reaching_both_ends_and_the_middle() {
        assert_eq!(tick_indices(0), [] as [usize; 0]);
        assert_eq!(tick_indices(5), [0, 1, 2, 3, 4]);
        assert_eq!(tick_indices(8), [0, 1, 2, 3, 4, 5, 6, 7]);
        assert_eq!(tick_indices(9), [0, 2, 4, 6, 8]);
        assert_eq!(tick_indices(21), [0, 5, 10, 15, 20]);
        assert_eq!(tick_indices(31), [0, 5, 10, 15, 20, 25, 30]);
        assert_eq!(tick_indices(11), [0, 5, 10]);
        // 23 steps divide no other way: the shortest stride, short of the last value.
        assert_eq!(tick_indices(24), [0, 4, 8, 12, 16, 20]);
        for count in 0..500 {
            let ticks = tick_indices(count);
            assert!(ticks.len() <= MAX_TICKS && ticks.len() >= count.min(MIN_TICKS), "{count}");
        }
    }

    #[test]
    fn labels_carry_the_decimals_the_spacing_needs() {
        let tenths: Vec<f64> = (0..7).map(|k| -0.3 + 0.1 * f64::from(k)).collect();
        assert_eq!(labels(&tenths), ["-0.3", "-0.2", "-0.1", "0.0", "0.1", "0.2", "0.3"]);
        assert_eq!(labels(&[-0.5, -0.25, 0.0]), ["-0.50", "-0.25", "0.00"]);
        assert_eq!(labels(&[0.0, 10.0, 20.0]), ["0", "10", "20"]);
        assert_eq!(labels(&[0.0, 1.0 / 6.0, 1.0 / 3.0]), ["0.000", "0.167", "0.333"]);
        assert_eq!(labels(&[0.0, 1e-8, 2e-8]), ["0.00e0", "1.00e-8", "2.00e-8"]);
        assert_eq!(labels(&[1e300]), ["1.00e300"]);
        assert_eq!(labels(&[0.0]), ["0"]);
        let values = full(1, 21);
        let columns: Vec<f64> = (0..21).map(|k| -1.0 + 0.1 * f64::from(k)).collect();
        let svg = heat_map("t", &grid(&columns, &[0.0], &values, [0.0, 20.0]), None);
        for label in ["-1.0", "-0.5", "0.0", "0.5", "1.0"] {
            let tick = format!(r#"text-anchor="middle">{label}</text>"#);
            assert_eq!(svg.matches(&tick).count(), 1, "{label} in {svg}");
        }
        assert!(!svg.contains(">-0.0<"), "{svg}");
    }

    #[test]
    fn the_title_and_labels_are_escaped() {
        let values = full(1, 1);
        let mut grid = grid(&[0.0], &[0.0], &values, [0.0, 1.0]);
        grid.x_label = "θ < 0 & θ̇ > 0";
        grid.value_label = "\"steps\"\u{0}";
        let svg = heat_map("region <a> & \"b\"", &grid, None);
        assert!(svg.contains(">region &lt;a&gt; &amp; &quot;b&quot;</text>"), "{svg}");
        assert!(svg.contains(">θ &lt; 0 &amp; θ̇ &gt; 0</text>"), "{svg}");
        assert!(svg.contains(">&quot;steps&quot;</text>"), "{svg}");
        assert!(!svg.contains("<a>") && !svg.contains('\u{0}'), "{svg}");
    }

    #[test]
    fn the_marker_is_drawn_only_when_given_and_within_the_grid() {
        let values = full(3, 3);
        let grid = grid(&[-1.0, 0.0, 1.0], &[-1.0, 0.0, 1.0], &values, [0.0, 8.0]);
        let svg = heat_map("t", &grid, Some([0.0, 0.0]));
        assert_eq!(svg.matches(r#"<g class="marker""#).count(), 1, "{svg}");
        assert!(svg.contains(r#"stroke="white""#) && svg.contains(r#"stroke="black""#), "{svg}");
        // The plot's centre, where (0, 0) is on this grid.
        let centre = LEFT + PLOT_SIZE / 2.0;
        assert!(svg.contains(&format!("M {:.2} {:.2} H", centre - 6.0, TOP + PLOT_SIZE / 2.0)));
        for marker in [None, Some([5.0, 0.0]), Some([0.0, f64::NAN])] {
            let svg = heat_map("t", &grid, marker);
            assert!(!svg.contains("marker"), "{marker:?}: {svg}");
        }
    }

    #[test]
    fn coordinates_out_of_order_or_repeated_are_sorted_and_kept_once() {
        let values = vec![vec![Some(0.0), Some(10.0), Some(20.0), Some(5.0)]];
        let svg = heat_map("t", &grid(&[2.0, 0.0, 1.0, 0.0], &[0.0], &values, [0.0, 20.0]), None);
        // Drawn left to right: x = 0 (its first value), 1, 2.
        assert_eq!(cell_fills(&svg), [viridis(0.5), viridis(1.0), viridis(0.0)]);
    }
}
