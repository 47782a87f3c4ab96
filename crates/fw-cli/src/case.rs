//! `fw case`: print an embedded case as TOML.

use clap::Args;
use fw_core::Error;
use fw_core::case::DUKE_TOML;

/// `fw case [NAME]`.
#[derive(Args)]
pub struct CaseCmd {
    /// Name of the embedded case.
    #[arg(default_value = "duke")]
    name: String,
}

impl CaseCmd {
    pub fn run(self) -> Result<(), Error> {
        if self.name != "duke" {
            return Err(Error::input(
                "case",
                format!("unknown embedded case {:?} (known: duke)", self.name),
            ));
        }
        print!("{DUKE_TOML}");
        Ok(())
    }
}
