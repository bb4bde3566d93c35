//! The generated tables of docs/reference.md and docs/guide.md are current: each table between
//! `<!-- BEGIN generated: NAME ... -->` and `<!-- END generated: NAME -->` is produced here from
//! the table the program itself uses (the bearing file's fields, the CSV header writer, the FMU
//! variable table that writes modelDescription.xml, the Python package's source for its public
//! names, signatures and docstrings), and the test fails when the document
//! differs. `TILTPAD_BLESS=1 cargo test --release --test docs_current` rewrites them.
//!
//! It lives in the FMU crate because it needs both the core and the FMU's variable table.

use tiltpad::config::fields::{FIELDS, Requirement};
use tiltpad::dynamics::record::{columns, rotor_columns};
use tiltpad::dynamics::{Rotor, RotorKind};
use tiltpad_fmu::setup::setup_for;
use tiltpad_fmu::variables::{Causality, Coupling, Type, Variable, Version, table};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
const BLESS: &str = "TILTPAD_BLESS=1 cargo test --release --test docs_current";

/// A number as a reader wants it in a table: four significant digits, an exponent outside
/// 1e-3 to 1e6.
fn num(v: f64) -> String {
    let rounded: f64 = format!("{v:.3e}").parse().unwrap();
    if rounded == 0.0 || (1e-3..1e6).contains(&rounded.abs()) { format!("{rounded}") } else { format!("{rounded:e}") }
}

fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

fn json_fields() -> String {
    let mut out =
        String::from("| field | unit | required | default | allowed | meaning |\n|---|---|---|---|---|---|\n");
    for f in FIELDS {
        let required = match f.requirement {
            Requirement::Required => "yes".to_string(),
            Requirement::Optional => "no".to_string(),
            Requirement::When(case) => format!("for {case}"),
        };
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {} |\n",
            f.path,
            cell(f.unit),
            cell(&required),
            cell(f.default),
            cell(f.allowed),
            cell(f.meaning)
        ));
    }
    out
}

fn csv_columns() -> String {
    let kind = RotorKind::Jeffcott { disk_mass: 1.0, shaft_stiffness: 1.0, journal_mass: 1.0 };
    let jeffcott = Rotor { kind, unbalance: 0.0, cross_coupling: 0.0 };
    format!(
        "Rigid rotor, five pads (`tiltpad simulate examples/five-pad-lbp.json ...`):\n\n```\n{}\n```\n\n\
         Jeffcott rotor, five pads (`examples/five-pad-jeffcott.json`):\n\n```\n{}\n```\n",
        columns(5, &rotor_columns(&Rotor::rigid(1.0))).join(","),
        columns(5, &rotor_columns(&jeffcott)).join(",")
    )
}

fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Independent => "independent",
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

fn type_name(t: Type) -> String {
    match t {
        Type::Float => "Real / Float64".into(),
        Type::Int => "Integer / Int32".into(),
        Type::Enum(e) => format!("Enumeration {}: {}", e.name, e.allowed()),
        Type::Str => "String".into(),
    }
}

fn fmu_variables() -> String {
    let text = std::fs::read_to_string(format!("{ROOT}/examples/five-pad-lbp.json")).unwrap();
    let mut out = String::new();
    for coupling in [Coupling::Journal, Coupling::Bearing] {
        let fmi3 = table(&setup_for(&text, coupling, Version::Fmi3).unwrap());
        let fmi2 = table(&setup_for(&text, coupling, Version::Fmi2).unwrap());
        out.push_str(&format!(
            "`--coupling {}` ({} variables in FMI 3, {} in FMI 2):\n\n\
             | FMI 3 name | FMI 2 name | causality | type | unit (display) | start | min | max | description |\n\
             |---|---|---|---|---|---|---|---|---|\n",
            coupling.name(),
            fmi3.len(),
            fmi2.len()
        ));
        for v in &fmi3 {
            let twos: Vec<&Variable> = fmi2.iter().filter(|w| w.field == v.field).collect();
            let fmi2_name = match twos.as_slice() {
                [] => "(FMI 3 only)".to_string(),
                [one] => format!("`{}`", one.name),
                [first, .., last] => format!("`{}` … `{}`", first.name, last.name),
            };
            let name = if v.count > 1 { format!("`{}[{}]`", v.name, v.count) } else { format!("`{}`", v.name) };
            let unit = match (v.unit, v.display_unit) {
                (Some(u), Some(d)) => format!("{u} ({d})"),
                (Some(u), None) => u.to_string(),
                _ => String::new(),
            };
            let opt = |x: Option<f64>| x.map_or(String::new(), num);
            out.push_str(&format!(
                "| {name} | {fmi2_name} | {} | {} | {} | {} | {} | {} | {} |\n",
                causality(v.causality),
                cell(&type_name(v.ty)),
                cell(&unit),
                opt(v.start),
                opt(v.min),
                opt(v.max),
                cell(&v.description)
            ));
        }
        out.push('\n');
    }
    out
}

