//! The plant's variable table: every input, output and parameter, with its unit, start and range.

use fmu_core::units::{KG, M, M_PER_S2, M_PER_S3, N, N_M, N_M_S, RAD, RAD_PER_S, RAD_PER_S2, S};
use std::f64::consts::{FRAC_PI_2, PI};

use fmu_core::{field, Table, Variable, VariableTable};
use planar_arm::variables::link_parameters;

use crate::Plant;

pub(crate) static VARIABLES: VariableTable<Plant> = VariableTable::new(variables);

fn variables() -> Vec<Variable<Plant>> {
    let mut t = Table::<Plant>::new();
    t.real_inputs(
        "u",
        "Motor torque of joint {j}",
        Some(&N_M),
        [0.0; 4],
        field!(|m, i| m.input.u[i]),
    );
    t.boolean_input(
        "grasp",
        "True while the tips hold the load (wire from the controller's grasp output)",
        false,
        field!(|m| m.input.grasp),
    );
    t.real_inputs(
        "w_ext",
        "External disturbance torque of joint {j}, added to the generated noise",
        Some(&N_M),
        [0.0; 4],
        field!(|m, i| m.input.w_ext[i]),
    );

    // Model Exchange: each state output depends on itself, the others on the states and inputs
    // named (`continuous_dependencies`); every row without one depends on neither.
    t.real_outputs("theta", 4, "Angle of joint {j}", Some(&RAD), |m, i| m.x[i])
        .continuous_dependencies(|i| vec![format!("theta[{}]", i + 1)]);
    t.real_outputs(
        "omega",
        4,
        "Angular velocity of joint {j}",
        Some(&RAD_PER_S),
        |m, i| m.x[4 + i],
    )
    .continuous_dependencies(|i| vec![format!("omega[{}]", i + 1)]);
    let arm_1 = |_| ["theta[1]", "theta[2]"].to_vec();
    let arm_2 = |_| ["theta[3]", "theta[4]"].to_vec();
    t.real_output("tip1.x", "Tip of arm 1, x", Some(&M), |m, _| m.out.tips[0])
        .continuous_dependencies(arm_1);
    t.real_output("tip1.y", "Tip of arm 1, y", Some(&M), |m, _| m.out.tips[1])
        .continuous_dependencies(arm_1);
    t.real_output("tip2.x", "Tip of arm 2, x", Some(&M), |m, _| m.out.tips[2])
        .continuous_dependencies(arm_2);
    t.real_output("tip2.y", "Tip of arm 2, y", Some(&M), |m, _| m.out.tips[3])
        .continuous_dependencies(arm_2);
    let angles = |_| ["theta[1]", "theta[2]", "theta[3]", "theta[4]"].to_vec();
    let accelerations = |_| ["load.ax", "load.ay"].to_vec();
    // Closing the grasp in initialization mode puts the load at the tips and squeezes it; the
    // filtered acceleration, and with it Fs_y, starts at 0 and the mass follows the time either
    // way (fmi2/tests/initial_dependencies.rs checks each claim).
    t.real_output(
        "load.x",
        "Load centre, x (mean of Eq. (7)'s two estimates while grasped)",
        Some(&M),
        |m, _| m.out.load[0],
    )
    .depends_on(&["grasp"])
    .continuous_dependencies(angles);
    t.real_output(
        "load.y",
        "Load centre, y (mean of Eq. (8)'s two estimates while grasped)",
        Some(&M),
        |m, _| m.out.load[1],
    )
    .depends_on(&["grasp"])
    .continuous_dependencies(angles);
    t.real_output(
        "load.ax",
        "Filtered load acceleration along x used by the contact forces",
        Some(&M_PER_S2),
        |m, _| m.x[8],
    )
    .continuous_dependencies(|_| ["load.ax"].to_vec());
    t.real_output(
        "load.ay",
        "Filtered load acceleration along y used by the contact forces",
        Some(&M_PER_S2),
        |m, _| m.x[9],
    )
    .continuous_dependencies(|_| ["load.ay"].to_vec());
    t.real_output("load.m", "Load mass m(t)", Some(&KG), |m, _| m.out.load_m);
    t.real_output(
        "F1",
        "Squeeze force between tip 1 and the load, Eqs. (13), (15)",
        Some(&N),
        |m, _| m.out.f1,
    )
    .depends_on(&["grasp"])
    .continuous_dependencies(accelerations);
    t.real_output(
        "F2",
        "Squeeze force between tip 2 and the load, Eqs. (14), (16)",
        Some(&N),
        |m, _| m.out.f2,
    )
    .depends_on(&["grasp"])
    .continuous_dependencies(accelerations);
    t.real_output(
        "Fs_y",
        "In-plane friction force of each tip on the load, Eq. (10)",
        Some(&N),
        |m, _| m.out.fs_y,
    )
    .continuous_dependencies(|_| ["load.ay"].to_vec());
    t.real_outputs(
        "w",
        4,
        "Total disturbance torque in effect on joint {j} (generated noise plus w_ext)",
        Some(&N_M),
        |m, i| m.out.w[i],
    )
    .depends_on_element_of("w_ext")
    .continuous_dependencies(|i| vec![format!("w_ext[{}]", i + 1)]);

    link_parameters(&mut t, "");
    t.real_parameters(
        "b",
        "Viscous friction coefficient of joint {j}",
        Some(&N_M_S),
        [100.0; 4],
        field!(|m, i| m.p.friction[i]),
    )
    .non_negative();
    t.real_parameter(
        "mu",
        "Dry friction coefficient between the tips and the load",
        None,
        0.3,
        field!(|m| m.p.mu),
    )
    .positive();
    t.real_parameter("d1", "Load width", Some(&M), 0.2, field!(|m| m.p.d1))
        .non_negative();
    t.real_parameter(
        "d2",
        "Distance between the arm bases (arm 1 at +d2/2, arm 2 at -d2/2)",
        Some(&M),
        1.0,
        field!(|m| m.p.d2),
    );
    t.real_parameter(
        "g",
        "Gravity along -z (enters only through the friction grasp)",
        Some(&M_PER_S2),
        9.81,
        field!(|m| m.p.g),
    )
    .non_negative();
    t.real_parameter(
        "load.m0",
        "Load mass before the mass step",
        Some(&KG),
        1.0,
        field!(|m| m.p.load_m0),
    )
    .non_negative();
    t.real_parameter(
        "load.m1",
        "Load mass from load.t_mass on",
        Some(&KG),
        2.0,
        field!(|m| m.p.load_m1),
    )
    .non_negative();
    t.real_parameter(
        "load.t_mass",
        "Time of the load-mass step",
        Some(&S),
        2.1,
        field!(|m| m.p.load_t_mass),
    );
    t.real_parameter(
        "load.x0",
        "Load centre at rest before the grasp, x",
        Some(&M),
        0.0,
        field!(|m| m.p.load_rest0[0]),
    );
    t.real_parameter(
        "load.y0",
        "Load centre at rest before the grasp, y",
        Some(&M),
        1.5,
        field!(|m| m.p.load_rest0[1]),
    );
    t.real_parameter(
        "load.T_f",
        "Time constant of the first-order filter on the load acceleration",
        Some(&S),
        0.005,
        field!(|m| m.p.load_t_f),
    )
    .positive();
    t.real_parameter(
        "noise.sigma",
        "Standard deviation of the Gaussian disturbance torque on each joint",
        Some(&N_M),
        10.0,
        field!(|m| m.p.noise_sigma),
    )
    .non_negative();
    t.real_parameter(
        "noise.period",
        "Hold period of each disturbance sample",
        Some(&S),
        0.001,
        field!(|m| m.p.noise_period),
    )
    .positive();
    t.integer_parameter(
        "noise.seed",
        "Seed of the disturbance sequence (same seed, same sequence, whatever the step size)",
        1,
        field!(|m| m.p.noise_seed),
    );
    t.real_parameters(
        "theta0",
        "Initial angle of joint {j}",
        Some(&RAD),
        [0.0, FRAC_PI_2, PI, -FRAC_PI_2],
        field!(|m, i| m.p.theta0[i]),
    );
    t.real_parameters(
        "omega0",
        "Initial angular velocity of joint {j}",
        Some(&RAD_PER_S),
        [0.0; 4],
        field!(|m, i| m.p.omega0[i]),
    );
    t.real_parameter(
        "solver.h_max",
        "Largest internal RK4 step; steps are shortened to land on communication points and time events",
        Some(&S),
        1e-4,
        field!(|m| m.p.h_max),
    )
    .positive();
    derivatives(&mut t);
    // Model Exchange's event indicator, a local so that it is no initial unknown (FMI 3.0.2,
    // 2.4.8); appended last, so that no other variable's value reference moves.
    t.real_local(
        "contact.indicator",
        "Event indicator of the contact-force branch: load.ax while grasped (its sign selects the \
         branch of Eqs. (13)-(16)), 1 while free",
        Some(&M_PER_S2),
        |m, _| m.contact_indicator(),
    )
    .continuous_dependencies(|_| ["load.ax"].to_vec());
    t.build()
}

