//! Reading recordings (WAV, CSV/TSV, MATLAB v5) into a multi-channel [`Recording`], and
//! writing results atomically.
//!
//! [`read`] picks the reader from the extension (or [`ReadOptions::format`]) and returns a
//! [`Recording`]: named [`Channel`]s, the sample rate when the file states it, and scalar
//! metadata. [`Recording::signal`] turns one channel into a validated [`crate::Signal`]; it
//! needs a sample rate, from [`ReadOptions::fs`] or the file.
//!
//! | file | concept |
//! |---|---|
//! | `recording.rs` | [`Channel`], [`Recording`], [`ChannelSelector`], [`ReadOptions`], [`read`] |
//! | `wav.rs` | WAV reading (hound + a 64-bit-float decoder), [`write_wav`] |
//! | `csv.rs` | delimited-text reading (delimiter sniffing, header detection, time column), [`write_csv`] |
//! | `mat.rs` | MAT-file reading (matfile) |
//! | `atomic.rs` | [`write_atomic`]: temp file + fsync + rename |
//!
//! # Example
//! ```
//! use gearscope::io::{read, write_csv, ChannelSelector, ReadOptions};
//! let path = std::env::temp_dir().join(format!("gearscope-doc-io-{}.csv", std::process::id()));
//! write_csv(&path, &["a1", "a2"], &[&[1.0, 2.0], &[3.0, 4.0]]).unwrap();
//! let rec = read(&path, &ReadOptions { fs: Some(20e3), ..Default::default() }).unwrap();
//! let a2 = rec.signal(&"a2".parse::<ChannelSelector>().unwrap()).unwrap();
//! assert_eq!((a2.samples(), a2.fs()), (&[3.0, 4.0][..], 20e3));
//! std::fs::remove_file(&path).unwrap();
//! ```

mod atomic;
mod csv;
mod mat;
mod recording;
mod wav;

pub use atomic::write_atomic;
pub use csv::{has_number_rows, preamble_sample_rate, write_csv};
pub use recording::{
    read, Channel, ChannelSelector, FileFormat, HeaderMode, ReadOptions, Recording,
};
pub use wav::{write_wav, WavSampleFormat};
