//! `exo walk MODEL.yaml [--h M] [--L M] [--T S] [--c NM] [--beta0 RAD] [--load KG] [--out DIR]
//! [--json] [--backend …]`: one single-support step of paper B's controller (Table 1's first
//! row by default): ρ (16), where the step ends, the stance foot's feasibility along it, and
//! the paper's figures: the ankle torque against β₁ (Fig. 2: the spring's along the step and
//! the nominal one the desired motion needs), the torso angle against time (Fig. 3) and the
//! swing foot's path (Fig. 4), each with the desired motion; the torques and the stance foot's
//! reactions; a stick figure of the step; and every sample as CSV.

use crate::backend::{Backend, open};
use crate::failure::{Failure, Problem};
use crate::flags::{finite, positive};
use crate::plot::{Series, line_chart};
use crate::report::Findings;
use exo_interface::Model;
use exo_papers::paper_b::gait::Gait;
use exo_papers::paper_b::one_step_study::{
    OneStepStudy, OneStepStudyError, Pose, StepRecord, study_one_step,
};
use exo_papers::paper_b::step::{StepSettings, WalkError};
use serde_json::{Map, Value, json};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// `exo walk`'s arguments.
#[derive(clap::Args)]
pub struct Args {
    /// The model file (YAML) of a biped laid out as paper B's.
    model: PathBuf,
    #[command(flatten)]
    flags: Flags,
    /// Where to write the figures and motion.csv (default `out/walk/<model>`).
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    backend: Backend,
}

/// The step's settings (SI units); Table 1's first row where one is not given.
#[derive(Debug, Clone, Copy, PartialEq, clap::Args)]
pub struct Flags {
    /// The hip's height h, m.
    #[arg(long = "h", default_value = "0.865", value_parser = positive, allow_hyphen_values = true)]
    pub height: f64,
    /// The step length L, m.
    #[arg(long = "L", default_value = "0.5", value_parser = positive, allow_hyphen_values = true)]
    pub length: f64,
    /// The step's duration T, s.
    #[arg(long = "T", default_value = "0.7", value_parser = positive, allow_hyphen_values = true)]
    pub period: f64,
    /// The ankle spring's stiffness c, N·m/rad.
    #[arg(long = "c", default_value = "-100", value_parser = finite, allow_hyphen_values = true)]
    pub stiffness: f64,
    /// The ankle spring's neutral angle β₁⁰, rad.
    #[arg(long = "beta0", default_value = "-0.177", value_parser = finite, allow_hyphen_values = true)]
    pub neutral_angle: f64,
    /// The load on the torso, kg (the model file's by default).
    #[arg(long, value_parser = finite, allow_hyphen_values = true)]
    pub load: Option<f64>,
}

pub fn run(args: &Args) -> Result<Findings, Failure> {
    let model = crate::limits::load_model(&args.model)?;
    let folder = super::output_folder(args.out.as_deref(), "walk", &model.name);
    analyse(&model, &args.flags, &folder, args.backend)
}

/// The flags' defaults, Table 1's first row, as their declarations give them.
fn defaults() -> Option<Flags> {
    use clap::{Args as _, FromArgMatches};
    let matches = Flags::augment_args(clap::Command::new("walk")).try_get_matches_from(["walk"]);
    Flags::from_arg_matches(&matches.ok()?).ok()
}

pub fn analyse(
    file: &exo_model_spec::Model,
    flags: &Flags,
    folder: &Path,
    backend: Backend,
) -> Result<Findings, Failure> {
    let (model, study) = match study(file, flags, backend)? {
        Ok(done) => done,
        Err(error) => return Err(blame(Problem::request(error), file, flags, backend).into()),
    };
    let files = write_outputs(folder, model.as_ref(), &study)?;
    let summary = Summary { study: &study, files, model: model.as_ref() };
    Ok(Findings { text: summary.text(), json: summary.json() })
}

