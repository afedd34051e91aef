//! `<DefaultExperiment>`: the simulation settings suggested to importers.

use serde::{Deserialize, Serialize};

use crate::values;

/// `<DefaultExperiment>`: suggested simulation settings for importers.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct DefaultExperiment {
    #[serde(
        rename = "@startTime",
        default,
        skip_serializing_if = "Option::is_none",
        with = "values::opt_f64"
    )]
    pub start_time: Option<f64>,
    #[serde(
        rename = "@stopTime",
        default,
        skip_serializing_if = "Option::is_none",
        with = "values::opt_f64"
    )]
    pub stop_time: Option<f64>,
    #[serde(
        rename = "@tolerance",
        default,
        skip_serializing_if = "Option::is_none",
        with = "values::opt_f64"
    )]
    pub tolerance: Option<f64>,
    #[serde(
        rename = "@stepSize",
        default,
        skip_serializing_if = "Option::is_none",
        with = "values::opt_f64"
    )]
    pub step_size: Option<f64>,
}
