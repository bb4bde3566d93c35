//! The machine file: a rotor of matrices on one or more tiltpad bearings (an adapter: it reads
//! the files it names; the physics is in `dynamics::rotor::matrices` and `dynamics::machine`).
//!
//! ```json
//! {
//!   "name": "compressor",
//!   "rotor": {"kind": "matrices", "file": "rotor-matrices.json",
//!             "unbalance": [{"node": 3, "magnitude": 1e-4, "phase_deg": 0}],
//!             "gravity": [9.81, 0], "loads": [{"node": 3, "force": [100, 0]}],
//!             "cross_coupling": 0, "cross_coupling_node": 3},
//!   "bearings": {"0": "five-pad-lbp.json", "6": "five-pad-lbp.json"},
//!   "operating": {"speed_rpm": 7000}
//! }
//! ```
//! Paths are relative to the machine file. A bearing file's own `operating.load` and `rotor`
//! are not used (the rotor's statics load each bearing).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::dynamics::rotor::matrices::{MatrixRotor, NodeLoad, NodeUnbalance, RotorMatrices};
use crate::error::InputError;
use crate::geometry::Bearing;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MachineConfig {
    #[serde(default)]
    pub name: Option<String>,
    pub rotor: MatricesRotorConfig,
    /// Node (as a string: JSON keys are) → bearing file.
    pub bearings: BTreeMap<String, String>,
    #[serde(default)]
    pub operating: Option<MachineOperating>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MachineOperating {
    pub speed_rpm: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MatricesKind {
    Matrices,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MatricesRotorConfig {
    pub kind: MatricesKind,
    pub file: String,
    #[serde(default)]
    pub unbalance: Vec<NodeUnbalance>,
    #[serde(default)]
    pub gravity: [f64; 2],
    #[serde(default)]
    pub loads: Vec<NodeLoad>,
    #[serde(default)]
    pub cross_coupling: f64,
    #[serde(default)]
    pub cross_coupling_node: Option<usize>,
}

/// A machine read and validated: the rotor and, per bearing node in order, its bearing file and
/// bearing.
#[derive(Debug, Clone)]
pub struct Machine {
    pub name: String,
    pub rotor: MatrixRotor,
    pub bearings: Vec<(PathBuf, Bearing)>,
    pub speed_rpm: Option<f64>,
}

/// True when the JSON text is a machine file (it has `"bearings"`), not a bearing file.
pub fn is_machine(text: &str) -> bool {
    serde_json::from_str::<serde_json::Value>(text).is_ok_and(|v| v.get("bearings").is_some())
}

fn parse<T: serde::de::DeserializeOwned>(text: &str, what: &str) -> Result<T, InputError> {
    let de = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let field = if path == "." { "(file)".to_string() } else { path };
        let full = inner.to_string();
        let msg = full.rfind(" at line ").map_or(full.clone(), |i| full[..i].to_string());
        let mut err = InputError::new(field, msg, format!("{what} (see docs/guide.md, \"Real rotors\")"));
        err.position = (inner.line() > 0).then(|| (inner.line(), inner.column()));
        err
    })
}

/// Read a machine file and the files it names; every error names the file it is in.
pub fn load_machine(path: &Path) -> Result<Machine, InputError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError::new("CONFIG", path.display(), format!("a readable file ({e})")))?;
    let file = path.display().to_string();
    let cfg: MachineConfig = parse(&text, "a machine definition").map_err(|e| e.in_file(&file))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let matrices_path = dir.join(&cfg.rotor.file);
    let matrices_text = std::fs::read_to_string(&matrices_path).map_err(|e| {
        InputError::new("rotor.file", &cfg.rotor.file, format!("a readable matrix file ({e})")).in_file(&file)
    })?;
    let matrices: RotorMatrices =
        parse(&matrices_text, "a rotor matrix file {dofs, mass, stiffness, damping, gyroscopic}")
            .map_err(|e| e.in_file(matrices_path.display()))?;
    let mut nodes = Vec::new();
    let mut bearings = Vec::new();
    for (key, bearing_file) in &cfg.bearings {
        let node: usize = key.parse().map_err(|_| {
            InputError::new(format!("bearings.{key}"), key, "a node number (the key) and a bearing file").in_file(&file)
        })?;
        nodes.push(node);
        let p = dir.join(bearing_file);
        let (_, b) = crate::config::load_file(&p)?;
        bearings.push((p, b));
    }
    // BTreeMap orders the keys as strings ("10" before "2"): order by node.
    let mut order: Vec<usize> = (0..nodes.len()).collect();
    order.sort_by_key(|&k| nodes[k]);
    let nodes: Vec<usize> = order.iter().map(|&k| nodes[k]).collect();
    let bearings = order.iter().map(|&k| bearings[k].clone()).collect();
    let r = &cfg.rotor;
    let nodes_sorted = nodes.clone();
    let rotor = MatrixRotor::new(
        &matrices,
        nodes,
        r.unbalance.clone(),
        r.gravity,
        &r.loads,
        r.cross_coupling,
        r.cross_coupling_node,
    )
    .map_err(|mut e| {
        // A bearing node is written as its key: `bearings."12"`.
        if let Some(k) = e.field.strip_prefix("bearings[").and_then(|t| t.strip_suffix(']')?.parse::<usize>().ok()) {
            e.field = format!("bearings.\"{}\"", nodes_sorted[k]);
        }
        // The matrices' own fields are the matrix file's; the rest the machine file's.
        let in_matrices = ["dofs", "mass", "stiffness", "damping", "gyroscopic"].iter().any(|f| e.field.starts_with(f));
        if in_matrices { e.in_file(matrices_path.display()) } else { e.in_file(&file) }
    })?;
    if let Some(op) = &cfg.operating
        && !(op.speed_rpm.is_finite() && op.speed_rpm > 0.0)
    {
        return Err(InputError::new("operating.speed_rpm", op.speed_rpm, "a speed > 0 rpm").in_file(&file));
    }
    let name = cfg.name.unwrap_or_else(|| file.clone());
    Ok(Machine { name, rotor, bearings, speed_rpm: cfg.operating.map(|o| o.speed_rpm) })
}

