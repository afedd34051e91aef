//! Turns the workspace's `facts.toml` into Rust constants (`$OUT_DIR/facts.rs`).

use std::path::Path;

fn main() {
    let manifest = std::env::var("CARGO_MANIFEST_DIR").unwrap_or_default();
    let path = Path::new(&manifest).join("..").join("facts.toml");
    println!("cargo::rerun-if-changed={}", path.display());
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| fail(&format!("cannot read {}: {e}", path.display())));
    let facts: toml::Table = text
        .parse()
        .unwrap_or_else(|e| fail(&format!("{} is not valid TOML: {e}", path.display())));
    let get = |section: &str, key: &str| {
        facts
            .get(section)
            .and_then(|s| s.get(key))
            .unwrap_or_else(|| fail(&format!("{}: [{section}] {key} is missing", path.display())))
    };
    let same_instant = get("time", "same_instant")
        .as_float()
        .unwrap_or_else(|| fail("facts.toml: [time] same_instant must be a float"));
    let string = |section: &str, key: &str| {
        get(section, key)
            .as_str()
            .map(str::to_owned)
            .unwrap_or_else(|| fail(&format!("facts.toml: [{section}] {key} must be a string")))
    };
    let float = |section: &str, key: &str| {
        get(section, key)
            .as_float()
            .unwrap_or_else(|| fail(&format!("facts.toml: [{section}] {key} must be a float")))
    };
    let gains = get("paper", "gains")
        .as_table()
        .unwrap_or_else(|| fail("facts.toml: [paper.gains] must be a table"));
    let mut paper_gains = String::new();
    for (law, gain) in gains {
        let name = gain.get("name").and_then(|v| v.as_str());
        let value = gain.get("value").and_then(|v| v.as_float());
        match (name, value) {
            (Some(name), Some(value)) => {
                paper_gains.push_str(&format!("    ({law:?}, {name:?}, {value:e}),\n"));
            }
            _ => fail(&format!(
                "facts.toml: [paper.gains] {law} needs a name and a float value"
            )),
        }
    }
    let targets = targets(&facts);
    let target_items: String = targets.iter().map(|(_, t)| format!("    {t},\n")).collect();
    let fmi2 = version(&facts, 2, &targets);
    let fmi3 = version(&facts, 3, &targets);
    let code = format!(
        "/// `[project] author` of facts.toml.\n\
         pub const AUTHOR: &str = {:?};\n\
         /// `[project] copyright` of facts.toml.\n\
         pub const COPYRIGHT: &str = {:?};\n\
         /// `[time] same_instant` of facts.toml.\n\
         pub const SAME_INSTANT: f64 = {same_instant:e};\n\
         /// `[paths] fmu_dir` of facts.toml.\n\
         pub const FMU_DIR: &str = {:?};\n\
         /// `[paths] fmu_dir_env` of facts.toml.\n\
         pub const FMU_DIR_ENV: &str = {:?};\n\
         /// `[paths] fmu_idle_dir` of facts.toml.\n\
         pub const FMU_IDLE_DIR: &str = {:?};\n\
         /// `[paths] fmu_idle_dir_env` of facts.toml.\n\
         pub const FMU_IDLE_DIR_ENV: &str = {:?};\n\
         /// `[paper] stop_time` of facts.toml, s.\n\
         pub const PAPER_STOP_TIME: f64 = {:e};\n\
         /// `[paper] step` of facts.toml, s.\n\
         pub const PAPER_STEP: f64 = {:e};\n\
         /// `[paper.gains]` of facts.toml: (law, gain, value).\n\
         pub const PAPER_GAINS: &[(&str, &str, f64)] = &[\n{}];\n\
         /// `[[targets]]` of facts.toml.\n\
         pub const TARGETS: &[Target] = &[\n{target_items}];\n\
         /// `[fmi.2]` of facts.toml: FMI 2.0's folder and platforms.\n\
         pub const FMI2: Fmi = {fmi2};\n\
         /// `[fmi.3]` of facts.toml: FMI 3.0's folder and platforms.\n\
         pub const FMI3: Fmi = {fmi3};\n",
        string("project", "author"),
        string("project", "copyright"),
        string("paths", "fmu_dir"),
        string("paths", "fmu_dir_env"),
        string("paths", "fmu_idle_dir"),
        string("paths", "fmu_idle_dir_env"),
        float("paper", "stop_time"),
        float("paper", "step"),
        paper_gains,
    );
    let out = Path::new(&std::env::var("OUT_DIR").unwrap_or_default()).join("facts.rs");
    std::fs::write(&out, code).unwrap_or_else(|e| fail(&format!("cannot write {}: {e}", out.display())));
}