/// The step these flags ask for, on a model opened for it: the outer error is one the flags
/// cannot have caused, the inner one the step's own.
fn study(
    file: &exo_model_spec::Model,
    flags: &Flags,
    backend: Backend,
) -> Result<Result<Walked, WalkError>, Failure> {
    let mut model = open(file, backend)?;
    let gait = Gait {
        height: flags.height,
        length: flags.length,
        period: flags.period,
        swing_height: 0.02,
    };
    let settings = StepSettings::paper(gait, flags.stiffness, flags.neutral_angle);
    match study_one_step(model.as_mut(), &settings, flags.load) {
        Ok(study) => Ok(Ok((model, study))),
        Err(OneStepStudyError::Walk(error)) => Ok(Err(error)),
        Err(OneStepStudyError::Tables(error)) => Err(Failure::from(error)),
        Err(OneStepStudyError::Load(error)) => {
            Err(Problem::flag("--load", error.to_string()).into())
        }
    }
}

/// A finished step, with the model it ran on.
type Walked = (Box<dyn Model>, OneStepStudy);

/// A flag of the step, and how it is put back to its default.
type Reset = (&'static str, fn(&mut Flags, &Flags));

/// Every flag of the step.
const RESETS: [Reset; 6] = [
    ("--h", |flags, default| flags.height = default.height),
    ("--L", |flags, default| flags.length = default.length),
    ("--T", |flags, default| flags.period = default.period),
    ("--c", |flags, default| flags.stiffness = default.stiffness),
    ("--beta0", |flags, default| flags.neutral_angle = default.neutral_angle),
    ("--load", |flags, default| flags.load = default.load),
];

/// A step that failed, blamed on the flags that made it fail: each flag given a value other
/// than its default (Table 1's first row) is put back alone, and those whose return lets
/// the step finish are named; when no one alone does, all of them together are tried. A
/// step that fails at the defaults too is the model's, and stays unblamed.
fn blame(
    problem: Problem,
    file: &exo_model_spec::Model,
    flags: &Flags,
    backend: Backend,
) -> Problem {
    let Some(defaults) = defaults() else { return problem };
    let reset = |flags: &Flags, resets: &[&Reset]| {
        let mut reset = *flags;
        for (_, put_back) in resets {
            put_back(&mut reset, &defaults);
        }
        reset
    };
    let given: Vec<_> = RESETS.iter().filter(|entry| reset(flags, &[entry]) != *flags).collect();
    let finishes = |flags: &Flags| matches!(study(file, flags, backend), Ok(Ok(_)));
    let alone: Vec<&str> = given
        .iter()
        .filter(|entry| finishes(&reset(flags, &[entry])))
        .map(|(flag, _)| *flag)
        .collect();
    let (flag, hint) = if let Some(first) = alone.first() {
        let hint = format!(
            "the step finishes with {} at its default (Table 1's first row)",
            alone.join(" or ")
        );
        (*first, hint)
    } else if given.len() > 1 && finishes(&reset(flags, &given)) {
        let all: Vec<&str> = given.iter().map(|(flag, _)| *flag).collect();
        let hint = format!(
            "the step finishes with {} all at their defaults (Table 1's first row)",
            all.join(", ")
        );
        (all[0], hint)
    } else {
        return problem;
    };
    problem.with_hint(hint).for_flag(flag)
}

struct Summary<'a> {
    study: &'a OneStepStudy,
    files: Vec<String>,
    model: &'a dyn Model,
}

