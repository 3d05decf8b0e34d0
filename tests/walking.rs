//! Paper B's biped walking on, checked by routes independent of the walk: a walk from the
//! desired start begins with the full step itself; the touchdown hands the next step a state
//! of double support (the model's own point positions put the landed foot at the origin and
//! the old stance foot where it stood, both feet still) with the kinetic energy the impact
//! left, which swapping two identical legs keeps; the walk's stub is where the model's own
//! swing-foot position first dips a millimetre into the floor; a step's start rebuilt from
//! its eight numbers is the state it was read from; at the periodic gait one more step returns
//! to its start, and the largest Floquet multiplier is how much the return map itself grows an
//! error along its direction; the return map's Jacobian from the variational equations is
//! the central differences of the map itself; the periodic gait on level ground walks on as
//! it repeats; an ankle perturbation turns the front shin about the foot; and `exo gait`
//! reports the public keys and refuses bad flags by name.

use exo_interface::{Model, owned};
use exo_papers::paper_b::cases::{Cases, Reading};
use exo_papers::paper_b::full_step::{
    FullStepSample, FullStepSettings, desired_start, full_step, full_step_from,
};
use exo_papers::paper_b::periodic_gait::{
    CHECK_TOLERANCES, DIFFERENCE_STEP, START_NUMBERS, StepStart, TOLERANCES, Unknowns,
    periodic_gait, return_map, return_map_with_jacobian,
};
use exo_papers::paper_b::step::{Biped, BipedNames};
use exo_papers::paper_b::walk_region::Perturbation;
use exo_papers::paper_b::walking::walk_from;
use exo_papers::paper_b::walking::{
    FLOOR_TOLERANCE, FootName, WalkFailureReason, WalkSettings, touch_down, walk,
};
use exo_runtime::impact::PULLING;
use support::cli::{Scratch, exo, json};

mod support;

/// The β₀ that `exo step` tunes paper B's first case to (ρ = 1.5e-7 m): a setting here, not a
/// result checked.
const TUNED_BETA0: f64 = 0.5205371511957204;

fn compiled() -> (Box<dyn Model>, Biped) {
    let model: Box<dyn Model> = Box::new(exo_generated::lavrovsky2014_biped::Model::default());
    let biped = Biped::new(model.as_ref(), &BipedNames::default()).expect("paper B's layout");
    (model, biped)
}

/// Paper B's first full-step case at the tuned β₀, its load set on `model`.
fn first_case(model: &mut dyn Model) -> FullStepSettings {
    let cases = Cases::paper().expect("the paper's cases");
    let load = model.info().parameter(&cases.load_parameter).expect("the load parameter");
    model.set_parameter(load, cases.load_kg).expect("a load");
    cases.settings(&cases.cases[0], TUNED_BETA0, &Reading::default())
}

fn kinetic_energy(model: &dyn Model, q: &[f64], qd: &[f64]) -> f64 {
    let mass = owned::mass_matrix(model, q).expect("M");
    let n = q.len();
    (0..n).map(|i| (0..n).map(|j| qd[i] * mass.at(i, j) * qd[j]).sum::<f64>()).sum::<f64>() / 2.0
}

#[test]
fn a_walk_from_the_desired_start_begins_with_the_full_step() {
    let (mut model, biped) = compiled();
    let settings = first_case(model.as_mut());
    let mut psi_range = [f64::INFINITY, f64::NEG_INFINITY];
    let mut observe = |s: FullStepSample<'_>| {
        let psi = s.q[biped.psi.index()];
        psi_range = [psi_range[0].min(psi), psi_range[1].max(psi)];
    };
    let step = full_step(model.as_mut(), &biped, &settings, Some(&mut observe)).expect("a step");
    let walk_settings =
        WalkSettings { step: settings, steps: 1, friction: None, touchdown_duration: 0.0 };
    let walked = walk(model.as_mut(), &biped, &walk_settings).expect("a walk");
    let first = &walked.steps[0];
    assert_eq!(first.rho, step.end.rho);
    assert_eq!(first.psi_range, psi_range);
}