/// `[[targets]]` as `Target` expressions, by triple, in the file's order.
fn targets(facts: &toml::Table) -> Vec<(String, String)> {
    let list = facts
        .get("targets")
        .and_then(|t| t.as_array())
        .unwrap_or_else(|| fail("facts.toml: [[targets]] is missing"));
    let mut targets: Vec<(String, String)> = Vec::new();
    for (i, target) in list.iter().enumerate() {
        let field = |key: &str| match target.get(key) {
            None => "None".to_owned(),
            Some(v) => match v.as_str() {
                Some(s) => format!("Some({s:?})"),
                None => fail(&format!("facts.toml: target {}: {key} must be a string", i + 1)),
            },
        };
        let triple = target
            .get("triple")
            .and_then(|v| v.as_str())
            .unwrap_or_else(|| fail(&format!("facts.toml: target {} needs a triple", i + 1)));
        if targets.iter().any(|(t, _)| t == triple) {
            fail(&format!("facts.toml: target {triple} is written twice"));
        }
        let code = format!(
            "Target {{ triple: {triple:?}, glibc: {}, macos: {} }}",
            field("glibc"),
            field("macos")
        );
        targets.push((triple.to_owned(), code));
    }
    targets
}

/// The table `[fmi.<major>]` as an `Fmi` expression, each platform's targets taken from
/// `targets` by their triple.
fn version(facts: &toml::Table, major: u8, targets: &[(String, String)]) -> String {
    let key = format!("fmi.{major}");
    let table = facts
        .get("fmi")
        .and_then(|f| f.get(major.to_string()))
        .unwrap_or_else(|| fail(&format!("facts.toml: [{key}] is missing")));
    let dir = table
        .get("dir")
        .and_then(|d| d.as_str())
        .unwrap_or_else(|| fail(&format!("facts.toml: [{key}] needs a string dir")));
    let list = table
        .get("platforms")
        .and_then(|p| p.as_array())
        .unwrap_or_else(|| fail(&format!("facts.toml: [{key}] needs a list of platforms")));
    let mut code = String::new();
    for (i, platform) in list.iter().enumerate() {
        let text = |name: &str| {
            platform.get(name).and_then(|v| v.as_str()).unwrap_or_else(|| {
                fail(&format!(
                    "facts.toml: [{key}] platform {} needs a string {name}",
                    i + 1
                ))
            })
        };
        let triples = platform
            .get("targets")
            .and_then(|t| t.as_array())
            .filter(|t| !t.is_empty())
            .unwrap_or_else(|| {
                fail(&format!(
                    "facts.toml: [{key}] platform {} needs a list of targets",
                    i + 1
                ))
            });
        let mut items = String::new();
        for triple in triples {
            let triple = triple.as_str().unwrap_or_else(|| {
                fail(&format!(
                    "facts.toml: [{key}] platform {}: targets are triples",
                    i + 1
                ))
            });
            let (_, target) = targets.iter().find(|(t, _)| t == triple).unwrap_or_else(|| {
                fail(&format!(
                    "facts.toml: [{key}] platform {}: {triple} is not in [[targets]]",
                    i + 1
                ))
            });
            items.push_str(&format!("{target}, "));
        }
        code.push_str(&format!(
            "        Platform {{ folder: {:?}, extension: {:?}, targets: &[{items}] }},\n",
            text("folder"),
            text("extension"),
        ));
    }
    format!("Fmi {{ major: {major}, dir: {dir:?}, platforms: &[\n{code}    ] }}")
}

fn fail(message: &str) -> ! {
    eprintln!("error: {message}");
    std::process::exit(1)
}
