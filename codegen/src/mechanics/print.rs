//! Readable listings of a derivation, as text (for snapshots and `exo derive`) or LaTeX.
//! Deterministic: quantities in model order, terms in the engine's canonical order.

use super::Derivation;
use crate::symbolic::{Expr, SymbolId, Symbols};
use exo_model_spec::Diagnostic;
use std::fmt::Write;

/// Text or LaTeX.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Text,
    Latex,
}

struct Printer<'d> {
    symbols: &'d Symbols,
    format: Format,
    out: String,
}

impl Printer<'_> {
    fn expr(&self, e: &Expr) -> String {
        match self.format {
            Format::Text => e.to_text(self.symbols),
            Format::Latex => e.to_latex(self.symbols),
        }
    }

    fn name(&self, id: SymbolId) -> String {
        let name = match self.format {
            Format::Text => self.symbols.name(id),
            Format::Latex => self.symbols.latex(id),
        };
        name.unwrap_or("?").to_string()
    }

    fn heading(&mut self, title: &str) {
        let _ = match self.format {
            Format::Text => writeln!(self.out, "\n## {title}"),
            Format::Latex => writeln!(self.out, "\n% {title}"),
        };
    }

    /// `left = right`, one per line (LaTeX: an `align*` row).
    fn equation(&mut self, left: &str, right: &str) {
        let _ = match self.format {
            Format::Text => writeln!(self.out, "{left} = {right}"),
            Format::Latex => writeln!(self.out, "{left} &= {right} \\\\"),
        };
    }

    /// `M[x, y]` or `M_{x,\,y}`; `latex_base` may carry a superscript (`h^{v}`).
    fn indexed(&self, base: &str, latex_base: &str, indices: &[SymbolId]) -> String {
        let names: Vec<String> = indices.iter().map(|&i| self.name(i)).collect();
        match self.format {
            Format::Text => format!("{base}[{}]", names.join(", ")),
            Format::Latex => format!("{latex_base}_{{{}}}", names.join(",\\,")),
        }
    }
}

