//! The FMI 3.0 modelDescription.xml and documentation of a model, from its variable table.

use fmi2::Model;

/// The modelDescription.xml of `M` as FMI 3.0 Co-Simulation.
pub fn model_description_xml<M: Model>() -> Result<String, String> {
    Err(format!(
        "{}: FMI 3.0 description not written yet",
        M::INFO.model_identifier
    ))
}

/// `documentation/index.html` of the FMI 3.0 FMU of `M`.
pub fn documentation_html<M: Model>() -> String {
    String::new()
}

/// The `instantiationToken` of `M`'s FMI 3.0 modelDescription.
pub fn instantiation_token<M: Model>() -> String {
    String::new()
}
