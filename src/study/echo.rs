//! Values of a study file echoed in its errors, cut to a readable length. A name, a string or
//! a list is shown whole up to [`WHOLE`] characters and beyond that as its first [`KEEP`]
//! characters and its length, `"xxxx…"… (10000002 characters)`; formatting stops storing
//! there, so a value of 10 MB is never copied into a message.

use std::fmt::{self, Write};

/// A value of at most this many characters is echoed whole.
pub const WHOLE: usize = 80;
/// How many characters of a longer value are echoed.
pub const KEEP: usize = 60;
/// A line of a TOML parser message (the file's line and its caret) of at most this many
/// characters is kept whole; a longer one is cut like a value.
const LINE: usize = 1000;
/// No part of an error (key, problem, hint) is longer than this, whatever was put in it.
const MOST: usize = 8000;

/// The first `keep` characters written to it, and how many were written in all.
struct Head {
    keep: usize,
    kept: String,
    chars: usize,
}

impl Write for Head {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        if self.chars >= self.keep {
            self.chars += s.chars().count();
            return Ok(());
        }
        for c in s.chars() {
            if self.chars < self.keep {
                self.kept.push(c);
            }
            self.chars += 1;
        }
        Ok(())
    }
}

/// `value` as it displays, whole up to `whole` characters, else its first [`KEEP`] and
/// its length.
fn cut(value: impl fmt::Display, whole: usize) -> String {
    let mut head = Head { keep: whole, kept: String::new(), chars: 0 };
    let _ = write!(head, "{value}");
    if head.chars <= whole {
        return head.kept;
    }
    let start: String = head.kept.chars().take(KEEP).collect();
    format!("{start}… ({} characters)", head.chars)
}

/// `value` as it displays (a key, a name, a list through `format_args!("{list:?}")`), cut
/// to [`KEEP`] characters and its length when longer than [`WHOLE`].
pub fn short(value: impl fmt::Display) -> String {
    cut(value, WHOLE)
}

/// A string value in quotes, as `{:?}` writes it, cut like [`short`]: the quotes close
/// the part shown, and the length is the value's.
pub fn quoted(value: &str) -> String {
    let chars = value.chars().count();
    if chars <= WHOLE {
        return format!("{value:?}");
    }
    let start: String = value.chars().take(KEEP).collect();
    format!("{start:?}… ({chars} characters)")
}

/// A parser's message, each line over [`LINE`] characters (a 10 MB line of the file and its
/// caret) cut like a value.
pub fn lines(message: &str) -> String {
    let cut_lines: Vec<String> = message.split('\n').map(|l| cut(l, LINE)).collect();
    cut_lines.join("\n")
}

/// A part of an error that, whatever went into it, is at most [`MOST`] characters: the
/// last guard, for a value that reached a message without [`short`].
pub fn bounded(text: String) -> String {
    if text.len() <= MOST { text } else { cut(text, MOST) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_values_are_cut_and_short_ones_kept() {
        assert_eq!(short("k_s"), "k_s");
        assert_eq!(quoted("C"), "\"C\"");
        let big = "é".repeat(10_000_000);
        let s = short(&big);
        assert_eq!(s, format!("{}… (10000000 characters)", "é".repeat(KEEP)));
        let q = quoted(&big);
        assert_eq!(q, format!("\"{}\"… (10000000 characters)", "é".repeat(KEEP)));
        let w = "x".repeat(WHOLE);
        assert_eq!(short(&w), w);
        let list: Vec<f64> = vec![1.5; 1_000_000];
        let l = short(format_args!("{list:?}"));
        assert!(l.starts_with("[1.5, 1.5") && l.ends_with("(5000000 characters)"), "{l}");
        let message = format!("TOML parse error at line 3\n  |\n3 | x = \"{big}\"\n  |     ^^^\nbad");
        let m = lines(&message);
        assert!(
            m.len() < 400 && m.starts_with("TOML parse error at line 3\n  |\n3 | x = ") && m.ends_with("^^^\nbad"),
            "{m}"
        );
        assert!(bounded(big.clone()).chars().count() < KEEP + 40);
    }
}
