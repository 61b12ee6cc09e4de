//! `fuzzynav fuzzy ...`: evaluate, check against a dataset, convert and
//! plot fuzzy engines in any of the three formats (FCL, FIS, FLL).

use anyhow::{bail, Context};
use fuzzynav_figure::fuzzy as fuzzy_plot;
use fuzzynav_figure::save as figure;
use fuzzynav_fuzzy::fld::relative_error;
use fuzzynav_fuzzy::{fcl, Engine, Format};
use std::path::{Path, PathBuf};

/// The `fuzzy` subcommands.
#[derive(clap::Subcommand)]
pub enum FuzzyCommand {
    /// Evaluate an engine at one point and print its outputs.
    Eval(EvalArgs),
    /// Evaluate every row of a FuzzyLite dataset (.fld) and compare.
    Check(CheckArgs),
    /// Convert an engine between formats (chosen by the extensions).
    Convert(ConvertArgs),
    /// Draw every variable's membership functions, and optionally a control surface.
    Plot(PlotArgs),
}

/// `fuzzy eval`.
#[derive(clap::Args)]
pub struct EvalArgs {
    /// Engine file (.fcl, .fis or .fll).
    pub file: PathBuf,
    /// An input value, as NAME=VALUE; give one per input.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
}

/// `fuzzy check`.
#[derive(clap::Args)]
pub struct CheckArgs {
    /// Engine file (.fcl, .fis or .fll).
    pub engine: PathBuf,
    /// FuzzyLite dataset: a header of variable names, then rows of numbers.
    pub data: PathBuf,
    /// Largest allowed error, relative to max(1, |reference|).
    #[arg(long, default_value_t = 1e-6)]
    pub tolerance: f64,
}

/// `fuzzy convert`.
#[derive(clap::Args)]
pub struct ConvertArgs {
    /// Engine to read (.fcl, .fis or .fll).
    pub input: PathBuf,
    /// File to write (.fcl, .fis or .fll).
    pub output: PathBuf,
    /// FCL dialect to write: fuzzylite (every engine) or jfuzzylogic.
    #[arg(long, value_enum, default_value_t = DialectArg::Fuzzylite)]
    pub dialect: DialectArg,
}

/// FCL dialects on the command line.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum DialectArg {
    /// fuzzylite's FCL (class names such as `Triangle`).
    Fuzzylite,
    /// jFuzzyLogic's FCL (`TRIAN`, `TRAPE`, ...).
    Jfuzzylogic,
}

/// `fuzzy plot`.
#[derive(clap::Args)]
pub struct PlotArgs {
    /// Engine file (.fcl, .fis or .fll).
    pub file: PathBuf,
    /// Also draw OUTPUT over inputs X and Y as a heat map.
    #[arg(long, num_args = 3, value_names = ["X", "Y", "OUTPUT"])]
    pub surface: Option<Vec<String>>,
    /// Where to write: PATH.svg and PATH.png (the surface goes to PATH-surface.*).
    /// Default: the engine file's name in the current directory.
    #[arg(long, value_name = "PATH")]
    pub out: Option<PathBuf>,
    /// Samples per axis of the surface.
    #[arg(long, default_value_t = 61)]
    pub samples: usize,
    /// Values for the inputs the surface does not vary (default: mid-range).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
}

/// Run a `fuzzy` subcommand.
pub fn run(command: FuzzyCommand) -> anyhow::Result<()> {
    match command {
        FuzzyCommand::Eval(args) => eval(args),
        FuzzyCommand::Check(args) => check(args),
        FuzzyCommand::Convert(args) => convert(args),
        FuzzyCommand::Plot(args) => plot(args),
    }
}

/// Read an engine file: format from the extension, text checked by
/// `files::read_text` (a folder or binary data is one clear error), and an
/// engine with no input or no output refused — nothing could be computed
/// or drawn from it.
fn load(path: &Path) -> anyhow::Result<Engine> {
    let Some(format) = Format::from_path(path) else {
        bail!(
            "{}: cannot tell the engine format from the extension (use .fcl, .fis or .fll)",
            path.display()
        );
    };
    let text = fuzzynav_figure::files::read_text(path, "engine")?;
    let engine = fuzzynav_fuzzy::load_str(&text, format)
        .map_err(|e| anyhow::anyhow!("{}:{e}", path.display()))?;
    for (kind, n) in [
        ("input", engine.inputs().len()),
        ("output", engine.outputs().len()),
    ] {
        if n == 0 {
            bail!(
                "{}: the engine defines no {kind} variable (is the file empty?)",
                path.display()
            );
        }
    }
    Ok(engine)
}