/// The parameters of a Python signature as a call reads them: annotations dropped, defaults
/// kept, `self` and `cls` left out.
fn python_parameters(params: &str) -> String {
    let mut parts = Vec::new();
    let (mut depth, mut start) = (0i32, 0usize);
    let bytes: Vec<char> = params.chars().collect();
    let mut push = |p: String| {
        let p = p.trim().to_string();
        // `self`, `cls` and private parameters (a leading underscore) are not the caller's.
        if p.is_empty() || p == "self" || p == "cls" || p.starts_with('_') {
            return;
        }
        let (head, default) = match p.split_once('=') {
            Some((h, d)) => (h.trim().to_string(), Some(d.trim().to_string())),
            None => (p.clone(), None),
        };
        let name = head.split(':').next().unwrap_or("").trim().to_string();
        parts.push(match default {
            Some(d) => format!("{name}={d}"),
            None => name,
        });
    };
    for (i, c) in bytes.iter().enumerate() {
        match c {
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth -= 1,
            ',' if depth == 0 => {
                push(bytes[start..i].iter().collect());
                start = i + 1;
            }
            _ => {}
        }
    }
    push(bytes[start..].iter().collect());
    if parts.last().is_some_and(|p| p == "*") {
        parts.pop();
    }
    parts.join(", ")
}

/// The first sentence of a docstring's first paragraph.
fn first_sentence(lines: &[&str]) -> String {
    let mut text = String::new();
    for l in lines {
        let l = l.trim().trim_start_matches("r\"\"\"").trim_start_matches("\"\"\"");
        let (l, last) = match l.find("\"\"\"") {
            Some(k) => (&l[..k], true),
            None => (l, false),
        };
        if l.is_empty() && !text.is_empty() {
            break;
        }
        if !text.is_empty() {
            text.push(' ');
        }
        text.push_str(l.trim());
        if last {
            break;
        }
    }
    let text = text.replace("``", "`");
    match text.find(". ") {
        Some(k) => text[..=k].to_string(),
        None => text,
    }
}

