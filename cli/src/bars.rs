//! Horizontal bar charts as SVG, written directly like the line charts ([`crate::plot`]):
//! groups of labelled bars, one group per quantity, each bar drawn from a zero line to its
//! value (left for negative, right for positive) with the value written at its end, so that
//! the largest effects are read at a glance. Each group has its own scale, symmetric about
//! zero; every number written is finite (a bar whose value is not is left out).

use crate::svg::escape;
use std::fmt::Write;

/// One bar: what it is and its value.
pub struct Bar<'a> {
    pub label: &'a str,
    pub value: f64,
}

/// A titled group of bars, drawn in the order given.
pub struct BarGroup<'a> {
    pub title: &'a str,
    pub bars: Vec<Bar<'a>>,
}

const WIDTH: f64 = 820.0;
const LABELS: f64 = 230.0;
const BAR_AREA: f64 = 480.0;
const BAR_HEIGHT: f64 = 18.0;
const BAR_GAP: f64 = 6.0;
const GROUP_TITLE: f64 = 30.0;
const TOP: f64 = 50.0;
const BOTTOM: f64 = 40.0;
const POSITIVE: &str = "#1f77b4";
const NEGATIVE: &str = "#d62728";

/// An SVG document with `groups` stacked top to bottom under `title`, `caption` below.
pub fn bar_chart(title: &str, caption: &str, groups: &[BarGroup<'_>]) -> String {
    let rows: usize = groups.iter().map(|group| group.bars.len().max(1)).sum();
    let height =
        TOP + BOTTOM + groups.len() as f64 * GROUP_TITLE + rows as f64 * (BAR_HEIGHT + BAR_GAP);
    let mut svg = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{height:.0}" viewBox="0 0 {WIDTH} {height:.0}" font-family="sans-serif" font-size="12">"#
    );
    let _ = write!(svg, r#"<rect width="{WIDTH}" height="{height:.0}" fill="white"/>"#);
    let _ = write!(
        svg,
        r#"<text x="{}" y="26" font-size="15" text-anchor="middle">{}</text>"#,
        WIDTH / 2.0,
        escape(title)
    );
    let zero = LABELS + BAR_AREA / 2.0;
    let mut y = TOP;
    for group in groups {
        let _ = write!(
            svg,
            r#"<text x="10" y="{:.1}" font-weight="bold">{}</text>"#,
            y + 18.0,
            escape(group.title)
        );
        y += GROUP_TITLE;
        let bars: Vec<&Bar<'_>> = group.bars.iter().filter(|bar| bar.value.is_finite()).collect();
        let largest = bars.iter().map(|bar| bar.value.abs()).fold(0.0, f64::max);
        let scale = if largest > 0.0 { (BAR_AREA / 2.0 - 60.0) / largest } else { 0.0 };
        let group_top = y;
        for bar in &bars {
            let length = bar.value * scale;
            let (x, colour) =
                if length < 0.0 { (zero + length, NEGATIVE) } else { (zero, POSITIVE) };
            let _ = write!(
                svg,
                r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"#,
                LABELS - 8.0,
                y + 13.0,
                escape(bar.label)
            );
            let _ = write!(
                svg,
                r#"<rect x="{x:.2}" y="{y:.1}" width="{:.2}" height="{BAR_HEIGHT}" fill="{colour}"/>"#,
                length.abs()
            );
            let (anchor, end) = if length < 0.0 {
                ("end", zero + length - 4.0)
            } else {
                ("start", zero + length + 4.0)
            };
            let _ = write!(
                svg,
                r#"<text x="{end:.2}" y="{:.1}" text-anchor="{anchor}">{:+.3}</text>"#,
                y + 13.0,
                bar.value
            );
            y += BAR_HEIGHT + BAR_GAP;
        }
        if bars.is_empty() {
            let _ = write!(
                svg,
                r##"<text x="{zero:.1}" y="{:.1}" text-anchor="middle" fill="#777">no number moves it</text>"##,
                y + 13.0
            );
            y += BAR_HEIGHT + BAR_GAP;
        }
        let _ = write!(
            svg,
            r##"<line x1="{zero:.1}" y1="{:.1}" x2="{zero:.1}" y2="{:.1}" stroke="#333"/>"##,
            group_top - 2.0,
            y - BAR_GAP + 2.0
        );
    }
    let _ = write!(
        svg,
        r#"<text x="{}" y="{:.1}" text-anchor="middle">{}</text>"#,
        WIDTH / 2.0,
        height - 14.0,
        escape(caption)
    );
    svg.push_str("</svg>\n");
    svg
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bars_point_the_way_of_their_sign_and_every_number_is_finite() {
        let groups = [BarGroup {
            title: "min N",
            bars: vec![
                Bar { label: "m", value: 0.8 },
                Bar { label: "l", value: -0.4 },
                Bar { label: "broken", value: f64::NAN },
            ],
        }];
        let svg = bar_chart("t", "c", &groups);
        assert!(!svg.contains("NaN") && !svg.contains("inf"), "{svg}");
        assert!(!svg.contains("broken"), "a bar that is not a number is left out");
        // The positive bar starts at the zero line, the negative one ends there, half as long.
        let zero = LABELS + BAR_AREA / 2.0;
        let full = BAR_AREA / 2.0 - 60.0;
        assert!(
            svg.contains(&format!(r#"<rect x="{zero:.2}" y="80.0" width="{full:.2}""#)),
            "{svg}"
        );
        let half = full / 2.0;
        assert!(
            svg.contains(&format!(r#"<rect x="{:.2}" y="104.0" width="{half:.2}""#, zero - half))
        );
        assert!(svg.contains("+0.800") && svg.contains("-0.400"));
    }
}
