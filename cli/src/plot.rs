//! Line charts as SVG, written directly, for the figures the commands write: one or more
//! panels stacked over a shared x axis (one panel per unit, so a small quantity is not
//! flattened by a large one), each with its own y axis, legend and dashed reference lines
//! (a paper's value next to the project's curve). (plotters draws text through system fonts,
//! which a CI machine need not have; a chart of a few lines needs none of its machinery.)
//!
//! Ticks fall on round values (1, 2 or 5 × 10^k apart, 4 to 8 per axis) and each axis ends at
//! the ticks that enclose its data. Every number written into the SVG is finite whatever the
//! input: a point with a coordinate that is not finite (or beyond ±1e300) is left out and its
//! line broken there.

use crate::svg::escape;
use std::fmt::Write;

/// One line of a chart.
pub struct Series<'a> {
    pub name: &'a str,
    pub points: Vec<(f64, f64)>,
}

/// A horizontal dashed line at `value`, labelled at its right end, such as a paper's claim.
pub struct Reference<'a> {
    pub label: &'a str,
    pub value: f64,
}

/// One chart of a stacked figure: its y axis, its lines and its reference lines.
pub struct Panel<'a> {
    pub y_label: &'a str,
    pub series: Vec<Series<'a>>,
    pub references: Vec<Reference<'a>>,
}

const LEFT: f64 = 80.0;
const PLOT_WIDTH: f64 = 510.0;
/// The legend's column right of the plot is at least this wide, and wider for long names:
/// a name is never cut at the figure's edge.
const SMALLEST_LEGEND: f64 = 170.0;
/// An upper bound on the width of one character of the 12 px sans-serif legend text.
const LEGEND_CHARACTER_WIDTH: f64 = 7.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 50.0;
const PANEL_HEIGHT: f64 = 300.0;
const PANEL_GAP: f64 = 30.0;
const COLOURS: [&str; 6] = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf"];
const REFERENCE_GREY: &str = "#777";
/// At most this many ticks on an axis: the finest round step that stays within it is taken.
const MAX_TICKS: f64 = 8.0;
/// Values beyond this are left out like non-finite ones: the axis arithmetic (its span, its
/// step, the ticks enclosing the data) must not overflow to infinity.
const LARGEST_PLOTTED: f64 = 1e300;
/// Tick labels longer than this switch to scientific notation, to fit the left margin.
const LONGEST_PLAIN_LABEL: usize = 8;

/// An SVG document with the series drawn against shared axes.
pub fn line_chart(title: &str, x_label: &str, y_label: &str, series: &[Series<'_>]) -> String {
    figure(title, x_label, &[PanelView { y_label, series, references: &[] }])
}

/// An SVG document with the panels stacked top to bottom over one x axis, whose tick labels
/// are under the bottom panel only.
pub fn panels(title: &str, x_label: &str, panels: &[Panel<'_>]) -> String {
    let views: Vec<PanelView<'_>> = panels
        .iter()
        .map(|panel| PanelView {
            y_label: panel.y_label,
            series: &panel.series,
            references: &panel.references,
        })
        .collect();
    figure(title, x_label, &views)
}

/// What drawing needs of a panel, borrowed, so that [`line_chart`] draws its slice of series
/// through the same code as [`panels`] without copying them.
struct PanelView<'p> {
    y_label: &'p str,
    series: &'p [Series<'p>],
    references: &'p [Reference<'p>],
}

/// A figure of no panels still gets axes: it is drawn as one empty panel.
const EMPTY_PANEL: PanelView<'static> = PanelView { y_label: "", series: &[], references: &[] };

