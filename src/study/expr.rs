//! Constraints on a column, as `[output] plots` heatmaps (`feasible = [...]`) and, later,
//! `[optimize] subject_to` write them: `"rms_travel <= 0.01"`, `"dlc >= 0.1"` — a column name,
//! `<=` or `>=`, a number. Parsing is strict and says where it stopped; which names are
//! columns is for the caller to check, since it depends on the study.

use std::fmt;

/// The direction of a bound.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bound {
    /// `column <= value`.
    AtMost,
    /// `column >= value`.
    AtLeast,
}

/// `column <= value` or `column >= value`.
#[derive(Clone, Debug, PartialEq)]
pub struct Constraint {
    /// The column it bounds.
    pub column: String,
    /// Which way.
    pub bound: Bound,
    /// The bound.
    pub value: f64,
}

/// Why an expression did not parse: the problem and the (1-based) character where it is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExprError {
    /// Character position, from 1.
    pub at: usize,
    /// What was expected there.
    pub problem: String,
}

impl fmt::Display for ExprError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} at character {}", self.problem, self.at)
    }
}

impl Constraint {
    /// Parses `name <= number` or `name >= number` (spaces optional).
    pub fn parse(text: &str) -> Result<Constraint, ExprError> {
        let chars: Vec<char> = text.chars().collect();
        let mut i = 0;
        let skip = |i: &mut usize| {
            while *i < chars.len() && chars[*i].is_whitespace() {
                *i += 1;
            }
        };
        let found = |i: usize| chars.get(i).map_or("the end".to_string(), |c| format!("`{c}`"));
        skip(&mut i);
        let start = i;
        while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
            i += 1;
        }
        if i == start || chars[start].is_ascii_digit() {
            return Err(ExprError {
                at: start + 1,
                problem: format!("expected a column name, found {}", found(start)),
            });
        }
        let column: String = chars[start..i].iter().collect();
        skip(&mut i);
        let bound = match (chars.get(i), chars.get(i + 1)) {
            (Some('<'), Some('=')) => Bound::AtMost,
            (Some('>'), Some('=')) => Bound::AtLeast,
            (Some('<' | '>' | '='), _) => {
                return Err(ExprError {
                    at: i + 1,
                    problem:
                        "expected `<=` or `>=` (a strict `<`, `>` or `==` is not a constraint an optimum can meet)"
                            .into(),
                });
            }
            _ => return Err(ExprError { at: i + 1, problem: format!("expected `<=` or `>=`, found {}", found(i)) }),
        };
        i += 2;
        skip(&mut i);
        let start = i;
        while i < chars.len() && !chars[i].is_whitespace() {
            i += 1;
        }
        let number: String = chars[start..i].iter().collect();
        let value = match number.parse::<f64>() {
            Ok(v) if v.is_finite() => v,
            _ => {
                return Err(ExprError {
                    at: start + 1,
                    problem: format!("expected a finite number, found {}", found(start)),
                });
            }
        };
        skip(&mut i);
        if i < chars.len() {
            return Err(ExprError { at: i + 1, problem: format!("unexpected {} after the number", found(i)) });
        }
        Ok(Constraint { column, bound, value })
    }

    /// Whether `v` meets the bound (never for NaN).
    pub fn holds(&self, v: f64) -> bool {
        match self.bound {
            Bound::AtMost => v <= self.value,
            Bound::AtLeast => v >= self.value,
        }
    }
}

impl fmt::Display for Constraint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let op = if self.bound == Bound::AtMost { "<=" } else { ">=" };
        write!(f, "{} {op} {}", self.column, self.value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_both_bounds() {
        let c = Constraint::parse("rms_travel <= 0.01").unwrap();
        assert_eq!((c.column.as_str(), c.bound, c.value), ("rms_travel", Bound::AtMost, 0.01));
        assert!(c.holds(0.01) && c.holds(0.0) && !c.holds(0.0101) && !c.holds(f64::NAN));
        let c = Constraint::parse("  dlc>=1e-1 ").unwrap();
        assert_eq!((c.column.as_str(), c.bound, c.value), ("dlc", Bound::AtLeast, 0.1));
        assert!(c.holds(0.2) && !c.holds(0.05));
        assert_eq!(c.to_string(), "dlc >= 0.1");
    }

    #[test]
    fn errors_say_where() {
        let cases = [
            ("", 1, "expected a column name, found the end"),
            ("0.3 >= dlc", 1, "expected a column name"),
            ("dlc < 0.3", 5, "expected `<=` or `>=` (a strict"),
            ("dlc = 0.3", 5, "expected `<=` or `>=`"),
            ("dlc 0.3", 5, "expected `<=` or `>=`, found `0`"),
            ("dlc <= ", 8, "expected a finite number, found the end"),
            ("dlc <= 0.3x", 8, "expected a finite number, found `0`"),
            ("dlc <= inf", 8, "expected a finite number"),
            ("dlc <= 0.3 and", 12, "unexpected `a` after the number"),
        ];
        for (text, at, problem) in cases {
            let e = Constraint::parse(text).unwrap_err();
            assert!(e.at == at && e.problem.starts_with(problem), "{text:?}: {e}");
        }
    }
}
