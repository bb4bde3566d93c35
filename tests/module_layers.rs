//! The crate's top-level modules depend on each other one way: no module reaches, through any
//! chain of `crate::…` references in its non-test code, back to itself. A new cycle (the
//! `thermal` ↔ `equilibrium` and `geometry` → `thermal` → `film` → `geometry` circles of issue 25
//! were two) fails here with the modules on it.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

mod common;

/// The top-level modules of `src/` (files and folders, without `lib.rs` and `main.rs`) and the
/// text of their non-test code (everything before a `#[cfg(test)]`, comments removed).
fn modules() -> BTreeMap<String, String> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut out = BTreeMap::new();
    for entry in std::fs::read_dir(&src).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        if name == "lib" || name == "main" {
            continue;
        }
        let mut files = Vec::new();
        if path.is_dir() {
            let mut stack = vec![path.clone()];
            while let Some(d) = stack.pop() {
                for e in std::fs::read_dir(d).unwrap() {
                    let p = e.unwrap().path();
                    if p.is_dir() {
                        stack.push(p);
                    } else if p.extension().is_some_and(|x| x == "rs") {
                        files.push(p);
                    }
                }
            }
        } else if path.extension().is_some_and(|x| x == "rs") {
            files.push(path.clone());
        } else {
            continue;
        }
        let mut text = String::new();
        for f in files {
            let body = std::fs::read_to_string(f).unwrap();
            let code = body.split("#[cfg(test)]").next().unwrap_or("");
            for line in code.lines() {
                text.push_str(line.split("//").next().unwrap_or(""));
                text.push('\n');
            }
        }
        out.insert(name, text);
    }
    out
}

/// Module → the modules its code names as `crate::name` or in `use crate::{name, …}` (or, from
/// the binary's `cli`, as `tiltpad::name`).
fn dependencies(mods: &BTreeMap<String, String>) -> BTreeMap<String, BTreeSet<String>> {
    let is_ident = |c: char| c.is_ascii_alphanumeric() || c == '_';
    let mut deps = BTreeMap::new();
    for (m, text) in mods {
        let mut set = BTreeSet::new();
        let paths = text.match_indices("crate::").map(|(i, p)| i + p.len());
        let paths = paths.chain(text.match_indices("tiltpad::").map(|(i, p)| i + p.len()));
        for start in paths {
            let rest = &text[start..];
            let names: Vec<&str> = if let Some(group) = rest.strip_prefix('{') {
                let group = &group[..group.find('}').unwrap_or(group.len())];
                // Top-level names of the group: the first identifier of each comma-separated part
                // at brace depth zero.
                let mut parts = Vec::new();
                let (mut depth, mut start) = (0, 0);
                for (k, c) in group.char_indices() {
                    match c {
                        '{' => depth += 1,
                        '}' => depth -= 1,
                        ',' if depth == 0 => {
                            parts.push(&group[start..k]);
                            start = k + 1;
                        }
                        _ => {}
                    }
                }
                parts.push(&group[start..]);
                parts.into_iter().map(|p| p.trim().split(|c: char| !is_ident(c)).next().unwrap_or("")).collect()
            } else {
                vec![rest.split(|c: char| !is_ident(c)).next().unwrap_or("")]
            };
            for n in names {
                if mods.contains_key(n) && n != m {
                    set.insert(n.to_string());
                }
            }
        }
        deps.insert(m.clone(), set);
    }
    deps
}

