//! SUP as a deck module (manual 5.2): the `source` and `suppression`
//! tables through `crate::sup::suppress` into `suppressed_noise`.

use anopp_core::module::{Context, Module, ModuleInfo, TableSlot};
use anopp_core::schema;
use anopp_core::table::Table;
use anopp_core::Result;

use crate::source_table::SourceRows;
use crate::sup::{suppress, Suppression};

pub struct Sup;

const INPUTS: &[TableSlot] = &[
    TableSlot::required(
        "source",
        "source_noise",
        "noise table: band_hz, theta_deg, [phi_deg,] spl_db or msp_pa2, other columns carried",
    ),
    TableSlot::required(
        "suppression",
        "suppression",
        "band_hz, theta_deg, [phi_deg,] factor or suppression_db",
    ),
];
const OUTPUTS: &[TableSlot] = &[TableSlot::required(
    "suppressed_noise",
    "suppressed_noise",
    "the source table with its levels suppressed, in the same form",
)];

impl Module for Sup {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "SUP",
            title: "General Suppression Module",
            section: "5.2",
            summary: "Multiplies every element of a source noise table by a suppression factor S(f, θ, φ) = \
             <p²>_s/<p²> (eq 1), given linear (`factor`) or in dB (`suppression_db`), interpolated in θ and \
             φ (and source time, when the suppression table has source_time_s) and matched by band; the output has the input's form (SPL in dB or mean-square pressure).",
            params: &[],
            inputs: INPUTS,
            outputs: OUTPUTS,
        }
    }
    fn check_input(&self, role: &str, t: &Table, _p: &anopp_core::Params) -> Result<()> {
        match role {
            "suppression" => Suppression::from_table(t).map(|_| ()),
            "source" => SourceRows::read(t).and_then(|_| t.real(schema::BAND_HZ).map(|_| ())),
            _ => Ok(()),
        }
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let out = suppress(ctx.input("source")?, ctx.input("suppression")?)?;
        ctx.output("suppressed_noise", out)
    }
}
