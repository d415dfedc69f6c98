//! `gangway-codegen`: regenerate `generated/`, check it, or print the generator's statistics.
//!
//! ```text
//! cargo run -p gangway-codegen -- stats      # operation counts per generated function
//! cargo run -p gangway-codegen -- generate   # write generated/ (what `cargo build` does)
//! cargo run -p gangway-codegen -- check      # fail when generated/ is stale
//! ```
//!
//! `--root DIR` runs on another project tree (its `models/` and `generated/`); `--help` says
//! the rest. The arguments are read before anything is generated, so a mistyped command fails
//! at once, with status 2 as clap's usage errors do.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// What `--help` prints.
const HELP: &str = "\
gangway-codegen: the generator of generated/ from models/*.toml

Derives each model's equations of motion (models/*.toml: bodies, coordinates, energies) and
emits them as Rust into generated/, one file per model plus mod.rs. `cargo build` runs the same
generation from build.rs; this command is for looking at it and for checking it.

Usage: gangway-codegen [COMMAND] [--root DIR]

Commands:
  stats      print the operation counts per generated function, as the README's Markdown table
             (the default); nothing is written
  generate   write generated/, touching only the files whose contents change; prints how many
             changed and which
  check      exit 1, naming the stale files, when generated/ differs from what the models give;
             nothing is written

Options:
  --root DIR     run on another project tree (its models/ and generated/); the default is the
                 tree this binary was built from
  -h, --help     print this help
  -V, --version  print the version

Examples:
  cargo run -p gangway-codegen -- stats
  cargo run -p gangway-codegen -- check || cargo run -p gangway-codegen -- generate
  gangway-codegen --root ../other-checkout check

Exit status: 0 on success, 1 when generation fails or `check` finds generated/ stale, 2 for a
command line it cannot parse.
";

/// The command line: a command and the project tree.
struct Arguments {
    command: String,
    root: Option<PathBuf>,
}

/// What the command line asks for: arguments to run with, or the text to print and the exit
/// status (help, version, a usage error).
fn parse(arguments: &[String]) -> Result<Arguments, (String, u8)> {
    let usage = |message: String| (format!("error: {message}\n\nUsage: gangway-codegen [stats|generate|check] [--root DIR]\nFor more, try `gangway-codegen --help`.\n"), 2);
    let (mut command, mut root) = (None, None);
    let mut rest = arguments.iter();
    while let Some(argument) = rest.next() {
        match argument.as_str() {
            "-h" | "--help" | "help" => return Err((HELP.to_owned(), 0)),
            "-V" | "--version" => return Err((format!("gangway-codegen {}\n", env!("CARGO_PKG_VERSION")), 0)),
            "--root" => match rest.next() {
                Some(dir) => root = Some(PathBuf::from(dir)),
                None => return Err(usage("--root needs a directory".to_owned())),
            },
            other if other.starts_with("--root=") => root = Some(PathBuf::from(&other["--root=".len()..])),
            "stats" | "generate" | "check" if command.is_none() => command = Some(argument.clone()),
            other if other.starts_with('-') => return Err(usage(format!("unknown option `{other}`"))),
            other => return Err(usage(format!("unknown command `{other}`: use stats, generate or check"))),
        }
    }
    Ok(Arguments { command: command.unwrap_or_else(|| "stats".to_owned()), root })
}

fn main() -> ExitCode {
    let arguments: Vec<String> = std::env::args().skip(1).collect();
    let Arguments { command, root } = match parse(&arguments) {
        Ok(arguments) => arguments,
        Err((text, 0)) => {
            print!("{text}");
            return ExitCode::SUCCESS;
        }
        Err((text, status)) => {
            eprint!("{text}");
            return ExitCode::from(status);
        }
    };
    let root = root.unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(".."));
    let root = root.canonicalize().unwrap_or(root);
    let started = Instant::now();
    let modules = match gangway_codegen::generate_all(&root, &root.join("models")) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let elapsed = started.elapsed();
    let files = gangway_codegen::generated_files(&modules);
    let outcome = match command.as_str() {
        "generate" => gangway_codegen::write_if_changed(&root.join("generated"), &files).map(|changed| {
            println!("{} file(s) changed: {}", changed.len(), changed.join(", "));
        }).map_err(|e| e.to_string()),
        "check" => gangway_codegen::check_fresh(&root.join("generated"), &files).map_err(|e| e.to_string()),
        _ => {
            print_statistics(&modules, elapsed.as_secs_f64());
            Ok(())
        }
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The operation counts of every generated function, as the README's Markdown table.
fn print_statistics(modules: &[gangway_codegen::GeneratedModule], seconds: f64) {
    println!("Generated {} modules in {seconds:.3} s.\n", modules.len());
    println!("| module | function | adds | muls | divs | calls | total | expanded | ratio |");
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|");
    for m in modules {
        for f in &m.statistics {
            let (e, x) = (f.emitted, f.expanded);
            let ratio = x.total() as f64 / e.total().max(1) as f64;
            println!("| {} | {} | {} | {} | {} | {} | {} | {} | {ratio:.1}× |", m.module, f.name, e.adds, e.muls, e.divs, e.calls, e.total(), x.total());
        }
        let p = m.per_parameter_set;
        println!("| {} | *per parameter set* | {} | {} | {} | {} | {} | | |", m.module, p.adds, p.muls, p.divs, p.calls, p.total());
    }
}
