//! An animated stick figure of a biped's walk, for `exo gait`: paper B's 7-link biped stepping
//! on, step after step, drawn as one self-contained SVG that plays by itself.
//!
//! The motion is written as SMIL `<animate>` elements, which every current browser plays from
//! the file alone: there is no JavaScript to trust, no video encoder to install and no player
//! to ship, and the file stays text that can be diffed and checked. The legs and the torso
//! move through the frames in real time and loop; the floor, the hip's trail and a tick at
//! every footfall stay still; a label names the step on show.
//!
//! Every number written into the SVG is finite whatever the input: a frame with a time or a
//! point that is not finite (or beyond ±1e300) is left out, and numbers are written with a
//! fixed number of decimals so that the same walk always gives the same file.

use crate::svg::escape;
use std::collections::BTreeSet;
use std::fmt::Write;

/// One instant of the walk, every point in the world frame (metres; x forward, y up, the floor at y = 0).
pub struct Frame {
    /// Since the walk began, s. Frames come in increasing t (equal t may repeat at a step's switch; keep the animation valid then).
    pub t: f64,
    pub hip: [f64; 2],
    /// Front, rear (as the current step names them; the legs swap at every touchdown, so draw each leg by its index, not by identity).
    pub knees: [[f64; 2]; 2],
    pub ankles: [[f64; 2]; 2],
    /// The torso drawn from the hip to this point.
    pub torso_top: [f64; 2],
    /// Which step the frame belongs to, from 1.
    pub step: usize,
}

/// At most one frame per this many seconds of motion is drawn, besides each step's first and
/// last frames and the walk's last, so that the file grows with the walk's duration and not
/// with the simulation's output rate: a 20-step walk stays a few hundred kB. The count of
/// frames drawn is at most span / `FRAME_INTERVAL` + the number of step changes + 2.
const FRAME_INTERVAL: f64 = 0.005;
/// The SVG is never wider than this many pixels: a long walk is scaled down to fit.
const WIDTH_BUDGET: f64 = 1200.0;
/// The walk's drawing is never taller than this many pixels (title and label aside), so that
/// a point thrown high does not stretch the figure off the screen.
const HEIGHT_BUDGET: f64 = 600.0;
/// The scale of a walk short enough to fit the budgets at it.
const PIXELS_PER_METRE: f64 = 300.0;
/// Room around the walk's points, in metres, so that no line touches the figure's edge.
const MARGIN: f64 = 0.1;
/// The band above the drawing that holds the title and the step label, in pixels.
const TEXT_BAND: f64 = 50.0;
/// The figure is at least this wide, in pixels, so that the step label is never cut.
const LABEL_WIDTH: f64 = 300.0;
/// An upper bound on the width of one character of the 14 px title.
const TITLE_CHARACTER_WIDTH: f64 = 7.5;
/// Coordinates and times beyond this are left out like non-finite ones: the view's
/// arithmetic (the extent of the walk, the scale fitting it) must not overflow to infinity.
const LARGEST_DRAWN: f64 = 1e300;
/// `dur` is written to the millisecond, and a `dur` of zero is an error that stops the
/// animation, so a shorter walk is played over this long, s.
const SHORTEST_DURATION: f64 = 0.001;
/// The front and the rear leg of the current step. The legs swap at every touchdown, so a
/// colour marks a role (front or rear), not one leg throughout.
const LEG_COLOURS: [&str; 2] = ["#1f77b4", "#d62728"];
const TORSO_COLOUR: &str = "#333";

