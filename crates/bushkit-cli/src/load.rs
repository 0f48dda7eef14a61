//! Loading an assembly with `--set` changes, and finding inputs, outputs and bodies by name.

use anyhow::{Context, Result, bail};
use bushkit_assembly::{Assembly, Model};

use crate::cli::ModelArgs;

/// Loads the file, applies `--set` values (all at once, so dependent parameters follow) and
/// prints the warnings to standard error.
pub fn load(args: &ModelArgs) -> Result<Assembly> {
    let asm = load_quiet(args)?;
    for w in asm.warnings() {
        eprintln!("{w}");
    }
    Ok(asm)
}

/// [`load`] without printing warnings.
pub fn load_quiet(args: &ModelArgs) -> Result<Assembly> {
    let mut asm = Assembly::from_file(&args.file)?;
    if !args.set.is_empty() {
        let values: Vec<(&str, f64)> = args.set.iter().map(|(n, v)| (n.as_str(), *v)).collect();
        let shown: Vec<String> = args.set.iter().map(|(n, v)| format!("{n}={v}")).collect();
        asm.set_parameters(&values)
            .with_context(|| format!("--set {}", shown.join(" --set ")))?;
    }
    Ok(asm)
}

/// Where an input enters: the body moved by the base excitation.
pub fn input_body(model: &Model, name: &str) -> Result<String> {
    if let Some(i) = model.inputs.iter().find(|i| i.name == name) {
        return Ok(i.body.clone());
    }
    match model.body(name) {
        Some(b) if b.fixed => Ok(b.name.clone()),
        Some(_) => bail!(
            "input `{name}` is a free body; base excitation enters through a fixed body such as `ground`{}",
            listing("inputs of the file", model.inputs.iter().map(|i| i.name.as_str()))
        ),
        None if name == "ground" => Ok(name.to_owned()),
        None => bail!(
            "unknown input or fixed body `{name}`{}",
            listing(
                "inputs of the file",
                model.inputs.iter().map(|i| i.name.as_str()).chain(["ground"])
            )
        ),
    }
}

/// What an output measures: a body, and a point in its frame (`None`: the centre of mass).
pub struct OutputSite {
    /// Body name.
    pub body: String,
    /// Point in the body frame \[m\], when it is not the centre of mass.
    pub point: Option<[f64; 3]>,
}

/// An output of the file by name, else a free body (measured at its centre of mass).
pub fn output_site(model: &Model, name: &str) -> Result<OutputSite> {
    if let Some(o) = model.outputs.iter().find(|o| o.name == name) {
        let com = model.body(&o.body).map_or([0.0; 3], |b| b.com);
        let at_com = o.point.iter().zip(com).all(|(p, c)| (p - c).abs() <= 1e-12);
        return Ok(OutputSite {
            body: o.body.clone(),
            point: (!at_com).then_some(o.point),
        });
    }
    match model.body(name) {
        Some(b) if b.fixed => bail!("output `{name}` is a fixed body; measure on a free body"),
        Some(b) => Ok(OutputSite {
            body: b.name.clone(),
            point: None,
        }),
        None => {
            let outputs = model.outputs.iter().map(|o| o.name.as_str());
            bail!(
                "unknown output or body `{name}`{}{}",
                listing("outputs of the file", outputs),
                listing(
                    "free bodies",
                    model.bodies.iter().filter(|b| !b.fixed).map(|b| b.name.as_str())
                )
            )
        }
    }
}

/// `; NAME: a, b, c` (at most a dozen), or nothing for an empty list.
fn listing<'a>(what: &str, names: impl Iterator<Item = &'a str>) -> String {
    let names: Vec<&str> = names.collect();
    if names.is_empty() {
        return String::new();
    }
    let shown: Vec<&str> = names.iter().take(12).copied().collect();
    let more = if names.len() > shown.len() {
        format!(", … ({} in all)", names.len())
    } else {
        String::new()
    };
    format!("; {what}: {}{more}", shown.join(", "))
}