/// The whole derivation as a listing, in the model's coordinates (derived now if they were
/// left for first use).
pub fn listing(derivation: &Derivation, format: Format) -> Result<String, Diagnostic> {
    let form = derivation.in_coordinates()?;
    let s = &derivation.symbols;
    let mut p = Printer { symbols: &s.symbols, format, out: String::new() };
    let q: Vec<String> = s.coordinates.iter().map(|&c| p.name(c)).collect();
    let _ = match format {
        Format::Text => {
            writeln!(p.out, "# {}\ncoordinates q = ({})", derivation.model_name, q.join(", "))
        }
        Format::Latex => writeln!(p.out, "% {}\n% q = ({})", derivation.model_name, q.join(", ")),
    };
    if format == Format::Latex {
        p.out.push_str("\\begin{align*}\n");
    }
    p.heading("kinetic energy");
    let t = p.expr(&form.kinetic_energy);
    p.equation("T", &t);
    p.heading("potential energy");
    let v = p.expr(&form.potential_energy);
    p.equation("V", &v);
    p.heading("mass matrix M(q) (upper triangle; M is symmetric)");
    let n = s.coordinates.len();
    for i in 0..n {
        for j in i..n {
            let entry = &form.free.mass_matrix[i][j];
            if !entry.is_zero() {
                let (left, right) =
                    (p.indexed("M", "M", &[s.coordinates[i], s.coordinates[j]]), p.expr(entry));
                p.equation(&left, &right);
            }
        }
    }
    p.heading("velocity bias h_v(q, q̇)");
    for i in 0..n {
        let (left, right) =
            (p.indexed("h_v", "h^{v}", &[s.coordinates[i]]), p.expr(&form.free.velocity_bias[i]));
        p.equation(&left, &right);
    }
    p.heading("gravity bias h_g(q) = ∂V/∂q");
    for i in 0..n {
        let (left, right) =
            (p.indexed("h_g", "h^{g}", &[s.coordinates[i]]), p.expr(&form.free.gravity_bias[i]));
        p.equation(&left, &right);
    }
    p.heading("input map B (generalized force of each actuator)");
    for i in 0..n {
        for (k, &u) in s.actuators.iter().enumerate() {
            let entry = &form.free.input_map[i][k];
            if !entry.is_zero() {
                let (left, right) = (p.indexed("B", "B", &[s.coordinates[i], u]), p.expr(entry));
                p.equation(&left, &right);
            }
        }
    }
    if !derivation.model.forces.is_empty() {
        p.heading("force elements: F on the first body, world axes (−F on the second)");
        for (element, force) in derivation.model.forces.iter().zip(&derivation.element_forces) {
            for (axis, component) in ["x", "y"].iter().zip(&force.world) {
                let left = match format {
                    Format::Text => format!("F[{}, {axis}]", element.name),
                    Format::Latex => {
                        format!(r"F^{{\mathrm{{{}}}}}_{{{axis}}}", element.name.replace('_', r"\_"))
                    }
                };
                let right = p.expr(component);
                p.equation(&left, &right);
            }
        }
        for length in &s.lengths {
            let squared = p.expr(&length.squared_value());
            let (name_squared, name_length, name_inverse) =
                (p.name(length.squared), p.name(length.length), p.name(length.inverse));
            p.equation(&name_squared, &squared);
            let (root, reciprocal) = match format {
                Format::Text => (format!("sqrt({name_squared})"), format!("1/{name_length}")),
                Format::Latex => {
                    (format!("\\sqrt{{{name_squared}}}"), format!("\\frac{{1}}{{{name_length}}}"))
                }
            };
            p.equation(&name_length, &root);
            p.equation(&name_inverse, &reciprocal);
        }
    }
    for phase in &derivation.phases {
        let e = &phase.equations;
        p.heading(&format!(
            "phase {}: Lagrange equations M·q̈ + h = B·u + Q_springs + Jᵀ·λ",
            e.name
        ));
        for i in 0..n {
            let inertial: Expr = (0..n)
                .map(|j| &form.free.mass_matrix[i][j] * &Expr::symbol(s.accelerations[j]))
                .sum();
            let left = inertial + &form.free.velocity_bias[i] + &form.free.gravity_bias[i];
            let actuated: Expr = s
                .actuators
                .iter()
                .enumerate()
                .map(|(k, &u)| &form.free.input_map[i][k] * &Expr::symbol(u))
                .sum();
            let reactions: Expr =
                e.constraints.iter().map(|c| &c.jacobian[i] * &Expr::symbol(c.reaction)).sum();
            let right = actuated + &e.spring_forces[i] + reactions;
            let (left, right) = (p.expr(&left), p.expr(&right));
            p.equation(&left, &right);
        }
        if !e.springs.is_empty() {
            p.heading(&format!("phase {}: springs", e.name));
            for spring in &e.springs {
                let (left, right) = (p.name(spring.symbol), p.expr(&spring.torque));
                p.equation(&left, &right);
            }
        }
        if !e.constraints.is_empty() {
            p.heading(&format!("phase {}: constraints (J·q̇ = 0; J̇·q̇ listed)", e.name));
            for c in &e.constraints {
                let row: Vec<String> = c.jacobian.iter().map(|j| p.expr(j)).collect();
                let (reaction, bias) = (p.name(c.reaction), p.expr(&c.bias));
                let line = match format {
                    Format::Text => format!(
                        "{}: J = [{}], J̇·q̇ = {bias}, reaction {reaction}",
                        c.name,
                        row.join(", ")
                    ),
                    Format::Latex => format!(
                        "% {}: reaction {reaction}, J̇q̇ = {bias}",
                        c.name.replace('_', "\\_")
                    ),
                };
                let _ = writeln!(p.out, "{line}");
            }
        }
        match &phase.closed_form {
            Ok(closed) => {
                p.heading(&format!("phase {}: reactions and torques in closed form", e.name));
                for (coordinate, value) in &closed.fixed {
                    let (left, right) = (p.name(*coordinate), p.expr(value));
                    p.equation(&left, &right);
                }
                for (symbol, value) in closed.reactions.iter().chain(&closed.torques) {
                    let (left, right) = (p.name(*symbol), p.expr(value));
                    p.equation(&left, &right);
                }
            }
            Err(reason) if !e.constraints.is_empty() => {
                let _ = match format {
                    Format::Text => {
                        writeln!(p.out, "\n(phase {}: no closed-form reactions: {reason})", e.name)
                    }
                    Format::Latex => {
                        writeln!(p.out, "% phase {}: no closed-form reactions: {reason}", e.name)
                    }
                };
            }
            Err(_) => {}
        }
    }
    if format == Format::Latex {
        p.out.push_str("\\end{align*}\n");
    }
    Ok(p.out)
}