impl Summary<'_> {
    /// Each actuator's name and largest absolute torque along the step.
    fn peak_torques(&self) -> impl Iterator<Item = (&str, f64)> {
        self.model
            .info()
            .actuators
            .iter()
            .map(|name| &**name)
            .zip(self.study.actuators.iter().map(|s| s.peak_torque.value.abs()))
    }

    fn json(&self) -> Value {
        let (settings, end, stance) = (&self.study.settings, &self.study.end, &self.study.stance);
        let g = &settings.gait;
        let peaks: Map<String, Value> =
            self.peak_torques().map(|(name, peak)| (name.to_string(), json!(peak))).collect();
        json!({
            "model": self.model.info().name,
            "backend": self.model.backend().name(),
            "h_m": g.height,
            "L_m": g.length,
            "T_s": g.period,
            "c_nm": settings.stiffness,
            "beta0_rad": settings.neutral_angle,
            "rho_cm": end.rho * 100.0,
            "swing_foot_end_m": end.swing_foot,
            "min_normal_force_n": stance.min_normal_force,
            "required_friction": stance.required_friction,
            "peak_torques_nm": peaks,
            "actuators": crate::sizing::json(self.model.info(), &self.study.actuators),
            "samples": self.study.record.times.len(),
            "files": self.files,
        })
    }

    fn text(&self) -> String {
        let (settings, end, stance) = (&self.study.settings, &self.study.end, &self.study.stance);
        let g = &settings.gait;
        let mut out = String::new();
        let _ = writeln!(
            out,
            "model {}: one single-support step, h = {} m, L = {} m, T = {} s, c = {} N·m/rad, β₁⁰ = {} rad",
            self.model.info().name,
            g.height,
            g.length,
            g.period,
            settings.stiffness,
            settings.neutral_angle
        );
        let _ = writeln!(
            out,
            "ρ = {:.5} cm (the swing foot ends at x = {:.4} m, y = {:.5} m; wanted L = {} m, 0)",
            end.rho * 100.0,
            end.swing_foot[0],
            end.swing_foot[1],
            g.length
        );
        let friction = stance.required_friction.map_or_else(
            || "undefined: the foot would lift off".to_string(),
            |f| format!("{f:.4}"),
        );
        let _ = writeln!(
            out,
            "stance foot: smallest vertical reaction {:.1} N, friction needed max |R_x|/R_y = {friction}",
            stance.min_normal_force
        );
        let peaks: Vec<String> =
            self.peak_torques().map(|(name, peak)| format!("{name} {peak:.1}")).collect();
        let _ = writeln!(out, "largest torques, N·m: {}", peaks.join(", "));
        out.push_str(&crate::sizing::text(self.model.info(), &self.study.actuators));
        let _ = writeln!(out, "\nwrote {}", self.files.join(", "));
        out
    }
}

fn write_outputs(
    folder: &Path,
    model: &dyn Model,
    study: &OneStepStudy,
) -> Result<Vec<String>, crate::failure::Problem> {
    let info = model.info();
    let (record, figures) = (&study.record, &study.figures);
    let curve =
        |name: &'static str, points: &[(f64, f64)]| Series { name, points: points.to_vec() };
    let reaction_series = columns(&study.reaction_names, &record.times, &record.reactions);
    let torque_series = columns(&info.actuators, &record.times, &record.torques);
    let figures = [
        ("motion.csv", motion_csv(model, study)),
        (
            "fig2_ankle_torque.svg",
            line_chart(
                "Fig. 2: the front ankle's torque against beta1",
                "beta1, rad",
                "M11, N·m",
                &[
                    curve("spring c(beta1 - beta0), along the step", &figures.spring_torque),
                    curve("needed by the desired motion", &figures.needed_torque),
                ],
            ),
        ),
        (
            "fig3_torso.svg",
            line_chart(
                "Fig. 3: torso angle",
                "t, s",
                "psi, rad",
                &[
                    curve("desired (12)", &figures.desired_torso),
                    curve("simulated", &figures.torso),
                ],
            ),
        ),
        (
            "fig4_swing_foot.svg",
            line_chart(
                "Fig. 4: the swing foot's path",
                "x, m",
                "y, m",
                &[
                    curve("desired (11)", &figures.desired_swing_foot),
                    curve("simulated", &figures.swing_foot),
                ],
            ),
        ),
        ("torques.svg", line_chart("Motor torques", "t, s", "N·m", &torque_series)),
        (
            "stance_reactions.svg",
            line_chart("Stance foot reactions", "t, s", "N", &reaction_series),
        ),
        ("stick_figure.svg", stick_figure(&figures.poses)),
    ];
    let figures = figures.map(|(name, text)| (name.to_string(), text));
    let plots = crate::sizing::plots(info, &study.actuators);
    crate::files::write_files(folder, figures.into_iter().chain(plots))
}