/// The walk as an animated SVG: `frames` played in real time (the animation's duration is the frames' time span, looping), with the floor, a title saying `title` (escaped with `crate::svg::escape`), and a time/step label that changes with the frames. `None` if there are fewer than two frames or the span is not positive.
///
/// Frames with a time or a point that cannot be drawn are left out first, so `None` also
/// when fewer than two frames can be drawn, or their span is not finite.
pub fn animated_walk(title: &str, frames: &[Frame]) -> Option<String> {
    let drawable: Vec<&Frame> = frames.iter().filter(|frame| is_drawable(frame)).collect();
    let (first, last) = (drawable.first()?, drawable.last()?);
    let span = last.t - first.t;
    if drawable.len() < 2 || !span.is_finite() || span <= 0.0 {
        return None;
    }
    let shown = decimate(&drawable);
    let key_times = key_times(&shown, first.t, span);
    let view = View::fit(title, &drawable);
    let timing = Timing {
        key_times: key_times.iter().map(|key| format!("{key:.6}")).collect::<Vec<_>>().join(";"),
        duration: format!("{:.3}", span.max(SHORTEST_DURATION)),
    };

    let (width, height) = (view.width, view.height);
    let mut svg = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.1} {height:.1}" font-family="sans-serif">"#
    );
    svg.push('\n');
    svg.push_str("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
    let _ = writeln!(svg, r#"<text x="10" y="20" font-size="14">{}</text>"#, escape(title));
    write_step_labels(&mut svg, &shown, &key_times, &timing);

    let ground = view.y(0.0);
    let _ = writeln!(
        svg,
        r##"<line x1="0.0" y1="{ground:.1}" x2="{width:.1}" y2="{ground:.1}" stroke="#444"/>"##
    );
    write_footfalls(&mut svg, &view, &shown, ground);
    let trail: Vec<String> = shown.iter().map(|frame| view.point(frame.hip)).collect();
    let _ = writeln!(
        svg,
        r##"<polyline points="{}" fill="none" stroke="#999" stroke-opacity="0.5" stroke-width="1"/>"##,
        trail.join(" ")
    );

    // The rear leg first, so that the front one is drawn over it where they cross.
    for leg in [1, 0] {
        let poses: Vec<String> = shown.iter().map(|frame| view.leg(frame, leg)).collect();
        let _ = write!(
            svg,
            r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="3" stroke-linejoin="round">"#,
            poses[0], LEG_COLOURS[leg]
        );
        write_animate(&mut svg, "points", &poses, &timing);
        svg.push_str("</polyline>\n");
    }
    let ends: [Vec<(f64, f64)>; 2] = [
        shown.iter().map(|frame| view.at(frame.hip)).collect(),
        shown.iter().map(|frame| view.at(frame.torso_top)).collect(),
    ];
    let _ = write!(
        svg,
        r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{TORSO_COLOUR}" stroke-width="4" stroke-linecap="round">"#,
        ends[0][0].0, ends[0][0].1, ends[1][0].0, ends[1][0].1
    );
    for (end, (x_name, y_name)) in ends.iter().zip([("x1", "y1"), ("x2", "y2")]) {
        let xs: Vec<String> = end.iter().map(|(x, _)| format!("{x:.1}")).collect();
        let ys: Vec<String> = end.iter().map(|(_, y)| format!("{y:.1}")).collect();
        write_animate(&mut svg, x_name, &xs, &timing);
        write_animate(&mut svg, y_name, &ys, &timing);
    }
    svg.push_str("</line>\n</svg>\n");
    Some(svg)
}

fn is_drawable(frame: &Frame) -> bool {
    let is_drawn = |value: f64| value.is_finite() && value.abs() <= LARGEST_DRAWN;
    is_drawn(frame.t) && points(frame).all(|[x, y]| is_drawn(x) && is_drawn(y))
}

/// Every point of a frame: the hip, both knees, both ankles and the torso's top.
fn points(frame: &Frame) -> impl Iterator<Item = [f64; 2]> + '_ {
    [frame.hip, frame.torso_top].into_iter().chain(frame.knees).chain(frame.ankles)
}

/// The frames to draw, out of `frames`: in each step, its first frame, frames at least
/// [`FRAME_INTERVAL`] after the last one kept and before the step's last, and the step's last
/// (unless the step is shorter than the interval); then the walk's last frame.
///
/// A step's last frame is kept so that the figure jumps from one step's end to the next one's
/// start, where the legs swap their roles, instead of sliding between them with the legs
/// crossing over. Each step then gives at most its duration / interval + 1 frames, which with
/// the walk's last frame is the bound [`FRAME_INTERVAL`] states.
fn decimate<'f>(frames: &[&'f Frame]) -> Vec<&'f Frame> {
    let mut kept: Vec<&Frame> = Vec::new();
    for run in frames.chunk_by(|a, b| a.step == b.step) {
        let Some((start, rest)) = run.split_first() else { continue };
        kept.push(*start);
        let Some((end, middle)) = rest.split_last() else { continue };
        let mut last_kept = start.t;
        for frame in middle {
            if frame.t >= last_kept + FRAME_INTERVAL && frame.t <= end.t - FRAME_INTERVAL {
                kept.push(*frame);
                last_kept = frame.t;
            }
        }
        if end.t - start.t >= FRAME_INTERVAL {
            kept.push(*end);
        }
    }
    if let (Some(walk_end), Some(kept_end)) = (frames.last(), kept.last())
        && !std::ptr::eq(*walk_end, *kept_end)
    {
        kept.push(*walk_end);
    }
    kept
}

