//! The SF420 transient creep compliance as a Prony series (PHYSICS.md §4.5):
//! `ΔD(ψ) = Σ_i D_i·(1 − exp(−ψ/τ_i))`, `D_i` in MPa⁻¹, `τ_i` in s (reduced time).

use std::path::Path;

/// The bundled table `data/sf420_prony.csv`, embedded so that the law needs no file at run time.
pub const SF420_PRONY_CSV: &str = include_str!("../../../../data/sf420_prony.csv");

/// Most terms one series holds (fixed storage: evaluation never allocates).
pub const MAX_PRONY_TERMS: usize = 32;

/// Beyond `ψ/τ_i > SATURATED`, `exp(−ψ/τ_i) < 2e-22` is below f64 resolution of `1` and the term
/// is taken as its full `D_i` without calling `exp` (the SF420 table spans τ = 1e-16…6e4 s, so
/// most terms are saturated at any time of interest; this halves the cost of an evaluation).
const SATURATED: f64 = 50.0;

/// Why a Prony table could not be read.
#[derive(Debug, thiserror::Error)]
pub enum PronyError {
    /// The file could not be opened.
    #[error("{file}: cannot read the Prony table: {source}")]
    Io {
        /// File name.
        file: String,
        /// Cause.
        source: std::io::Error,
    },
    /// Malformed CSV.
    #[error("{file}: malformed CSV near record {record}: {message}")]
    Csv {
        /// File name.
        file: String,
        /// 1-based data record.
        record: usize,
        /// What the csv reader said.
        message: String,
    },
    /// A required column is missing.
    #[error("{file}: missing column `{column}` (the header must name `D_i_per_MPa` and `tau_i_s`)")]
    MissingColumn {
        /// File name.
        file: String,
        /// Column name.
        column: &'static str,
    },
    /// A value is not a positive finite number.
    #[error("{file}: record {record}, field `{column}`: `{value}` is not a positive number")]
    BadValue {
        /// File name.
        file: String,
        /// 1-based data record.
        record: usize,
        /// Column name.
        column: &'static str,
        /// The text found.
        value: String,
    },
    /// Too many or no terms.
    #[error("{file}: {count} Prony terms; between 1 and {MAX_PRONY_TERMS} are supported")]
    TermCount {
        /// File name.
        file: String,
        /// Number of data records.
        count: usize,
    },
}

/// A Prony series with at most [`MAX_PRONY_TERMS`] terms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prony {
    n: usize,
    d: [f64; MAX_PRONY_TERMS],
    tau: [f64; MAX_PRONY_TERMS],
}

impl Prony {
    /// From `(D_i, τ_i)` pairs.
    pub fn from_terms(terms: &[(f64, f64)]) -> Option<Self> {
        if terms.is_empty() || terms.len() > MAX_PRONY_TERMS {
            return None;
        }
        let mut p = Prony {
            n: terms.len(),
            d: [0.0; MAX_PRONY_TERMS],
            tau: [1.0; MAX_PRONY_TERMS],
        };
        for (i, &(d, tau)) in terms.iter().enumerate() {
            p.d[i] = d;
            p.tau[i] = tau;
        }
        Some(p)
    }

