//! modelDescription.xml (FMI 2.0 and 3.0) and documentation/index.html, generated from the
//! variable table. ModelVariables and ModelStructure ([`variables_xml`]) are made from what a
//! model exposes through [`FmuModel`] alone (its table, dependencies and states), the same the
//! getters and setters use; the header, types, units and the documentation's text are the
//! bearing's.

use std::fmt::Write;

use crate::logger::LOG_CATEGORIES;
use crate::model::Model;
use crate::model_interface::{FmuModel, StateRole, Variable};
use crate::variables::{Causality, Coupling, INTEGRATOR_TYPE, MODEL_TYPE, Setup, Type, UNITS, Version};

/// The modelIdentifier: the binary is `binaries/<platform>/tiltpad.so`.
pub const MODEL_IDENTIFIER: &str = "tiltpad";
/// DefaultExperiment: 0.1 s in steps of 0.1 ms (the CLI's default output interval).
pub const DEFAULT_STOP: f64 = 0.1;
pub const DEFAULT_STEP: f64 = 1e-4;

pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn num(v: f64) -> String {
    format!("{v:?}")
}

fn model_name(setup: &Setup, bearing_name: &str) -> String {
    format!("tiltpad {} FMU: {bearing_name}", setup.coupling.name())
}

fn description_text(setup: &Setup) -> &'static str {
    match setup.coupling {
        Coupling::Journal => {
            "Tilting-pad journal bearing with its journal: the FMU integrates a rigid journal mass on the nonlinear bearing (Reynolds equation of every pad solved at every evaluation) and the pad tilts"
        }
        Coupling::Bearing => {
            "Tilting-pad journal bearing element: the host gives the journal position and velocity, the FMU integrates the pad tilts and returns the film force"
        }
    }
}

fn units_xml(out: &mut String) {
    out.push_str("  <UnitDefinitions>\n");
    for (name, exps, displays) in UNITS {
        let _ = write!(out, "    <Unit name=\"{}\">\n      <BaseUnit", escape(name));
        for (k, label) in ["kg", "m", "s", "rad"].iter().enumerate() {
            if exps[k] != 0 {
                let _ = write!(out, " {label}=\"{}\"", exps[k]);
            }
        }
        out.push_str("/>\n");
        for (d, f) in displays.iter() {
            let _ = writeln!(out, "      <DisplayUnit name=\"{}\" factor=\"{}\"/>", escape(d), num(*f));
        }
        out.push_str("    </Unit>\n");
    }
    out.push_str("  </UnitDefinitions>\n");
}

/// The Enumeration types of `model` and `integrator`.
fn types_xml(out: &mut String, version: Version) {
    out.push_str("  <TypeDefinitions>\n");
    for e in [&MODEL_TYPE, &INTEGRATOR_TYPE] {
        let items = |out: &mut String, indent: &str| {
            for (v, n, d) in e.items {
                let _ =
                    writeln!(out, "{indent}<Item name=\"{}\" value=\"{v}\" description=\"{}\"/>", escape(n), escape(d));
            }
        };
        match version {
            Version::Fmi2 => {
                let _ = writeln!(out, "    <SimpleType name=\"{}\">\n      <Enumeration>", e.name);
                items(out, "        ");
                out.push_str("      </Enumeration>\n    </SimpleType>\n");
            }
            Version::Fmi3 => {
                let _ = writeln!(out, "    <EnumerationType name=\"{}\">", e.name);
                items(out, "      ");
                out.push_str("    </EnumerationType>\n");
            }
        }
    }
    out.push_str("  </TypeDefinitions>\n");
}