/// Each frame's time as a fraction of the walk's span, from `start`: 0 for the first and 1
/// for the last (exactly, as `span` is the last's time less the first's). Frames out of order
/// are held at the latest fraction so far, so that the fractions never decrease whatever the
/// input; at a touchdown's repeated time two fractions are equal, which SMIL plays as a jump.
fn key_times(frames: &[&Frame], start: f64, span: f64) -> Vec<f64> {
    let mut latest = 0.0f64;
    frames
        .iter()
        .map(|frame| {
            latest = latest.max(((frame.t - start) / span).clamp(0.0, 1.0));
            latest
        })
        .collect()
}

/// What every `<animate>` of the figure shares: the frames' times and the loop's duration,
/// written once.
struct Timing {
    key_times: String,
    duration: String,
}

fn write_animate(svg: &mut String, attribute: &str, values: &[String], timing: &Timing) {
    let _ = write!(
        svg,
        r#"<animate attributeName="{attribute}" values="{}" keyTimes="{}" dur="{}s" repeatCount="indefinite" calcMode="linear"/>"#,
        values.join(";"),
        timing.key_times,
        timing.duration
    );
}

/// One label per step, shown while the step is: SMIL cannot animate a text's content, so each
/// label's visibility is switched (discretely) at its step's first frame and the next step's.
/// A label's static visibility is the one at time 0, so that a viewer that does not play SMIL
/// shows the first step's label under the first pose.
fn write_step_labels(svg: &mut String, frames: &[&Frame], key_times: &[f64], timing: &Timing) {
    let mut starts: Vec<usize> = Vec::new();
    for (index, frame) in frames.iter().enumerate() {
        if starts.last().is_none_or(|&start| frames[start].step != frame.step) {
            starts.push(index);
        }
    }
    for (run, &start) in starts.iter().enumerate() {
        let next = starts.get(run + 1).copied();
        let shown_from = key_times[start];
        let mut switches: Vec<(f64, &str)> = vec![(0.0, "hidden"), (shown_from, "visible")];
        if let Some(next) = next {
            switches.push((key_times[next], "hidden"));
        }
        // Equal times keep the later switch, so that the times strictly increase (which a
        // discrete animation needs to be unambiguous) and the first stays 0; the last is 1.
        let mut timeline: Vec<(f64, &str)> = Vec::new();
        for (time, visibility) in switches {
            match timeline.last_mut() {
                Some(last) if last.0 >= time => last.1 = visibility,
                _ => timeline.push((time, visibility)),
            }
        }
        if let Some(&(time, visibility)) = timeline.last()
            && time < 1.0
        {
            timeline.push((1.0, visibility));
        }
        let until = next.map_or(frames[frames.len() - 1].t, |next| frames[next].t);
        let label =
            format!("step {}, t = {:.2} s to {:.2} s", frames[start].step, frames[start].t, until);
        let values: Vec<&str> = timeline.iter().map(|&(_, visibility)| visibility).collect();
        let times: Vec<String> = timeline.iter().map(|(time, _)| format!("{time:.6}")).collect();
        let _ = writeln!(
            svg,
            r#"<text x="10" y="40" font-size="12" visibility="{}">{label}<animate attributeName="visibility" values="{}" keyTimes="{}" dur="{}s" repeatCount="indefinite" calcMode="discrete"/></text>"#,
            values[0],
            values.join(";"),
            times.join(";"),
            timing.duration
        );
    }
}