fn figure(title: &str, x_label: &str, panels: &[PanelView<'_>]) -> String {
    let panels = if panels.is_empty() { std::slice::from_ref(&EMPTY_PANEL) } else { panels };
    let x_axis = Axis::fit(
        panels.iter().flat_map(|p| p.series).flat_map(|s| plotted_points(&s.points)).map(|p| p.0),
    );
    let count = panels.len() as f64;
    let height = TOP + count * PANEL_HEIGHT + (count - 1.0) * PANEL_GAP + BOTTOM;
    let longest_name =
        panels.iter().flat_map(|p| p.series).map(|s| s.name.chars().count()).max().unwrap_or(0);
    // The legend's line (22 px) and gap (6 px) before the name, and a margin after it.
    let legend =
        SMALLEST_LEGEND.max(12.0 + 28.0 + LEGEND_CHARACTER_WIDTH * longest_name as f64 + 12.0);
    let width = LEFT + PLOT_WIDTH + legend;
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        svg,
        r#"<text x="{}" y="22" font-size="15" text-anchor="middle">{}</text>"#,
        LEFT + PLOT_WIDTH / 2.0,
        escape(title)
    );
    // Colours run on from panel to panel, so that a line is not taken for the one of the
    // same colour in the panel above.
    let mut first_colour = 0;
    for (index, panel) in panels.iter().enumerate() {
        let top = TOP + index as f64 * (PANEL_HEIGHT + PANEL_GAP);
        let bottom_panel = index + 1 == panels.len();
        draw_panel(&mut svg, panel, &x_axis, top, bottom_panel, first_colour);
        first_colour += panel.series.len();
    }
    let _ = writeln!(
        svg,
        r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
        LEFT + PLOT_WIDTH / 2.0,
        height - 12.0,
        escape(x_label)
    );
    svg.push_str("</svg>\n");
    svg
}

fn draw_panel(
    svg: &mut String,
    panel: &PanelView<'_>,
    x_axis: &Axis,
    top: f64,
    x_tick_labels: bool,
    first_colour: usize,
) {
    let references: Vec<&Reference<'_>> =
        panel.references.iter().filter(|r| is_plotted(r.value)).collect();
    let y_axis = Axis::fit(
        panel
            .series
            .iter()
            .flat_map(|s| plotted_points(&s.points))
            .map(|p| p.1)
            .chain(references.iter().map(|r| r.value)),
    );
    let bottom = top + PANEL_HEIGHT;
    let right = LEFT + PLOT_WIDTH;
    let px = |x: f64| LEFT + x_axis.fraction(x) * PLOT_WIDTH;
    let py = |y: f64| bottom - y_axis.fraction(y) * PANEL_HEIGHT;
    for (x, label) in x_axis.ticks() {
        let _ = write!(
            svg,
            r##"<line x1="{0:.2}" y1="{top}" x2="{0:.2}" y2="{bottom}" stroke="#ddd"/>"##,
            px(x)
        );
        if x_tick_labels {
            let _ = write!(
                svg,
                r#"<text x="{:.2}" y="{}" text-anchor="middle">{label}</text>"#,
                px(x),
                bottom + 16.0
            );
        }
        svg.push('\n');
    }
    for (y, label) in y_axis.ticks() {
        let _ = writeln!(
            svg,
            r##"<line x1="{LEFT}" y1="{0:.2}" x2="{right}" y2="{0:.2}" stroke="#ddd"/><text x="{1}" y="{2:.2}" text-anchor="end">{label}</text>"##,
            py(y),
            LEFT - 6.0,
            py(y) + 4.0
        );
    }
    let _ = writeln!(
        svg,
        r#"<text x="18" y="{0}" text-anchor="middle" transform="rotate(-90 18 {0})">{1}</text>"#,
        top + PANEL_HEIGHT / 2.0,
        escape(panel.y_label)
    );
    for reference in references {
        let y = py(reference.value);
        // Above the line, unless that would put the label on the frame.
        let label_y = if y - top >= 18.0 { y - 5.0 } else { y + 14.0 };
        let _ = writeln!(
            svg,
            r#"<line x1="{LEFT}" y1="{y:.2}" x2="{right}" y2="{y:.2}" stroke="{REFERENCE_GREY}" stroke-width="1.2" stroke-dasharray="6 4"/><text x="{}" y="{label_y:.2}" text-anchor="end" fill="{REFERENCE_GREY}" stroke="white" stroke-width="3" paint-order="stroke">{}</text>"#,
            right - 4.0,
            escape(reference.label)
        );
    }
    for (index, series) in panel.series.iter().enumerate() {
        let colour = COLOURS[(first_colour + index) % COLOURS.len()];
        for run in unbroken_runs(&series.points) {
            // A point with no plotted neighbour has no line through it: it is drawn as a dot
            // (a walk of one step, a gap on either side).
            if let [(x, y)] = run {
                let _ = writeln!(
                    svg,
                    r#"<circle cx="{:.2}" cy="{:.2}" r="3" fill="{colour}"/>"#,
                    px(*x),
                    py(*y)
                );
                continue;
            }
            let points: Vec<String> =
                run.iter().map(|&(x, y)| format!("{:.2},{:.2}", px(x), py(y))).collect();
            let _ = writeln!(
                svg,
                r#"<polyline fill="none" stroke="{colour}" stroke-width="1.8" points="{}"/>"#,
                points.join(" ")
            );
        }
        let legend_y = top + 10.0 + 20.0 * index as f64;
        let legend_x = right + 12.0;
        let _ = writeln!(
            svg,
            r#"<line x1="{legend_x}" y1="{legend_y}" x2="{}" y2="{legend_y}" stroke="{colour}" stroke-width="2"/><text x="{}" y="{}">{}</text>"#,
            legend_x + 22.0,
            legend_x + 28.0,
            legend_y + 4.0,
            escape(series.name)
        );
    }
    // The frame last, over the grid lines at the axis ends.
    let _ = writeln!(
        svg,
        r##"<rect x="{LEFT}" y="{top}" width="{PLOT_WIDTH}" height="{PANEL_HEIGHT}" fill="none" stroke="#444"/>"##
    );
}

