//! General suspension layouts (section 10.4): the suspension between body and wheel as a
//! series–parallel network of springs, dampers and inerters (M. C. Smith, "Synthesis of
//! mechanical networks: the inerter", 2002, the chapter's ref. \[10\]).
//!
//! A layout is written as an expression: `|` joins branches in parallel, `-` in series
//! (binding tighter than `|`), parentheses group, and each name is an element whose type is
//! its first letter — `k` spring [N/m], `c` damper [N s/m], `b` inerter \[kg\] — and whose value
//! is the study parameter of that name: `k | (c_s - b_s) | b`. The default layout `k | c | b`
//! is the chapter's suspension.
//!
//! The network's admittance Y(s) (force per unit relative velocity) combines as Y = ΣY_i in
//! parallel and 1/Y = Σ1/Y_i in series, with Y = k/s, c, bs for the elements, so the
//! suspension term k − bΩ² + icΩ of 10.19 becomes S(iΩ) = iΩ·Y(iΩ), the network's dynamic
//! stiffness. A layout needs a path of springs between body and wheel, or the car has no
//! static equilibrium ("dampers and inerters always need a spring in parallel").

use super::ModelError;
use crate::numeric::poly::Poly;
use nalgebra::Complex;

/// Element names a layout may use, each a study parameter of the quarter car.
pub const ELEMENTS: &[&str] = &["k", "c", "b", "k_s", "c_s", "b_s", "k_n", "c_n", "b_n"];

/// The chapter's suspension: spring, damper and inerter in parallel.
pub const DEFAULT_LAYOUT: &str = "k | c | b";

/// Which of [`ELEMENTS`] a study's layouts use (the chapter's `k | c | b` when it names none);
/// a layout that does not parse uses nothing (the validator refuses it).
pub fn used_elements<S: AsRef<str>>(layouts: &[S]) -> [bool; ELEMENTS.len()] {
    let mut used = [false; ELEMENTS.len()];
    let default = [DEFAULT_LAYOUT];
    let names: Vec<&str> =
        if layouts.is_empty() { default.to_vec() } else { layouts.iter().map(AsRef::as_ref).collect() };
    for network in names.into_iter().filter_map(|l| Network::parse(l).ok()) {
        for e in network.elements() {
            used[e] = true;
        }
    }
    used
}

/// The type of an element, from its first letter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ElementKind {
    /// Spring, force k·x.
    Spring,
    /// Damper, force c·ẋ.
    Damper,
    /// Inerter, force b·ẍ.
    Inerter,
}

/// A parsed layout.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Network {
    /// One element: its kind and its index in [`ELEMENTS`].
    Element(ElementKind, usize),
    /// Branches sharing their ends (same relative velocity, forces add).
    Parallel(Vec<Network>),
    /// Elements one after the other (same force, velocities add).
    Series(Vec<Network>),
}

/// Why a layout expression was refused.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("layout {expression:?}: {problem}")]
pub struct LayoutError {
    /// The expression.
    pub expression: String,
    /// What is wrong (naming the element) and what would be valid.
    pub problem: String,
}

impl Network {
    /// Parses and validates a layout expression.
    pub fn parse(expression: &str) -> Result<Network, LayoutError> {
        let err = |problem: String| LayoutError { expression: expression.to_string(), problem };
        let tokens = tokenize(expression).map_err(err)?;
        let mut parser = Parser { tokens: &tokens, pos: 0, depth: 0 };
        let net = parser.parallel().map_err(err)?;
        if parser.pos != tokens.len() {
            return Err(err(format!("unexpected `{}` after a complete layout", tokens[parser.pos])));
        }
        let mut seen = [false; ELEMENTS.len()];
        net.check_unique(&mut seen).map_err(err)?;
        if !net.has_spring_path() {
            return Err(err(
                "no path of springs joins body and wheel, so the car has no static equilibrium (dampers and inerters always need a spring in parallel, section 10.4)"
                    .into(),
            ));
        }
        Ok(net)
    }

    fn check_unique(&self, seen: &mut [bool]) -> Result<(), String> {
        match self {
            Network::Element(_, i) => {
                if std::mem::replace(&mut seen[*i], true) {
                    return Err(format!(
                        "element `{}` appears twice; give each element once (use k_s, k_n … for more)",
                        ELEMENTS[*i]
                    ));
                }
                Ok(())
            }
            Network::Parallel(v) | Network::Series(v) => v.iter().try_for_each(|n| n.check_unique(seen)),
        }
    }

