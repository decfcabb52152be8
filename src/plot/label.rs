//! The words on the plots: numbers as an engineer writes them, units with superscripts, the
//! chapter's symbols for the inputs, and for each point a legend entry naming what varies
//! between the points drawn.

use super::read::Table;
use crate::study::Study;

/// A tick label: at most four significant digits, plain up to 10⁷ so that the ticks of one
/// axis read alike (40000 … 150000).
pub(crate) fn tick(v: f64) -> String {
    number(v, 4, 1e7)
}

/// A tick label of an axis whose ticks are at least `step` apart: [`tick`], with the
/// decimals that tell such ticks apart.
pub(crate) fn tick_to(v: f64, step: f64) -> String {
    let a = v.abs();
    if !(1e-3..1e7).contains(&a) || !step.is_finite() || step <= 0.0 {
        return tick(v);
    }
    let default = if a >= 1000.0 { 0 } else { (3 - a.log10().floor() as i32).clamp(0, 9) };
    let needed = (-step.log10()).ceil() as i32;
    let decimals = default.max(needed).clamp(0, 9) as usize;
    trim(&format!("{v:.decimals$}")).replace('-', "−")
}

/// A tick label in powers of ten (9e5, 1e6, 1.1e6), for axes that reach 10⁶.
pub(crate) fn tick_sci(v: f64) -> String {
    number(v, 4, 0.0)
}

/// A value in a legend or title: integers up to 10⁵, three significant digits beyond
/// (1.32e6).
pub(crate) fn value(v: f64) -> String {
    number(v, 3, 1e5)
}

fn number(v: f64, digits: usize, plain_below: f64) -> String {
    let a = v.abs();
    if v.is_nan() {
        return "NaN".into();
    }
    if v.is_infinite() {
        return if v > 0.0 { "∞".into() } else { "−∞".into() };
    }
    if a < 1e-12 {
        return "0".into();
    }
    if !(1e-3..plain_below).contains(&a) {
        let s = format!("{v:.*e}", digits - 1);
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        return format!("{}e{exponent}", trim(mantissa)).replace('-', "−");
    }
    let decimals = if a >= 1000.0 { 0 } else { (digits as i32 - 1 - a.log10().floor() as i32).clamp(0, 9) as usize };
    trim(&format!("{v:.decimals$}")).replace('-', "−")
}

fn trim(s: &str) -> &str {
    if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.') } else { s }
}

/// Text ending with a full stop, to be followed by another sentence.
pub(crate) fn sentence(s: &str) -> String {
    let s = s.trim_end();
    if s.is_empty() || s.ends_with(['.', '!', '?']) { s.to_string() } else { format!("{s}.") }
}

/// A study's description as the lead sentence of a subtitle, with the space before what
/// follows; nothing when there is no description (never a bare ". ").
pub(crate) fn lead(description: &str) -> String {
    if description.trim().is_empty() { String::new() } else { format!("{} ", sentence(description)) }
}

/// A unit as printed: superscript powers, "-" for dimensionless.
pub(crate) fn unit(u: &str) -> String {
    match u {
        "" | "1" => "-".into(),
        _ => u.replace("^2", "²").replace("^-1", "⁻¹").replace("^(3-w)", "^(3−w)"),
    }
}

/// The chapter's symbol for an input or a derived ratio.
pub(crate) fn symbol(name: &str) -> &str {
    match name {
        "mn_ms" => "m_n/m_s",
        "p_k" => "p/k",
        "c_copt" => "c/c_opt",
        "rho" => "ρ",
        "eta" => "η",
        "beta" => "β",
        "chi" => "χ",
        "class" => "ISO road class",
        other => other,
    }
}

/// An axis title: "symbol [unit]".
pub(crate) fn titled(name: &str, unit_text: &str) -> String {
    if name == "class" { symbol(name).to_string() } else { format!("{} [{}]", symbol(name), unit(unit_text)) }
}

/// "name = value unit" for a legend.
fn term(name: &str, v: f64, unit_text: &str) -> String {
    let u = unit(unit_text);
    let u = if u == "-" { String::new() } else { format!(" {u}") };
    format!("{} = {}{u}", symbol(name), value(v))
}

/// The damper of a point in words: "c = 6614 N s/m (c/c_opt = 1)", "c = ∞ (stuck damper)".
fn damper(c: f64, ratio: Option<f64>) -> String {
    match (c, ratio) {
        (c, _) if c.is_infinite() => "c = ∞ (stuck damper)".into(),
        (c, _) if c.abs() < 1e-12 => "c = 0".into(),
        (c, Some(r)) => format!("c = {} N s/m (c/c_opt = {})", value(c), value(r)),
        (c, None) => format!("c = {} N s/m", value(c)),
    }
}

/// The swept inputs (axes) whose value differs between the given rows.
pub(crate) fn varying<'a>(study: &'a Study, table: &Table, rows: &[usize]) -> Vec<&'a str> {
    study
        .axes
        .iter()
        .map(|a| a.name)
        .filter(|name| match (table.num(name), table.text(name)) {
            (Some(v), _) => rows.iter().any(|&i| v[i].total_cmp(&v[rows[0]]).is_ne()),
            (None, Some(t)) => rows.iter().any(|&i| t[i] != t[rows[0]]),
            _ => false,
        })
        .collect()
}

/// The legend entry of row `i`: the varying inputs, in file order.
pub(crate) fn point_label(table: &Table, names: &[&str], i: usize) -> String {
    let terms: Vec<String> = names
        .iter()
        .map(|&name| match (name, table.num(name)) {
            ("c_copt", Some(r)) => damper(table.num("c").map_or(f64::NAN, |c| c[i]), Some(r[i])),
            ("c", Some(c)) => damper(c[i], None),
            (_, Some(v)) => term(name, v[i], table.unit(name)),
            (_, None) => table.text(name).map(|t| format!("{} {}", symbol(name), t[i])).unwrap_or_default(),
        })
        .collect();
    terms.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_like_the_brief() {
        assert_eq!(value(6614.378), "6614");
        assert_eq!(value(1324171.0), "1.32e6");
        assert_eq!(value(0.1), "0.1");
        assert_eq!(value(0.315), "0.315");
        assert_eq!(tick(-2.5), "−2.5");
        assert_eq!(tick(0.0), "0");
        assert_eq!(tick(150000.0), "150000");
        assert_eq!(tick(2.5e7), "2.5e7");
        assert_eq!(tick_sci(900000.0), "9e5");
        assert_eq!(tick_sci(1.1e6), "1.1e6");
        assert_eq!(damper(f64::INFINITY, Some(f64::INFINITY)), "c = ∞ (stuck damper)");
        assert_eq!(damper(6614.378, Some(1.0)), "c = 6614 N s/m (c/c_opt = 1)");
    }

    #[test]
    fn units_and_titles() {
        assert_eq!(unit("m/s^2"), "m/s²");
        assert_eq!(titled("mn_ms", "1"), "m_n/m_s [-]");
        assert_eq!(titled("k", "N/m"), "k [N/m]");
    }
}