/// `NAME=VALUE` pairs, checked against the engine's inputs.
fn assignments(engine: &Engine, set: &[String]) -> anyhow::Result<Vec<(usize, f64)>> {
    let names: Vec<&str> = engine.inputs().iter().map(|v| v.name.as_str()).collect();
    let mut out: Vec<(usize, f64)> = Vec::new();
    for item in set {
        let Some((name, value)) = item.split_once('=') else {
            bail!("--set {item}: expected NAME=VALUE");
        };
        let name = name.trim();
        let Some(index) = engine.input_index(name) else {
            bail!(
                "--set {item}: the engine has no input `{name}` (inputs: {})",
                names.join(", ")
            );
        };
        let value: f64 = value
            .trim()
            .parse()
            .with_context(|| format!("--set {item}: `{}` is not a number", value.trim()))?;
        if !value.is_finite() {
            bail!("--set {item}: give a finite number");
        }
        if out.iter().any(|(i, _)| *i == index) {
            bail!("--set {item}: `{name}` is set twice");
        }
        out.push((index, value));
    }
    Ok(out)
}

fn eval(args: EvalArgs) -> anyhow::Result<()> {
    let mut engine = load(&args.file)?;
    let set = assignments(&engine, &args.set)?;
    let missing: Vec<&str> = engine
        .inputs()
        .iter()
        .enumerate()
        .filter(|(i, _)| !set.iter().any(|(j, _)| j == i))
        .map(|(_, v)| v.name.as_str())
        .collect();
    if !missing.is_empty() {
        bail!(
            "{}: no value for input{} {} (give --set NAME=VALUE for each)",
            args.file.display(),
            if missing.len() > 1 { "s" } else { "" },
            missing.join(", ")
        );
    }
    let mut inputs = vec![f64::NAN; engine.inputs().len()];
    for (i, v) in set {
        inputs[i] = v;
    }
    let mut outputs = vec![f64::NAN; engine.outputs().len()];
    engine
        .evaluate(&inputs, &mut outputs)
        .with_context(|| format!("{}: evaluation failed", args.file.display()))?;
    for (v, value) in engine.outputs().iter().zip(&outputs) {
        println!("{} = {}", v.name, format_value(*value));
    }
    Ok(())
}

fn format_value(v: f64) -> String {
    if v.is_nan() {
        "nan".to_string()
    } else {
        format!("{v:.9}")
    }
}

fn check(args: CheckArgs) -> anyhow::Result<()> {
    if args.tolerance.is_nan() || args.tolerance < 0.0 {
        bail!("--tolerance must be a number ≥ 0");
    }
    let mut engine = load(&args.engine)?;
    let text = fuzzynav_figure::files::read_text(&args.data, "dataset")?;
    // `file:line:column:` as every other message that points into a file.
    let data = fuzzynav_fuzzy::fld::parse(&text).map_err(|e| {
        anyhow::anyhow!(
            "{}:{}:{}: {}",
            args.data.display(),
            e.line,
            e.column,
            e.message
        )
    })?;
    let column = |name: &str| data.names.iter().position(|n| n == name);
    // Columns by name: every input must be there; outputs that are present are compared.
    let mut input_columns = Vec::new();
    for v in engine.inputs() {
        let Some(c) = column(&v.name) else {
            bail!(
                "{}: no column for input `{}` (columns: {})",
                args.data.display(),
                v.name,
                data.names.join(", ")
            );
        };
        input_columns.push(c);
    }
    let output_columns: Vec<Option<usize>> =
        engine.outputs().iter().map(|v| column(&v.name)).collect();
    if output_columns.iter().all(Option::is_none) {
        bail!(
            "{}: no column names any output of the engine",
            args.data.display()
        );
    }
    let n_out = engine.outputs().len();
    let mut worst = vec![(0.0f64, 0usize); n_out];
    let mut worst_row: Option<(f64, usize)> = None;
    let mut worst_outputs = Vec::new();
    let mut inputs = vec![0.0; engine.inputs().len()];
    let mut outputs = vec![0.0; n_out];
    let rows = &data.rows;
    for (r, row) in rows.iter().enumerate() {
        for (i, &c) in input_columns.iter().enumerate() {
            inputs[i] = row[c];
        }
        engine.evaluate(&inputs, &mut outputs)?;
        let mut row_error = 0.0f64;
        for (o, column) in output_columns.iter().enumerate() {
            let Some(c) = column else { continue };
            let error = relative_error(outputs[o], row[*c]);
            if error > worst[o].0 || (error.is_infinite() && !worst[o].0.is_infinite()) {
                worst[o] = (error, r);
            }
            row_error = row_error.max(error);
        }
        if worst_row.is_none_or(|(e, _)| row_error > e) {
            worst_row = Some((row_error, r));
            worst_outputs.clone_from(&outputs);
        }
    }
    println!(
        "{} rows of {} checked against {}",
        rows.len(),
        args.engine.display(),
        args.data.display()
    );
    println!("largest error per output (|computed - reference| / max(1, |reference|)):");
    for (o, v) in engine.outputs().iter().enumerate() {
        match output_columns[o] {
            None => println!("  {:<20} (no column)", v.name),
            Some(_) => println!(
                "  {:<20} {:.3e}  (row {})",
                v.name,
                worst[o].0,
                worst[o].1 + 1
            ),
        }
    }
    if let Some((error, r)) = worst_row {
        let row = &rows[r];
        let values: Vec<String> = data
            .names
            .iter()
            .zip(row.iter())
            .map(|(name, value)| format!("{name}={}", format_value(*value)))
            .collect();
        println!("worst row {}: {}", r + 1, values.join(" "));
        let computed: Vec<String> = engine
            .outputs()
            .iter()
            .zip(&worst_outputs)
            .map(|(v, value)| format!("{}={}", v.name, format_value(*value)))
            .collect();
        println!("  computed: {}", computed.join(" "));
        if error > args.tolerance {
            bail!(
                "largest error {error:.3e} is above the tolerance {:.3e}",
                args.tolerance
            );
        }
    }
    println!("all within tolerance {:.3e}", args.tolerance);
    Ok(())
}

