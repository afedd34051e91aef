//! `DualArm.ssp`: the closed loop as an SSP 1.0 archive (System Structure and Parameterization),
//! `SystemStructure.ssd` plus both FMUs under `resources/`, so that tools reading SSP get the
//! wired system in one file. The connections come from the two variable tables: every plant
//! output the controller has an input for, and every controller output the plant has an input
//! for, by name.

use fmu_core::{Model, Variable};
use model_description::Causality;

/// Component names in the system.
pub const PLANT: &str = "plant";
/// See [`PLANT`].
pub const CONTROLLER: &str = "controller";

/// Outputs exposed as connectors besides the wired ones, so an SSP master records them.
const PLANT_EXTRA: &[&str] = &[
    "tip1.x", "tip1.y", "tip2.x", "tip2.y", "load.x", "load.y", "F1", "F2",
];
const CONTROLLER_EXTRA: &[&str] = &[
    "e[1]", "e[2]", "e[3]", "e[4]", "ise_e[1]", "ise_e[2]", "ise_e[3]", "ise_e[4]", "ise_u[1]", "ise_u[2]",
    "ise_u[3]", "ise_u[4]",
];

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn find<'a, M>(vars: &'a [Variable<M>], name: &str) -> Option<&'a Variable<M>> {
    vars.iter().find(|v| v.name == name)
}

/// (from component, from variable, to component, to variable) for every matching
/// output/input pair between `A` and `B`, in `A`'s table order.
fn links<A: Model, B: Model>(
    a: &'static str,
    b: &'static str,
) -> Vec<(&'static str, String, &'static str, String)> {
    let inputs = B::variables();
    A::variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .filter(|v| {
            find(inputs, &v.name)
                .is_some_and(|i| i.causality == Causality::Input && i.type_name() == v.type_name())
        })
        .map(|v| (a, v.name.clone(), b, v.name.clone()))
        .collect()
}

fn connector<M>(v: &Variable<M>) -> String {
    let kind = if v.causality == Causality::Input {
        "input"
    } else {
        "output"
    };
    let ty = match v.type_name() {
        "Real" => "<ssc:Real/>",
        "Boolean" => "<ssc:Boolean/>",
        _ => "<ssc:Integer/>",
    };
    format!(
        "        <ssd:Connector name=\"{}\" kind=\"{kind}\">{ty}</ssd:Connector>\n",
        escape(&v.name)
    )
}

/// The connectors of one component: its wired variables and `extra`, in table order.
fn connectors<M: Model>(wired: &[String], extra: &[&str]) -> Result<String, String> {
    for name in extra {
        if find(M::variables(), name).is_none() {
            return Err(format!("{} has no variable {name}", M::INFO.model_identifier));
        }
    }
    Ok(M::variables()
        .iter()
        .filter(|v| wired.contains(&v.name) || extra.contains(&v.name.as_str()))
        .map(connector)
        .collect())
}

/// `SystemStructure.ssd` for plant `P` and controller `C`, whose FMUs are at
/// `resources/<modelIdentifier>.fmu` in the archive.
pub fn system_structure<P: Model, C: Model>() -> Result<String, String> {
    let to_plant = links::<C, P>(CONTROLLER, PLANT);
    let to_controller = links::<P, C>(PLANT, CONTROLLER);
    let plant_wired: Vec<String> = to_plant
        .iter()
        .map(|l| l.3.clone())
        .chain(to_controller.iter().map(|l| l.1.clone()))
        .collect();
    let controller_wired: Vec<String> = to_plant
        .iter()
        .map(|l| l.1.clone())
        .chain(to_controller.iter().map(|l| l.3.clone()))
        .collect();
    let component = |name: &str, id: &str, connectors: String| {
        format!(
            "      <ssd:Component name=\"{name}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{id}.fmu\">\n\
             \x20       <ssd:Connectors>\n{connectors}        </ssd:Connectors>\n      </ssd:Component>\n"
        )
    };
    let mut connections = String::new();
    for (from, out, to, inp) in to_controller.iter().chain(&to_plant) {
        connections.push_str(&format!(
            "      <ssd:Connection startElement=\"{from}\" startConnector=\"{}\" endElement=\"{to}\" endConnector=\"{}\"/>\n",
            escape(out),
            escape(inp)
        ));
    }
    Ok(format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
<ssd:SystemStructureDescription xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" \
xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" version=\"1.0\" name=\"DualArm\">\n\
  <ssd:System name=\"DualArmLoadTransport\" description=\"The {p} plant and the {c} controller in a closed loop: \
theta and omega to the controller, u and grasp to the plant\">\n\
    <ssd:Elements>\n{plant}{controller}    </ssd:Elements>\n\
    <ssd:Connections>\n{connections}    </ssd:Connections>\n\
  </ssd:System>\n\
  <ssd:DefaultExperiment startTime=\"{start}\" stopTime=\"{stop}\"/>\n\
</ssd:SystemStructureDescription>\n",
        p = P::INFO.model_identifier,
        c = C::INFO.model_identifier,
        plant = component(PLANT, P::INFO.model_identifier, connectors::<P>(&plant_wired, PLANT_EXTRA)?),
        controller =
            component(CONTROLLER, C::INFO.model_identifier, connectors::<C>(&controller_wired, CONTROLLER_EXTRA)?),
        start = P::INFO.start_time,
        stop = P::INFO.stop_time,
    ))
}