/// A cycle through the graph, if there is one (depth-first search, its back edge's path).
fn find_cycle(deps: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        m: &str,
        deps: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(m.to_string(), 1);
        path.push(m.to_string());
        for d in &deps[m] {
            match state.get(d.as_str()).copied().unwrap_or(0) {
                1 => {
                    let start = path.iter().position(|p| p == d).unwrap();
                    let mut cycle = path[start..].to_vec();
                    cycle.push(d.clone());
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(d, deps, state, path) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        path.pop();
        state.insert(m.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for m in deps.keys() {
        if state.get(m.as_str()).copied().unwrap_or(0) == 0 {
            let mut path = Vec::new();
            if let Some(c) = visit(m, deps, &mut state, &mut path) {
                return Some(c);
            }
        }
    }
    None
}

#[test]
fn the_top_level_modules_depend_one_way() {
    let mods = modules();
    let deps = dependencies(&mods);
    // The reader sees what it must: edges the code certainly has (so that an empty graph, or one
    // that misses `use crate::{…}` groups, cannot pass).
    for (from, to) in [("thermal", "statics"), ("film", "geometry"), ("equilibrium", "thermal"), ("cli", "dynamics")] {
        assert!(deps[from].contains(to), "{from} -> {to} not seen: {:?}", deps[from]);
    }
    // And it finds a cycle when there is one.
    let mut looped = deps.clone();
    looped.get_mut("statics").unwrap().insert("thermal".into());
    assert!(find_cycle(&looped).is_some(), "a planted statics -> thermal -> statics cycle was not found");
    if let Some(cycle) = find_cycle(&deps) {
        panic!("the modules depend on each other in a circle: {}", cycle.join(" -> "));
    }
}

/// The layer of each top-level module (docs/contributing.md): the physics core, the simulation
/// on it, and the adapters that translate.
fn layer(module: &str) -> u8 {
    match module {
        "geometry" | "film" | "flow" | "lubricant" | "statics" | "thermal" | "equilibrium" | "reduction" | "pivot"
        | "error" | "model" | "single_pad" => 0,
        "dynamics" => 1,
        _ => 2,
    }
}

#[test]
fn no_module_uses_a_layer_above_its_own() {
    let deps = dependencies(&modules());
    let wrong: Vec<String> = deps
        .iter()
        .flat_map(|(from, to)| to.iter().filter(|t| layer(t) > layer(from)).map(move |t| format!("{from} -> {t}")))
        .collect();
    assert!(wrong.is_empty(), "uses that point up the layers (core -> simulation -> adapters): {wrong:?}");
    // The check sees the layers it guards: the simulation does use the core, the adapters both.
    assert!(deps["dynamics"].contains("film") && deps["rerun"].contains("dynamics"));
}

/// The command-line code (`src/cli`) belongs to the `tiltpad` binary, not to the library: so no
/// build of anything that links the library (the FMU above all) can carry clap, plotters,
/// indicatif or libloading, whatever features a workspace build unifies (issue 25).
#[test]
fn the_library_holds_no_command_line_code() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let lib = std::fs::read_to_string(src.join("lib.rs")).unwrap();
    assert!(!lib.contains("mod cli"), "src/lib.rs declares the cli module");
    let main = std::fs::read_to_string(src.join("main.rs")).unwrap();
    assert!(main.contains("mod cli;"), "src/main.rs does not own the cli module");
    for (module, text) in modules() {
        if module == "cli" {
            continue;
        }
        for dep in ["clap::", "plotters::", "indicatif::", "libloading::"] {
            assert!(!text.contains(dep), "library module `{module}` names `{dep}`");
        }
    }
}

/// What a user builds: `cargo build` at the workspace root (both crates, the CLI feature on, so
/// the library is compiled once with the features unified; `common::fmu_library` builds it so)
/// leaves an FMU library without any command-line code. Before the CLI moved into the binary,
/// this library carried clap_builder's code (its codegen units were named in it 17 times).
#[test]
fn a_workspace_build_gives_an_fmu_library_without_command_line_code() {
    let library = common::fmu_library();
    let bytes = std::fs::read(&library).unwrap();
    for name in ["clap_builder", "clap_lex", "plotters", "indicatif", "libloading"] {
        let found = bytes.windows(name.len()).filter(|w| *w == name.as_bytes()).count();
        assert_eq!(found, 0, "{} names {name} {found} times", library.display());
    }
}
