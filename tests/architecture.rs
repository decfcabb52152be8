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

/// The code of a file before its test module, comments removed.
fn code(path: &Path) -> String {
    let text = fs::read_to_string(path).unwrap();
    let mut out = String::new();
    for line in text.lines() {
        if line.trim_start().starts_with("#[cfg(test)]") {
            break;
        }
        let line = line.split("//").next().unwrap_or("");
        out.push_str(line);
        out.push('\n');
    }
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
    let modules: BTreeSet<String> = ["road", "study", "table"].map(String::from).into();
    let code_text = "use crate::road::X;\nuse crate::{study::S, table::T};\n// crate::plot\n";
    let found = imports(code_text, &modules);
    assert_eq!(found, ["road", "study", "table"].map(String::from).into());
}
