//! The controller's variable table: measured inputs, torques and diagnostics, gains, nominal model, plan.

use std::f64::consts::{FRAC_PI_2, PI};

use fmu_core::units::{M, N2_M2_S, N_M, N_M_PER_RAD, PER_S, RAD, RAD2_S, RAD_PER_S, RAD_PER_S2, S};
use fmu_core::{field, Field, Table, Variable, VariableTable};
use planar_arm::variables::link_parameters;

use crate::laws::{Law, CONTROL_LAW};
use crate::Controller;

pub(crate) static VARIABLES: VariableTable<Controller> = VariableTable::new(variables);

fn variables() -> Vec<Variable<Controller>> {
    let mut t = Table::<Controller>::new();
    t.real_inputs(
        "theta",
        "Measured angle of joint {j} (wire from the plant's theta; the start values are the paper's \
         initial angles)",
        Some(&RAD),
        [0.0, FRAC_PI_2, PI, -FRAC_PI_2],
        field!(|m, i| m.input.theta[i]),
    );
    t.real_inputs(
        "omega",
        "Measured angular velocity of joint {j} (wire from the plant's omega)",
        Some(&RAD_PER_S),
        [0.0; 4],
        field!(|m, i| m.input.omega[i]),
    );

    t.real_outputs(
        "u",
        4,
        "Control torque of joint {j} (wire to the plant's u), Eqs. (36), (37), (39)",
        Some(&N_M),
        |m, i| m.s.u[i],
    )
    .depends_on_inputs();
    // At initialization the reference is unwrapped next to the measured angles.
    t.real_outputs(
        "theta_ref",
        4,
        "Reference angle of joint {j}, from the inverse kinematics of the nominal arm",
        Some(&RAD),
        |m, i| m.s.theta_ref[i],
    )
    .depends_on_inputs();
    t.real_outputs(
        "omega_ref",
        4,
        "Reference angular velocity of joint {j}, J^-1 xd",
        Some(&RAD_PER_S),
        |m, i| m.s.omega_ref[i],
    );
    t.real_outputs(
        "e",
        4,
        "Tracking error theta_ref - theta of joint {j}",
        Some(&RAD),
        |m, i| m.s.e[i],
    )
    .depends_on_inputs();
    t.real_outputs(
        "sigma",
        4,
        "Sliding variable lambda e + edot of joint {j}, Eq. (22)",
        Some(&RAD_PER_S),
        |m, i| m.s.sigma[i],
    )
    .depends_on_inputs();
    t.boolean_output(
        "grasp",
        "True from t_grasp on (transport phase): wire to the plant's grasp input",
        |m, _| m.s.grasp,
    );
    t.real_output(
        "load_ref.x",
        "Load centre reference, x, Eq. (44)",
        Some(&M),
        |m, _| m.s.load_ref[0],
    );
    t.real_output(
        "load_ref.y",
        "Load centre reference, y, Eq. (45)",
        Some(&M),
        |m, _| m.s.load_ref[1],
    );
    t.real_outputs(
        "ise_e",
        4,
        "ISE of the tracking error of joint {j}, sum of e^2 h over the steps (Table 1)",
        Some(&RAD2_S),
        |m, i| m.s.ise_e[i],
    );
    t.real_outputs(
        "ise_u",
        4,
        "ISE of the torque of joint {j}, sum of u^2 h over the steps (Table 2)",
        Some(&N2_M2_S),
        |m, i| m.s.ise_u[i],
    );
    t.real_outputs(
        "alpha_ref",
        4,
        "Reference angular acceleration of joint {j}, J^-1 (xdd - J'qd)",
        Some(&RAD_PER_S2),
        |m, i| m.s.alpha_ref[i],
    );
    t.real_outputs(
        "u_eq",
        4,
        "Equivalent-control estimate uhat of joint {j}, Eq. (35) (tracks the applied torque under \
         every law)",
        Some(&N_M),
        |m, i| m.s.u_eq[i],
    );
    t.real_outputs(
        "e_max",
        4,
        "Largest |e| of joint {j} over the steps",
        Some(&RAD),
        |m, i| m.s.e_max[i],
    );
    t.real_output(
        "tip1_ref.x",
        "Tip reference of arm 1, x, Eq. (40) or load_ref.x + d1/2",
        Some(&M),
        |m, _| m.s.tips_ref[0],
    );
    t.real_output(
        "tip1_ref.y",
        "Tip reference of arm 1, y, Eq. (41) or load_ref.y",
        Some(&M),
        |m, _| m.s.tips_ref[1],
    );
    t.real_output(
        "tip2_ref.x",
        "Tip reference of arm 2, x, Eq. (42) or load_ref.x - d1/2",
        Some(&M),
        |m, _| m.s.tips_ref[2],
    );
    t.real_output(
        "tip2_ref.y",
        "Tip reference of arm 2, y, Eq. (43) or load_ref.y",
        Some(&M),
        |m, _| m.s.tips_ref[3],
    );

    t.enumeration_parameter(
        "law",
        "Control law",
        &CONTROL_LAW,
        Law::Smc as i32,
        field!(|m| m.p.law),
    )
    .tunable();
    t.real_parameters(
        "Kp",
        "PID proportional gain Kp of joint {j}, Eq. (37)",
        Some(&N_M_PER_RAD),
        [30000.0; 4],
        field!(|m, i| m.p.gains.kp[i]),
    )
    .non_negative()
    .tunable();
    t.real_parameters(
        "tau_i",
        "PID integral time tau_i of joint {j}, Eq. (37)",
        Some(&S),
        [0.1; 4],
        field!(|m, i| m.p.gains.tau_i[i]),
    )
    .positive()
    .tunable();
    t.real_parameters(
        "tau_d",
        "PID derivative time tau_d of joint {j}, Eq. (37)",
        Some(&S),
        [0.01; 4],
        field!(|m, i| m.p.gains.tau_d[i]),
    )
    .non_negative()
    .tunable();
    t.real_parameters(
        "lambda",
        "Sliding-surface slope lambda of joint {j}, Eq. (22)",
        Some(&PER_S),
        [2.0; 4],
        field!(|m, i| m.p.gains.lambda[i]),
    )
    .non_negative()
    .tunable();
    t.real_parameters(
        "Gamma",
        "Reaching gain Gamma of joint {j}, Eqs. (36), (39): the paper uses 1000 (1/s) for SMC, the \
         start value, and 70 (rad/s2) for SMC_sign, which a scenario must set",
        None,
        [1000.0; 4],
        field!(|m, i| m.p.gains.gamma[i]),
    )
    .non_negative()
    .tunable();
    t.real_parameters(
        "tau",
        "Time constant tau of the equivalent-control filter of joint {j}, Eq. (35)",
        Some(&S),
        [0.001; 4],
        field!(|m, i| m.p.gains.tau[i]),
    )
    .positive()
    .tunable();

    link_parameters(&mut t, " in the controller's nominal model");
    t.real_parameter(
        "d1",
        "Nominal load width: the tips are held at load_ref.x +/- d1/2",
        Some(&M),
        0.2,
        field!(|m| m.p.nominal.d1),
    )
    .non_negative();
    t.real_parameter(
        "d2",
        "Nominal distance between the arm bases (arm 1 at +d2/2, arm 2 at -d2/2)",
        Some(&M),
        1.0,
        field!(|m| m.p.nominal.d2),
    );

    // The plan's points: (xi, yi, xf, yf) of each path.
    let points: [(&str, &str, f64, Field<Controller, f64>); 12] = [
        (
            "tip1.xi",
            "Tip of arm 1 at the start of the approach, x",
            1.5,
            field!(|m| m.p.plan.tip1[0]),
        ),
        (
            "tip1.yi",
            "Tip of arm 1 at the start of the approach, y",
            1.0,
            field!(|m| m.p.plan.tip1[1]),
        ),
        (
            "tip1.xf",
            "Tip of arm 1 at the end of the approach, x",
            0.1,
            field!(|m| m.p.plan.tip1[2]),
        ),
        (
            "tip1.yf",
            "Tip of arm 1 at the end of the approach, y",
            1.5,
            field!(|m| m.p.plan.tip1[3]),
        ),
        (
            "tip2.xi",
            "Tip of arm 2 at the start of the approach, x",
            -1.5,
            field!(|m| m.p.plan.tip2[0]),
        ),
        (
            "tip2.yi",
            "Tip of arm 2 at the start of the approach, y",
            1.0,
            field!(|m| m.p.plan.tip2[1]),
        ),
        (
            "tip2.xf",
            "Tip of arm 2 at the end of the approach, x",
            -0.1,
            field!(|m| m.p.plan.tip2[2]),
        ),
        (
            "tip2.yf",
            "Tip of arm 2 at the end of the approach, y",
            1.5,
            field!(|m| m.p.plan.tip2[3]),
        ),
        (
            "load.xi",
            "Load centre at the start of the transport, x",
            0.0,
            field!(|m| m.p.plan.load[0]),
        ),
        (
            "load.yi",
            "Load centre at the start of the transport, y",
            1.5,
            field!(|m| m.p.plan.load[1]),
        ),
        (
            "load.xf",
            "Load centre at the end of the transport, x",
            0.5,
            field!(|m| m.p.plan.load[2]),
        ),
        (
            "load.yf",
            "Load centre at the end of the transport, y",
            1.75,
            field!(|m| m.p.plan.load[3]),
        ),
    ];
    for (name, description, start, field) in points {
        t.real_parameter(name, description, Some(&M), start, field);
    }
    t.real_parameter(
        "t_grasp",
        "End of the approach and start of the transport (grasp output true from then on)",
        Some(&S),
        2.0,
        field!(|m| m.p.plan.t_grasp),
    );
    t.real_parameter(
        "sample.period",
        "Sampling period of the laws under Model Exchange (a time event each); Co-Simulation samples at the communication points",
        Some(&S),
        facts::PAPER_STEP,
        field!(|m| m.p.sample_period),
    )
    .positive();
    t.build()
}