    /// Whether a chain of springs joins the two ends (a static stiffness exists).
    pub fn has_spring_path(&self) -> bool {
        match self {
            Network::Element(kind, _) => *kind == ElementKind::Spring,
            Network::Parallel(v) => v.iter().any(Network::has_spring_path),
            Network::Series(v) => v.iter().all(Network::has_spring_path),
        }
    }

    /// Indices (in [`ELEMENTS`]) of the elements used.
    pub fn elements(&self) -> Vec<usize> {
        let mut out = Vec::new();
        self.collect(&mut out);
        out.sort_unstable();
        out
    }

    fn collect(&self, out: &mut Vec<usize>) {
        match self {
            Network::Element(_, i) => out.push(*i),
            Network::Parallel(v) | Network::Series(v) => v.iter().for_each(|n| n.collect(out)),
        }
    }

    /// Whether this is the chapter's `k | c | b` (in any order), which has its own fast path.
    pub fn is_default(&self) -> bool {
        matches!(self, Network::Parallel(v) if v.len() == 3 && {
            let mut e: Vec<usize> = v.iter().filter_map(|n| match n { Network::Element(_, i) => Some(*i), _ => None }).collect();
            e.sort_unstable();
            e == [0, 1, 2]
        })
    }

    /// Checks the element values: finite and ≥ 0, and every element in series nonzero (a
    /// zero spring or damper in series disconnects its branch, a zero inerter in series
    /// locks nothing and is meaningless).
    pub fn check_values(&self, values: &[f64; ELEMENTS.len()]) -> Result<(), ModelError> {
        self.check_values_in(values, false)
    }

    fn check_values_in(&self, values: &[f64; ELEMENTS.len()], in_series: bool) -> Result<(), ModelError> {
        match self {
            Network::Element(_, i) => {
                let v = values[*i];
                if !(v.is_finite() && v >= 0.0) {
                    return Err(ModelError::InvalidParameter {
                        name: ELEMENTS[*i],
                        value: v,
                        requirement: "must be finite and >= 0",
                    });
                }
                if in_series && v == 0.0 {
                    return Err(ModelError::InvalidParameter {
                        name: ELEMENTS[*i],
                        value: v,
                        requirement: "must be > 0: it is in series",
                    });
                }
                Ok(())
            }
            Network::Parallel(v) => v.iter().try_for_each(|n| n.check_values_in(values, in_series)),
            Network::Series(v) => v.iter().try_for_each(|n| n.check_values_in(values, true)),
        }
    }

    /// The admittance Y(s) [N s/m] at complex frequency s.
    pub fn admittance(&self, values: &[f64; ELEMENTS.len()], s: Complex<f64>) -> Complex<f64> {
        match self {
            Network::Element(ElementKind::Spring, i) => Complex::new(values[*i], 0.0) / s,
            Network::Element(ElementKind::Damper, i) => Complex::new(values[*i], 0.0),
            Network::Element(ElementKind::Inerter, i) => s * values[*i],
            Network::Parallel(v) => v.iter().map(|n| n.admittance(values, s)).sum(),
            Network::Series(v) => {
                Complex::new(1.0, 0.0)
                    / v.iter().map(|n| Complex::new(1.0, 0.0) / n.admittance(values, s)).sum::<Complex<f64>>()
            }
        }
    }

    /// The dynamic stiffness S(iΩ) = iΩ·Y(iΩ) [N/m], which replaces k − bΩ² + icΩ in 10.19.
    pub fn dynamic_stiffness(&self, values: &[f64; ELEMENTS.len()], omega: f64) -> Complex<f64> {
        let s = Complex::new(0.0, omega);
        s * self.admittance(values, s)
    }

    /// S(s) = sY(s) as a ratio of real polynomials (ascending coefficients), with the
    /// common powers of s cancelled exactly.
    pub fn stiffness_polynomials(&self, values: &[f64; ELEMENTS.len()]) -> (Poly, Poly) {
        let (n, d) = self.admittance_polynomials(values);
        strip_common_s(&n.mul(&Poly::new(&[0.0, 1.0])), &d)
    }

    /// Y(s) = N(s)/D(s).
    fn admittance_polynomials(&self, values: &[f64; ELEMENTS.len()]) -> (Poly, Poly) {
        let one = Poly::new(&[1.0]);
        match self {
            Network::Element(ElementKind::Spring, i) => (Poly::new(&[values[*i]]), Poly::new(&[0.0, 1.0])),
            Network::Element(ElementKind::Damper, i) => (Poly::new(&[values[*i]]), one),
            Network::Element(ElementKind::Inerter, i) => (Poly::new(&[0.0, values[*i]]), one),
            Network::Parallel(v) => {
                let mut acc = (Poly::new(&[0.0]), one);
                for n in v {
                    let (a, b) = n.admittance_polynomials(values);
                    acc = strip_common_s(&acc.0.mul(&b).add(&a.mul(&acc.1)), &acc.1.mul(&b));
                }
                acc
            }
            Network::Series(v) => {
                // 1/Y = Σ D_i/N_i, accumulated as an impedance P/Q
                let mut acc = (Poly::new(&[0.0]), one);
                for n in v {
                    let (a, b) = n.admittance_polynomials(values);
                    acc = strip_common_s(&acc.0.mul(&a).add(&b.mul(&acc.1)), &acc.1.mul(&a));
                }
                (acc.1, acc.0)
            }
        }
    }
}

