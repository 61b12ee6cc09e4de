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
    /// Every rule's firing strength at one point, as text, JSON or a figure
    /// like MATLAB's ruleview.
    Rules(RulesArgs),
}

/// `fuzzy rules`.
#[derive(clap::Args)]
pub struct RulesArgs {
    /// Engine file (.fcl, .fis or .fll).
    pub file: PathBuf,
    /// An input value, as NAME=VALUE; give one per input.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Also draw the rule view: SVG or PNG, chosen by the extension.
    #[arg(long, short, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `fuzzy eval`.
#[derive(clap::Args)]
pub struct EvalArgs {
    /// Engine file (.fcl, .fis or .fll).
    pub file: PathBuf,
    /// An input value, as NAME=VALUE; give one per input.
    #[arg(long = "set", value_name = "NAME=VALUE", conflicts_with = "input")]
    pub set: Vec<String>,
    /// Evaluate every row of a table instead (fuzzylite's dataset export,
    /// MATLAB's evalfis on a matrix): a .csv (comma-separated, header row)
    /// or .fld (space-separated, header row) with a column per input.
    #[arg(long, value_name = "TABLE")]
    pub input: Option<PathBuf>,
    /// Where to write the evaluated table (.csv or .fld): the input columns,
    /// then one column per output. Default: CSV on stdout.
    #[arg(long, short, value_name = "TABLE", requires = "input")]
    pub out: Option<PathBuf>,
    /// Print JSON instead of text (one point).
    #[arg(long, conflicts_with = "input")]
    pub json: bool,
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
    /// Print the result as one JSON object (rows checked, the largest
    /// error per output, the worst row) instead of text.
    #[arg(long)]
    pub json: bool,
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
    /// Keep fuzzynav's extensions (`Centroid exact` in FLL, `Resolution` in
    /// FIS) so fuzzynav reads the same engine back; other programs may then
    /// refuse the file. Without it the file suits fuzzylite and MATLAB and
    /// every feature it loses is named in a warning.
    #[arg(long)]
    pub extensions: bool,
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
    /// Draw OUTPUT over inputs X and Y as a heat map (`X Y OUTPUT`), or
    /// over one input as a curve (`X OUTPUT`, for one-input engines),
    /// instead of the membership functions.
    #[arg(long, num_args = 2..=3, value_names = ["X", "Y", "OUTPUT"])]
    pub surface: Option<Vec<String>>,
    /// The figure's file; its extension chooses the format (.svg or
    /// .png). Default: the engine's name in the current folder, `NAME.svg`
    /// (`NAME-surface.svg` with --surface).
    #[arg(long, value_name = "FILE")]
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
        FuzzyCommand::Rules(args) => rules(args),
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

/// Every input's value from `--set`, in input order; all are needed.
fn point(engine: &Engine, file: &Path, set: &[String]) -> anyhow::Result<Vec<f64>> {
    let set = assignments(engine, set)?;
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
            file.display(),
            if missing.len() > 1 { "s" } else { "" },
            missing.join(", ")
        );
    }
    let mut inputs = vec![f64::NAN; engine.inputs().len()];
    for (i, v) in set {
        inputs[i] = v;
    }
    Ok(inputs)
}

