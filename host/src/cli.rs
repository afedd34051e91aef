//! The command line of the host's programs: `PROGRAM FMU [--OPTION N]... [--FLAG]...`, with
//! options that take a word (`--out FILE`, `--interface cs|me`) taken out first.

/// Which interface of an FMU a program runs (`--interface cs`, the default, or `me`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    /// Co-Simulation.
    CoSimulation,
    /// Model Exchange.
    ModelExchange,
}

/// Takes `name VALUE` out of `args`: the value, or None when `name` is absent.
pub fn take_option(args: &mut Vec<String>, name: &str, usage: &str) -> Result<Option<String>, String> {
    match args.iter().position(|a| a == name) {
        Some(i) if i + 1 < args.len() => {
            let value = args.remove(i + 1);
            args.remove(i);
            Ok(Some(value))
        }
        Some(_) => Err(format!("{name} needs a value; {usage}")),
        None => Ok(None),
    }
}

/// Takes `--interface cs|me` out of `args` (Co-Simulation when absent).
pub fn take_interface(args: &mut Vec<String>, usage: &str) -> Result<Interface, String> {
    match take_option(args, "--interface", usage)?.as_deref() {
        None | Some("cs") => Ok(Interface::CoSimulation),
        Some("me") => Ok(Interface::ModelExchange),
        Some(other) => Err(format!("--interface is cs or me, not {other:?}; {usage}")),
    }
}

/// Parses `args` (without the program's name) as one FMU path, the numeric options in `numbers`
/// (each with its default, replaced by the value given) and the flags in `flags` (set when
/// given); with `positive`, a number must be above 0. Returns the FMU path, or the message to
/// print: `usage` itself for `-h`.
pub fn parse(
    args: impl IntoIterator<Item = String>,
    usage: &str,
    numbers: &mut [(&str, usize)],
    flags: &mut [(&str, bool)],
    positive: bool,
) -> Result<String, String> {
    let mut fmu = None;
    let mut it = args.into_iter();
    while let Some(a) = it.next() {
        if let Some((name, value)) = numbers.iter_mut().find(|(name, _)| *name == a) {
            let what = if positive { "a positive number" } else { "a number" };
            *value = it
                .next()
                .and_then(|v| v.parse::<usize>().ok())
                .filter(|&n| !positive || n > 0)
                .ok_or_else(|| format!("{name} needs {what}; {usage}"))?;
        } else if let Some((_, set)) = flags.iter_mut().find(|(name, _)| *name == a) {
            *set = true;
        } else if a == "-h" || a == "--help" {
            return Err(usage.into());
        } else if fmu.is_none() && !a.starts_with('-') {
            fmu = Some(a);
        } else {
            return Err(format!("unexpected argument {a:?}; {usage}"));
        }
    }
    fmu.ok_or_else(|| usage.into())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(args: &[&str], positive: bool) -> Result<(String, usize, bool), String> {
        let mut numbers = [("--count", 7)];
        let mut flags = [("--again", false)];
        let fmu = parse(
            args.iter().map(|a| a.to_string()),
            "usage",
            &mut numbers,
            &mut flags,
            positive,
        )?;
        Ok((fmu, numbers[0].1, flags[0].1))
    }

    #[test]
    fn options_flags_and_the_fmu_in_any_order() {
        assert_eq!(run(&["a.fmu"], false), Ok(("a.fmu".into(), 7, false)));
        assert_eq!(
            run(&["--count", "0", "--again", "a.fmu"], false),
            Ok(("a.fmu".into(), 0, true))
        );
    }

    #[test]
    fn word_options_are_taken_out() {
        let mut args: Vec<String> = ["a.fmu", "--interface", "me", "--out", "f"]
            .iter()
            .map(|a| a.to_string())
            .collect();
        assert_eq!(take_interface(&mut args, "u"), Ok(Interface::ModelExchange));
        assert_eq!(take_option(&mut args, "--out", "u"), Ok(Some("f".into())));
        assert_eq!(args, ["a.fmu"]);
        assert_eq!(take_interface(&mut args, "u"), Ok(Interface::CoSimulation));
        let mut bad = vec!["--interface".to_string(), "xx".to_string()];
        assert_eq!(
            take_interface(&mut bad, "u"),
            Err("--interface is cs or me, not \"xx\"; u".into())
        );
        let mut bare = vec!["--out".to_string()];
        assert_eq!(
            take_option(&mut bare, "--out", "u"),
            Err("--out needs a value; u".into())
        );
    }

    #[test]
    fn wrong_command_lines_say_why() {
        assert_eq!(run(&[], false), Err("usage".into()));
        assert_eq!(run(&["-h"], false), Err("usage".into()));
        assert_eq!(
            run(&["a.fmu", "--count", "x"], false),
            Err("--count needs a number; usage".into())
        );
        assert_eq!(
            run(&["a.fmu", "--count", "0"], true),
            Err("--count needs a positive number; usage".into())
        );
        assert_eq!(
            run(&["a.fmu", "b.fmu"], false),
            Err("unexpected argument \"b.fmu\"; usage".into())
        );
    }
}
