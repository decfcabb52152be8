//! The layers of `ARCHITECTURE.md` are true: its `Layers:` line names every top-level module
//! of `src/`, lowest first, and no module imports one above it (test code aside).

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The modules of the `Layers:` line, lowest first.
fn layers() -> Vec<String> {
    let text = fs::read_to_string(root().join("ARCHITECTURE.md")).expect("ARCHITECTURE.md");
    let line = text.lines().find_map(|l| l.trim().strip_prefix("Layers:")).expect("a `Layers:` line");
    line.trim().trim_matches('`').split('<').map(|m| m.trim().to_string()).collect()
}

/// The top-level modules of `src/`: its folders and its files but `lib.rs` and `main.rs`.
fn modules() -> BTreeSet<String> {
    fs::read_dir(root().join("src"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter_map(|p| {
            let name = p.file_stem()?.to_str()?.to_string();
            (p.is_dir() || (p.extension()? == "rs" && name != "lib" && name != "main")).then_some(name)
        })
        .collect()
}

/// Every `.rs` file of a module, test files aside.
fn files(module: &str) -> Vec<PathBuf> {
    let dir = root().join("src").join(module);
    if !dir.is_dir() {
        return vec![root().join("src").join(format!("{module}.rs"))];
    }
    let mut out = Vec::new();
    let mut stack = vec![dir];
    while let Some(d) = stack.pop() {
        for e in fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            let name = p.file_name().unwrap().to_str().unwrap().to_string();
            if p.is_dir() {
                if name != "tests" {
                    stack.push(p);
                }
            } else if name.ends_with(".rs") && name != "tests.rs" && !name.ends_with("_tests.rs") {
                out.push(p);
            }
        }
    }
    out
}

/// The code of a file that is not under test: comments, string and character literals
/// removed, and every item marked `#[cfg(test)]` (with the attributes after its mark) cut
/// out, wherever it stands in the file: a test module declared early does not hide the
/// code after it.
fn code(path: &Path) -> String {
    without_test_items(&strip(&fs::read_to_string(path).unwrap()))
}

/// The text without comments (`//`, nested `/* */`), string literals (plain, byte and raw)
/// and character literals, each replaced by a space, so that braces can be counted.
fn strip(text: &str) -> String {
    let c: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    let at = |i: usize, s: &str| s.chars().enumerate().all(|(k, ch)| c.get(i + k) == Some(&ch));
    while i < c.len() {
        if at(i, "//") {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if at(i, "/*") {
            let mut depth = 0;
            while i < c.len() {
                if at(i, "/*") {
                    depth += 1;
                    i += 2;
                } else if at(i, "*/") {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
            out.push(' ');
        } else if c[i] == 'r'
            && (c.get(i + 1) == Some(&'"') || c.get(i + 1) == Some(&'#'))
            && (i == 0 || !(c[i - 1].is_alphanumeric() || c[i - 1] == '_'))
        {
            let hashes = c[i + 1..].iter().take_while(|&&ch| ch == '#').count();
            if c.get(i + 1 + hashes) != Some(&'"') {
                out.push(c[i]);
                i += 1;
                continue;
            }
            let close: String = std::iter::once('"').chain(std::iter::repeat_n('#', hashes)).collect();
            i += 2 + hashes;
            while i < c.len() && !at(i, &close) {
                i += 1;
            }
            i += close.chars().count();
            out.push(' ');
        } else if c[i] == '"' {
            i += 1;
            while i < c.len() && c[i] != '"' {
                i += if c[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
            out.push(' ');
        } else if c[i] == '\'' && (c.get(i + 1) == Some(&'\\') || c.get(i + 2) == Some(&'\'')) {
            // a character literal ('x', '\n', '\u{..}'); a lifetime ('a) has no closing quote
            i += 1;
            while i < c.len() && c[i] != '\'' {
                i += if c[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
            out.push(' ');
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

/// The stripped code with every `#[cfg(test)]` item removed: the mark, any attributes after
/// it, and the item up to its `;` or its matching closing brace.
fn without_test_items(code: &str) -> String {
    const MARK: &str = "#[cfg(test)]";
    let mut out = String::new();
    let mut rest = code;
    while let Some(start) = rest.find(MARK) {
        out.push_str(&rest[..start]);
        let mut item = rest[start + MARK.len()..].trim_start();
        // further attributes of the same item
        while item.starts_with("#[") {
            let end = item.find(']').map_or(item.len(), |e| e + 1);
            item = item[end..].trim_start();
        }
        let mut depth = 0usize;
        let mut end = item.len();
        for (k, ch) in item.char_indices() {
            match ch {
                '{' => depth += 1,
                '}' => {
                    depth = depth.saturating_sub(1);
                    if depth == 0 {
                        end = k + 1;
                        break;
                    }
                }
                ';' if depth == 0 => {
                    end = k + 1;
                    break;
                }
                _ => {}
            }
        }
        rest = &item[end..];
    }
    out.push_str(rest);
    out
}

/// The top-level modules a piece of code names: `crate::m`, `ridestudy::m`, and the first
/// names inside `crate::{…}`.
fn imports(code: &str, modules: &BTreeSet<String>) -> BTreeSet<String> {
    let mut found = BTreeSet::new();
    for prefix in ["crate::", "ridestudy::"] {
        let mut rest = code;
        while let Some(i) = rest.find(prefix) {
            rest = &rest[i + prefix.len()..];
            if let Some(group) = rest.strip_prefix('{') {
                let end = group.find('}').unwrap_or(group.len());
                for item in group[..end].split(',') {
                    let name: String = item.trim().chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                    found.insert(name);
                }
            } else {
                let name: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                found.insert(name);
            }
        }
    }
    found.retain(|m| modules.contains(m));
    found
}

#[test]
fn the_layers_line_names_every_module() {
    let layers = layers();
    let listed: BTreeSet<String> = layers.iter().cloned().collect();
    assert_eq!(listed.len(), layers.len(), "a module listed twice in {layers:?}");
    assert_eq!(listed, modules(), "the `Layers:` line of ARCHITECTURE.md and the folders of src/ differ");
}

#[test]
fn no_module_imports_one_above_it() {
    let layers = layers();
    let modules = modules();
    let mut upward = Vec::new();
    for (rank, module) in layers.iter().enumerate() {
        for file in files(module) {
            for import in imports(&code(&file), &modules) {
                let theirs = layers.iter().position(|m| *m == import).unwrap();
                if theirs > rank {
                    upward.push(format!("{} imports {import}", file.strip_prefix(root()).unwrap().display()));
                }
            }
        }
    }
    assert!(upward.is_empty(), "imports against the layers of ARCHITECTURE.md:\n{}", upward.join("\n"));
}

/// The checker itself: it sees a plain path, a group, and ignores comments and test code.
#[test]
fn the_checker_sees_imports() {
    let modules: BTreeSet<String> = ["road", "study", "table", "plot", "run"].map(String::from).into();
    let code_text = "use crate::road::X;\nuse crate::{study::S, table::T};\n// crate::plot\n";
    let found = imports(&without_test_items(&strip(code_text)), &modules);
    assert_eq!(found, ["road", "study", "table"].map(String::from).into());
}

/// Only the items marked `#[cfg(test)]` are left out: code after an early test module, and
/// between two of them, is read, whatever braces its strings and characters hold.
#[test]
fn the_checker_reads_past_test_modules() {
    let modules: BTreeSet<String> = ["road", "study", "table", "plot", "run", "sink"].map(String::from).into();
    let code_text = r##"
//! A model.
#[cfg(test)]
mod tests;
#[cfg(test)]
#[allow(dead_code)]
mod inline {
    use crate::run::R;
    fn f() -> &'static str { "}" }
}
fn g<'a>(x: &'a str) -> char { let _ = r#"{ crate::plot "#; let _ = "\"{"; '{' }
/* crate::sink, /* nested */ still a comment */
use crate::study::Upward;
#[cfg(test)] fn helper() { let _ = crate::table::T; }
pub fn h() { crate::road::x(); }
"##;
    let found = imports(&without_test_items(&strip(code_text)), &modules);
    assert_eq!(found, ["road", "study"].map(String::from).into(), "read: {}", without_test_items(&strip(code_text)));
}

/// The real files: a model's `mod.rs` declares its test module within its first lines, and
/// the code after it is read (an upward import planted there would be found).
#[test]
fn the_checker_reads_a_whole_model() {
    let path = root().join("src/models/quarter_car/mod.rs");
    let text = fs::read_to_string(&path).unwrap();
    let first_test = text.lines().position(|l| l.trim_start().starts_with("#[cfg(test)]"));
    let read = code(&path);
    let lines = text.lines().count();
    assert!(first_test.is_some_and(|l| l < lines / 4), "the case this guards: a test module early in the file");
    assert!(read.lines().count() > lines * 3 / 4, "only {} of {lines} lines read", read.lines().count());
    let planted = format!("{text}\n#[cfg(test)]\nmod planted_tests;\nuse crate::run::Planted;\n");
    let modules = modules();
    assert!(imports(&without_test_items(&strip(&planted)), &modules).contains("run"));
}

/// The names of the quarter car's layout vocabulary (`models::network`) a generic layer
/// uses in its code (comments and strings aside).
fn layout_vocabulary(path: &Path) -> Vec<&'static str> {
    let words = ["network", "Network", "DEFAULT_LAYOUT", "ELEMENTS", "used_elements"];
    let code = code(path);
    let found: BTreeSet<&str> = code.split(|c: char| !c.is_alphanumeric() && c != '_').collect();
    words.into_iter().filter(|w| found.contains(w)).collect()
}

/// A label input's vocabulary is its model's (the quarter car parses and checks its
/// layouts through `ModelSpec::labels`): the study, the points, the executor, the run and
/// the table know no layout. The check finds the vocabulary where it lives.
#[test]
fn the_generic_layers_know_no_layout() {
    let mut named = Vec::new();
    for module in ["table", "study", "points", "eval", "run"] {
        for file in files(module) {
            let words = layout_vocabulary(&file);
            if !words.is_empty() {
                named.push(format!("{} names {words:?}", file.strip_prefix(root()).unwrap().display()));
            }
        }
    }
    assert!(named.is_empty(), "layout vocabulary outside the quarter car:\n{}", named.join("\n"));
    let home = layout_vocabulary(&root().join("src/models/quarter_car/labels.rs"));
    assert_eq!(home, ["network", "Network", "DEFAULT_LAYOUT", "ELEMENTS", "used_elements"]);
}

/// The names of the time domain's damper-curve vocabulary a piece of code uses (comments
/// and strings aside).
fn curve_vocabulary(code: &str) -> Vec<&'static str> {
    let words = ["Curve", "curves", "dampers", "damper", "refused_curves"];
    let found: BTreeSet<&str> = code.split(|c: char| !c.is_alphanumeric() && c != '_').collect();
    words.into_iter().filter(|w| found.contains(w)).collect()
}

/// The `damper` inputs name the curves of `[dampers]` through the time-domain models' hook
/// (`ModelSpec::named`): the table, the points, the executor, the sink, the run and the
/// validator's generic reading of inputs know no damper curve; `[dampers]` is read by its
/// own section (`study/validate/time.rs`) and its names are wired in `Validator::study`.
#[test]
fn the_generic_layers_know_no_damper_curve() {
    let mut paths: Vec<PathBuf> = ["table", "points", "eval", "sink", "run"].into_iter().flat_map(files).collect();
    paths.push(root().join("src/study/validate/inputs.rs"));
    let named: Vec<String> = paths
        .iter()
        .filter_map(|file| {
            let words = curve_vocabulary(&code(file));
            let shown = file.strip_prefix(root()).unwrap().display();
            (!words.is_empty()).then(|| format!("{shown} names {words:?}"))
        })
        .collect();
    assert!(named.is_empty(), "damper-curve vocabulary in a generic layer:\n{}", named.join("\n"));
    let planted = "match kind { Kind::Curve => self.curves.len(), _ => 0 } // the dampers";
    assert_eq!(curve_vocabulary(&strip(planted)), ["Curve", "curves"]);
}

/// The calls that keep a value for the process's life: a study read twice would keep two.
const LEAKS: [&str; 4] = ["Box::leak", ".leak()", "mem::forget", "ManuallyDrop"];

/// The leaking calls a piece of code makes (comments and strings aside).
fn leaks(code: &str) -> Vec<&'static str> {
    let code: String = code.chars().filter(|c| !c.is_whitespace()).collect();
    LEAKS.into_iter().filter(|l| code.contains(l)).collect()
}

/// Nothing in `src/`, test code included, keeps memory for the process's life: what a
/// study owns (its label texts, its sample's blocks) is dropped with it.
#[test]
fn nothing_is_leaked() {
    let mut found = Vec::new();
    let mut stack = vec![root().join("src")];
    while let Some(dir) = stack.pop() {
        for e in fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let calls = leaks(&strip(&fs::read_to_string(&p).unwrap()));
                if !calls.is_empty() {
                    found.push(format!("{} calls {calls:?}", p.strip_prefix(root()).unwrap().display()));
                }
            }
        }
    }
    assert!(found.is_empty(), "memory kept for the process's life:\n{}", found.join("\n"));
    let planted = "fn f(s: String) -> &'static str { Box :: leak(s.into_boxed_str()) } // Box::leak";
    assert_eq!(leaks(&strip(planted)), ["Box::leak"]);
    assert!(leaks(&strip("// Box::leak\nlet _ = \"mem::forget\";")).is_empty());
}
