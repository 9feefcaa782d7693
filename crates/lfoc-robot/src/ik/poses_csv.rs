//! The text format of the shared IK target sets (`../shared/bench/ik/README.md`), so that any
//! set can be solved by `lfoc ik --csv` and scored from outside: a header row naming the
//! columns, then one row per pose. Pose columns are `x,y,z` (m) and `qx,qy,qz,qw` (a unit
//! quaternion) of the tip in the base frame, found by name, so they may come in any order (the
//! shared sets write `qw` first, lfoc's outputs write `w` last: both read the same); columns named after the chain's joints, when
//! present, are the configuration the pose was made from. Other columns are ignored. A solution
//! file has the joint columns, then `status,position_error,orientation_error,iterations,restarts`.

use crate::ik::{IkError, IkSolution};
use lfoc_core::geometry::{pose, Pose, Quat, Vec3};

/// A problem in a CSV file: where (1-based line, column name) and what.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("line {line}: {message}")]
pub struct CsvError {
    pub line: usize,
    pub message: String,
}

/// One target pose and, when the file has the joint columns, its source configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct PoseRow {
    /// 1-based line in the file.
    pub line: usize,
    pub base_from_tip: Pose,
    pub q: Option<Vec<f64>>,
}

/// The pose columns, looked up by name; `parse_poses` reads the numbers in this order.
const POSE_COLUMNS: [&str; 7] = ["x", "y", "z", "qx", "qy", "qz", "qw"];

/// Cells under a header; blank lines are skipped. Only the columns a caller asks for are
/// parsed as numbers, so other columns may hold anything.
struct Table<'a> {
    header: Vec<&'a str>,
    rows: Vec<(usize, Vec<&'a str>)>,
}

fn parse_table(text: &str) -> Result<Table<'_>, CsvError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty());
    let Some((_, header_line)) = lines.next() else {
        return Err(CsvError {
            line: 1,
            message: "the file is empty; expected a header row such as `x,y,z,qx,qy,qz,qw`".into(),
        });
    };
    let header: Vec<&str> = header_line.split(',').map(str::trim).collect();
    let mut rows = Vec::new();
    for (line, l) in lines {
        let cells: Vec<&str> = l.split(',').map(str::trim).collect();
        if cells.len() != header.len() {
            return Err(CsvError {
                line,
                message: format!(
                    "{} values, but the header names {} columns",
                    cells.len(),
                    header.len()
                ),
            });
        }
        rows.push((line, cells));
    }
    Ok(Table { header, rows })
}

/// The finite number in column `c` of a row.
fn number(table: &Table, line: usize, cells: &[&str], c: usize) -> Result<f64, CsvError> {
    let (name, cell) = (table.header[c], cells[c]);
    match cell.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(v) => Err(CsvError {
            line,
            message: format!("column `{name}` is {v}; every value must be finite"),
        }),
        Err(_) => Err(CsvError {
            line,
            message: format!("column `{name}`: `{cell}` is not a number"),
        }),
    }
}

/// The numbers of the given columns of every row.
fn numbers(table: &Table, columns: &[usize]) -> Result<Vec<(usize, Vec<f64>)>, CsvError> {
    table
        .rows
        .iter()
        .map(|(line, cells)| {
            let values = columns
                .iter()
                .map(|&c| number(table, *line, cells, c))
                .collect::<Result<Vec<f64>, CsvError>>()?;
            Ok((*line, values))
        })
        .collect()
}

fn column(table: &Table, name: &str) -> Option<usize> {
    table.header.iter().position(|h| *h == name)
}

/// Parse a pose file. `joint_names` are the chain's joints, in chain order: when all of them
/// are columns, each row's configuration is returned as well.
pub fn parse_poses(text: &str, joint_names: &[&str]) -> Result<Vec<PoseRow>, CsvError> {
    let table = parse_table(text)?;
    let mut pose_columns = [0usize; 7];
    for (slot, name) in pose_columns.iter_mut().zip(POSE_COLUMNS) {
        *slot = column(&table, name).ok_or_else(|| CsvError {
            line: 1,
            message: format!(
                "the header has no column `{name}`; a pose file needs the columns `{}` (in \
                 any order)",
                POSE_COLUMNS.join(",")
            ),
        })?;
    }
    let joint_columns: Option<Vec<usize>> = joint_names.iter().map(|n| column(&table, n)).collect();
    let mut wanted = pose_columns.to_vec();
    wanted.extend(joint_columns.iter().flatten());
    numbers(&table, &wanted)?
        .into_iter()
        .map(|(line, v)| {
            let quaternion = nalgebra::Quaternion::new(v[6], v[3], v[4], v[5]);
            let norm = quaternion.norm();
            if (norm - 1.0).abs() > 1e-3 {
                return Err(CsvError {
                    line,
                    message: format!(
                        "the quaternion (qx,qy,qz,qw) has norm {norm:.6}; it must be a unit quaternion (within 1e-3)"
                    ),
                });
            }
            Ok(PoseRow {
                line,
                base_from_tip: pose(Vec3::new(v[0], v[1], v[2]), Quat::new_normalize(quaternion)),
                q: joint_columns.as_ref().map(|_| v[7..].to_vec()),
            })
        })
        .collect()
}

/// Parse a configuration file (such as the warm seeds): every joint must be a column.
pub fn parse_configurations(text: &str, joint_names: &[&str]) -> Result<Vec<Vec<f64>>, CsvError> {
    let table = parse_table(text)?;
    let mut columns = Vec::with_capacity(joint_names.len());
    for name in joint_names {
        columns.push(column(&table, name).ok_or_else(|| CsvError {
            line: 1,
            message: format!("the header has no column for joint `{name}`"),
        })?);
    }
    Ok(numbers(&table, &columns)?
        .into_iter()
        .map(|(_, values)| values)
        .collect())
}

/// Write one row per result: the joint values (the best configuration found when the target
/// was not reached), then the status and residuals, at fixed precision.
pub fn write_solutions(joint_names: &[&str], results: &[Result<IkSolution, IkError>]) -> String {
    let mut out = joint_names.join(",");
    out.push_str(",status,position_error,orientation_error,iterations,restarts\n");
    for result in results {
        let (status, q, p, o, iterations, restarts): (&str, &[f64], f64, f64, usize, usize) =
            match result {
                Ok(s) => (
                    "ok",
                    &s.q,
                    s.position_error,
                    s.orientation_error,
                    s.iterations,
                    s.restarts,
                ),
                Err(IkError::NotReached {
                    position_error,
                    orientation_error,
                    iterations,
                    restarts,
                    best,
                }) => (
                    "unreached",
                    best,
                    *position_error,
                    *orientation_error,
                    *iterations,
                    *restarts,
                ),
                Err(_) => ("invalid", &[], f64::NAN, f64::NAN, 0, 0),
            };
        let mut cells: Vec<String> = q.iter().map(|v| format!("{v:.10}")).collect();
        cells.resize(joint_names.len(), String::new());
        cells.push(status.to_string());
        cells.push(format!("{p:.3e}"));
        cells.push(format!("{o:.3e}"));
        cells.push(iterations.to_string());
        cells.push(restarts.to_string());
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}
