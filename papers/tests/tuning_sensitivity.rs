//! The derivatives of paper B's step accuracy ρ and of the tuned neutral angle against
//! reruns: ∂ρ/∂p from the step's variational equations against Richardson-extrapolated
//! central differences of ρ of reruns with the parameter moved, for every given parameter of
//! the model file; and dβ*/dp by the implicit function theorem against central differences of
//! the angle tuned again with the parameter moved.

use exo_interface::Model;
use exo_papers::paper_b::gait::Gait;
use exo_papers::paper_b::step::{Biped, BipedNames, StepSettings, single_support_step};
use exo_papers::paper_b::step_sensitivity::single_support_step_sensitivity;
use exo_papers::paper_b::tuning::{Search, tune, tuned_sensitivity};
use exo_test_support::differences::{one_sided, richardson};

/// Table 1's first row: h = 86.5 cm, L = 50 cm, T = 0.7 s; c = −100 N·m/rad, 100 kg.
const GAIT: Gait = Gait { height: 0.865, length: 0.5, period: 0.7, swing_height: 0.02 };

fn compiled() -> (Box<dyn Model>, Biped) {
    let model: Box<dyn Model> = Box::new(exo_generated::lavrovsky2014_biped::Model::default());
    let biped = Biped::new(model.as_ref(), &BipedNames::default()).expect("paper B's layout");
    (model, biped)
}

/// ρ with given parameter `name` moved by `h`.
fn rho_moved(settings: &StepSettings, name: &str, h: f64) -> Option<Vec<f64>> {
    let (mut model, biped) = compiled();
    let id = model.info().parameter(name).ok()?;
    let settings = match name {
        "c" => StepSettings { stiffness: settings.stiffness + h, ..*settings },
        "beta0" => StepSettings { neutral_angle: settings.neutral_angle + h, ..*settings },
        _ => {
            let value = model.parameter(id).ok()?;
            model.set_parameters(&[(id, value + h)]).ok()?;
            *settings
        }
    };
    Some(vec![single_support_step(model.as_mut(), &biped, &settings, false, None).ok()?.rho])
}

#[test]
fn the_step_accuracys_derivatives_match_differences_of_reruns_for_every_parameter() {
    let (mut model, biped) = compiled();
    let settings = StepSettings::paper(GAIT, -100.0, -0.177);
    let ours = single_support_step_sensitivity(model.as_mut(), &biped, &settings).unwrap();
    let plain = single_support_step(model.as_mut(), &biped, &settings, false, None).unwrap();
    assert_eq!(ours.end, plain, "the step itself is the plain step's, to the bit");
    let names: Vec<String> =
        model.info().given_parameter_names().iter().map(|s| s.to_string()).collect();
    for (name, ours) in names.iter().zip(&ours.rho) {
        let value = model.parameter(model.info().parameter(name).unwrap()).unwrap();
        // ρ is a length |r| of the end's four misses: it bends over ρ/|∂ρ/∂p|, so the step
        // stays well within that.
        let step = (1e-2 * value.abs().max(0.1)).min(0.05 * plain.rho / ours.abs());
        // A parameter at a bound (the feet switched off at 0) is differenced into the side it
        // may move to.
        let moved = |h| rho_moved(&settings, name, h);
        let expected = match moved(-step) {
            Some(_) => richardson(step, 2, moved),
            None => one_sided(step, moved),
        }
        .unwrap()[0];
        // ρ of a rerun is within 1e-10 m of the exact step (the tolerances' note), which
        // bounds what its differences can resolve.
        let resolution = 1e-10 / step;
        let error = (ours - expected).abs();
        assert!(
            error <= 1e-5 * expected.abs() + resolution,
            "{name}: {ours:e} against {expected:e}"
        );
    }
}

#[test]
fn the_tuned_angles_derivatives_match_tuning_again() {
    let (mut model, biped) = compiled();
    let settings = StepSettings::paper(GAIT, -100.0, -0.177);
    let tight =
        |centre: f64| Search { range: [centre - 0.01, centre + 0.01], points: 5, tolerance: 1e-10 };
    let tuned = tune(model.as_mut(), &biped, &settings, &Search::default()).unwrap();
    let tuned = tune(model.as_mut(), &biped, &settings, &tight(tuned.neutral_angle)).unwrap();
    let ours = tuned_sensitivity(model.as_mut(), &biped, &settings, &tuned).unwrap();
    let names = model.info().given_parameter_names();
    let place = |name: &str| names.iter().position(|n| *n == name).unwrap();
    assert!(ours.neutral_angle[place("beta0")].is_none());
    for (name, delta) in
        [("m_load", 2.0), ("thigh_length", 0.002), ("c", 2.0), ("a_star_human", 0.002)]
    {
        let retuned = |h: f64| -> f64 {
            let (mut model, biped) = compiled();
            let settings = match name {
                "c" => StepSettings { stiffness: settings.stiffness + h, ..settings },
                _ => {
                    let id = model.info().parameter(name).unwrap();
                    let value = model.parameter(id).unwrap();
                    model.set_parameters(&[(id, value + h)]).unwrap();
                    settings
                }
            };
            tune(model.as_mut(), &biped, &settings, &tight(tuned.neutral_angle))
                .unwrap()
                .neutral_angle
        };
        let expected = richardson(delta, 2, |h| Some(vec![retuned(h)])).unwrap()[0];
        let got = ours.neutral_angle[place(name)].unwrap();
        assert!(
            (got - expected).abs() <= 1e-4 * expected.abs(),
            "{name}: {got:e} against {expected:e}"
        );
    }
    // At the optimum ρ is stationary in β₁⁰: by the derivatives, Brent's angle is within
    // 1e-6 rad of the stationary point.
    assert!(ours.to_stationary.abs() < 1e-6, "{:e} rad", ours.to_stationary);
    assert!(
        ours.rho[place("beta0")].abs() < 1e-6 * ours.curvature,
        "{:e}",
        ours.rho[place("beta0")]
    );
}