/// A short tick on the floor under each ankle at the walk's first frame and at every step's
/// first frame: where the feet were put down. Ticks at the same tenth of a pixel are drawn
/// once, in order along the floor.
fn write_footfalls(svg: &mut String, view: &View, frames: &[&Frame], ground: f64) {
    // Each tick's x in tenths of a pixel, the precision it is written with, as an integer (the
    // x is finite and within the page), so that ticks at one place are one entry of the set.
    let mut footfalls: BTreeSet<i64> = BTreeSet::new();
    let mut previous_step = None;
    for frame in frames {
        if previous_step != Some(frame.step) {
            let tenths = frame.ankles.iter().map(|ankle| (view.x(ankle[0]) * 10.0).round() as i64);
            footfalls.extend(tenths);
        }
        previous_step = Some(frame.step);
    }
    for tenths in footfalls {
        let x = tenths as f64 / 10.0;
        let _ = writeln!(
            svg,
            r##"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="#444" stroke-width="2"/>"##,
            ground - 5.0,
            ground + 5.0
        );
    }
}

/// Where the world goes on the page: one scale for both axes (so the figure is not
/// distorted), the whole walk in view, the floor level with the page.
struct View {
    width: f64,
    height: f64,
    /// The page's x of the world's `left`.
    offset: f64,
    /// The world's x and y at the drawing's left and top edges.
    left: f64,
    top: f64,
    /// Pixels per metre.
    scale: f64,
}

