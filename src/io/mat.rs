//! MATLAB level-5 MAT-file reading via the `matfile` crate.
//!
//! Every numeric array becomes `f64` (integers convert exactly up to 2⁵³). Arrays with more
//! than one element become channels, 1×1 scalars become metadata (see [`super::read`]).
//! `matfile` skips non-numeric arrays (cells, structs, chars, sparse) silently, so they are
//! ignored here too. v7.3 files are HDF5 containers, which `matfile` cannot read; they are
//! recognised and reported as such.

use super::recording::{Channel, FileFormat, Recording};
use crate::signal::check_finite;
use crate::units::Unit;
use crate::{Error, Result};
use matfile::NumericData;
use std::path::Path;

/// Real and optional imaginary parts of an array as `f64`, column-major.
fn to_f64(data: &NumericData) -> (Vec<f64>, Option<Vec<f64>>) {
    fn conv<T: Copy + Into<f64>>(
        real: &[T],
        imag: &Option<Vec<T>>,
    ) -> (Vec<f64>, Option<Vec<f64>>) {
        let f = |v: &[T]| v.iter().map(|&x| x.into()).collect::<Vec<f64>>();
        (f(real), imag.as_deref().map(f))
    }
    // i64/u64 have no lossless `Into<f64>`; `as` rounds to nearest beyond 2^53.
    fn conv64<T: Copy>(
        real: &[T],
        imag: &Option<Vec<T>>,
        to: fn(T) -> f64,
    ) -> (Vec<f64>, Option<Vec<f64>>) {
        let f = |v: &[T]| v.iter().map(|&x| to(x)).collect::<Vec<f64>>();
        (f(real), imag.as_deref().map(f))
    }
    match data {
        NumericData::Int8 { real, imag } => conv(real, imag),
        NumericData::UInt8 { real, imag } => conv(real, imag),
        NumericData::Int16 { real, imag } => conv(real, imag),
        NumericData::UInt16 { real, imag } => conv(real, imag),
        NumericData::Int32 { real, imag } => conv(real, imag),
        NumericData::UInt32 { real, imag } => conv(real, imag),
        NumericData::Int64 { real, imag } => conv64(real, imag, |x| x as f64),
        NumericData::UInt64 { real, imag } => conv64(real, imag, |x| x as f64),
        NumericData::Single { real, imag } => conv(real, imag),
        NumericData::Double { real, imag } => conv(real, imag),
    }
}

/// Parses the bytes of a MAT-file (see [`super::read`]).
pub(crate) fn parse_mat(path: &Path, bytes: &[u8]) -> Result<Recording> {
    if bytes.len() >= 520 && &bytes[512..520] == b"\x89HDF\r\n\x1a\n" {
        return Err(Error::format(
            path,
            "MATLAB v7.3 (HDF5) files are not supported; re-save with save(..., '-v7')",
        ));
    }
    if bytes.len() < 128 {
        return Err(Error::format(
            path,
            "not a MATLAB v5 MAT-file: shorter than its 128-byte header",
        ));
    }
    let mat = matfile::MatFile::parse(bytes).map_err(|e| {
        Error::format(
            path,
            format!("not a readable MATLAB v5 MAT-file: {e} ({e:?})"),
        )
    })?;

    let mut channels = Vec::new();
    let mut metadata = Vec::new();
    for array in mat.arrays() {
        let name = array.name();
        let n: usize = array.size().iter().product();
        let (real, imag) = to_f64(array.data());
        if real.len() != n || imag.as_ref().is_some_and(|v| v.len() != n) {
            return Err(Error::format(
                path,
                format!(
                    "variable `{name}`: {} values for size {:?}",
                    real.len(),
                    array.size()
                ),
            ));
        }
        let parts: Vec<(String, Vec<f64>)> = match imag {
            None => vec![(name.to_string(), real)],
            Some(im) => vec![(format!("{name}.re"), real), (format!("{name}.im"), im)],
        };
        match n {
            0 => {}
            1 => metadata.extend(parts.into_iter().map(|(k, v)| (k, v[0]))),
            _ => {
                let rows = array.size().first().copied().unwrap_or(1);
                let cols = n / rows.max(1);
                for (pname, values) in parts {
                    if rows == 1 || cols == 1 {
                        push_channel(&mut channels, pname, values)?;
                    } else {
                        // Column-major: column c is values[c*rows .. (c+1)*rows].
                        for (c, col) in values.chunks_exact(rows).enumerate() {
                            push_channel(&mut channels, format!("{pname}[{c}]"), col.to_vec())?;
                        }
                    }
                }
            }
        }
    }
    if channels.is_empty() {
        let scalars: Vec<&str> = metadata.iter().map(|(k, _)| k.as_str()).collect();
        return Err(Error::format(
            path,
            format!(
                "no numeric variable with more than one element (scalars: {})",
                if scalars.is_empty() {
                    "none".to_string()
                } else {
                    scalars.join(", ")
                }
            ),
        ));
    }
    Ok(Recording {
        path: path.to_path_buf(),
        format: FileFormat::Mat,
        channels,
        fs: None,
        metadata,
        time_column: None,
        preamble: Vec::new(),
    })
}

/// Appends a channel after checking its samples are finite.
fn push_channel(channels: &mut Vec<Channel>, name: String, samples: Vec<f64>) -> Result<()> {
    check_finite(&name, &samples)?;
    channels.push(Channel {
        name,
        samples,
        unit: Unit::Unknown,
    });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn hdf5_is_recognised() {
        let mut b = vec![0u8; 600];
        b[512..520].copy_from_slice(b"\x89HDF\r\n\x1a\n");
        let e = parse_mat(Path::new("x.mat"), &b).unwrap_err().to_string();
        assert!(e.contains("v7.3"), "{e}");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(3000))]
        #[test]
        fn random_bytes_never_panic(b in proptest::collection::vec(any::<u8>(), 0..400)) {
            let _ = parse_mat(Path::new("r.mat"), &b);
        }

        #[test]
        fn mutated_fixture_never_panics(edits in proptest::collection::vec((any::<usize>(), any::<u8>()), 1..4), cut in any::<Option<usize>>()) {
            let mut b = include_bytes!("../../fixtures/io/small.mat").to_vec();
            for (pos, val) in edits {
                let p = 128 + pos % (b.len() - 128);
                b[p] = val;
            }
            if let Some(c) = cut {
                b.truncate(c % b.len());
            }
            let _ = parse_mat(Path::new("m.mat"), &b);
        }

        #[test]
        fn random_body_after_valid_header_never_panics(body in proptest::collection::vec(any::<u8>(), 0..300)) {
            let mut b = vec![b' '; 116];
            b[..10].copy_from_slice(b"MATLAB 5.0");
            b.extend_from_slice(&[0u8; 8]);
            b.extend_from_slice(&[0x00, 0x01, b'I', b'M']);
            b.extend_from_slice(&body);
            let _ = parse_mat(Path::new("r.mat"), &b);
        }
    }
}
