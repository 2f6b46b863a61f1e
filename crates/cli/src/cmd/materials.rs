//! `cleft materials ...` (filled in by the materials work).

use clap::Subcommand;

#[derive(Subcommand, Debug)]
pub enum MaterialsCommand {}

pub fn run(c: MaterialsCommand) -> anyhow::Result<()> {
    match c {}
}