/// Cancels the common factors s^j of a ratio and trims zero leading coefficients.
fn strip_common_s(n: &Poly, d: &Poly) -> (Poly, Poly) {
    let low = |p: &Poly| p.coeffs().iter().position(|&c| c != 0.0).unwrap_or(p.coeffs().len());
    let j = low(n).min(low(d));
    (n.shifted_trimmed(j), d.shifted_trimmed(j))
}

fn tokenize(text: &str) -> Result<Vec<String>, String> {
    let mut tokens = Vec::new();
    let mut chars = text.chars().peekable();
    while let Some(&ch) = chars.peek() {
        match ch {
            ' ' | '\t' => {
                chars.next();
            }
            '|' | '-' | '(' | ')' => {
                tokens.push(ch.to_string());
                chars.next();
            }
            c if c.is_ascii_alphabetic() => {
                let mut name = String::new();
                while let Some(&c) = chars.peek() {
                    if c.is_ascii_alphanumeric() || c == '_' {
                        name.push(c);
                        chars.next();
                    } else {
                        break;
                    }
                }
                tokens.push(name);
            }
            other => {
                return Err(format!("unexpected character {other:?}; use element names, `|`, `-` and parentheses"));
            }
        }
    }
    if tokens.is_empty() {
        return Err(format!("empty layout; the chapter's is {DEFAULT_LAYOUT:?}"));
    }
    Ok(tokens)
}

/// Deepest nesting of parentheses a layout may have (a real suspension has two or three;
/// the limit keeps the recursive parser's stack bounded whatever the input).
pub const MAX_DEPTH: usize = 16;

struct Parser<'a> {
    tokens: &'a [String],
    pos: usize,
    /// Open parentheses around the current position.
    depth: usize,
}