#[test]
fn the_next_step_starts_in_double_support_with_the_legs_swapped_and_the_impacts_energy() {
    let (mut model, biped) = compiled();
    let settings = first_case(model.as_mut());
    let mut stance_load = 0.0;
    let mut observe = |s: FullStepSample<'_>| stance_load = s.front[1];
    let end = full_step(model.as_mut(), &biped, &settings, Some(&mut observe)).expect("a step").end;
    let touched = touch_down(model.as_ref(), &biped, [&end.q, &end.qd], stance_load).expect("down");
    let [q, qd] = &touched.next_start;
    let landing = touched.touchdown.landing;
    let before = owned::point_positions(model.as_ref(), &end.q).expect("points");
    let after = owned::point_positions(model.as_ref(), q).expect("points");
    let [front, rear] = biped.ankles.map(|a| after[a.index()]);
    let old_stance = before[biped.ankles[0].index()];
    for axis in 0..2 {
        assert!(front[axis].abs() < 1e-12, "the landed foot at the origin: {front:?}");
        let stood = old_stance[axis] - landing[axis];
        assert!((rear[axis] - stood).abs() < 1e-12, "the old stance foot where it stood: {rear:?}");
    }
    let double = biped.double_support.expect("double support").phase;
    let jacobian = owned::constraint_jacobian(model.as_ref(), double, q).expect("J");
    for row in jacobian.row_slices() {
        let rate: f64 = row.iter().zip(qd).map(|(j, v)| j * v).sum();
        assert!(rate.abs() < 1e-10, "both feet still after the impact: {rate:e}");
    }
    // The legs are identical, so relabelling them keeps the kinetic energy; the impact's loss
    // is the energy before less the energy after.
    let energy_before = kinetic_energy(model.as_ref(), &end.q, &end.qd);
    let energy_after = kinetic_energy(model.as_ref(), q, qd);
    let loss = touched.touchdown.energy_loss;
    assert!(
        (energy_before - energy_after - loss).abs() < 1e-9 * energy_before,
        "{energy_before} − {energy_after} against {loss}"
    );
    assert!(loss > 0.0 && touched.touchdown.speed > 0.0, "the swing foot lands moving");
}

#[test]
fn a_rigid_touchdown_of_the_tuned_step_pulls_the_trailing_foot_off_the_floor() {
    let (mut model, biped) = compiled();
    let settings = first_case(model.as_mut());
    let walk_settings =
        WalkSettings { step: settings, steps: 5, friction: None, touchdown_duration: 0.0 };
    let walked = walk(model.as_mut(), &biped, &walk_settings).expect("a walk");
    let failure = walked.failure.expect("the rigid touchdown fails");
    assert_eq!(failure.step, 1);
    let WalkFailureReason::Touchdown { foot, condition, impulse } = failure.reason else {
        panic!("not a touchdown: {}", failure.reason)
    };
    assert_eq!((foot, condition), (FootName::Trailing, PULLING));
    let touchdown = walked.steps[0].touchdown;
    assert_eq!(impulse, touchdown.trailing_impulse);
    // At the end of single support the stance foot carries about the whole weight, M·g from
    // the model's mass matrix (the legs accelerate it by a few per cent), so its load
    // cancels the pull within microseconds.
    let torso = biped.torso(model.as_ref()).expect("the mass moments");
    let weight = torso.total_mass * torso.gravity;
    let share = touchdown.trailing_load / weight;
    assert!(
        (share - 1.0).abs() < 0.2,
        "{} N against a weight of {weight} N",
        touchdown.trailing_load
    );
    let unloading = touchdown.unloading_time();
    assert!(unloading > 0.0 && unloading < 1e-3, "{unloading} s");
}