fn eval(args: EvalArgs) -> anyhow::Result<()> {
    let mut engine = load(&args.file)?;
    if let Some(table) = &args.input {
        return eval_table(&mut engine, &args.file, table, args.out.as_deref());
    }
    let inputs = point(&engine, &args.file, &args.set)?;
    let mut outputs = vec![f64::NAN; engine.outputs().len()];
    engine
        .evaluate(&inputs, &mut outputs)
        .with_context(|| format!("{}: evaluation failed", args.file.display()))?;
    if args.json {
        let named =
            |names: Vec<&str>, values: &[f64]| -> serde_json::Map<String, serde_json::Value> {
                names
                    .into_iter()
                    .zip(values)
                    .map(|(n, v)| (n.to_string(), json_number(*v)))
                    .collect()
            };
        let v = serde_json::json!({
            "engine": args.file.display().to_string(),
            "inputs": named(engine.inputs().iter().map(|v| v.name.as_str()).collect(), &inputs),
            "outputs": named(engine.outputs().iter().map(|v| v.name.as_str()).collect(), &outputs),
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    for (v, value) in engine.outputs().iter().zip(&outputs) {
        println!("{} = {}", v.name, format_value(*value));
    }
    Ok(())
}

/// A number for JSON: NaN and infinities, which JSON lacks, as null.
fn json_number(v: f64) -> serde_json::Value {
    serde_json::Number::from_f64(v).map_or(serde_json::Value::Null, serde_json::Value::Number)
}

/// `fuzzy eval --input TABLE [--out TABLE]`: every row, in order (outputs
/// with `lock-previous` see the rows before, as in fuzzylite's export).
fn eval_table(
    engine: &mut Engine,
    file: &Path,
    table: &Path,
    out: Option<&Path>,
) -> anyhow::Result<()> {
    let comma = |p: &Path| match p.extension().and_then(|e| e.to_str()) {
        Some("csv") => Ok(true),
        Some("fld") => Ok(false),
        _ => bail!("{}: use a .csv or .fld table", p.display()),
    };
    let in_csv = comma(table)?;
    let out_csv = out.map(comma).transpose()?.unwrap_or(true);
    if let Some(o) = out {
        fuzzynav_figure::files::check_out_file(o, "--out")?;
    }
    let text = fuzzynav_figure::files::read_text(table, "table")?;
    let (names, rows) = read_table(&text, in_csv).map_err(|(line, column, why)| {
        anyhow::anyhow!("{}:{line}:{column}: {why}", table.display())
    })?;
    let mut columns = Vec::new();
    for v in engine.inputs() {
        let Some(c) = names.iter().position(|n| n == &v.name) else {
            bail!(
                "{}: no column for input `{}` (columns: {})",
                table.display(),
                v.name,
                names.join(", ")
            );
        };
        columns.push(c);
    }
    let sep = if out_csv { "," } else { " " };
    let mut text = String::new();
    let header: Vec<&str> = engine
        .inputs()
        .iter()
        .map(|v| v.name.as_str())
        .chain(engine.outputs().iter().map(|v| v.name.as_str()))
        .collect();
    text.push_str(&header.join(sep));
    text.push('\n');
    let mut inputs = vec![0.0; engine.inputs().len()];
    let mut outputs = vec![0.0; engine.outputs().len()];
    for row in &rows {
        for (i, &c) in columns.iter().enumerate() {
            inputs[i] = row[c];
        }
        engine
            .evaluate(&inputs, &mut outputs)
            .with_context(|| format!("{}: evaluation failed", file.display()))?;
        let cells: Vec<String> = inputs
            .iter()
            .chain(&outputs)
            .map(|v| {
                if v.is_nan() {
                    "nan".to_string()
                } else {
                    format!("{v}")
                }
            })
            .collect();
        text.push_str(&cells.join(sep));
        text.push('\n');
    }
    match out {
        Some(o) => {
            std::fs::write(o, text).with_context(|| format!("cannot write {}", o.display()))?;
            eprintln!("{} rows evaluated, written to {}", rows.len(), o.display());
        }
        None => print!("{text}"),
    }
    Ok(())
}

/// A table of numbers with a header row: comma- or space-separated, `#`
/// comments and blank lines skipped. Errors carry line and column.
#[allow(clippy::type_complexity)]
fn read_table(
    text: &str,
    comma: bool,
) -> Result<(Vec<String>, Vec<Vec<f64>>), (usize, usize, String)> {
    let split = |l: &str| -> Vec<(usize, String)> {
        if comma {
            let mut at = 0;
            l.split(',')
                .map(|c| {
                    let start = at + c.len() - c.trim_start().len();
                    at += c.len() + 1;
                    (start, c.trim().to_string())
                })
                .collect()
        } else {
            let mut out = Vec::new();
            let mut start = None;
            for (i, ch) in l.char_indices().chain([(l.len(), ' ')]) {
                match (ch.is_whitespace(), start) {
                    (false, None) => start = Some(i),
                    (true, Some(s)) => {
                        out.push((s, l[s..i].to_string()));
                        start = None;
                    }
                    _ => {}
                }
            }
            out
        }
    };
    let mut names: Option<Vec<String>> = None;
    let mut rows = Vec::new();
    for (n, line) in text.lines().enumerate() {
        if line.trim().is_empty() || line.trim_start().starts_with('#') {
            continue;
        }
        let cells = split(line);
        let Some(names) = &names else {
            names = Some(cells.into_iter().map(|(_, c)| c).collect());
            continue;
        };
        if cells.len() != names.len() {
            return Err((
                n + 1,
                1,
                format!(
                    "{} values, but the header names {} columns",
                    cells.len(),
                    names.len()
                ),
            ));
        }
        let mut row = Vec::with_capacity(cells.len());
        for (at, c) in cells {
            let v = fuzzynav_fuzzy::fll::number(&c)
                .map_err(|_| (n + 1, at + 1, format!("`{c}` is not a number")))?;
            row.push(v);
        }
        rows.push(row);
    }
    match names {
        Some(names) => Ok((names, rows)),
        None => Err((
            1,
            1,
            "the table is empty (a header row of column names is needed)".into(),
        )),
    }
}

fn rules(args: RulesArgs) -> anyhow::Result<()> {
    let mut engine = load(&args.file)?;
    if let Some(o) = &args.out {
        fuzzynav_figure::save::check_figure(o, "--out")?;
    }
    let inputs = point(&engine, &args.file, &args.set)?;
    let firings = fuzzynav_fuzzy::explain::rule_firings(&engine, &inputs)
        .map_err(|e| anyhow::anyhow!("{}: {e}", args.file.display()))?;
    let mut outputs = vec![f64::NAN; engine.outputs().len()];
    engine
        .evaluate(&inputs, &mut outputs)
        .with_context(|| format!("{}: evaluation failed", args.file.display()))?;
    if let Some(o) = &args.out {
        let svg = fuzzynav_figure::ruleview::rule_view_svg(&engine, &inputs, &firings, &outputs);
        figure::save(&svg, o)?;
    }
    if args.json {
        let v = serde_json::json!({
            "engine": args.file.display().to_string(),
            "rules": firings.iter().map(|f| serde_json::json!({
                "block": f.block, "number": f.number, "rule": f.rule,
                "strength": json_number(f.strength),
            })).collect::<Vec<_>>(),
            "outputs": engine.outputs().iter().zip(&outputs)
                .map(|(v, y)| (v.name.clone(), json_number(*y)))
                .collect::<serde_json::Map<_, _>>(),
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    for f in &firings {
        println!("{:>3} {:.4}  {}", f.number, f.strength, f.rule);
    }
    for (v, value) in engine.outputs().iter().zip(&outputs) {
        println!("{} = {}", v.name, format_value(*value));
    }
    if let Some(o) = &args.out {
        println!("rule view written to {}", o.display());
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
    let above = worst_row.is_some_and(|(e, _)| e > args.tolerance);
    if args.json {
        let named =
            |values: &[f64], names: Vec<&str>| -> serde_json::Map<String, serde_json::Value> {
                names
                    .into_iter()
                    .zip(values)
                    .map(|(n, v)| (n.to_string(), json_number(*v)))
                    .collect()
            };
        let v = serde_json::json!({
            "engine": args.engine.display().to_string(),
            "data": args.data.display().to_string(),
            "rows": rows.len(),
            "tolerance": args.tolerance,
            "within_tolerance": !above,
            "outputs": engine.outputs().iter().enumerate().map(|(o, v)| match output_columns[o] {
                None => serde_json::json!({ "name": v.name, "max_error": null, "row": null }),
                Some(_) => serde_json::json!({
                    "name": v.name,
                    "max_error": json_number(worst[o].0),
                    "row": worst[o].1 + 1
                }),
            }).collect::<Vec<_>>(),
            "worst_row": worst_row.map(|(error, r)| serde_json::json!({
                "row": r + 1,
                "error": json_number(error),
                "values": named(&rows[r], data.names.iter().map(String::as_str).collect()),
                "computed": named(&worst_outputs, engine.outputs().iter().map(|v| v.name.as_str()).collect()),
            })),
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
        if above {
            bail!(
                "largest error {:.3e} is above the tolerance {:.3e}",
                worst_row.map_or(0.0, |(e, _)| e),
                args.tolerance
            );
        }
        return Ok(());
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
    let (text, notes) = match (format, args.dialect) {
        (Format::Fcl, DialectArg::Jfuzzylogic) => {
            fcl::write_with(&engine, fcl::Dialect::JFuzzyLogic).map(|t| (t, Vec::new()))
        }
        _ if args.extensions => fuzzynav_fuzzy::save_str(&engine, format).map(|t| (t, Vec::new())),
        _ => fuzzynav_fuzzy::save_str_for_peers(&engine, format),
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
    for n in &notes {
        eprintln!("warning: {}: {n}", args.output.display());
    }
    println!("wrote {}", args.output.display());
    Ok(())
}

fn plot(args: PlotArgs) -> anyhow::Result<()> {
    let mut engine = load(&args.file)?;
    let out = match &args.out {
        Some(p) => p.clone(),
        None => {
            let stem = args.file.file_stem().unwrap_or_default().to_string_lossy();
            let suffix = if args.surface.is_some() {
                "-surface"
            } else {
                ""
            };
            PathBuf::from(format!("{stem}{suffix}.svg"))
        }
    };
    fuzzynav_figure::save::check_figure(&out, "--out")?;
    // Validate everything before drawing or writing anything.
    enum Drawn {
        Surface(fuzzy_plot::SurfacePlot),
        Curve(fuzzynav_figure::curve::CurvePlot),
    }
    let surface = match &args.surface {
        Some(names) => {
            if args.samples < 2 || args.samples > 1000 {
                bail!("--samples must be between 2 and 1000");
            }
            let held = assignments(&engine, &args.set)?;
            match &names[..] {
                [x, y, z] => Some(Drawn::Surface(fuzzy_plot::surface(
                    &mut engine,
                    x,
                    y,
                    z,
                    args.samples,
                    &held,
                )?)),
                [x, z] => Some(Drawn::Curve(fuzzynav_figure::curve::curve(
                    &mut engine,
                    x,
                    z,
                    args.samples,
                    &held,
                )?)),
                _ => bail!("--surface takes X Y OUTPUT (or X OUTPUT for a curve)"),
            }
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
    let svg = match surface {
        None => {
            let variables = fuzzy_plot::variable_plots(&engine);
            fuzzy_plot::memberships_svg(&format!("{title}: membership functions"), &variables)
        }
        Some(Drawn::Surface(s)) => fuzzy_plot::surface_svg(
            &format!("{title}: {} over {} and {}", s.z_name, s.x_name, s.y_name),
            &s,
        ),
        Some(Drawn::Curve(c)) => fuzzynav_figure::curve::curve_svg(
            &format!("{title}: {} over {}", c.z_name, c.x_name),
            &c,
        ),
    };
    figure::save(&svg, &out)?;
    let written = [out];
    for p in written {
        println!("wrote {}", p.display());
    }
    Ok(())
}