/// Every recorded sample: t, q, the torques, the reactions and the ankle spring's torque.
fn motion_csv(model: &dyn Model, study: &OneStepStudy) -> String {
    let info = model.info();
    let record: &StepRecord = &study.record;
    let mut csv = String::from("t_s");
    for name in info.coordinate_names() {
        let _ = write!(csv, ",{name}");
    }
    for name in info.actuators.iter() {
        let _ = write!(csv, ",{name}_nm");
    }
    for name in study.reaction_names.iter() {
        let _ = write!(csv, ",{name}_n");
    }
    csv.push_str(",ankle_spring_nm\n");
    for k in 0..record.times.len() {
        let _ = write!(csv, "{}", record.times[k]);
        for value in
            record.positions[k].iter().chain(&record.torques[k]).chain(&record.reactions[k])
        {
            let _ = write!(csv, ",{value}");
        }
        let _ = writeln!(csv, ",{}", record.spring_torques[k]);
    }
    csv
}

/// One line per column of a recorded table (reactions, torques) against t.
fn columns<'n>(
    names: &'n [exo_interface::Text],
    times: &[f64],
    table: &[Vec<f64>],
) -> Vec<Series<'n>> {
    names
        .iter()
        .enumerate()
        .map(|(j, name)| Series {
            name,
            points: times.iter().zip(table).map(|(&t, row)| (t, row[j])).collect(),
        })
        .collect()
}

/// The biped at the study's nine instants, drawn over each other: the legs as lines through
/// hip, knee and ankle, the torso from the hip to its top.
fn stick_figure(poses: &[Pose]) -> String {
    let (mut x_min, mut x_max, mut y_max) = (f64::MAX, f64::MIN, 0.0f64);
    for pose in poses {
        for p in pose.points.iter().chain([&pose.torso_top]) {
            x_min = x_min.min(p[0]);
            x_max = x_max.max(p[0]);
            y_max = y_max.max(p[1]);
        }
    }
    let scale = 400.0 / (x_max - x_min).max(y_max).max(0.5);
    let title = "The step, at nine instants from t = 0 (light) to T (dark)";
    // Wide enough for the title (7.5 px bounds a character at 14 px), the step centred.
    let width = ((x_max - x_min) * scale + 80.0).max(7.5 * title.len() as f64 + 20.0);
    let height = y_max * scale + 80.0;
    let left = (width - (x_max - x_min) * scale) / 2.0;
    let at = |p: [f64; 2]| (left + (p[0] - x_min) * scale, height - 40.0 - p[1] * scale);
    let mut svg = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.1} {height:.1}"><rect width="100%" height="100%" fill="white"/><text x="10" y="20" font-family="sans-serif" font-size="14">{title}</text>"#
    );
    let (_, ground) = at([0.0, 0.0]);
    let _ = write!(
        svg,
        r##"<line x1="0" y1="{ground:.1}" x2="{width:.1}" y2="{ground:.1}" stroke="#444"/>"##
    );
    for (k, p) in poses.iter().enumerate() {
        let shade = 200 - 22 * k;
        let colour = format!("rgb({shade},{shade},{})", 255 - 10 * k);
        // The rear leg's line ends at the hip twice, so that both lines have four points.
        let front = [p.ankles[0], p.knees[0], p.hip, p.torso_top];
        let rear = [p.ankles[1], p.knees[1], p.hip, p.hip];
        for chain in [front, rear] {
            let points: Vec<String> = chain
                .iter()
                .map(|&q| {
                    let (x, y) = at(q);
                    format!("{x:.1},{y:.1}")
                })
                .collect();
            let _ = write!(
                svg,
                r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="2"/>"#,
                points.join(" ")
            );
        }
    }
    svg.push_str("</svg>\n");
    svg
}