impl View {
    /// The view of every point of `frames` (which are all drawable) and of the floor, at
    /// [`PIXELS_PER_METRE`] or smaller to fit the budgets, wide enough for `title` and the
    /// label, and centred.
    fn fit(title: &str, frames: &[&Frame]) -> View {
        let (mut x_min, mut x_max) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut y_min, mut y_max) = (0.0f64, 0.0f64);
        for [x, y] in frames.iter().flat_map(|frame| points(frame)) {
            (x_min, x_max) = (x_min.min(x), x_max.max(x));
            (y_min, y_max) = (y_min.min(y), y_max.max(y));
        }
        let (left, top) = (x_min - MARGIN, y_max + MARGIN);
        let (world_width, world_height) = (x_max + MARGIN - left, top - (y_min - MARGIN));
        let scale =
            PIXELS_PER_METRE.min(WIDTH_BUDGET / world_width).min(HEIGHT_BUDGET / world_height);
        let drawing_width = world_width * scale;
        let title_width = TITLE_CHARACTER_WIDTH * title.chars().count() as f64 + 20.0;
        let width = drawing_width.max(title_width.clamp(LABEL_WIDTH, WIDTH_BUDGET));
        View {
            width,
            height: TEXT_BAND + world_height * scale,
            offset: (width - drawing_width) / 2.0,
            left,
            top,
            scale,
        }
    }

    fn x(&self, x: f64) -> f64 {
        self.offset + (x - self.left) * self.scale
    }

    fn y(&self, y: f64) -> f64 {
        TEXT_BAND + (self.top - y) * self.scale
    }

    fn at(&self, [x, y]: [f64; 2]) -> (f64, f64) {
        (self.x(x), self.y(y))
    }

    /// A point as a polyline's `x,y`.
    fn point(&self, world: [f64; 2]) -> String {
        let (x, y) = self.at(world);
        format!("{x:.1},{y:.1}")
    }

    /// Leg `leg` (0 front, 1 rear) of `frame` as a polyline's points: hip, knee, ankle.
    fn leg(&self, frame: &Frame, leg: usize) -> String {
        [frame.hip, frame.knees[leg], frame.ankles[leg]].map(|joint| self.point(joint)).join(" ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Duration of one step of the test walk, s.
    const STEP_TIME: f64 = 0.5;
    /// The test walk's step length, m.
    const STEP_LENGTH: f64 = 0.5;

    /// A walk of `steps` steps, a frame every `frame_time` seconds, each step's last frame at
    /// the same time as the next one's first (a touchdown), the legs swapped there: the front
    /// leg stands, the rear one swings through to land in front.
    fn walk(steps: usize, frame_time: f64) -> Vec<Frame> {
        let frames_per_step = (STEP_TIME / frame_time).round() as usize;
        let mut frames = Vec::new();
        for step in 1..=steps {
            let stance = (step as f64 - 0.5) * STEP_LENGTH;
            for index in 0..=frames_per_step {
                let progress = index as f64 / frames_per_step as f64;
                let hip = [stance - STEP_LENGTH / 2.0 + STEP_LENGTH * progress, 0.9];
                let swing = [
                    stance - STEP_LENGTH + 2.0 * STEP_LENGTH * progress,
                    0.05 + 0.1 * (std::f64::consts::PI * progress).sin(),
                ];
                let ankles = [[stance, 0.05], swing];
                let knee = |ankle: [f64; 2]| [(hip[0] + ankle[0]) / 2.0 + 0.05, 0.5];
                frames.push(Frame {
                    t: (step - 1) as f64 * STEP_TIME + index as f64 * frame_time,
                    hip,
                    knees: [knee(ankles[0]), knee(ankles[1])],
                    ankles,
                    torso_top: [hip[0] + 0.05, hip[1] + 0.5],
                    step,
                });
            }
        }
        frames
    }

    /// The value of the first attribute `name` in `element`.
    fn attribute<'s>(element: &'s str, name: &str) -> &'s str {
        let start = element.find(&format!(" {name}=\"")).expect("the attribute") + name.len() + 3;
        let length = element[start..].find('"').expect("the attribute's closing quote");
        &element[start..start + length]
    }

    /// Every `<animate …/>` element of `svg`, from its `<animate` to its `/>`.
    fn animates(svg: &str) -> Vec<&str> {
        svg.match_indices("<animate ")
            .map(|(at, _)| &svg[at..at + svg[at..].find("/>").expect("an unclosed <animate")])
            .collect()
    }

    /// The `<animate>` of the first leg drawn.
    fn leg_animate(svg: &str) -> &str {
        let mut legs = animates(svg).into_iter().filter(|a| a.contains("\"points\""));
        legs.next().expect("a leg's animation")
    }

    fn animated(frames: &[Frame]) -> String {
        animated_walk("walk", frames).expect("an animation")
    }

    #[test]
    fn every_animate_has_as_many_key_times_as_values_from_zero_to_one_never_decreasing() {
        let svg = animated(&walk(4, 0.001));
        let animates = animates(&svg);
        // Two legs, the torso's four ends, one label per step.
        assert_eq!(animates.len(), 2 + 4 + 4);
        for animate in animates {
            let values = attribute(animate, "values").split(';').count();
            let keys: Vec<f64> = attribute(animate, "keyTimes")
                .split(';')
                .map(|key| key.parse().expect("a number"))
                .collect();
            assert_eq!(keys.len(), values, "{animate}");
            assert_eq!(keys.first(), Some(&0.0), "{animate}");
            assert_eq!(keys.last(), Some(&1.0), "{animate}");
            assert!(keys.windows(2).all(|pair| pair[0] <= pair[1]), "{animate}");
            assert!(keys.iter().all(|key| (0.0..=1.0).contains(key)), "{animate}");
            assert_eq!(attribute(animate, "dur"), "2.000s");
        }
    }

    #[test]
    fn a_touchdown_is_a_jump_between_equal_key_times() {
        let svg = animated(&walk(2, 0.001));
        let leg = leg_animate(&svg);
        let keys: Vec<&str> = attribute(leg, "keyTimes").split(';').collect();
        assert!(keys.windows(2).any(|pair| pair == ["0.500000", "0.500000"]), "{leg}");
    }

    #[test]
    fn at_most_one_frame_per_interval_besides_step_changes_and_the_ends() {
        let frames = walk(20, 0.0005);
        let span = frames[frames.len() - 1].t - frames[0].t;
        let step_changes = frames.windows(2).filter(|pair| pair[0].step != pair[1].step).count();
        let svg = animated(&frames);
        let leg = leg_animate(&svg);
        let values = attribute(leg, "values").split(';').count();
        assert!(values as f64 <= span / FRAME_INTERVAL + step_changes as f64 + 2.0, "{values}");
        // Not decimated away either: the motion is still drawn at the interval.
        assert!(values as f64 >= span / FRAME_INTERVAL / 2.0, "{values}");
        assert!(svg.len() < 500_000, "{} bytes", svg.len());
    }

    #[test]
    fn a_nan_or_infinite_point_puts_no_nan_or_infinity_into_the_svg() {
        let mut frames = walk(2, 0.01);
        frames[3].knees[1][0] = f64::NAN;
        frames[7].hip[1] = f64::INFINITY;
        frames[9].ankles[0][1] = f64::MAX;
        frames[11].t = f64::NAN;
        let svg = animated(&frames);
        assert!(!svg.contains("NaN") && !svg.contains("inf"), "{svg}");
        for value in svg.split('"').skip(1).step_by(2) {
            for word in value.split([' ', ',', ';']).filter(|word| !word.is_empty()) {
                let number = word.trim_end_matches('s');
                if let Ok(number) = number.parse::<f64>() {
                    assert!(number.is_finite() && number.abs() < 1e4, "{word} in {svg}");
                }
            }
        }
    }

    #[test]
    fn fewer_than_two_frames_or_no_time_span_gives_none() {
        assert!(animated_walk("walk", &[]).is_none());
        let mut frames = walk(1, 0.1);
        frames.truncate(1);
        assert!(animated_walk("walk", &frames).is_none());
        let mut frames = walk(1, 0.1);
        frames.iter_mut().for_each(|frame| frame.t = 1.0);
        assert!(animated_walk("walk", &frames).is_none());
        let mut frames = walk(1, 0.1);
        frames.iter_mut().skip(1).for_each(|frame| frame.hip[0] = f64::NAN);
        assert!(animated_walk("walk", &frames).is_none());
    }

    #[test]
    fn the_title_is_escaped() {
        let svg = animated_walk("a <b> & \"c\"", &walk(1, 0.01)).unwrap_or_default();
        assert!(svg.contains(">a &lt;b&gt; &amp; &quot;c&quot;</text>"), "{svg}");
    }

    #[test]
    fn each_step_has_one_label_shown_from_its_start_to_the_next() {
        let svg = animated(&walk(3, 0.01));
        for step in 1..=3 {
            let start = (step - 1) as f64 * STEP_TIME;
            let label = format!(">step {step}, t = {start:.2} s to {:.2} s<", start + STEP_TIME);
            assert_eq!(svg.matches(&label).count(), 1, "{label} in {svg}");
        }
        let labels: Vec<&str> =
            animates(&svg).into_iter().filter(|a| a.contains("\"visibility\"")).collect();
        let timelines: Vec<[&str; 2]> =
            labels.iter().map(|a| [attribute(a, "values"), attribute(a, "keyTimes")]).collect();
        assert_eq!(
            timelines,
            [
                ["visible;hidden;hidden", "0.000000;0.333333;1.000000"],
                ["hidden;visible;hidden;hidden", "0.000000;0.333333;0.666667;1.000000"],
                ["hidden;visible;visible", "0.000000;0.666667;1.000000"],
            ]
        );
        assert!(labels.iter().all(|a| attribute(a, "calcMode") == "discrete"));
    }

    #[test]
    fn a_long_walk_is_scaled_down_to_the_width_budget() {
        let svg = animated(&walk(40, 0.01));
        let width: f64 = attribute(&svg, "width").parse().unwrap_or(f64::INFINITY);
        assert!(width <= WIDTH_BUDGET, "{width}");
        // Both ends of the walk are in view: every x of every point is inside the figure.
        for animate in animates(&svg) {
            if attribute(animate, "attributeName") == "points" {
                for point in attribute(animate, "values").split([';', ' ']) {
                    let x: f64 =
                        point.split(',').next().and_then(|x| x.parse().ok()).unwrap_or(-1.0);
                    assert!((0.0..=width).contains(&x), "{point}");
                }
            }
        }
    }

    #[test]
    fn every_footfall_is_ticked_once_on_the_floor() {
        let svg = animated(&walk(3, 0.01));
        // The first frame's two ankles, then one new ankle per touchdown.
        let ticks = svg.matches(r##"stroke="#444" stroke-width="2""##).count();
        assert_eq!(ticks, 2 + 2, "{svg}");
    }
}
