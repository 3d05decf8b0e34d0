//! Planar serial chains of n links on a floating base, as model-file text: the scaling
//! benchmark of the derivation and the generated code, and tests that need a model of any size.
//!
//! Link k has its own mass `m_k`, length `l_k` and central inertia `I_k = m_k·l_k²/12`, its
//! centre of mass at mid-length and a `tip` point at its end, where link k+1 is attached.
//! Link 1 hangs from the base point (x, y); an actuator drives every joint.

/// How the link angles are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AngleStyle {
    /// Coordinate q_k is link k's angle from the horizontal: `angle: qk`.
    Absolute,
    /// Coordinate q_k is the joint angle from the previous link: `angle: q1 + … + qk`.
    Relative,
}

impl AngleStyle {
    pub fn name(self) -> &'static str {
        match self {
            AngleStyle::Absolute => "absolute",
            AngleStyle::Relative => "relative",
        }
    }
}

/// The model file of an n-link chain (n ≥ 1).
pub fn chain_model(links: usize, style: AngleStyle) -> String {
    let links = links.max(1);
    let mut yaml = format!(
        "name: chain{links}_{}\ngravity: [0, -g]\nparameters:\n  g: {{value: 9.81, unit: m/s^2}}\n",
        style.name()
    );
    for k in 1..=links {
        // Slightly different links, so that no two links' terms merge by accident.
        let mass = 1.0 + 0.1 * k as f64;
        let length = 0.3 + 0.01 * k as f64;
        yaml += &format!(
            "  m{k}: {{value: {mass:.2}, unit: kg}}\n  l{k}: {{value: {length:.2}, unit: m}}\n  I{k}: {{derived: m{k}*l{k}^2/12, unit: kg*m^2}}\n"
        );
    }
    yaml += "coordinates:\n  x: {kind: length}\n  y: {kind: length}\n";
    let from = match style {
        AngleStyle::Absolute => "horizontal",
        AngleStyle::Relative => "parent_axis",
    };
    for k in 1..=links {
        // The first relative angle is measured from the horizontal (the base has no axis).
        let from = if k == 1 { "horizontal" } else { from };
        yaml += &format!(
            "  q{k}: {{kind: angle, measured_from: {from}, positive: counterclockwise}}\n"
        );
    }
    yaml += "bodies:\n";
    for k in 1..=links {
        let (parent, at) = if k == 1 {
            ("ground".to_string(), "[x, y]".to_string())
        } else {
            (format!("link{}", k - 1), "tip".to_string())
        };
        let angle = match style {
            AngleStyle::Absolute => format!("q{k}"),
            AngleStyle::Relative => {
                (1..=k).map(|j| format!("q{j}")).collect::<Vec<_>>().join(" + ")
            }
        };
        yaml += &format!(
            "  link{k}: {{parent: {parent}, at: {at}, angle: {angle}, mass: m{k}, inertia: I{k}, com: [l{k}/2, 0], points: {{tip: [l{k}, 0]}}}}\n"
        );
    }
    yaml += "actuators:\n  tau1: {between: [ground, link1]}\n";
    for k in 2..=links {
        yaml += &format!("  tau{k}: {{between: [link{}, link{k}]}}\n", k - 1);
    }
    yaml
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chains_of_both_styles_load() {
        for style in [AngleStyle::Absolute, AngleStyle::Relative] {
            for links in [1, 2, 5] {
                let text = chain_model(links, style);
                let model =
                    crate::load_str(&text, "chain.yaml").unwrap_or_else(|e| panic!("{e}\n{text}"));
                assert_eq!(model.bodies.len(), links);
                assert_eq!(model.coordinates.len(), links + 2);
                assert_eq!(model.actuators.len(), links);
            }
        }
    }
}