impl Parser<'_> {
    fn peek(&self) -> Option<&str> {
        self.tokens.get(self.pos).map(String::as_str)
    }

    fn parallel(&mut self) -> Result<Network, String> {
        let mut branches = vec![self.series()?];
        while self.peek() == Some("|") {
            self.pos += 1;
            branches.push(self.series()?);
        }
        Ok(if branches.len() == 1 { branches.pop().expect("one") } else { Network::Parallel(branches) })
    }

    fn series(&mut self) -> Result<Network, String> {
        let mut parts = vec![self.factor()?];
        while self.peek() == Some("-") {
            self.pos += 1;
            parts.push(self.factor()?);
        }
        Ok(if parts.len() == 1 { parts.pop().expect("one") } else { Network::Series(parts) })
    }

    fn factor(&mut self) -> Result<Network, String> {
        match self.peek() {
            Some("(") => {
                if self.depth == MAX_DEPTH {
                    return Err(format!("parentheses nest deeper than {MAX_DEPTH} levels"));
                }
                self.pos += 1;
                self.depth += 1;
                let inner = self.parallel()?;
                self.depth -= 1;
                if self.peek() != Some(")") {
                    return Err("a `(` is not closed".into());
                }
                self.pos += 1;
                Ok(inner)
            }
            Some(name) if name.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) => {
                let kind = match name.chars().next() {
                    Some('k') => ElementKind::Spring,
                    Some('c') => ElementKind::Damper,
                    Some('b') => ElementKind::Inerter,
                    _ => {
                        return Err(format!(
                            "element `{name}`: its first letter must be k (spring), c (damper) or b (inerter)"
                        ));
                    }
                };
                let Some(i) = ELEMENTS.iter().position(|e| *e == name) else {
                    return Err(format!("unknown element `{name}`; the elements are {}", ELEMENTS.join(", ")));
                };
                self.pos += 1;
                Ok(Network::Element(kind, i))
            }
            Some(other) => Err(format!("unexpected `{other}`; expected an element name or `(`")),
            None => Err("the layout ends where an element was expected".into()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Nesting up to the limit parses; beyond it (and a hostile 100 000 levels) is an error
    /// that says so, not a stack overflow.
    #[test]
    fn nesting_is_bounded() {
        let nested = |n: usize| format!("{}k{} | c", "(".repeat(n), ")".repeat(n));
        assert!(Network::parse(&nested(MAX_DEPTH)).is_ok());
        for n in [MAX_DEPTH + 1, 100_000] {
            let e = Network::parse(&nested(n)).unwrap_err();
            assert!(e.problem.contains("nest deeper"), "{}", e.problem);
        }
    }

    fn values(pairs: &[(&str, f64)]) -> [f64; ELEMENTS.len()] {
        let mut v = [0.0; ELEMENTS.len()];
        for (name, value) in pairs {
            v[ELEMENTS.iter().position(|e| e == name).unwrap()] = *value;
        }
        v
    }

    /// k | c | b has S(iΩ) = k − bΩ² + icΩ, the chapter's suspension term (10.19).
    #[test]
    fn default_layout_is_the_chapters() {
        let net = Network::parse(DEFAULT_LAYOUT).unwrap();
        assert!(net.is_default());
        let v = values(&[("k", 7e4), ("c", 6600.0), ("b", 40.0)]);
        for omega in [0.5, 8.0, 80.0] {
            let s = net.dynamic_stiffness(&v, omega);
            assert_relative_eq!(s.re, 7e4 - 40.0 * omega * omega, max_relative = 1e-13);
            assert_relative_eq!(s.im, 6600.0 * omega, max_relative = 1e-13);
        }
        let (n, d) = net.stiffness_polynomials(&v);
        assert_eq!(d.coeffs(), [1.0]);
        assert_eq!(n.coeffs(), [7e4, 6600.0, 40.0]);
    }

    /// A Maxwell element (spring in series with a damper) has Y = kc/(cs + k).
    #[test]
    fn maxwell_admittance() {
        let net = Network::parse("k | (k_s - c_s)").unwrap();
        let v = values(&[("k", 5e4), ("k_s", 2e4), ("c_s", 3000.0)]);
        for omega in [0.3, 5.0, 60.0] {
            let s = Complex::new(0.0, omega);
            let maxwell = 2e4 * 3000.0 / (s * 3000.0 + 2e4);
            let y = net.admittance(&v, s);
            assert!((y - (Complex::new(5e4, 0.0) / s + maxwell)).norm() < 1e-9 * y.norm());
        }
        // S = sY = (k (cs + k_s) + k_s c s)/(cs + k_s)
        let (n, d) = net.stiffness_polynomials(&v);
        let s = Complex::new(0.0, 7.0);
        let eval = |p: &[f64]| p.iter().rev().fold(Complex::new(0.0, 0.0), |acc, &c| acc * s + c);
        let (n, d) = (n.coeffs(), d.coeffs());
        assert!((eval(n) / eval(d) - net.dynamic_stiffness(&v, 7.0)).norm() < 1e-9 * eval(n).norm() / eval(d).norm());
    }

    #[test]
    fn precedence_and_parentheses() {
        assert_eq!(Network::parse("k | c_s - b_s").unwrap(), Network::parse("k | (c_s - b_s)").unwrap());
        assert_ne!(Network::parse("(k | c_s) - k_s").unwrap(), Network::parse("k | c_s - k_s").unwrap());
    }

    /// Bad layouts name the element or the problem.
    #[test]
    fn invalid_layouts() {
        for (text, needle) in [
            ("k | x", "`x`"),
            ("k | c_z", "unknown element `c_z`"),
            ("c | b", "no path of springs"),
            ("k - c", "no path of springs"),
            ("k | c | c", "appears twice"),
            ("k | (c", "not closed"),
            ("k |", "ends where an element"),
            ("k + c", "unexpected character"),
            ("", "empty layout"),
        ] {
            let err = Network::parse(text).unwrap_err().to_string();
            assert!(err.contains(needle), "{text:?}: {err}");
        }
        let net = Network::parse("k | (c_s - b_s)").unwrap();
        let err = net.check_values(&values(&[("k", 1.0), ("c_s", 0.0), ("b_s", 5.0)])).unwrap_err();
        assert!(err.to_string().contains("`c_s`") && err.to_string().contains("series"), "{err}");
    }

    /// Parallel springs give a plain spring: the common factor s is cancelled.
    #[test]
    fn common_powers_of_s_cancel() {
        let net = Network::parse("k | k_s | c").unwrap();
        let (n, d) = net.stiffness_polynomials(&values(&[("k", 1.0), ("k_s", 2.0), ("c", 0.5)]));
        assert_eq!((n.coeffs(), d.coeffs()), (&[3.0, 0.5][..], &[1.0][..]));
    }
}