fn is_plotted(value: f64) -> bool {
    value.is_finite() && value.abs() <= LARGEST_PLOTTED
}

fn is_plotted_point(&(x, y): &(f64, f64)) -> bool {
    is_plotted(x) && is_plotted(y)
}

fn plotted_points(points: &[(f64, f64)]) -> impl Iterator<Item = (f64, f64)> + '_ {
    points.iter().copied().filter(is_plotted_point)
}

/// The stretches of a line between points that cannot be plotted: the line is broken there
/// rather than joined across the gap.
fn unbroken_runs(points: &[(f64, f64)]) -> impl Iterator<Item = &[(f64, f64)]> {
    points.split(|point| !is_plotted_point(point)).filter(|run| !run.is_empty())
}

/// A round tick spacing, `mantissa` (1, 2 or 5) × 10^`exponent`.
#[derive(Clone, Copy)]
struct Step {
    mantissa: f64,
    exponent: i32,
}

impl Step {
    /// `index` steps from zero. Dividing by an exact power of ten (rather than multiplying
    /// by an inexact 0.1) makes tick 3 of step 0.001 exactly the number 0.003.
    fn times(self, index: f64) -> f64 {
        let multiple = index * self.mantissa;
        let value = if self.exponent >= 0 {
            multiple * 10f64.powi(self.exponent)
        } else {
            multiple / 10f64.powi(-self.exponent)
        };
        // Tick 0 can come out as -0, which would print as "-0".
        if value == 0.0 { 0.0 } else { value }
    }

    /// The indices of the ticks from the one at or below `low` to the one at or above
    /// `high`. A value within rounding error of a tick counts as on it, so that 0.3 does not
    /// call for a tick past 0.3 because 0.3 / 0.1 is 2.9999999999999996.
    fn enclosing(self, low: f64, high: f64) -> (f64, f64) {
        let size = self.times(1.0);
        ((low / size + 1e-9).floor(), (high / size - 1e-9).ceil())
    }
}

/// An axis from its lowest tick to its highest.
struct Axis {
    step: Step,
    first_index: f64,
    tick_count: usize,
}

