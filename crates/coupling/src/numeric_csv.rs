//! Numeric CSV records read by their headers: what the runs write (`coupled.csv`,
//! `forces.csv`, `energy.csv`, `waves.csv`) is read back by column name, and a cell that
//! is not a number is an error naming its row and column.

use std::path::{Path, PathBuf};

use crate::CouplingError;

type Result<T> = std::result::Result<T, CouplingError>;

/// A numeric CSV read by its header (`coupled.csv`, and a radiation job's `forces.csv`,
/// `energy.csv` and `waves.csv`), whose columns are looked up by name so that a column
/// added to a record cannot shift what an analysis reads.
pub struct NumericCsv {
    path: PathBuf,
    headers: Vec<String>,
    columns: Vec<Vec<f64>>,
}

impl NumericCsv {
    /// Reads every column; a cell that is not a number is an error naming its row and
    /// column (NaN written as `NaN` reads back as NaN).
    pub fn read(path: &Path) -> Result<Self> {
        let failed = |e: csv::Error| CouplingError::Io(format!("reading {}: {e}", path.display()));
        let mut r = csv::Reader::from_path(path).map_err(failed)?;
        let headers: Vec<String> = r
            .headers()
            .map_err(failed)?
            .iter()
            .map(|h| h.trim().to_string())
            .collect();
        let mut columns = vec![Vec::new(); headers.len()];
        for (row, rec) in r.records().enumerate() {
            let rec = rec.map_err(failed)?;
            for (k, v) in rec.iter().enumerate().take(headers.len()) {
                let value = v.trim().parse::<f64>().map_err(|e| {
                    CouplingError::Io(format!(
                        "{}: row {} of column {} is {v:?}, not a number: {e}",
                        path.display(),
                        row + 2,
                        headers[k]
                    ))
                })?;
                columns[k].push(value);
            }
        }
        Ok(Self {
            path: path.to_path_buf(),
            headers,
            columns,
        })
    }

    /// The column headed `name`, or an error naming the file and the column.
    pub fn column(&self, name: &str) -> Result<&[f64]> {
        self.headers
            .iter()
            .position(|h| h == name)
            .map(|k| self.columns[k].as_slice())
            .ok_or_else(|| {
                CouplingError::Io(format!("{} has no column {name}", self.path.display()))
            })
    }

    /// Whether the file has a column headed `name` (records written before it was added
    /// have not).
    pub fn has_column(&self, name: &str) -> bool {
        self.headers.iter().any(|h| h == name)
    }

    /// The indices of the rows whose `time` lies in `window` (ends included).
    pub fn rows_within(&self, window: (f64, f64)) -> Result<Vec<usize>> {
        let time = self.column("time")?;
        Ok((0..time.len())
            .filter(|&k| time[k] >= window.0 && time[k] <= window.1)
            .collect())
    }

    /// The means of the named columns over the rows whose `time` lies in `window`
    /// (ends included); `None` where no row does.
    pub fn window_means(&self, window: (f64, f64), names: &[&str]) -> Result<Option<Vec<f64>>> {
        let inside = self.rows_within(window)?;
        if inside.is_empty() {
            return Ok(None);
        }
        names
            .iter()
            .map(|name| {
                let c = self.column(name)?;
                Ok(inside.iter().map(|&k| c[k]).sum::<f64>() / inside.len() as f64)
            })
            .collect::<Result<Vec<f64>>>()
            .map(Some)
    }

    /// Drops the rows whose `time` is before `t0` (the hold before a release).
    pub fn drop_before(&mut self, t0: f64) -> Result<()> {
        let first = self.column("time")?.partition_point(|&t| t < t0);
        for c in self.columns.iter_mut() {
            c.drain(..first);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::NumericCsv;

    /// Reads `text` as a CSV file named `name`, written to the temporary folder and
    /// removed once read.
    fn read(name: &str, text: &str) -> super::Result<NumericCsv> {
        let path = std::env::temp_dir().join(format!(
            "coupling-numeric-csv-{}-{name}",
            std::process::id()
        ));
        std::fs::write(&path, text).unwrap();
        let table = NumericCsv::read(&path);
        std::fs::remove_file(&path).unwrap();
        table
    }

    #[test]
    fn columns_are_found_by_their_header_wherever_they_stand() {
        let mut t = read(
            "named.csv",
            "time,q_heave,F_rest_heave,energy\n0.0,1.0,NaN,5\n0.5,2.0,3.5,6e-1\n1.0,3.0,4.5,7\n",
        )
        .unwrap();
        assert_eq!(t.column("q_heave").unwrap(), &[1.0, 2.0, 3.0]);
        assert_eq!(t.column("energy").unwrap(), &[5.0, 0.6, 7.0]);
        assert!(t.column("F_rest_heave").unwrap()[0].is_nan());
        t.drop_before(0.5).unwrap();
        assert_eq!(t.column("time").unwrap(), &[0.5, 1.0]);
        assert_eq!(t.column("F_rest_heave").unwrap(), &[3.5, 4.5]);
        let missing = t.column("q_pitch").unwrap_err().to_string();
        assert!(missing.contains("no column q_pitch"), "{missing}");
    }

    #[test]
    fn window_means_take_the_rows_inside_the_window_by_column_name() {
        let t = read(
            "powers.csv",
            "time,alpha,body\n0.0,10,1\n1.0,2,3\n2.0,4,5\n3.0,100,7\n",
        )
        .unwrap();
        assert_eq!(
            t.window_means((1.0, 2.0), &["body", "alpha"]).unwrap(),
            Some(vec![4.0, 3.0])
        );
        assert_eq!(t.window_means((5.0, 6.0), &["alpha"]).unwrap(), None);
        assert!(t.has_column("body") && !t.has_column("walls"));
        let err = t
            .window_means((0.0, 3.0), &["walls"])
            .unwrap_err()
            .to_string();
        assert!(err.contains("no column walls"), "{err}");
    }

    #[test]
    fn a_cell_that_is_not_a_number_is_named_by_row_and_column() {
        let bad = read("bad.csv", "time,q_2VB\n0.0,1.0\n0.1,oops\n");
        let err = format!("{:#}", bad.err().unwrap());
        assert!(err.contains("row 3 of column q_2VB"), "{err}");
        assert!(err.contains("\"oops\""), "{err}");
    }
}
