//! `cleft`: the command-line door to the cleft solver.
//!
//! Each subcommand lives in its own file under `cmd/`. Exit codes: 0 success, 1 a run that failed
//! (did not converge, I/O), 2 bad input (a file or a field that is wrong, named in the message),
//! 141 when the reader of stdout went away before the results were printed (`stdout.rs`).
//!
//! Every numeric option is declared with `allow_hyphen_values`, so a negative value (also in
//! exponent form, `-1e-3`, which clap's `allow_negative_numbers` does not recognise) reaches the
//! option's parser or check, whose message names the option, instead of clap's "unexpected
//! argument '-1'".

mod cmd;
mod error;
mod progress;
mod stdout;

use clap::{Parser, Subcommand};

/// Will this lobed balloon deploy, or can it stay clefted?
#[derive(Parser, Debug)]
#[command(name = "cleft", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Evaluate a material law at one state (for checking and for tables).
    #[command(subcommand)]
    Materials(cmd::materials::MaterialsCommand),
    /// Closed-form geometry and clefting criteria of a design file.
    Design(cmd::design::DesignArgs),
    /// Symmetric inflation of a design (half-lobe sector or full hull).
    Inflate(cmd::inflate::InflateArgs),
    /// The constraint-shift clefting test: does the design stay clefted (CF6 > 0.8) or deploy?
    CleftTest(cmd::cleft_test::CleftTestArgs),
    /// What a run file holds: frames, final energies, intersections of the last frame.
    Inspect(cmd::inspect::InspectArgs),
    /// Write the frames of a run file as a VTU series (.vtu + .pvd) for ParaView.
    ExportVtk(cmd::inspect::ExportVtkArgs),
    /// The membrane shear benchmark (isotropic Wong–Pellegrino or SF420), explicit or quasi-static.
    Shear(cmd::shear::ShearArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Materials(c) => cmd::materials::run(c),
        Command::Design(a) => cmd::design::run(a),
        Command::Inflate(a) => cmd::inflate::run(a),
        Command::CleftTest(a) => cmd::cleft_test::run(a),
        Command::Inspect(a) => cmd::inspect::run_inspect(a),
        Command::ExportVtk(a) => cmd::inspect::run_export_vtk(a),
        Command::Shear(a) => cmd::shear::run(a),
    };
    if let Err(err) = result {
        eprintln!("error: {err:#}");
        std::process::exit(error::exit_code(&err));
    }
}