impl Axis {
    /// The axis for these values (all of them plottable): the finest round step that gives
    /// at most [`MAX_TICKS`] ticks enclosing them, which gives at least 4, because the
    /// next finer step gave more than 8 and is at most 2.5 times finer.
    fn fit(values: impl Iterator<Item = f64>) -> Axis {
        let (low, high) = values
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), v| (low.min(v), high.max(v)));
        let (low, high) = if low <= high { widened(low, high) } else { (0.0, 1.0) };
        // 10^coarsest exceeds the span, so the first candidate, 10^(coarsest - 2), is at
        // most a tenth of it: too fine.
        let coarsest = (high - low).log10().floor() as i32 + 1;
        let fits = |step: &Step| {
            let (first, last) = step.enclosing(low, high);
            last - first + 1.0 <= MAX_TICKS
        };
        let step = (coarsest - 2..=coarsest)
            .flat_map(|exponent| [1.0, 2.0, 5.0].map(|mantissa| Step { mantissa, exponent }))
            .find(fits)
            .unwrap_or(Step { mantissa: 5.0, exponent: coarsest });
        let (first, last) = step.enclosing(low, high);
        // At least two ticks, so that the axis has a length to divide by.
        let tick_count = (last - first + 1.0).clamp(2.0, MAX_TICKS) as usize;
        Axis { step, first_index: first, tick_count }
    }

    fn min(&self) -> f64 {
        self.step.times(self.first_index)
    }

    fn max(&self) -> f64 {
        self.step.times(self.first_index + (self.tick_count - 1) as f64)
    }

    /// Where `value` falls along the axis, 0 at its lowest tick and 1 at its highest.
    fn fraction(&self, value: f64) -> f64 {
        (value - self.min()) / (self.max() - self.min())
    }

    fn tick_values(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.tick_count).map(|i| self.step.times(self.first_index + i as f64))
    }

    /// Each tick's value and label. Labels carry the decimals the step needs, all the same
    /// number of them so that they line up, or scientific notation where the plain labels
    /// would be too long for the margin and scientific ones are shorter.
    fn ticks(&self) -> Vec<(f64, String)> {
        let decimals = usize::try_from(-self.step.exponent).unwrap_or(0);
        let plain: Vec<(f64, String)> =
            self.tick_values().map(|v| (v, format!("{v:.decimals$}"))).collect();
        let longest = |labels: &[(f64, String)]| labels.iter().map(|l| l.1.len()).max();
        if longest(&plain) <= Some(LONGEST_PLAIN_LABEL) {
            return plain;
        }
        let scientific: Vec<(f64, String)> =
            self.tick_values().map(|v| (v, scientific(v, self.step.exponent))).collect();
        if longest(&scientific) < longest(&plain) { scientific } else { plain }
    }
}

/// The range to fit an axis to, from the data's: one widened around its value when it is too
/// narrow to divide into distinct ticks (a constant, or a spread lost in rounding).
fn widened(low: f64, high: f64) -> (f64, f64) {
    let magnitude = low.abs().max(high.abs());
    let span = high - low;
    if span > 1e-9 * magnitude && span > 1e-100 {
        return (low, high);
    }
    let centre = low / 2.0 + high / 2.0;
    let half_width = if centre.abs() > 1e-100 { 0.1 * centre.abs() } else { 1.0 };
    (centre - half_width, centre + half_width)
}