fn convert(args: ConvertArgs) -> anyhow::Result<()> {
    fuzzynav_figure::files::check_out_file(&args.output, "OUTPUT")?;
    let engine = load(&args.input)?;
    let Some(format) = Format::from_path(&args.output) else {
        bail!(
            "{}: cannot tell the engine format from the extension (use .fcl, .fis or .fll)",
            args.output.display()
        );
    };
    engine
        .validate()
        .with_context(|| format!("{}: the engine is not valid", args.input.display()))?;
    // Names the target cannot hold are rewritten, and said so.
    let (engine, renamed) = fuzzynav_fuzzy::names::legal_names(&engine, format);
    for r in &renamed {
        eprintln!("warning: {r} ({format} cannot hold the name as it was)");
    }
    let text = match (format, args.dialect) {
        (Format::Fcl, DialectArg::Jfuzzylogic) => {
            fcl::write_with(&engine, fcl::Dialect::JFuzzyLogic)
        }
        _ => fuzzynav_fuzzy::save_str(&engine, format),
    }
    .map_err(|e| anyhow::anyhow!("{}: cannot write as {format}: {e}", args.output.display()))?;
    // Check the text reads back before touching the disk.
    fuzzynav_fuzzy::load_str(&text, format).map_err(|e| {
        anyhow::anyhow!(
            "{}: cannot write {} as {format}: the text would not read back ({e}); nothing was written",
            args.output.display(),
            args.input.display()
        )
    })?;
    std::fs::write(&args.output, text)
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    println!("wrote {}", args.output.display());
    Ok(())
}

fn plot(args: PlotArgs) -> anyhow::Result<()> {
    let mut engine = load(&args.file)?;
    let stem = match &args.out {
        Some(p) => match p.extension().and_then(|e| e.to_str()) {
            Some("svg" | "png") => p.with_extension(""),
            _ => p.clone(),
        },
        None => PathBuf::from(args.file.file_stem().unwrap_or_default()),
    };
    fuzzynav_figure::files::check_out_file(&stem.with_extension("svg"), "--out")?;
    // Validate everything before drawing or writing anything.
    let surface = match &args.surface {
        Some(names) => {
            let [x, y, z] = &names[..] else {
                bail!("--surface takes X Y OUTPUT");
            };
            if args.samples < 2 || args.samples > 1000 {
                bail!("--samples must be between 2 and 1000");
            }
            let held = assignments(&engine, &args.set)?;
            Some(fuzzy_plot::surface(
                &mut engine,
                x,
                y,
                z,
                args.samples,
                &held,
            )?)
        }
        None => {
            if !args.set.is_empty() {
                bail!("--set is only used with --surface");
            }
            None
        }
    };
    let title = if engine.name().is_empty() {
        args.file.display().to_string()
    } else {
        engine.name().to_string()
    };
    let variables = fuzzy_plot::variable_plots(&engine);
    let svg = fuzzy_plot::memberships_svg(&format!("{title}: membership functions"), &variables);
    let mut written = figure::save_svg_and_png(&svg, &stem)?.to_vec();
    if let Some(s) = surface {
        let svg = fuzzy_plot::surface_svg(
            &format!("{title}: {} over {} and {}", s.z_name, s.x_name, s.y_name),
            &s,
        );
        let surface_stem = PathBuf::from(format!("{}-surface", stem.display()));
        written.extend(figure::save_svg_and_png(&svg, &surface_stem)?);
    }
    for p in written {
        println!("wrote {}", p.display());
    }
    Ok(())
}