fn categories_xml(out: &mut String) {
    out.push_str("  <LogCategories>\n");
    for (n, d) in LOG_CATEGORIES {
        let _ = writeln!(out, "    <Category name=\"{n}\" description=\"{}\"/>", escape(d));
    }
    out.push_str("  </LogCategories>\n");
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

/// causality, variability and initial attributes.
fn kind_attributes<F>(v: &Variable<F>) -> String {
    let (var, init) = match v.causality {
        Causality::Independent => ("continuous", None),
        Causality::Parameter => ("fixed", Some("exact")),
        Causality::Input => (if v.ty == Type::Float { "continuous" } else { "discrete" }, None),
        Causality::Output | Causality::Local => ("continuous", Some("calculated")),
    };
    let mut s = format!("causality=\"{}\" variability=\"{var}\"", causality(v.causality));
    if let Some(i) = init {
        let _ = write!(s, " initial=\"{i}\"");
    }
    s
}

fn type_attributes<F>(v: &Variable<F>) -> String {
    let mut s = String::new();
    let integer = matches!(v.ty, Type::Int | Type::Enum(_));
    let text = |x: f64| if integer { format!("{}", x as i64) } else { num(x) };
    if let Type::Enum(e) = v.ty {
        let _ = write!(s, " declaredType=\"{}\"", e.name);
    }
    if let Some(x) = v.start {
        let _ = write!(s, " start=\"{}\"", text(x));
    }
    if let Some(u) = v.unit {
        let _ = write!(s, " unit=\"{u}\"");
    }
    if let Some(d) = v.display_unit {
        let _ = write!(s, " displayUnit=\"{d}\"");
    }
    // Enumeration bounds are its items.
    if !matches!(v.ty, Type::Enum(_)) {
        if let Some(m) = v.min {
            let _ = write!(s, " min=\"{}\"", text(m));
        }
        if let Some(m) = v.max {
            let _ = write!(s, " max=\"{}\"", text(m));
        }
    }
    s
}

/// XML type element names (FMI 2, FMI 3).
fn type_names(t: Type) -> (&'static str, &'static str) {
    match t {
        Type::Float => ("Real", "Float64"),
        Type::Int => ("Integer", "Int32"),
        Type::Enum(_) => ("Enumeration", "Enumeration"),
        Type::Str => ("String", "String"),
    }
}

/// The state a derivative (of state-vector entries `entries`) belongs to, as its `derivative`
/// attribute names it: the 1-based index of its ScalarVariable (FMI 2), its value reference
/// (FMI 3).
fn state_reference<M: FmuModel>(model: &M, version: Version, vars: &[Variable<M::Field>], entries: &[usize]) -> usize {
    let i = vars
        .iter()
        .position(|w| model.state_entries(w).is_some_and(|(r, e)| r == StateRole::State && e == entries))
        .expect("every state is a variable of the table");
    match version {
        Version::Fmi2 => i + 1,
        Version::Fmi3 => vars[i].vr as usize,
    }
}

/// The generated modelDescription.xml of the bearing model `model` (at its start values).
pub fn model_description(model: &Model, guid: &str, bearing_name: &str) -> String {
    let setup = &model.setup;
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let tool = format!("tiltpad {}", env!("CARGO_PKG_VERSION"));
    let name = escape(&model_name(setup, bearing_name));
    let desc = escape(description_text(setup));
    match setup.version {
        Version::Fmi2 => {
            let _ = writeln!(
                out,
                "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{name}\" guid=\"{guid}\" description=\"{desc}\" generationTool=\"{tool}\" variableNamingConvention=\"flat\" numberOfEventIndicators=\"{}\">",
                usize::from(setup.model_exchange)
            );
            if setup.model_exchange {
                let _ = writeln!(
                    out,
                    "  <ModelExchange modelIdentifier=\"{MODEL_IDENTIFIER}\" needsExecutionTool=\"false\" completedIntegratorStepNotNeeded=\"true\" canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"true\"/>"
                );
            }
            let _ = writeln!(
                out,
                "  <CoSimulation modelIdentifier=\"{MODEL_IDENTIFIER}\" needsExecutionTool=\"false\" canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"true\" maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\" canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"true\"/>"
            );
        }
        Version::Fmi3 => {
            let _ = writeln!(
                out,
                "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"{name}\" instantiationToken=\"{guid}\" description=\"{desc}\" generationTool=\"{tool}\" variableNamingConvention=\"flat\">"
            );
            if setup.model_exchange {
                let _ = writeln!(
                    out,
                    "  <ModelExchange modelIdentifier=\"{MODEL_IDENTIFIER}\" needsExecutionTool=\"false\" canBeInstantiatedOnlyOncePerProcess=\"false\" canGetAndSetFMUState=\"true\" canSerializeFMUState=\"true\" providesDirectionalDerivatives=\"true\" providesAdjointDerivatives=\"false\" providesPerElementDependencies=\"false\" needsCompletedIntegratorStep=\"false\" providesEvaluateDiscreteStates=\"false\"/>"
                );
            }
            let _ = writeln!(
                out,
                "  <CoSimulation modelIdentifier=\"{MODEL_IDENTIFIER}\" needsExecutionTool=\"false\" canBeInstantiatedOnlyOncePerProcess=\"false\" canGetAndSetFMUState=\"true\" canSerializeFMUState=\"true\" providesDirectionalDerivatives=\"true\" providesAdjointDerivatives=\"false\" providesPerElementDependencies=\"false\" canHandleVariableCommunicationStepSize=\"true\" maxOutputDerivativeOrder=\"0\" providesIntermediateUpdate=\"false\" mightReturnEarlyFromDoStep=\"false\" canReturnEarlyAfterIntermediateUpdate=\"false\" hasEventMode=\"false\" providesEvaluateDiscreteStates=\"false\"/>"
            );
        }
    }
    units_xml(&mut out);
    types_xml(&mut out, setup.version);
    categories_xml(&mut out);
    let _ = writeln!(
        out,
        "  <DefaultExperiment startTime=\"0.0\" stopTime=\"{}\" stepSize=\"{}\"/>",
        num(DEFAULT_STOP),
        num(DEFAULT_STEP)
    );
    variables_xml(model, setup.version, &mut out);
    out.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    out
}

/// ModelVariables and ModelStructure (without its closing tag) of `model`: its variable table,
/// the states its derivatives belong to, the inputs its outputs depend on, its event
/// indicators.
pub fn variables_xml<M: FmuModel>(model: &M, version: Version, out: &mut String) {
    let vars = model.variables();
    out.push_str("  <ModelVariables>\n");
    for v in &vars {
        let kind = kind_attributes(v);
        let d = escape(&v.description);
        let mut t = type_attributes(v);
        if let Some((StateRole::Derivative, entries)) = model.state_entries(v) {
            let _ = write!(t, " derivative=\"{}\"", state_reference(model, version, &vars, &entries));
        }
        match version {
            Version::Fmi2 if v.ty == Type::Str => {
                let _ = writeln!(
                    out,
                    "    <ScalarVariable name=\"{}\" valueReference=\"{}\" {kind} description=\"{d}\">\n      <String start=\"\"/>\n    </ScalarVariable>",
                    escape(&v.name),
                    v.vr
                );
            }
            Version::Fmi3 if v.ty == Type::Str => {
                let _ = writeln!(
                    out,
                    "    <String name=\"{}\" valueReference=\"{}\" {kind} description=\"{d}\">\n      <Start value=\"\"/>\n    </String>",
                    escape(&v.name),
                    v.vr
                );
            }
            Version::Fmi2 => {
                let ty = type_names(v.ty).0;
                let _ = writeln!(
                    out,
                    "    <ScalarVariable name=\"{}\" valueReference=\"{}\" {kind} description=\"{d}\">\n      <{ty}{t}/>\n    </ScalarVariable>",
                    escape(&v.name),
                    v.vr
                );
            }
            Version::Fmi3 => {
                let ty = type_names(v.ty).1;
                let head = format!(
                    "    <{ty} name=\"{}\" valueReference=\"{}\" {kind} description=\"{d}\"{t}",
                    escape(&v.name),
                    v.vr
                );
                if v.array {
                    let _ = writeln!(out, "{head}>\n      <Dimension start=\"{}\"/>\n    </{ty}>", v.count);
                } else {
                    let _ = writeln!(out, "{head}/>");
                }
            }
        }
    }
    out.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    let outputs: Vec<(usize, &Variable<M::Field>)> =
        vars.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output).collect();
    // In the order of the host's state vector (the table's).
    let derivatives: Vec<(usize, &Variable<M::Field>)> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| matches!(model.state_entries(v), Some((StateRole::Derivative, _))))
        .collect();
    let deps_of = |v: &Variable<M::Field>| -> Vec<String> {
        let d = model.dependencies(v.field);
        vars.iter()
            .enumerate()
            .filter(|(_, w)| w.causality == Causality::Input && d.contains(&w.field))
            .map(|(i, w)| if version == Version::Fmi2 { (i + 1).to_string() } else { w.vr.to_string() })
            .collect()
    };
    let indicators = model.event_indicator_names();
    match version {
        Version::Fmi2 => {
            out.push_str("    <Outputs>\n");
            for (i, v) in &outputs {
                let d = deps_of(v);
                let kinds = vec!["dependent"; d.len()].join(" ");
                let _ = writeln!(
                    out,
                    "      <Unknown index=\"{}\" dependencies=\"{}\" dependenciesKind=\"{kinds}\"/>",
                    i + 1,
                    d.join(" ")
                );
            }
            out.push_str("    </Outputs>\n");
            if !derivatives.is_empty() {
                out.push_str("    <Derivatives>\n");
                for (i, _) in &derivatives {
                    let _ = writeln!(out, "      <Unknown index=\"{}\"/>", i + 1);
                }
                out.push_str("    </Derivatives>\n");
            }
            out.push_str("    <InitialUnknowns>\n");
            for (i, _) in outputs.iter().chain(&derivatives) {
                let _ = writeln!(out, "      <Unknown index=\"{}\"/>", i + 1);
            }
            out.push_str("    </InitialUnknowns>\n");
        }
        Version::Fmi3 => {
            for (_, v) in &outputs {
                let d = deps_of(v);
                let kinds = vec!["dependent"; d.len()].join(" ");
                let _ = writeln!(
                    out,
                    "    <Output valueReference=\"{}\" dependencies=\"{}\" dependenciesKind=\"{kinds}\"/>",
                    v.vr,
                    d.join(" ")
                );
            }
            for (_, v) in &derivatives {
                let _ = writeln!(out, "    <ContinuousStateDerivative valueReference=\"{}\"/>", v.vr);
            }
            for (_, v) in outputs.iter().chain(&derivatives) {
                let _ = writeln!(out, "    <InitialUnknown valueReference=\"{}\"/>", v.vr);
            }
            for v in vars.iter().filter(|v| indicators.contains(&v.name)) {
                let _ = writeln!(out, "    <EventIndicator valueReference=\"{}\"/>", v.vr);
            }
        }
    }
}

