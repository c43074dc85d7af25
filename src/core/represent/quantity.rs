//! What a lesson measures of one row on the loaded probe: `nrms_ROW`,
//! `negative_ROW`, `bytes_ROW`, `cost_ROW`, with ROW a row's name and `_`
//! for `-` (`nrms_sh1_geomerics`, `negative_sg12_ls`), plus
//! `nrms_sh1_geomerics_probulator`: non-linear L1 with Probulator's
//! mis-scaled constants, which is not a row but what the lesson shows
//! beside the corrected one.

use super::{FitInput, GeomericsConstants, GeomericsFit, Representation, irradiance_map, negative_share, registry};
use crate::reference::{self, IrradianceMap};

/// Which number of a row.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// nrms against the exact map (as `shlab error`).
    Nrms,
    /// Share of the sphere where a channel is < 0.
    Negative,
    /// f32 bytes per probe.
    Bytes,
    /// Counted multiply-adds per pixel.
    Cost,
}

impl Quantity {
    const ALL: [(Quantity, &'static str); 4] = [
        (Quantity::Nrms, "nrms"),
        (Quantity::Negative, "negative"),
        (Quantity::Bytes, "bytes"),
        (Quantity::Cost, "cost"),
    ];

    pub fn prefix(self) -> &'static str {
        Quantity::ALL.iter().find(|q| q.0 == self).map_or("", |q| q.1)
    }

    /// Whether it reads the exact map (nrms does; bytes and cost do not).
    pub fn reads_exact(self) -> bool {
        matches!(self, Quantity::Nrms | Quantity::Negative)
    }
}

/// The row [`Quantity`] is of: an index into [`registry`], or Probulator's
/// non-linear L1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Row {
    Registered(u8),
    ProbulatorGeomerics,
}

/// One measurable number of one row.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct RowQuantity {
    pub row: Row,
    pub quantity: Quantity,
}

const PROBULATOR: &str = "sh1-geomerics-probulator";

impl RowQuantity {
    /// An example for references: `nrms_zh3`.
    pub const EXAMPLE: RowQuantity = RowQuantity { row: Row::Registered(3), quantity: Quantity::Nrms };

    fn row_name(self) -> String {
        match self.row {
            Row::Registered(i) => registry().get(i as usize).map_or(String::new(), |r| r.name()),
            Row::ProbulatorGeomerics => PROBULATOR.into(),
        }
    }

    /// `nrms_sh1_geomerics`.
    pub fn name(self) -> String {
        format!("{}_{}", self.quantity.prefix(), self.row_name().replace('-', "_"))
    }

    /// Reads [`Self::name`]'s form; None for anything else.
    pub fn from_name(name: &str) -> Option<RowQuantity> {
        let (quantity, rest) =
            Quantity::ALL.iter().find_map(|(q, p)| Some((*q, name.strip_prefix(p)?.strip_prefix('_')?)))?;
        let row_name = rest.replace('_', "-");
        if row_name == PROBULATOR {
            return (quantity == Quantity::Nrms).then_some(RowQuantity { row: Row::ProbulatorGeomerics, quantity });
        }
        let i = registry().iter().position(|r| r.name() == row_name)?;
        Some(RowQuantity { row: Row::Registered(i as u8), quantity })
    }

    /// The number on one probe.
    pub fn measure(self, input: &FitInput) -> f64 {
        let rep: Option<Box<dyn Representation>> = match self.row {
            Row::Registered(i) => registry().into_iter().nth(i as usize),
            Row::ProbulatorGeomerics => None,
        };
        match (self.quantity, &rep) {
            (Quantity::Bytes, Some(r)) => return r.bytes().f32 as f64,
            (Quantity::Cost, Some(r)) => return r.cost_per_pixel() as f64,
            _ => {}
        }
        let exact: &IrradianceMap = input.exact;
        let fit = match rep {
            Some(r) => r.fit(input),
            None => Box::new(GeomericsFit::new(input.radiance, GeomericsConstants::Probulator)),
        };
        let map = irradiance_map(fit.as_ref(), exact.width, exact.height);
        match self.quantity {
            Quantity::Negative => negative_share(&map),
            _ => reference::error_metrics(&map, exact).nrms[3],
        }
    }
}