    /// Parse a table with columns `D_i_per_MPa` and `tau_i_s` (others ignored, `#` comments
    /// allowed). `file` names the source in error messages.
    pub fn from_csv(text: &str, file: &str) -> Result<Self, PronyError> {
        let mut rdr = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let csv_err = |record: usize, e: csv::Error| PronyError::Csv {
            file: file.into(),
            record,
            message: e.to_string(),
        };
        let headers = rdr.headers().map_err(|e| csv_err(0, e))?.clone();
        let col = |name: &'static str| {
            headers
                .iter()
                .position(|h| h == name)
                .ok_or(PronyError::MissingColumn {
                    file: file.into(),
                    column: name,
                })
        };
        let (cd, ct) = (col("D_i_per_MPa")?, col("tau_i_s")?);
        let mut p = Prony {
            n: 0,
            d: [0.0; MAX_PRONY_TERMS],
            tau: [1.0; MAX_PRONY_TERMS],
        };
        let mut count = 0;
        for (k, rec) in rdr.records().enumerate() {
            let rec = rec.map_err(|e| csv_err(k + 1, e))?;
            let value = |c: usize, column: &'static str| {
                let s = rec.get(c).unwrap_or("");
                s.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite() && *v > 0.0)
                    .ok_or_else(|| PronyError::BadValue {
                        file: file.into(),
                        record: k + 1,
                        column,
                        value: s.into(),
                    })
            };
            let (d, tau) = (value(cd, "D_i_per_MPa")?, value(ct, "tau_i_s")?);
            if count < MAX_PRONY_TERMS {
                p.d[count] = d;
                p.tau[count] = tau;
            }
            count += 1;
        }
        if count == 0 || count > MAX_PRONY_TERMS {
            return Err(PronyError::TermCount {
                file: file.into(),
                count,
            });
        }
        p.n = count;
        Ok(p)
    }

    /// Read a table from a file (see [`Prony::from_csv`]).
    pub fn from_path(path: &Path) -> Result<Self, PronyError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| PronyError::Io {
            file: file.clone(),
            source,
        })?;
        Self::from_csv(&text, &file)
    }

    /// The bundled SF420 series (15 terms, `data/sf420_prony.csv`).
    pub fn sf420() -> Self {
        // The embedded table is checked by the tests of this module; it cannot fail at run time.
        Self::from_csv(SF420_PRONY_CSV, "data/sf420_prony.csv (embedded)")
            .expect("embedded SF420 Prony table is valid")
    }

    /// Number of terms.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Always false (a series has at least one term).
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// `(D_i, τ_i)` of term `i`.
    pub fn term(&self, i: usize) -> (f64, f64) {
        (self.d[i], self.tau[i])
    }

    /// Transient compliance `ΔD(ψ) = Σ D_i·(1 − exp(−ψ/τ_i))`, MPa⁻¹ (`ψ ≤ 0` gives 0).
    #[inline]
    pub fn delta_d(&self, psi: f64) -> f64 {
        if psi <= 0.0 {
            return 0.0;
        }
        let mut sum = 0.0;
        for i in 0..self.n {
            let r = psi / self.tau[i];
            sum += if r > SATURATED {
                self.d[i]
            } else {
                -self.d[i] * (-r).exp_m1()
            };
        }
        sum
    }
}

impl Prony {
    /// `ΔD(ψ)` and `ψ·dΔD/dψ = Σ D_i·(ψ/τ_i)·exp(−ψ/τ_i)` in one pass (the slope for the Newton
    /// step of the SF420 fixed point); saturated terms add `D_i` and no slope.
    #[inline]
    pub fn delta_d_and_log_slope(&self, psi: f64) -> (f64, f64) {
        if psi <= 0.0 {
            return (0.0, 0.0);
        }
        let (mut sum, mut slope) = (0.0, 0.0);
        for i in 0..self.n {
            let r = psi / self.tau[i];
            if r > SATURATED {
                sum += self.d[i];
            } else {
                let e = (-r).exp_m1();
                sum -= self.d[i] * e;
                slope += self.d[i] * r * (1.0 + e);
            }
        }
        (sum, slope)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn log_slope_matches_a_central_difference() {
        let p = super::Prony::sf420();
        for psi in [1e-3, 0.7, 20.0, 3e3, 1e5] {
            let (dd, slope) = p.delta_d_and_log_slope(psi);
            assert_eq!(dd, p.delta_d(psi));
            let h = 1e-6;
            let fd = (p.delta_d(psi * (1.0 + h)) - p.delta_d(psi * (1.0 - h))) / (2.0 * h);
            assert!((slope - fd).abs() < 1e-7 * dd, "ψ={psi}: {slope} vs {fd}");
        }
    }

    use super::*;

    #[test]
    fn embedded_table_has_the_fifteen_terms_of_the_data_file() {
        let p = Prony::sf420();
        assert_eq!(p.len(), 15);
        assert_eq!(p.term(0), (1.8764e-4, 1.6548e-16));
        assert_eq!(p.term(14), (2.6285e-3, 60430.0));
        // ΔD(∞) = Σ D_i.
        let total: f64 = (0..15).map(|i| p.term(i).0).sum();
        assert!((p.delta_d(1e12) - total).abs() < 1e-15);
        assert_eq!(p.delta_d(0.0), 0.0);
        // The file on disk and the embedded copy agree.
        let disk = Prony::from_path(Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../data/sf420_prony.csv"
        )))
        .unwrap();
        assert_eq!(disk, p);
    }

    #[test]
    fn bad_tables_name_the_record_and_field() {
        let e = Prony::from_csv("i,D_i_per_MPa,tau_i_s\n1,1e-4,2\n2,abc,3\n", "t.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("t.csv") && e.contains("record 2") && e.contains("D_i_per_MPa"),
            "{e}"
        );
        let e = Prony::from_csv("i,D,tau_i_s\n1,1e-4,2\n", "t.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing column `D_i_per_MPa`"), "{e}");
        let e = Prony::from_csv("i,D_i_per_MPa,tau_i_s\n", "t.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("0 Prony terms"), "{e}");
    }
}