/// A rotor of matrices with its matrices inline (what the Python package's `simulate(rotor=...,
/// bearings={node: bearing, ...})` hands over): `{"matrices": {dofs, mass, stiffness, damping,
/// gyroscopic}, "bearing_node": n` (one bearing) or `"bearing_nodes": [n, ...]` (several, in
/// order), `"unbalance": [...], "gravity": [gX, gY], "loads": [...], "cross_coupling": Q,
/// "cross_coupling_node": n}`; fields named `rotor.…`.
pub fn inline_rotor(text: &str) -> Result<MatrixRotor, InputError> {
    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Inline {
        matrices: RotorMatrices,
        #[serde(default)]
        bearing_node: Option<usize>,
        #[serde(default)]
        bearing_nodes: Option<Vec<usize>>,
        #[serde(default)]
        unbalance: Vec<NodeUnbalance>,
        #[serde(default)]
        gravity: [f64; 2],
        #[serde(default)]
        loads: Vec<NodeLoad>,
        #[serde(default)]
        cross_coupling: f64,
        #[serde(default)]
        cross_coupling_node: Option<usize>,
    }
    let r: Inline = parse(text, "a rotor of matrices").map_err(|mut e| {
        e.field = format!("rotor.{}", e.field);
        e
    })?;
    let nodes = match (r.bearing_node, r.bearing_nodes) {
        (Some(n), None) => vec![n],
        (None, Some(nodes)) => nodes,
        (a, _) => {
            let given = if a.is_some() { "both" } else { "neither" };
            return Err(InputError::new(
                "rotor.bearing_node",
                format!("{given} of bearing_node and bearing_nodes"),
                "one of them",
            ));
        }
    };
    MatrixRotor::new(&r.matrices, nodes, r.unbalance, r.gravity, &r.loads, r.cross_coupling, r.cross_coupling_node)
        .map_err(|mut e| {
            if !e.field.starts_with("rotor.") {
                e.field = match e.field.strip_prefix("bearings") {
                    Some(_) => "bearings".into(),
                    None => format!("rotor.matrices.{}", e.field),
                };
            }
            e
        })
}