#[test]
fn the_tuned_step_walked_on_stubs_its_swing_foot_where_the_model_puts_it_into_the_floor() {
    let (mut model, biped) = compiled();
    let settings = first_case(model.as_mut());
    let touchdown_duration = 0.005;
    let walk_settings =
        WalkSettings { step: settings, steps: 5, friction: None, touchdown_duration };
    let walked = walk(model.as_mut(), &biped, &walk_settings).expect("a walk");
    let failure = walked.failure.expect("the walk stops");
    assert_eq!((failure.step, walked.steps.len()), (2, 1), "{}", failure.reason);
    let WalkFailureReason::Stub { depth } = failure.reason else {
        panic!("not a stub: {}", failure.reason)
    };
    // Step 2 again, from the first touchdown, with the swing foot from the model's points.
    let mut stance_load = 0.0;
    let mut observe = |s: FullStepSample<'_>| stance_load = s.front[1];
    let end = full_step(model.as_mut(), &biped, &settings, Some(&mut observe)).expect("a step").end;
    let touched = touch_down(model.as_ref(), &biped, [&end.q, &end.qd], stance_load).expect("down");
    let [q, qd] = &touched.next_start;
    let mut heights = Vec::new();
    let mut observe = |s: FullStepSample<'_>| {
        if !s.double_support {
            heights.push((s.t, s.q.to_vec()));
        }
    };
    let start = Some([q.as_slice(), qd.as_slice()]);
    let _ = full_step_from(model.as_mut(), &biped, &settings, start, Some(&mut observe));
    let (t, depth_here) = heights
        .iter()
        .map(|(t, q)| {
            let points = owned::point_positions(model.as_ref(), q).expect("points");
            (*t, -points[biped.ankles[1].index()][1])
        })
        .find(|&(_, depth)| depth > FLOOR_TOLERANCE)
        .expect("the swing foot dips into the floor");
    let period = settings.step.gait.period;
    assert!((failure.t - (period + t)).abs() < 1e-12, "{} against {}", failure.t, period + t);
    assert!((depth - depth_here).abs() < 1e-12, "{depth} against {depth_here}");
}

#[test]
fn exo_gait_reports_the_public_keys_and_refuses_bad_flags_by_name() {
    let scratch = Scratch::new("gait-cli");
    let model = "model-spec/models/lavrovsky2014_biped.yaml";
    let out = scratch.0.join("gait").display().to_string();
    let args =
        ["gait", model, "--tuned", "--touchdown-s", "0.005", "--periodic", "--json", "--out", &out];
    let output = exo(&args);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let result = json(&output);
    let step = &result["steps"][0];
    for key in [
        "step",
        "rho_cm",
        "psi_min_rad",
        "psi_max_rad",
        "min_normal_force_front_n",
        "min_normal_force_rear_n",
        "required_friction",
        "touchdown_speed_m_s",
        "impact_energy_loss_j",
    ] {
        assert!(step[key].is_number(), "{key}: {step}");
    }
    let failure = &result["failure"];
    assert_eq!((failure["step"].as_u64(), failure["kind"].as_str()), (Some(2), Some("stub")));
    assert!(failure["t_s"].is_number() && failure["reason"].is_string(), "{failure}");
    assert!(result["fixed_point"]["psi_rate"].is_number(), "{}", result["fixed_point"]);
    let multiplier = &result["floquet_multipliers"][0];
    assert!(["re", "im", "abs"].iter().all(|key| multiplier[key].is_number()), "{multiplier}");
    assert!(result["stable"].is_boolean());
    // The variational Jacobian against differences of the map: its entries are up to about 7
    // here.
    let check = result["jacobian_check"].as_f64().expect("jacobian_check");
    assert!(check > 0.0 && check < 1e-5, "{check}");
    let relative = result["jacobian_check_relative"].as_f64().expect("relative");
    assert!(relative > 0.0 && relative < 1e-6, "{relative}");
    for figure in ["per_step.svg", "walk.svg"] {
        assert!(scratch.0.join("gait").join(figure).exists(), "{figure}");
    }
    // A setting with no periodic gait from its desired start says why, beside its walk.
    let args = [
        "gait",
        model,
        "--case",
        "4",
        "--tuned",
        "--touchdown-s",
        "0.005",
        "--periodic",
        "--json",
        "--out",
        &out,
    ];
    let output = exo(&args);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let result = json(&output);
    assert!(result["periodic_error"].is_string() && result["steps"][0].is_object(), "{result}");
    for (flag, value) in [("--case", "7"), ("--steps", "0"), ("--touchdown-s", "-1")] {
        let output = exo(&["gait", model, flag, value, "--json", "--out", &out]);
        assert_eq!(output.status.code(), Some(2), "{flag} {value}");
        let refusal = json(&output);
        assert_eq!(refusal["errors"][0]["flag"].as_str(), Some(flag), "{refusal}");
    }
}

