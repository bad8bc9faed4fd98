//! `trajectory.csv`: one header row, then one row per sample (DESIGN.md, "Output files").
//!
//! Columns, in this order: `t, step, stance` (`left` | `right` in single support, `double`
//! in a walk's double support), `sole_x, sole_y, sole_yaw` (stance sole in the world; in
//! double support the sole Sigma0 is rooted at: the stance of the next single support, or
//! for the final double support the last stance), `base_x, base_y, base_z, base_qw, base_qx, base_qy, base_qz`
//! (URDF root link in the world), `com_x, com_y, com_z`, `zmp_x, zmp_y, zmp_des_x, zmp_des_y`
//! (world), `fx, fy, fz, mx, my, mz` (total ground wrench of both feet in Sigma0, about its
//! origin), `left_fx, ..., left_mz, right_fx, ..., right_mz` (each foot's ground wrench at its
//! own sole origin, in its own sole axes; zeros for a foot in the air), then `q_<joint>` for every
//! joint in URDF order, then `dq_<joint>`, `ddq_<joint>`, `tau_<joint>`.
//!
//! Numbers are written in their shortest form that parses back to the same `f64` (Rust's
//! `{}` or `{:e}`, both exact): plain decimals from 1e-4 to 1e16 (`0.001`, `409.5629`),
//! scientific notation outside (`2.7755575615628914e-17`), as Python's `repr` does; `0` and
//! `-0` as such; a non-finite value as `NaN`, `inf` or `-inf`, which numpy and pandas read
//! as floats. Nothing is allocated per number (the digits: [`super::number`]).

use super::number::{push_plain, push_scientific};
use super::{FileSink, OutputError};
use egait_gait::{GaitResult, Sample, Support};
use std::io::Write;
use std::path::Path;

/// The fixed columns, before the joint columns.
pub const FIXED_COLUMNS: [&str; 38] = [
    "t",
    "step",
    "stance",
    "sole_x",
    "sole_y",
    "sole_yaw",
    "base_x",
    "base_y",
    "base_z",
    "base_qw",
    "base_qx",
    "base_qy",
    "base_qz",
    "com_x",
    "com_y",
    "com_z",
    "zmp_x",
    "zmp_y",
    "zmp_des_x",
    "zmp_des_y",
    "fx",
    "fy",
    "fz",
    "mx",
    "my",
    "mz",
    "left_fx",
    "left_fy",
    "left_fz",
    "left_mx",
    "left_my",
    "left_mz",
    "right_fx",
    "right_fy",
    "right_fz",
    "right_mx",
    "right_my",
    "right_mz",
];

/// The joint-column prefixes, in column order.
pub const JOINT_PREFIXES: [&str; 4] = ["q_", "dq_", "ddq_", "tau_"];

/// Writes `trajectory.csv` at `path`.
pub fn write_trajectory_csv(result: &GaitResult, path: &Path) -> Result<(), OutputError> {
    let n = result.joint_names.len();
    for (k, s) in result.samples.iter().enumerate() {
        for (what, v) in [("q", &s.q), ("dq", &s.dq), ("ddq", &s.ddq), ("tau", &s.tau)] {
            if v.len() != n {
                return Err(OutputError::Inconsistent {
                    path: path.to_owned(),
                    message: format!(
                        "sample {k} (t = {}) has {} values in `{what}`, expected {n} (one per joint)",
                        s.t,
                        v.len()
                    ),
                });
            }
        }
    }
    let mut sink = FileSink::create(path)?;
    write_rows(result, sink.writer()).map_err(sink.error())?;
    sink.finish()
}

/// The header and the rows; every joint vector has one entry per joint (checked before).
fn write_rows(result: &GaitResult, w: &mut impl Write) -> std::io::Result<()> {
    for (i, c) in FIXED_COLUMNS.iter().enumerate() {
        if i > 0 {
            w.write_all(b",")?;
        }
        w.write_all(c.as_bytes())?;
    }
    for prefix in JOINT_PREFIXES {
        for j in &result.joint_names {
            write!(w, ",{prefix}{j}")?;
        }
    }
    w.write_all(b"\n")?;
    // One row at a time into one buffer, reused.
    let mut row = Vec::with_capacity(64 * (FIXED_COLUMNS.len() + 4 * result.joint_names.len()));
    for s in &result.samples {
        row.clear();
        push_row(s, &mut row);
        w.write_all(&row)?;
    }
    Ok(())
}

fn push_row(s: &Sample, row: &mut Vec<u8>) {
    push_number(row, s.t);
    row.push(b',');
    row.extend_from_slice(s.step.to_string().as_bytes());
    row.push(b',');
    row.extend_from_slice(stance_cell(s).as_bytes());
    let sole = [s.sole.x, s.sole.y, s.sole.yaw];
    let wrench = s.wrench.to_array();
    let (left, right) = (s.foot_wrenches.left.to_array(), s.foot_wrenches.right.to_array());
    let fixed = sole
        .iter()
        .chain(&s.base_position)
        .chain(&s.base_quaternion)
        .chain(&s.com)
        .chain(&s.zmp)
        .chain(&s.zmp_desired)
        .chain(&wrench)
        .chain(&left)
        .chain(&right);
    for &x in fixed.chain(&s.q).chain(&s.dq).chain(&s.ddq).chain(&s.tau) {
        row.push(b',');
        push_number(row, x);
    }
    row.push(b'\n');
}

/// The `stance` column: the foot in single support, `double` when both feet carry the robot
/// (the sole columns then say which sole Sigma0 is rooted at).
pub fn stance_cell(s: &Sample) -> &'static str {
    match s.support {
        Support::Single => s.stance.name(),
        Support::Double => "double",
    }
}

/// The shortest exact decimal of `x`: plain from 1e-4 to 1e16, scientific outside.
fn push_number(row: &mut Vec<u8>, x: f64) {
    let a = x.abs();
    if a == 0.0 || !a.is_finite() || (1e-4..1e16).contains(&a) {
        push_plain(row, x);
    } else {
        push_scientific(row, x);
    }
}