/// `value` in scientific notation with the digits down to 10^`step_exponent`: 1.2e-7 on a
/// step of 1e-8 or 2e-8.
fn scientific(value: f64, step_exponent: i32) -> String {
    if value == 0.0 {
        return "0".into();
    }
    let leading = value.abs().log10().floor() as i32;
    let digits = usize::try_from(leading.saturating_sub(step_exponent)).unwrap_or(0);
    format!("{value:.digits$e}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::svg::assert_all_numbers_finite;

    fn axis_for(values: &[f64]) -> Axis {
        Axis::fit(values.iter().copied())
    }

    fn labels(axis: &Axis) -> Vec<String> {
        axis.ticks().into_iter().map(|(_, label)| label).collect()
    }

    #[test]
    fn a_small_ratio_gets_ticks_a_thousandth_apart() {
        let axis = axis_for(&[0.0, 0.0046]);
        let values: Vec<f64> = axis.tick_values().collect();
        assert_eq!(values, [0.0, 0.001, 0.002, 0.003, 0.004, 0.005]);
        assert_eq!(labels(&axis), ["0.000", "0.001", "0.002", "0.003", "0.004", "0.005"]);
    }

    #[test]
    fn a_range_across_zero_gets_steps_of_five() {
        let axis = axis_for(&[-3.0, 17.0]);
        assert_eq!(labels(&axis), ["-5", "0", "5", "10", "15", "20"]);
        assert_eq!((axis.min(), axis.max()), (-5.0, 20.0));
    }

    #[test]
    fn labels_have_no_rounding_noise_and_no_negative_zero() {
        assert_eq!(
            labels(&axis_for(&[-0.45, 0.0])),
            ["-0.5", "-0.4", "-0.3", "-0.2", "-0.1", "0.0"]
        );
        assert_eq!(
            labels(&axis_for(&[-0.25, 0.7])),
            ["-0.4", "-0.2", "0.0", "0.2", "0.4", "0.6", "0.8"]
        );
    }

    #[test]
    fn every_axis_has_four_to_eight_round_ticks_enclosing_its_data() {
        let ranges = [
            (0.0, 1.0),
            (0.0, 0.18),
            (81.99, 90.0),
            (-1e-7, 3e-7),
            (1e6, 1e6 + 3.0),
            (12.0, 12.0),
            (0.0, 0.0),
            (-5e299, 1e300),
            (1e-200, 3e-200),
            (-7.3, -7.2999),
        ];
        for (low, high) in ranges {
            let axis = axis_for(&[low, high]);
            let count = axis.tick_values().count();
            assert!((4..=8).contains(&count), "{count} ticks for {low}..{high}");
            assert!(axis.min() <= low && axis.max() >= high, "{low}..{high}");
            assert!([1.0, 2.0, 5.0].contains(&axis.step.mantissa));
            let labels = labels(&axis);
            let mut distinct = labels.clone();
            distinct.dedup();
            assert_eq!(distinct, labels, "{low}..{high}");
        }
    }

    #[test]
    fn large_and_tiny_values_get_scientific_labels() {
        assert_eq!(
            labels(&axis_for(&[0.0, 4.6e-9])),
            ["0", "1e-9", "2e-9", "3e-9", "4e-9", "5e-9"]
        );
        assert_eq!(
            labels(&axis_for(&[0.0, 3e9])),
            ["0", "5e8", "1.0e9", "1.5e9", "2.0e9", "2.5e9", "3.0e9"]
        );
    }

    #[test]
    fn references_are_drawn_and_widen_the_axis() {
        let svg = panels(
            "t",
            "x",
            &[Panel {
                y_label: "F/N",
                series: vec![Series { name: "F/N", points: vec![(0.0, 0.0), (1.0, 0.002)] }],
                references: vec![Reference { label: "paper: f > 0.005", value: 0.005 }],
            }],
        );
        assert!(svg.contains("paper: f &gt; 0.005"), "{svg}");
        assert!(svg.contains(">0.005</text>"), "{svg}");
        assert!(svg.contains("stroke-dasharray"), "{svg}");
    }

    #[test]
    fn stacked_panels_share_the_x_axis_and_label_it_once() {
        let series = |name, scale: f64| Series {
            name,
            points: (0..=20).map(|k| (f64::from(k), scale * f64::from(k))).collect(),
        };
        let svg = panels(
            "title",
            "t, s",
            &[
                Panel { y_label: "F/N", series: vec![series("F/N", 0.0002)], references: vec![] },
                Panel { y_label: "M/N, m", series: vec![series("M/N", 0.01)], references: vec![] },
            ],
        );
        assert_eq!(svg.matches(r#"<rect x="#).count(), 2, "two frames");
        for x_label in ["0", "5", "10", "15", "20"] {
            let text = format!(r#"text-anchor="middle">{x_label}</text>"#);
            assert_eq!(svg.matches(&text).count(), 1, "{x_label} under the bottom panel only");
        }
        assert!(svg.contains(">0.004</text>") && svg.contains(">0.20</text>"), "{svg}");
        assert!(svg.contains(">F/N</text>") && svg.contains(">M/N, m</text>"));
    }

    #[test]
    fn a_long_legend_name_is_not_cut_at_the_figure_edge() {
        let name = "needed by the desired motion, M11 of the mixed system";
        let svg =
            line_chart("t", "x", "y", &[Series { name, points: vec![(0.0, 0.0), (1.0, 1.0)] }]);
        let number_after = |text: &str, key: &str| -> f64 {
            let start = text.find(key).expect(key) + key.len();
            text[start..].split('"').next().unwrap().parse().unwrap()
        };
        let width = number_after(&svg, r#"<svg xmlns="http://www.w3.org/2000/svg" width=""#);
        let label = &svg[..svg.find(&format!(">{name}</text>")).unwrap()];
        let label_x = number_after(&label[label.rfind("<text").unwrap()..], r#"x=""#);
        // 7 px bounds a character of the 12 px sans-serif font.
        assert!(label_x + 7.0 * name.len() as f64 <= width, "{label_x} + name > {width}");
    }

    #[test]
    fn every_number_written_is_finite_whatever_the_input() {
        let awkward = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, f64::MAX, -f64::MAX];
        let mut points: Vec<(f64, f64)> = (0..10).map(|k| (f64::from(k), f64::from(k))).collect();
        for (k, &bad) in awkward.iter().enumerate() {
            points.push((bad, 1.0));
            points.push((10.0 + k as f64, bad));
        }
        let inputs = [
            vec![],
            vec![Series { name: "empty", points: vec![] }],
            vec![Series { name: "not a number", points: vec![(f64::NAN, f64::NAN); 3] }],
            vec![Series { name: "one point", points: vec![(1.0, 2.0)] }],
            vec![Series { name: "mixed <&>\u{0}", points }],
        ];
        for series in &inputs {
            let svg = line_chart("a \"title\"", "x", "y", series);
            assert_all_numbers_finite(&svg);
            assert!(svg.matches("<text").count() >= 8, "axes with tick labels: {svg}");
            assert!(!svg.contains('\u{0}') && !svg.contains("<&>"));
        }
        let references = vec![
            Reference { label: "not a number", value: f64::NAN },
            Reference { label: "unbounded", value: f64::INFINITY },
        ];
        assert_all_numbers_finite(&panels("", "", &[]));
        assert_all_numbers_finite(&panels(
            "",
            "",
            &[Panel { y_label: "", series: vec![], references }],
        ));
    }

    #[test]
    fn a_point_with_no_neighbour_is_drawn_as_a_dot() {
        let points = vec![(0.0, 0.0), (1.0, f64::NAN), (2.0, 1.0), (3.0, 2.0)];
        let svg = line_chart("", "", "", &[Series { name: "lone", points }]);
        assert_eq!(svg.matches("<circle").count(), 1, "{svg}");
        assert_eq!(svg.matches("<polyline").count(), 1, "{svg}");
    }

    #[test]
    fn a_line_is_broken_at_a_point_it_cannot_plot() {
        let points = vec![(0.0, 0.0), (1.0, 1.0), (2.0, f64::NAN), (3.0, 1.0), (4.0, 0.0)];
        let svg = line_chart("", "", "", &[Series { name: "gap", points }]);
        assert_eq!(svg.matches("<polyline").count(), 2, "{svg}");
    }
}