#[test]
fn a_step_start_rebuilt_from_its_eight_numbers_is_the_state_it_was_read_from() {
    let (mut model, biped) = compiled();
    let settings = first_case(model.as_mut());
    let [q, qd] = desired_start(model.as_mut(), &biped, &settings).expect("the desired start");
    let biped = biped.measured(model.as_ref()).expect("measured");
    let start = StepStart::of(model.as_ref(), &biped, [&q, &qd]).expect("its numbers");
    let [q_again, qd_again] = start.state(&biped, q.len()).expect("rebuilt");
    for (a, b) in q.iter().zip(&q_again).chain(qd.iter().zip(&qd_again)) {
        assert!((a - b).abs() < 1e-12, "{q:?} {qd:?} against {q_again:?} {qd_again:?}");
    }
}

#[test]
fn the_largest_floquet_multiplier_is_how_the_return_map_grows_an_error_along_it() {
    let (mut model, biped) = compiled();
    let step = first_case(model.as_mut());
    let settings = WalkSettings { step, steps: 1, friction: None, touchdown_duration: 0.005 };
    let periodic =
        periodic_gait(model.as_mut(), &biped, &settings, Unknowns::Start).expect("a periodic gait");
    assert!(periodic.residual < 1e-10, "{}", periodic.residual);
    // One more step at the walk's own tolerances returns to the start to about those.
    assert!(periodic.residual_at_settings < 1e-6, "{}", periodic.residual_at_settings);
    // The multipliers' Jacobian, from the variational equations, is the map's differenced.
    let check = periodic.relative_jacobian_check();
    assert!(check < 1e-6, "the variational Jacobian against differences: {check:e}");
    let largest = periodic.multipliers[0];
    assert_eq!(largest.im, 0.0, "a real multiplier: {largest}");
    // Its direction: the null vector of J − μ·I, the singular vector of its least singular
    // value.
    let n = periodic.jacobian.nrows();
    let shifted = &periodic.jacobian - nalgebra::DMatrix::identity(n, n) * largest.re;
    let svd = shifted.svd(false, true);
    let least = svd.singular_values.imin();
    let direction = svd.v_t.expect("V").row(least).transpose();
    // An error 1e-4 along it, a hundred times the Jacobian's difference step, through the map.
    let size = 1e-4;
    let fixed = nalgebra::DVector::from_row_slice(&periodic.fixed_point.numbers());
    let moved = &fixed + &direction * size;
    let accurate = FullStepSettings {
        step: exo_papers::paper_b::step::StepSettings { tolerances: TOLERANCES, ..step.step },
        ..step
    };
    let biped = biped.measured(model.as_ref()).expect("measured");
    let (image, _) =
        return_map(model.as_mut(), &biped, &accurate, &StepStart::from_numbers(moved.as_slice()))
            .expect("one step");
    let grown = (nalgebra::DVector::from_row_slice(&image.numbers()) - &fixed) / size;
    let expected = &direction * largest.re;
    let miss = (&grown - &expected).amax() / expected.amax();
    assert!(miss < 1e-2, "grown {grown} against μ·v {expected}: {miss}");
}

#[test]
fn the_level_ground_periodic_gait_walks_on_as_it_repeats() {
    let (mut model, biped) = compiled();
    let step = first_case(model.as_mut());
    let settings = WalkSettings { step, steps: 3, friction: None, touchdown_duration: 0.005 };
    let periodic = periodic_gait(model.as_mut(), &biped, &settings, Unknowns::LevelGround)
        .expect("a periodic gait on level ground");
    let start = periodic.fixed_point;
    assert_eq!(start.rear_foot[1], 0.0, "the rear foot on the floor");
    assert!(periodic.residual < 1e-10, "{}", periodic.residual);
    // Walked at its β₀ from its start, every step lands where the start's rear foot stood.
    let step = FullStepSettings {
        step: exo_papers::paper_b::step::StepSettings {
            neutral_angle: periodic.neutral_angle,
            ..step.step
        },
        ..step
    };
    let [q, qd] = &periodic.state;
    let walk_settings = WalkSettings { step, ..settings };
    let walked =
        walk_from(model.as_mut(), &biped, &walk_settings, Some([q, qd]), None).expect("a walk");
    assert!(walked.failure.is_none(), "{:?}", walked.failure);
    for s in &walked.steps {
        let [x, y] = s.touchdown.landing;
        assert!(
            (x + start.rear_foot[0]).abs() < 1e-5 && y.abs() < 1e-5,
            "step {}: {x}, {y}",
            s.step
        );
    }
}