/// documentation/index.html: the variables and the assumptions a user must know.
pub fn documentation(model: &Model, guid: &str, bearing_name: &str) -> String {
    let setup = &model.setup;
    let vars = model.variables();
    let mut h = String::new();
    let title = escape(&model_name(setup, bearing_name));
    let version = if setup.version == Version::Fmi2 { "2.0" } else { "3.0" };
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{title}</title>\
         <style>body{{font-family:sans-serif;max-width:60em;margin:2em auto}}td,th{{border-bottom:1px solid #ccc;padding:2px 6px;text-align:left}}</style></head><body>\n\
         <h1>{title}</h1>\n<p>FMI {version} co-simulation{}, {} pads, GUID {guid}. Generated by tiltpad {}.</p>\n<p>{}.</p>\n",
        if setup.model_exchange { " and Model Exchange" } else { "" },
        setup.pads,
        env!("CARGO_PKG_VERSION"),
        escape(description_text(setup))
    );
    h.push_str("<h2>Variables</h2>\n<table><tr><th>name</th><th>vr</th><th>causality</th><th>unit</th><th>start</th><th>description</th></tr>\n");
    for v in &vars {
        let start = v.start.map_or(String::new(), num);
        let dims = if v.count > 1 { format!("[{}]", v.count) } else { String::new() };
        let _ = writeln!(
            h,
            "<tr><td>{}{dims}</td><td>{}</td><td>{}</td><td>{}</td><td>{start}</td><td>{}</td></tr>",
            escape(&v.name),
            v.vr,
            causality(v.causality),
            v.unit.unwrap_or("1"),
            escape(&v.description)
        );
    }
    h.push_str("</table>\n<h2>Assumptions</h2>\n<ul>\n");
    let mut items = vec![
        "Units are SI (REP 103 style frame: x, y in the bearing's frame, angles in radians); display units (rpm, um, kN, MPa) are for the host's display only.".to_string(),
        "Inputs are held constant over a communication step; FMI 2 hosts may give the speed's first derivative (fmi2SetRealInputDerivatives, canInterpolateInputs = true), and the speed then ramps over the step; for the bearing coupling also the journal velocity's (the journal's acceleration: it then moves on x + v t + a t^2/2). The shaft speed is integrated into the rotor angle (output rotor_angle), which places the unbalance.".into(),
        "Inside a step the integrator chosen by the integrator parameter advances the model: ROS34PW2 (default; linearly implicit Rosenbrock-W, order 3, Jacobian from the pad film matrices and reused over steps; its internal steps are not cut by the communication points while the inputs hold, and the state at a communication point is its dense output) or Dormand-Prince 5(4) (explicit, lands exactly on each communication point). Any communication step size is accepted.".into(),
        "At initialisation the journal and pads start from the static equilibrium under static_load at the speed set before ExitInitializationMode (a speed set in initialization mode re-solves it).".into(),
        "Massless pads are constraints (moment = 0, pivot force = spring force) solved at every evaluation; pad tilts are states.".into(),
        format!(
            "Inputs are checked as a whole before any is applied; a refused call changes nothing. The speed may be 0 to {:.1} rad/s ({:.0} rpm, a journal surface speed of 200 m/s); forces up to {:.4e} N in magnitude (50 MPa on L·D). Reverse rotation (a negative speed) is refused: a bearing is defined for its direction of rotation (leading edges, pivot offsets); model it as the mirrored bearing (pad angles negated, pivot offset 1 - offset, y read as -y).",
            setup.max_speed,
            setup.max_speed * 30.0 / std::f64::consts::PI,
            setup.max_force
        ),
        "Bounds: the min and max of each variable are exactly what the setters and a deserialised state are checked against (one table): a value on a bound is accepted, one past it refused. Every value of a set call is checked, also a variable given twice. A bearing FMU's journal position that the film cannot carry is refused where it is set, and the instance stays readable.".into(),
        "Call order: FMI 3 getters work in Instantiated (the start values; outputs from the equilibrium of the start values); GetFMUstate from Instantiated on (FMI 2 also in the error state: the state of the phase the failed call left unchanged); fmi2SetRealInputDerivatives in Instantiated; empty requests (nvr = 0) follow the same state machine as any other. A doStep integrates exactly its communicationStepSize, whatever the start time.".into(),
        "Work bound: one doStep spends at most max_step_evaluations evaluations of the bearing (default 50000, seconds of one core) and at most max_step_seconds of wall-clock time (default 10 s; checked before every internal step, so a step ends within about one internal step of it). Past either the step returns Discard at the end of its last accepted internal step (lastSuccessfulTime), with terminate = false; the instance stays readable (getters, GetFMUstate): restore a state saved before the step (GetFMUstate/SetFMUstate) and retry with a shorter step, or terminate. The wall-clock budget makes where a step stops depend on the machine's speed; the evaluation budget does not.".into(),
        "When the minimum film falls below min_film_fraction of the clearance, or the solution diverges, the step returns Discard, the FMU asks to terminate (FMI 2: fmi2Terminated; FMI 3: terminateSimulation) and keeps its last good state (lastSuccessfulTime).".into(),
        "Errors: a call that returns Error (an invalid argument or value, a call out of order, an internal failure) leaves the instance in the error state, as FMI 2.0.4 section 2.1.3 and FMI 3.0 section 2.2.3 specify: then only getters (for diagnosis), SetFMUstate to a state saved before, Reset and FreeInstance are allowed (FMI 2 also GetFMUstate, FMI 2.0.4 section 4.2.4). SetFMUstate is also allowed after Reset and after Terminate, and restores the state machine's position saved with the state (as the FMI Reference FMUs do). Outputs are never returned as NaN: a value that is not finite is an Error.".into(),
        "FMU state get/set/serialise captures everything that shapes the future (states, integrator memory, inputs, parameters, the host's tolerance, start and stop time, time): a rollback reproduces the run bit for bit. A deserialised state is checked value by value (the same checks as the setters) before it is accepted. The rerun_target string is not part of the state.".into(),
        "Directional derivatives: the film force with respect to journal position and velocity is the core's linearisation (pad film matrices with the massless pad constraints condensed); other direct dependencies (on the speed) by central differences; the state is restored exactly afterwards.".into(),
        "KC and synchronous models: min_film_thickness is computed from their own displacements (journal, pad tilts and pivot deflections; the synchronous model's pads at the equilibrium tilts of the current speed). They have no pressure field: max_pressure is the largest pressure of the static equilibrium at the current speed.".into(),
        "The bearing file used is resources/bearing.json; the parameters viscosity and pivot_stiffness (where present) override it.".into(),
        "Outputs read after inputs were set, without a step in between, are evaluated for the new inputs (the film force depends directly on the speed and, in a bearing FMU, on the journal); this is also answered in FMI 3 step mode.".into(),
    ];
    if setup.coupling == Coupling::Bearing {
        items.push("Bearing FMU: within a step the journal moves on at the velocity given at its start (first-order hold); the journal inputs start at the static equilibrium of the file's operating point.".into());
    } else {
        items.push("Journal FMU: the journal is a rigid mass (journal_mass) carrying the static load, the external force, the unbalance and the cross-coupled stiffness.".into());
    }
    if setup.model_exchange {
        items.push("Model Exchange: the states are rotor_angle, journal_x, journal_y, journal_vx, journal_vy, every pad's tilt and every pad's pivot deflection, in this order; their derivatives are the der(...) variables. A state the model does not have (a rigid pivot's deflection, the synchronous model's pads) is held: derivative 0, a value set for it not taken. The massless pads' rates are solved from their balances at every evaluation (from a zero warm start, so the derivatives depend on time and state alone). Directional derivatives of der(...) with respect to the states come from the system Jacobian (approximate where a pad unloads). The event indicator film_limit_margin falls through 0 at the film limit; NewDiscreteStates / UpdateDiscreteStates then ends the simulation (terminateSimulation) and the instance refuses to continue. CompletedIntegratorStep is not needed.".into());
    }
    for i in items {
        let _ = writeln!(h, "<li>{}</li>", escape(&i));
    }
    h.push_str("</ul>\n</body></html>\n");
    h
}
