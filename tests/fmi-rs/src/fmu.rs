//! Finding an FMU: its packaged file, its import through the `fmi` crate, and its variables'
//! value references by name and base type.

use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::schema::ScalarVariableElement;
use fmi::traits::FmiImport;

use crate::Error;

/// The path of a packaged FMU, or an error telling how to build it.
pub fn fmu_path(fmu_dir: &Path, model: &str) -> Result<PathBuf, Error> {
    let path = fmu_dir.join(format!("{model}.fmu"));
    if path.is_file() {
        Ok(path)
    } else {
        Err(Error::MissingFmu(path))
    }
}

/// Extracts an FMU and parses its model description (fmi-rs's strict `hard-xml` reader).
pub fn import(fmu_dir: &Path, model: &str) -> Result<Fmi2Import, Error> {
    let path = fmu_path(fmu_dir, model)?;
    fmi::import::from_path(&path).map_err(|source| Error::Import { path, source })
}

#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    Real,
    Integer,
    Boolean,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Real => "Real",
            Kind::Integer => "Integer or Enumeration",
            Kind::Boolean => "Boolean",
        }
    }
}

/// The value reference of the variable `name` of the base type `kind`, looked up by name in the model description fmi-rs parsed.
pub(crate) fn vr(md: &Fmi2Import, model: &'static str, name: &str, kind: Kind) -> Result<u32, Error> {
    let var = md
        .model_description()
        .model_variable_by_name(name)
        .map_err(|_| Error::UnknownVariable {
            model,
            name: name.to_owned(),
        })?;
    let found = match var.elem {
        ScalarVariableElement::Real(_) => Some(Kind::Real),
        ScalarVariableElement::Integer(_) | ScalarVariableElement::Enumeration => Some(Kind::Integer),
        ScalarVariableElement::Boolean(_) => Some(Kind::Boolean),
        ScalarVariableElement::String => None,
    };
    if found == Some(kind) {
        Ok(var.value_reference)
    } else {
        Err(Error::WrongType {
            model,
            name: name.to_owned(),
            expected: kind.name(),
        })
    }
}

pub(crate) fn vrs<'a>(
    md: &Fmi2Import,
    model: &'static str,
    names: impl IntoIterator<Item = &'a str>,
    kind: Kind,
) -> Result<Vec<u32>, Error> {
    names.into_iter().map(|n| vr(md, model, n, kind)).collect()
}