#[test]
fn an_ankle_perturbation_turns_the_front_shin_about_the_foot() {
    let (mut model, biped) = compiled();
    let settings = first_case(model.as_mut());
    let [q, qd] = desired_start(model.as_mut(), &biped, &settings).expect("the desired start");
    let biped = biped.measured(model.as_ref()).expect("measured");
    let start = StepStart::of(model.as_ref(), &biped, [&q, &qd]).expect("its numbers");
    let change = Perturbation { torso: 0.01, torso_rate: -0.1, ankle: 0.02 };
    let moved = change.applied(&biped, &start).expect("moved");
    let [q_moved, qd_moved] = moved.state(&biped, q.len()).expect("a state");
    let [alpha, beta, psi] = [biped.alpha[0], biped.beta[0], biped.psi].map(|c| c.index());
    assert!((q_moved[alpha] - q[alpha]).abs() < 1e-12, "the thigh kept");
    assert!((q_moved[beta] - q[beta] - 0.02).abs() < 1e-12, "the shin turned");
    assert!((q_moved[psi] - q[psi] - 0.01).abs() < 1e-15);
    assert!((qd_moved[psi] - qd[psi] + 0.1).abs() < 1e-15);
    let points = owned::point_positions(model.as_ref(), &q_moved).expect("points");
    let [x, y] = points[biped.ankles[0].index()];
    assert!(x.abs() < 1e-12 && y.abs() < 1e-12, "the front foot stays at the origin: {x}, {y}");
}

#[test]
fn the_return_maps_jacobian_from_the_variational_equations_matches_central_differences() {
    let (mut model, biped) = compiled();
    let step = first_case(model.as_mut());
    let accurate = FullStepSettings {
        step: exo_papers::paper_b::step::StepSettings { tolerances: TOLERANCES, ..step.step },
        ..step
    };
    let biped = biped.measured(model.as_ref()).expect("measured");
    // The desired start, which is not a fixed point: the map moves it.
    let [q, qd] = desired_start(model.as_mut(), &biped, &accurate).expect("a start");
    let start = StepStart::of(model.as_ref(), &biped, [&q, &qd]).expect("its numbers");
    let (image, ours) =
        return_map_with_jacobian(model.as_mut(), &biped, &accurate, &start, true).expect("a map");
    let (plain, _) = return_map(model.as_mut(), &biped, &accurate, &start).expect("a map");
    let moved =
        image.numbers().iter().zip(plain.numbers()).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(moved < 1e-9, "the image is the plain map's: {moved:e}");
    // Central differences of the whole map, in each start number and in β₀, integrated at
    // the check's tighter tolerances.
    let numbers = start.numbers();
    let checking = FullStepSettings {
        step: exo_papers::paper_b::step::StepSettings {
            tolerances: CHECK_TOLERANCES,
            ..accurate.step
        },
        ..accurate
    };
    let mut differenced = nalgebra::DMatrix::zeros(START_NUMBERS, START_NUMBERS + 1);
    for k in 0..=START_NUMBERS {
        let mut side = |sign: f64| {
            let (mut moved, mut settings) = (numbers, checking);
            match k {
                START_NUMBERS => settings.step.neutral_angle += sign * DIFFERENCE_STEP,
                k => moved[k] += sign * DIFFERENCE_STEP,
            }
            let start = StepStart::from_numbers(&moved);
            return_map(model.as_mut(), &biped, &settings, &start).expect("a map").0.numbers()
        };
        let (plus, minus) = (side(1.0), side(-1.0));
        for row in 0..START_NUMBERS {
            differenced[(row, k)] = (plus[row] - minus[row]) / (2.0 * DIFFERENCE_STEP);
        }
    }
    let difference = (&ours - &differenced).amax() / differenced.amax();
    assert!(difference < 1e-6, "{difference:e}:\n{ours:.6}\nagainst\n{differenced:.6}");
    assert!(differenced.amax() > 1.0, "the map moves with its start");
}