/// The Python package's public names, read from its source (`python/tiltpad/*.py`): every
/// public function, class, method and property with its parameters and the first sentence of
/// its docstring.
fn python_api() -> String {
    let mut out = String::from("| call | what it is |\n|---|---|\n");
    for (module, prefix) in [("core", "tiltpad."), ("ensemble", "tiltpad.ensemble."), ("ross", "tiltpad.ross.")] {
        let path = format!("{ROOT}/python/tiltpad/{module}.py");
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let lines: Vec<&str> = text.lines().collect();
        let mut class: Option<String> = None;
        let mut i = 0;
        while i < lines.len() {
            let line = lines[i];
            let indent = line.len() - line.trim_start().len();
            let t = line.trim_start();
            if indent == 0 && !t.is_empty() && !t.starts_with('#') && !t.starts_with('@') && !t.starts_with(')') {
                class = None;
            }
            let (is_def, is_class) = (t.starts_with("def "), t.starts_with("class "));
            let member = indent == 4 && class.is_some();
            if !(is_def || is_class) || !(indent == 0 || member) || (is_class && indent != 0) {
                i += 1;
                continue;
            }
            let name: String =
                t[if is_def { 4 } else { 6 }..].chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
            // The signature, over as many lines as its parentheses take.
            let mut sig = String::new();
            let mut j = i;
            loop {
                sig.push_str(lines[j].trim());
                sig.push(' ');
                let open = sig.matches('(').count();
                if open == 0 || open <= sig.matches(')').count() || j + 1 >= lines.len() {
                    break;
                }
                j += 1;
            }
            let decorator = if i > 0 { lines[i - 1].trim() } else { "" };
            let doc_start = j + 1;
            let doc: Vec<&str> = if lines
                .get(doc_start)
                .is_some_and(|l| l.trim_start().starts_with("\"\"\"") || l.trim_start().starts_with("r\"\"\""))
            {
                lines[doc_start..].iter().take(12).copied().collect()
            } else {
                Vec::new()
            };
            let params = sig.find('(').and_then(|a| sig.rfind(')').map(|b| (a, b)));
            let args = |s: &str| params.map_or(String::new(), |(a, b)| python_parameters(&s[a + 1..b]));
            let about = cell(&first_sentence(&doc));
            if is_class {
                if !name.starts_with('_') {
                    class = Some(name.clone());
                    out.push_str(&format!("| `{prefix}{name}` | {about} |\n"));
                } else {
                    class = Some(String::new());
                }
            } else if let Some(c) = class.as_ref().filter(|c| member && !c.is_empty()) {
                if name == "__init__" {
                    let about = if about.is_empty() { format!("makes a `{c}`") } else { about };
                    out.push_str(&format!("| `{prefix}{c}({})` | {about} |\n", args(&sig)));
                } else if !name.starts_with('_') {
                    let call = if decorator == "@property" {
                        format!("{c}.{name}")
                    } else {
                        format!("{c}.{name}({})", args(&sig))
                    };
                    out.push_str(&format!("| `{call}` | {about} |\n"));
                }
            } else if indent == 0 && !name.starts_with('_') {
                out.push_str(&format!("| `{prefix}{name}({})` | {about} |\n", args(&sig)));
            }
            i = j + 1;
        }
    }
    out
}

/// Replace (bless) or compare the block `name` of `doc`; returns a complaint when it is stale.
fn check(doc: &str, name: &str, generated: &str) -> Option<String> {
    let path = format!("{ROOT}/{doc}");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let begin_tag = format!("<!-- BEGIN generated: {name} ");
    let end_tag = format!("<!-- END generated: {name} -->");
    let begin = text.find(&begin_tag).unwrap_or_else(|| panic!("{doc}: no marker `{begin_tag}...-->`"));
    let body = begin + text[begin..].find("-->\n").unwrap_or_else(|| panic!("{doc}: unterminated marker")) + 4;
    let end = body + text[body..].find(&end_tag).unwrap_or_else(|| panic!("{doc}: no marker `{end_tag}`"));
    if &text[body..end] == generated {
        return None;
    }
    if std::env::var("TILTPAD_BLESS").is_ok_and(|v| v == "1") {
        let new = format!("{}{generated}{}", &text[..body], &text[end..]);
        std::fs::write(&path, new).unwrap();
        return None;
    }
    Some(format!("{doc}: the generated table `{name}` is out of date; regenerate it with `{BLESS}`"))
}

#[test]
fn generated_tables_in_the_docs_are_current() {
    let blocks = [
        ("docs/reference.md", "json-fields", json_fields()),
        ("docs/guide.md", "json-fields", json_fields()),
        ("docs/reference.md", "csv-columns", csv_columns()),
        ("docs/reference.md", "fmu-variables", fmu_variables()),
        ("docs/reference.md", "python-api", python_api()),
    ];
    let stale: Vec<String> = blocks.iter().filter_map(|(doc, name, text)| check(doc, name, text)).collect();
    assert!(stale.is_empty(), "{}", stale.join("\n"));
}