/// The state derivatives, appended after every other variable: Model Exchange's view of the ten
/// states, with their true dependencies between events and in initialization mode.
fn derivatives(t: &mut Table<Plant>) {
    let der = |m: &Plant, k: usize| m.state_derivative_element(k);
    fn states(name: &'static str) -> impl Iterator<Item = String> {
        (1..=4).map(move |j| format!("{name}[{j}]"))
    }
    let angles: Vec<String> = states("theta").collect();
    let rates: Vec<String> = states("omega").collect();
    t.state_derivatives(
        &[
            ("theta[1]", Some(&RAD_PER_S)),
            ("theta[2]", Some(&RAD_PER_S)),
            ("theta[3]", Some(&RAD_PER_S)),
            ("theta[4]", Some(&RAD_PER_S)),
        ],
        "Derivative of {x}",
        der,
    )
    .continuous_dependencies(|i| vec![rates[i].clone()]);
    // Arm a's accelerations: its own angles, rates, torques and disturbances, and through the
    // contact forces of Eqs. (13)-(16) the filtered load acceleration.
    let arm = |i: usize| {
        let a = i / 2;
        let mut names = Vec::new();
        for j in [2 * a + 1, 2 * a + 2] {
            names.extend(["theta", "omega", "u", "w_ext"].map(|n| format!("{n}[{j}]")));
        }
        names.extend(["load.ax".to_string(), "load.ay".to_string()]);
        names
    };
    let arm_inputs = |i: usize| {
        let a = i / 2;
        let mut names = vec!["grasp".to_string()];
        for j in [2 * a + 1, 2 * a + 2] {
            names.extend(["u", "w_ext"].map(|n| format!("{n}[{j}]")));
        }
        names
    };
    t.state_derivatives(
        &[
            ("omega[1]", Some(&RAD_PER_S2)),
            ("omega[2]", Some(&RAD_PER_S2)),
            ("omega[3]", Some(&RAD_PER_S2)),
            ("omega[4]", Some(&RAD_PER_S2)),
        ],
        "Derivative of {x}",
        der,
    )
    .continuous_dependencies(arm)
    .initial_dependencies_on(arm_inputs);
    // The filter on the mean tip acceleration: everything of both arms.
    let everything = |_| {
        let mut names: Vec<String> = angles.iter().chain(&rates).cloned().collect();
        names.extend(states("u").chain(states("w_ext")));
        names.extend(["load.ax".to_string(), "load.ay".to_string()]);
        names
    };
    let all_inputs = |_| {
        let mut names = vec!["grasp".to_string()];
        names.extend(states("u").chain(states("w_ext")));
        names
    };
    t.state_derivatives(
        &[("load.ax", Some(&M_PER_S3)), ("load.ay", Some(&M_PER_S3))],
        "Derivative of {x}",
        der,
    )
    .continuous_dependencies(everything)
    .initial_dependencies_on(all_inputs);
}
