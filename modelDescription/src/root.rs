//! What the root element `<fmiModelDescription>` of both versions shares: the attributes that
//! describe the model ([`ModelAttributes`]) and the children, declared once by
//! `root_element!` for each version's `ModelDescription`.

/// The attributes of `<fmiModelDescription>` that FMI 2.0 and FMI 3.0 share, with the same
/// names and meanings: everything but `fmiVersion`, the fingerprint (`guid`,
/// `instantiationToken`) and FMI 2.0's `numberOfEventIndicators`. Each version's
/// `ModelDescription` has these as fields of its own (so they are written in XSD order);
/// `ModelDescription::from` starts a description from them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ModelAttributes {
    /// `modelName`.
    pub model_name: String,
    /// `description`.
    pub description: Option<String>,
    /// `author`.
    pub author: Option<String>,
    /// `version`.
    pub version: Option<String>,
    /// `copyright`.
    pub copyright: Option<String>,
    /// `license`.
    pub license: Option<String>,
    /// `generationTool`.
    pub generation_tool: Option<String>,
    /// `generationDateAndTime`, an `xs:dateTime`, kept as text.
    pub generation_date_and_time: Option<String>,
    /// `variableNamingConvention`: `"flat"` (the XSD default) or `"structured"`.
    pub variable_naming_convention: Option<String>,
}

/// Declares a version's root element `ModelDescription`: `fmiVersion`, `modelName`, the
/// version's fingerprint attribute, the [`ModelAttributes`] in XSD order, the version's own
/// attributes, then the children in XSD order (the same element names in both versions, each
/// of the invoking module's types). Serde writes fields in declaration order, which is what
/// keeps the output valid. Also writes `Default` (every field empty, `fmiVersion` the
/// version's) and `From<ModelAttributes>`.
macro_rules! root_element {
    (
        $(#[$meta:meta])*
        fmi_version: $fmi_version:literal,
        $(#[$token_meta:meta])* $token:ident,
        own attributes { $($(#[$own_meta:meta])* $own:ident: $own_ty:ty,)* }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        #[serde(rename = "fmiModelDescription")]
        pub struct ModelDescription {
            #[doc = concat!("`\"", $fmi_version, "\"` for the descriptions written here.")]
            #[serde(rename = "@fmiVersion")]
            pub fmi_version: String,
            #[serde(rename = "@modelName")]
            pub model_name: String,
            $(#[$token_meta])*
            pub $token: String,
            #[serde(rename = "@description", default, skip_serializing_if = "Option::is_none")]
            pub description: Option<String>,
            #[serde(rename = "@author", default, skip_serializing_if = "Option::is_none")]
            pub author: Option<String>,
            #[serde(rename = "@version", default, skip_serializing_if = "Option::is_none")]
            pub version: Option<String>,
            #[serde(rename = "@copyright", default, skip_serializing_if = "Option::is_none")]
            pub copyright: Option<String>,
            #[serde(rename = "@license", default, skip_serializing_if = "Option::is_none")]
            pub license: Option<String>,
            #[serde(rename = "@generationTool", default, skip_serializing_if = "Option::is_none")]
            pub generation_tool: Option<String>,
            /// An `xs:dateTime`, kept as text.
            #[serde(
                rename = "@generationDateAndTime",
                default,
                skip_serializing_if = "Option::is_none"
            )]
            pub generation_date_and_time: Option<String>,
            /// `"flat"` (the XSD default) or `"structured"`.
            #[serde(
                rename = "@variableNamingConvention",
                default,
                skip_serializing_if = "Option::is_none"
            )]
            pub variable_naming_convention: Option<String>,
            $($(#[$own_meta])* pub $own: $own_ty,)*
            /// Before `<CoSimulation>`, as the XSD orders the interface types.
            #[serde(rename = "ModelExchange", default, skip_serializing_if = "Option::is_none")]
            pub model_exchange: Option<ModelExchange>,
            #[serde(rename = "CoSimulation", default, skip_serializing_if = "Option::is_none")]
            pub co_simulation: Option<CoSimulation>,
            /// The same `<Unit>` elements in both versions.
            #[serde(rename = "UnitDefinitions", default, skip_serializing_if = "Option::is_none")]
            pub unit_definitions: Option<UnitDefinitions>,
            #[serde(rename = "TypeDefinitions", default, skip_serializing_if = "Option::is_none")]
            pub type_definitions: Option<TypeDefinitions>,
            /// The same `<Category>` elements in both versions.
            #[serde(rename = "LogCategories", default, skip_serializing_if = "Option::is_none")]
            pub log_categories: Option<LogCategories>,
            /// The same attributes in both versions.
            #[serde(
                rename = "DefaultExperiment",
                default,
                skip_serializing_if = "Option::is_none"
            )]
            pub default_experiment: Option<DefaultExperiment>,
            #[serde(rename = "ModelVariables", default)]
            pub model_variables: ModelVariables,
            #[serde(rename = "ModelStructure", default)]
            pub model_structure: ModelStructure,
        }

        impl From<$crate::ModelAttributes> for ModelDescription {
            /// A description of this version with these attributes, everything else empty,
            /// to be completed with `..ModelDescription::from(attributes)`.
            fn from(attributes: $crate::ModelAttributes) -> Self {
                let $crate::ModelAttributes {
                    model_name,
                    description,
                    author,
                    version,
                    copyright,
                    license,
                    generation_tool,
                    generation_date_and_time,
                    variable_naming_convention,
                } = attributes;
                ModelDescription {
                    fmi_version: $fmi_version.to_owned(),
                    model_name,
                    $token: String::new(),
                    description,
                    author,
                    version,
                    copyright,
                    license,
                    generation_tool,
                    generation_date_and_time,
                    variable_naming_convention,
                    $($own: Default::default(),)*
                    model_exchange: None,
                    co_simulation: None,
                    unit_definitions: None,
                    type_definitions: None,
                    log_categories: None,
                    default_experiment: None,
                    model_variables: ModelVariables::default(),
                    model_structure: ModelStructure::default(),
                }
            }
        }

        impl Default for ModelDescription {
            /// An empty description of this version: `fmi_version` is the version's,
            /// everything else empty, so callers can write `..Default::default()`.
            fn default() -> Self {
                Self::from($crate::ModelAttributes::default())
            }
        }
    };
}
